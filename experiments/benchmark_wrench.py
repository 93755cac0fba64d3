"""Benchmark of the wrench-space evaluation against qhull alone and a per-wrench LP.

    taskgrasp run benchmark_wrench [benchmark.quick=true]

Prints and logs, side by side in one run: for grasps of 3, 4, 6 and 10 contacts (8-edge cones)
and 1,000 / 10,000 task wrenches, our full evaluation (hull + epsilon + volume + coverage
curve) against the bare ``scipy.spatial.ConvexHull`` call on the same points and a per-wrench
``linprog`` membership test; the coverage curve of 10,000 wrenches against ~1,000 facets; and
batch evaluation of 1,000 grasps on 2 workers against one. Goals (issue #3): evaluation within
1.2x of the bare hull for 1,000 wrenches; the curve under 20 ms; batch >= 1.7x.
"""

from __future__ import annotations

import hydra
import pandas as pd
from omegaconf import DictConfig

from experiments._tracking import tracked_run
from taskgrasp.wrench.benchmark import run_all

EVALUATION_COLUMNS = [
    "n_contacts",
    "n_wrenches",
    "n_facets",
    "t_hull_s",
    "t_hull_fast_s",
    "t_eval_s",
    "ratio_eval_vs_hull",
    "ratio_eval_vs_hull_fast",
    "t_lp_s",
    "lp_subsampled",
    "lp_agreement",
    "ratio_lp_vs_eval",
]


@hydra.main(config_path="../conf", config_name="experiment/benchmark_wrench", version_base="1.3")
def main(cfg: DictConfig) -> None:
    with tracked_run(cfg) as run:
        results = run_all(seed=cfg.seed, quick=cfg.benchmark.quick)
        evaluation = pd.DataFrame(results["evaluation"])
        curve = pd.DataFrame(results["coverage_curve"])
        batch = pd.DataFrame(results["batch"])
        run.log_table(evaluation[EVALUATION_COLUMNS], "evaluation")
        run.log_table(curve, "coverage_curve")
        run.log_table(batch, "batch")
        small = evaluation[evaluation["n_wrenches"] == evaluation["n_wrenches"].min()]
        threads = batch[batch["backend"] == "threads"].iloc[0]
        metrics = {
            "max_ratio_eval_vs_hull_1k": small["ratio_eval_vs_hull"].max(),
            "max_ratio_eval_vs_hull_fast_1k": small["ratio_eval_vs_hull_fast"].max(),
            "min_ratio_lp_vs_eval": evaluation["ratio_lp_vs_eval"].min(),
            "coverage_curve_ms": 1e3 * curve["t_curve_s"].iloc[0],
            "coverage_curve_facets": curve["n_facets"].iloc[0],
            "batch_speedup_threads": threads["speedup"],
            "batch_identical": float(batch["identical"].all()),
        }
        run.log_metrics(metrics)
        with pd.option_context("display.width", 200, "display.max_columns", 30):
            print(evaluation[EVALUATION_COLUMNS].to_string(index=False, float_format="%.4g"))
            print(curve.to_string(index=False, float_format="%.4g"))
            print(batch.to_string(index=False, float_format="%.4g"))
        print(
            "evaluation / bare hull (1,000 wrenches): <= "
            f"{metrics['max_ratio_eval_vs_hull_1k']:.2f}x (goal 1.2x; vs a hull with our qhull "
            "options "
            f"{metrics['max_ratio_eval_vs_hull_fast_1k']:.2f}x); coverage curve "
            f"{metrics['coverage_curve_ms']:.1f} ms for {int(metrics['coverage_curve_facets'])} "
            f"facets (goal 20 ms); batch on 2 threads {metrics['batch_speedup_threads']:.2f}x "
            "(goal 1.7x)"
            + ("  [quick: sizes too small to mean anything]" if cfg.benchmark.quick else "")
        )


if __name__ == "__main__":
    main()
