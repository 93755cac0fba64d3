"""Analytic inverse kinematics of 6R spherical-wrist arms: all 8 branches, vectorised.

Supported family (PUMA 560, FANUC LR Mate 200iC and most industrial 6R arms), standard DH:
``|alpha_1| = |alpha_3| = pi/2``, ``alpha_2 = 0`` (joints 2 and 3 parallel), a spherical wrist
``a_4 = a_5 = a_6 = d_5 = 0``, ``alpha_5 = -alpha_4 = -+pi/2``, ``alpha_6 = 0``. Any constant
flange offset is in ``ArmSpec.T_dh6_flange``.

Method (closed form, no iteration): the wrist centre ``p_w = p_6 - d_6 z_6``. Joint 1 puts the
wrist centre at the lateral offset ``d_2 + d_3`` from the arm plane: two solutions
(``right``: ``theta_1 = phi + asin(.)``; ``left``: ``phi + pi - asin(.)``, the
Paul & Zhang / Corke convention). Joints 2, 3 are a planar two-link problem in that plane: two
elbow solutions. The wrist is ZYZ Euler angles of ``R_36``: ``noflip`` has the middle Euler
angle >= 0, ``flip`` is ``(theta_4 + pi, -theta_5, theta_6 + pi)``. Wrist singularity
(``sin theta_5 = 0``): ``theta_4 = 0`` (``pi`` when flipped) and ``theta_6`` takes the rest.

Branch index ``b = 4 * shoulder + 2 * elbow + wrist``, labels in :data:`BRANCH_LABELS`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from taskgrasp.models.arms.spec import ArmSpec, dh_transform

from ._validate import rigid_transforms
from .errors import UnsupportedArmError

__all__ = [
    "BRANCH_LABELS",
    "OK",
    "OUT_OF_REACH",
    "JOINT_LIMITS",
    "REASONS",
    "IKSolutions",
    "check_supported",
    "solve_ik",
]

#: The 8 configuration labels, index = 4 * shoulder + 2 * elbow + wrist.
BRANCH_LABELS = tuple(
    f"{s}-{e}-{w}" for s in ("right", "left") for e in ("up", "down") for w in ("noflip", "flip")
)
#: Status codes of one branch at one pose.
OK, OUT_OF_REACH, JOINT_LIMITS = 0, 1, 2
REASONS = {OK: "ok", OUT_OF_REACH: "out_of_reach", JOINT_LIMITS: "joint_limits"}

_TOL = 1e-9
_SING = 1e-10


@dataclass
class IKSolutions:
    """All analytic IK solutions of a sequence of flange poses.

    Attributes
    ----------
    q : (N, 8, 6) array
        Robot joint angles, rad, per pose and branch; NaN where the branch has no solution.
        Each angle is the representative within the joint limits if one exists (tried in the
        order ``q``, ``q - 2 pi``, ``q + 2 pi``, with ``q`` in (-pi, pi]).
    status : (N, 8) int array
        :data:`OK`, :data:`OUT_OF_REACH` or :data:`JOINT_LIMITS`.
    singular : (N, 8) bool array
        The wrist is singular (``sin theta_5 ~ 0``): only ``theta_4 + -theta_6`` is fixed, and
        ``theta_4`` was taken from ``wrist_reference`` (or 0).
    labels : tuple of 8 str
    """

    q: np.ndarray
    status: np.ndarray
    singular: np.ndarray
    labels: tuple[str, ...] = BRANCH_LABELS

    @property
    def ok(self) -> np.ndarray:
        """(N, 8) bool: the branch reaches the pose within the joint limits."""
        return self.status == OK

    def reason(self, waypoint: int, branch: int) -> str:
        return REASONS[int(self.status[waypoint, branch])]


def check_supported(spec: ArmSpec) -> None:
    """Raise :class:`UnsupportedArmError` unless ``spec`` is in the solver's family."""
    d, a, alpha = (np.asarray(getattr(spec, k), float) for k in ("d", "a", "alpha"))
    checks = {
        "|alpha_1| = pi/2": np.isclose(abs(alpha[0]), np.pi / 2),
        "alpha_2 = 0": np.isclose(alpha[1], 0.0),
        "|alpha_3| = pi/2": np.isclose(abs(alpha[2]), np.pi / 2),
        "|alpha_4| = pi/2": np.isclose(abs(alpha[3]), np.pi / 2),
        "alpha_5 = -alpha_4": np.isclose(alpha[4], -alpha[3]),
        "alpha_6 = 0": np.isclose(alpha[5], 0.0),
        "a_4 = a_5 = a_6 = 0": np.allclose(a[3:], 0.0),
        "d_5 = 0": np.isclose(d[4], 0.0),
        "a_2 != 0": not np.isclose(a[1], 0.0),
    }
    failed = [name for name, good in checks.items() if not good]
    if failed:
        raise UnsupportedArmError(
            f"arm {spec.name!r}: the analytic 6R spherical-wrist IK needs {', '.join(failed)}; "
            f"found d={d.tolist()}, a={a.tolist()}, alpha={alpha.tolist()}. Move constant "
            "offsets into T_dh6_flange, or use a numerical IK for this arm."
        )


def _wrap(x: np.ndarray) -> np.ndarray:
    """Angles into (-pi, pi]."""
    return np.pi - np.mod(np.pi - x, 2 * np.pi)


def solve_ik(
    spec: ArmSpec, T_base_flange, *, apply_limits: bool = True, wrist_reference=None
) -> IKSolutions:
    """All 8 analytic IK solutions for each flange pose (vectorised over poses).

    Parameters
    ----------
    spec : ArmSpec
        A 6R spherical-wrist arm (see :func:`check_supported`).
    T_base_flange : (4, 4) or (N, 4, 4) array
        Flange poses in the arm's base frame (DH frame 0), m.
    apply_limits : bool
        Mark solutions outside the joint limits :data:`JOINT_LIMITS` (their ``q`` is kept).
    wrist_reference : (N, 8) array, optional
        Robot joint-4 angle to keep at wrist-singular poses, per pose and branch (path
        tracking passes the previous waypoint's); default 0.

    Returns
    -------
    IKSolutions
        ``q`` of shape (N, 8, 6).
    """
    check_supported(spec)
    T = rigid_transforms(T_base_flange, "T_base_flange")
    n = T.shape[0]
    dh = spec.dh_arrays()
    d, a, alpha, offset, sign = dh["d"], dh["a"], dh["alpha"], dh["offset"], dh["sign"]
    T06 = T @ np.linalg.inv(np.asarray(spec.T_dh6_flange, float))
    R06 = T06[:, :3, :3]
    pw = T06[:, :3, 3] - d[5] * R06[:, :, 2]
    px, py, pz = pw[:, 0], pw[:, 1], pw[:, 2] - d[0]

    sa1, sa3 = np.sin(alpha[0]), np.sin(alpha[2])
    lateral = (d[1] + d[2]) * sa1
    r = np.hypot(px, py)
    phi = np.arctan2(py, px)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = lateral / r
    reach1 = (np.abs(ratio) <= 1.0 + _TOL) & (r > 0)
    asn = np.arcsin(np.clip(np.nan_to_num(ratio), -1.0, 1.0))
    theta1 = np.stack([phi + asn, phi + np.pi - asn], axis=1)  # (n, 2): right, left

    c1, s1 = np.cos(theta1), np.sin(theta1)
    u = c1 * px[:, None] + s1 * py[:, None] - a[0]
    v = np.broadcast_to(sa1 * pz[:, None], u.shape)
    L3 = np.hypot(a[2], d[3])
    psi = np.arctan2(-sa3 * d[3], a[2])
    cos_beta = (u**2 + v**2 - a[1] ** 2 - L3**2) / (2 * a[1] * L3)
    reach2 = np.abs(cos_beta) <= 1.0 + _TOL
    acb = np.arccos(np.clip(cos_beta, -1.0, 1.0))
    # elbow: beta = +acos for "up" on the right shoulder (Corke's convention), mirrored on the left
    elbow_sign = np.array([[-1.0, 1.0], [1.0, -1.0]])  # [shoulder, elbow]
    beta = elbow_sign[None] * acb[:, :, None]  # (n, 2, 2)
    theta3 = beta - psi
    theta2 = np.arctan2(v, u)[:, :, None] - np.arctan2(L3 * np.sin(beta), a[1] + L3 * np.cos(beta))
    th1 = np.broadcast_to(theta1[:, :, None], theta2.shape)

    R03 = (
        dh_transform(th1, d[0], a[0], alpha[0])[..., :3, :3]
        @ dh_transform(theta2, d[1], a[1], alpha[1])[..., :3, :3]
        @ dh_transform(theta3, d[2], a[2], alpha[2])[..., :3, :3]
    )  # (n, 2, 2, 3, 3)
    R36 = np.swapaxes(R03, -1, -2) @ R06[:, None, None]
    sb = np.hypot(R36[..., 0, 2], R36[..., 1, 2])
    singular = sb < _SING
    b0 = np.arctan2(sb, R36[..., 2, 2])
    if wrist_reference is None:
        hint = np.zeros(singular.shape)
    else:
        ref = np.asarray(wrist_reference, float).reshape(n, 2, 2, 2)[..., 0]
        hint = sign[3] * ref + offset[3]
    # at the singularity R36 = Rz(a + c) (b = 0) or Ry(pi) Rz(c - a) (b = pi)
    sum_or_diff = np.arctan2(R36[..., 1, 0], R36[..., 1, 1])
    a0 = np.where(singular, hint, np.arctan2(R36[..., 1, 2], R36[..., 0, 2]))
    c0 = np.where(
        singular,
        sum_or_diff - hint * np.sign(R36[..., 2, 2]),
        np.arctan2(R36[..., 2, 1], -R36[..., 2, 0]),
    )
    s4 = np.sign(alpha[3])
    wrist = np.stack(
        [np.stack([a0, -s4 * b0, c0], -1), np.stack([a0 + np.pi, s4 * b0, c0 + np.pi], -1)],
        axis=3,
    )  # (n, 2, 2, 2, 3)
    arm3 = np.stack([th1, theta2, theta3], -1)[:, :, :, None, :]
    theta = np.concatenate([np.broadcast_to(arm3, wrist.shape), wrist], axis=-1)
    theta = theta.reshape(n, 8, 6)
    q = _wrap(sign * (theta - offset))

    reach = np.broadcast_to(reach1[:, None, None] & reach2[:, :, None], (n, 2, 2))
    reach = np.repeat(reach.reshape(n, 4), 2, axis=1)
    status = np.where(reach, OK, OUT_OF_REACH).astype(np.int8)
    q = np.where(reach[:, :, None], q, np.nan)
    if apply_limits:
        q, inside = fit_limits(q, np.asarray(spec.lower, float), np.asarray(spec.upper, float))
        status = np.where(reach & ~inside, JOINT_LIMITS, status).astype(np.int8)
    return IKSolutions(q=q, status=status, singular=np.repeat(singular.reshape(n, 4), 2, axis=1))


def fit_limits(q: np.ndarray, lower: np.ndarray, upper: np.ndarray):
    """Shift each angle by 0 or +-2 pi into ``[lower, upper]`` where possible.

    Returns
    -------
    q : array like ``q``
        Shifted angles (unchanged where no shift fits).
    inside : array of bool, shape ``q.shape[:-1]``
        All 6 joints fit.
    """
    shifts = np.array([0.0, -2 * np.pi, 2 * np.pi])
    cand = q[..., None] + shifts
    fits = (cand >= lower[:, None] - _TOL) & (cand <= upper[:, None] + _TOL)
    first = np.argmax(fits, axis=-1)
    chosen = np.take_along_axis(cand, first[..., None], axis=-1)[..., 0]
    any_fit = fits.any(axis=-1)
    q_out = np.where(any_fit, chosen, q)
    return q_out, any_fit.all(axis=-1)
