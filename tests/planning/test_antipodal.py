"""Antipodal planning of the parallel jaw: pairs, poses, soft pads, plan(), a shared scan."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from taskgrasp.data.store import DatasetStore
from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import get_object
from taskgrasp.models.objects.mesh_import import import_object
from taskgrasp.planning import PlanningInputError, plan
from taskgrasp.planning.antipodal import (
    PAD_TORSION,
    antipodal_pairs,
    antipodal_search,
    jaw_poses,
    pad_evaluator,
    ray_exit,
)
from taskgrasp.planning.evaluate import Evaluator

MU = 0.9
COS_CONE = np.cos(np.arctan(MU))
SCANS = Path("/work/shared/meshes/ocrtoc")


@pytest.fixture(scope="module")
def jaw():
    return HANDS["parallel_jaw"]()


def _planes(obj):
    return [(p.face_normals, np.einsum("ij,ij->i", p.face_normals, p.triangles[:, 0]))
            for p in obj.parts]  # fmt: skip


def test_ray_exit_through_a_box_is_the_opposite_face():
    obj = get_object("box")  # 80 x 60 x 40 mm, centred
    lo, hi = obj.mesh.bounds
    size = hi - lo
    np.testing.assert_allclose(size, [0.08, 0.06, 0.04], atol=1e-9)
    t, n = ray_exit(_planes(obj), [0.01, hi[1], 0.005], [0.0, -1.0, 0.0])
    assert t == pytest.approx(0.06, abs=1e-9)
    np.testing.assert_allclose(n, [0, -1, 0], atol=1e-9)
    assert ray_exit(_planes(obj), [0.0, hi[1] + 0.01, 0.0], [0.0, 1.0, 0.0]) is None


def test_box_pairs_are_its_face_widths_that_fit_the_jaw():
    obj = get_object("box")
    rng = np.random.default_rng(0)
    pairs = antipodal_pairs(obj, rng, 300, mu=MU, max_width=0.075)
    widths = np.array([p.width for p in pairs])
    assert len(pairs) > 150
    # only the 60 and 40 mm widths fit (80 mm > 75 mm), all exactly antipodal
    assert np.all(np.isclose(widths, 0.06, atol=1e-6) | np.isclose(widths, 0.04, atol=1e-6))
    assert max(p.cone for p in pairs) < 1e-6
    wide = antipodal_pairs(obj, np.random.default_rng(0), 300, mu=MU, max_width=0.09)
    assert np.isclose([p.width for p in wide], 0.08, atol=1e-6).sum() > 30


def test_jaw_poses_centre_the_pads_on_the_pair(jaw):
    obj = get_object("box")
    pair = antipodal_pairs(obj, np.random.default_rng(1), 50, mu=MU, max_width=0.075)[0]
    q = jaw.upper.copy()
    for T in jaw_poses(jaw, pair, [0.0, 1.0, 2.5]):
        left = (T @ jaw.frame_pose(q, "left_pad"))[:3, 3]
        right = (T @ jaw.frame_pose(q, "right_pad"))[:3, 3]
        np.testing.assert_allclose(0.5 * (left + right), 0.5 * (pair.p + pair.q), atol=1e-12)
        closing = (right - left) / np.linalg.norm(right - left)
        assert abs(closing @ pair.axis) == pytest.approx(1.0, abs=1e-12)
        assert abs(T[:3, 2] @ pair.axis) < 1e-12  # the approach is perpendicular to the pair


def _check_antipodal(e):
    """A two-pad grasp: opposite normals within the friction cone, the squeeze line inside
    both cones; returns the angle between the normals (rad)."""
    c = e.contacts
    assert set(c.links) == {"left_finger", "right_finger"}  # no body contact (precision)
    (i,), (j,) = ([k for k, n in enumerate(c.links) if n == side] for side in
                  ("left_finger", "right_finger"))  # fmt: skip
    ni, nj = c.normals[i], c.normals[j]  # inward
    assert ni @ nj <= -COS_CONE
    line = (c.points[j] - c.points[i]) / np.linalg.norm(c.points[j] - c.points[i])
    assert line @ ni >= COS_CONE and -line @ nj >= COS_CONE
    return float(np.arccos(np.clip(-ni @ nj, -1, 1)))


@pytest.mark.parametrize("name", ["box", "cylinder"])
def test_antipodal_planner_finds_force_closure_with_opposite_normals(jaw, name):
    obj = get_object(name)
    ev = pad_evaluator(jaw, obj, "precision", mu=MU)
    out = antipodal_search(ev, np.random.default_rng(0), budget=40)
    assert len(out) == ev.n_evaluations == 40
    assert [e.index for e in out] == list(range(40))
    fc = [e for e in out if e.scored and e.force_closure]
    assert len(fc) >= 25  # observed: box 40/40, cylinder 33/40 (the rest touch the body)
    assert all(not e.palm_contact for e in out if e.scored)
    two = [e for e in fc if len(e.contacts) == 2]
    assert len(two) >= 10
    angles = [_check_antipodal(e) for e in two]
    if name == "box":
        assert max(angles) < 1e-3  # parallel faces: exactly opposite normals
    else:  # on the 30 mm cylinder both contacts lie on the side, opposite through the axis
        for e in two:
            r = np.linalg.norm(e.contacts.points[:, 1:], axis=1)
            np.testing.assert_allclose(r, 0.03, atol=1e-3)
        assert max(angles) < np.deg2rad(5)
    # the same grasps with hard point contacts: two points cannot resist the torque about
    # the line through them, the wrench space is degenerate (why the pads are soft)
    hard = Evaluator(jaw, obj, "precision", mu=MU)
    e = two[0]
    assert hard(e.T_object_wrist, e.q_start).rejected == "degenerate"
    assert e.epsilon > 0 and PAD_TORSION == pytest.approx(2 / 3 * 0.9 * 0.005)


def test_plan_with_the_parallel_jaw(jaw, tmp_path):
    r = plan("box", "parallel_jaw", None, "precision", planner="antipodal", budget=30,
             store=DatasetStore(tmp_path))  # fmt: skip
    assert r.planner == "antipodal" and r.n_evaluations == 30 and r.grasps
    assert all(g.force_closure and not g.palm_contact for g in r.grasps)
    assert [g.epsilon for g in r.grasps] == sorted((g.epsilon for g in r.grasps), reverse=True)
    # the jaw's default planner is antipodal; a thumb planner is refused before anything loads
    default = plan("box", "parallel_jaw", None, "precision", budget=30,
                   store=DatasetStore(tmp_path))  # fmt: skip
    assert default.planner == "antipodal" and default.n_evaluations == 30
    with pytest.raises(PlanningInputError, match=r"\(it has no thumb\); use planner=antipodal"):
        plan("box", "parallel_jaw", None, "precision", planner="thumb_refine")
    with pytest.raises(PlanningInputError, match="needs a palm contact; the parallel jaw"):
        plan("box", "parallel_jaw", None, "power", store=DatasetStore(tmp_path))


@pytest.mark.meshes
def test_antipodal_planner_on_a_shared_scan(jaw):
    if not SCANS.is_dir():
        pytest.skip(f"the shared scanned meshes are not at {SCANS}")
    obj = import_object(SCANS / "power_drill.obj")
    ev = pad_evaluator(jaw, obj, "precision", mu=MU)
    out = antipodal_search(ev, np.random.default_rng(0), budget=40)
    fc = [e for e in out if e.scored and e.force_closure]
    assert len(out) == 40 and len(fc) >= 20  # observed: 34 (the other 6 touch the body)
    # contacts lie on the collision parts (the surface the jaw closes on), within 1 mm
    pts = np.concatenate([e.contacts.points for e in fc])
    planes = _planes(obj)
    d = np.min([np.max(pts @ N.T - b, axis=1) for N, b in planes], axis=0)  # < 0 inside
    assert np.abs(d).max() < 1e-3
    for e in fc:
        if len(e.contacts) == 2:
            _check_antipodal(e)
