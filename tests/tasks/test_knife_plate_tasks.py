"""Physics sanity of the knife (cutting, butter spreading) and plate-to-shelf demonstrations."""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.models.objects import get_object
from taskgrasp.sim.demonstration import ControllerGains, demonstrate
from taskgrasp.tasks.demos import run_trial
from taskgrasp.tasks.spec import load_task
from taskgrasp.tasks.trajectories import TRAJECTORIES

G = np.array([0.0, 0.0, -9.81])
CUT = {"speed": 0.1, "pressure": 6.0, "angle": 0.15, "path": 0.08}
SPREAD = {"speed": 0.14, "pressure": 2.5, "angle": 0.2, "path": 0.07}
PLATE = {"speed": 0.3, "pressure": 0.5, "angle": 0.1, "path": 0.06}


def _world(d, v, rows=slice(None)):
    """Tool-frame vectors ``v`` of a demonstration's records ``rows`` in the world."""
    return np.einsum("nij,nj->ni", d.T_world_tool[rows, :3, :3], v)


def _contact_velocity(d):
    """World velocity (N, 3) of the mean contact point of each record (zeros without one)."""
    out = np.zeros((len(d.times), 3))
    for i, c in enumerate(d.contacts):
        if len(c["points"]):
            r = d.T_world_tool[i, :3, :3] @ c["points"].mean(0)
            out[i] = d.velocity[i] + np.cross(d.omega[i], r)
    return out


def _contact_points_world(d, i):
    c = d.contacts[i]
    R, p = d.T_world_tool[i, :3, :3], d.T_world_tool[i, :3, 3]
    return c["points"] @ R.T + p, c["forces"] @ R.T


@pytest.fixture(scope="module")
def cut():
    spec = load_task("knife_cutting")
    return spec, run_trial(spec, CUT)


@pytest.fixture(scope="module")
def spread():
    spec = load_task("knife_spreading")
    return spec, run_trial(spec, SPREAD)


@pytest.fixture(scope="module")
def plate():
    spec = load_task("plate_to_shelf")
    return spec, run_trial(spec, PLATE)


def test_cutting_force_is_the_board_normal_plus_drawing_friction_in_the_cone(cut):
    spec, d = cut
    mu = spec.env_params["friction"]
    on = d.n_contacts > 0
    f = _world(d, d.contact_wrench[:, :3])[on]
    # the board only pushes (world +z on the tool); every record's mean force is in the cone
    # (within 3 %: Bullet clamps its two lateral friction directions separately, so a contact
    # that slides and lifts at once can leave the round cone by a little)
    ft = np.linalg.norm(f[:, :2], axis=1)
    assert np.all(f[:, 2] >= -1e-9) and np.all(ft <= mu * f[:, 2] * 1.03 + 1e-9)
    # dominated by the board normal: |f_t| <= mu f_z, and well below it in the median
    assert np.median(f[:, 2]) > 1.5 * np.median(ft)
    # the blade is pressed with the demonstrator's force (+ a little of the reference sink)
    vc = _contact_velocity(d)
    loaded = np.linalg.norm(d.contact_wrench[:, :3], axis=1) > 0.05  # not a touch at 0 N
    drawing = on & loaded & (vc[:, 0] < -0.03)  # the edge slides back along the board
    assert drawing.sum() > 100
    fz = _world(d, d.contact_wrench[:, :3])[drawing, 2]
    assert np.median(fz) == pytest.approx(CUT["pressure"], rel=0.1)
    # the drawing friction opposes the edge's velocity, at the cone's boundary (sliding)
    fw = _world(d, d.contact_wrench[:, :3])[drawing]
    v = vc[drawing]
    cos = np.sum(fw[:, :2] * v[:, :2], 1) / (
        np.linalg.norm(fw[:, :2], axis=1) * np.linalg.norm(v[:, :2], axis=1)
    )
    assert np.all(cos < -0.99)
    np.testing.assert_allclose(np.linalg.norm(fw[:, :2], axis=1) / fw[:, 2], mu, rtol=0.02)
    # per contact point: inside the friction cone of the board
    for c in (d.contacts[i] for i in np.flatnonzero(on)):
        for fp, n in zip(c["forces"], c["normals"], strict=True):
            fn = fp @ n
            assert fn >= 0 and np.linalg.norm(fp - fn * n) <= mu * fn * (1 + 1e-6) + 1e-9


def test_cutting_in_the_tool_frame_is_edge_pressure_and_friction_along_the_blade(cut):
    _, d = cut
    drawing = (np.linalg.norm(d.contact_wrench[:, :3], axis=1) > 0.05) & (
        _contact_velocity(d)[:, 0] < -0.03
    )
    w = d.contact_wrench[drawing]
    # the board pushes on the edge (tool -y side) towards the spine (+y); drawing the blade
    # back towards the handle (-x) gives friction along the blade's +x (dissertation Fig. 20a:
    # pressure along the edge normal, friction mainly along +x)
    assert np.all(w[:, 1] > 0) and np.all(w[:, 0] > 0)
    assert np.abs(w[:, 2]).max() < 0.01 * np.abs(w[:, 1]).max()  # nothing across the blade
    # one edge contact point: the torque about the COM is r x f for that point
    rows = [i for i in np.flatnonzero(drawing) if len(d.contacts[i]["points"]) == 1]
    assert len(rows) > 100
    r = np.array([d.contacts[i]["points"][0] for i in rows])
    tau = np.cross(r, d.contact_wrench[rows, :3])
    np.testing.assert_allclose(d.contact_wrench[rows, 3:], tau, atol=0.02 * np.abs(tau).max())
    assert np.median(np.abs(tau[:, 2])) > 0.5  # the lever (~0.13 m) is long: tz dominates


def test_spreading_presses_both_faces_with_friction_against_the_sweep(spread, cut):
    spec, d = spread
    mu = spec.env_params["friction"]
    vc = _contact_velocity(d)
    sweeping = (d.n_contacts > 0) & (np.abs(vc[:, 1]) > 0.03)
    assert sweeping.sum() > 80
    w = d.contact_wrench[sweeping]
    # face -z down on even strokes, +z on odd ones: the pressure is along +z and -z
    fz = w[:, 2]
    assert (fz > 0).sum() > 30 and (fz < 0).sum() > 30
    f_up = _world(d, w[:, :3], sweeping)
    assert np.median(f_up[:, 2]) == pytest.approx(SPREAD["pressure"], rel=0.1)
    v = vc[sweeping]
    assert np.all(f_up[:, 1] * v[:, 1] < 0)  # friction opposes the sweep
    # sliding: at the cone's boundary (below it only in the windows where a stroke starts)
    ratio = np.abs(f_up[:, 1]) / f_up[:, 2]
    assert np.all(ratio <= mu * 1.03) and np.median(ratio) == pytest.approx(mu, rel=0.01)
    # spreading is light work: its forces stay well below cutting's
    f_spread = np.linalg.norm(d.wrench[:, :3], axis=1)
    f_cut = np.linalg.norm(cut[1].wrench[:, :3], axis=1)
    assert f_spread.max() < 0.5 * f_cut.max()
    assert f_spread.mean() < 0.5 * f_cut.mean()


def test_plate_held_still_carries_its_weight_in_the_tool_frame(plate):
    _, d = plate
    tool = get_object("plate")
    still = (d.n_contacts == 0) & (np.linalg.norm(d.velocity, axis=1) < 1e-3)
    still &= (np.linalg.norm(d.acceleration, axis=1) < 1e-3) & (
        np.linalg.norm(d.omega, axis=1) < 1e-3
    )
    assert still.sum() > 8
    g_tool = np.einsum("nji,j->ni", d.T_world_tool[still, :3, :3], tool.mass * G)
    np.testing.assert_allclose(d.wrench[still, :3], g_tool, atol=2e-3)
    np.testing.assert_allclose(d.wrench[still, 3:], 0.0, atol=2e-3)
    # tilted by the demonstrator: the weight is not along the tool's -z only
    assert np.abs(g_tool[:, 1]).max() > 0.05 * tool.mass * 9.81


def test_plate_contacts_are_the_table_at_pick_and_the_shelf_at_place_pushing_up(plate):
    spec, d = plate
    H = spec.env_params["height"]
    weight = get_object("plate").mass * 9.81
    on = np.flatnonzero(np.linalg.norm(d.contact_wrench[:, :3], axis=1) > 0.05)
    heights, where = [], []
    for i in on:
        pts, fs = _contact_points_world(d, i)
        assert np.all(fs[:, 2] >= 0) and fs[:, 2].sum() > 0, "contact forces point up"
        heights.append(pts[:, 2].mean())
        where.append(pts[:, 0].mean())
    heights, where = np.array(heights), np.array(where)
    table = np.abs(heights) < 2e-3
    shelf = np.abs(heights - H) < 2e-3
    assert np.all(table | shelf)  # no contact during the carry
    assert on[table].max() < on[shelf].min()  # picked from the table, placed on the shelf
    assert table.sum() > 10 and shelf.sum() > 10
    assert np.all(np.abs(where[shelf] - spec.env_params["x"]) < 0.02)  # on the board
    # released on the shelf at the end, on the table at the start: the surface carries the
    # weight plus the demonstrator's push (+ the reference spring: the 0.2 mm sink and the
    # 0.5 mm collision margin, <= 0.25 N)
    for rows in (slice(0, 5), slice(-10, None)):
        f = _world(d, d.contact_wrench[rows, :3], rows)
        np.testing.assert_allclose(f[:, 2], weight + PLATE["pressure"], rtol=0.05)
        np.testing.assert_allclose(f[:, :2], 0.0, atol=0.02)
    # ... and the released plate's task wrench is the push alone: the hand holds no weight
    w = d.wrench[-10:]
    np.testing.assert_allclose(w[:, 2], PLATE["pressure"], atol=0.25)
    np.testing.assert_allclose(w[:, [0, 1, 3, 4, 5]], 0.0, atol=1e-3)


def test_a_feed_forward_torque_turns_the_held_tool_by_torque_over_stiffness():
    tool = get_object("hammer")
    T, _ = TRAJECTORIES["hold"](tool, {"duration": 1.5}, {}, 1e-3)
    gains = ControllerGains(rot_stiffness=2.0)
    assert np.all(tool.inertia.diagonal() * (0.4 / 1e-3) ** 2 > 2.0)  # no stability cap
    ff = np.zeros((len(T), 6))
    ff[:, 3] = 0.02  # N m about world x = tool x
    d = demonstrate(tool, T, environment="free_space", force_ff=ff, gains=gains,
                    require_contact=False)  # fmt: skip
    R = d.T_world_tool[-1, :3, :3]
    assert np.arctan2(R[2, 1], R[1, 1]) == pytest.approx(0.02 / 2.0, rel=1e-3)
    d3 = demonstrate(tool, T, environment="free_space", force_ff=np.zeros((len(T), 3)),
                     require_contact=False)  # fmt: skip
    d6 = demonstrate(tool, T, environment="free_space", force_ff=np.zeros((len(T), 6)),
                     require_contact=False)  # fmt: skip
    np.testing.assert_array_equal(d3.wrench, d6.wrench)
    with pytest.raises(ValueError, match=r"force_ff: expected \(M, 3\) forces or \(M, 6\)"):
        demonstrate(tool, T, environment="free_space", force_ff=np.zeros((len(T), 4)))


def test_a_shelf_behind_the_table_origin_is_a_clear_error():
    spec = load_task("plate_to_shelf")
    import dataclasses

    bad = dataclasses.replace(spec, env_params={**spec.env_params, "x": 0.1})
    with pytest.raises(ValueError, match="shelf: expected the board in front of the origin"):
        run_trial(bad, PLATE)
