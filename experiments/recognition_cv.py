"""Grasp-type recognition cross-validation: Table 2, Fig. 43, Fig. 33, confusion matrices.

taskgrasp run recognition_cv [recognition.protocols=[...]] [recognition.methods=[...]]
                             [selection.enabled=true] [dataset.name=... dataset.version=...]

One run evaluates every protocol x method listed under ``recognition`` (a loop) and logs each
combination's metrics (``<protocol>.<method>.accuracy``, ``.ci_low``, ``.ci_high``,
``.seconds``) plus the tables and figures over all of them, so one run holds a complete
Table 2. A Hydra sweep over ``recognition.protocols`` / ``recognition.methods`` gives one child
run per combination instead (each logs its own metrics and its part of the tables).
"""

from __future__ import annotations

import time
import zlib

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from experiments._tracking import tracked_run
from taskgrasp import paths
from taskgrasp.data.store import DatasetStore
from taskgrasp.recognition.classifiers import TrajectoryLPP, build_method
from taskgrasp.recognition.preprocessing import resample_set
from taskgrasp.recognition.protocols import CVResult, Protocol, evaluate
from taskgrasp.recognition.selection import Candidate, nested_cv
from taskgrasp.recognition.trajectories import TrajectorySet, trajectories_from_table
from taskgrasp.recognition.type_mapping import type_mapping_table
from taskgrasp.viz.recognition import plot_confusions, plot_embedding_3d, plot_per_type_rates


def _rng(seed: int, name: str) -> np.random.Generator:
    """A generator per protocol, so a protocol's splits do not depend on which others run."""
    return np.random.default_rng([seed, zlib.crc32(name.encode())])


def _params(method_cfg: DictConfig, tset: TrajectorySet) -> dict:
    params = OmegaConf.to_container(method_cfg.params, resolve=True)
    prep = params.get("preprocess", False)
    if prep:
        params["preprocess"] = {**(prep if isinstance(prep, dict) else {}),
                                "channel_names": list(tset.channels)}  # fmt: skip
    return params


def _cell(acc: dict) -> str:
    return f"{100 * acc['accuracy']:.1f}% [{100 * acc['ci_low']:.1f}, {100 * acc['ci_high']:.1f}]"


def _published(value) -> str:
    return "-" if value is None else f"{100 * value:.0f}%"


def table2(results: dict[tuple[str, str], CVResult], cfg: DictConfig, source: str) -> pd.DataFrame:
    """Table 2 layout: one row per protocol, ours (with Wilson 95 % CI) beside the dissertation."""
    rec = cfg.recognition
    rows = []
    for pname in rec.protocols:
        ours = {m: results[(pname, m)].accuracy() for m in rec.methods if (pname, m) in results}
        if not ours:
            continue
        published = cfg.published.get(pname) or {}
        row = {"protocol": cfg.protocols[pname].description, "data": source}
        for m in rec.methods:
            if m in ours:
                row[f"ours: {cfg.methods[m].label}"] = _cell(ours[m])
        row["dissertation: our approach (trajectories)"] = _published(published.get("trajectory"))
        row["dissertation: LDA approach (final pose)"] = _published(published.get("final_pose"))
        if rec.trajectory_method in ours and rec.baseline_method in ours:
            margin = ours[rec.trajectory_method]["accuracy"] - ours[rec.baseline_method]["accuracy"]
            row["ours: trajectory - baseline (points)"] = f"{100 * margin:+.1f}"
        rows.append(row)
    return pd.DataFrame(rows)


def _scores_table(results: dict[tuple[str, str], CVResult]) -> pd.DataFrame:
    rows = []
    for (pname, mname), res in results.items():
        acc = res.accuracy()
        rows.append({"protocol": pname, "method": mname, **acc, "folds": len(res.splits),
                     "seconds": res.seconds})  # fmt: skip
    return pd.DataFrame(rows)


def _per_type_table(results: dict[tuple[str, str], CVResult]) -> pd.DataFrame:
    frames = []
    for (pname, mname), res in results.items():
        frame = res.per_type().reset_index().rename(columns={"class": "grasp_type"})
        frames.append(frame.assign(protocol=pname, method=mname))
    columns = ["protocol", "method", "grasp_type", "n", "rate", "ci_low", "ci_high"]
    return pd.concat(frames, ignore_index=True)[columns] if frames else pd.DataFrame()


def _dropped_table(results: dict[tuple[str, str], CVResult], cfg: DictConfig) -> pd.DataFrame:
    rows = []
    for (pname, mname), res in results.items():
        if not res.dropped.empty:
            summary = res.dropped.groupby(["channel", "reason"]).size().reset_index(name="folds")
            rows.append(summary.assign(protocol=pname, method=mname))
        else:
            prep = OmegaConf.select(cfg.methods[mname], "params.preprocess")
            reason = "no channel dropped" if prep else "preprocessing off for this method"
            rows.append(
                pd.DataFrame(
                    [
                        {
                            "channel": "-",
                            "reason": reason,
                            "folds": len(res.splits),
                            "protocol": pname,
                            "method": mname,
                        }
                    ]
                )  # fmt: skip
            )
    return pd.concat(rows, ignore_index=True)[["protocol", "method", "channel", "reason", "folds"]]


@hydra.main(config_path="../conf", config_name="experiment/recognition_cv", version_base="1.3")
def main(cfg: DictConfig) -> None:
    start = time.perf_counter()
    with tracked_run(cfg) as run:
        store = DatasetStore(paths.datasets_root())
        manifest = run.use_dataset(store, cfg.dataset)
        source = manifest.provenance.source
        rec = cfg.recognition
        tset = trajectories_from_table(store.load(manifest.ref), label_column=rec.label_column)
        if rec.resample_hz:
            tset = resample_set(tset, float(rec.resample_hz))
        print(f"{manifest.ref} ({source}): {len(tset)} trajectories, {tset.n_frames} frames, "
              f"{len(np.unique(tset.y))} classes")  # fmt: skip

        results: dict[tuple[str, str], CVResult] = {}
        notes = []
        for pname in rec.protocols:
            protocol = Protocol(**OmegaConf.to_container(cfg.protocols[pname], resolve=True))
            try:
                splits = protocol.splits(tset, _rng(cfg.seed, pname))
            except ValueError as err:  # e.g. no sessions in these data: no score, a reason
                notes.append(f"- {pname}: not evaluated: {err}")
                print(notes[-1])
                continue
            for mname in rec.methods:
                pipe = build_method(cfg.methods[mname].method, **_params(cfg.methods[mname], tset))
                res = evaluate(pipe, tset, protocol, _rng(cfg.seed, pname), method=mname,
                               n_jobs=rec.n_jobs, splits=splits)  # fmt: skip
                results[(pname, mname)] = res
                acc = res.accuracy()
                run.log_metrics(
                    {f"{pname}.{mname}.{k}": acc[k] for k in ("accuracy", "ci_low", "ci_high")}
                    | {f"{pname}.{mname}.seconds": res.seconds}
                )
                print(f"{pname:>20s} {mname:>20s}: {_cell(acc)}  ({len(splits)} folds, "
                      f"{res.seconds:.1f} s)")  # fmt: skip

        if results:
            t2 = table2(results, cfg, source)
            run.log_table(t2, "recognition_table")
            run.log_table(_scores_table(results), "recognition_scores")
            per_type = _per_type_table(results)
            run.log_table(per_type, "per_type_rates")
            run.log_table(_dropped_table(results, cfg), "dropped_channels")
            print(t2.to_string(index=False))
            fig_protocol = rec.figure_protocol
            if not any(p == fig_protocol for p, _ in results):
                fig_protocol = next(iter(results))[0]
            chosen = {m: r for (p, m), r in results.items() if p == fig_protocol}
            figure = plot_per_type_rates(
                {cfg.methods[m].label: r.per_type() for m, r in chosen.items()},
                title=f"Recognition rate per grasp type, {cfg.protocols[fig_protocol].description}",
                source_label=source,
            )
            run.log_figure(figure, "per_type_rates")
            figure = plot_confusions(
                {
                    f"{cfg.methods[m].label} ({fig_protocol})": r.confusion()
                    for m, r in chosen.items()
                },  # fmt: skip
                source_label=source,
            )
            run.log_figure(figure, "confusion_matrices")

        # Fig. 33: the dissertation's LPP fitted on all frames of all trajectories (display only)
        lpp_params = OmegaConf.to_container(cfg.methods.lpp_hausdorff.params, resolve=True)
        lpp = TrajectoryLPP(
            n_components=3, n_neighbors=lpp_params["n_neighbors_graph"], t=lpp_params["t"],
            frame_stride=lpp_params["frame_stride"],
        ).fit(tset.X, tset.y)  # fmt: skip
        figure = plot_embedding_3d(
            lpp.transform(tset.X), tset.y, source_label=source,
            max_per_class=rec.embedding_per_class,
        )  # fmt: skip
        run.log_figure(figure, "lpp_embedding_3d")
        run.log_table(type_mapping_table(), "type_mapping")

        if cfg.selection.enabled:
            candidates = [
                Candidate(c.name, c.method, OmegaConf.to_container(c.params, resolve=True))
                for c in cfg.selection.candidates
            ]
            outer = Protocol(**OmegaConf.to_container(cfg.protocols[cfg.selection.outer]))
            t0 = time.perf_counter()
            nested = nested_cv(tset, candidates, outer, _rng(cfg.seed, "selection"),
                               inner_splits=cfg.selection.inner_splits,
                               n_jobs=rec.n_jobs)  # fmt: skip
            run.log_table(nested.candidates, "selection_candidates")
            run.log_table(nested.folds, "selection_folds")
            run.log_metrics(
                {
                    "selection.nested_accuracy": nested.nested_accuracy,
                    "selection.nested_ci_low": nested.nested_ci[0],
                    "selection.nested_ci_high": nested.nested_ci[1],
                    "selection.seconds": time.perf_counter() - t0,
                }
            )
            print(nested.candidates.to_string(index=False))
            print(f"nested accuracy ({cfg.selection.outer}): {nested.nested_accuracy:.3f}")
        if notes:
            run.log_text("\n".join(notes) + "\n", "notes/recognition_cv.md")
        run.log_metrics({"total_seconds": time.perf_counter() - start})
        print(f"logged to run {run.run_id} in {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
