"""Combining Q_w and Q_e: weighted sum, serial selection, Pareto front."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taskgrasp.kinematics.combine import pareto_front, serial_selection, weighted_sum
from taskgrasp.kinematics.errors import KinematicsInputError

NAN = float("nan")


def test_serial_selection_reproduces_the_hammer_example_of_fig_28():
    # G(1) high coverage, G(2) unreachable, G(3) low coverage but least effort, G(4) in between
    q_w = [0.80, 0.70, 0.40, 0.50]
    q_e = [9.0, NAN, 2.0, 5.0]
    high = serial_selection(q_w, q_e, threshold=0.75)
    assert high.index == 0 and high.candidates == (0,) and high.reason == "ok"
    mid = serial_selection(q_w, q_e, threshold=0.63)
    assert mid.index == 0 and mid.candidates == (0, 1) and mid.reachable == (0,)
    low = serial_selection(q_w, q_e, threshold=0.3)
    assert low.index == 2
    none = serial_selection(q_w, q_e, threshold=0.9)
    assert none.index is None and "coverage" in none.reason
    unreachable = serial_selection([0.9, 0.8], [NAN, NAN], threshold=0.5)
    assert unreachable.index is None and "reachable" in unreachable.reason


def test_weighted_sum_normalises_and_skips_unreachable():
    q_w = np.array([1.0, 0.5, 0.0, 0.9])
    q_e = np.array([10.0, 5.0, 0.0, NAN])
    score = weighted_sum(q_w, q_e, weight=0.5)
    np.testing.assert_allclose(score[:3], [0.5, 0.5, 0.5])
    assert np.isnan(score[3])
    np.testing.assert_allclose(weighted_sum(q_w, q_e, weight=1.0)[:3], [1.0, 0.5, 0.0])
    np.testing.assert_allclose(weighted_sum(q_w, q_e, weight=0.0)[:3], [0.0, 0.5, 1.0])
    np.testing.assert_allclose(
        weighted_sum(q_w, q_e, weight=0.5, normalisation="max")[:3], [0.5, 0.5, 0.5]
    )
    with pytest.raises(KinematicsInputError, match="weight"):
        weighted_sum(q_w, q_e, weight=2.0)
    with pytest.raises(KinematicsInputError, match="normalisation"):
        weighted_sum(q_w, q_e, normalisation="zscore")


def test_pareto_front_on_a_small_case():
    q_w = [0.9, 0.8, 0.5, 0.95, 0.7]
    q_e = [3.0, 2.0, 2.5, NAN, 1.0]
    np.testing.assert_array_equal(pareto_front(q_w, q_e), [True, True, False, False, True])


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(0, 1), st.one_of(st.floats(0, 100), st.just(NAN))),
        min_size=1,
        max_size=12,
    )
)
def test_pareto_front_properties(pairs):
    q_w = np.array([p[0] for p in pairs])
    q_e = np.array([p[1] for p in pairs])
    front = pareto_front(q_w, q_e)
    ok = np.isfinite(q_e)
    assert not (front & ~ok).any()
    if ok.any():
        assert front.any()
        # the best weighted-sum grasp for any weight in (0, 1) is on the front
        score = weighted_sum(q_w, q_e, weight=0.3)
        assert front[int(np.nanargmax(score))] or np.isclose(np.nanmax(score), score[front].max())
    for i in np.flatnonzero(front):
        dominated = (q_w >= q_w[i]) & (q_e <= q_e[i]) & ((q_w > q_w[i]) | (q_e < q_e[i]))
        assert not dominated.any()


def test_bad_inputs_are_clear_errors():
    with pytest.raises(KinematicsInputError, match="same length"):
        pareto_front([0.1, 0.2], [1.0])
    with pytest.raises(KinematicsInputError, match="finite wrench coverage"):
        serial_selection([NAN], [1.0], threshold=0.5)
    with pytest.raises(KinematicsInputError, match="efforts >= 0"):
        weighted_sum([0.5], [-1.0])
