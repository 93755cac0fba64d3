"""Dynamic grasp execution (pybullet dynamics): holds, slips, friction, replay, determinism.

Grasps come from the kinematic autograsp (``approach`` + ``evaluate_candidate``), not from the
planner, so these tests do not depend on it.
"""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.execution.executor import (
    ExecutionInputError,
    ExecutionParams,
    Executor,
    Perturbation,
    PerturbationDraw,
    TaskDisturbance,
    joint_torque_limits,
)
from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import get_object
from taskgrasp.sim import (
    approach,
    autograsp,
    evaluate_candidate,
    sample_palm_poses,
    wrist_from_palm,
)


@pytest.fixture(scope="module")
def barrett():
    return HANDS["barrett"]()


@pytest.fixture(scope="module")
def jaw():
    return HANDS["parallel_jaw"]()


@pytest.fixture(scope="module")
def cylinder():
    return get_object("cylinder")  # r 0.03 m, 0.10 m long along object x, 0.283 kg


def _palm(z, x, p):
    T = np.eye(4)
    z, x = np.asarray(z, float), np.asarray(x, float)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = p
    return T


@pytest.fixture(scope="module")
def wrap_grasp(barrett, cylinder):
    """Power wrap: palm against the side at mid-length, fingers curling around the axis."""
    q0 = barrett.zero()
    T_palm = _palm((0, -1, 0), (0, 0, 1), (0, 0.15, 0))
    T = approach(barrett, cylinder, wrist_from_palm(barrett, T_palm, q0), q0)
    g = autograsp(barrett, cylinder, T, q0).raise_for_failure()
    assert g.contacts.has_palm
    return g


@pytest.fixture(scope="module")
def cylinder_grasps(barrett, cylinder):
    """Six closed grasps of the cylinder from seeded palm poses."""
    rng = np.random.default_rng(3)
    q0 = barrett.zero()
    out = []
    for T_palm in sample_palm_poses(cylinder, rng, 12):
        T = approach(barrett, cylinder, wrist_from_palm(barrett, T_palm, q0), q0)
        if T is None:
            continue
        g, _ = evaluate_candidate(barrett, cylinder, T, q0)
        if g.success:
            out.append(g)
    assert len(out) >= 6
    return out[:6]


def test_barrett_torque_limits_are_20N_at_the_tip(barrett):
    tau = joint_torque_limits(barrett)
    # zero posture (MODELS.md DH): the tip is (A3, D3) in the distal plane, the distal link
    # sits at A2 = 0.07 m from the proximal axis, turned by Phi3 = 42 deg
    a2, a3, d3, phi3 = 0.07, 0.05, 0.0095, np.deg2rad(42.0)
    tip = np.array([a2, 0.0]) + np.array([[np.cos(phi3), -np.sin(phi3)],
                                          [np.sin(phi3), np.cos(phi3)]]) @ [a3, d3]  # fmt: skip
    i_p, i_d = barrett.joint_index("f3_proximal"), barrett.joint_index("f3_distal")
    assert tau[i_p] == pytest.approx(20.0 * np.linalg.norm(tip), rel=1e-6)
    assert tau[i_d] == pytest.approx(20.0 * np.hypot(a3, d3), rel=1e-6)
    # a force budget of 5 N per fingertip: the same levers, a quarter of the torques
    assert joint_torque_limits(barrett, tip_force=5.0) == pytest.approx(tau / 4.0, rel=1e-12)
    with pytest.raises(ExecutionInputError, match="tip_force"):
        joint_torque_limits(barrett, tip_force=0.0)


def test_closing_directions_follow_the_hands(barrett, jaw):
    from taskgrasp.execution.executor import closing_directions

    d = closing_directions(barrett)
    for name, v in zip(barrett.joint_names, d, strict=True):
        assert v == (0.0 if name.endswith("spread") else 1.0), name  # flexion closes upward
    np.testing.assert_array_equal(closing_directions(jaw), [-1.0, -1.0])  # pads close to 0


def test_power_grasp_on_cylinder_holds_against_gravity(barrett, cylinder, wrap_grasp):
    params = ExecutionParams(hold_time=3.0)
    with Executor(barrett, params) as ex:
        res = ex.execute(cylinder, wrap_grasp, support="none")
    assert res.success, res.message
    assert res.times[-1] >= 3.0 + params.lift_time - 0.05  # the whole hold was simulated
    assert res.max_position < 0.005 and res.max_angle < np.deg2rad(3.0)
    assert (res.n_contacts > 0).all()


def _jaw_grasp(jaw, cylinder, x_centre):
    """Jaw from above the horizontal cylinder, pads closing along y, centred at x_centre."""
    q0 = jaw.upper.copy()
    T_palm = _palm((0, 0, -1), (0, 1, 0), (x_centre, 0, 0.1))
    T = approach(jaw, cylinder, wrist_from_palm(jaw, T_palm, q0), q0)
    return autograsp(jaw, cylinder, T, q0).raise_for_failure()


def test_two_pad_grasp_far_from_com_of_heavy_object_fails(jaw, cylinder):
    heavy = PerturbationDraw(np.eye(4), 1.0, 10.0)  # 2.83 kg
    with Executor(jaw, ExecutionParams(hold_time=2.0)) as ex:
        # pads overlapping the cylinder's last 5 mm, 5 cm from the COM
        far = ex.execute(cylinder, _jaw_grasp(jaw, cylinder, 0.056), support="none",
                         T_world_object=np.eye(4), draw=heavy)  # fmt: skip
        # the same pads at the COM hold the same heavy cylinder
        mid = ex.execute(cylinder, _jaw_grasp(jaw, cylinder, 0.0), support="none",
                         T_world_object=np.eye(4), draw=heavy)  # fmt: skip
    assert not far.success and far.failure in ("slip", "drop")
    assert mid.success, mid.message


def test_lower_friction_never_increases_success(barrett, cylinder, cylinder_grasps):
    draws = [Perturbation().sample(np.random.default_rng(i)) for i in range(len(cylinder_grasps))]
    counts = []
    for mu in (0.9, 0.4, 0.15):
        with Executor(barrett, ExecutionParams(friction=mu, hold_time=0.5)) as ex:
            res = [ex.execute(cylinder, g, support="none", draw=d)
                   for g, d in zip(cylinder_grasps, draws, strict=True)]  # fmt: skip
        counts.append(sum(r.success for r in res))
    assert counts == sorted(counts, reverse=True), counts
    assert counts[0] > counts[-1]  # friction matters on this set


def test_zero_wrench_replay_never_fails_a_static_hold(barrett, cylinder, cylinder_grasps):
    hold, task = 0.5, 1.0
    params = ExecutionParams(hold_time=hold)
    static = ExecutionParams(hold_time=hold + task)
    zero = TaskDisturbance.zero(task)
    # the wrist "follows" a recorded motion that stands still: relocalisation + replay path
    still = TaskDisturbance("still", zero.times, zero.wrench,
                            np.repeat(np.eye(4)[None], len(zero.times), 0))  # fmt: skip
    held = 0
    # one nominal pose for all three (the still motion's first pose would otherwise set it)
    T_wo = np.eye(4)
    T_wo[:3, :3] = np.asarray(cylinder.T_design_object)[:3, :3]
    T_wo[2, 3] = 0.3
    with Executor(barrett, static) as ex_s, Executor(barrett, params) as ex:
        for i, g in enumerate(cylinder_grasps):  # under the Barrett motor model 2 of 6 hold
            d = Perturbation().sample(np.random.default_rng(100 + i))
            if not ex_s.execute(cylinder, g, support="none", draw=d, T_world_object=T_wo).success:
                continue
            held += 1
            for dist in (zero, still):
                r = ex.execute(cylinder, g, support="none", draw=d, disturbance=dist,
                               T_world_object=T_wo)  # fmt: skip
                assert r.success, (i, dist.name, r.message)
                assert r.phase_trace[-1] == "task"
    assert held >= 2


def test_same_seed_same_outcome(barrett, cylinder, cylinder_grasps):
    def run():
        with Executor(barrett, ExecutionParams(hold_time=0.5)) as ex:
            rng = np.random.default_rng(7)
            pert = Perturbation(friction_scale=(0.5, 1.0), mass_scale=(0.8, 1.5))
            return [ex.execute(cylinder, g, support="table", draw=pert.sample(rng)).summary()
                    for g in cylinder_grasps[:4]]  # fmt: skip

    a, b = run(), run()
    for x, y in zip(a, b, strict=True):
        x.pop("wall_s"), y.pop("wall_s")
        np.testing.assert_equal(x, y)  # NaN == NaN here (unreached trials)
    assert len({(r["success"], r["final_slip_mm"]) for r in a}) > 1  # trials differ


def test_perturbation_statistics():
    pert = Perturbation(position=0.01, angle_deg=3.0)
    rng = np.random.default_rng(0)
    draws = [pert.sample(rng) for _ in range(4000)]
    pos = np.array([d.position_error for d in draws])
    ang = np.array([d.angle_error_deg for d in draws])
    assert pos.mean() == pytest.approx(0.01, rel=0.03) and pos.max() <= 0.02
    assert ang.mean() == pytest.approx(3.0, rel=0.03) and ang.max() <= 6.0
    d = Perturbation.none()
    assert d.position_error == 0 and d.angle_error_deg == 0


def test_pregrasp_below_the_table_is_unreachable(barrett, cylinder):
    # upright on the table (its design frame's z up): approach from straight below
    up = np.asarray(cylinder.T_design_object)[:3, :3].T @ [0.0, 0.0, 1.0]  # object frame
    side = np.cross(up, [0.0, 0.0, 1.0] if abs(up[2]) < 0.9 else [1.0, 0.0, 0.0])
    q0 = barrett.zero()
    T_palm = _palm(up, side / np.linalg.norm(side), -0.12 * up)
    T = approach(barrett, cylinder, wrist_from_palm(barrett, T_palm, q0), q0)
    g = autograsp(barrett, cylinder, T, q0)
    with Executor(barrett) as ex:
        res = ex.execute(cylinder, g, support="table")
    assert res.failure == "unreachable" and res.phase == "reach"
    assert "table" in res.message


def test_bad_inputs_are_clear(barrett, cylinder, wrap_grasp):
    with pytest.raises(ExecutionInputError, match="positive"):
        ExecutionParams(dt=0.0)
    with pytest.raises(ExecutionInputError, match="low <= high"):
        Perturbation(mass_scale=(2.0, 1.0))
    with pytest.raises(ExecutionInputError, match="wrench"):
        TaskDisturbance("x", np.arange(1.0, 4.0), np.zeros((2, 6)))
    with Executor(barrett) as ex:
        with pytest.raises(ExecutionInputError, match="T_object_wrist"):
            ex.execute(cylinder, {"q": wrap_grasp.q})
        with pytest.raises(ExecutionInputError, match="support"):
            ex.execute(cylinder, wrap_grasp, support="floor")


def test_replayed_twc_never_contains_gravity(cylinder):
    """task_disturbance removes the recorded gravity R^T m g (the simulation adds its own)."""
    from types import SimpleNamespace

    from scipy.spatial.transform import Rotation

    from taskgrasp.execution.executor import GRAVITY, task_disturbance
    from taskgrasp.tasks.tms import tms_table
    from taskgrasp.tasks.twc import twc_table

    n = 3
    R = Rotation.from_euler("x", 90, degrees=True).as_matrix()
    T = np.tile(np.eye(4), (n, 1, 1))
    T[:, :3, :3] = R
    T[:, :3, 3] = [[0, 0, 0.1 * k] for k in range(n)]
    gravity = np.concatenate([R.T @ (cylinder.mass * GRAVITY), np.zeros(3)])
    inertial = np.outer(np.arange(1, n + 1), [1, 2, 3, 0.1, 0.2, 0.3])
    contact = np.tile([0.5, 0, 0, 0, 0, 0.01], (n, 1))
    z = np.zeros((n, 3))
    demo = SimpleNamespace(times=np.arange(1, n + 1) / 100, wrench=contact + gravity + inertial,
                           contact_wrench=contact, noncontact_wrench=gravity + inertial,
                           n_contacts=np.ones(n, int), T_world_tool=T, velocity=z, omega=z,
                           acceleration=z, alpha=z)  # fmt: skip
    rec = [SimpleNamespace(task="t", demonstrator="d00", trial=0, demo=demo)]
    twc, tms = twc_table(rec, {"t": "cylinder"}), tms_table(rec, {"t": "cylinder"})
    still = task_disturbance(twc, tms, "t", "d00", 0, follow_motion=False)
    np.testing.assert_allclose(still.wrench, contact + inertial, atol=1e-12)
    assert still.T_task_tool is None
    moving = task_disturbance(twc, tms, "t", "d00", 0)
    np.testing.assert_allclose(moving.wrench, contact)
    np.testing.assert_allclose(moving.T_task_tool, T, atol=1e-12)
    with pytest.raises(KeyError, match="no rows"):
        task_disturbance(twc, tms, "t", "d01", 0)


def test_performed_task_in_an_environment(barrett, cylinder, wrap_grasp):
    """Environment mode: the tool starts at the first recorded pose; a still motion in free
    space holds; the same motion on a table top through the hand is unreachable."""
    n = 60
    T = np.repeat(np.eye(4)[None], n, 0)
    T[:, :3, :3] = np.asarray(cylinder.T_design_object)[:3, :3]  # upright, as the hold test
    T[:, 2, 3] = 0.2
    times = (np.arange(n) + 1) / 100
    free = TaskDisturbance("still", times, np.zeros((n, 6)), T, environment="free_space")
    with Executor(barrett, ExecutionParams(hold_time=0.2)) as ex:
        r = ex.execute(cylinder, wrap_grasp, disturbance=free)
        assert r.success, r.message
        assert "lift" not in set(r.phase_trace) and r.phase_trace[-1] == "task"
        T_low = T.copy()
        T_low[:, 2, 3] = 0.0  # the table top (z = 0) cuts through the cylinder and the hand
        table = TaskDisturbance("low", times, np.zeros((n, 6)), T_low, environment="table")
        assert ex.execute(cylinder, wrap_grasp, disturbance=table).failure == "unreachable"
    with pytest.raises(ExecutionInputError, match="T_task_tool"):
        TaskDisturbance("x", times, np.zeros((n, 6)), environment="table")
