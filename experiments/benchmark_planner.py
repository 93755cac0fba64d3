"""Planner benchmark: the dissertation's tote-tool search end to end, and its peers.

    taskgrasp run benchmark_planner [benchmark.max_labels=20] [peer.labels=8]

The scale example of dissertation 6.3.2: the tote tool's thumb labels (161 labelled + the
demonstrated pose = 162 here) x the 5-degree (pitch, flexion) grid (13 x 19 = 247) with one
thumb direction per label = 40,014 candidates (the dissertation: 40,250), Barrett hand, power
type, on the dissertation's window (:meth:`SearchGrid.dissertation`: pitch -60..0, flexion
0..90 degrees; the planner's default window is wider). Every candidate is closed by autograsp
and scored (contacts, palm rule, L1 epsilon); the scored ones are then priced for coverage
against a task wrench set stated here, since the tote tool has no task in the twc dataset: its
own weight in any orientation (``f = m g u`` for unit vectors ``u`` on a Fibonacci sphere, no
torque about the COM, ``k0 = min(m g, f_max)``; SYNTHETIC). The coverage pass runs after
:func:`~taskgrasp.planning.plan` (which takes twc tasks only) and its time is added to the
total.

Side by side, in the same run:

- the coarse-to-fine optimiser (``thumb_refine``) on the same problem: evaluations, evaluations
  to its best, whether its best is the grid's best (same label, flexion and pitch cell) and the
  ratio of their epsilons;
- ``peer.labels`` labels: the grid on 1 process vs ``n_jobs`` (speed-up; the evaluations must
  be identical), and a plain loop of :func:`taskgrasp.sim.evaluate_candidate` (the issue #4
  pipeline: autograsp + epsilon, no palm snap, no type rule) over the same wrist poses
  (our rate / its rate; its epsilons must equal ours where both scored), and the planner's
  Evaluator alone over those poses (so ``peer_snap_share`` = the part of a plan spent outside
  it: the palm snap and the search).

Timings come from a shared 2-core machine: measurements, not thresholds.
"""

from __future__ import annotations

import time

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig

from experiments._tracking import tracked_run

#: Dissertation 6.3.2: 161 labels x ~250 candidates.
DISSERTATION_CANDIDATES = 40_250
DISSERTATION_LABELS = 161


def fibonacci_sphere(n: int) -> np.ndarray:
    """``n`` near-uniform unit vectors (n, 3) (the golden-angle spiral)."""
    if n < 1:
        raise ValueError(f"benchmark.gravity_directions: expected >= 1; found {n}")
    i = np.arange(n) + 0.5
    z = 1.0 - 2.0 * i / n
    phi = np.pi * (1.0 + 5**0.5) * i
    r = np.sqrt(1.0 - z**2)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def weight_task(obj, f_max: float, n: int, g: float):
    """The tool's weight in any orientation as a :class:`TaskWrenches` (object frame, COM)."""
    from taskgrasp.planning import TaskWrenches

    w = np.zeros((n, 6))
    w[:, :3] = obj.mass * g * fibonacci_sphere(n)
    name = f"{obj.name}_weight_any_orientation"
    return TaskWrenches.from_twc(
        name, w, obj.characteristic_length, f_max=f_max, source="synthetic"
    )


def add_coverage(evaluations, obj, task, *, mu: float = 0.9, m: int = 8) -> float:
    """Set ``coverage`` Q(G, k0) of every scored evaluation in place; returns the seconds."""
    from taskgrasp.wrench import coverage_curve

    t0 = time.perf_counter()
    for e in evaluations:
        if e.scored:
            gws = e.contacts.wrench_space(obj.characteristic_length, mu=mu, m=m, check_inward=False)
            e.coverage = float(coverage_curve(gws, task.required)(task.k0))
    return time.perf_counter() - t0


def best_of(evaluations):
    """The force-closure evaluation of largest epsilon (None without one)."""
    fc = [e for e in evaluations if e.scored and e.force_closure]
    return max(fc, key=lambda e: e.epsilon) if fc else None


def same_cell(a, b, step: float) -> bool:
    """Same label, thumb sign and flexion, pitches within one grid cell (pitches are snapped
    within +- half a step for the palm contact, so they differ by less than a step)."""
    ma, mb = a.meta, b.meta
    return (
        ma["label"] == mb["label"]
        and ma["sign"] == mb["sign"]
        and abs(ma["flexion"] - mb["flexion"]) < 1e-9
        and abs(ma["pitch"] - mb["pitch"]) < step * (1 - 1e-9)
    )


def plain_loop(hand, obj, evaluations):
    """Epsilons (NaN = failed) and seconds of ``evaluate_candidate`` over the same poses."""
    from taskgrasp.sim import evaluate_candidate

    evaluate_candidate(hand, obj, evaluations[0].T_object_wrist, evaluations[0].q_start)  # warm
    t0 = time.perf_counter()
    eps = [
        evaluate_candidate(hand, obj, e.T_object_wrist, e.q_start)[1].epsilon for e in evaluations
    ]
    return np.array(eps, float), time.perf_counter() - t0


def evaluator_loop(hand, obj, grasp_type, evaluations) -> float:
    """Seconds of the planner's :class:`Evaluator` alone over the same (already snapped)
    poses: the plan's time minus this is the palm snap's (and the search's) share."""
    from taskgrasp.planning import Evaluator

    ev = Evaluator(hand, obj, grasp_type)
    ev(evaluations[0].T_object_wrist, evaluations[0].q_start)  # warm
    t0 = time.perf_counter()
    for e in evaluations:
        ev(e.T_object_wrist, e.q_start)
    return time.perf_counter() - t0


def _row(name, r, seconds, best, **extra) -> dict:
    rej = r.rejections()
    return {
        "run": name,
        "planner": r.planner,
        "labels": len({e.meta["label"] for e in r.evaluations}),
        "candidates": r.n_evaluations,
        "seconds": seconds,
        "candidates_per_s": r.n_evaluations / seconds,
        "force_closure": rej.get("ok", 0),
        "evaluations_to_best": best.index + 1 if best is not None else -1,
        "best_epsilon": best.epsilon if best is not None else np.nan,
        "best_coverage": best.coverage if best is not None else np.nan,
        "best_label": best.meta["label"] if best is not None else -1,
        "best_pitch_deg": np.rad2deg(best.meta["pitch"]) if best is not None else np.nan,
        "best_flexion_deg": np.rad2deg(best.meta["flexion"]) if best is not None else np.nan,
        **{f"rejected_{k}": v for k, v in sorted(rej.items()) if k != "ok"},
        **extra,
    }


@hydra.main(config_path="../conf", config_name="experiment/benchmark_planner", version_base="1.3")
def main(cfg: DictConfig) -> None:
    from taskgrasp import paths
    from taskgrasp.data.store import DatasetStore
    from taskgrasp.models.hands import HANDS
    from taskgrasp.models.objects import get_object
    from taskgrasp.planning import SearchGrid, plan
    from taskgrasp.planning.inputs import load_labels

    b = cfg.benchmark
    store = DatasetStore(paths.datasets_root())
    obj, hand = get_object(b.object), HANDS[b.hand]()
    labels_ref = f"{cfg.labels_dataset.name}@{cfg.labels_dataset.version}"
    labels = load_labels(store, b.object, labels_ref)  # builds thumb_placements on first use
    grid = SearchGrid.dissertation()  # pitch -60..0 x flexion 0..90 at 5 deg: 247 per label
    common = dict(
        grasp_type=b.grasp_type,
        top_n=int(b.top_n),
        seed=int(cfg.seed),
        grid=grid,
        both_directions=bool(b.both_directions),
        store=store,
        labels_ref=labels_ref,
    )
    with tracked_run(cfg) as run:
        run.use_dataset(store, cfg.labels_dataset, context="labels")
        run.label_source("simulated")
        run.label_source("synthetic")  # the labels and the weight wrench set
        f_max = float((hand.extra or {}).get("f_max", np.inf))
        task = weight_task(obj, f_max, int(b.gravity_directions), float(b.g))
        n_labels = len(labels) if b.max_labels is None else min(int(b.max_labels), len(labels))
        print(
            f"{b.object}: {n_labels} of {len(labels)} labels x {grid.per_label} grid points "
            f"x {1 + bool(b.both_directions)} direction(s); {b.hand}, {b.grasp_type}"
        )

        rows = []
        grid_r = plan(
            b.object,
            b.hand,
            planner="thumb_grid",
            max_labels=b.max_labels,
            n_jobs=int(b.n_jobs),
            progress=True,
            **common,
        )
        t_cov = add_coverage(grid_r.evaluations, obj, task)
        grid_best = best_of(grid_r.evaluations)
        total = grid_r.seconds + t_cov
        rows.append(
            _row(
                f"grid, {b.n_jobs} processes",
                grid_r,
                total,
                grid_best,
                plan_seconds=grid_r.seconds,
                coverage_seconds=t_cov,
            )
        )

        refine_r = plan(
            b.object,
            b.hand,
            planner="thumb_refine",
            max_labels=b.max_labels,
            progress=True,
            **common,
        )
        t_cov_r = add_coverage(refine_r.evaluations, obj, task)
        refine_best = best_of(refine_r.evaluations)
        found = bool(grid_best and refine_best and same_cell(grid_best, refine_best, grid.step))
        rows.append(
            _row(
                "coarse-to-fine, 1 process",
                refine_r,
                refine_r.seconds + t_cov_r,
                refine_best,
                plan_seconds=refine_r.seconds,
                coverage_seconds=t_cov_r,
            )
        )

        # peers on a subset: 1 process vs n_jobs, and the plain issue-#4 loop
        k = min(int(cfg.peer.labels), n_labels)
        one = plan(b.object, b.hand, planner="thumb_grid", max_labels=k, n_jobs=1, **common)
        many = plan(
            b.object, b.hand, planner="thumb_grid", max_labels=k, n_jobs=int(b.n_jobs), **common
        )
        eps1 = np.array([e.epsilon for e in one.evaluations])
        epsn = np.array([e.epsilon for e in many.evaluations])
        identical = bool(len(eps1) == len(epsn) and np.array_equal(eps1, epsn, equal_nan=True))
        eps_plain, t_plain = plain_loop(hand, obj, one.evaluations)
        scored = np.array([e.scored for e in one.evaluations])
        agree = np.isclose(eps_plain[scored], eps1[scored], rtol=1e-9, atol=1e-12)
        rows.append(
            _row(f"peer: grid {k} labels, 1 process", one, one.seconds, best_of(one.evaluations))
        )
        rows.append(
            _row(
                f"peer: grid {k} labels, {b.n_jobs} processes",
                many,
                many.seconds,
                best_of(many.evaluations),
            )
        )
        rows.append(
            {
                "run": f"peer: evaluate_candidate loop, same {len(one.evaluations)} poses",
                "planner": "sim.evaluate_candidate",
                "labels": k,
                "candidates": len(eps_plain),
                "seconds": t_plain,
                "candidates_per_s": len(eps_plain) / t_plain,
                "force_closure": int(np.sum(np.nan_to_num(eps_plain, nan=-1) > 0)),
            }
        )
        t_eval = evaluator_loop(hand, obj, b.grasp_type, one.evaluations)
        rows.append(
            {
                "run": f"peer: Evaluator loop (no palm snap), same {len(eps_plain)} poses",
                "planner": "planning.Evaluator",
                "labels": k,
                "candidates": len(eps_plain),
                "seconds": t_eval,
                "candidates_per_s": len(eps_plain) / t_eval,
            }
        )
        table = pd.DataFrame(rows)
        run.log_table(table, "planner_runs")

        ratio = refine_best.epsilon / grid_best.epsilon if grid_best and refine_best else np.nan
        metrics = {
            "grid_candidates": grid_r.n_evaluations,
            "grid_labels": n_labels,
            "grid_seconds": total,
            "grid_plan_seconds": grid_r.seconds,
            "grid_coverage_seconds": t_cov,
            "grid_candidates_per_s": grid_r.n_evaluations / total,
            "grid_evaluations_to_best": rows[0]["evaluations_to_best"],
            "grid_best_epsilon": rows[0]["best_epsilon"],
            "grid_best_coverage": rows[0]["best_coverage"],
            "grid_force_closure": rows[0]["force_closure"],
            "grid_max_coverage": max(
                (e.coverage for e in grid_r.evaluations if e.scored), default=np.nan
            ),
            "task_k0": task.k0,
            "refine_candidates": refine_r.n_evaluations,
            "refine_seconds": rows[1]["seconds"],
            "refine_evaluations_to_best": rows[1]["evaluations_to_best"],
            "refine_best_epsilon": rows[1]["best_epsilon"],
            "refine_found_grid_best": float(found),
            "refine_epsilon_ratio": ratio,
            "refine_evaluations_ratio": refine_r.n_evaluations / grid_r.n_evaluations,
            "peer_speedup": (one.seconds / many.seconds),
            # the full grid's rate (its own pool start-up included) over the subset's 1-process
            # rate: the speed-up at scale, where the start-up is amortised
            "grid_rate_vs_1proc": (grid_r.n_evaluations / grid_r.seconds)
            / (len(eps1) / one.seconds),
            "peer_identical": float(identical),
            "peer_rate_vs_plain_loop": (len(eps1) / one.seconds) / (len(eps_plain) / t_plain),
            "peer_snap_share": 1.0 - t_eval / one.seconds,
            "peer_plain_agree_frac": float(agree.mean()) if agree.size else np.nan,
        }
        run.log_metrics(metrics)
        context = pd.DataFrame(
            [
                {
                    "quantity": "candidates of the tote-tool search",
                    "dissertation": DISSERTATION_CANDIDATES,
                    "ours (SIMULATED)": grid_r.n_evaluations,
                    "note": (
                        f"{DISSERTATION_LABELS} labels x ~250 (dissertation); {n_labels} labels"
                        f" x {grid.per_label} x {1 + bool(b.both_directions)} direction(s) (ours)"
                    ),
                }
            ]
        )
        run.log_table(context, "dissertation_context")
        with pd.option_context("display.width", 250, "display.max_columns", 40):
            print(table.to_string(index=False, float_format="%.4g"))
        print(
            f"grid: {grid_r.n_evaluations} candidates in {total:.1f} s "
            f"({metrics['grid_candidates_per_s']:.0f}/s; goal < 120 s); coarse-to-fine: "
            f"{refine_r.n_evaluations} evaluations, best at {metrics['refine_evaluations_to_best']}"
            f" (grid: {metrics['grid_evaluations_to_best']}), same grasp: {found}, epsilon ratio "
            f"{ratio:.3f}; {b.n_jobs} processes / 1: {metrics['peer_speedup']:.2f}x (identical: "
            f"{identical}); planner / plain loop: {metrics['peer_rate_vs_plain_loop']:.2f}"
        )


if __name__ == "__main__":
    main()
