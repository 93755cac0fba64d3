"""Tests of the glove trajectory figure and summary table."""

from __future__ import annotations

import io

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pytest
from matplotlib.figure import Figure

from taskgrasp.data.schemas import GRASP_TYPES
from taskgrasp.recognition.glove_synth import (
    GloveSynthConfig,
    GloveTrajectory,
    generate_glove_trajectories,
    trajectories_to_table,
)
from taskgrasp.viz.glove import plot_trajectories_by_grasp_type, summarise_glove_table


@pytest.fixture(scope="module")
def table() -> pa.Table:
    config = GloveSynthConfig(n_subjects=2, n_trials=2)
    return generate_glove_trajectories(config, np.random.default_rng(3))


def _n_trajectories(table: pa.Table, grasp_type: str) -> int:
    rows = table.filter(pc.equal(table.column("grasp_type"), grasp_type))
    return len(pc.unique(rows.column("trajectory_id")))


def test_figure_has_one_panel_with_data_per_grasp_type(table):
    sensors = ("thumb_mp", "index_pip", "middle_ring_abd")
    fig = plot_trajectories_by_grasp_type(
        table, sensors=sensors, max_per_type=3, source_label="synthetic"
    )
    assert isinstance(fig, Figure)
    assert len(fig.axes) == 12
    assert "synthetic" in fig.get_suptitle()
    for ax, grasp_type in zip(fig.axes, GRASP_TYPES, strict=True):
        assert ax.get_title().startswith(grasp_type)
        shown = min(3, _n_trajectories(table, grasp_type))
        assert shown == 3
        lines = ax.get_lines()
        assert len(lines) == len(sensors) * shown
        for line in lines:
            x, y = line.get_data()
            assert len(x) > 50 and np.all(np.diff(x) > 0)
            assert 0.5 < x[-1] < 3.0  # time in s
            assert np.all((y >= 0) & (y <= 1))
        assert ax.get_xlabel() == "time (s)"
        assert ax.get_ylabel()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=40)
    assert buffer.getvalue()[:8] == b"\x89PNG\r\n\x1a\n"


def test_panels_without_data_say_so(table):
    only_tripod = table.filter(pc.equal(table.column("grasp_type"), "tripod"))
    fig = plot_trajectories_by_grasp_type(only_tripod, max_per_type=2, source_label="recorded")
    with_lines = [ax.get_title().split()[0] for ax in fig.axes if ax.get_lines()]
    assert with_lines == ["tripod"]
    empty = [ax for ax in fig.axes if not ax.get_lines()]
    assert len(empty) == 11
    assert all("no data" in [t.get_text() for t in ax.texts] for ax in empty)


def test_plot_rejects_unknown_sensor(table):
    with pytest.raises(ValueError, match="wrist_bend"):
        plot_trajectories_by_grasp_type(table, sensors=("wrist_bend",))


def test_summary_counts_match_the_table(table):
    summary = summarise_glove_table(table)
    assert list(summary.index) == list(GRASP_TYPES)
    assert summary["n_trajectories"].sum() == len(pc.unique(table.column("trajectory_id")))
    for grasp_type in GRASP_TYPES:
        rows = table.filter(pc.equal(table.column("grasp_type"), grasp_type))
        row = summary.loc[grasp_type]
        assert row["n_trajectories"] == len(pc.unique(rows.column("trajectory_id")))
        assert row["n_subjects"] == 2
        assert row["n_objects"] == len(pc.unique(rows.column("object")))
        assert row["mean_frames"] == pytest.approx(rows.num_rows / row["n_trajectories"])
    assert summary["mean_duration_s"].between(0.5, 3.0).all()


def _trajectory(traj_id: str, grasp_type: str, subject: str, n: int) -> GloveTrajectory:
    return GloveTrajectory(
        traj_id, subject, "pen", grasp_type, 1, np.arange(n) / 100.0, np.full((n, 14), 0.5)
    )


def test_summary_of_a_hand_made_table():
    table = trajectories_to_table(
        [
            _trajectory("b", "tripod", "s01", 3),
            _trajectory("a", "tripod", "s02", 5),
            _trajectory("c", "lateral_pinch", "s01", 11),
            _trajectory("d", "my_new_type", "s01", 2),
        ]
    )
    # shuffled rows: the summary must not depend on row order
    shuffled = table.take(np.random.default_rng(0).permutation(table.num_rows))
    summary = summarise_glove_table(shuffled)
    assert list(summary.index) == [*GRASP_TYPES, "my_new_type"]
    tripod = summary.loc["tripod"]
    assert (tripod["n_trajectories"], tripod["n_subjects"], tripod["n_objects"]) == (2, 2, 1)
    assert tripod["mean_duration_s"] == pytest.approx((0.02 + 0.04) / 2)
    assert tripod["mean_frames"] == pytest.approx(4.0)
    assert summary.loc["lateral_pinch", "mean_duration_s"] == pytest.approx(0.10)
    assert summary.loc["small_wrap", "n_trajectories"] == 0
    assert np.isnan(summary.loc["small_wrap", "mean_frames"])
