"""Report section of the task model (issue #5): simulated TWC, distribution study."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="task_models",
        title="Task wrench clusters and their distribution (simulated demonstrations)",
        text=(
            "Task wrench clusters (eq. 3.5) from taskgrasp's SIMULATED demonstrations: a "
            "compliant 6-D controller drives library tools against pybullet environments "
            "(mouse sliding on a table, pencil writing, plug insertion into a power strip, "
            "light-bulb screwing into a virtual threaded socket), 100 Hz, wrenches in the tool "
            "frame about the COM including gravity and inertial terms. These are not the "
            "dissertation's haptic demonstrations. The distribution study (section 3.3.2, "
            "Fig. 15) compares each component with uniform and normal distributions by the Q-Q "
            "correlation (ppcc, 1 = same shape) and the Kolmogorov-Smirnov distance to the "
            "fitted distribution; the dissertation reports, qualitatively, that neither fits, "
            "and keeps the TWC non-parametric with random down-sampling, as done here. The "
            "dissertation's k values (largest task force, eq. 4.10) are shown beside ours "
            "where it gives one."
        ),
        tables=(
            (
                "tables/task_wrench_summary.csv",
                "Per task: records, force/torque magnitudes "
                "(simulated) beside the dissertation's k",
            ),
            (
                "tables/distribution_study.csv",
                "Q-Q goodness of fit per task and component (simulated)",
            ),
        ),  # fmt: skip
        figures=(
            ("figures/task_wrench_clusters.png", "TWC force and torque clusters (simulated)"),
            ("figures/qq_forces.png", "Q-Q of forces vs uniform and normal (simulated)"),
            ("figures/qq_torques.png", "Q-Q of torques vs uniform and normal (simulated)"),
        ),
        metrics=(
            ("records", "TWC records"),
            ("median_ppcc_uniform", "median ppcc vs uniform"),
            ("median_ppcc_normal", "median ppcc vs normal"),
        ),
    ),
)
