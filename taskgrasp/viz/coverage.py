"""Task wrench coverage figures: Q(k) curves (dissertation Fig. 18).

:func:`figure18_scenarios` rebuilds the three scenarios of Fig. 18 (c)-(e) with two grasps
whose unit GWS have the same kind of shape but different locations (boxes in wrench space,
built as real :class:`~taskgrasp.wrench.gws.GraspWrenchSpace` polytopes) and one task wrench
cluster that lies mostly on the "left" (negative fx) with a scattered "right" tail and one
rare torque spike:

(c) ``k_m1 = k_m2`` and G1 covers at least as much as G2 at every k (G1 dominates);
(d) ``k_m1 > k_m2``, yet G1 covers at least as much as G2 for every ``k < k_m2``;
(e) the curves cross at some ``k_c``: G1 is better below it, G2 above.

The data are synthetic (chosen to show the scenarios), not the dissertation's.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from taskgrasp.wrench.coverage import CoverageCurve, coverage_curve
from taskgrasp.wrench.gws import GraspWrenchSpace

__all__ = [
    "box_gws",
    "figure18_scenarios",
    "figure18_task_wrenches",
    "plot_coverage_curves",
    "plot_figure18",
]

#: Box bounds (fx_min, fx_max, ty_half_range) of G1 and G2 per scenario; other axes +-1.
FIG18_BOXES: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] = {
    "c": ((-3.0, 2.0, 2.0), (-1.5, 2.0, 2.0)),
    "d": ((-3.0, 2.0, 1.0), (-1.2, 1.5, 2.0)),
    "e": ((-3.0, 1.0, 2.0), (-1.2, 2.5, 2.0)),
}

FIG18_TITLES = {
    "c": "(c) $k_{m1} = k_{m2}$: G1 dominates",
    "d": "(d) $k_{m1} > k_{m2}$: G1 better below $k_{m2}$",
    "e": "(e) curves cross at $k_c$",
}


def box_gws(fx_min: float, fx_max: float, ty_half: float) -> GraspWrenchSpace:
    """A box-shaped GWS: ``fx in [fx_min, fx_max]``, ``ty in [-ty_half, ty_half]``, others +-1."""
    lo = np.array([fx_min, -1.0, -1.0, -1.0, -ty_half, -1.0])
    hi = np.array([fx_max, 1.0, 1.0, 1.0, ty_half, 1.0])
    corners = np.array(list(itertools.product((0, 1), repeat=6)), dtype=bool)
    return GraspWrenchSpace(np.where(corners, hi, lo))


def figure18_task_wrenches(seed: int = 0) -> np.ndarray:
    """The synthetic task wrench cluster, shape (1000, 6) (N, arbitrary object frame).

    700 "left" wrenches with ``fx ~ -U(0.5, 1.5)``, 299 "right" ones with fx evenly spread on
    [0.5, 2] (2 N twice), one rare spike ``ty = 1.8``; the other components ~ N(0, 0.02).
    """
    rng = np.random.default_rng(seed)
    w = rng.normal(0.0, 0.02, size=(1000, 6))
    w[:700, 0] = -rng.uniform(0.5, 1.5, size=700)
    w[700:998, 0] = np.linspace(0.5, 2.0, 298)
    w[998, 0] = 2.0
    w[999, 0] = 0.0
    w[999, 4] = 1.8
    return w


def figure18_scenarios(seed: int = 0) -> dict[str, dict[str, CoverageCurve]]:
    """Q(k) curves of G1 and G2 for scenarios ``"c"``, ``"d"`` and ``"e"`` of Fig. 18."""
    w = figure18_task_wrenches(seed)
    return {
        s: {"G1": coverage_curve(box_gws(*b1), w), "G2": coverage_curve(box_gws(*b2), w)}
        for s, (b1, b2) in FIG18_BOXES.items()
    }


def plot_coverage_curves(
    curves: Mapping[str, CoverageCurve],
    *,
    ax: Axes | None = None,
    k_max: float | None = None,
    k0: float | None = None,
    title: str | None = None,
) -> Figure:
    """Step plot of Q(k) for several grasps.

    Parameters
    ----------
    curves : mapping of label to CoverageCurve
    ax : matplotlib Axes, optional
        Axes to draw into; a new Figure is made otherwise.
    k_max : float, optional
        Right end of the k axis (default: 1.15 x the largest finite k_min).
    k0 : float, optional
        Draw a vertical line at the chosen scale k0 (eq. 4.10).
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
        The figure holding ``ax`` (never shown; call ``savefig``).
    """
    if ax is None:
        fig = Figure(figsize=(4.5, 3.4), layout="constrained")
        ax = fig.add_subplot()
    else:
        fig = ax.figure
    kms = [c.k_min for c in curves.values() if np.isfinite(c.k_min)]
    if k_max is None:
        k_max = 1.15 * max(kms) if kms else 1.0
    for label, c in curves.items():
        k, q = c.steps()
        keep = k <= k_max
        ks = np.append(k[keep], k_max)
        qs = np.append(q[keep], c(k_max))
        (line,) = ax.step(ks, qs, where="post", label=f"{label} ($k_m$ = {c.k_min:.3g})")
        if np.isfinite(c.k_min) and c.k_min <= k_max:
            ax.axvline(c.k_min, color=line.get_color(), lw=0.8, ls=":")
    if k0 is not None:
        ax.axvline(k0, color="k", lw=0.8, ls="--", label=f"$k_0$ = {k0:.3g}")
    ax.set_xlim(0.0, k_max)
    ax.set_ylim(0.0, 1.02)
    ax.set_xlabel("scale k (sum of normal contact forces, N)")
    ax.set_ylabel("task wrench coverage Q(k)")
    if title:
        ax.set_title(title, fontsize="medium")
    ax.legend(loc="lower right", fontsize="small")
    return fig


def plot_figure18(
    scenarios: Mapping[str, Mapping[str, CoverageCurve]] | None = None, *, seed: int = 0
) -> Figure:
    """The three Q(k) scenarios of dissertation Fig. 18 (c)-(e), one panel each.

    Parameters
    ----------
    scenarios : mapping, optional
        ``{"c": {"G1": curve, "G2": curve}, ...}``; default :func:`figure18_scenarios`.
    seed : int
        Seed of the synthetic task wrenches when ``scenarios`` is not given.

    Returns
    -------
    matplotlib.figure.Figure
    """
    scenarios = figure18_scenarios(seed) if scenarios is None else scenarios
    fig = Figure(figsize=(4.2 * len(scenarios), 3.5), layout="constrained")
    axes = fig.subplots(1, len(scenarios), squeeze=False)[0]
    k_max = 1.1 * max(c.k_min for s in scenarios.values() for c in s.values())
    for ax, (name, curves) in zip(axes, scenarios.items(), strict=True):
        plot_coverage_curves(curves, ax=ax, k_max=k_max, title=FIG18_TITLES.get(name, name))
    return fig
