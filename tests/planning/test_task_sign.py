"""The sign of the task wrench, on physical cases that fail if it is wrong.

A TWC row is the wrench the environment (with gravity) applies to the tool; the grasp must
supply its negative. These tests build the task wrenches from TWC rows exactly as the planner
does (:meth:`TaskWrenches.from_twc`) and score contacts with the planner's own scoring
(:func:`score_contacts`, what :class:`Evaluator` calls after autograsp), so dropping or
doubling the negation anywhere on that path flips their outcome.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from taskgrasp.planning import TaskWrenches
from taskgrasp.planning.evaluate import Evaluation, score_contacts
from taskgrasp.sim.contacts import Contacts

MU = 0.9
G = 9.81


def _contacts(points, normals) -> Contacts:
    p = np.asarray(points, float)
    n = np.asarray(normals, float)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    k = len(p)
    return Contacts(p, n, np.zeros(k), tuple(f"c{i}" for i in range(k)),
                    np.zeros(k, bool), np.ones(k, bool))  # fmt: skip


def _score(contacts: Contacts, twc, char_length: float, f_max: float = np.inf) -> Evaluation:
    task = TaskWrenches.from_twc("t", twc, char_length, f_max=f_max, source="synthetic")
    e = Evaluation(np.eye(4), np.zeros(1), np.zeros(1), contacts, None)
    return score_contacts(e, char_length, task, mu=MU, m=8)


def _weight_under_tilts(mass: float, n: int, max_tilt_deg: float, seed: int = 0) -> np.ndarray:
    """TWC of a tool held still, upright within ``max_tilt_deg``: its weight in its own frame
    (the environment-on-tool convention: ``R^T m g``, g pointing down)."""
    rng = np.random.default_rng(seed)
    axes = rng.normal(size=(n, 3))
    axes[:, 2] = 0.0
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = np.deg2rad(rng.uniform(0.0, max_tilt_deg, n))
    R = Rotation.from_rotvec(axes * angles[:, None]).as_matrix()  # world <- object
    w = np.zeros((n, 6))
    w[:, :3] = np.einsum("nji,j->ni", R, [0.0, 0.0, -mass * G])  # R^T (0, 0, -m g)
    return w


def test_object_resting_on_a_palm_is_held_against_gravity_not_against_a_lift():
    """A 10 cm cube resting on a palm (four contacts under its corners pushing up) with two
    light fingertips on its sides: it supports the weight with the palm alone (total normal
    force m g cos(tilt) <= k0 = m g), but pulling it down out of the palm needs side friction,
    total normal force >= m g / mu > k0."""
    h, m = 0.05, 0.5
    bottom = [[x, y, -h] for x in (-0.04, 0.04) for y in (-0.04, 0.04)]
    sides = [[h, 0.0, 0.0], [-h, 0.0, 0.0]]
    c = _contacts(bottom + sides, [[0, 0, 1]] * 4 + [[-1, 0, 0], [1, 0, 0]])
    length = np.sqrt(3) * h
    hold = _weight_under_tilts(m, 300, 10.0)
    ev = _score(c, hold, length)
    assert ev.force_closure
    assert ev.coverage == 1.0
    assert ev.k_min <= m * G + 1e-9
    lift = -hold  # the environment pulls the cube up, out of the hand
    ev_lift = _score(c, lift, length)
    assert ev_lift.coverage == 0.0
    assert ev_lift.k_min >= m * G * np.cos(np.deg2rad(10.0)) / MU * (1 - 1e-9)


def test_hook_resists_a_pull_along_the_hook_but_not_a_push():
    """Fingers hooked through a handle at x = 0.1 m touch its curved inner surface (four
    contacts, normals tilted by the curvature), pushing the tool toward the hand (+x). A pull
    on the tool away from the hand (-x, the environment's wrench) is resisted, at a total
    normal force proportional to |f|; a push toward the hand is resisted at no scale."""
    yz = [(y, z) for y in (-0.01, 0.01) for z in (-0.005, 0.005)]
    pts = [[0.1, y, z] for y, z in yz]
    c = _contacts(pts, [[1.0, -3.0 * y, -3.0 * z] for y, z in yz])
    length = 0.1
    f = np.linspace(1.0, 5.0, 50)
    pull = np.zeros((50, 6))
    pull[:, 0] = -f  # along the line through the hook and the COM: no torque
    assert not _score(c, pull, length).force_closure
    g = _gauges(c, pull, length)
    assert np.isfinite(g).all()
    np.testing.assert_allclose(g / f, g[0] / f[0], rtol=1e-6)  # positively homogeneous
    assert g[0] / f[0] == pytest.approx(1.0, abs=0.1)  # about |f| of normal force
    push = -pull
    assert np.isinf(_gauges(c, push, length)).all()
    assert _score(c, push, length).coverage == 0.0


def _gauges(c: Contacts, twc, length: float) -> np.ndarray:
    from taskgrasp.wrench import coverage_curve

    task = TaskWrenches.from_twc("t", twc, length, f_max=np.inf, source="synthetic")
    gws = c.wrench_space(length, mu=MU, m=8, check_inward=False)
    lo, _ = gws.gauge_interval(task.required)
    assert coverage_curve(gws, task.required).n_wrenches == len(lo)
    return lo


def test_screwdriver_power_grasp_pushes_into_the_screw():
    """Handle along z (tip at -z), a palm contact on the butt at z = +0.06 and two rings of
    side contacts. Screwing: the screw pushes the tool back toward the hand (+z, environment
    on tool). The palm supplies the push with total normal force |f| (k_min = max |f| = k0);
    the opposite cluster (the tool pulled out toward the tip) needs side friction only:
    k_min >= max |f| / mu."""
    r = 0.015
    ang = np.deg2rad(np.arange(0, 360, 90) + 45)
    ring = [[r * np.cos(a), r * np.sin(a), z] for z in (-0.02, 0.03) for a in ang]
    normals = [[-np.cos(a), -np.sin(a), 0.0] for _ in (0, 1) for a in ang]
    c = _contacts(ring + [[0.0, 0.0, 0.06]], normals + [[0.0, 0.0, -1.0]])
    length = 0.06
    f = np.random.default_rng(1).uniform(4.0, 10.0, 200)
    screw = np.zeros((200, 6))
    screw[:, 2] = f  # the screw pushes the tool back along +z
    ev = _score(c, screw, length)
    assert ev.force_closure
    assert ev.k_min == pytest.approx(f.max(), rel=1e-6)
    assert ev.coverage == 1.0  # at k0 = max |f| (no cap)
    ev_out = _score(c, -screw, length)
    assert ev_out.k_min >= f.max() / MU * (1 - 1e-9)
    # gauge >= |f| / mu, so at k0 = max |f| at most the wrenches with |f| <= mu k0 are covered
    assert ev_out.coverage <= np.mean(f <= MU * f.max()) < 1.0
