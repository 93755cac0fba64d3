"""Task models: distribution study of simulated task wrench clusters (dissertation 3.3, Figs.
13-15) and their force/torque clusters (Figs. 10, 19-21 style).

taskgrasp run task_models [sampling.n=2000] [sampling.method=kde]
"""

from __future__ import annotations

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig

from experiments._tracking import tracked_run
from taskgrasp import paths
from taskgrasp.data.store import DatasetStore
from taskgrasp.tasks.distribution import distribution_study
from taskgrasp.tasks.sampling import downsample, kde_sample
from taskgrasp.tasks.twc import twc_arrays
from taskgrasp.viz.tasks import plot_qq, plot_wrench_clusters

#: The dissertation's k for its task figures (eq. 4.10: k0 = min(max ||f||, f_max)), i.e. the
#: largest task force magnitude of its demonstrations, N (section 4.3, Figs. 19-21).
PUBLISHED_K = {"pencil_writing": 2.6, "knife_cutting": 8.04, "knife_spreading": 3.25,
               "hammer_strike": 20.0}  # fmt: skip


@hydra.main(config_path="../conf", config_name="experiment/task_models", version_base="1.3")
def main(cfg: DictConfig) -> None:
    with tracked_run(cfg) as run:
        store = DatasetStore(paths.datasets_root())
        manifest = run.use_dataset(store, cfg.dataset)
        table = store.load(manifest.ref)
        source = manifest.provenance.source
        rng = np.random.default_rng(cfg.sampling.seed)
        tasks = list(dict.fromkeys(table["task"].to_pylist()))
        clusters, summary, studies = {}, [], []
        for task in tasks:
            w = twc_arrays(table, task)
            sample = (
                kde_sample(w, cfg.sampling.n, rng)
                if cfg.sampling.method == "kde"
                else downsample(w, cfg.sampling.n, rng)
            )
            clusters[task] = sample
            study = distribution_study(sample, task)
            studies.append(study)
            fmag = np.linalg.norm(w[:, :3], axis=1)
            summary.append(
                dict(task=task, source=source, records=len(w), sampled=len(sample),
                     mean_force_n=float(fmag.mean()), max_force_n=float(fmag.max()),
                     max_torque_nm=float(np.linalg.norm(w[:, 3:], axis=1).max()),
                     dissertation_k_n=PUBLISHED_K.get(task, np.nan))
            )  # fmt: skip
        study = pd.concat(studies, ignore_index=True)
        wide = study.pivot_table(
            index=["task", "component"], columns="distribution", values=["ppcc", "ks"]
        )
        wide.columns = [f"{a}_{b}" for a, b in wide.columns]
        wide = wide.reset_index()
        wide["source"] = source
        wide["dissertation"] = "neither uniform nor normal (Fig. 15, qualitative)"
        summary = pd.DataFrame(summary)
        run.log_table(summary, "task_wrench_summary")
        run.log_table(wide, "distribution_study")
        metrics = {"tasks": len(tasks), "records": table.num_rows}
        for dist in ("uniform", "normal"):
            sub = study[study.distribution == dist]
            metrics[f"median_ppcc_{dist}"] = float(np.nanmedian(sub.ppcc))
            metrics[f"median_ks_{dist}"] = float(np.nanmedian(sub.ks))
        run.log_metrics(metrics)
        run.log_figure(plot_wrench_clusters(clusters, source_label=source), "task_wrench_clusters")
        run.log_figure(plot_qq(clusters, components=("fx", "fy", "fz"), source_label=source),
                       "qq_forces")  # fmt: skip
        run.log_figure(plot_qq(clusters, components=("tx", "ty", "tz"), source_label=source),
                       "qq_torques")  # fmt: skip
        print(summary.to_string(index=False, float_format="%.3f"))
        print(wide.drop(columns=["dissertation"]).to_string(index=False, float_format="%.3f"))
        print(f"{manifest.ref} ({source}): logged to run {run.run_id}")


if __name__ == "__main__":
    main()
