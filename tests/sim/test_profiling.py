"""The candidate profile: same results as unprofiled, stages that add up, nothing left patched."""

from __future__ import annotations

import importlib
import time

import numpy as np
import pybullet
import pytest

from taskgrasp.sim import approach, evaluate_candidate, sample_palm_poses, wrist_from_palm
from taskgrasp.sim.profiling import STAGES, profile_candidates
from taskgrasp.wrench import gws

autograsp_module = importlib.import_module("taskgrasp.sim.autograsp")


def _poses(hand, obj, n, seed=3):
    out = []
    for T_palm in sample_palm_poses(obj, np.random.default_rng(seed), n):
        T = approach(hand, obj, wrist_from_palm(hand, T_palm))
        if T is not None:
            out.append(T)
    return out


@pytest.mark.parametrize("hand_name", ["barrett", "shadow"])
def test_profile_changes_no_result_and_its_stages_sum_to_the_wall_time(hands, objects, hand_name):
    hand, obj = hands[hand_name], objects["cylinder"]
    poses = _poses(hand, obj, 12)
    plain = [evaluate_candidate(hand, obj, T)[1].epsilon for T in poses]
    originals = (
        pybullet.getClosestPoints,
        pybullet.resetBasePositionAndOrientation,
        autograsp_module.grasp_quality,
        autograsp_module.contacts_from_closest_points,
        gws.convex_hull_facets,
        gws.primitive_wrenches,
    )
    with profile_candidates() as prof:
        t0 = time.perf_counter()
        profiled = [evaluate_candidate(hand, obj, T)[1].epsilon for T in poses]
        prof.add_total(time.perf_counter() - t0, len(poses))
        assert pybullet.getClosestPoints is not originals[0]  # wrapped while open
    assert np.array_equal(plain, profiled, equal_nan=True)
    assert (
        pybullet.getClosestPoints,
        pybullet.resetBasePositionAndOrientation,
        autograsp_module.grasp_quality,
        autograsp_module.contacts_from_closest_points,
        gws.convex_hull_facets,
        gws.primitive_wrenches,
    ) == originals
    rows = prof.rows()
    assert [r["stage"] for r in rows] == list(STAGES)
    total_ms = 1e3 * prof.seconds["total"] / len(poses)
    assert sum(r["ms_per_candidate"] for r in rows) == pytest.approx(total_ms, rel=1e-9)
    assert sum(r["share"] for r in rows) == pytest.approx(1.0, rel=1e-12)
    # one wrist placement per candidate; the start check and the final contacts at least
    assert prof.calls["resetBasePositionAndOrientation"] == len(poses)
    assert prof.calls["getClosestPoints"] >= 2 * len(poses)
    scored = sum(np.isfinite(plain))
    assert scored > 0 and prof.seconds["hull"] > 0.0 and prof.seconds["contacts"] > 0.0
