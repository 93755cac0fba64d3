"""The thumb-constrained search space (dissertation 6.3, eqs. 6.7-6.12) and its grid search."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import get_object
from taskgrasp.models.objects.labels import label_object
from taskgrasp.planning.evaluate import Evaluator
from taskgrasp.planning.search import (
    ThumbCandidate,
    coarse_to_fine,
    grid_search,
    palm_gap,
    score_key,
    snap_palm,
    thumb_candidate,
)
from taskgrasp.planning.thumb import (
    PlanningInputError,
    SearchGrid,
    pad_target,
    thumb_pad,
    wrist_from_thumb,
)

DEG = np.pi / 180


@pytest.fixture(scope="module")
def barrett():
    return HANDS["barrett"]()


@pytest.fixture(scope="module")
def cylinder_labels():
    obj = get_object("cylinder")
    return obj, label_object(obj, np.random.default_rng(0))


def test_barrett_pad_is_the_f3_tip_frame(barrett):
    pad = thumb_pad(barrett)
    assert pad.link == "f3_distal_link"
    np.testing.assert_allclose(pad.T_link_pad, barrett.frame_map["f3_tip"].T_link_frame, atol=1e-12)
    assert pad.radius == pytest.approx(0.0095)


@pytest.mark.parametrize("pitch_deg", [0.0, -30.0, -60.0])
@pytest.mark.parametrize("flexion_deg", [0.0, 45.0, 90.0])
def test_candidate_puts_the_thumb_tip_on_the_label_along_its_direction(
    barrett, cylinder_labels, pitch_deg, flexion_deg
):
    obj, labels = cylinder_labels
    pad = thumb_pad(barrett)
    i = 5
    c = ThumbCandidate(i, 1, pitch_deg * DEG, flexion_deg * DEG, 0.0)
    T_wrist, q = thumb_candidate(barrett, pad, labels, c)
    T_pad = T_wrist @ barrett.fk(q)[pad.link] @ pad.T_link_pad  # forward kinematics, object frame
    p, n, d = labels.positions[i], labels.normals[i], labels.directions[i]
    cap_centre = T_pad[:3, 3] - pad.radius * T_pad[:3, 2]
    # the fingertip cap touches the surface at the label for every pitch
    np.testing.assert_allclose(cap_centre, p + pad.radius * n, atol=1e-12)
    assert np.linalg.norm(cap_centre - pad.radius * n - p) < 1e-9
    t = d - (d @ n) * n
    t /= np.linalg.norm(t)
    a = pitch_deg * DEG
    np.testing.assert_allclose(T_pad[:3, 0], np.cos(a) * t + np.sin(a) * n, atol=1e-12)
    # thumb joints are the searched flexion (motor) with the 1/3 distal coupling (eq. 6.10)
    assert q[barrett.joint_index("f3_proximal")] == pytest.approx(flexion_deg * DEG)
    assert q[barrett.joint_index("f3_distal")] == pytest.approx(flexion_deg * DEG / 3)


def test_search_space_has_three_dimensions(barrett, cylinder_labels):
    """Eq. 6.12: with the thumb tip fixed, (pitch, flexion, spread) -> (wrist pose, posture)
    has rank 3; the wrist alone depends on pitch and flexion only (rank 2)."""
    _, labels = cylinder_labels
    pad = thumb_pad(barrett)

    def f(x):
        T, q = thumb_candidate(barrett, pad, labels, ThumbCandidate(3, 1, *x))
        return np.concatenate([T[:3, :].ravel(), q])

    x0 = np.array([-20 * DEG, 40 * DEG, 30 * DEG])
    h = 1e-6
    J = np.column_stack([(f(x0 + h * e) - f(x0 - h * e)) / (2 * h) for e in np.eye(3)])
    s = np.linalg.svd(J, compute_uv=False)
    assert s[2] > 1e-3 * s[0]  # full rank 3
    wrist = J[:12]
    sw = np.linalg.svd(wrist, compute_uv=False)
    assert sw[1] > 1e-3 * sw[0] and sw[2] < 1e-8 * sw[0]  # the spread does not move the wrist


def test_grid_sizes():
    g = SearchGrid()
    assert len(g.pitches()) == 25 and len(g.flexions()) == 29  # -90..30, 0..140 at 5 degrees
    np.testing.assert_allclose(g.pitches()[[0, -1]], [-90 * DEG, 30 * DEG], atol=1e-12)
    d = SearchGrid.dissertation()
    assert d.per_label == 13 * 19 == 247  # "around 250 candidate grasps" per label (6.3.2)
    assert 162 * d.per_label == 40_014  # the tote tool's labels: the ~40,250 of the text


def test_bad_inputs_are_named():
    with pytest.raises(PlanningInputError, match="pitch"):
        SearchGrid(pitch=(0.1, -0.1))
    with pytest.raises(PlanningInputError, match="tangential"):
        pad_target([0, 0, 0], [0, 0, 1], [0, 0, 1], 0.0, radius=0.01)
    with pytest.raises(PlanningInputError, match="unknown"):
        Evaluator(HANDS["barrett"](), get_object("sphere"), "big_wrap")


def test_wrist_from_thumb_inverts_forward_kinematics(barrett):
    pad = thumb_pad(barrett)
    q = barrett.zero()
    T_pad = pad_target([0.01, 0.02, 0.03], [0, 0, 1], [1, 0, 0], -0.3, radius=pad.radius)
    T_wrist = wrist_from_thumb(barrett, pad, q, T_pad)
    np.testing.assert_allclose(T_wrist @ barrett.fk(q)[pad.link] @ pad.T_link_pad, T_pad,
                               atol=1e-12)  # fmt: skip


def test_palm_snap_brings_the_palm_to_contact(barrett, cylinder_labels):
    obj, labels = cylinder_labels
    pad = thumb_pad(barrett)
    snapped = 0
    for i in range(0, len(labels), 10):
        for pitch, flex in itertools.product(range(-60, 1, 5), (70, 80, 90)):
            c = ThumbCandidate(i, 1, pitch * DEG, flex * DEG, 0.0)
            s = snap_palm(barrett, obj, pad, labels, c, 2.5 * DEG)
            if s is not c:
                snapped += 1
                assert abs(s.pitch - c.pitch) <= 2.5 * DEG + 1e-12
                T, q = thumb_candidate(barrett, pad, labels, s)
                assert 0.0 <= palm_gap(barrett, obj, T, q) <= 1e-3
    assert snapped >= 3


@pytest.mark.parametrize("object_name", ["sphere", "cylinder"])
@pytest.mark.parametrize("grasp_type", ["power", "precision"])
def test_grid_finds_force_closure_grasps_of_the_requested_type(barrett, object_name, grasp_type):
    obj = get_object(object_name)
    labels = label_object(obj, np.random.default_rng(1))
    ev = Evaluator(barrett, obj, grasp_type)
    grid = SearchGrid(step=10 * DEG)
    evals = grid_search(ev, labels, grid, label_ids=range(0, len(labels), len(labels) // 4))
    assert ev.n_evaluations == len(evals)
    assert [e.index for e in evals] == list(range(len(evals)))
    fc = [e for e in evals if e.scored and e.force_closure]
    assert len(fc) >= 3
    assert max(e.epsilon for e in fc) > 0.1
    # Table 3: every scored power grasp touches the palm, no scored precision grasp does
    scored = [e for e in evals if e.scored]
    assert all(e.palm_contact == (grasp_type == "power") for e in scored)
    wrong = "palm_required" if grasp_type == "power" else "palm_forbidden"
    assert all(not e.scored for e in evals if e.rejected == wrong)


def test_coarse_to_fine_spends_fewer_evaluations_and_finds_a_grid_best(barrett, cylinder_labels):
    obj, labels = cylinder_labels
    ids = range(0, len(labels), len(labels) // 7)
    grid = SearchGrid.dissertation()
    full = grid_search(Evaluator(barrett, obj, "precision"), labels, grid, label_ids=ids)
    fast = coarse_to_fine(Evaluator(barrett, obj, "precision"), labels, grid, label_ids=ids)
    best_full = max(full, key=score_key)
    best_fast = max(fast, key=score_key)
    # observed: 18% of the grid's evaluations, best epsilon 0.85 of the grid's (this is the
    # hardest case we measured; mug/sphere/cylinder-power found the grid's best exactly)
    assert len(fast) < 0.2 * len(full)
    assert best_fast.epsilon >= 0.8 * best_full.epsilon


def test_palm_reach_bounds_the_palm_motion_of_a_pitch_change(barrett, cylinder_labels):
    """Rotating about the fingertip cap by da moves every palm point by <= reach * da."""
    from taskgrasp.planning.search import palm_reach

    _, labels = cylinder_labels
    pad = thumb_pad(barrett)
    c = ThumbCandidate(2, 1, -20 * DEG, 60 * DEG, 0.0)
    T0, q = thumb_candidate(barrett, pad, labels, c)
    moved = 0.0
    for da in (0.01, 0.05):
        T1, _ = thumb_candidate(
            barrett, pad, labels, ThumbCandidate(2, 1, c.pitch + da, c.flexion, 0)
        )
        for sh, T_base_shape in barrett.shape_poses(q):
            if sh.link in barrett.palm_links:
                p0, p1 = (T0 @ T_base_shape)[:3, 3], (T1 @ T_base_shape)[:3, 3]
                moved = max(moved, np.linalg.norm(p1 - p0) / da)
    reach = palm_reach(barrett, pad, q)
    assert moved <= reach  # shape centres move by at most reach * angle
    assert moved > 0.3 * reach  # and the bound is not vacuous


def test_support_plane_rejects_hands_through_the_table(barrett):
    """Lowest points of primitives against analytic values; a table under the object
    rejects every candidate whose hand reaches below it, and only those."""
    from taskgrasp.planning.evaluate import lowest_point, table_support

    obj = get_object("box")
    n, offset = table_support(obj)
    v = np.asarray(obj.mesh.vertices) @ n
    assert offset == pytest.approx(v.min())
    T = np.eye(4)
    T[:3, 3] = 0.5 * n  # hand high above: its lowest point is 0.5 m + the lowest shape offset
    low0 = lowest_point(barrett, barrett.zero(), np.eye(4), n)
    assert lowest_point(barrett, barrett.zero(), T, n) == pytest.approx(low0 + 0.5)
    labels = label_object(obj, np.random.default_rng(0))
    free = Evaluator(barrett, obj, "precision")
    table = Evaluator(barrett, obj, "precision", support=(n, offset))
    grid = SearchGrid(step=15 * DEG)
    a = grid_search(free, labels, grid, label_ids=range(0, len(labels), 8))
    b = grid_search(table, labels, grid, label_ids=range(0, len(labels), 8))
    assert len(a) == len(b) and table.n_evaluations == len(b)
    hit = [y for y in b if y.rejected == "support_collision"]
    assert hit  # some candidates come from below the box
    for x, y in zip(a, b, strict=True):
        if y.rejected != "support_collision":
            assert y.rejected == x.rejected and y.epsilon == x.epsilon or np.isnan(x.epsilon)
            for q in (y.q_start, y.q):
                assert lowest_point(barrett, q, y.T_object_wrist, n) >= offset - 1e-4
