"""Robustness of planned precision grasps to perception errors, and the quality surface over
thumb pitch x flexion (issue #8; dissertation 6.4.4 Figs. 49, 51 and 6.5 Fig. 52).

    taskgrasp run uncertainty [thumb.directions=32] [surface.step_deg=1] [planner.max_labels=null]

For each primitive (sphere, box, cylinder, torus, cone) the best precision grasp is planned on
the nominal model; its wrist pose and pre-grasp are then re-closed with autograsp
(:func:`taskgrasp.planning.robustness.reclose`) on the object scaled by ``1 +- e`` (size
errors, deterministic: one run each) and from wrists shifted so the thumb moves ``e`` mm along
random tangent directions (seeded). Logs epsilon vs error and the fraction still force closure.
The quality surface: epsilon and GWS volume of every (pitch, flexion) of one label on a fine
grid. SIMULATED (pybullet, procedural objects, synthetic thumb labels).
"""

from __future__ import annotations

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig

from experiments._tracking import tracked_run
from taskgrasp import paths
from taskgrasp.data.store import DatasetStore


def best_precision_grasp(name: str, cfg, store):
    """The nominal plan's best grasp of ``name`` by epsilon (a PlannedGrasp), or None."""
    from taskgrasp.planning import SearchGrid, plan

    p = cfg.planner
    r = plan(
        name,
        p.hand,
        task=None,
        grasp_type=p.grasp_type,
        planner=p.name,
        grid=SearchGrid(step=np.deg2rad(float(p.step_deg))),
        rank="epsilon",
        top_n=1,
        seed=p.seed,
        max_labels=p.max_labels,
        store=store,
    )
    return (r.grasps[0] if r.grasps else None), r


def size_study(hand, obj, grasp, labels, errors, signs, max_backoff: float) -> pd.DataFrame:
    """Re-close ``grasp`` on ``obj`` scaled by ``1 + sign e`` for each error ``e`` (relative);
    an overlapping pre-grasp retreats along the thumb label's normal."""
    from taskgrasp.planning.robustness import reclose, scaled_object

    retreat = labels.normals[grasp.meta["label"]]
    rows = []
    for sign in signs:
        for e in errors:
            if e == 0 and sign != signs[0]:
                continue  # one nominal row
            s = 1.0 + sign * float(e)
            model = obj if e == 0 else scaled_object(obj, s)
            rc = reclose(
                hand,
                model,
                grasp.T_object_wrist,
                grasp.q_start,
                retreat=retreat,
                max_backoff=max_backoff,
            )
            rows.append(_row(obj.name, rc, size_error=sign * float(e), scale=s))
    return pd.DataFrame(rows)


def thumb_study(hand, obj, grasp, labels, errors_mm, n_dirs: int, rng, max_backoff: float):
    """Re-close ``grasp`` from wrists shifted so the thumb moves ``e`` mm along ``n_dirs``
    random tangent directions at its label point (the same directions for every error, so
    the curves follow each direction as the error grows)."""
    from taskgrasp.planning.robustness import reclose, thumb_shift

    i, sign = grasp.meta["label"], grasp.meta["sign"]
    n, d = labels.normals[i], sign * labels.directions[i]
    rows = []
    angles = rng.uniform(0, 2 * np.pi, n_dirs)
    for e in errors_mm:
        for a in angles[:1] if e == 0 else angles:
            T = thumb_shift(grasp.T_object_wrist, n, d, 1e-3 * float(e), float(a))
            rc = reclose(hand, obj, T, grasp.q_start, retreat=n, max_backoff=max_backoff)
            rows.append(_row(obj.name, rc, thumb_error_mm=float(e), angle_deg=np.rad2deg(a)))
    return pd.DataFrame(rows)


def _row(name, rc, **extra) -> dict:
    e = rc.evaluation
    return dict(
        object=name,
        **extra,
        epsilon=e.epsilon,
        volume=e.volume,
        force_closure=bool(e.force_closure),
        failure=e.rejected or "-",
        contacts=len(e.contacts),
        backoff_mm=1e3 * rc.backoff,
    )


def quality_surface(hand, obj, labels, label: int, sign: int, grid, grasp_type):
    """Epsilon and volume, (n_pitch, n_flexion) each, of one label's grid (one thumb sign).

    Uses :func:`taskgrasp.planning.search.grid_search` on ``label_ids=[label]`` (precision
    types are not palm-snapped, so each cell is exactly its grid point); NaN = not scored.
    """
    from dataclasses import replace

    from taskgrasp.planning import Evaluator
    from taskgrasp.planning.search import grid_search

    if sign < 0:  # the label with its thumb direction flipped: one direction per grid
        labels = replace(labels, directions=labels.directions.copy())
        labels.directions[label] *= -1
    ev = Evaluator(hand, obj, grasp_type)
    evals = grid_search(ev, labels, grid, label_ids=[label], both_directions=False)
    shape = (len(grid.pitches()), len(grid.flexions()))
    eps = np.array([e.epsilon for e in evals], float).reshape(shape)
    vol = np.array([e.volume for e in evals], float).reshape(shape)
    pitch = np.array([e.meta["pitch"] for e in evals]).reshape(shape)
    flex = np.array([e.meta["flexion"] for e in evals]).reshape(shape)
    # the grid order is pitch-major: check it before trusting the reshape
    assert np.allclose(pitch[:, 0], grid.pitches()) and np.allclose(flex[0], grid.flexions())
    return eps, vol, evals


def ridge_stats(eps: np.ndarray, flexion_deg: np.ndarray, rel: float = 0.6) -> dict:
    """The optimum's shape: per pitch row the best epsilon and its flexion; the rows whose best
    is within ``rel`` x the overall best, and the range of their best flexions (deg). A ridge
    (Fig. 52) spans many rows with a moving best flexion; a single peak one or two rows."""
    ok = np.isfinite(eps) & (eps > 0)
    if not ok.any():
        return dict(best=np.nan, ridge_rows=0, ridge_flexion_range_deg=np.nan)
    z = np.where(ok, eps, -np.inf)
    row_best, row_arg = z.max(axis=1), z.argmax(axis=1)
    best = float(row_best.max())
    on = row_best >= rel * best
    f = np.asarray(flexion_deg)[row_arg[on]]
    return dict(
        best=best, ridge_rows=int(on.sum()), ridge_flexion_range_deg=float(f.max() - f.min())
    )


@hydra.main(config_path="../conf", config_name="experiment/uncertainty", version_base="1.3")
def main(cfg: DictConfig) -> None:
    from taskgrasp.models.hands import HANDS
    from taskgrasp.models.objects import get_object
    from taskgrasp.planning import SearchGrid
    from taskgrasp.planning.inputs import load_labels
    from taskgrasp.viz.planning import plan_error_figures, plot_quality_surface

    with tracked_run(cfg) as run:
        store = DatasetStore(paths.datasets_root())
        hand = HANDS[cfg.planner.hand]()
        run.label_source("simulated")
        planned, sizes, thumbs, notes = [], [], [], []
        rng = np.random.default_rng(cfg.thumb.seed)
        first = True
        for name in cfg.objects:
            obj = get_object(name)
            grasp, r = best_precision_grasp(name, cfg, store)
            if first:  # the labels dataset exists now (built on first use)
                run.use_dataset(store, cfg.labels_dataset, context="labels")
                first = False
            if grasp is None:
                notes.append(
                    f"{name}: no force-closure {cfg.planner.grasp_type} grasp in "
                    f"{r.n_evaluations} candidates (skipped)"
                )
                print(f"note: {notes[-1]}")
                continue
            m = grasp.meta
            planned.append(
                dict(
                    object=name,
                    label=m["label"],
                    sign=m["sign"],
                    pitch_deg=np.rad2deg(m["pitch"]),
                    flexion_deg=np.rad2deg(m["flexion"]),
                    epsilon=grasp.epsilon,
                    volume=grasp.volume,
                    candidates=r.n_evaluations,
                    plan_s=r.seconds,
                )
            )
            labels = load_labels(store, name)
            sizes.append(
                size_study(
                    hand,
                    obj,
                    grasp,
                    labels,
                    cfg.size.errors,
                    list(cfg.size.signs),
                    cfg.reclose.max_backoff,
                )
            )
            thumbs.append(
                thumb_study(
                    hand,
                    obj,
                    grasp,
                    labels,
                    cfg.thumb.errors_mm,
                    cfg.thumb.directions,
                    rng,
                    cfg.reclose.max_backoff,
                )
            )
            print(
                f"{name}: planned epsilon {grasp.epsilon:.4f} ({r.n_evaluations} candidates, "
                f"{r.seconds:.1f} s)",
                flush=True,
            )
        planned = pd.DataFrame(planned)
        size = pd.concat(sizes, ignore_index=True) if sizes else pd.DataFrame()
        thumb = pd.concat(thumbs, ignore_index=True) if thumbs else pd.DataFrame()
        run.log_table(planned, "planned_grasps")
        metrics = {"objects": len(planned)}
        stable = float(cfg.dissertation.stable_epsilon)
        if len(size):
            run.log_table(size, "size_errors")
            run.log_table(thumb, "thumb_errors")
            summary = _summary(size, thumb, stable)
            run.log_table(summary, "robustness_summary")
            for fig_name, fig in plan_error_figures(size, thumb, stable=stable).items():
                run.log_figure(fig, fig_name)
            metrics.update(
                size_fc_fraction=float(size.force_closure.mean()),
                thumb_fc_fraction=float(thumb.force_closure.mean()),
                size_stable_fraction=float((size.epsilon >= stable).mean()),
                thumb_stable_fraction=float((thumb.epsilon >= stable).mean()),
                thumb_fc_fraction_at_max=float(
                    thumb[thumb.thumb_error_mm == thumb.thumb_error_mm.max()].force_closure.mean()
                ),
            )
            zero = size[size.size_error == 0].set_index("object").epsilon
            metrics["zero_error_max_abs_diff"] = float(
                np.max(np.abs(zero.reindex(planned.object).to_numpy() - planned.epsilon))
            )
        # ---- Fig. 52: quality surface of one label
        s = cfg.surface
        obj = get_object(s.object)
        labels = load_labels(store, s.object)
        if s.label is None:
            known = {row["object"]: row for row in planned.to_dict("records")}
            grasp = (
                _Label(known[s.object])
                if s.object in known
                else best_precision_grasp(s.object, cfg, store)[0]
            )
            label, sign = (grasp.meta["label"], grasp.meta["sign"]) if grasp else (0, 1)
        else:
            label, sign = int(s.label), 1
        step = np.deg2rad(float(s.step_deg))
        grid = SearchGrid(
            pitch=tuple(np.deg2rad(list(s.pitch_deg))),
            flexion=tuple(np.deg2rad(list(s.flexion_deg))),
            step=step,
        )
        eps, vol, evals = quality_surface(
            hand, obj, labels, label, sign, grid, cfg.planner.grasp_type
        )
        p_deg, f_deg = np.rad2deg(grid.pitches()), np.rad2deg(grid.flexions())
        cells = pd.DataFrame(
            dict(
                pitch_deg=np.repeat(p_deg, len(f_deg)),
                flexion_deg=np.tile(f_deg, len(p_deg)),
                epsilon=eps.ravel(),
                volume=vol.ravel(),
                rejected=[e.rejected or "-" for e in evals],
            )
        )
        run.log_table(cells, "quality_surface")
        ridge = ridge_stats(eps, f_deg, float(s.ridge_rel))
        metrics.update({f"surface_{k}": v for k, v in ridge.items()})
        metrics["surface_cells"] = eps.size
        run.log_figure(
            plot_quality_surface(
                p_deg,
                f_deg,
                eps,
                vol,
                source_label="simulated",
                title=f"{s.object} label {label} (thumb sign "
                f"{sign:+d}), {cfg.planner.grasp_type}: "
                f"epsilon and volume (Fig. 52 style)",
            ),
            "quality_surface",
        )
        run.log_table(_dissertation_table(cfg, size, thumb, ridge, stable), "dissertation")
        run.log_table(pd.DataFrame({"note": notes or ["none"]}), "notes")
        run.log_metrics(metrics)
        print(planned.to_string(index=False, float_format="%.4g"))
        if len(size):
            print(summary.to_string(index=False, float_format="%.4g"))
        print(f"surface {s.object} label {label}: {ridge}")
        print(f"uncertainty (SIMULATED): logged to run {run.run_id}")


class _Label:
    """The (label, sign) of an already planned grasp (a row of the planned table)."""

    def __init__(self, row):
        self.meta = dict(label=int(row["label"]), sign=int(row["sign"]))


def _summary(size: pd.DataFrame, thumb: pd.DataFrame, stable: float) -> pd.DataFrame:
    """Per object and error kind: epsilon at 0 and at the largest error (mean over signs or
    directions), worst epsilon, and the fractions force closure / stable (epsilon >= ``stable``)."""
    rows = []
    for kind, t, x in (("size", size, "size_error"), ("thumb", thumb, "thumb_error_mm")):
        for obj, g in t.groupby("object", sort=False):
            big = g[g[x].abs() == g[x].abs().max()]
            rows.append(
                dict(
                    error=kind,
                    object=obj,
                    epsilon_0=float(g[g[x] == 0].epsilon.iloc[0]),
                    epsilon_at_max=float(big.epsilon.mean()),
                    epsilon_worst=float(g.epsilon.min()),
                    fc_fraction=float(g.force_closure.mean()),
                    stable_fraction=float((g.epsilon >= stable).mean()),
                    backoff_mm_max=float(g.backoff_mm.max()),
                    trials=len(g),
                    source="simulated",
                )
            )
    return pd.DataFrame(rows)


def _dissertation_table(cfg, size, thumb, ridge, stable) -> pd.DataFrame:
    d = cfg.dissertation
    ours_size = (
        f"stable (eps >= {stable:g}) in {100 * (size.epsilon >= stable).mean():.0f}% "
        f"of re-closures, force closure in {100 * size.force_closure.mean():.0f}%"
        if len(size)
        else "-"
    )
    ours_thumb = (
        f"stable in {100 * (thumb.epsilon >= stable).mean():.0f}%, force closure in "
        f"{100 * thumb.force_closure.mean():.0f}%"
        if len(thumb)
        else "-"
    )
    return pd.DataFrame(
        [
            dict(
                quantity="object size error 0..10% (Fig. 49)",
                dissertation=d.size_finding,
                ours=ours_size,
            ),
            dict(
                quantity="thumb position error 0..10 mm (Fig. 51)",
                dissertation=d.thumb_finding,
                ours=ours_thumb,
            ),
            dict(
                quantity="epsilon over thumb pitch x flexion (Fig. 52)",
                dissertation=d.surface_finding,
                ours=f"{ridge['ridge_rows']} pitch rows with a best epsilon >= "
                f"{cfg.surface.ridge_rel:g} x the best ({ridge['best']:.3f}); their best "
                f"flexions span {ridge['ridge_flexion_range_deg']:.0f} deg",
            ),
        ]
    )


if __name__ == "__main__":
    main()
