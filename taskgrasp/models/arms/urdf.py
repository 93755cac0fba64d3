"""URDF export of a built arm (for pybullet), with primitive visual and collision shapes.

The URDF is written from the pinocchio model built in code: URDF link ``link<i>`` is
pinocchio's joint frame ``i`` (joint axis +-z), its ``<inertial>`` is the body inertia of the
model (link 6 includes the mounted payload), and every link carries one cylinder per DH segment
(:meth:`~taskgrasp.models.arms.spec.ArmSpec.link_segments`) as both visual and collision shape.
A fixed joint adds the ``flange`` link. Nothing is read from third-party model files.
"""

from __future__ import annotations

import warnings
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
from scipy.spatial.transform import Rotation

from .spec import ArmModel, dh_transform

__all__ = ["arm_urdf", "write_arm_urdf"]


def _fmt(values) -> str:
    return " ".join(f"{float(v):.12g}" for v in values)


def _origin(T: np.ndarray) -> str:
    with warnings.catch_warnings():  # gimbal lock: scipy still returns a valid rpy triple
        warnings.simplefilter("ignore", UserWarning)
        rpy = Rotation.from_matrix(T[:3, :3]).as_euler("xyz")
    return f'<origin xyz="{_fmt(T[:3, 3])}" rpy="{_fmt(rpy)}"/>'


def _cylinder(p0: np.ndarray, p1: np.ndarray, radius: float, tag: str) -> str:
    axis = p1 - p0
    length = float(np.linalg.norm(axis))
    z = axis / length
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = 0.5 * (p0 + p1)
    return (
        f'<{tag}>{_origin(T)}<geometry><cylinder radius="{radius:.6g}" '
        f'length="{length:.9g}"/></geometry></{tag}>'
    )


def arm_urdf(arm: ArmModel) -> str:
    """The URDF text of ``arm`` (joints, limits, inertials, primitive shapes, flange link).

    Parameters
    ----------
    arm : ArmModel
        From :func:`~taskgrasp.models.arms.spec.build_arm`.

    Returns
    -------
    str
        URDF XML; link frames are pinocchio's joint frames, metres / kilograms / radians.
    """
    spec, model = arm.spec, arm.model
    lines = [f'<?xml version="1.0"?>\n<robot name={quoteattr(spec.name)}>']
    lines.append(
        '<link name="base_link"><inertial><mass value="0"/>'
        '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>'
    )
    parent = "base_link"
    for i in range(6):
        jid = i + 1
        placement = model.jointPlacements[jid].homogeneous
        inertia = model.inertias[jid]
        A_i = dh_transform(0.0, spec.d[i], spec.a[i], spec.alpha[i])
        shapes = []
        for p0, p1 in spec.link_segments(i):
            q0, q1 = ((A_i @ np.r_[p, 1.0])[:3] for p in (p0, p1))
            for tag in ("visual", "collision"):
                shapes.append(_cylinder(q0, q1, spec.link_radius[i], tag))
        axis = "0 0 1" if spec.sign[i] > 0 else "0 0 -1"
        velocity = spec.velocity_limit[i] if np.isfinite(spec.velocity_limit[i]) else 100.0
        ic = np.asarray(inertia.inertia)
        inertia_xml = (
            f'<inertia ixx="{ic[0, 0]:.12g}" ixy="{ic[0, 1]:.12g}" ixz="{ic[0, 2]:.12g}" '
            f'iyy="{ic[1, 1]:.12g}" iyz="{ic[1, 2]:.12g}" izz="{ic[2, 2]:.12g}"/>'
        )
        lines.append(
            f'<link name="link{jid}"><inertial><origin xyz="{_fmt(inertia.lever)}" rpy="0 0 0"/>'
            f'<mass value="{inertia.mass:.12g}"/>{inertia_xml}</inertial>{"".join(shapes)}</link>'
        )
        lines.append(
            f'<joint name="joint{jid}" type="revolute"><parent link="{parent}"/>'
            f'<child link="link{jid}"/>{_origin(placement)}<axis xyz="{axis}"/>'
            f'<limit lower="{spec.lower[i]:.12g}" upper="{spec.upper[i]:.12g}" '
            f'effort="1000" velocity="{velocity:.12g}"/></joint>'
        )
        parent = f"link{jid}"
    flange = model.frames[arm.flange_frame_id].placement.homogeneous
    lines.append(
        '<link name="flange"><inertial><mass value="0"/>'
        '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>'
    )
    lines.append(
        f'<joint name="flange_joint" type="fixed"><parent link="link6"/>'
        f'<child link="flange"/>{_origin(flange)}</joint>'
    )
    lines.append("</robot>\n")
    return "\n".join(lines)


def write_arm_urdf(arm: ArmModel, path) -> Path:
    """Write :func:`arm_urdf` to ``path`` and return the path."""
    path = Path(path)
    path.write_text(arm_urdf(arm), encoding="utf-8")
    return path
