"""Figures comparing a recorded (or synthesised) TWC with a simulated one (Figs. 13-14 style).

Built with :class:`matplotlib.figure.Figure` directly (no pyplot state).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from matplotlib.figure import Figure

from taskgrasp.tasks.compare import UNITS, two_sample_qq
from taskgrasp.tasks.distribution import COMPONENTS

__all__ = ["plot_force_traces", "plot_qq_two_sample"]


def plot_force_traces(traces: Mapping[str, tuple[np.ndarray, np.ndarray]], task: str) -> Figure:
    """One panel per label (e.g. ``"simulated"``, ``"recorded (SYNTHETIC)"``): Fx, Fy, Fz of
    one trial over time. ``traces``: label -> (time (n,) s, wrenches (n, 6) tool frame)."""
    fig = Figure(figsize=(9, 2.8 * len(traces)), layout="constrained")
    axes = fig.subplots(len(traces), 1, squeeze=False)[:, 0]
    for ax, (label, (t, w)) in zip(axes, traces.items(), strict=True):
        for j, c in enumerate(("fx", "fy", "fz")):
            ax.plot(t, w[:, j], lw=0.8, label=c.capitalize())
        ax.set_title(f"{task}: disturbance force, tool frame ({label})", fontsize=9)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("force (N)")
        ax.legend(fontsize=7, loc="upper right")
    return fig


def plot_qq_two_sample(a, b, labels: tuple[str, str], ks: Mapping[str, float] | None = None,
                       task: str = "") -> Figure:  # fmt: skip
    """Q-Q of each of the six components: quantiles of ``b`` (y) against ``a`` (x), with the
    line y = x (same distribution) and, per panel title, the KS statistic if given."""
    fig = Figure(figsize=(10, 6.2), layout="constrained")
    axes = fig.subplots(2, 3)
    for j, comp in enumerate(COMPONENTS):
        ax = axes.flat[j]
        qa, qb = two_sample_qq(a[:, j], b[:, j])
        ax.plot(qa, qb, ".", ms=3)
        lo, hi = min(qa.min(), qb.min()), max(qa.max(), qb.max())
        ax.plot([lo, hi], [lo, hi], "r-", lw=0.8)
        title = f"{comp}" + (f" (KS D={ks[comp]:.2f})" if ks else "")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(f"{labels[0]} quantile ({UNITS[j]})", fontsize=7)
        ax.set_ylabel(f"{labels[1]} quantile ({UNITS[j]})", fontsize=7)
        ax.tick_params(labelsize=6)
    fig.suptitle(f"{task}: Q-Q of {labels[1]} against {labels[0]} task wrenches")
    return fig
