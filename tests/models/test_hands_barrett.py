"""Barrett BH8-280: fingertips vs an independent DH implementation of MODELS.md, coupling,
breakaway (TorqueSwitch), limits, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.models.hands import (
    HANDS,
    HandInputError,
    JointLimitError,
    barrett_bh8_280,
    barrett_clutch,
    barrett_joints_from_motors,
)

DEG = np.pi / 180
# MODELS.md, written out again here (independent of taskgrasp/models/hands/barrett.py).
P = dict(Aw=0.025, A1=0.050, A2=0.070, A3=0.050, Dw=0.076, D3=0.0095, Phi2=0.0, Phi3=42 * DEG)
R = [-1, 1, 0]
J = [1, 1, -1]


def mdh(a, alpha, d, theta):
    """Craig's modified DH: Rx(alpha) Tx(a) Rz(theta) Tz(d)."""
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array(
        [
            [ct, -st, 0, a],
            [st * ca, ct * ca, -sa, -sa * d],
            [st * sa, ct * sa, ca, ca * d],
            [0, 0, 0, 1],
        ]
    )


def dh_tip(k, th1, th2, th3):
    """Tip frame of finger k (0-based) from the MODELS.md table."""
    T = mdh(R[k] * P["Aw"], 0, P["Dw"], R[k] * th1 - np.pi / 2 * J[k])
    T = T @ mdh(P["A1"], np.pi / 2, 0, th2 + P["Phi2"])
    T = T @ mdh(P["A2"], 0, 0, th3 + P["Phi3"])
    return T @ mdh(P["A3"], -np.pi / 2, P["D3"], 0)


@pytest.fixture(scope="module")
def hand():
    return barrett_bh8_280()


def test_structure(hand):
    assert HANDS["barrett"] is barrett_bh8_280
    assert hand.n_joints == 8 and hand.n_motors == 4
    assert hand.motor_names == ("spread", "f1", "f2", "f3")
    assert hand.grasp_types == (
        "power",
        "power_sphere",
        "precision",
        "precision_sphere",
        "lateral_pinch",
    )
    assert hand.thumb_tip_frame == "f3_tip"
    assert hand.fingertip_frames == ("f1_tip", "f2_tip", "f3_tip")
    assert hand.palm_links == ("palm", "f1_knuckle", "f2_knuckle", "f3_knuckle")
    assert "f3_spread" not in hand.joint_names  # the thumb has no spread joint


def test_limits_are_the_published_ranges(hand):
    for n, lo, hi in zip(hand.joint_names, hand.lower, hand.upper, strict=True):
        expected = {"spread": 180, "proximal": 140, "distal": 48}[n.split("_")[1]]
        assert lo == 0.0
        assert hi == pytest.approx(expected * DEG, abs=1e-12)


def test_fingertips_equal_independent_dh(hand):
    rng = np.random.default_rng(7)
    for _ in range(200):
        q = rng.uniform(hand.lower, hand.upper)
        th = dict(zip(hand.joint_names, q, strict=True))
        tips = hand.fingertip_positions(q)
        for k in range(3):
            f = f"f{k + 1}"
            th1 = th.get(f"{f}_spread", 0.0)
            T_ref = dh_tip(k, th1, th[f"{f}_proximal"], th[f"{f}_distal"])
            np.testing.assert_allclose(tips[k], T_ref[:3, 3], atol=1e-12)
            np.testing.assert_allclose(hand.frame_pose(q, f"{f}_tip"), T_ref, atol=1e-12)


def test_dh_check_value_fully_open(hand):
    # th = 0 (by hand): the thumb lies flat along +y, its distal link bent up by Phi3, and the
    # tip frame offset D3 along y3 (the pad side, toward the closing direction)
    tip = hand.fingertip_positions(hand.zero())[2]
    y = P["A1"] + P["A2"] + P["A3"] * np.cos(P["Phi3"]) - P["D3"] * np.sin(P["Phi3"])
    z = P["Dw"] + P["A3"] * np.sin(P["Phi3"]) + P["D3"] * np.cos(P["Phi3"])
    np.testing.assert_allclose(tip, [0.0, y, z], atol=1e-12)


def test_spread_moves_f1_f2_mirror_symmetric(hand):
    q = barrett_joints_from_motors([0.7, 1.0, 1.0, 1.0])
    t = hand.fingertip_positions(q)
    np.testing.assert_allclose(t[0] * [-1, 1, 1], t[1], atol=1e-12)
    q0 = barrett_joints_from_motors([0.0, 1.0, 1.0, 1.0])
    assert abs(t[0, 0]) > abs(hand.fingertip_positions(q0)[0, 0])  # spreading widens


def test_coupling_3_to_1_while_free(hand):
    m = np.linspace(0, 140 * DEG, 50)
    prox, dist = barrett_clutch(m)
    np.testing.assert_allclose(prox, m, atol=1e-15)
    np.testing.assert_allclose(dist, m / 3, atol=1e-15)
    # linear transmission in the model agrees (125:375)
    q = hand.joints_from_motors([0.2, 0.9, 0.6, 0.3])
    np.testing.assert_allclose(q, [0.2, 0.9, 0.3, 0.2, 0.6, 0.2, 0.3, 0.1], atol=1e-15)


def test_breakaway_proximal_stops_distal_continues(hand):
    stop = 0.6
    m = np.linspace(0, 144 * DEG, 200)
    prox, dist = barrett_clutch(m, stop)
    assert np.all(prox <= stop + 1e-15)
    after = m > stop
    np.testing.assert_allclose(prox[after], stop)
    # distal keeps closing at the coupled (1/3) rate after breakaway
    np.testing.assert_allclose(np.diff(dist[after]), np.diff(m[after]) / 3, atol=1e-15)
    assert dist[-1] == pytest.approx(48 * DEG)
    # without contact, the proximal limit (140 deg) stops it like a contact
    prox, dist = barrett_clutch(144 * DEG)
    assert prox == pytest.approx(140 * DEG) and dist == pytest.approx(48 * DEG)
    # per finger in the hand
    q = barrett_joints_from_motors([0.0, 1.2, 1.2, 1.2], proximal_stops=[0.5, np.inf, 0.8])
    np.testing.assert_allclose(q, [0, 0.5, 0.4, 0, 1.2, 0.4, 0.8, 0.4], atol=1e-15)
    hand.check_q(q)  # within limits


def test_joint_limits_respected(hand):
    rng = np.random.default_rng(3)
    for _ in range(100):
        m = rng.uniform([0, 0, 0, 0], [np.pi, 144 * DEG, 144 * DEG, 144 * DEG])
        stops = rng.uniform(0, 150 * DEG, 3)
        q = barrett_joints_from_motors(m, stops)
        assert np.all(q >= hand.lower) and np.all(q <= hand.upper + 1e-12)


def test_bad_input(hand):
    q = hand.zero()
    with pytest.raises(JointLimitError, match="f1_proximal.*must lie in"):
        hand.check_q(np.r_[0.0, 3.0, 0, 0, 0, 0, 0, 0])
    with pytest.raises(JointLimitError, match="f1_spread"):
        hand.fk(np.r_[-0.1, 0, 0, 0, 0, 0, 0, 0])
    with pytest.raises(HandInputError, match=r"shape \(8,\)"):
        hand.fk(q[:4])
    with pytest.raises(HandInputError, match="finite"):
        hand.fk(np.r_[np.nan, q[1:]])
    with pytest.raises(HandInputError, match="NaN"):
        barrett_clutch(np.nan)
    with pytest.raises(HandInputError, match="must lie in"):
        barrett_clutch(3.0)
    with pytest.raises(HandInputError, match="4 finite"):
        barrett_joints_from_motors([0, 1, 1])
    with pytest.raises(HandInputError, match="spread"):
        barrett_joints_from_motors([4.0, 1, 1, 1])
    state = hand.new_state()
    with pytest.raises(JointLimitError):
        state.q = np.full(8, 5.0)
    with pytest.raises(HandInputError, match="rotation"):
        state.set_wrist(np.diag([1.0, 1.0, -1.0, 1.0]))
    with pytest.raises(KeyError, match="no frame"):
        hand.frame_pose(q, "f4_tip")


def test_state_world_poses(hand):
    T = np.eye(4)
    T[:3, 3] = [0.1, -0.2, 0.3]
    state = hand.new_state(barrett_joints_from_motors([0.3, 1, 1, 1]), T)
    np.testing.assert_allclose(
        state.frame_pose("f3_tip"), T @ hand.frame_pose(state.q, "f3_tip"), atol=1e-15
    )


def test_plot_hand_draws_every_primitive(hand):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from taskgrasp.viz.hands import plot_hand

    fig = plot_hand(hand, barrett_joints_from_motors([0.4, 1.0, 1.0, 1.0]))
    ax = fig.axes[0]
    n_capsules = sum(s.kind == "capsule" for s in hand.shapes)
    assert len(ax.collections) >= 3 * n_capsules  # body + 2 caps each, + frame markers
    assert len(ax.lines) >= 12 + len(hand.joints)  # the palm box edges + skeleton
    with pytest.raises(JointLimitError):
        plot_hand(hand, np.full(8, 4.0))
    plt.close(fig)
