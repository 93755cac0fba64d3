"""Shadow Dexterous Hand, converted by the project from the MJCF shipped in gymnasium-robotics.

Source model: ``gymnasium_robotics/envs/assets/hand/reach.xml`` (+ ``robot.xml``,
``shared.xml``, ``shared_asset.xml`` and the STL meshes in ``assets/stls/hand``) of the PyPI
package ``gymnasium-robotics``. Its ``assets/LICENSE.md`` says the ShadowHand model is based on
Shadow Robot's ``sr_description`` models and on code by Vikash Kumar (UW) under the Apache
License 2.0 (full text in that file); gymnasium-robotics itself is MIT. We do not copy the
files: :func:`shadow_hand` compiles the installed MJCF with ``mujoco`` at run time and reads the
compiled kinematic tree (``body_pos``/``body_quat``, hinge axes and ranges, inertials), the
collision geoms (capsules and boxes, group 4 / class ``robot0:DC_Hand``) and the tendon
couplings (MODELS.md, Shadow hand).

Conversion
----------
- Base link = ``robot0:forearm`` (the hand's base frame); every body below it becomes a link
  named without the ``robot0:`` prefix, every hinge a revolute joint (24: WRJ1, WRJ0, FFJ3..0,
  MFJ3..0, RFJ3..0, LFJ4..0, THJ4..0), all hinge anchors are at the body origin (checked).
- Collision: the MJCF's primitive collision geoms are kept exactly; the forearm's convex mesh
  is replaced by its mujoco-computed bounding box (``geom_aabb``), an approximation.
- Couplings: each fixed tendon ``T_<F>J1c`` (range +-0.001) ties
  ``c0 * <F>J0 + c1 * <F>J1 = 0``, read as ``<F>J0 = (-c1 / c0) * <F>J1`` (ratio 0.00805/0.00705
  = 1.1418 in this MJCF). ``<F>J1`` is the actuated joint (the MJCF's actuators), so the 20
  motors are the MJCF's 20 actuators and ``<F>J0`` follows. Above
  ``<F>J1 = 1.571 / 1.1418`` the follower sits at its limit (``joints_from_motors`` clips).
- Fingertip frames: the far end of each distal collision capsule (body axes); thumb tip = the
  end of the ``thdistal`` capsule.

Eigengrasps (not published data)
--------------------------------
No published synergy matrix for this model is available to the project, so the first two
eigengrasps are *constructed* by this documented, reproducible procedure (not Santello et al.'s
data; they only follow its qualitative finding that synergy 1 is mainly flexion/extension and
synergy 2 mainly abduction/adduction, dissertation 6.3.1):

1. ``E1`` (flexion) ∝ ``q_close - q_open`` with ``q_open`` = the zero posture and ``q_close`` =
   every finger's coupled flexion chain at its upper limit (J2 = 1.571; J1 at the value whose
   follower J0 reaches 1.571), LFJ4 at its upper limit, THJ3 at its upper limit, and THJ4 /
   THJ0 each at the limit (lower or upper) whose single-joint motion from ``q_close`` of the
   other joints brings the thumb tip closer to the middle fingertip (decided by FK).
2. ``E2`` (abduction) ∝ FFJ3, RFJ3, LFJ3 each at the end of its range whose motion moves that
   fingertip away from the middle fingertip (decided by FK at ``q_open``), MFJ3 = 0.

Rows are unit vectors in joint space (rad); ``eigengrasp_origin`` = ``q_open``.
"""

from __future__ import annotations

import os
from functools import lru_cache

import numpy as np
from scipy.spatial.transform import Rotation

from .base import Coupling, Frame, HandModel, Joint, Link, Shape
from .base import transform as _T

__all__ = ["SHADOW_LICENSE", "load_shadow_mjcf", "shadow_hand", "shadow_mjcf_path"]

SHADOW_LICENSE = (
    "Shadow hand MJCF + STL meshes from gymnasium-robotics (MIT); assets/LICENSE.md: based on "
    "Shadow Robot sr_description and Vikash Kumar's code, Apache License 2.0"
)
_PREFIX = "robot0:"
_ROOT = "robot0:forearm"
_FINGERS = ("ff", "mf", "rf", "lf", "th")


def shadow_mjcf_path() -> str:
    """Path of the Shadow hand scene ``reach.xml`` inside the installed gymnasium-robotics."""
    import importlib.util

    spec = importlib.util.find_spec("gymnasium_robotics")
    if spec is None or not spec.submodule_search_locations:
        raise ModuleNotFoundError(
            "the Shadow hand model needs the package gymnasium-robotics (MJCF + meshes); "
            "install it with: pip install 'gymnasium-robotics>=1.2'"
        )
    root = list(spec.submodule_search_locations)[0]
    path = os.path.join(root, "envs", "assets", "hand", "reach.xml")
    if not os.path.exists(path):
        raise FileNotFoundError(
            f"gymnasium-robotics is installed but {path} is missing; expected the Shadow hand "
            "MJCF there. Reinstall gymnasium-robotics."
        )
    return path


@lru_cache(maxsize=1)
def load_shadow_mjcf():
    """The compiled ``mujoco.MjModel`` of the Shadow hand scene (cached)."""
    import mujoco

    return mujoco.MjModel.from_xml_path(shadow_mjcf_path())


def _quat_wxyz_matrix(q) -> np.ndarray:
    w, x, y, z = (float(v) for v in q)
    return Rotation.from_quat([x, y, z, w]).as_matrix()


def _strip(name: str) -> str:
    return name[len(_PREFIX) :] if name.startswith(_PREFIX) else name


def _convert(m) -> dict:
    import mujoco

    def name(kind, i):
        return mujoco.mj_id2name(m, kind, i)

    B, J, G = mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_GEOM
    root = mujoco.mj_name2id(m, B, _ROOT)
    inside = {root}
    links, joints, shapes = [], [], []
    for b in range(m.nbody):
        if b != root and int(m.body_parentid[b]) not in inside:
            continue
        inside.add(b)
        lname = _strip(name(B, b))
        R = _quat_wxyz_matrix(m.body_iquat[b])
        links.append(
            Link(
                lname,
                float(m.body_mass[b]),
                tuple(m.body_ipos[b]),
                tuple(map(tuple, R @ np.diag(m.body_inertia[b]) @ R.T)),
                estimated=False,
            )
        )
        if b != root:
            origin = _T(m.body_pos[b], _quat_wxyz_matrix(m.body_quat[b]))
            parent = _strip(name(B, int(m.body_parentid[b])))
            nj = int(m.body_jntnum[b])
            if nj == 0:
                joints.append(Joint(lname + "_fixed", parent, lname, origin, kind="fixed"))
            elif nj == 1:
                j = int(m.body_jntadr[b])
                if m.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE or np.abs(m.jnt_pos[j]).max() > 0:
                    raise ValueError(
                        f"Shadow MJCF joint {name(J, j)!r}: expected a hinge anchored at its "
                        "body origin; found another joint type or an offset anchor. The "
                        "converter does not handle this MJCF version."
                    )
                lo, hi = (float(v) for v in m.jnt_range[j])
                joints.append(
                    Joint(
                        _strip(name(J, j)),
                        parent,
                        lname,
                        origin,
                        tuple(float(v) for v in m.jnt_axis[j]),
                        "revolute",
                        lo,
                        hi,
                        effort=float(max(abs(m.actuator_forcerange).max(), 1.0)),
                        velocity=2.0,
                    )
                )
            else:
                raise ValueError(f"Shadow MJCF body {lname!r} has {nj} joints; expected 0 or 1.")
        for g in range(m.ngeom):
            if int(m.geom_bodyid[g]) != b or int(m.geom_group[g]) != 4:
                continue
            gname = _strip(name(G, g))
            T = _T(m.geom_pos[g], _quat_wxyz_matrix(m.geom_quat[g]))
            s = m.geom_size[g]
            t = int(m.geom_type[g])
            if t == mujoco.mjtGeom.mjGEOM_CAPSULE:
                shapes.append(Shape(lname, "capsule", (float(s[0]), 2 * float(s[1])), T, gname))
            elif t == mujoco.mjtGeom.mjGEOM_BOX:
                shapes.append(Shape(lname, "box", tuple(2 * float(v) for v in s), T, gname))
            elif t == mujoco.mjtGeom.mjGEOM_SPHERE:
                shapes.append(Shape(lname, "sphere", (float(s[0]),), T, gname))
            elif t == mujoco.mjtGeom.mjGEOM_MESH:
                aabb = m.geom_aabb[g]
                shapes.append(
                    Shape(
                        lname,
                        "box",
                        tuple(2 * float(v) for v in aabb[3:]),
                        T @ _T(aabb[:3]),
                        gname + "_aabb",
                    )
                )
    couplings = []
    T_TENDON = mujoco.mjtObj.mjOBJ_TENDON
    for t in range(m.ntendon):
        tname = _strip(name(T_TENDON, t))
        adr, num = int(m.tendon_adr[t]), int(m.tendon_num[t])
        if num != 2 or not tname.endswith("J1c"):
            continue
        (j0, c0), (j1, c1) = (
            (int(m.wrap_objid[adr + i]), float(m.wrap_prm[adr + i])) for i in range(2)
        )
        follower, leader = _strip(name(J, j0)), _strip(name(J, j1))
        couplings.append(
            Coupling(
                follower,
                leader,
                -c1 / c0,
                source=f"MJCF fixed tendon {tname}: {c0:g}*{follower} + {c1:g}*{leader} "
                f"in [{m.tendon_range[t][0]:g}, {m.tendon_range[t][1]:g}]",
            )
        )
    motors = []
    for a in range(m.nu):
        if int(m.actuator_trntype[a]) != mujoco.mjtTrn.mjTRN_JOINT:
            raise ValueError("Shadow MJCF: expected joint actuators only.")
        motors.append(_strip(name(J, int(m.actuator_trnid[a][0]))))
    return {
        "links": links,
        "joints": joints,
        "shapes": shapes,
        "couplings": couplings,
        "motors": motors,
    }


def _tip_frames(shapes) -> list:
    frames = []
    for f in _FINGERS:
        s = next(s for s in shapes if s.link == f"{f}distal" and s.kind == "capsule")
        r, length = s.size
        T = np.asarray(s.T_link_shape) @ _T((0, 0, length / 2 + r))
        T[:3, :3] = np.eye(3)
        frames.append(Frame(f"{f}_tip", s.link, T))
    return frames


def _eigengrasps(hand: HandModel, couplings) -> tuple:
    names = hand.joint_names
    idx = {n: i for i, n in enumerate(names)}
    q_open = hand.zero()
    ratio = {c.leader: c.ratio for c in couplings}
    q_close = q_open.copy()
    for f in ("FF", "MF", "RF", "LF"):
        q_close[idx[f"{f}J2"]] = hand.upper[idx[f"{f}J2"]]
        lead = f"{f}J1"
        q_close[idx[lead]] = min(hand.upper[idx[lead]], hand.upper[idx[f"{f}J0"]] / ratio[lead])
        q_close[idx[f"{f}J0"]] = ratio[lead] * q_close[idx[lead]]
    q_close[idx["LFJ4"]] = hand.upper[idx["LFJ4"]]
    q_close[idx["THJ3"]] = hand.upper[idx["THJ3"]]

    def dist_thumb_mf(q):
        p = hand.fk(q, check=False)
        fm = hand.frame_map
        a = p[fm["th_tip"].link] @ fm["th_tip"].T_link_frame
        b = p[fm["mf_tip"].link] @ fm["mf_tip"].T_link_frame
        return np.linalg.norm(a[:3, 3] - b[:3, 3])

    for jn in ("THJ4", "THJ0"):
        i = idx[jn]
        best = None
        for lim in (hand.lower[i], hand.upper[i]):
            q = q_close.copy()
            q[i] = lim
            d = dist_thumb_mf(q)
            if best is None or d < best[0]:
                best = (d, lim)
        q_close[i] = best[1]
    e1 = q_close - q_open
    e2 = np.zeros_like(q_open)
    mf = hand.fingertip_positions(q_open, check=False)[1]
    for k, f in ((0, "FF"), (2, "RF"), (3, "LF")):
        i = idx[f"{f}J3"]
        best = None
        for lim in (hand.lower[i], hand.upper[i]):
            q = q_open.copy()
            q[i] = lim
            d = np.linalg.norm(hand.fingertip_positions(q, check=False)[k] - mf)
            if best is None or d > best[0]:
                best = (d, lim)
        e2[i] = best[1] - q_open[i]
    E = np.vstack([e1 / np.linalg.norm(e1), e2 / np.linalg.norm(e2)])
    return E, q_open


@lru_cache(maxsize=1)
def shadow_hand() -> HandModel:
    """The Shadow Dexterous Hand :class:`~taskgrasp.models.hands.base.HandModel` (cached).

    Built from the compiled gymnasium-robotics MJCF (see the module docstring); needs the
    packages ``mujoco`` and ``gymnasium-robotics``.
    """
    c = _convert(load_shadow_mjcf())
    joints = c["joints"]
    names = [j.name for j in joints if j.kind != "fixed"]
    idx = {n: i for i, n in enumerate(names)}
    M = np.zeros((len(names), len(c["motors"])))
    for a, jn in enumerate(c["motors"]):
        M[idx[jn], a] = 1.0
    for cp in c["couplings"]:
        M[idx[cp.follower], c["motors"].index(cp.leader)] = cp.ratio
    frames = _tip_frames(c["shapes"])
    palm = next(link.name for link in c["links"] if link.name == "palm")
    # palm face: the -y face of collision box C_palm0 (fingers flex toward -y); z = out of palm
    R_palm = np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])
    box = next(s for s in c["shapes"] if s.name == "C_palm0")
    face = np.asarray(box.T_link_shape)[:3, 3] - np.array([0.0, box.size[1] / 2, 0.0])
    frames.append(Frame("palm_center", palm, _T(face, R_palm)))
    kw = dict(
        name="shadow_hand",
        base_link=_strip(_ROOT),
        links=tuple(c["links"]),
        joints=tuple(joints),
        shapes=tuple(c["shapes"]),
        frames=tuple(frames),
        motor_names=tuple(c["motors"]),
        motor_matrix=M,
        couplings=tuple(c["couplings"]),
        grasp_types=("power", "power_sphere", "precision", "precision_sphere", "lateral_pinch"),
        palm_links=("palm", "lfmetacarpal"),
        fingertip_frames=tuple(f"{f}_tip" for f in _FINGERS),
        thumb_tip_frame="th_tip",
        source=f"compiled MJCF {shadow_mjcf_path()} ({SHADOW_LICENSE})",
        extra={"finger_joints": tuple(n for n in names if not n.startswith("WR"))},
    )
    draft = HandModel(**kw)
    E, origin = _eigengrasps(draft, c["couplings"])
    return HandModel(
        **kw,
        eigengrasps=E,
        eigengrasp_origin=origin,
        eigengrasp_source=(
            "constructed by the documented procedure in taskgrasp/models/hands/shadow.py "
            "(E1 flexion, E2 abduction); not published synergy data"
        ),
    )
