"""Report sections of issues 9 and 13: planned grasps executed in pybullet dynamics (Tables 1
and 5), paired comparisons with CIs, zero-wrench controls and holds checks."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="task_execution",
        title="Table 1: task execution, task-based vs epsilon-based grasps (SIMULATED)",
        text=(
            "SIMULATED executions in pybullet dynamics with gravity (taskgrasp.execution), "
            "beside the dissertation's REAL-robot success rates (Barrett hand on a FANUC arm, "
            "10 trials per task; Table 1: mouse sliding 60/40 %, plug insertion 80/70 %, bulb "
            "screwing 70/20 %, overall 70/43.3 %). Per task, one thumb-constrained search of "
            "the tool is ranked by the task wrench coverage Q at k0 (task-based arm: its top "
            "3 distinct grasps) and by the L1 epsilon (epsilon-based arm: its top 3). A grasp "
            "in both lists is the 'same grasp': its own row, counted for neither arm; "
            "'best_grasps = coincide' says the two rankings chose the same best grasp. "
            "Force budget: Q(G, k) asks whether a total contact normal force k resists the "
            "task, so both arms of a task run with the same total budget k_budget = k_scale x "
            "max(k0, m g) (k0 = min(max ||f||, f_max) of the task, eq. 4.10; the tool's weight "
            "because every trial lifts the tool first, and a tool resting on a support during "
            "its task, the mouse on its table, has a TWC and k0 without it: columns k0_N, "
            "weight_N, k_budget_N; k_scale = 1 by default). Each grasp's fingertip force is "
            "calibrated so that its squeeze (total hand-object normal force while held, palm "
            "and every link included) equals k_budget: one hold at 20 N per fingertip "
            "measures the squeeze, which is linear in the fingertip force (planned_grasps: "
            "squeeze_at_20N, tip_force_N). With the Barrett's own 20 N per finger every grasp "
            "would cover every task many times over. sensitivity_pose_mu also runs the top "
            "pair at k_scale 3 and 10 (holds check, wrench and zero-wrench). The planner's and "
            "the executor's friction are the same mu (0.9). "
            "Holds check: every grasp is first closed, lifted and held once with no "
            "perturbation and no task; one that fails 'does not hold under the motor model' "
            "(column does_not_hold, reasons in planned_grasps) and is not executed further. "
            "Each holding grasp then runs the same paired seeds (seed i: the same object pose "
            "error, mean 1 cm / 3 deg, and the same recorded demonstration for every grasp of "
            "the task): closed in free space, lifted, then the demonstration replayed (the "
            "wrist follows its motion (TMS), its contact wrench (TWC) acts at the tool's COM). "
            "The zero-wrench control replays the same motion and seeds with the wrench set to "
            "zero; wrench_effect = with-wrench minus zero-wrench success (paired by grasp and "
            "seed), the part of the outcome the task wrench causes. Rates carry Wilson 95 % "
            "CIs [ci_lo, ci_hi]; task_vs_epsilon pairs task-based rank j with epsilon-based "
            "rank j on each seed: exact McNemar p on the discordant pairs (b = only "
            "task-based succeeded, c = only epsilon-based), a paired bootstrap 95 % CI of the "
            "difference (stratified by grasp pair), the same for the zero-wrench control, and "
            "wrench_attributable_difference = (task-based wrench effect) - (epsilon-based "
            "wrench effect). Unreachable trials are shown, not counted. A trial fails when the "
            "tool slips more than 2 cm or 15 deg in the hand (slip; drop if it then leaves the "
            "hand) or the arm is blocked (collision); sensitivity_slip re-judges the recorded "
            "slips at other tolerances (no re-simulation), sensitivity_pose_mu re-runs the "
            "top pair at other pose errors and another mu (planning and execution, a new "
            "search) with fewer seeds. The intervals are conditional on the executed grasps. "
            "The environments enter through the recorded wrenches, not as bodies."
        ),
        tables=(
            (
                "tables/table1_task_execution.csv",
                "Success per task and arm with 95 % CIs, zero-wrench control and wrench "
                "effect (SIMULATED) beside the dissertation (real robot)",
            ),
            (
                "tables/task_vs_epsilon.csv",
                "Paired task-based vs epsilon-based: McNemar p, bootstrap CI of the difference,"
                " zero-wrench control (SIMULATED)",
            ),
            ("tables/planned_grasps.csv", "The grasps of each arm: Q, epsilon, holds check"),
            ("tables/sensitivity_slip.csv", "Sensitivity to the slip tolerance (SIMULATED)"),
            (
                "tables/sensitivity_pose_mu.csv",
                "Sensitivity to the pose error and to mu, top pair (SIMULATED)",
            ),
            ("tables/failure_reasons.csv", "Why trials failed (SIMULATED)"),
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
            ("task_based_zero_wrench", "task-based, zero-wrench control (SIMULATED)"),
            ("epsilon_based_zero_wrench", "epsilon-based, zero-wrench control (SIMULATED)"),
            ("paired_difference", "paired difference task - epsilon (SIMULATED)"),
            ("mcnemar_p", "exact McNemar p, overall"),
            ("wrench_attributable_difference", "difference attributable to the wrench"),
            ("grasps_not_holding", "grasps that do not hold under the motor model"),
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
            "planned once by the thumb/type-constrained planner (no task, ranked by epsilon, "
            "friction mu = 0.9 as in the executor; grasp types as in 6.4.3, the table under "
            "the object known); the best planned grasp whose open hand clears the table is "
            "first checked to hold (closed, lifted 0.1 m and held with no perturbation: "
            "column holds, outcome 'does not hold' when it fails), then lifted 20 times (the "
            "dissertation's 10) with seeded pose errors (mean 1 cm, 3 deg, the dissertation's "
            "position error), the Barrett's motors at their own 20 N fingertip limit (a lift "
            "has no task k). Success = the object neither drops nor slips more than 2 cm / "
            "15 deg in the hand until the end. Objects with no planned grasp ('no grasp') or "
            "none reachable from above the table ('unreachable') are rows of their own; "
            "trials whose perturbed pose makes the pre-grasp unreachable are shown in the "
            "column unreachable, not counted as failures. Rates carry Wilson 95 % CIs; the "
            "overall rate is given over holding grasps, over every executed grasp, and with "
            "objects without an executable grasp counted as failures. sensitivity_slip "
            "re-judges the recorded slips at other tolerances. The ring-shaped tape is the "
            "library's torus (R 5 cm, r 1.5 cm): the library has no tape roll. Objects are "
            "taskgrasp's procedural models, not the dissertation's."
        ),
        tables=(
            (
                "tables/table5_lift_success.csv",
                "Success per object with 95 % CIs (SIMULATED) beside the dissertation (real robot)",
            ),
            ("tables/power_vs_precision.csv", "Power vs precision/pinch and overall (SIMULATED)"),
            ("tables/sensitivity_slip.csv", "Sensitivity to the slip tolerance (SIMULATED)"),
            ("tables/planned_grasps.csv", "The executed grasps and their holds check"),
        ),
        figures=(
            ("figures/lift_success_bars.png", "Lift success, ours (simulated) vs dissertation"),
            ("figures/lift_slip_over_time.png", "Slip over time: a success and a failure"),
            ("figures/lift_frames.png", "Lift executions (headless render)"),
        ),
        metrics=(
            ("overall_success", "overall lift success, holding grasps (SIMULATED)"),
            ("overall_success_executed", "overall, every executed grasp (SIMULATED)"),
            ("overall_success_all_objects", "overall, unexecuted objects as failures (SIMULATED)"),
            ("objects_executed", "objects with an executable planned grasp"),
            ("objects_not_holding", "objects whose grasp does not hold under the motor model"),
            ("objects_no_grasp", "objects with no planned grasp"),
            ("dissertation_overall", "dissertation overall (real robot)"),
            ("power_success", "power grasps (SIMULATED)"),
            ("precision_success", "precision / pinch grasps (SIMULATED)"),
            ("seconds_per_trial", "seconds per trial (executing)"),
            ("wall_seconds", "wall time of the run, s"),
        ),
    ),
)
