"""Report sections of issue 6: task motion effort (chapter 5) and the kinematics benchmark."""

from __future__ import annotations

from reports.sections import Section

_ARMS = (("fanuc_lrmate200ic", "FANUC LR Mate 200iC"), ("puma560", "PUMA 560"))
_TASKS = (("light_bulb", "light bulb screwing"), ("hammer", "hammer strikes"), ("cup", "cup pour"))

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="motion_effort",
        title="Task motion effort of hand-chosen grasps (dissertation 5.1-5.2, Figs. 26, 29-31)",
        text=(
            "A grasp fixes the wrist relative to the tool, so the tool's task motion fixes the "
            "arm's joint motion (eq. 5.1) and effort. For each grasp the flange trajectory is "
            "tracked on all 8 analytic IK branches (continuous, within joint and velocity "
            "limits), joint torques come from pinocchio's RNEA with the Barrett hand (1.2 kg) and "
            "the tool as payload plus the task's contact wrench through J^T (eq. 5.2), and the "
            "least Q_e = int tau^T tau dt (eq. 5.3) over the feasible branches is kept; Q_se "
            "(eq. 5.4) is shown beside it. A grasp no branch can track is reported unreachable "
            "with each branch's reason and waypoint, never given an effort. The task motions are "
            "taskgrasp's built-in SYNTHETIC trajectories (minimum-jerk screwing by 270 deg, two "
            "hammer strikes, a lift-and-pour), not the dissertation's haptic demonstrations; the "
            "FANUC inertial parameters are the project's ESTIMATES (uniform-density cylinders, "
            "27 kg), the PUMA 560's are published (Armstrong et al. 1986, Corke & "
            "Armstrong-Helouvry 1994). Absolute Q_e values therefore differ from the "
            "dissertation's (its bulb grasp aligned with the axis: Q_e = 1.54 on the FANUC, "
            "units and trajectory not given); compare the order of grasps. Q_e is dominated by "
            "holding the arm against gravity, as eq. 5.3 implies."
        ),
        tables=(
            ("tables/motion_effort.csv", "Q_e and Q_se of the best branch per arm, task, grasp"),
            ("tables/dissertation_comparison.csv", "Dissertation's published values beside ours"),
        ),
        figures=(
            ("figures/motion_effort_bars.png", "Q_e per grasp (Fig. 26 style), both arms"),
            *(
                (
                    f"figures/trajectories_{task}_{arm}.png",
                    f"{task_label} on the {arm_label}: flange path, joint angles and torques of "
                    "the best branch per grasp (Figs. 29-31 style)",
                )
                for arm, arm_label in _ARMS
                for task, task_label in _TASKS
            ),
        ),
        metrics=(
            ("grasps_evaluated", "grasps evaluated (arms x tasks x grasps)"),
            ("grasps_feasible", "grasps with a feasible branch"),
        ),
    ),
    Section(
        experiment="benchmark_kinematics",
        title="Benchmark: motion effort of one grasp over 1,000 waypoints",
        text=(
            "Side by side in one run: taskgrasp's vectorised 8-branch analytic IK + path "
            "tracking + pinocchio RNEA on the feasible branches + Q_e, against the same "
            "computation with roboticstoolbox-python (ikine_a per pose and configuration, rne "
            "on the trajectory), and the RNEA time per waypoint against pinocchio's C++ floor "
            "(pin.rnea in a tight loop). Goals: >= 100x faster than the roboticstoolbox path, "
            "the whole 1,000-waypoint 8-branch effort under 20 ms. Timings are medians on a "
            "shared 2-core machine: noisy."
        ),
        tables=(("tables/kinematics_timing.csv", "Median times and ratios"),),
        metrics=(
            ("taskgrasp_effort_ms", "taskgrasp: 1,000-waypoint 8-branch effort, ms"),
            ("speedup_vs_rtb", "speed-up over the roboticstoolbox path"),
            ("rnea_us_per_waypoint", "taskgrasp RNEA per waypoint, us"),
            ("pin_rnea_loop_us", "pin.rnea tight loop per call, us"),
            ("worst_case_effort_ms", "same with RNEA on all 8 branches (worst case), ms"),
            ("q_e_abs_diff", "abs. difference of Q_e, taskgrasp vs roboticstoolbox"),
        ),
    ),
)
