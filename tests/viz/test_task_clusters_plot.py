"""The task wrench cluster figure (dissertation Figs. 10, 19-21 style)."""

from __future__ import annotations

import io

import numpy as np
import pytest

from taskgrasp.viz.tasks import plot_wrench_clusters


@pytest.fixture(scope="module")
def clusters():
    rng = np.random.default_rng(0)
    a = np.zeros((500, 6))
    a[:, 2] = -rng.uniform(1.0, 8.0, 500)  # pressure along -z, as a cutting task
    a[:, 0] = 0.6 * -a[:, 2]
    a[:, 5] = 0.13 * -a[:, 2]
    b = rng.normal(0.0, 0.5, (300, 6)) + [0.0, 0.0, 3.0, 0.0, 0.0, 0.0]
    c = np.tile([0.0, 0.0, -5.17, 0.0, 0.0, 0.0], (40, 1))  # a weight held still
    return {"cut": a, "spread": b, "hold": c}


def test_one_force_and_one_torque_panel_per_task(clusters):
    fig = plot_wrench_clusters(clusters, pairs_per_row=2, reference_k={"cut": 8.04})
    axes = fig.axes
    assert len(axes) == 2 * len(clusters)
    assert all(ax.name == "3d" for ax in axes)
    titles = [ax.get_title() for ax in axes]
    assert all("[SIMULATED" in t for t in titles)
    for i, (task, w) in enumerate(clusters.items()):
        force, torque = titles[2 * i], titles[2 * i + 1]
        assert force.startswith(f"{task}: force, k = {np.linalg.norm(w[:, :3], axis=1).max():.2f}")
        assert torque.startswith(f"{task}: torque")
        assert f"{len(w)} wrenches" in force
        assert axes[2 * i].get_xlabel().startswith("Fx") and axes[2 * i + 1].get_zlabel() == (
            "Tz (N m)"
        )
    assert "dissertation k = 8.04 N" in titles[0]
    assert "dissertation" not in titles[2]
    # every panel contains the origin and has equal ranges on its three axes
    for ax in axes:
        lims = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])
        assert np.all(lims[:, 0] <= 0) and np.all(lims[:, 1] >= 0)
        spans = lims[:, 1] - lims[:, 0]
        np.testing.assert_allclose(spans, spans[0], rtol=1e-9)
    # the data is inside the limits of its force panel
    lims = np.array([axes[0].get_xlim(), axes[0].get_ylim(), axes[0].get_zlim()])
    w = clusters["cut"][:, :3]
    assert np.all(w.min(0) >= lims[:, 0]) and np.all(w.max(0) <= lims[:, 1])
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=40)
    assert buf.getvalue()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_source_label_and_the_point_limit(clusters):
    fig = plot_wrench_clusters({"cut": clusters["cut"]}, source_label="recorded", max_points=50)
    assert all("[RECORDED" in ax.get_title() for ax in fig.axes)
    (points, origin) = fig.axes[0].collections
    assert len(points.get_offsets()) <= 50 and len(origin.get_offsets()) == 1


def test_bad_clusters_are_clear_errors(clusters):
    with pytest.raises(ValueError, match="task 'x': expected an \\(n, 6\\) wrench array"):
        plot_wrench_clusters({"x": np.zeros((5, 3))})
    with pytest.raises(ValueError, match="at least one task"):
        plot_wrench_clusters({})
    with pytest.raises(ValueError, match="pairs_per_row must be >= 1"):
        plot_wrench_clusters(clusters, pairs_per_row=0)
