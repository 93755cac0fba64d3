"""Autograsp on primitives: force closure, inward normals, contacts on the surface, failures."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from _sim_testlib import open_posture, palm_pose

from taskgrasp.models.hands import HandInputError, barrett_clutch, barrett_joints_from_motors
from taskgrasp.sim import (
    FAILURES,
    GraspFailure,
    approach,
    autograsp,
    evaluate_candidate,
    grasp_quality,
    hand_chains,
    wrist_from_palm,
)

# (hand, object, palm rotation about z in degrees): the closing plane across the object.
CASES = [
    ("barrett", "sphere", 0.0),
    ("barrett", "cylinder", 0.0),
    ("parallel_jaw", "sphere", 90.0),
    ("parallel_jaw", "cylinder", 90.0),
    ("shadow", "sphere", 0.0),
    ("shadow", "cylinder", 45.0),
]


def grasp(hand, obj, rot):
    q0 = open_posture(hand)
    T = approach(hand, obj, wrist_from_palm(hand, palm_pose(rot), q0), q0)
    assert T is not None, "approach found no contact"
    return autograsp(hand, obj, T, q0)


@pytest.mark.parametrize(("hand_name", "obj_name", "rot"), CASES)
def test_force_closure_inward_normals_on_surface(hands, objects, hand_name, obj_name, rot):
    hand, obj = hands[hand_name], objects[obj_name]
    result = grasp(hand, obj, rot)
    assert result.success, result.message
    c = result.contacts
    assert len(c) >= 2 and c.n_links >= 2
    # inward: from the contact toward the interior; convex objects -> toward the COM (origin)
    assert np.all(np.einsum("ij,ij->i", c.normals, -c.points) > 0.0)
    assert np.allclose(np.linalg.norm(c.normals, axis=1), 1.0)
    # on the object surface (trimesh's exact closest point on the object mesh)
    _, dist, _ = trimesh.proximity.closest_point(obj.mesh, c.points)
    assert dist.max() < 2e-4  # well under 1 mm: Bullet's 1 mm hull margin is removed
    # inward, by a point test on the mesh: 2 mm along the normal is inside, 2 mm against it
    # outside (also right at edges, where the normal lies between the face normals)
    assert obj.mesh.contains(c.points + 2e-3 * c.normals).all()
    assert not obj.mesh.contains(c.points - 2e-3 * c.normals).any()
    q = grasp_quality(c, obj.characteristic_length, mu=0.9, m=8)
    assert q.force_closure and q.epsilon > 0.0, q


def test_sphere_normals_are_radial(hands, objects):
    """Analytic case: on a sphere the inward normal is -p / |p| and |p| = r."""
    obj = objects["sphere"]
    r = obj.characteristic_length
    for name in ("barrett", "shadow", "parallel_jaw"):
        c = grasp(hands[name], obj, 90.0 if name == "parallel_jaw" else 0.0).contacts
        p = c.points
        np.testing.assert_allclose(np.linalg.norm(p, axis=1), r, atol=2e-4)
        np.testing.assert_allclose(c.normals, -p / np.linalg.norm(p, axis=1)[:, None], atol=1e-2)


def test_flags_palm_and_fingertip(hands, objects):
    hand = hands["parallel_jaw"]
    c = grasp(hand, objects["sphere"], 90.0).contacts
    assert set(c.links) == {"base", "left_finger", "right_finger"}
    assert c.palm.tolist() == [link == "base" for link in c.links]
    assert c.fingertip.tolist() == [link != "base" for link in c.links]
    assert c.has_palm


def test_barrett_breakaway_distal_keeps_closing(hands, objects):
    """Fingers across the cylinder axis: the proximal links touch, the distal links go on."""
    hand = hands["barrett"]
    result = grasp(hand, objects["cylinder"], 90.0)
    assert result.success
    assert result.breakaway, "expected at least one breakaway"
    for finger, link in result.breakaway.items():
        assert link == f"{finger}_proximal_link"
        assert f"{finger}_proximal_link" in result.contacts.links
        p = result.q[hand.joint_index(f"{finger}_proximal")]
        d = result.q[hand.joint_index(f"{finger}_distal")]
        # coupled motion would give d = p / 3; the distal link flexed well beyond it
        assert d > p / 3 + np.deg2rad(5)
        # and the posture is exactly the TorqueSwitch law at motor 3 d with the stop at p
        assert barrett_clutch(3 * d, p) == pytest.approx((p, d))


def test_barrett_closing_path_is_the_clutch(hands):
    """The inlined closing path equals barrett_joints_from_motors with free proximal links."""
    hand = hands["barrett"]
    chains = hand_chains(hand)
    rng = np.random.default_rng(3)
    m_max = hand.extra["flex_motor_max"]
    for s in rng.uniform(0, 1, 50):
        motors = np.array([0.3, s * m_max, s * m_max, s * m_max])
        q = barrett_joints_from_motors(motors)
        for ch in chains:
            np.testing.assert_allclose(ch.path(s, q), q[list(ch.joints)], atol=1e-12)


def test_shadow_closing_path_is_eigengrasp_1_clipped_bit_for_bit(hands):
    """The Python-float closing path equals numpy's clip(q0 + s amp E1, lower, upper) on the
    chain's joints, bit for bit (the code before issue #18)."""
    hand = hands["shadow"]
    E1 = np.asarray(hand.eigengrasps)[0]
    span = hand.upper - hand.lower
    nz = np.abs(E1) > 1e-12
    amp = float(np.max(span[nz] / np.abs(E1[nz])))
    rng = np.random.default_rng(4)
    for _ in range(40):
        q0 = rng.uniform(hand.lower, hand.upper)
        for s in (*rng.uniform(-0.1, 1.1, 10), 0.0, 1.0):
            for ch in hand_chains(hand):
                i = list(ch.joints)
                ref = np.clip(q0[i] + min(max(s, 0.0), 1.0) * amp * E1[i], hand.lower[i],
                              hand.upper[i])  # fmt: skip
                np.testing.assert_array_equal(ch.path(float(s), q0), ref)


def test_wrist_inside_object_is_labelled_initial_collision(hands, objects):
    for name, hand in hands.items():
        q0 = open_posture(hand)
        T = wrist_from_palm(hand, palm_pose(0.0, distance=0.0), q0)  # palm at the COM
        result, quality = evaluate_candidate(hand, objects["cylinder"], T, q0)
        assert result.failure == "initial_collision", name
        assert result.failure in FAILURES
        assert len(result.contacts) == 0
        assert np.isnan(quality.epsilon) and quality.reason == "initial_collision"
        assert "overlaps the object" in result.message
        with pytest.raises(GraspFailure) as err:
            result.raise_for_failure()
        assert err.value.label == "initial_collision"


def test_hand_far_from_object_is_labelled_no_contact(hands, objects):
    for name, hand in hands.items():
        q0 = open_posture(hand)
        T = wrist_from_palm(hand, palm_pose(0.0, distance=1.0), q0)
        result, quality = evaluate_candidate(hand, objects["sphere"], T, q0)
        assert result.failure == "no_contact", name
        assert len(result.contacts) == 0 and not result.success
        assert set(result.stopped.values()) == {"limit"}  # every finger closed fully
        assert np.isnan(quality.epsilon)


def test_one_contact_is_nan_not_a_score(hands, objects):
    """A lone contact gives no wrench space: NaN with a reason, never 0."""
    hand = hands["parallel_jaw"]
    q0 = open_posture(hand)
    # jaw closing along the cylinder axis: the pads pass under it, only the body touches
    T = approach(hand, objects["cylinder"], wrist_from_palm(hand, palm_pose(0.0), q0), q0)
    result = autograsp(hand, objects["cylinder"], T, q0)
    q = grasp_quality(result.contacts, objects["cylinder"].characteristic_length)
    assert np.isnan(q.epsilon) and q.reason is not None and not q.force_closure


def test_deterministic(hands, objects):
    a = grasp(hands["barrett"], objects["hammer"], 30.0)
    b = grasp(hands["barrett"], objects["hammer"], 30.0)
    assert a.contacts.links == b.contacts.links
    np.testing.assert_array_equal(a.contacts.points, b.contacts.points)
    np.testing.assert_array_equal(a.q, b.q)


def test_bad_pose_is_a_clear_error(hands, objects):
    with pytest.raises(HandInputError, match="proper rotation"):
        autograsp(hands["barrett"], objects["sphere"], np.diag([1.0, 1.0, -1.0, 1.0]))
    with pytest.raises(HandInputError, match="shape"):
        autograsp(hands["barrett"], objects["sphere"], np.eye(3))


def test_contacts_in_object_frame_of_a_nonconvex_object(hands, objects):
    """Hammer (two parts): the contacts lie on its object-frame mesh."""
    obj = objects["hammer"]
    result = grasp(hands["barrett"], obj, 90.0)
    assert result.success
    _, dist, _ = trimesh.proximity.closest_point(obj.mesh, result.contacts.points)
    assert dist.max() < 1e-3


def _self_overlaps(hand, q) -> int:
    """Pairs of non-adjacent links of different chains overlapping by more than 1 mm at ``q``."""
    import pybullet as pb

    from taskgrasp.sim import get_client
    from taskgrasp.sim.autograsp import _self_pairs

    client = get_client()
    lh = client.hand(hand)
    lh.set_q(hand.zero())
    pairs = {ch.name: _self_pairs(pb, lh, ch, 5e-4, 0.05) for ch in hand_chains(hand)}
    lh.set_q(q)
    n = 0
    for ch in hand_chains(hand):
        for name, allowed in zip(ch.links, pairs[ch.name], strict=True):
            rows = pb.getClosestPoints(
                lh.body, lh.body, 0.0, linkIndexA=lh.link_index[name], physicsClientId=client.cid
            )
            n += sum(r[4] in allowed and r[8] < -1e-3 for r in rows)
    return n


def test_self_collision_stops_fingers_at_the_thumb(hands, objects):
    """Closed far from the object the Shadow fingers pass through the thumb unless checked."""
    hand = hands["shadow"]
    T = wrist_from_palm(hand, palm_pose(0.0, distance=1.0))
    free = autograsp(hand, objects["sphere"], T, self_collision=False)
    checked = autograsp(hand, objects["sphere"], T, self_collision=True)
    assert _self_overlaps(hand, free.q) > 0
    assert _self_overlaps(hand, checked.q) == 0
    assert "self_collision" in checked.stopped.values()
    assert checked.failure == "no_contact"  # a hand touching itself is not an object contact


def test_two_jaw_pads_need_soft_fingers(hands, objects):
    """Two hard point contacts are never force closure (no torque about their line); the
    same pads as soft fingers are (the palm contact is left out)."""
    from taskgrasp.sim.contacts import Contacts

    hand, obj = hands["parallel_jaw"], objects["sphere"]
    c = grasp(hand, obj, 90.0).contacts
    pads = ~c.palm
    assert pads.sum() == 2
    only = Contacts(
        c.points[pads], c.normals[pads], c.distances[pads], (), c.palm[pads], c.fingertip[pads]
    )
    hard = grasp_quality(only, obj.characteristic_length)
    soft = grasp_quality(only, obj.characteristic_length, torsional_friction=0.005)
    assert not hard.force_closure and np.isnan(hard.epsilon)
    assert soft.force_closure and soft.epsilon > 0
