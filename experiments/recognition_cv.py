"""Recognition cross-validation on any glove dataset: Table 2, Fig. 43, Fig. 33, confusions.

taskgrasp run recognition_cv [recognition.protocols=[...]] [recognition.methods=[...]]
                             [selection.enabled=true] [dataset.name=... dataset.version=...]

The dataset's layout (its schema) gives the channel names, the label kind (grasp type or
object) and the sessions. One run evaluates every protocol x method listed under
``recognition`` (a loop) and logs each combination's metrics (``<protocol>.<method>.accuracy``,
``.ci_low``, ``.ci_high``, ``.seconds``) plus the tables and figures over all of them, so one
run holds a complete Table 2. A cell a method cannot fit is "not evaluable" with its reason;
the other cells and tables are kept. Every fold is listed with the classes missing from its
training part and the accuracy it allows at most (``recognition_folds``); the channel
screening of the whole dataset is ``channel_screening`` (the pipelines screen training folds
only). ``recognition_history`` holds the newest finished run per (dataset, protocol set), so a
later run on other data or protocols does not hide an earlier table. A Hydra sweep over
``recognition.protocols`` / ``recognition.methods`` gives one child run per combination.
"""

from __future__ import annotations

import io
import json
import time
import zlib

import hydra
import mlflow
import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from experiments._tracking import FULL, config_profile, run_profile, tracked_run
from taskgrasp import paths
from taskgrasp.data.glove_layout import GLOVE_KINDS
from taskgrasp.data.store import DatasetStore
from taskgrasp.recognition.classifiers import TrajectoryLPP, build_method
from taskgrasp.recognition.preprocessing import resample_set
from taskgrasp.recognition.protocols import (
    CellNotEvaluable,
    CVResult,
    Protocol,
    evaluate,
    fold_table,
)
from taskgrasp.recognition.screening import excluded_channels, screen_channels
from taskgrasp.recognition.selection import Candidate, nested_cv
from taskgrasp.recognition.trajectories import TrajectorySet, trajectories_from_table
from taskgrasp.recognition.type_mapping import type_mapping_table
from taskgrasp.viz.recognition import plot_confusions, plot_embedding_3d, plot_per_type_rates

HISTORY_RUNS = 200  # finished runs searched for recognition_history


def _rng(seed: int, name: str) -> np.random.Generator:
    """A generator per protocol, so a protocol's splits do not depend on which others run."""
    return np.random.default_rng([seed, zlib.crc32(name.encode())])


def _params(method_cfg: DictConfig, tset: TrajectorySet) -> dict:
    """The method's parameters, with the dataset's channel names for its report steps."""
    params = OmegaConf.to_container(method_cfg.params, resolve=True)
    for step in ("preprocess", "screen"):
        value = params.get(step, False)
        if value:
            params[step] = {**(value if isinstance(value, dict) else {}),
                            "channel_names": list(tset.channels)}  # fmt: skip
    return params


def _cell(acc: dict) -> str:
    return f"{100 * acc['accuracy']:.1f}% [{100 * acc['ci_low']:.1f}, {100 * acc['ci_high']:.1f}]"


def _published(value) -> str:
    return "-" if value is None else f"{100 * value:.0f}%"


def published_for(cfg: DictConfig, pname: str, protocol: Protocol, label_kind: str) -> dict:
    """The dissertation's rates for a protocol run as theirs, else {} (no number shown).

    Theirs: grasp-type labels, and the protocol's kind and held-out group equal to those of
    the published entry (a session protocol or object labels never get their numbers).
    """
    entry = cfg.published.get(pname)
    entry = OmegaConf.to_container(entry, resolve=True) if entry else {}
    if label_kind != "grasp_type" or not entry:
        return {}
    if (entry.get("kind"), entry.get("group_by")) != (protocol.kind, protocol.group_by):
        return {}
    return entry


def table2(
    results: dict[tuple[str, str], CVResult | str],
    cfg: DictConfig,
    context: dict,
) -> pd.DataFrame:
    """Table 2 layout: one row per protocol as run, ours (Wilson 95 % CI) beside theirs.

    ``results`` maps (protocol, method) to a CVResult or the reason the cell is not
    evaluable; ``context`` holds ``source``, ``dataset``, ``label_kind``, ``n_classes`` and per
    protocol its ``Protocol``, fold count and ceiling (``protocols[name]``).
    """
    rec = cfg.recognition
    rows = []
    for pname in rec.protocols:
        if pname not in context["protocols"]:
            continue
        info = context["protocols"][pname]
        protocol = info["protocol"]
        row = {
            "dataset": context["dataset"],
            "protocol": protocol.label(info["folds"]),
            "data": context["source"],
            "classes": f"{context['n_classes']} ({context['label_kind']})",
            "max accuracy (unseen classes)": f"{100 * info['max_accuracy']:.1f}%",
        }
        ours = {}
        for m in rec.methods:
            cell = results.get((pname, m))
            if isinstance(cell, CVResult):
                ours[m] = cell.accuracy()
                row[f"ours: {cfg.methods[m].label}"] = _cell(ours[m])
            elif cell is not None:
                row[f"ours: {cfg.methods[m].label}"] = "not evaluable"
        published = published_for(cfg, pname, protocol, context["label_kind"])
        row["dissertation: our approach (trajectories)"] = _published(published.get("trajectory"))
        row["dissertation: LDA approach (final pose)"] = _published(published.get("final_pose"))
        if rec.trajectory_method in ours and rec.baseline_method in ours:
            margin = ours[rec.trajectory_method]["accuracy"] - ours[rec.baseline_method]["accuracy"]
            row["ours: trajectory - baseline (points)"] = f"{100 * margin:+.1f}"
        rows.append(row)
    return pd.DataFrame(rows)


def _scores_table(results: dict, context: dict) -> pd.DataFrame:
    rows = []
    for (pname, mname), res in results.items():
        info = context["protocols"][pname]
        base = {"protocol": pname, "method": mname, "folds": info["folds"],
                "max_accuracy": info["max_accuracy"]}  # fmt: skip
        if isinstance(res, CVResult):
            rows.append({**base, **res.accuracy(), "seconds": res.seconds, "not_evaluable": ""})
        else:
            rows.append({**base, "not_evaluable": res})
    return pd.DataFrame(rows)


def _notes_table(results: dict, notes: list[tuple[str, str, str]]) -> pd.DataFrame:
    """Every note of the run: protocols not run, cells not evaluable, caps, per fold."""
    rows = [{"protocol": p, "method": m, "note": n} for p, m, n in notes]
    for (pname, mname), res in results.items():
        if isinstance(res, CVResult):
            rows += [{"protocol": pname, "method": mname, "note": n} for n in res.notes]
        else:
            rows.append({"protocol": pname, "method": mname, "note": res})
    return pd.DataFrame(rows, columns=["protocol", "method", "note"])


def _per_type_table(results: dict, label_kind: str) -> pd.DataFrame:
    frames = []
    for (pname, mname), res in results.items():
        if isinstance(res, CVResult):
            frame = res.per_type().reset_index().rename(columns={"class": label_kind})
            frames.append(frame.assign(protocol=pname, method=mname))
    columns = ["protocol", "method", label_kind, "n", "rate", "ci_low", "ci_high"]
    return pd.concat(frames, ignore_index=True)[columns] if frames else pd.DataFrame()


def _dropped_table(results: dict, cfg: DictConfig) -> pd.DataFrame:
    rows = []
    for (pname, mname), res in results.items():
        if not isinstance(res, CVResult):
            continue
        if not res.dropped.empty:
            summary = res.dropped.groupby(["channel", "reason"]).size().reset_index(name="folds")
            rows.append(summary.assign(protocol=pname, method=mname))
        else:
            params = cfg.methods[mname].params
            on = OmegaConf.select(params, "preprocess") or OmegaConf.select(params, "screen")
            reason = "no channel dropped" if on else "preprocessing and screening off"
            rows.append(pd.DataFrame([{"channel": "-", "reason": reason, "folds": len(res.splits),
                                       "protocol": pname, "method": mname}]))  # fmt: skip
    columns = ["protocol", "method", "channel", "reason", "folds"]
    return pd.concat(rows, ignore_index=True)[columns] if rows else pd.DataFrame(columns=columns)


def _exclude(rec, screening) -> tuple[str, ...]:
    """``recognition.exclude_channels`` as channel names (one line on a bad value)."""
    spec = rec.exclude_channels
    spec = spec if isinstance(spec, str) or spec is None else list(spec)
    try:
        names = excluded_channels(spec, screening)
        unknown = [n for n in names if n not in set(screening["channel"])]
        if unknown:
            raise ValueError(f"no channel {unknown}; channels: {', '.join(screening['channel'])}")
    except ValueError as err:
        raise SystemExit(f"taskgrasp: error: recognition.exclude_channels: {err}") from None
    if names:
        print(f"excluded from every fold ({spec if isinstance(spec, str) else 'listed'}): "
              f"{', '.join(names)}")  # fmt: skip
    return names


def data_table(manifest, tset: TrajectorySet, excluded=(), spec=None) -> pd.DataFrame:
    """What the run's data are: dataset, source, label kind, classes, channels (those kept,
    and those excluded from every fold and why), sessions."""
    sessions = np.unique(tset.sessions) if tset.sessions is not None else []
    rows = [
        ("dataset", manifest.ref),
        ("kind", manifest.kind),
        ("source", manifest.provenance.source),
        ("recordings", len(tset)),
        ("frames", tset.n_frames),
        ("label kind", tset.label_kind),
        ("classes", f"{len(np.unique(tset.y))}: {', '.join(np.unique(tset.y))}"),
        ("channels", f"{len(tset.channels)}: {', '.join(tset.channels)}"),
        ("subjects", f"{len(np.unique(tset.subjects))}"),
        ("sessions", f"{len(sessions)}: {', '.join(sessions)}" if len(sessions) else "none"),
        ("excluded channels", _excluded_text(excluded, spec)),
    ]
    return pd.DataFrame(rows, columns=["field", "value"])


def _excluded_text(excluded, spec) -> str:
    if not excluded:
        return "none"
    why = (
        "flagged by the whole-dataset screening (every session's readings, no labels)"
        if isinstance(spec, str)
        else "listed in recognition.exclude_channels"
    )
    return f"{len(excluded)}: {', '.join(excluded)} ({why})"


def _history_key(run) -> tuple[str, str]:
    tags, params = run.data.tags, run.data.params
    dataset = ",".join(sorted(v for k, v in tags.items() if k.startswith("taskgrasp.dataset.")
                              and not k.endswith(".digest")))  # fmt: skip
    return dataset, params.get("recognition.protocols", "")


def history_table(
    run_id: str, experiment: str, current: pd.DataFrame, key, profile: str = FULL
) -> pd.DataFrame:
    """Table 2 rows of the newest finished run per (dataset, protocol set), this run first.

    Earlier runs of the same profile are read from the tracking store (their
    ``tables/recognition_table.csv``): a real run never lists a quick run. A run without that
    table is skipped.
    """
    frames = [current.assign(run=run_id[:12], protocol_set=key[1])]
    seen = {key}
    runs = mlflow.search_runs(
        experiment_names=[experiment],
        filter_string="attributes.status = 'FINISHED' and tags.`taskgrasp.sweep` != 'parent'",
        order_by=["attributes.start_time DESC"],
        max_results=HISTORY_RUNS,
        output_format="list",
    )
    for run in runs:
        run_key = _history_key(run)
        if run_key in seen or run_profile(run) != profile:
            continue
        try:
            text = mlflow.artifacts.load_text(
                f"runs:/{run.info.run_id}/tables/recognition_table.csv"
            )
        except Exception:  # noqa: BLE001 (an old run without the table: nothing to show)
            continue
        seen.add(run_key)
        old = pd.read_csv(io.StringIO(text))
        if "dataset" not in old:
            old.insert(0, "dataset", run_key[0])
        frames.append(old.assign(run=run.info.run_id[:12], protocol_set=run_key[1]))
    table = pd.concat(frames, ignore_index=True)
    first = ["dataset", "protocol_set", "run"]
    return table[first + [c for c in table.columns if c not in first]]


def _run_protocols(cfg, run, tset, context):
    """Every protocol x method cell; a cell that cannot be fitted keeps its reason."""
    rec = cfg.recognition
    results: dict[tuple[str, str], CVResult | str] = {}
    notes, folds = [], []
    for pname in rec.protocols:
        protocol = Protocol(**OmegaConf.to_container(cfg.protocols[pname], resolve=True))
        try:
            splits = protocol.splits(tset, _rng(cfg.seed, pname))
        except ValueError as err:  # e.g. no sessions in these data: no score, a reason
            notes.append((pname, "", f"not evaluated: {err}"))
            print(f"- {pname}: not evaluated: {err}")
            continue
        ftable = fold_table(tset, protocol, splits)
        folds.append(ftable)
        ceiling = float(ftable["max_accuracy"].iloc[-1])
        context["protocols"][pname] = {"protocol": protocol, "folds": len(splits),
                                       "max_accuracy": ceiling}  # fmt: skip
        run.log_metrics({f"{pname}.max_accuracy": ceiling})
        for mname in rec.methods:
            pipe = build_method(cfg.methods[mname].method, **_params(cfg.methods[mname], tset))
            try:
                res = evaluate(pipe, tset, protocol, _rng(cfg.seed, pname), method=mname,
                               n_jobs=rec.n_jobs, splits=splits)  # fmt: skip
            except CellNotEvaluable as err:
                results[(pname, mname)] = str(err)
                print(f"{pname:>20s} {mname:>20s}: {err}")
                continue
            results[(pname, mname)] = res
            acc = res.accuracy()
            run.log_metrics(
                {f"{pname}.{mname}.{k}": acc[k] for k in ("accuracy", "ci_low", "ci_high")}
                | {f"{pname}.{mname}.seconds": res.seconds}
            )
            print(f"{pname:>20s} {mname:>20s}: {_cell(acc)}  ({protocol.label(len(splits))}, "
                  f"{res.seconds:.1f} s)")  # fmt: skip
    return results, notes, folds


def _figures(cfg, run, results, context, tset):
    rec = cfg.recognition
    done = {k: r for k, r in results.items() if isinstance(r, CVResult)}
    if not done:
        return
    fig_protocol = rec.figure_protocol
    if not any(p == fig_protocol for p, _ in done):
        fig_protocol = next(iter(done))[0]
    chosen = {m: r for (p, m), r in done.items() if p == fig_protocol}
    what = tset.label_kind.replace("_", " ")
    label = context["protocols"][fig_protocol]["protocol"].label()
    figure = plot_per_type_rates(
        {cfg.methods[m].label: r.per_type() for m, r in chosen.items()},
        title=f"Recognition rate per {what}, {label}",
        source_label=context["source"],
    )
    run.log_figure(figure, "per_type_rates")
    figure = plot_confusions(
        {f"{cfg.methods[m].label} ({fig_protocol})": r.confusion() for m, r in chosen.items()},
        source_label=context["source"],
    )
    run.log_figure(figure, "confusion_matrices")


def _selection(cfg, run, tset, context) -> None:
    """Nested CV per outer protocol; the selected pipeline beside the dissertation's."""
    candidates = [
        Candidate(c.name, c.method, OmegaConf.to_container(c.params, resolve=True))
        for c in cfg.selection.candidates
    ]
    outers = cfg.selection.outer
    outers = [outers] if isinstance(outers, str) else list(outers)
    summary, tables, fold_tables = [], [], []
    for oname in outers:
        outer = Protocol(**OmegaConf.to_container(cfg.protocols[oname], resolve=True))
        t0 = time.perf_counter()
        try:
            nested = nested_cv(tset, candidates, outer, _rng(cfg.seed, f"selection.{oname}"),
                               inner_splits=cfg.selection.inner_splits,
                               n_jobs=cfg.recognition.n_jobs)  # fmt: skip
        except ValueError as err:
            summary.append({"outer protocol": oname, "selected": f"not evaluable: {err}"})
            continue
        table = nested.candidates.assign(outer=oname)
        tables.append(table)
        fold_tables.append(nested.folds.assign(outer=oname))
        chosen = nested.folds["chosen"].value_counts()
        by_name = table.set_index("candidate")
        row = {
            "outer protocol": outer.label(len(nested.folds)),
            "selected (folds chosen)": ", ".join(f"{n} ({c})" for n, c in chosen.items()),
            "selected: nested outer-fold accuracy": _cell(
                {
                    "accuracy": nested.nested_accuracy,
                    "ci_low": nested.nested_ci[0],
                    "ci_high": nested.nested_ci[1],
                }
            ),  # fmt: skip
        }
        diss = cfg.selection.dissertation
        if diss in by_name.index:
            row["dissertation config (LPP(3) + Hausdorff 5-NN)"] = _cell(
                {"accuracy": by_name.loc[diss, "outer_accuracy"],
                 "ci_low": by_name.loc[diss, "ci_low"], "ci_high": by_name.loc[diss, "ci_high"]}
            )  # fmt: skip
        best = table.sort_values("outer_accuracy", ascending=False).iloc[0]
        row["best candidate in hindsight (not a selection)"] = (
            f"{best['candidate']}: {100 * best['outer_accuracy']:.1f}%"
        )
        summary.append(row)
        run.log_metrics(
            {
                f"selection.{oname}.nested_accuracy": nested.nested_accuracy,
                f"selection.{oname}.nested_ci_low": nested.nested_ci[0],
                f"selection.{oname}.nested_ci_high": nested.nested_ci[1],
                f"selection.{oname}.seconds": time.perf_counter() - t0,
            }
            | ({"selection.nested_accuracy": nested.nested_accuracy} if oname == outers[0] else {})
        )
        print(table.to_string(index=False))
        print(f"nested accuracy ({oname}): {nested.nested_accuracy:.3f}")
    run.log_table(pd.DataFrame(summary), "selection_summary")
    if tables:
        run.log_table(pd.concat(tables, ignore_index=True), "selection_candidates")
        run.log_table(pd.concat(fold_tables, ignore_index=True), "selection_folds")


@hydra.main(config_path="../conf", config_name="experiment/recognition_cv", version_base="1.3")
def main(cfg: DictConfig) -> None:
    start = time.perf_counter()
    with tracked_run(cfg) as run:
        store = DatasetStore(paths.datasets_root())
        manifest = run.use_dataset(store, cfg.dataset)
        if manifest.kind not in GLOVE_KINDS:
            raise SystemExit(
                f"taskgrasp: error: recognition_cv needs a glove dataset (kind "
                f"{' or '.join(GLOVE_KINDS)}); {manifest.ref} is a {manifest.kind}. "
                "Pass dataset.name=<glove dataset> dataset.version=<version>."
            )
        source = manifest.provenance.source
        rec = cfg.recognition
        tset = trajectories_from_table(store.load(manifest.ref), label_column=rec.label_column)
        if rec.resample_hz:
            tset = resample_set(tset, float(rec.resample_hz))
        screening = screen_channels(tset)
        excluded = _exclude(rec, screening)
        tset = tset.without_channels(excluded) if excluded else tset
        context = {"source": source, "dataset": manifest.ref, "label_kind": tset.label_kind,
                   "n_classes": len(np.unique(tset.y)), "protocols": {}}  # fmt: skip
        print(f"{manifest.ref} ({source}): {len(tset)} trajectories, {tset.n_frames} frames, "
              f"{context['n_classes']} classes ({tset.label_kind}), {len(tset.channels)} "
              "channels")  # fmt: skip
        run.log_table(data_table(manifest, tset, excluded, rec.exclude_channels),
                      "recognition_data")  # fmt: skip
        run.log_table(screening, "channel_screening")

        results, notes, folds = _run_protocols(cfg, run, tset, context)
        if folds:
            run.log_table(pd.concat(folds, ignore_index=True), "recognition_folds")
        run.log_table(_notes_table(results, notes), "recognition_notes")  # header-only if none
        if results:
            t2 = table2(results, cfg, context)
            run.log_table(t2, "recognition_table")
            run.log_table(_scores_table(results, context), "recognition_scores")
            run.log_table(_per_type_table(results, tset.label_kind), "per_type_rates")
            run.log_table(_dropped_table(results, cfg), "dropped_channels")
            print(t2.to_string(index=False))
            if cfg.report.history:
                key = (manifest.ref, json.dumps(list(rec.protocols)))
                history = history_table(
                    run.run_id, cfg.experiment.name, t2, key, config_profile(cfg)
                )
                run.log_table(history, "recognition_history")
            _figures(cfg, run, results, context, tset)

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
        if tset.label_kind == "grasp_type":
            run.log_table(type_mapping_table(), "type_mapping")

        if cfg.selection.enabled:
            _selection(cfg, run, tset, context)
        note_rows = _notes_table(results, notes)
        if len(note_rows):
            lines = [
                f"- {r.protocol}{' / ' + r.method if r.method else ''}: {r.note}"
                for r in note_rows.itertuples()
            ]
            run.log_text("\n".join(lines) + "\n", "notes/recognition_cv.md")
        run.log_metrics({"total_seconds": time.perf_counter() - start})
        print(f"logged to run {run.run_id} in {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
