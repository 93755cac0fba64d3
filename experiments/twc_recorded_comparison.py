"""Recorded vs simulated task wrench clusters for one task (dissertation 3.3, Figs. 13-14).

taskgrasp run twc_recorded_comparison [task=...] [recorded.dataset='{name: my_ft, version: 1.0.0}']

By default the "recorded" side is the SYNTHESISED sensor recording shipped in
data/synthesised_ft_recording/ (not a real recording), imported into the dataset store with
provenance source ``synthetic``; every table and figure carries that label.
"""

from __future__ import annotations

import hydra
import numpy as np
import pandas as pd
import pyarrow.compute as pc
from omegaconf import DictConfig, OmegaConf

from experiments._tracking import tracked_run
from taskgrasp import paths
from taskgrasp.data.refs import Version
from taskgrasp.data.store import DatasetStore
from taskgrasp.tasks.compare import compare_clusters
from taskgrasp.tasks.ft_import import FtCsvOptions, write_ft_dataset
from taskgrasp.tasks.sampling import downsample
from taskgrasp.tasks.twc import twc_arrays
from taskgrasp.viz.ft_compare import plot_force_traces, plot_qq_two_sample


def _recorded_ref(store: DatasetStore, cfg) -> dict:
    """``{name, version}`` of the recorded side, importing ``recorded.csv`` once if needed."""
    rec = cfg.recorded
    if rec.dataset is not None:
        return {"name": rec.dataset.name, "version": str(rec.dataset.version)}
    csv = paths.project_root() / rec.csv
    if not csv.is_file():
        raise SystemExit(f"taskgrasp: error: recorded.csv {csv} does not exist; give a F/T CSV "
                         "or recorded.dataset={name: ..., version: ...}")  # fmt: skip
    if Version.parse(str(rec.version)) in store.versions(rec.name):
        made_from = store.manifest(f"{rec.name}@{rec.version}").provenance.config.get("csv")
        if made_from != str(csv.resolve()):
            raise SystemExit(
                f"taskgrasp: error: {rec.name}@{rec.version} was imported from {made_from}, not "
                f"{csv}; choose another recorded.name or recorded.version"
            )
    else:
        options = FtCsvOptions(task=cfg.recorded.task or cfg.task,
                               **OmegaConf.to_container(rec["import"], resolve=True))  # fmt: skip
        card = csv.parent / "README.md"  # the recording's description becomes the dataset card
        manifest, _ = write_ft_dataset(
            store, rec.name, str(rec.version), csv, options, source=rec.source,
            code_commit=paths.code_commit(),
            card=card.read_text(encoding="utf-8") if card.is_file() else None,
        )  # fmt: skip
        print(f"imported {csv.name} as {manifest.ref} (source {manifest.provenance.source})")
    return {"name": rec.name, "version": str(rec.version)}


def _first_trial(table, task):
    t = table.filter(pc.equal(table["task"], task))
    first = pc.and_(pc.equal(t["demonstrator"], t["demonstrator"][0]),
                    pc.equal(t["trial"], t["trial"][0]))  # fmt: skip
    t = t.filter(first)
    return t["time_s"].to_numpy(), twc_arrays(t)


@hydra.main(config_path="../conf", config_name="experiment/twc_recorded_comparison",
            version_base="1.3")  # fmt: skip
def main(cfg: DictConfig) -> None:
    with tracked_run(cfg) as run:
        store = DatasetStore(paths.datasets_root())
        sim_m = run.use_dataset(store, cfg.simulated)
        rec_m = run.use_dataset(store, OmegaConf.create(_recorded_ref(store, cfg)))
        rec_task = cfg.recorded.task or cfg.task
        sim_src, rec_src = sim_m.provenance.source, rec_m.provenance.source
        rec_label = (
            "SYNTHESISED F/T recording" if rec_src == "synthetic" else f"{rec_src.upper()} F/T"
        )
        labels = (f"{sim_src.upper()} twc", rec_label)
        sim_t, rec_t = store.load(sim_m.ref), store.load(rec_m.ref)
        rng = np.random.default_rng(cfg.sampling.seed)
        a = downsample(twc_arrays(sim_t, cfg.task, cfg.column), cfg.sampling.n, rng)
        b = downsample(twc_arrays(rec_t, rec_task, cfg.column), cfg.sampling.n, rng)
        table = compare_clusters(a, b, labels=("simulated", "recorded"))
        table.insert(0, "task", cfg.task)
        table["simulated_source"], table["recorded_source"] = sim_src, rec_src
        ks = dict(zip(table.component, table.ks, strict=True))
        run.log_table(table, "twc_comparison")
        run.log_metrics({"records_simulated": sim_t.num_rows, "records_recorded": rec_t.num_rows,
                         "max_ks_force": float(table.ks[:3].max()),
                         "min_qq_r_force": float(table.qq_r[:3].min()),
                         "max_ks_torque": float(table.ks[3:].max()),
                         **{f"ks_{c}": v for c, v in ks.items()}})  # fmt: skip
        run.log_figure(plot_qq_two_sample(a, b, labels, ks, cfg.task), "qq_recorded_vs_simulated")
        traces = {
            labels[0]: _first_trial(sim_t, cfg.task),
            labels[1]: _first_trial(rec_t, rec_task),
        }
        run.log_figure(plot_force_traces(traces, cfg.task), "force_traces")
        caveat = (
            " - a SYNTHESISED sensor recording, not a real one" if rec_src == "synthetic" else ""
        )
        run.log_text(
            f"simulated: {sim_m.ref} (source {sim_src}); recorded side: {rec_m.ref} (source "
            f"{rec_src}){caveat}.\n",
            "notes/data.md",
        )
        with pd.option_context("display.width", 200):
            print(table.to_string(index=False, float_format="%.3f"))
        print(f"{sim_m.ref} ({sim_src}) vs {rec_m.ref} ({rec_src}): logged to run {run.run_id}")


if __name__ == "__main__":
    main()
