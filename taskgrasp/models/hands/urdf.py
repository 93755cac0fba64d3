"""URDF writer for :class:`~taskgrasp.models.hands.base.HandModel` (pybullet, pinocchio).

URDF link frames are the model's link frames (a link frame is its parent joint's frame), so
pybullet's ``getLinkState(...)[4:6]`` (the URDF link frame) and pinocchio's joint placements
equal :meth:`HandModel.fk`. Couplings are written as ``<mimic>`` elements (pybullet ignores
them: the simulator applies the hand's transmission itself). Named frames (fingertips, thumb
tip) are written as massless links on fixed joints so they can be looked up by name.

Capsules: pybullet reads ``<capsule radius length>`` natively; urdfdom-based readers
(pinocchio) do not, so ``capsules="cylinder_spheres"`` writes a capsule as a cylinder plus
two spheres (the same solid).
"""

from __future__ import annotations

import warnings
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
from scipy.spatial.transform import Rotation

from .base import HandModel

__all__ = ["hand_pinocchio_model", "hand_urdf", "write_hand_urdf"]


def _fmt(values) -> str:
    return " ".join(f"{float(v):.17g}" for v in values)


def _origin(T) -> str:
    T = np.asarray(T, dtype=float)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # gimbal lock: rpy still valid
        rpy = Rotation.from_matrix(T[:3, :3]).as_euler("xyz")
    return f'<origin xyz="{_fmt(T[:3, 3])}" rpy="{_fmt(rpy)}"/>'


def _geometry(kind: str, size: tuple) -> str:
    if kind == "box":
        return f'<box size="{_fmt(size)}"/>'
    if kind == "sphere":
        return f'<sphere radius="{float(size[0]):.17g}"/>'
    if kind == "cylinder":
        return f'<cylinder radius="{float(size[0]):.17g}" length="{float(size[1]):.17g}"/>'
    if kind == "capsule":
        return f'<capsule radius="{float(size[0]):.17g}" length="{float(size[1]):.17g}"/>'
    raise ValueError(f"unknown shape kind {kind!r}; expected box, sphere, cylinder or capsule")


def _shape_xml(shape, capsules: str, visual: bool) -> list:
    parts = []
    if shape.kind == "capsule" and capsules == "cylinder_spheres":
        r, length = shape.size
        parts.append((shape.T_link_shape, "cylinder", (r, length)))
        for sgn in (-1.0, 1.0):
            T = np.asarray(shape.T_link_shape, float) @ np.block(
                [[np.eye(3), np.array([[0.0], [0.0], [sgn * length / 2]])], [np.zeros((1, 3)), 1]]
            )
            parts.append((T, "sphere", (r,)))
    else:
        parts.append((shape.T_link_shape, shape.kind, shape.size))
    tags = ("collision", "visual") if visual else ("collision",)
    return [
        f"<{tag}>{_origin(T)}<geometry>{_geometry(kind, size)}</geometry></{tag}>"
        for T, kind, size in parts
        for tag in tags
    ]


def _inertial(link) -> str:
    i = np.asarray(link.inertia, dtype=float)
    return (
        f'<inertial><origin xyz="{_fmt(link.com)}" rpy="0 0 0"/>'
        f'<mass value="{float(link.mass):.17g}"/>'
        f'<inertia ixx="{i[0, 0]:.17g}" ixy="{i[0, 1]:.17g}" ixz="{i[0, 2]:.17g}" '
        f'iyy="{i[1, 1]:.17g}" iyz="{i[1, 2]:.17g}" izz="{i[2, 2]:.17g}"/></inertial>'
    )


def hand_urdf(
    hand: HandModel,
    *,
    capsules: str = "native",
    visual: bool = True,
    frames: bool = True,
    mimic: str = "all",
) -> str:
    """The URDF text of ``hand``.

    Parameters
    ----------
    hand : HandModel
    capsules : {"native", "cylinder_spheres"}
        How to write capsules (see the module docstring). Use ``"cylinder_spheres"`` for
        pinocchio / urdfdom.
    visual : bool
        Also write every collision primitive as a visual shape.
    frames : bool
        Write named frames (fingertips, thumb tip, palm centre) as massless fixed links.
    mimic : {"all", "rigid", "none"}
        Which couplings to write as ``<mimic>``: all of them (pybullet ignores them anyway),
        only the rigid ones (not the Barrett clutch; for pinocchio's ``mimic=True``), or none.

    Returns
    -------
    str
        URDF XML, metres / kilograms / radians.
    """
    if capsules not in ("native", "cylinder_spheres"):
        raise ValueError(f"capsules must be 'native' or 'cylinder_spheres'; found {capsules!r}")
    if mimic not in ("all", "rigid", "none"):
        raise ValueError(f"mimic must be 'all', 'rigid' or 'none'; found {mimic!r}")
    by_link: dict = {}
    for s in hand.shapes:
        by_link.setdefault(s.link, []).extend(_shape_xml(s, capsules, visual))
    links = {link.name: link for link in hand.links}
    out = [f'<?xml version="1.0"?>\n<robot name={quoteattr(hand.name)}>']
    for name in hand.link_names:
        body = _inertial(links[name]) + "".join(by_link.get(name, []))
        out.append(f"<link name={quoteattr(name)}>{body}</link>")
    mimics = {
        c.follower: c for c in hand.couplings if mimic == "all" or (mimic == "rigid" and c.rigid)
    }
    for j in hand.joints:
        head = (
            f"<joint name={quoteattr(j.name)} type={quoteattr(j.kind)}>"
            f"<parent link={quoteattr(j.parent)}/><child link={quoteattr(j.child)}/>"
            f"{_origin(j.origin)}"
        )
        if j.kind == "fixed":
            out.append(head + "</joint>")
            continue
        m = ""
        if j.name in mimics:
            c = mimics[j.name]
            m = (
                f'<mimic joint={quoteattr(c.leader)} multiplier="{c.ratio:.17g}" '
                f'offset="{c.offset:.17g}"/>'
            )
        out.append(
            head + f'<axis xyz="{_fmt(j.axis)}"/>'
            f'<limit lower="{j.lower:.17g}" upper="{j.upper:.17g}" effort="{j.effort:.17g}" '
            f'velocity="{j.velocity:.17g}"/>{m}</joint>'
        )
    if frames:
        for f in hand.frames:
            out.append(
                f'<link name={quoteattr(f.name)}><inertial><mass value="0"/>'
                '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>'
            )
            out.append(
                f'<joint name={quoteattr(f.name + "_joint")} type="fixed">'
                f"<parent link={quoteattr(f.link)}/><child link={quoteattr(f.name)}/>"
                f"{_origin(f.T_link_frame)}</joint>"
            )
    out.append("</robot>\n")
    return "\n".join(out)


def write_hand_urdf(hand: HandModel, path, **kwargs) -> Path:
    """Write :func:`hand_urdf` (``kwargs`` passed on) to ``path`` and return the path."""
    path = Path(path)
    path.write_text(hand_urdf(hand, **kwargs), encoding="utf-8")
    return path


def hand_pinocchio_model(hand: HandModel, *, mimic: bool = False):
    """A ``pinocchio.Model`` of ``hand`` built from :func:`hand_urdf` (kinematics + inertials).

    Capsules are written as cylinder + spheres (urdfdom has no capsule). With ``mimic=False``
    every joint is free (``nq = hand.n_joints``; apply the couplings yourself); with
    ``mimic=True`` the rigid couplings become pinocchio mimic joints (Shadow: ``nq = 20``; the
    Barrett clutch is never a mimic). Joint and frame names are the model's;
    ``model.getFrameId(link, pinocchio.BODY)`` gives each link frame, equal to
    :meth:`HandModel.fk`.
    """
    import pinocchio as pin

    text = hand_urdf(
        hand, capsules="cylinder_spheres", visual=False, mimic="rigid" if mimic else "none"
    )
    return pin.buildModelFromXML(text, mimic=mimic)
