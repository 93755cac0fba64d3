"""Planner comparison: thumb-constrained vs GraspIt!-style annealing on the Table 4 objects.

    taskgrasp run planner_comparison [comparison.hands=[barrett]] [comparison.objects=[mug]]

Dissertation 6.4.2 (Fig. 45-47): for each object and hand, the top grasp of the thumb-
constrained planner (``thumb_refine`` by default, or ``thumb_grid``) with the object's grasp
type (config ``comparison.grasp_types``) and of ``graspit_sa`` (no thumb, no type; by default
with as many evaluations as the thumb plan spent on that object), both ranked by coverage where
the object has a twc task, else by epsilon. Logged per plan: evaluations and seconds in all and
to the best grasp (seconds to the best are estimated as ``seconds x evaluations_to_best /
evaluations``: a plan does not time single evaluations), epsilon and coverage of the best, and
measurable proxies for the dissertation's human survey (13 people chose the grasps they would
want a robot to use; we have no survey):

- ``thumb_label_mm``: distance of the thumb tip frame (``hand.thumb_tip_frame`` at the closed
  posture) to the nearest thumb label of the object (is the thumb on the labelled region?);
- ``thumb_contact_mm``: the same for the thumb's distal-link contact (NaN without one);
- ``type_match``: the grasp has a palm contact exactly when the requested type needs one;
- ``demo_mm`` / ``demo_axis_deg``: distance of the thumb tip to the demonstrated thumb pose
  (the label with source ``demonstrated``) and the angle between the thumb's pad axis and the
  demonstrated thumb direction (as an axis: 0..90 degrees);
- ``thumb_place_mm``: ``thumb_contact_mm``, or ``thumb_label_mm`` when the thumb's distal link
  does not touch (where the thumb is placed);
- ``human_like``: ``type_match`` and ``thumb_place_mm <= comparison.label_radius_mm``; its share
  over the objects stands beside the survey's preference rates (a proxy, not a survey).

Each plan's best grasp is published as the next ``comparison_grasps@1.1.N``
(``comparison.publish_grasps``; null = none): the input of ``taskgrasp survey build`` and of
``survey_analysis``. Figures: per hand, every object's two best grasps side by side (Fig. 45).
Objects run in ``comparison.workers`` processes (both planners of an object in one); timings
then share the machine's cores.
"""

from __future__ import annotations

import math
import time
from types import SimpleNamespace

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from experiments._tracking import tracked_run
from taskgrasp.survey.analysis import DISSERTATION_PCT

#: Columns of the ``plans`` table (those of the best grasp are NaN when a plan found none).
COLUMNS = [
    "hand",
    "object",
    "planner",
    "constrained",
    "grasp_type",
    "task",
    "rank_by",
    "evaluations",
    "seconds",
    "wall_seconds",
    "force_closure",
    "found",
    "evaluations_to_best",
    "seconds_to_best",
    "epsilon",
    "volume",
    "coverage",
    "palm_contact",
    "contacts",
    "label",
    "thumb_label_mm",
    "thumb_contact_mm",
    "thumb_place_mm",
    "type_match",
    "demo_mm",
    "demo_axis_deg",
    "human_like",
]
#: The thumb-constrained planners.
THUMB_PLANNERS = ("thumb_refine", "thumb_grid")


def survey_proxies(hand, grasp, labels, requested_type: str | None) -> dict:
    """The survey proxies of one planned grasp (see the module docstring).

    Parameters
    ----------
    hand : HandModel
    grasp : PlannedGrasp
    labels : ThumbLabels
        The object's thumb labels (object frame, m).
    requested_type : str or None
        The Barrett type the object asks for.
    """
    from taskgrasp.planning.thumb import thumb_pad
    from taskgrasp.recognition.type_mapping import BARRETT_TYPES

    T = np.asarray(grasp.T_object_wrist, float)
    tip = (T @ hand.frame_pose(grasp.q, hand.thumb_tip_frame))[:3, 3]
    d_labels = np.linalg.norm(labels.positions - tip, axis=1)
    pad = thumb_pad(hand)
    links = np.asarray(grasp.contacts.links)
    on_thumb = grasp.contacts.points[links == pad.link] if len(links) else np.zeros((0, 3))
    if len(on_thumb):
        d = np.linalg.norm(on_thumb[:, None, :] - labels.positions[None], axis=2)
        thumb_contact = float(d.min())
    else:
        thumb_contact = math.nan
    demo = np.flatnonzero(np.asarray(labels.sources) == "demonstrated")
    if len(demo):
        i = int(demo[0])
        demo_mm = 1e3 * float(np.linalg.norm(tip - labels.positions[i]))
        axis = (T @ hand.fk(grasp.q)[pad.link] @ pad.T_link_pad)[:3, 0]
        cos = abs(float(axis @ labels.directions[i]))
        demo_axis = float(np.degrees(np.arccos(min(cos, 1.0))))
    else:
        demo_mm = demo_axis = math.nan
    need = BARRETT_TYPES[requested_type].palm_contact if requested_type else None
    return {
        "thumb_label_mm": 1e3 * float(d_labels.min()),
        "thumb_contact_mm": 1e3 * thumb_contact,
        "type_match": bool(need is None or need == grasp.palm_contact),
        "demo_mm": demo_mm,
        "demo_axis_deg": demo_axis,
    }


def _plan_one(spec: dict, planner: str, budget: int, store) -> dict:
    """One plan: its summary row and its best grasp."""
    from taskgrasp.models.hands import HANDS
    from taskgrasp.planning import plan
    from taskgrasp.planning.dataset import grasps_table
    from taskgrasp.planning.inputs import load_labels

    thumb = planner in THUMB_PLANNERS
    t0 = time.perf_counter()
    r = plan(
        spec["object"],
        spec["hand"],
        task=spec["task"],
        grasp_type=spec["grasp_type"],
        planner=planner,
        top_n=1,
        seed=spec["seed"],
        max_labels=spec["max_labels"] if thumb else None,
        both_directions=spec["both_directions"],
        budget=budget,
        store=store,
        labels_ref=spec["labels_ref"],
        twc_ref=spec["twc_ref"],
    )
    wall = time.perf_counter() - t0
    row = {
        "hand": spec["hand"],
        "object": spec["object"],
        "planner": planner,
        "constrained": thumb,
        "grasp_type": spec["grasp_type"],
        "task": spec["task"] or "",
        "rank_by": r.rank,
        "evaluations": r.n_evaluations,
        "seconds": r.seconds,
        "wall_seconds": wall,
        "force_closure": r.rejections().get("ok", 0),
        "found": bool(r.grasps),
    }
    best = r.grasps[0] if r.grasps else None
    if best is not None:
        hand = HANDS[spec["hand"]]()
        labels = load_labels(store, spec["object"], spec["labels_ref"])
        row.update(
            evaluations_to_best=r.evaluations_to_best,
            seconds_to_best=r.seconds * r.evaluations_to_best / r.n_evaluations,
            epsilon=best.epsilon,
            volume=best.volume,
            coverage=best.coverage,
            palm_contact=best.palm_contact,
            contacts=len(best.contacts),
            label=best.label,
            **survey_proxies(hand, best, labels, spec["grasp_type"]),
        )
        # where the thumb touches; the tip frame when the thumb's distal link has no contact
        place = row["thumb_contact_mm"]
        row["thumb_place_mm"] = place if np.isfinite(place) else row["thumb_label_mm"]
        row["human_like"] = bool(
            row["type_match"] and row["thumb_place_mm"] <= spec["label_radius_mm"]
        )
    grasps = grasps_table([r]) if best is not None and spec["publish"] else None
    return {"row": row, "best": best, "grasps": grasps, "plan": r.config}


def _job(spec: dict) -> list[dict]:
    """Both planners on one (hand, object), in a worker process: the thumb-constrained plan,
    then the annealer with ``spec["budget"]`` evaluations (``match`` = as many as the thumb
    plan spent)."""
    from taskgrasp.data.store import DatasetStore

    store = DatasetStore(spec["store"])
    thumb = _plan_one(spec, spec["thumb_planner"], 1, store)
    budget = spec["budget"]
    budget = thumb["row"]["evaluations"] if budget == "match" else int(budget)
    return [thumb, _plan_one(spec, "graspit_sa", max(budget, 1), store)]


def _specs(cfg, store_root: str) -> list[dict]:
    c = cfg.comparison
    specs = []
    for hand in c.hands:
        objects = list(c.objects)
        if hand == "shadow" and c.shadow_objects is not None:
            objects = [o for o in objects if o in set(c.shadow_objects)]
        for obj in objects:
            if obj not in c.grasp_types:
                raise SystemExit(
                    f"taskgrasp: error: comparison.grasp_types has no entry for {obj!r}; add "
                    f"one (power, power_sphere, precision, precision_sphere, lateral_pinch)"
                )
            budget = c.sa_budget[hand]
            if budget != "match" and not (isinstance(budget, int) and budget >= 1):
                raise SystemExit(
                    f"taskgrasp: error: comparison.sa_budget.{hand}: expected an integer >= 1 "
                    f"or 'match' (as many evaluations as the thumb plan); found {budget!r}"
                )
            specs.append(
                dict(
                    hand=hand,
                    object=obj,
                    thumb_planner=c.thumb_planner,
                    grasp_type=c.grasp_types[obj],
                    task=c.tasks.get(obj) if c.with_tasks else None,
                    seed=int(cfg.seed),
                    max_labels=c.max_labels[hand],
                    both_directions=bool(c.both_directions),
                    budget=budget,
                    store=store_root,
                    label_radius_mm=float(c.label_radius_mm),
                    publish=c.publish_grasps is not None,
                    labels_ref=f"{cfg.labels_dataset.name}@{cfg.labels_dataset.version}",
                    twc_ref=f"{cfg.twc_dataset.name}@{cfg.twc_dataset.version}",
                )
            )
    return specs


def run_all(specs: list[dict], workers: int) -> list[dict]:
    """Every (hand, object) in ``workers`` processes (spawned: each has its own pybullet);
    the plan results in spec order, thumb then annealing."""
    if workers <= 1:
        return [r for s in specs for r in _job(s)]
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    from tqdm.auto import tqdm

    # Shadow first: the longest jobs, so the pool ends evenly
    order = sorted(range(len(specs)), key=lambda i: specs[i]["hand"] != "shadow")
    out: list = [None] * len(specs)
    with ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn")) as pool:
        futures = {pool.submit(_job, specs[i]): i for i in order}
        for f in tqdm(futures, desc="objects", unit="object", disable=None):
            out[futures[f]] = f.result()
    return [r for pair in out for r in pair]


def publish_best(store, results: list[dict], name: str) -> None:
    """Publish every plan's best grasp as the next ``name@1.1.N`` (the input of ``taskgrasp
    survey build``) and tag the run with it."""
    import mlflow
    import pyarrow as pa

    from taskgrasp.planning.dataset import publish_grasps

    found = [r for r in results if r["grasps"] is not None]
    if not found:
        return
    table = pa.concat_tables([r["grasps"] for r in found])
    manifest = publish_grasps(store, table, [r["plan"] for r in found], name=name)
    mlflow.set_tag("taskgrasp.grasps", manifest.ref)
    print(f"published the best grasps as {manifest.ref} (taskgrasp survey build {manifest.ref})")


def render_figure(hand_name: str, results: list[dict], thumb_planner: str):
    """Fig. 45: each object's best grasps of the two planners side by side."""
    from matplotlib.figure import Figure

    from taskgrasp.models.hands import HANDS
    from taskgrasp.models.objects import get_object
    from taskgrasp.sim.render import plot_grasp

    hand = HANDS[hand_name]()
    objects = list(dict.fromkeys(r["row"]["object"] for r in results))
    per_row = min(4, len(objects))
    rows = math.ceil(len(objects) / per_row)
    fig = Figure(figsize=(2.6 * 2 * per_row, 2.9 * rows))
    by = {(r["row"]["object"], r["row"]["planner"]): r for r in results}
    for k, name in enumerate(objects):
        obj = get_object(name)
        for j, planner in enumerate((thumb_planner, "graspit_sa")):
            ax = fig.add_subplot(rows, 2 * per_row, 2 * k + j + 1, projection="3d")
            r = by.get((name, planner))
            short = "thumb" if planner != "graspit_sa" else "SA"
            if r is None or r["best"] is None:
                ax.set_title(f"{name}\n{short}: no force-closure grasp", fontsize=7)
                ax.set_axis_off()
                continue
            g, row = r["best"], r["row"]
            result = SimpleNamespace(
                q=g.q, T_object_wrist=g.T_object_wrist, contacts=g.contacts, failure=None
            )
            cov = f", Q {row['coverage']:.2f}" if np.isfinite(row["coverage"]) else ""
            plot_grasp(
                result, hand, obj, ax=ax, title=f"{name}\n{short}: eps {row['epsilon']:.3f}{cov}"
            )
            ax.title.set_fontsize(7)
            ax.set_xlabel("")
            ax.set_ylabel("")
            ax.set_zlabel("")
            ax.tick_params(labelsize=4)
    fig.suptitle(
        f"{hand.name}: best grasp per object, thumb-constrained ({thumb_planner}, left) vs "
        "GraspIt!-style annealing (right). SIMULATED (taskgrasp autograsp); red: contacts",
        fontsize=9,
    )
    fig.tight_layout()
    return fig


def summarise(table: pd.DataFrame) -> pd.DataFrame:
    """Per hand and planner: means of the scores and proxies, shares of the booleans."""
    rows = []
    for (hand, planner), g in table.groupby(["hand", "planner"], sort=False):
        f = g[g["found"]]
        ours, theirs = DISSERTATION_PCT.get(hand, (math.nan, math.nan))
        rows.append(
            {
                "hand": hand,
                "planner": planner,
                "objects": len(g),
                "found": int(g["found"].sum()),
                "evaluations_mean": g["evaluations"].mean(),
                "evaluations_to_best_median": f["evaluations_to_best"].median(),
                "seconds_mean": g["seconds"].mean(),
                "seconds_to_best_median": f["seconds_to_best"].median(),
                "epsilon_median": f["epsilon"].median(),
                "coverage_mean": f["coverage"].mean(),
                "thumb_label_mm_median": f["thumb_label_mm"].median(),
                "thumb_place_mm_median": f["thumb_place_mm"].median(),
                "demo_mm_median": f["demo_mm"].median(),
                "type_match_pct": 100 * f["type_match"].mean() if len(f) else math.nan,
                "human_like_pct": 100 * f["human_like"].sum() / len(g),
                "survey_pct_dissertation": ours if planner != "graspit_sa" else theirs,
            }
        )
    return pd.DataFrame(rows)


@hydra.main(config_path="../conf", config_name="experiment/planner_comparison", version_base="1.3")
def main(cfg: DictConfig) -> None:
    from taskgrasp import paths
    from taskgrasp.data.store import DatasetStore
    from taskgrasp.planning.inputs import load_labels

    c = cfg.comparison
    if c.thumb_planner not in THUMB_PLANNERS:
        raise SystemExit(
            f"taskgrasp: error: comparison.thumb_planner: expected one of "
            f"{', '.join(THUMB_PLANNERS)}; found {c.thumb_planner!r}"
        )
    root = paths.datasets_root()
    store = DatasetStore(root)
    specs = _specs(cfg, root)
    load_labels(
        store, specs[0]["object"], specs[0]["labels_ref"]
    )  # build thumb_placements once, before the workers
    with tracked_run(cfg) as run:
        run.use_dataset(store, cfg.labels_dataset, context="labels")
        if c.with_tasks and any(s["task"] for s in specs):
            run.use_dataset(store, cfg.twc_dataset, context="tasks")
        run.label_source("simulated")
        run.label_source("synthetic")
        t0 = time.perf_counter()
        results = run_all(specs, int(c.workers))
        seconds = time.perf_counter() - t0
        table = pd.DataFrame([r["row"] for r in results]).reindex(columns=COLUMNS)
        for col in ("found", "type_match", "human_like"):
            if col in table:
                table[col] = table[col].astype("boolean").fillna(False).astype(bool)
        run.log_table(table, "plans")
        if c.publish_grasps is not None:
            publish_best(store, results, str(c.publish_grasps))
        summary = summarise(table)
        run.log_table(summary, "summary")
        metrics = {"seconds_total": seconds, "plans": len(table)}
        for _, s in summary.iterrows():
            key = f"{s['hand']}_{'thumb' if s['planner'] != 'graspit_sa' else 'sa'}"
            for col in (
                "human_like_pct",
                "type_match_pct",
                "epsilon_median",
                "evaluations_to_best_median",
                "thumb_label_mm_median",
                "thumb_place_mm_median",
            ):
                if np.isfinite(s[col]):
                    metrics[f"{key}_{col}"] = s[col]
        run.log_metrics(metrics)
        if c.render:
            for hand_name in c.hands:
                mine = [r for r in results if r["row"]["hand"] == hand_name]
                if mine:
                    run.log_figure(
                        render_figure(hand_name, mine, c.thumb_planner), f"best_grasps_{hand_name}"
                    )
        run.log_text(OmegaConf.to_yaml(c.grasp_types), "notes/grasp_types.yaml")
        with pd.option_context("display.width", 250, "display.max_columns", 40):
            cols = [
                "hand",
                "object",
                "planner",
                "grasp_type",
                "evaluations",
                "evaluations_to_best",
                "seconds",
                "epsilon",
                "coverage",
                "thumb_place_mm",
                "type_match",
                "demo_mm",
                "human_like",
            ]
            print(
                table[[k for k in cols if k in table]].to_string(index=False, float_format="%.3g")
            )
            print(summary.to_string(index=False, float_format="%.3g"))
        print(f"{len(table)} plans in {seconds:.0f} s; logged to run {run.run_id}")


if __name__ == "__main__":
    main()
