"""Figures of force + motion learning from demonstration (dissertation Fig. 9 style).

Built with :class:`matplotlib.figure.Figure` directly (no pyplot state).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Ellipse

from taskgrasp.tasks.lfd import GMM

__all__ = ["plot_gmm_gmr"]


def _ellipse(ax, mean, cov, color, n_sd: float = 2.0) -> None:
    vals, vecs = np.linalg.eigh(cov)
    angle = np.degrees(np.arctan2(vecs[1, -1], vecs[0, -1]))
    w, h = 2 * n_sd * np.sqrt(np.maximum(vals[::-1], 0))
    ax.add_patch(Ellipse(mean, w, h, angle=angle, fc=color, ec=color, alpha=0.25, lw=1.2))


def plot_gmm_gmr(
    demos: Sequence[np.ndarray],
    gmm: GMM,
    t: np.ndarray,
    mean: np.ndarray,
    cov: np.ndarray,
    *,
    outputs: Sequence[str],
    labels: Sequence[str],
    phase_names: Sequence[str] = (),
    source_label: str = "simulated",
) -> Figure:
    """One panel per output dimension over time: the demonstrations (thin grey), the GMM
    components as 2-sd ellipses of their (time, output) marginals, and the GMR mean with a
    +-2 sd band.

    ``demos``: per demonstration a (n_j, D) array ``[t, outputs...]`` in the GMM's column
    order; ``t`` (T,), ``mean`` (T, D-1), ``cov`` (T, D-1, D-1) from :func:`gmr`;
    ``outputs`` the output column names, ``labels`` their axis labels (with units).
    """
    fig = Figure(figsize=(8, 2.9 * len(outputs)), layout="constrained")
    axes = fig.subplots(len(outputs), 1, squeeze=False)[:, 0]
    colors = [f"C{k + 1}" for k in range(len(gmm.weights))]
    for i, (ax, name, label) in enumerate(zip(axes, outputs, labels, strict=True)):
        j = i + 1  # column in the GMM
        for d in demos:
            ax.plot(d[:, 0], d[:, j], color="0.55", lw=0.7)
        for k, c in enumerate(colors):
            idx = [0, j]
            _ellipse(ax, gmm.means[k, idx], gmm.covariances[k][np.ix_(idx, idx)], c)
            tag = phase_names[k] if k < len(phase_names) else f"k={k + 1}"
            ax.annotate(tag, gmm.means[k, idx], fontsize=7, ha="center", color=c)
        sd = np.sqrt(np.maximum(cov[:, i, i], 0))
        ax.fill_between(t, mean[:, i] - 2 * sd, mean[:, i] + 2 * sd, color="C0", alpha=0.2,
                        label="GMR +-2 sd")  # fmt: skip
        ax.plot(t, mean[:, i], "C0", lw=1.8, label="GMR mean")
        ax.set_xlabel("time (s)")
        ax.set_ylabel(label)
        ax.set_title(f"{name}: {len(demos)} demonstrations, {len(gmm.weights)}-component GMM "
                     f"({source_label})", fontsize=9)  # fmt: skip
        ax.legend(fontsize=7, loc="upper right")
    fig.suptitle(f"Force + motion GMM and GMR over time ({source_label} pick and place)")
    return fig
