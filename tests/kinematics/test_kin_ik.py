"""Analytic IK: 8 distinct solutions, FK reproduces the pose to 1e-9, labels, limits, reach."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from taskgrasp.kinematics.errors import KinematicsInputError, UnsupportedArmError
from taskgrasp.kinematics.ik import (
    BRANCH_LABELS,
    JOINT_LIMITS,
    OK,
    OUT_OF_REACH,
    solve_ik,
)
from taskgrasp.models.arms import ARMS, fk_dh, puma560


def _wrapped(x):
    return np.abs(np.pi - np.mod(np.pi - x, 2 * np.pi))


def _random_q(spec, n, seed):
    rng = np.random.default_rng(seed)
    lo, hi = np.asarray(spec.lower), np.asarray(spec.upper)
    return rng.uniform(np.maximum(lo, -np.pi), np.minimum(hi, np.pi), (n, 6))


@pytest.mark.parametrize("name", sorted(ARMS))
def test_every_solution_reproduces_the_pose_and_all_eight_are_distinct(name):
    spec = ARMS[name]()
    q = _random_q(spec, 300, 0)
    T = fk_dh(spec, q)
    sol = solve_ik(spec, T, apply_limits=False)
    assert sol.q.shape == (300, 8, 6) and sol.labels == BRANCH_LABELS
    reached = ~np.isnan(sol.q).any(axis=2)
    assert np.array_equal(reached, sol.status == OK)
    err = np.abs(fk_dh(spec, np.where(reached[..., None], sol.q, 0.0)) - T[:, None])
    assert err[reached].max() < 1e-9
    # the generating configuration is one of the solutions
    dist = np.where(reached, _wrapped(sol.q - q[:, None]).max(axis=2), np.inf).min(axis=1)
    assert dist.max() < 1e-9
    # where all 8 exist, they are pairwise distinct
    full = reached.all(axis=1)
    assert full.sum() > 100
    for i in range(8):
        for j in range(i + 1, 8):
            gap = _wrapped(sol.q[full, i] - sol.q[full, j]).max(axis=1)
            assert gap.min() > 1e-6


def test_puma_labels_match_roboticstoolbox_ikine_a():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import roboticstoolbox as rtb

        robot = rtb.models.DH.Puma560()
    spec = puma560().with_dh(d=(robot.links[0].d, 0.0, 0.15005, 0.4318, 0.0, 0.0))
    q = _random_q(spec, 10, 1)
    T = fk_dh(spec, q)
    sol = solve_ik(spec, T, apply_limits=False)
    for b, label in enumerate(BRANCH_LABELS):
        config = "".join(part[0] for part in label.split("-"))  # e.g. "run"
        theirs = robot.ikine_a(T, config)
        assert theirs.success
        np.testing.assert_allclose(_wrapped(sol.q[:, b] - theirs.q), 0.0, atol=1e-9)


def test_wrist_singularity_still_gives_valid_solutions():
    spec = puma560()
    q = np.array([[0.3, 0.5, -2.5, 0.7, 0.0, -0.2], [0.1, 0.4, -2.4, 0.0, np.pi, 0.3]])
    T = fk_dh(spec, q)
    sol = solve_ik(spec, T, apply_limits=False)
    ok = sol.status == OK
    assert ok.any(axis=1).all()
    err = np.abs(fk_dh(spec, np.nan_to_num(sol.q)) - T[:, None]).max(axis=(2, 3))
    assert err[ok].max() < 1e-9


def test_single_pose_is_vectorised_shape_one_and_equals_batch():
    spec = ARMS["fanuc_lrmate200ic"]()
    q = _random_q(spec, 5, 2)
    T = fk_dh(spec, q)
    batch = solve_ik(spec, T)
    for k in range(5):
        single = solve_ik(spec, T[k])
        assert single.q.shape == (1, 8, 6)
        np.testing.assert_array_equal(single.status[0], batch.status[k])
        np.testing.assert_allclose(single.q[0], batch.q[k], equal_nan=True)


def test_out_of_reach_pose_is_reported_on_every_branch():
    spec = puma560()
    T = np.eye(4)
    T[:3, 3] = [2.0, 0.0, 0.7]  # 2 m away: the PUMA reaches about 0.9 m
    sol = solve_ik(spec, T)
    assert (sol.status == OUT_OF_REACH).all() and np.isnan(sol.q).all()
    assert sol.reason(0, 3) == "out_of_reach"


def test_joint_limits_are_applied_with_two_pi_shifts():
    spec = puma560()
    # q6 = 250 deg is inside the +-266 deg limit only as itself (not wrapped to -110 deg)
    q = np.array([0.2, 0.5, -2.6, 0.4, 0.6, np.deg2rad(250)])
    sol = solve_ik(spec, fk_dh(spec, q))
    ok = sol.status[0] == OK
    lo, hi = np.asarray(spec.lower), np.asarray(spec.upper)
    assert ((sol.q[0][ok] >= lo - 1e-12) & (sol.q[0][ok] <= hi + 1e-12)).all()
    assert (sol.status[0] == JOINT_LIMITS).any()  # e.g. left-handed branches hit joint 1's limit
    limited = sol.q[0][sol.status[0] == JOINT_LIMITS]
    assert ((limited < lo - 1e-12) | (limited > hi + 1e-12)).any(axis=1).all()


def test_non_rigid_pose_and_unsupported_arm_are_clear_errors():
    spec = puma560()
    T = np.eye(4)
    T[:3, :3] *= 1.1
    with pytest.raises(KinematicsInputError, match="expected rigid transforms"):
        solve_ik(spec, T)
    with pytest.raises(KinematicsInputError, match="expected shape"):
        solve_ik(spec, np.eye(3))
    bad = spec.with_dh(alpha=(0.0,) * 6)
    with pytest.raises(UnsupportedArmError, match="needs"):
        solve_ik(bad, np.eye(4))
