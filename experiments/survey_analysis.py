"""Preference survey analysis (dissertation 6.4.2, Figs. 46-47).

    taskgrasp run survey_analysis survey.responses=survey_responses@1.0.0   # people's answers
    taskgrasp run survey_analysis                                           # scripted raters

With ``survey.responses`` (a ``taskgrasp survey export``): per hand and planner the share of
shown grasps selected with Wilson 95 % intervals, per object as bar charts (Figs. 46-47), a
paired Wilcoxon test of the participants' selection rates of ``survey.first`` vs
``survey.second``, Fleiss' kappa and the selection rate by display position, beside the
dissertation's 92.31 / 5.77 % (Barrett) and 85.77 / 10.38 % (Shadow).

Without (the main job): a survey is built from the newest ``survey.grasps`` version (the best
grasps ``planner_comparison`` published), and each cohort of ``survey.cohorts`` takes it
through the survey's web application (Flask's test client: consent form, CSRF tokens, pages,
the database), is exported as ``survey_responses_scripted`` (source ``synthetic``) and analysed
the same way. These are SYNTHETIC raters who select a grasp with a fixed probability per
planner: ``null_control`` (no preference) and ``planted`` (a preference the analysis must
recover). They test the instrument; they say nothing about what people prefer.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import hydra
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from experiments._tracking import tracked_run


def analyse(df: pd.DataFrame, first: str, second: str) -> dict[str, pd.DataFrame]:
    """Every table of one set of responses (see :mod:`taskgrasp.survey.analysis`)."""
    from taskgrasp.survey.analysis import (
        DISSERTATION_PCT,
        agreement,
        paired_test,
        position_bias,
        selection_rates,
    )

    rates = selection_rates(df)
    reference = {(h, first): v[0] for h, v in DISSERTATION_PCT.items()}
    reference |= {(h, second): v[1] for h, v in DISSERTATION_PCT.items()}
    pairs = zip(rates["hand"], rates["planner"], strict=True)
    rates["dissertation_pct"] = [reference.get(pair, float("nan")) for pair in pairs]
    by_position, position_tests = position_bias(df)
    return {
        "rates": rates,
        "rates_per_object": selection_rates(df, per_object=True),
        "paired_test": paired_test(df, first, second),
        "agreement": agreement(df),
        "position_rates": by_position,
        "position_tests": position_tests,
    }


def metrics_of(name: str, tables: dict[str, pd.DataFrame], first: str, second: str) -> dict:
    """Scalar metrics ``<name>_<hand>_{first,second}_pct``, ``..._p_value``, ``..._kappa``."""
    out = {}
    for _, r in tables["rates"].iterrows():
        which = {first: "first", second: "second"}.get(r["planner"])
        if which:
            out[f"{name}_{r['hand']}_{which}_pct"] = r["pct"]
    for _, r in tables["paired_test"].iterrows():
        out[f"{name}_{r['hand']}_difference_pct"] = r["mean_difference_pct"]
        out[f"{name}_{r['hand']}_p_value"] = r["p_value"]
    for _, r in tables["agreement"].iterrows():
        out[f"{name}_{r['hand']}_kappa"] = r["kappa"]
    for _, r in tables["position_tests"].iterrows():
        out[f"{name}_{r['hand']}_position_p_value"] = r["p_value"]
    return {k: float(v) for k, v in out.items() if pd.notna(v)}


def scripted_exports(cfg, store, run) -> list[tuple[str, object]]:
    """Build a survey from the newest ``survey.grasps`` and let every cohort take it; the
    published exports as ``[(cohort name, manifest), ...]``."""
    from taskgrasp.survey.app import create_app
    from taskgrasp.survey.build import build_survey, load_key
    from taskgrasp.survey.export import export_responses
    from taskgrasp.survey.scripted import Cohort, take_survey

    s = cfg.survey
    grasps = store.resolve(str(s.grasps))
    run.use_dataset(store, OmegaConf.create({"name": grasps.name, "version": str(grasps.version)}),
                    context="grasps")  # fmt: skip
    built = build_survey(store, [str(grasps)], name="scripted", per_planner=int(s.per_planner),
                         planners=[s.first, s.second])  # fmt: skip
    print(f"built {built.items_ref}: {built.pages} pages, {built.grasps} grasps"
          + (f"; left out: {'; '.join(built.skipped)}" if built.skipped else ""))  # fmt: skip
    items, key = store.load(built.items_ref), load_key(store, built.items_ref)
    exports = []
    for name, p in s.cohorts.items():
        cohort = Cohort(name, {s.first: p.p_first, s.second: p.p_second},
                        int(s.participants), seed=int(cfg.seed))  # fmt: skip
        with tempfile.TemporaryDirectory() as tmp:
            url = f"sqlite:///{Path(tmp) / 'survey.db'}"
            take_survey(create_app(items, survey=built.items_ref, database_url=url), cohort, key)
            note = (f"SYNTHETIC scripted raters (cohort {name}): each selects a grasp of "
                    f"{s.first} with probability {p.p_first} and of {s.second} with "
                    f"{p.p_second}, independently; not people's answers")  # fmt: skip
            exports.append((name, export_responses(store, url, built.items_ref,
                                                   name="survey_responses_scripted",
                                                   source="synthetic", note=note)))  # fmt: skip
    return exports


@hydra.main(config_path="../conf", config_name="experiment/survey_analysis", version_base="1.3")
def main(cfg: DictConfig) -> None:
    from taskgrasp import paths
    from taskgrasp.data.store import DatasetStore
    from taskgrasp.viz.survey import plot_selection_rates

    s = cfg.survey
    store = DatasetStore(paths.datasets_root())
    with tracked_run(cfg) as run:
        if s.responses:
            ref = store.resolve(str(s.responses))
            exports = [(ref.name, store.manifest(ref))]
        else:
            run.label_source("synthetic")
            exports = scripted_exports(cfg, store, run)
        metrics = {}
        for name, manifest in exports:
            run.use_dataset(store, OmegaConf.create({"name": manifest.name,
                                                     "version": manifest.version}),
                            context=name)  # fmt: skip
            df = store.load(manifest.ref).to_pandas()
            tables = analyse(df, s.first, s.second)
            for table_name, table in tables.items():
                run.log_table(table, f"{name}_{table_name}")
            metrics |= metrics_of(name, tables, s.first, s.second)
            source = manifest.provenance.source
            label = "SYNTHETIC scripted raters" if source == "synthetic" else source
            run.log_figure(plot_selection_rates(tables["rates_per_object"], s.first, s.second,
                                                title=f"{manifest.ref} ({label})"),
                           f"{name}_selection_rates")  # fmt: skip
            with pd.option_context("display.width", 200, "display.max_columns", 20):
                print(f"{manifest.ref} ({label}):")
                print(tables["rates"].to_string(index=False, float_format="%.3g"))
                print(tables["paired_test"].to_string(index=False, float_format="%.3g"))
        run.log_metrics(metrics)
        print(f"logged to run {run.run_id}")


if __name__ == "__main__":
    main()
