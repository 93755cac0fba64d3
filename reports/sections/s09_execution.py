"""Report sections of issue 9: planned grasps executed in pybullet dynamics (Tables 1 and 5)."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="task_execution",
        title="Table 1: task execution, task-based vs epsilon-based grasps (SIMULATED)",
        text=(
            "SIMULATED executions in pybullet dynamics with gravity (taskgrasp.execution.executor), "
            "beside the dissertation's REAL-robot success rates (Barrett hand on a FANUC arm, "
            "10 trials per task; Table 1: mouse sliding 60/40 %, plug insertion 80/70 %, bulb "
            "screwing 70/20 %, overall 70/43.3 %). Per task, one thumb-constrained search of "
            "the tool is ranked by the task wrench coverage Q at k0 (task-based) and by the L1 "
            "epsilon (epsilon-based); each best grasp is closed by position-controlled motors "
            "at the Barrett's 20 N fingertip limit on the tool, with a seeded pose error "
            "(mean 1 cm, 3 deg), lifted, then one recorded demonstration of the task is "
            "replayed: the wrist follows its motion (TMS) while its contact wrench (TWC) acts "
            "at the tool's COM; gravity and inertia come from the simulation, so the recorded "
            "gravity is not counted twice. A trial fails when the tool slips more than 2 cm or "
            "15 deg in the hand (slip; drop if it then leaves the hand), the arm is blocked "
            "(collision) or the pre-grasp cannot be reached (unreachable). The table "
            "'task_vs_epsilon' says per task whether the task-based grasp wins here and by how "
            "many points, beside the dissertation's difference. The environments (table, "
            "strip, socket) enter through the recorded wrenches, not as bodies. Default runs "
            "use fewer trials than the dissertation's 10 (config 'trials')."
        ),
        tables=(
            (
                "tables/table1_task_execution.csv",
                "Success per task and planner (SIMULATED) beside the dissertation (real robot)",
            ),
            ("tables/task_vs_epsilon.csv", "Task-based vs epsilon-based here (SIMULATED)"),
            ("tables/failure_reasons.csv", "Why trials failed (SIMULATED)"),
            ("tables/planned_grasps.csv", "The executed grasps: epsilon and coverage Q"),
        ),
        figures=(
            ("figures/task_success_bars.png", "Success rates, ours (simulated) vs dissertation"),
            (
                "figures/task_slip_over_time.png",
                "Slip of the tool in the hand over time: a success and a failure",
            ),
            ("figures/task_frames.png", "One execution per task (headless render)"),
        ),
        metrics=(
            ("task_based_success", "task-based success, overall (SIMULATED)"),
            ("epsilon_based_success", "epsilon-based success, overall (SIMULATED)"),
            ("seconds_per_trial", "seconds per trial (executing)"),
            ("wall_seconds", "wall time of the run, s"),
        ),
    ),
    Section(
        experiment="lift_success",
        title="Table 5: lift success of planned grasps on ten objects (SIMULATED)",
        text=(
            "SIMULATED lifts in pybullet dynamics beside the dissertation's REAL-robot Table 5 "
            "(10 trials per object, 79 % overall; power grasps better than the precision "
            "grasps of the bowl, tape and onion; the spoon's pinch 40 %). Each object is "
            "planned once by the thumb/type-constrained planner (no task, ranked by epsilon; "
            "grasp types as in 6.4.3); the best planned grasp whose open hand clears the table "
            "(the planner does not model the table) is closed on the object standing upright "
            "on a table, with a seeded pose error (mean 1 cm, 3 deg, the dissertation's "
            "position error), lifted 0.1 m and held. Success = the object neither drops nor "
            "slips more than 2 cm / 15 deg in the hand until the end. The ring-shaped tape is "
            "the library's torus (R 5 cm, r 1.5 cm): the library has no tape roll. Objects are "
            "taskgrasp's procedural models, not the dissertation's."
        ),
        tables=(
            (
                "tables/table5_lift_success.csv",
                "Success per object (SIMULATED) beside the dissertation (real robot)",
            ),
            ("tables/power_vs_precision.csv", "Power vs precision/pinch grasps (SIMULATED)"),
            ("tables/planned_grasps.csv", "The executed grasps"),
        ),
        figures=(
            ("figures/lift_success_bars.png", "Lift success, ours (simulated) vs dissertation"),
            ("figures/lift_slip_over_time.png", "Slip over time: a success and a failure"),
            ("figures/lift_frames.png", "Lift executions (headless render)"),
        ),
        metrics=(
            ("overall_success", "overall lift success, executed trials (SIMULATED)"),
            ("overall_success_all_objects", "overall, unexecuted objects as failures (SIMULATED)"),
            ("objects_executed", "objects with an executable planned grasp"),
            ("dissertation_overall", "dissertation overall (real robot)"),
            ("power_success", "power grasps (SIMULATED)"),
            ("precision_success", "precision / pinch grasps (SIMULATED)"),
            ("seconds_per_trial", "seconds per trial (executing)"),
            ("wall_seconds", "wall time of the run, s"),
        ),
    ),
)
