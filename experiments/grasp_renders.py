"""Rendered grasps per hand on the mug and the hammer (issue #4), with interactive 3-D scenes.

    taskgrasp run grasp_renders [renders.candidates=60]

For each hand, palm poses are sampled around each object (seeded), moved to contact
(``approach``), closed with ``autograsp`` and scored by the L1 epsilon (mu 0.9, 8 edges); the
best force-closure grasp is drawn (hand collision primitives, object mesh, contact points with
inward normals). Fingers stop on the hand's own links too (``self_collision``). This is a
plain random search for a figure, not the dissertation's planner.
Logged: ``figures/grasp_<hand>.png``, ``tables/chosen_grasps.csv``, and per grasp a GLB and a
self-contained HTML viewer under ``scenes/``.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import hydra
import mlflow
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from omegaconf import DictConfig

from experiments._tracking import tracked_run
from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import get_object
from taskgrasp.sim import approach, evaluate_candidate, sample_palm_poses, wrist_from_palm
from taskgrasp.sim.render import plot_grasp, write_grasp_glb, write_grasp_html


def open_posture(hand) -> np.ndarray:
    """Open hand; the parallel jaw fully open."""
    return hand.upper.copy() if hand.name == "parallel_jaw" else hand.zero()


def best_grasp(hand, obj, n: int, rng: np.random.Generator, self_collision: bool = True):
    """The best force-closure grasp of ``n`` sampled candidates (or the one with most contacts)."""
    q0 = open_posture(hand)
    best, tried, closed, fc = None, 0, 0, 0
    for T_palm in sample_palm_poses(obj, rng, n):
        T = approach(hand, obj, wrist_from_palm(hand, T_palm, q0), q0)
        if T is None:
            continue
        tried += 1
        result, quality = evaluate_candidate(hand, obj, T, q0, self_collision=self_collision)
        closed += result.success
        fc += quality.force_closure
        # for the figure: prefer grasps not resting on a long forearm (Shadow's base link)
        on_base = hand.base_link in result.contacts.links and hand.base_link not in hand.palm_links
        key = (
            quality.force_closure,
            not on_base,
            np.nan_to_num(quality.epsilon, nan=-np.inf),
            len(result.contacts),
        )
        if best is None or key > best[0]:
            best = (key, result, quality)
    return best, {"candidates": n, "approached": tried, "closed": closed, "force_closure": fc}


@hydra.main(config_path="../conf", config_name="experiment/grasp_renders", version_base="1.3")
def main(cfg: DictConfig) -> None:
    rng = np.random.default_rng(cfg.seed)
    rows = []
    with tracked_run(cfg) as run, tempfile.TemporaryDirectory() as tmp:
        run.label_source("simulated")
        for hand_name in cfg.renders.hands:
            hand = HANDS[hand_name]()
            fig = Figure(figsize=(5.0 * len(cfg.renders.objects), 5.2))
            for k, obj_name in enumerate(cfg.renders.objects):
                obj = get_object(obj_name)
                best, counts = best_grasp(
                    hand, obj, int(cfg.renders.candidates), rng, cfg.renders.self_collision
                )
                ax = fig.add_subplot(1, len(cfg.renders.objects), k + 1, projection="3d")
                if best is None:
                    ax.set_title(f"{hand.name} on {obj_name}: no candidate reached contact")
                    rows.append({"hand": hand_name, "object": obj_name, **counts})
                    continue
                _, result, quality = best
                fc = "force closure" if quality.force_closure else "NOT force closure"
                plot_grasp(
                    result,
                    hand,
                    obj,
                    ax=ax,
                    title=(
                        f"{hand.name} on {obj_name} (simulated)\n{len(result.contacts)} "
                        f"contacts, {fc}, epsilon {quality.epsilon:.3f}"
                    ),
                )
                stem = f"{hand_name}_{obj_name}"
                for writer, ext in ((write_grasp_glb, "glb"), (write_grasp_html, "html")):
                    path = writer(result, hand, obj, Path(tmp) / f"{stem}.{ext}")
                    mlflow.log_artifact(str(path), "scenes")
                rows.append(
                    {
                        "hand": hand_name,
                        "object": obj_name,
                        **counts,
                        "epsilon_l1": quality.epsilon,
                        "force_closure_best": quality.force_closure,
                        "contacts": len(result.contacts),
                        "links": " ".join(sorted(set(result.contacts.links))),
                        "palm_contact": result.contacts.has_palm,
                        "breakaway": " ".join(f"{a}:{b}" for a, b in result.breakaway.items()),
                    }
                )
            fig.suptitle(
                f"{hand.name}: best of {cfg.renders.candidates} random candidates per object "
                "(SIMULATED; taskgrasp autograsp; red = contacts and inward normals)"
                + ("\nthe forearm (base link) is not drawn" if hand_name == "shadow" else ""),
                fontsize=9,
            )
            run.log_figure(fig, f"grasp_{hand_name}")
        table = pd.DataFrame(rows)
        run.log_table(table, "chosen_grasps")
        run.log_metrics(
            {f"epsilon_{r['hand']}_{r['object']}": r.get("epsilon_l1", float("nan")) for r in rows}
        )
        with pd.option_context("display.width", 250, "display.max_columns", 30):
            print(table.to_string(index=False, float_format="%.3g"))
        print(f"logged to run {run.run_id}")


if __name__ == "__main__":
    main()
