"""Figures of the planner experiments: Q vs epsilon picks (Figs. 19-23), force + motion
selection (Fig. 28), robustness to perception errors (Figs. 49, 51) and the quality surface
over thumb pitch x flexion (Fig. 52).

Built with :class:`matplotlib.figure.Figure` directly (no pyplot state); every title carries
the data-source label.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from .coverage import plot_coverage_curves

__all__ = [
    "plan_error_figures",
    "plot_error_study",
    "plot_force_coverage",
    "plot_pair_curves",
    "plot_quality_surface",
    "plot_selection",
]


def _tag(source_label: str) -> str:
    return source_label.upper()


def plot_pair_curves(panels: Mapping[str, dict], *, source_label: str = "simulated") -> Figure:
    """One panel per task: Q(k) of the Q-best and the epsilon-best grasp (Fig. 23 column 5).

    ``panels``: task -> dict(curves={name: CoverageCurve}, k0=float, k_pub=float|None,
    eps={name: float}).
    """
    n = len(panels)
    cols = min(n, 3)
    rows = int(np.ceil(n / cols))
    fig = Figure(figsize=(4.6 * cols, 3.5 * rows), layout="constrained")
    for i, (task, p) in enumerate(panels.items()):
        ax = fig.add_subplot(rows, cols, i + 1)
        curves = {f"{w} (eps {p['eps'][w]:.3f})": c for w, c in p["curves"].items()}
        kms = [c.k_min for c in curves.values() if np.isfinite(c.k_min)]
        k_pub = [1.05 * float(p["k_pub"])] if p.get("k_pub") is not None else []
        k_max = max([1.2 * p["k0"], *(1.1 * k for k in kms), *k_pub])
        plot_coverage_curves(curves, ax=ax, k0=p["k0"], k_max=k_max, title=task)
        if p.get("k_pub") is not None:
            ax.axvline(
                float(p["k_pub"]),
                color="0.5",
                lw=0.8,
                ls="-.",
                label=f"dissertation k = {float(p['k_pub']):g}",
            )
            ax.legend(loc="lower right", fontsize="x-small")
    fig.suptitle(f"Q(k) of the best grasp by Q(k0) and by epsilon ({_tag(source_label)} tasks)")
    return fig


def plot_force_coverage(
    panels: Mapping[str, dict], *, source_label: str = "simulated", max_points: int = 500
) -> Figure:
    """Forces the grasp must supply (Fx, Fy, Fz of ``-TWC``) inside (blue dots) / outside
    (red circles) ``k0`` x GWS of each task's two grasps (Figs. 19-21 and 23 columns 3-4
    style)."""
    n = len(panels)
    fig = Figure(figsize=(8.5, 3.7 * n), layout="constrained")
    for i, (task, p) in enumerate(panels.items()):
        w = np.asarray(p["wrenches"])
        keep = np.arange(0, len(w), max(1, len(w) // max_points))
        for j, (which, covered) in enumerate(p["covered"].items()):
            ax = fig.add_subplot(n, 2, 2 * i + j + 1, projection="3d")
            f, c = w[keep, :3], np.asarray(covered)[keep]
            ax.scatter(*f[c].T, s=3, c="tab:blue", label=f"covered ({c.sum()})")
            ax.scatter(
                *f[~c].T,
                s=14,
                facecolors="none",
                edgecolors="tab:red",
                label=f"not covered ({(~c).sum()})",
            )
            lo, hi = w[keep, :3].min(axis=0), w[keep, :3].max(axis=0)
            pad = 0.05 * np.maximum(hi - lo, 1e-6)  # the same axes for both grasps
            ax.set_xlim(lo[0] - pad[0], hi[0] + pad[0])
            ax.set_ylim(lo[1] - pad[1], hi[1] + pad[1])
            ax.set_zlim(lo[2] - pad[2], hi[2] + pad[2])
            ax.set_xlabel("Fx (N)")
            ax.set_ylabel("Fy (N)")
            ax.set_zlabel("Fz (N)")
            q = float(p["curves"][which](p["k0"]))
            ax.set_title(f"{task}: {which}, Q(k0={p['k0']:.3g}) = {q:.3f}", fontsize=9)
            ax.legend(fontsize=7, loc="upper left")
    fig.suptitle(
        "Forces the grasp must supply (-TWC) inside k0 x GWS, object frame "
        f"({_tag(source_label)} tasks)"
    )
    return fig


def plot_selection(
    panels: Mapping[str, dict],
    *,
    arm: str,
    source_label: str = "simulated",
    threshold: float | None = None,
    threshold_task: str = "hammer_strike",
) -> Figure:
    """Per task: Q_w and Q_e of the candidates (Fig. 28 right column), the serial choice vs
    threshold and the weighted-sum choice vs weight.

    ``panels``: task -> dict(q_w=(G,), q_e=(G,) NaN = unreachable, sweep=DataFrame(threshold,
    chosen), weights=DataFrame(weight, chosen)). ``threshold`` (the dissertation's) is drawn
    on the panel of ``threshold_task``.
    """
    n = len(panels)
    fig = Figure(figsize=(13, 3.4 * n), layout="constrained")
    for i, (task, p) in enumerate(panels.items()):
        q_w, q_e = np.asarray(p["q_w"]), np.asarray(p["q_e"])
        g = np.arange(1, len(q_w) + 1)
        ax = fig.add_subplot(n, 3, 3 * i + 1)
        ax.bar(g - 0.2, q_w, 0.4, color="tab:blue", label="Q_w (coverage)")
        ax.set_ylabel("Q_w")
        ax.set_ylim(0, 1.05)
        ax.set_xticks(g, [f"G({k})" for k in g])
        ax2 = ax.twinx()
        reach = np.isfinite(q_e)
        if reach.any():
            ax2.bar(g[reach] + 0.2, q_e[reach], 0.4, color="tab:orange", label="Q_e (effort)")
        for k in g[~reach]:
            ax2.annotate(
                "unreachable",
                (k + 0.2, 0.02),
                xycoords=("data", "axes fraction"),
                rotation=90,
                fontsize=7,
                ha="center",
                va="bottom",
            )
        ax2.set_ylabel(f"Q_e on {arm} (N^2 m^2 s)")
        ax.set_title(f"{task}: candidates", fontsize=9)
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper center")
        ax = fig.add_subplot(n, 3, 3 * i + 2)
        s = p["sweep"]
        ax.step(s.threshold, s.chosen + 1, where="post")
        if threshold is not None and task == threshold_task:
            ax.axvline(
                threshold,
                color="0.5",
                ls="-.",
                lw=0.8,
                label=f"dissertation threshold {threshold:g}",
            )
            ax.legend(fontsize=7)
        ax.set_yticks(range(0, len(q_w) + 1), ["none", *(f"G({k})" for k in g)])
        ax.set_xlabel("coverage threshold")
        ax.set_ylabel("serial choice")
        ax.set_title(f"{task}: serial selection vs threshold", fontsize=9)
        ax = fig.add_subplot(n, 3, 3 * i + 3)
        w = p["weights"]
        ax.plot(w.weight, w.chosen + 1, "o-")
        ax.set_yticks(range(0, len(q_w) + 1), ["none", *(f"G({k})" for k in g)])
        ax.set_xlabel("weight of Q_w")
        ax.set_ylabel("weighted-sum choice")
        ax.set_title(f"{task}: weighted sum vs weight", fontsize=9)
    fig.suptitle(f"Force + motion selection on the {arm} ({_tag(source_label)} task data)")
    return fig


def plot_error_study(
    table: pd.DataFrame,
    *,
    x: str,
    xlabel: str,
    source_label: str = "simulated",
    stable: float | None = 0.1,
) -> Figure:
    """Epsilon vs perception error per object (Figs. 49, 51) and the force-closure fraction.

    ``table`` rows: object, ``x`` (error), epsilon (NaN = no grasp), force_closure (bool).
    Several rows per (object, error) are summarised by mean and standard deviation.
    """
    fig = Figure(figsize=(10, 3.8), layout="constrained")
    ax, ax2 = fig.subplots(1, 2)
    for obj, g in table.groupby("object", sort=False):
        s = g.groupby(x).agg(
            mean=("epsilon", "mean"), sd=("epsilon", "std"), fc=("force_closure", "mean")
        )
        (line,) = ax.plot(s.index, s["mean"], "o-", ms=3, label=obj)
        if (g.groupby(x).size() > 1).any():
            ax.fill_between(
                s.index,
                s["mean"] - s.sd.fillna(0),
                s["mean"] + s.sd.fillna(0),
                color=line.get_color(),
                alpha=0.15,
            )
        ax2.plot(s.index, s.fc, "o-", ms=3, label=obj)
    if stable is not None:
        ax.axhline(stable, color="0.5", ls="--", lw=0.8, label=f"epsilon = {stable:g}")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("epsilon (L1)")
    ax.legend(fontsize=7)
    ax2.set_xlabel(xlabel)
    ax2.set_ylabel("fraction force closure")
    ax2.set_ylim(-0.03, 1.03)
    fig.suptitle(f"Planned precision grasps re-closed under {xlabel} ({_tag(source_label)})")
    return fig


def plan_error_figures(
    size: pd.DataFrame,
    thumb: pd.DataFrame,
    *,
    stable: float | None = 0.1,
    source_label: str = "simulated",
) -> dict[str, Figure]:
    """The Fig. 49 (size errors, %) and Fig. 51 (thumb errors, mm) figures by name."""
    size = size.assign(size_error_pct=100 * size.size_error)
    return {
        "size_errors": plot_error_study(
            size,
            x="size_error_pct",
            stable=stable,
            xlabel="object size error (%; < 0 = smaller)",
            source_label=source_label,
        ),
        "thumb_errors": plot_error_study(
            thumb,
            x="thumb_error_mm",
            stable=stable,
            xlabel="thumb position error (mm)",
            source_label=source_label,
        ),
    }


def plot_quality_surface(
    pitch_deg: np.ndarray,
    flexion_deg: np.ndarray,
    epsilon: np.ndarray,
    volume: np.ndarray,
    *,
    title: str,
    source_label: str = "simulated",
) -> Figure:
    """Heat maps with contours of epsilon and GWS volume over thumb pitch x flexion (Fig. 52).

    ``epsilon``, ``volume``: (n_pitch, n_flexion); NaN = no scored grasp (drawn grey), a
    negative epsilon (not force closure) is drawn at 0.
    """
    fig = Figure(figsize=(10, 4), layout="constrained")
    for ax, z, name in zip(
        fig.subplots(1, 2), (epsilon, volume), ("epsilon", "volume"), strict=True
    ):
        z = np.where(np.isfinite(z), np.maximum(z, 0.0), np.nan)
        ax.set_facecolor("0.85")
        m = ax.pcolormesh(
            flexion_deg, pitch_deg, np.ma.masked_invalid(z), shading="nearest", cmap="viridis"
        )
        if np.isfinite(z).sum() > 3 and np.nanmax(z) > 0:
            levels = np.linspace(0, np.nanmax(z), 7)[1:-1]
            ax.contour(
                flexion_deg, pitch_deg, np.nan_to_num(z), levels=levels, colors="w", linewidths=0.6
            )
        if np.isfinite(z).any(axis=1).any():  # each pitch row's best flexion: the ridge
            rows = np.flatnonzero(np.isfinite(z).any(axis=1))
            best = np.nanargmax(np.where(np.isfinite(z[rows]), z[rows], -np.inf), axis=1)
            ax.plot(
                np.asarray(flexion_deg)[best],
                np.asarray(pitch_deg)[rows],
                "w.",
                ms=4,
                label="best flexion per pitch",
            )
            ax.legend(fontsize=7, loc="lower left")
        fig.colorbar(m, ax=ax, label=name)
        ax.set_xlabel("thumb flexion (deg)")
        ax.set_ylabel("thumb pitch (deg)")
        ax.set_title(f"{name} ({_tag(source_label)})", fontsize=9)
    fig.suptitle(title)
    return fig
