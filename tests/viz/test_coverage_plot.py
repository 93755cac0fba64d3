import io

import numpy as np
import pytest
from matplotlib.figure import Figure

from taskgrasp.viz.coverage import (
    figure18_scenarios,
    plot_coverage_curves,
    plot_figure18,
)


@pytest.fixture(scope="module")
def scenarios():
    return figure18_scenarios(seed=0)


def _grid(km):
    return np.linspace(1e-3, 1.2 * km, 4000)


def test_scenario_c_same_k_m_and_g1_dominates(scenarios):
    g1, g2 = scenarios["c"]["G1"], scenarios["c"]["G2"]
    assert g1.k_min == g2.k_min
    k = _grid(g1.k_min)
    assert np.all(g1(k) >= g2(k)) and np.any(g1(k) > g2(k))


def test_scenario_d_g1_better_below_smaller_k_m(scenarios):
    g1, g2 = scenarios["d"]["G1"], scenarios["d"]["G2"]
    assert g1.k_min > g2.k_min
    k = _grid(g2.k_min)
    below = k < g2.k_min
    assert np.all(g1(k[below]) >= g2(k[below])) and np.any(g1(k) > g2(k))
    assert g2(g2.k_min) == 1.0 > g1(g2.k_min)


def test_scenario_e_curves_cross(scenarios):
    g1, g2 = scenarios["e"]["G1"], scenarios["e"]["G2"]
    k = _grid(max(g1.k_min, g2.k_min))
    d = g1(k) - g2(k)
    first_g1 = np.argmax(d > 0)
    assert d[first_g1] > 0 and np.any(d[first_g1:] < 0)  # G1 ahead first, G2 ahead later
    kc = k[first_g1 + np.argmax(d[first_g1:] < 0)]
    assert kc < min(g1.k_min, g2.k_min)


def test_figure18_has_three_panels_with_two_curves(scenarios):
    fig = plot_figure18(scenarios)
    assert isinstance(fig, Figure)
    assert len(fig.axes) == 3
    for ax in fig.axes:
        steps = [ln for ln in ax.get_lines() if ln.get_label().startswith("G")]
        assert len(steps) == 2
        y = np.concatenate([ln.get_ydata() for ln in steps])
        assert y.min() >= 0 and y.max() == 1.0
    fig.savefig(io.BytesIO(), format="png")


def test_plot_coverage_curves_into_given_axes(scenarios):
    fig = Figure()
    ax = fig.add_subplot()
    out = plot_coverage_curves(scenarios["e"], ax=ax, k0=1.1, title="crossing")
    assert out is fig and ax.get_title() == "crossing"
    assert any("k_0" in ln.get_label() for ln in ax.get_lines())
