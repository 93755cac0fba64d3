"""Task wrench coverage Q(k) of two grasps, the three scenarios of dissertation Fig. 18.

    taskgrasp run coverage_curves [coverage.k_grid=[1,2,3]]

Logs the figure, a table of Q(k) on a grid of k with each grasp's k_m (eq. 4.7), and where
the curves cross. The wrench spaces are synthetic boxes (see taskgrasp/viz/coverage.py).
"""

from __future__ import annotations

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig

from experiments._tracking import tracked_run
from taskgrasp.viz.coverage import FIG18_TITLES, figure18_scenarios, plot_figure18


@hydra.main(config_path="../conf", config_name="experiment/coverage_curves", version_base="1.3")
def main(cfg: DictConfig) -> None:
    with tracked_run(cfg) as run:
        run.label_source("synthetic")
        scenarios = figure18_scenarios(seed=cfg.seed)
        k_grid = np.asarray(cfg.coverage.k_grid, dtype=float)
        rows = []
        for name, curves in scenarios.items():
            for grasp, curve in curves.items():
                row = {
                    "scenario": FIG18_TITLES[name].replace("$", ""),
                    "grasp": grasp,
                    "k_m": curve.k_min,
                }
                row.update({f"Q(k={k:g})": q for k, q in zip(k_grid, curve(k_grid), strict=True)})
                rows.append(row)
            dense = np.linspace(1e-3, 1.2 * max(c.k_min for c in curves.values()), 2001)
            diff = curves["G1"](dense) - curves["G2"](dense)
            sign_changes = np.flatnonzero(np.diff(np.sign(diff[diff != 0])))
            run.log_metrics(
                {
                    f"{name}_k_m_G1": curves["G1"].k_min,
                    f"{name}_k_m_G2": curves["G2"].k_min,
                    f"{name}_crossings": len(sign_changes),
                }
            )
        table = pd.DataFrame(rows)
        run.log_table(table, "coverage_by_k")
        run.log_figure(plot_figure18(seed=cfg.seed), "figure18_coverage_curves")
        print(table.to_string(index=False, float_format="%.3f"))


if __name__ == "__main__":
    main()
