"""The exact closure pre-test: l1_epsilon equals the hull path on fixed, seeded grasps.

Reference: ``GraspWrenchSpace.from_primitive_wrenches(w, norm="l1")`` (the hull for every
grasp, the code before the pre-test). Force-closure grasps are computed by the same hull, so
their epsilon must be equal bit for bit; non-closure grasps get ``-distance`` from a
least-distance program instead of the hull's ``-||min_norm_point(facets)||`` (the same
quantity by another exact route), equal to 1e-12.
"""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.wrench import DegenerateGraspError, GraspWrenchSpace, primitive_wrenches
from taskgrasp.wrench.gws import l1_epsilon
from taskgrasp.wrench.hull import origin_separation


def _reference(w):
    try:
        g = GraspWrenchSpace.from_primitive_wrenches(w, norm="l1")
    except DegenerateGraspError as err:
        return ("error", err.reason)
    return (float(g.epsilon), bool(g.force_closure))


def _new(w):
    try:
        return l1_epsilon(w)
    except DegenerateGraspError as err:
        return ("error", err.reason)


def _random_grasps(seed: int, n: int):
    """Seeded grasps on a unit sphere: 2-6 contacts, normals tilted off the inward normal."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        k = int(rng.integers(2, 7))
        p = rng.normal(size=(k, 3))
        p /= np.linalg.norm(p, axis=1, keepdims=True)
        nrm = -p + rng.normal(scale=0.4, size=(k, 3))
        nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
        if rng.random() < 0.3:  # some on one side only: never force closure
            p[:, 2] = np.abs(p[:, 2])
        mu = float(rng.choice([0.3, 0.6, 0.9]))
        out.append(primitive_wrenches(p, nrm, char_length=1.0, mu=mu, m=8, check_inward=False))
    return out


def assert_same_quality(pairs):
    """Every (reference, new) pair: same closure/error; equal epsilon (bitwise for closure)."""
    outside = 0
    for ref, new in pairs:
        if ref[0] == "error":
            assert new == ref
            continue
        assert new[1] == ref[1]
        if ref[1]:
            assert new[0] == ref[0]  # the hull's epsilon, bit for bit
        else:
            assert new[0] == pytest.approx(ref[0], abs=1e-12, rel=0)
            outside += 1
    return outside


def test_l1_epsilon_equals_the_hull_path_on_random_grasps():
    grasps = _random_grasps(7, 600)
    pairs = [(_reference(w), _new(w)) for w in grasps]
    outside = assert_same_quality(pairs)
    closure = sum(1 for ref, _ in pairs if ref[0] != "error" and ref[1])
    assert outside > 150 and closure > 100  # both paths exercised
    decided = sum(origin_separation(w.reshape(-1, 6)) is not None for w in grasps)
    assert decided >= 0.95 * outside  # the non-closure grasps skipped the hull


def test_origin_separation_is_the_distance_to_a_simplex_and_none_inside():
    # conv of e_i + c (i = 1..6) and c: a simplex whose nearest point to the origin is c when c
    # is in the positive orthant (every other vertex is farther along each axis)
    c = np.array([0.5, 0.2, 0.1, 0.3, 0.4, 0.6])
    pts = np.vstack([c, c + np.eye(6)])
    assert origin_separation(pts) == pytest.approx(np.linalg.norm(c), rel=1e-13)
    centred = np.vstack([np.eye(6), -np.eye(6)])  # the cross-polytope around the origin
    assert origin_separation(centred) is None
    assert origin_separation(np.vstack([np.eye(6), np.zeros((1, 6))])) is None  # origin a vertex


def _symmetric_grasps():
    """Grasps whose hulls have many coplanar (duplicated after 'Qt') facets: contacts at the
    vertices of a regular polygon or an octahedron, normals exactly inward."""
    out = []
    for k in (3, 4, 6):
        a = 2 * np.pi * np.arange(k) / k
        p = np.column_stack([np.cos(a), np.sin(a), np.zeros(k)])
        for mu in (0.3, 0.9):
            out.append(primitive_wrenches(p, -p, char_length=1.0, mu=mu, m=8))
    p = np.vstack([np.eye(3), -np.eye(3)])
    out.append(primitive_wrenches(p, -p, char_length=1.0, mu=0.5, m=4))
    out.append(primitive_wrenches(p, -p, char_length=1.0, mu=0.5, m=8, torsional_friction=0.1))
    return out


def test_min_facet_offset_is_the_deduplicated_minimum_bit_for_bit():
    """min_facet_offset(hull) == min(convex_hull_facets(points).offsets) exactly, on hulls
    with and without duplicated facets."""
    from taskgrasp.wrench.hull import (
        check_full_rank,
        convex_hull_facets,
        min_facet_offset,
        qhull_hull,
    )

    grasps = _symmetric_grasps() + _random_grasps(11, 80)
    duplicated = 0
    for w in grasps:
        pts = w.reshape(-1, 6)
        try:
            rank = check_full_rank(pts)
        except DegenerateGraspError:
            continue
        hull = qhull_hull(pts, rank=rank)
        facets = convex_hull_facets(pts)
        duplicated += len(facets.offsets) < len(hull.equations)
        assert min_facet_offset(hull) == float(np.min(facets.offsets))
    assert duplicated >= 8  # the symmetric grasps exercise the deduplication


def test_l1_epsilon_equals_the_hull_path_on_symmetric_grasps():
    """The candidate path (no GraspWrenchSpace, deduplication near the minimum only): epsilon
    and force closure bit for bit the GraspWrenchSpace's on force-closure grasps."""
    pairs = [(_reference(w), _new(w)) for w in _symmetric_grasps()]
    assert all(ref[1] for ref, _ in pairs)  # all force closure
    assert all(new == ref for ref, new in pairs)
