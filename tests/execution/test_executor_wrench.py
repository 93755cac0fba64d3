"""The task wrench matters in execution, and the hold check (pybullet dynamics, SIMULATED).

A power grasp of the upright cylinder (the 0.283 kg library cylinder, axis vertical) with the
Barrett's flexion axes along the cylinder axis: every contact normal is horizontal (radial)
and an axial load (the replayed pull plus gravity) is carried by friction alone, without
loading the flexion joints. Coulomb: the grasp holds while ``F + m g <= mu x sum f_n``.
"""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.execution.executor import ExecutionParams, Executor, TaskDisturbance
from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import get_object
from taskgrasp.sim import approach, autograsp, wrist_from_palm
from taskgrasp.wrench import coverage_curve
from taskgrasp.wrench.grasp_matrix import characteristic_length
from taskgrasp.wrench.gws import GraspWrenchSpace

TIP_FORCE = 2.0  # N per fingertip: a small budget, so task-sized loads matter
MU = 0.6  # execution friction: hand links 0.6 x object 1.0 (pybullet multiplies them)


@pytest.fixture(scope="module")
def barrett():
    return HANDS["barrett"]()


@pytest.fixture(scope="module")
def cylinder():
    return get_object("cylinder")


@pytest.fixture(scope="module")
def T_wo(cylinder):
    """Upright (object x = world up), COM 0.3 m above the origin."""
    T = np.eye(4)
    T[:3, :3] = np.asarray(cylinder.T_design_object)[:3, :3]
    T[2, 3] = 0.3
    assert np.allclose(T[:3, :3] @ [1.0, 0.0, 0.0], [0.0, 0.0, 1.0])
    return T


@pytest.fixture(scope="module")
def axial_grasp(barrett, cylinder):
    """Palm against the side (facing -y), its x (the flexion axes) along the cylinder axis."""
    T_palm = np.eye(4)
    T_palm[:3, :3] = np.column_stack([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])
    T_palm[:3, 3] = [0.0, 0.15, 0.0]
    q0 = barrett.zero()
    T = approach(barrett, cylinder, wrist_from_palm(barrett, T_palm, q0), q0)
    g = autograsp(barrett, cylinder, T, q0).raise_for_failure()
    assert np.abs(g.contacts.normals[:, 0]).max() < 1e-6  # every normal is radial
    return g


def _pull(force, duration=1.0, hz=100):
    """A constant pull of ``force`` N down the cylinder axis (object -x), wrist still."""
    n = round(duration * hz)
    w = np.zeros((n, 6))
    w[:, 0] = -force
    return TaskDisturbance(f"pull {force:.2f} N", (np.arange(n) + 1) / hz, w, None, "synthetic")


def test_the_task_wrench_decides_hold_or_slip_at_the_friction_capacity(
    barrett, cylinder, T_wo, axial_grasp
):
    """Zero wrench: holds. The measured squeeze sum f_n gives the Coulomb threshold F* =
    mu sum f_n - m g; a pull of 0.85 F* holds and 1.2 F* slips (measured threshold: between
    6.0 and 6.5 N for F* = 6.28 N, within 5 %; the margins are 3x that). Without the replayed
    wrench the 1.2 F* trial would be the zero trial, which holds: the test fails if execution
    drops the task wrench."""
    mg = cylinder.mass * 9.81
    with Executor(barrett, ExecutionParams(tip_force=TIP_FORCE, hold_time=0.5)) as ex:
        zero = ex.execute(cylinder, axial_grasp, support="none", T_world_object=T_wo,
                          disturbance=_pull(0.0))  # fmt: skip
        assert zero.success, zero.message
        f_n = float(zero.normal_force[zero.phase_trace == "task"].mean())
        f_star = MU * f_n - mg
        assert f_star > 0.5 * mg  # a real margin over the weight
        below = ex.execute(cylinder, axial_grasp, support="none", T_world_object=T_wo,
                           disturbance=_pull(0.85 * f_star))  # fmt: skip
        above = ex.execute(cylinder, axial_grasp, support="none", T_world_object=T_wo,
                           disturbance=_pull(1.2 * f_star))  # fmt: skip
    assert below.success, below.message
    assert not above.success and above.failure in ("slip", "drop") and above.phase == "task"
    # the squeeze is not n_fingers x tip_force: the fingers pull the cylinder into the palm,
    # whose reaction adds to theirs, and contacts inside the tip lever press harder
    assert f_n > 1.5 * 3 * TIP_FORCE

    # the planner's coverage agrees at k = the executed squeeze (L1 GWS: k = total normal
    # force), for the wrench the grasp must supply W_supply = -W (W = pull + gravity on the
    # tool, object frame). Cone edges include +-x (tangents along the axis): exact cones.
    c = axial_grasp.contacts
    gws = GraspWrenchSpace.from_contacts(
        c.points, c.normals, char_length=characteristic_length(cylinder.mesh.vertices),
        mu=MU, m=8, tangents=np.tile([1.0, 0.0, 0.0], (len(c.points), 1)),
    )  # fmt: skip
    for scale, covered in ((0.85, 1.0), (1.2, 0.0)):
        W = np.zeros(6)
        W[0] = -(scale * f_star + mg)  # environment + gravity on the tool, along -x
        curve = coverage_curve(gws, -W[None])
        assert curve(f_n) == covered, scale
        # the gauge is the Coulomb bound: k = |W| / mu (axial friction is the only support)
        assert curve.lower[0] == pytest.approx(-W[0] / MU, rel=1e-6)


def test_the_hold_check_separates_a_grasp_that_holds_from_one_that_does_not(
    barrett, cylinder, T_wo, axial_grasp
):
    """Executor.holds: no pose error, no task. The squeeze scales with the budget (about
    7.5 N of sum f_n per N of tip_force here), so the weight m g = 2.77 N is held from about
    tip_force = m g / (mu x 7.5) = 0.6 N: 2 N holds, 0.3 N lets the cylinder slide out."""
    with Executor(barrett, ExecutionParams(tip_force=TIP_FORCE)) as ex:
        ok = ex.holds(cylinder, axial_grasp, T_world_object=T_wo)
    with Executor(barrett, ExecutionParams(tip_force=0.3)) as ex:
        weak = ex.holds(cylinder, axial_grasp, T_world_object=T_wo)
    assert ok.success, ok.message
    assert ok.draw.position_error == 0.0 and "task" not in set(ok.phase_trace)
    assert not weak.success and weak.failure in ("slip", "drop"), weak.message
    assert weak.phase in ("settle", "lift")
    # Coulomb with the squeeze scaled linearly from the holding grasp (measured 7.4 N/N):
    # the hold threshold lies between the two budgets (measured: between 0.5 and 0.7 N)
    per_newton = float(ok.normal_force.mean()) / TIP_FORCE
    tip_star = cylinder.mass * 9.81 / (MU * per_newton)
    assert 0.3 < tip_star < TIP_FORCE, tip_star


def test_the_squeeze_scales_linearly_with_the_fingertip_budget(
    barrett, cylinder, T_wo, axial_grasp
):
    """Every motor limit is proportional to tip_force and the finger weights are compensated,
    so the hold's total normal force is too (measured 7.4 N per N of tip_force at 0.7, 1, 2
    and 20 N, within 2 %): one hold check calibrates the tip_force that makes the executed
    squeeze equal a planner's k (tip_force = k x 1 N / squeeze(1 N)). 5 %: contact solver
    noise of the time-averaged sum."""
    squeeze = {}
    for tip in (1.0, 4.0):
        with Executor(barrett, ExecutionParams(tip_force=tip, hold_time=0.5)) as ex:
            r = ex.holds(cylinder, axial_grasp, T_world_object=T_wo)
        assert r.success, r.message
        squeeze[tip] = float(r.normal_force[r.phase_trace == "lift"].mean())
    assert squeeze[4.0] / squeeze[1.0] == pytest.approx(4.0, rel=0.05)
