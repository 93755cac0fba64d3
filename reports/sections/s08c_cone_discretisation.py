"""Report section of issue 13 (item 6): how the friction-cone linearisation moves the planner's
scores and choices."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="cone_discretisation",
        title="Friction-cone discretisation and the planner's choice (issue 13, item 6)",
        text=(
            "SIMULATED candidates: the thumb-constrained planner (Barrett hand, thumb_refine, 8 "
            "labels per object, SYNTHETIC thumb labels, SIMULATED twc task wrenches) proposes "
            "its candidate set per task, scored as always with 8-edge friction pyramids "
            "inscribed in the mu = 0.9 cones. Its force-closure candidates are scored again, "
            "exactly as the planner scores them (L1 epsilon; coverage ranking = Q(G, k0), then "
            "k_min, then epsilon), with the 8-edge pyramid turned about every contact normal "
            "(the orientation is arbitrary; a turn of 45 degrees is the same pyramid), with 16 "
            "edges, and with a 32-edge reference (within about 0.6 % of the circular cone) on a "
            "pool: the union of the top few candidates by each criterion under the planner's "
            "scores and the 16-edge pyramid. `top1_changed` says whether the best candidate "
            "differs from the planner's own (8 edges, phase 0); `base_top1_place` is where the "
            "planner's best lands "
            "(0 = still best); Kendall's tau and Spearman's rho compare the rank positions. "
            "`top1_picks` gives, per task and criterion, the planner's best, the reference's "
            "best and the best after re-scoring the planner's finalists with 16 edges "
            "(taskgrasp.planning.finalists.rescore_finalists). Epsilon changes are relative to "
            "each candidate's own epsilon (large for near-zero epsilons) and to the task's best. "
            "The regret columns say what a pick loses against the reference's best, judged by "
            "the reference (relative epsilon, Q(k0) difference, relative k_min); a reference gap "
            "below ~0.6 % is a tie the reference itself cannot resolve."
        ),
        tables=(
            ("tables/summary.csv", "Per variant and criterion over the tasks (SIMULATED)"),
            ("tables/top1_picks.csv", "Best candidate: planner, reference, 16-edge finalists"),
            ("tables/epsilon_change.csv", "Epsilon change per task and cone"),
            ("tables/notes.csv", "Skipped tasks and grasp-type fallbacks"),
        ),
        figures=(
            (
                "figures/epsilon_by_cone.png",
                "Epsilon of the pool candidates: 8-edge pyramid at every orientation (bar), 16 "
                "edges, 32-edge reference (SIMULATED)",
            ),
        ),
        metrics=(
            ("tasks", "tasks studied"),
            ("base_reproduced_max_abs_diff", "re-scoring reproduces the planner (max |diff|)"),
            ("phase.max_eps_change_of_best", "largest epsilon change by orientation / best eps"),
            ("phase.median_rel_eps_change", "median relative epsilon change by orientation"),
            ("epsilon.base_top1_is_reference_top1", "tasks: planner's epsilon-best = reference's"),
            (
                "epsilon.finalists_top1_is_reference_top1",
                "tasks: 16-edge finalists' epsilon-best = reference's",
            ),
            (
                "coverage.base_top1_is_reference_top1",
                "tasks: planner's coverage-best = reference's",
            ),
            (
                "coverage.finalists_top1_is_reference_top1",
                "tasks: 16-edge finalists' coverage-best = reference's",
            ),
            ("seconds.total", "run time, s"),
        ),
    ),
)
