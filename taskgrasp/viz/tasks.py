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
    clusters: Mapping[str, np.ndarray],
    *,
    source_label: str = "simulated",
    max_points: int = 2000,
    pairs_per_row: int = 2,
    reference_k: Mapping[str, float] | None = None,
) -> Figure:
    """Per task, the TWC projected to force space (Fx, Fy, Fz) and torque space (Tx, Ty, Tz):
    one pair of 3-D scatters per task, like the dissertation's Figs. 10 and 19-21.

    Parameters
    ----------
    clusters : mapping task -> (n, 6) array
        Wrenches ``[fx, fy, fz, tx, ty, tz]`` (tool frame, torque about the COM, N and N m).
    source_label : str
        Data source (``simulated``, ``recorded`` ...), printed in upper case on every panel.
    max_points : int
        At most this many evenly spaced rows are drawn per task.
    pairs_per_row : int
        Task panel pairs side by side per figure row.
    reference_k : mapping task -> float, optional
        Published largest task force (the dissertation's k, N), shown beside ours.

    Returns
    -------
    matplotlib.figure.Figure
        Points coloured by their force (torque) magnitude; the origin is marked with ``+``
        and each force panel's title gives the cluster's largest force ``k`` and its mean.
    """
    if not clusters:
        raise ValueError("plot_wrench_clusters: expected at least one task; got an empty mapping")
    if pairs_per_row < 1:
        raise ValueError(f"plot_wrench_clusters: pairs_per_row must be >= 1; got {pairs_per_row}")
    label = source_label.upper()
    data = {}
    for task, w in clusters.items():
        w = np.asarray(w, float)
        if w.ndim != 2 or w.shape[1] != 6 or len(w) == 0:
            raise ValueError(
                f"plot_wrench_clusters: task {task!r}: expected an (n, 6) wrench array with "
                f"n >= 1, got shape {w.shape}"
            )
        data[task] = w
    n = len(data)
    ncols = min(pairs_per_row, n)
    nrows = -(-n // ncols)
    fig = Figure(figsize=(8.4 * ncols, 4.2 * nrows), layout="constrained")
    for i, (task, w) in enumerate(data.items()):
        row, col = divmod(i, ncols)
        shown = w[:: max(1, -(-len(w) // max_points))]
        fmag = np.linalg.norm(w[:, :3], axis=1)
        tmag = np.linalg.norm(w[:, 3:], axis=1)
        for j, (sl, lab, unit) in enumerate(((slice(0, 3), "F", "N"), (slice(3, 6), "T", "N m"))):
            ax = fig.add_subplot(nrows, 2 * ncols, row * 2 * ncols + 2 * col + j + 1,
                                 projection="3d")  # fmt: skip
            x = shown[:, sl]
            ax.scatter(x[:, 0], x[:, 1], x[:, 2], s=2, alpha=0.5, c=np.linalg.norm(x, axis=1),
                       cmap="viridis", rasterized=True)  # fmt: skip
            ax.scatter([0], [0], [0], marker="+", s=80, c="r", depthshade=False)
            # a cube around the cluster and the origin: equal scales on the three axes
            lo = np.minimum(x.min(0), 0.0)
            hi = np.maximum(x.max(0), 0.0)
            mid, half = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-6) * 1.05
            for setter, m in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), mid, strict=True):
                setter(m - half, m + half)
            ax.set_box_aspect((1, 1, 1))
            for setter, c in zip((ax.set_xlabel, ax.set_ylabel, ax.set_zlabel), "xyz",
                                 strict=True):  # fmt: skip
                setter(f"{lab}{c} ({unit})", fontsize=7, labelpad=-2)
            ax.tick_params(labelsize=6, pad=0)
            if j == 0:
                title = f"{task}: force, k = {fmag.max():.2f} N (mean {fmag.mean():.2f} N)"
                if reference_k and task in reference_k:
                    title += f"\ndissertation k = {float(reference_k[task]):.2f} N"
            else:
                title = f"{task}: torque, max {tmag.max():.3f} N m"
            ax.set_title(f"{title}\n[{label}, {len(w)} wrenches]", fontsize=8)
    fig.suptitle(
        f"Task wrench clusters ({label} data): tool frame, torque about the COM; "
        "points coloured by magnitude, + = origin"
    )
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
