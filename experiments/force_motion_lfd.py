"""Force + motion learning from demonstration (dissertation 3.1.3, Fig. 9).

taskgrasp run force_motion_lfd [demos.n=5] [gmm.k=4] [gmm.features='[time,x,z,grip]']

SIMULATED data: pick-and-place demonstrations in pybullet (motion and load from the physics)
with a modelled grip force (taskgrasp.tasks.pick_place); not the dissertation's camera-based
fingertip-force recordings.
"""

from __future__ import annotations

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig
from scipy.special import logsumexp

from experiments._tracking import tracked_run
from taskgrasp.tasks.lfd import fit_gmm, gmr
from taskgrasp.tasks.pick_place import PHASES, pick_place_demos
from taskgrasp.viz.lfd import plot_gmm_gmr

UNITS = {"time": "s", "x": "m", "y": "m", "z": "m", "grip": "N", "load_x": "N",
         "load_y": "N", "load_z": "N"}  # fmt: skip
LABELS = {"z": "height z (m)", "x": "x (m)", "y": "y (m)", "grip": "grip force (N)",
          "load_x": "load Fx (N)", "load_y": "load Fy (N)", "load_z": "load Fz (N)"}  # fmt: skip


def _check_features(names) -> None:
    unknown = [n for n in names if n not in UNITS]
    if unknown or not names or names[0] != "time" or len(names) < 2:
        raise SystemExit(
            f"taskgrasp: error: gmm.features {list(names)}: the first must be 'time' and the "
            f"others from {sorted(set(UNITS) - {'time'})}; unknown {unknown}"
        )


def _features(demo, names) -> np.ndarray:
    cols = {"time": demo.time, "x": demo.position[:, 0], "y": demo.position[:, 1],
            "z": demo.position[:, 2], "grip": demo.grip_force, "load_x": demo.load_force[:, 0],
            "load_y": demo.load_force[:, 1], "load_z": demo.load_force[:, 2]}  # fmt: skip
    return np.column_stack([cols[n] for n in names])


@hydra.main(config_path="../conf", config_name="experiment/force_motion_lfd", version_base="1.3")
def main(cfg: DictConfig) -> None:
    names = list(cfg.gmm.features)
    _check_features(names)  # before a run is opened
    with tracked_run(cfg) as run:
        run.label_source("simulated")
        demos = pick_place_demos(cfg.demos.n, np.random.default_rng(cfg.demos.seed),
                                 tool_name=cfg.demos.tool, dt=cfg.demos.dt, mu=cfg.demos.mu,
                                 margin=cfg.demos.margin, preload=cfg.demos.preload)  # fmt: skip
        data = [_features(d, names) for d in demos]
        X = np.concatenate(data)
        phase = np.concatenate([d.phase for d in demos])
        gmm = fit_gmm(
            X,
            cfg.gmm.k,
            seed=cfg.gmm.seed,
            columns=tuple(names),
            init=cfg.gmm.init,
            n_init=cfg.gmm.n_init,
            reg_covar=cfg.gmm.reg_covar,
        )
        t = np.linspace(X[:, 0].min(), X[:, 0].max(), cfg.gmr.points)
        mean, cov, h = gmr(gmm, t)

        # components (sorted by mean time) vs the ground-truth stages of the demonstrations
        assigned = gmm.responsibilities(X).argmax(1)
        comp_rows = []
        for k in range(len(gmm.weights)):
            mine = phase[assigned == k]
            top = np.bincount(mine, minlength=len(PHASES)).argmax() if len(mine) else -1
            row = {"component": k + 1, "weight": gmm.weights[k],
                   "stage_by_time_order": PHASES[k] if cfg.gmm.k == len(PHASES) else "",
                   "majority_true_stage": PHASES[top] if top >= 0 else "",
                   "purity": float(np.mean(mine == top)) if len(mine) else np.nan,
                   "records": int(len(mine))}  # fmt: skip
            for j, n in enumerate(names):
                row[f"mean_{n}_{UNITS[n]}"] = gmm.means[k, j]
                row[f"sd_{n}_{UNITS[n]}"] = np.sqrt(gmm.covariances[k, j, j])
            row["source"] = "simulated"
            comp_rows.append(row)
        components = pd.DataFrame(comp_rows)
        profile = pd.DataFrame({"time_s": t})
        for i, n in enumerate(names[1:]):
            profile[f"{n}_mean_{UNITS[n]}"] = mean[:, i]
            profile[f"{n}_sd_{UNITS[n]}"] = np.sqrt(cov[:, i, i])
        profile["source"] = "simulated"

        # how well the GMR mean reproduces each demonstration (RMS over its records)
        rms = {}
        for i, n in enumerate(names[1:]):
            err = [np.interp(d[:, 0], t, mean[:, i]) - d[:, i + 1] for d in data]
            rms[f"gmr_rms_{n}"] = float(np.sqrt(np.mean(np.concatenate(err) ** 2)))
        metrics = {"demonstrations": len(demos), "records": len(X), "components": cfg.gmm.k,
                   "stage_agreement": float(np.mean(assigned == phase))
                   if cfg.gmm.k == len(PHASES) else np.nan,
                   "mean_log_likelihood": float(logsumexp(_joint_logpdf(gmm, X), axis=1).mean()),
                   **rms}  # fmt: skip
        run.log_table(components, "gmm_components")
        # the figure uses every point; the table a readable subset
        every = max(1, len(profile) // max(1, cfg.gmr.table_rows - 1))
        run.log_table(profile.iloc[::every], "gmr_profile")
        run.log_metrics(metrics)
        outs = names[1:]
        fig = plot_gmm_gmr(data, gmm, t, mean, cov, outputs=outs,
                           labels=[LABELS[n] for n in outs],
                           phase_names=[f"k{r['component']} ({r['majority_true_stage']})"
                                        for r in comp_rows],
                           source_label="SIMULATED")  # fmt: skip
        run.log_figure(fig, "gmm_gmr")
        with pd.option_context("display.width", 200):
            print(components.to_string(index=False, float_format="%.3f"))
        print({k: round(v, 4) for k, v in metrics.items()})
        print(f"force_motion_lfd (simulated, {len(demos)} demos): logged to run {run.run_id}")


def _joint_logpdf(gmm, X) -> np.ndarray:
    from scipy.stats import multivariate_normal

    return np.column_stack([
        np.log(w) + multivariate_normal(mu, S).logpdf(X)
        for w, mu, S in zip(gmm.weights, gmm.means, gmm.covariances, strict=True)
    ])  # fmt: skip


if __name__ == "__main__":
    main()
