"""Physics sanity of the simulated demonstrations (pybullet DIRECT dynamics)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from taskgrasp.models.objects import get_object
from taskgrasp.sim.demonstration import NoContactError, demonstrate
from taskgrasp.tasks.demos import run_trial
from taskgrasp.tasks.spec import load_task
from taskgrasp.tasks.trajectories import TRAJECTORIES, tool_points

G = np.array([0.0, 0.0, -9.81])


def _hold(tool, rotvec, duration=0.5):
    T, ff = TRAJECTORIES["hold"](tool, {"rotvec": rotvec, "duration": duration}, {}, 1e-3)
    return demonstrate(tool, T, environment="free_space", force_ff=ff, require_contact=False)


def test_still_tool_in_free_space_gives_its_weight_in_the_tool_frame():
    tool = get_object("screwdriver")
    d = _hold(tool, [0.0, 0.0, 0.0])
    expected = np.concatenate([tool.mass * G, np.zeros(3)])
    np.testing.assert_allclose(d.wrench[5:], np.broadcast_to(expected, d.wrench[5:].shape),
                               atol=1e-6)  # fmt: skip
    np.testing.assert_allclose(d.contact_wrench, 0.0, atol=0.0)
    assert not d.n_contacts.any()


def test_rotating_the_still_tool_rotates_its_weight():
    tool = get_object("hammer")
    rv = [0.4, -1.1, 0.7]
    d = _hold(tool, rv)
    R = Rotation.from_rotvec(rv).as_matrix()
    np.testing.assert_allclose(d.T_world_tool[-1, :3, :3], R, atol=1e-4)
    f = d.wrench[-20:, :3].mean(0)
    np.testing.assert_allclose(f, R.T @ (tool.mass * G), atol=2e-4)
    np.testing.assert_allclose(np.linalg.norm(f), tool.mass * 9.81, rtol=1e-4)
    np.testing.assert_allclose(d.wrench[-20:, 3:], 0.0, atol=1e-5)


def test_a_demonstration_that_never_touches_the_environment_is_an_error():
    tool = get_object("computer_mouse")
    T = np.tile(np.eye(4), (300, 1, 1))
    T[:, 2, 3] = 0.05  # 5 cm above the table
    with pytest.raises(NoContactError, match="computer_mouse.*never touched.*table"):
        demonstrate(tool, T, environment="table")


@pytest.fixture(scope="module")
def pencil():
    spec = load_task("pencil_writing")
    draw = {"speed": 0.05, "pressure": 1.2, "angle": 0.5, "path": 0.006}
    return spec, run_trial(spec, draw)


def test_pencil_tip_forces_lie_in_the_friction_cone(pencil):
    spec, d = pencil
    mu = spec.env_params["friction"]
    n_checked = 0
    for c in d.contacts:
        for f, n in zip(c["forces"], c["normals"], strict=True):
            fn = f @ n
            ft = np.linalg.norm(f - fn * n)
            assert fn > 0.0
            assert ft <= mu * fn * (1 + 1e-6) + 1e-9
            n_checked += 1
    assert n_checked > 0.9 * len(d.contacts)
    # writing slides the tip: friction is at the cone's boundary in most records
    ratios = [np.linalg.norm(np.cross(c["forces"][0], c["normals"][0])) / (c["forces"][0] @
              c["normals"][0]) for c in d.contacts if len(c["forces"])]  # fmt: skip
    assert np.median(ratios) == pytest.approx(mu, rel=0.02)


def test_pencil_torques_are_tip_cross_force(pencil):
    _, d = pencil
    tip = tool_points(get_object("pencil"))["tip_x+"]
    wc = d.contact_wrench[d.n_contacts > 0]
    assert len(wc) > 100
    np.testing.assert_allclose(wc[:, 3:], np.cross(tip, wc[:, :3]),
                               atol=0.02 * np.abs(wc[:, 3:]).max())  # fmt: skip
    # the torque lever is the tip: |tau| ~ |r_perp| |f_perp| is far from zero
    assert np.abs(wc[:, 3:]).max() > 0.02


def test_recorded_wrench_balances_the_hand(pencil):
    """Newton per record: w (contact + gravity - m a) = -(hand wrench)."""
    _, d = pencil
    np.testing.assert_allclose(d.wrench[:, :3], -d.hand_wrench[:, :3], atol=1e-6)


def test_mouse_friction_opposes_velocity():
    spec = load_task("mouse_sliding")
    d = run_trial(spec, {"speed": 0.1, "pressure": 1.0, "angle": 0.2, "path": 0.08})
    mu = spec.env_params["friction"]
    R = d.T_world_tool[:, :3, :3]
    f_world = np.einsum("nij,nj->ni", R, d.contact_wrench[:, :3])
    v = d.velocity[:, :2]
    fast = np.linalg.norm(v, axis=1) > 0.03
    assert fast.sum() > 50
    ft, vh = f_world[fast, :2], v[fast]
    cos = np.sum(ft * vh, 1) / (np.linalg.norm(ft, axis=1) * np.linalg.norm(vh, axis=1))
    # records are 10 ms window means: at the square's corners the direction turns within a
    # window, so the window's friction lags the end-of-window velocity by a few degrees
    assert np.all(cos < -0.9)
    assert np.median(cos) < -0.9999
    ratio = np.linalg.norm(ft, axis=1) / f_world[fast, 2]  # sliding: Coulomb |f_t| = mu f_n
    np.testing.assert_allclose(ratio, mu, rtol=0.05)
    assert np.median(ratio) == pytest.approx(mu, rel=0.005)


def test_bulb_wrenches_are_axial_force_and_torque_about_the_axis():
    spec = load_task("bulb_screwing")
    d = run_trial(spec, {"speed": 6.0, "pressure": 2.5, "angle": 0.02, "path": 5.0})
    w = d.contact_wrench[d.n_contacts > 0]
    m = np.abs(w).mean(0)
    assert m[0] > 10 * max(m[1], m[2])  # tool x = the screw axis
    assert m[3] > 10 * max(m[4], m[5])
    # screwing in turns the bulb about -z world = -x tool; the thread resists: tx > 0
    assert np.mean(w[:, 3]) > 0 and np.mean(d.T_world_tool[:, 2, 0]) > 0.99
    # the socket pushes back up along the axis, about the demonstrator's push
    assert np.median(w[:, 0]) == pytest.approx(2.5, rel=0.3)


def test_plug_seated_force_is_upward_and_near_the_push():
    spec = load_task("plug_insertion")
    draw = {"speed": 0.04, "pressure": 3.0, "angle": 0.02, "path": 0.0005}
    d = run_trial(spec, draw)
    R = d.T_world_tool[:, :3, :3]
    f_world = np.einsum("nij,nj->ni", R, d.contact_wrench[:, :3])
    assert (d.n_contacts == 0).any() and (d.n_contacts > 0).any()  # approach in free space
    seated = f_world[:, 2] > 0.5 * draw["pressure"]
    assert seated.sum() > 20
    assert np.median(f_world[seated, 2]) == pytest.approx(draw["pressure"], rel=0.4)


def test_trial_variations_are_seeded():
    from taskgrasp.tasks.demos import draw_variations

    spec = dataclasses.replace(load_task("mouse_sliding"), demonstrators=2, trials=3)
    a = draw_variations(spec, np.random.default_rng(3))
    b = draw_variations(spec, np.random.default_rng(3))
    assert a == b and len(a) == 6
    for _, _, draw in a:
        for k, (lo, hi) in spec.variation.items():
            assert lo <= draw[k] <= hi


def test_screwdriver_wrenches_are_axial_force_and_torque_about_the_shaft():
    spec = load_task("screwdriver_screwing")
    d = run_trial(spec, {"speed": 6.0, "pressure": 10.0, "angle": 0.02, "path": 7.0})
    w = d.contact_wrench[d.n_contacts > 0]
    m = np.abs(w).mean(0)
    assert m[0] > 10 * max(m[1], m[2])  # tool x = the shaft
    assert m[3] > 10 * max(m[4], m[5])
    # the blade points down (tool +x = world -z): the screw pushes up (-x) and resists the
    # turn about world -z = tool +x (tx < 0)
    assert np.median(w[:, 0]) == pytest.approx(-10.0, rel=0.2)
    assert np.mean(w[:, 3]) < 0 and np.mean(d.T_world_tool[:, 2, 0]) < -0.99


def test_lifted_mug_carries_its_weight_turning_in_the_tool_frame():
    spec = load_task("mug_lift_pour")
    d = run_trial(spec, {"speed": 0.25, "pressure": 0.2, "angle": 1.5, "path": 0.15})
    tool = get_object("mug")
    free = (d.n_contacts == 0) & (np.linalg.norm(d.acceleration, axis=1) < 1e-3)
    free &= np.linalg.norm(d.omega, axis=1) < 1e-3
    assert free.sum() > 20
    g_tool = np.einsum("nji,j->ni", d.T_world_tool[free, :3, :3], tool.mass * G)
    np.testing.assert_allclose(d.wrench[free, :3], g_tool, atol=1e-3)
    assert (d.n_contacts > 0).any()


def test_hammer_strike_is_an_impulsive_upward_force_far_above_the_static_load():
    spec = load_task("hammer_strike")
    d = run_trial(spec, {"speed": 1.2, "pressure": 0.0, "angle": 0.05, "path": 0.08})
    weight = get_object("hammer").mass * 9.81
    R = d.T_world_tool[:, :3, :3]
    f = np.einsum("nij,nj->ni", R, d.contact_wrench[:, :3])  # world frame
    first = int(np.argmax(d.n_contacts > 0))
    assert first > 0 and d.velocity[first - 1, 2] < -1.0  # moving down fast before impact
    peak = int(np.argmax(f[:, 2]))
    assert peak - first <= 2  # impulsive: the peak comes with the impact
    assert f[peak, 2] > 10 * weight
    assert np.median(f[d.n_contacts > 0, 2]) < 0.5 * f[peak, 2]
