"""Lazy gap queries (autograsp.LAZY_GAPS) close every hand exactly as querying every link.

The reference is the same closing loop with every moving link queried at every step
(``LAZY_GAPS = False``, the code before issue #18); the frozen fixture of
test_autograsp_reference.py covers the lazy path against older code as well.
"""

from __future__ import annotations

import importlib

import numpy as np
import pytest

from taskgrasp.sim import approach, autograsp, sample_palm_poses, wrist_from_palm

# the module (taskgrasp.sim re-exports the function under the same name)
_ag = importlib.import_module("taskgrasp.sim.autograsp")


def _run(hand, obj, poses, lazy, monkeypatch):
    import pybullet

    calls = {"n": 0}
    real = pybullet.getClosestPoints

    def counted(*args, **kwargs):
        calls["n"] += 1
        return real(*args, **kwargs)

    monkeypatch.setattr(_ag, "LAZY_GAPS", lazy)
    monkeypatch.setattr(pybullet, "getClosestPoints", counted)
    out = [autograsp(hand, obj, T) for T in poses]
    monkeypatch.undo()
    return out, calls["n"]


@pytest.mark.parametrize(
    ("hand_name", "obj_name"), [("shadow", "cylinder"), ("barrett", "mug"), ("shadow", "mug")]
)
def test_lazy_gap_queries_give_the_same_grasps_with_fewer_queries(
    hands, objects, hand_name, obj_name, monkeypatch
):
    hand, obj = hands[hand_name], objects[obj_name]
    poses = []
    for T_palm in sample_palm_poses(obj, np.random.default_rng(5), 25):
        T = approach(hand, obj, wrist_from_palm(hand, T_palm))
        if T is not None:
            poses.append(T)
    lazy, n_lazy = _run(hand, obj, poses, True, monkeypatch)
    every, n_every = _run(hand, obj, poses, False, monkeypatch)
    for a, b in zip(lazy, every, strict=True):
        np.testing.assert_array_equal(a.q, b.q)
        np.testing.assert_array_equal(a.contacts.points, b.contacts.points)
        np.testing.assert_array_equal(a.contacts.normals, b.contacts.normals)
        assert a.contacts.links == b.contacts.links
        assert (a.failure, a.stopped, a.breakaway, a.steps) == (
            b.failure,
            b.stopped,
            b.breakaway,
            b.steps,
        )
    assert n_lazy < 0.9 * n_every  # the point of it: fewer pybullet round trips
