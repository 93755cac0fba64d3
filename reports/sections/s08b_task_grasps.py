"""Report sections of issue 8 (part b): task-based vs epsilon-based grasp choice, force +
motion selection, and robustness of planned grasps to perception errors."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="task_vs_epsilon",
        title="Task coverage vs epsilon as the grasp criterion (dissertation 4.3, 5.2, Figs. "
        "19-23, 26-28)",
        text=(
            "SIMULATED task data: the task wrench clusters and motions are taskgrasp's pybullet "
            "demonstrations (twc and tms datasets), not the dissertation's haptic ones, and the "
            "thumb labels are SYNTHETIC. For each task the thumb-constrained planner (Barrett "
            "hand, the first grasp type of the task's list that gives a force-closure grasp) "
            "proposes one candidate set; the best grasp by task coverage Q(k0) (eq. 4.9, k0 = "
            "min(max force norm, 20 N), eq. 4.10) and the best by the L1 epsilon are taken from "
            "the same set, so Q(G_Q) >= Q(G_eps) and eps(G_Q) <= eps(G_eps) by construction, as in "
            "Fig. 23. The table gives both grasps' epsilon, Q(k0), k0 and k_min (the smallest "
            "force scale covering every task wrench, eq. 4.7); `same_grasp` says whether the two "
            "criteria pick the same candidate. When Q saturates at 1 for many candidates (weak "
            "tasks, small k0), the coverage ranking falls back to epsilon as its tie-break and "
            "the two picks coincide (a smaller k_min would be a task-aware tie-break). The panels "
            "show the forces the grasp must supply inside (blue) and outside (red) k0 x GWS. "
            "Sign: a TWC row is the wrench the environment applies to the tool; Q tests its "
            "negative, the wrench the grasp must supply (dissertation 3.2; before issue #13 the "
            "planner tested the rows unchanged, which favoured grasps resisting the opposite "
            "task). Part 2 (Fig. 28): "
            "a few force-closure grasps spanning the coverage range get the motion effort Q_e "
            "(eq. 5.3) of the task's first simulated demonstration on the PUMA 560 (published "
            "inertials); the serial selection (coverage >= threshold -> reachable -> least Q_e) "
            "is swept over the threshold and the weighted sum over the weight. The "
            "dissertation's numbers (its k per figure, Fig. 27's bulb Q_w = 0.92 and Q_e = "
            "1.54 on the FANUC, Fig. 28's hammer threshold 0.63) are shown beside ours; its "
            "trajectories, arm and grasps differ, so compare orders and shapes, not values."
        ),
        tables=(
            (
                "tables/q_vs_epsilon.csv",
                "Best grasp by Q(k0) vs best by epsilon per task (SIMULATED tasks)",
            ),
            ("tables/dissertation.csv", "Dissertation's published values beside ours"),
            (
                "tables/selection_candidates.csv",
                "Force + motion candidates: Q_w, Q_e, reachability (SIMULATED motions)",
            ),
            ("tables/weighted_sum_sweep.csv", "Weighted-sum choice vs weight"),
            ("tables/notes.csv", "Skipped tasks and grasp-type fallbacks"),
        ),  # fmt: skip
        figures=(
            (
                "figures/coverage_curves_pairs.png",
                "Q(k) of the two picks per task (Fig. 23 "
                "column 5 style), k0 and the dissertation's k marked (SIMULATED)",
            ),
            (
                "figures/force_coverage.png",
                "Forces the grasp must supply (-TWC) covered / not covered at k0 by each "
                "pick (Figs. 19-21, 23 style; SIMULATED)",
            ),
            (
                "figures/force_motion_selection.png",
                "Q_w and Q_e of the candidates, serial "
                "choice vs threshold, weighted-sum choice vs weight (Fig. 28 style; SIMULATED)",
            ),
        ),  # fmt: skip
        metrics=(
            ("tasks_planned", "tasks planned"),
            ("tasks_skipped", "tasks skipped (not in the dataset or no force-closure grasp)"),
            ("tasks_q_pick_differs", "tasks where Q and epsilon pick different grasps"),
        ),
    ),
    Section(
        experiment="uncertainty",
        title="Robustness of planned precision grasps to perception errors (dissertation "
        "6.4.4-6.5, Figs. 49, 51, 52)",
        text=(
            "SIMULATED: procedural primitives (sphere, box, cylinder, torus, cone), SYNTHETIC "
            "thumb labels, pybullet autograsp. The best precision grasp of each primitive is "
            "planned on the nominal model; its wrist pose and pre-grasp are then closed again "
            "on the object scaled by 1 +- e about its centre of mass (size errors, one run "
            "each as in the dissertation: the simulation is deterministic) and from wrists "
            "translated so the thumb moves e mm along random tangent directions at its label "
            "point (seeded; the same directions for every e). A pre-grasp that now overlaps "
            "the object backs off along the thumb's surface normal until free (at most "
            "3 cm) before closing; when it cannot (the object no longer fits between the open "
            "fingers) the re-closure fails as an initial collision. The dissertation reports "
            "that epsilon varied but its grasps stayed stable (epsilon >= 0.1) for size errors "
            "up to 10% and showed some robustness to thumb errors up to 10 mm; our fractions "
            "of force-closure / stable re-closures are beside it. Zero error reproduces the "
            "planned epsilon exactly (metric). The quality surface (Fig. 52, the dissertation "
            "used an ashtray, not in our library) is epsilon and GWS volume over thumb pitch x "
            "flexion of one label; white dots mark each pitch's best flexion: a ridge where "
            "they move across pitches with near-equal epsilon."
        ),
        tables=(
            (
                "tables/robustness_summary.csv",
                "Per object: epsilon at 0 and at the largest "
                "error, force-closure and stable fractions (SIMULATED)",
            ),
            ("tables/dissertation.csv", "Dissertation's findings beside ours"),
            ("tables/planned_grasps.csv", "The planned (nominal) grasps"),
            ("tables/notes.csv", "Skipped objects"),
        ),  # fmt: skip
        figures=(
            (
                "figures/size_errors.png",
                "Epsilon and force-closure fraction vs object size "
                "error (Fig. 49 style; SIMULATED)",
            ),
            (
                "figures/thumb_errors.png",
                "Epsilon (mean +- sd over directions) and force-"
                "closure fraction vs thumb position error (Fig. 51 style; SIMULATED)",
            ),
            (
                "figures/quality_surface.png",
                "Epsilon and volume over thumb pitch x flexion (Fig. 52 style; SIMULATED)",
            ),
        ),  # fmt: skip
        metrics=(
            ("size_fc_fraction", "size errors: fraction force closure"),
            ("size_stable_fraction", "size errors: fraction with epsilon >= 0.1"),
            ("thumb_fc_fraction", "thumb errors: fraction force closure"),
            ("thumb_stable_fraction", "thumb errors: fraction with epsilon >= 0.1"),
            ("thumb_fc_fraction_at_max", "thumb errors: force closure at the largest error"),
            ("zero_error_max_abs_diff", "zero error: abs(epsilon - planned), must be 0"),
            ("surface_ridge_rows", "surface: pitch rows on the ridge"),
            ("surface_ridge_flexion_range_deg", "surface: range of the ridge's flexion, deg"),
        ),
    ),
)
