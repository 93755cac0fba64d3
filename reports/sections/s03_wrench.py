"""Report sections of the grasp wrench space and quality metrics (issue #3)."""

from __future__ import annotations

from reports.sections import Section

SECTIONS = (
    Section(
        experiment="coverage_curves",
        title="Task wrench coverage Q(k): the scenarios of Fig. 18",
        text=(
            "Q(G, k) = share of the task wrenches inside k times the unit grasp wrench space "
            "(eq. 4.9), for every k at once from the sorted gauges, with k_m the smallest k "
            "that covers all of them (eq. 4.7). As in the dissertation's Fig. 18, the curves of "
            "two grasps can dominate, or cross, so the choice of k matters. The two wrench "
            "spaces and the task wrenches are synthetic (boxes in wrench space, so each case has "
            "a closed form), not the dissertation's data."
        ),
        tables=(("tables/coverage_by_k.csv", "Q(k) on a grid of k, and k_m, per grasp"),),
        figures=(("figures/figure18_coverage_curves.png", "Q(k) of two grasps (cf. Fig. 18)"),),
    ),
    Section(
        experiment="benchmark_wrench",
        title="Benchmark: grasp wrench space evaluation",
        text=(
            "Per grasp (3, 4, 6, 10 contacts, 8-edge cones) and 1,000 / 10,000 task wrenches: "
            "our full evaluation (hull, signed epsilon, volume, the whole coverage curve) "
            "against the bare scipy.spatial.ConvexHull call on the same points (scipy's default "
            "options, and the faster qhull options our hull uses) and a per-wrench linprog "
            "membership test (timed on 200 wrenches and extrapolated); the coverage curve of "
            "10,000 wrenches against about 1,000 facets; batch evaluation of 1,000 grasps on 2 "
            "workers against 1. Goals: within 1.2x of the bare hull at 1,000 wrenches, curve "
            "under 20 ms, batch >= 1.7x. Timings are medians on a shared 2-core machine."
        ),
        tables=(
            ("tables/evaluation.csv", "Full evaluation vs bare qhull vs LP (seconds)"),
            ("tables/coverage_curve.csv", "Coverage curve, 10,000 wrenches"),
            ("tables/batch.csv", "Batch of 1,000 grasps, 2 workers vs 1"),
        ),
        metrics=(
            ("max_ratio_eval_vs_hull_1k", "evaluation / default bare hull, 1,000 wrenches (max)"),
            ("max_ratio_eval_vs_hull_fast_1k", "evaluation / same-option hull, 1,000 wrenches"),
            ("coverage_curve_ms", "coverage curve, ms"),
            ("batch_speedup_threads", "batch speed-up, 2 threads"),
        ),
    ),
)
