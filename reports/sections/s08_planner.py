"""Report sections of issue 8 (task-based grasp planner): the planner benchmark and the
comparison with the GraspIt!-style baseline."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="benchmark_planner",
        title="Benchmark: the tote-tool thumb-constrained search end to end",
        text=(
            "SIMULATED grasps on SYNTHETIC thumb labels (authored by taskgrasp, not the "
            "dissertation's participants). The dissertation's scale example (section 6.3.2): "
            "the tote tool's 161 handle labels x about 250 candidates at 5-degree steps = "
            "40,250 candidates. Ours: 161 labelled points + the demonstrated pose = 162 labels "
            "x 13 pitches x 19 thumb flexions (247) x one thumb direction = 40,014 candidates, "
            "Barrett hand, power type, on 2 processes. Each candidate: wrist from the thumb "
            "pose, palm snapped to contact within its pitch cell, autograsp, contacts, palm "
            "rule, L1 epsilon (mu 0.9, 8 edges); every scored grasp is then priced for task "
            "coverage Q(G, k0). The tote tool has no demonstrated task in our twc dataset, so "
            "the task wrench set is stated here: the tool's own weight m g in any orientation "
            "(200 directions, no torque about the COM, k0 = min(m g, 20 N)), SYNTHETIC; its "
            "time is part of the total. The dissertation publishes no planner timing (the goal "
            "of issue #8 is under 2 minutes). Side by side in the same run: the coarse-to-fine "
            "optimiser on the same problem (evaluations, evaluations to its best, whether its "
            "best is the grid's best cell, epsilon ratio), and on a subset of labels the grid "
            "on 1 vs 2 processes (speed-up; evaluations must be identical) and our planner's "
            "rate against a plain loop of the issue-4 evaluate_candidate over the same poses "
            "(the planner also snaps the palm and applies the type rule). Timings come from a "
            "shared 2-core machine and are noisy."
        ),
        tables=(
            ("tables/planner_runs.csv", "Planner runs (SIMULATED grasps, SYNTHETIC labels)"),
            ("tables/dissertation_context.csv", "Candidates: the dissertation vs ours"),
        ),
        metrics=(
            ("grid_candidates", "grid candidates (dissertation: 40,250)"),
            ("grid_seconds", "grid seconds, 2 processes, coverage included (goal < 120)"),
            ("grid_candidates_per_s", "grid candidates/s"),
            ("grid_evaluations_to_best", "grid evaluations to its best"),
            ("grid_best_epsilon", "grid best epsilon (SIMULATED)"),
            ("grid_best_coverage", "coverage of the grid's best vs the weight task"),
            ("grid_max_coverage", "largest coverage of any grid grasp vs the weight task"),
            ("refine_candidates", "coarse-to-fine evaluations"),
            ("refine_evaluations_to_best", "coarse-to-fine evaluations to its best"),
            ("refine_found_grid_best", "coarse-to-fine found the grid's best (1 = yes)"),
            ("refine_epsilon_ratio", "coarse-to-fine best epsilon / grid best"),
            ("peer_speedup", "2 processes / 1 on the subset (pool start-up included)"),
            ("grid_rate_vs_1proc", "full grid rate on 2 processes / subset rate on 1"),
            ("peer_identical", "2 processes give identical evaluations (1 = yes)"),
            ("peer_rate_vs_plain_loop", "planner rate / plain evaluate_candidate loop"),
            ("peer_snap_share", "share of a plan outside the Evaluator (palm snap, search)"),
        ),
    ),
    Section(
        experiment="planner_comparison",
        title="Thumb-constrained planner vs GraspIt!-style annealing on the Table 4 objects",
        text=(
            "SIMULATED grasps on taskgrasp's procedural Table 4 objects (19 distinct; Bucket "
            "is listed twice in the dissertation) with SYNTHETIC thumb labels. For each "
            "object and hand: the best grasp of the thumb-constrained planner (coarse-to-fine"
            " over the thumb grid, with the object's grasp type from the config: power for "
            "handles and bottles, precision for the bowl, headphones and onion, precision "
            "sphere for the bulb, lateral pinch for the spoon) and of the unconstrained "
            "GraspIt!-style simulated annealing (no thumb, no type) with as many evaluations "
            "as the thumb plan spent on the object (one per candidate, whatever its outcome);"
            " both ranked by coverage where the object has a twc task (mug, hammer, "
            "screwdriver, light bulb), else by epsilon. The default run is reduced (six "
            "labels per object for Barrett, three for Shadow, four Shadow objects); the "
            "config gives the full scale. The dissertation's human survey (13 participants, "
            "Fig. 46-47) preferred its planner's grasps 92.31% vs 5.77% of GraspIt!'s "
            "(Barrett) and 85.77% vs 10.38% (Shadow). We have no survey: our columns are "
            "measurable PROXIES of what the participants judged: thumb_label_mm (thumb tip to"
            " the nearest label point), type_match (palm contact exactly when the requested "
            "type needs one), demo_mm / demo_axis_deg (thumb tip to the demonstrated thumb "
            "pose, thumb axis to its direction), thumb_place_mm (the thumb's fingertip "
            "contact to the nearest label, else its tip frame) and human_like (type matches "
            "and thumb_place_mm <= 10 mm), whose share stands beside the survey's rate. The "
            "constrained planner puts the thumb on a label by construction, so its proxy "
            "share is expected to be high; the proxies show how often the baseline lands on "
            "human-like grasps by chance. Seconds to the best are estimated as seconds x "
            "evaluations to the best / evaluations; objects ran two at a time on a shared "
            "2-core machine."
        ),
        tables=(
            ("tables/summary.csv", "Per hand and planner (SIMULATED; survey column: dissertation)"),
            ("tables/plans.csv", "Every plan (SIMULATED grasps, SYNTHETIC labels)"),
        ),
        figures=(
            ("figures/best_grasps_barrett.png", "Fig. 45-style: Barrett, thumb (left) vs SA"),
            ("figures/best_grasps_shadow.png", "Fig. 45-style: Shadow, thumb (left) vs SA"),
        ),
        metrics=(
            ("barrett_thumb_human_like_pct", "Barrett thumb planner, human-like proxy % (92.31)"),
            ("barrett_sa_human_like_pct", "Barrett SA, human-like proxy % (GraspIt!: 5.77)"),
            ("shadow_thumb_human_like_pct", "Shadow thumb planner, human-like proxy % (85.77)"),
            ("shadow_sa_human_like_pct", "Shadow SA, human-like proxy % (GraspIt!: 10.38)"),
            ("barrett_thumb_epsilon_median", "Barrett thumb planner, median epsilon"),
            ("barrett_sa_epsilon_median", "Barrett SA, median epsilon"),
            ("shadow_thumb_epsilon_median", "Shadow thumb planner, median epsilon"),
            ("shadow_sa_epsilon_median", "Shadow SA, median epsilon"),
            ("seconds_total", "seconds, all plans"),
        ),
    ),
)
