"""Figures of the task model: wrench clusters (Figs. 10, 19-21 style) and Q-Q plots (Fig. 15).

Built with :class:`matplotlib.figure.Figure` directly (no pyplot state).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from matplotlib.figure import Figure

from taskgrasp.tasks.distribution import COMPONENTS, DISTRIBUTIONS, qq_points

__all__ = ["plot_qq", "plot_wrench_clusters"]


def plot_wrench_clusters(
    clusters: Mapping[str, np.ndarray], *, source_label: str = "simulated", max_points: int = 2000
) -> Figure:
    """One row per task: the TWC projected to force space (Fx, Fy, Fz) and torque space.

    ``clusters``: task -> (n, 6) wrenches (tool frame, N and N m). At most ``max_points``
    evenly spaced rows are drawn per task.
    """
    fig = Figure(figsize=(9, 3.8 * len(clusters)), layout="constrained")
    for i, (task, w) in enumerate(clusters.items()):
        w = np.asarray(w)[:: max(1, len(w) // max_points)]
        for j, (sl, lab, unit) in enumerate(((slice(0, 3), "F", "N"), (slice(3, 6), "T", "N m"))):
            ax = fig.add_subplot(len(clusters), 2, 2 * i + j + 1, projection="3d")
            x = w[:, sl]
            ax.scatter(x[:, 0], x[:, 1], x[:, 2], s=2, alpha=0.4,
                       c=np.arange(len(x)), cmap="viridis")  # fmt: skip
            ax.scatter([0], [0], [0], marker="+", s=60, c="k")
            ax.set_xlabel(f"{lab}x ({unit})")
            ax.set_ylabel(f"{lab}y ({unit})")
            ax.set_zlabel(f"{lab}z ({unit})")
            ax.set_title(f"{task}: {'force' if j == 0 else 'torque'} ({source_label})", fontsize=9)
    fig.suptitle(f"Task wrench clusters, tool frame, torque about the COM ({source_label} data)")
    return fig


def plot_qq(
    clusters: Mapping[str, np.ndarray],
    *,
    components: tuple[str, ...] = ("fx", "fy", "fz"),
    source_label: str = "simulated",
    max_points: int = 1000,
) -> Figure:
    """Q-Q plots of each task's wrench components against uniform and normal (Fig. 15 style).

    Rows: tasks x distributions; columns: ``components``. Each panel has its least-squares line.
    """
    rows = [(t, d) for t in clusters for d in DISTRIBUTIONS]
    fig = Figure(figsize=(3.0 * len(components), 2.5 * len(rows)), layout="constrained")
    axes = fig.subplots(len(rows), len(components), squeeze=False)
    for r, (task, dist) in enumerate(rows):
        w = np.asarray(clusters[task])
        for c, comp in enumerate(components):
            ax = axes[r, c]
            x = w[:, COMPONENTS.index(comp)]
            if np.ptp(x) <= 0:
                ax.text(0.5, 0.5, "constant", ha="center", transform=ax.transAxes)
                continue
            q, xs = qq_points(x, dist)
            step = max(1, len(q) // max_points)
            ax.plot(q[::step], xs[::step], ".", ms=2)
            a, b = np.polyfit(q, xs, 1)
            ax.plot(q[[0, -1]], a * q[[0, -1]] + b, "r-", lw=0.8)
            r_ = np.corrcoef(q, xs)[0, 1]
            ax.set_title(f"{task}: {comp} vs {dist} (r={r_:.3f})", fontsize=8)
            ax.set_xlabel(f"standard {dist} quantile", fontsize=7)
            ax.set_ylabel(f"{comp} quantile", fontsize=7)
            ax.tick_params(labelsize=6)
    fig.suptitle(f"Q-Q plots of task wrenches ({source_label} data)")
    return fig
