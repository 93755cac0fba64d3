"""One pybullet DIRECT client per process, with hands and objects loaded once and cached.

The simulator is kinematic: bodies are placed with ``resetBasePositionAndOrientation`` and
``resetJointStatesMultiDof`` (all joints in one call) and queried with ``getClosestPoints``;
``stepSimulation`` is never called (GraspIt!'s autograsp is a kinematic closing loop too).
The object sits at the world origin with identity orientation, so **world coordinates are
object-frame coordinates**.

- Hands: :func:`~taskgrasp.models.hands.hand_urdf` written to a cache folder and loaded with a
  fixed base. pybullet's base position is the base link's *inertial* frame, so
  :meth:`LoadedHand.set_wrist` composes the wrist pose with the URDF inertial offset.
- Objects: the object's convex parts (object frame) written as one OBJ with a group per part
  (:meth:`ObjectModel.export_parts_obj`); pybullet builds a compound of one convex hull per
  group (no V-HACD at run time), with Bullet's 1 mm collision margin removed so gaps and
  points are measured on the true surface. A single part whose vertices all lie on a sphere
  is simulated as the exact sphere (:func:`sphere_radius`).

pybullet is imported only by ``taskgrasp.sim`` and ``taskgrasp.execution`` (the import contract,
ARCHITECTURE.md).
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
import shutil
import tempfile
import weakref
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from taskgrasp.models.hands import hand_urdf

__all__ = ["LoadedHand", "SimClient", "get_client", "object_key", "sphere_radius"]


def _pb():
    import pybullet

    return pybullet


def object_key(obj) -> str:
    """A content key of an :class:`ObjectModel`'s convex parts (name + sha1 of the vertices)."""
    h = hashlib.sha1(obj.name.encode())
    for part in obj.parts:
        h.update(np.ascontiguousarray(part.vertices, dtype=np.float64).tobytes())
        h.update(np.ascontiguousarray(part.faces, dtype=np.int64).tobytes())
    return f"{obj.name}-{h.hexdigest()[:16]}"


def sphere_radius(obj, rtol: float = 1e-6) -> float | None:
    """The radius if ``obj`` is one convex part whose vertices all lie on a sphere about the
    COM (a tessellated sphere), else ``None``.

    Such an object is simulated as pybullet's exact ``GEOM_SPHERE`` (the shape the mesh
    approximates): a tessellated hull of thousands of vertices makes every distance query
    linear in the vertex count.
    """
    if len(obj.parts) != 1:
        return None
    r = np.linalg.norm(np.asarray(obj.parts[0].vertices), axis=1)
    if len(r) < 12 or r.max() - r.min() > rtol * r.max():
        return None
    return float(r.max())


@dataclass
class LoadedHand:
    """A hand model loaded in a :class:`SimClient`.

    Attributes
    ----------
    model : HandModel
    body : int
        pybullet body id.
    joint_index : dict
        Movable joint name -> pybullet joint index.
    link_index : dict
        Link name -> pybullet link index (the base link is ``-1``).
    link_names : dict
        pybullet link index -> link name (collision links and the base).
    T_base_inertial : (4, 4) array
        The base link's inertial frame in its link frame (pybullet's base position).
    """

    model: object
    body: int
    joint_index: dict
    link_index: dict
    link_names: dict
    T_base_inertial: np.ndarray
    cid: int
    _q_index: np.ndarray = field(default=None, repr=False)

    def set_wrist(self, T_object_base) -> None:
        """Place the hand's base frame at ``T_object_base`` (4, 4) (object frame = world)."""
        pb = _pb()
        T = np.asarray(T_object_base, float) @ self.T_base_inertial
        # a product of rotations: valid as it is (scipy's check is ~4x the conversion)
        quat = Rotation.from_matrix(T[:3, :3], assume_valid=True).as_quat()  # x, y, z, w
        pb.resetBasePositionAndOrientation(self.body, T[:3, 3], quat, physicsClientId=self.cid)

    def set_q(self, q, joints=None) -> None:
        """Set movable joints (all, or the indices ``joints`` of ``q``; rad or m) in one
        pybullet call (``resetJointStatesMultiDof``: the same placement as one
        ``resetJointState`` per joint, tested equal)."""
        idx = self._q_index
        sel = range(len(idx)) if joints is None else joints
        pb_joints = [int(idx[i]) for i in sel]
        if pb_joints:
            _pb().resetJointStatesMultiDof(
                self.body, pb_joints, [[float(q[i])] for i in sel], physicsClientId=self.cid
            )

    def gap(self, body: int, query: float, link: str | None = None) -> float:
        """Smallest signed distance (m; negative = overlap) from the hand, or its link
        ``link``, to the body ``body`` at their current poses; ``query`` (m) when nothing is
        closer than ``query`` (pybullet ``getClosestPoints``)."""
        kwargs = {} if link is None else {"linkIndexA": self.link_index[link]}
        rows = _pb().getClosestPoints(self.body, body, query, physicsClientId=self.cid, **kwargs)
        return min((r[8] for r in rows), default=query)


class SimClient:
    """A pybullet DIRECT client with cached hands and objects (use :func:`get_client`)."""

    def __init__(self, cache_dir: str | os.PathLike | None = None):
        pb = _pb()
        self.cid = pb.connect(pb.DIRECT)
        self.pid = os.getpid()
        if cache_dir is None:
            # a folder of its own, removed when the client goes (or at exit) by this process
            # only: a forked child that inherits the client must not delete its parent's files
            self.cache_dir = Path(tempfile.mkdtemp(prefix=f"taskgrasp-sim-{self.pid}-"))
            self._remove_cache = weakref.finalize(
                self, _remove_own_folder, self.cache_dir, self.pid
            )
        else:
            self.cache_dir = Path(cache_dir)
            self.cache_dir.mkdir(parents=True, exist_ok=True)
            self._remove_cache = None
        self._hands: dict = {}
        self._hand_bodies: dict = {}
        self._objects: dict = {}
        self._by_id: dict = {}

    # ------------------------------------------------------------------ hands
    def hand(self, model) -> LoadedHand:
        """The :class:`LoadedHand` of ``model``: loaded on first use; an equal model (same URDF
        text) built again reuses the loaded body."""
        hit = self._hands.get(id(model))
        if hit is not None and hit.model is model:
            return hit
        pb = _pb()

        text = hand_urdf(model, visual=False)
        digest = hashlib.sha1(text.encode()).hexdigest()[:16]
        if digest in self._hand_bodies:  # an equal model built again: same body
            loaded = dataclasses.replace(self._hand_bodies[digest], model=model)
            self._hands[id(model)] = loaded
            return loaded
        path = self.cache_dir / f"{model.name}-{digest}.urdf"
        path.write_text(text, encoding="utf-8")
        body = pb.loadURDF(
            str(path), useFixedBase=True, physicsClientId=self.cid, basePosition=[0, 0, 10]
        )
        joint_index, link_index, link_names = {}, {model.base_link: -1}, {-1: model.base_link}
        for i in range(pb.getNumJoints(body, physicsClientId=self.cid)):
            info = pb.getJointInfo(body, i, physicsClientId=self.cid)
            jname, lname = info[1].decode(), info[12].decode()
            link_index[lname] = i
            link_names[i] = lname
            if info[2] != pb.JOINT_FIXED:
                joint_index[jname] = i
        missing = [n for n in model.joint_names if n not in joint_index]
        if missing:
            raise RuntimeError(
                f"hand {model.name!r}: pybullet did not load movable joints {missing} from "
                f"{path}; expected every joint of the model. The URDF writer and the model "
                "disagree: report this."
            )
        pos, orn = pb.getDynamicsInfo(body, -1, physicsClientId=self.cid)[3:5]
        T_bi = np.eye(4)
        T_bi[:3, :3] = Rotation.from_quat(orn).as_matrix()
        T_bi[:3, 3] = pos
        loaded = LoadedHand(
            model=model,
            body=body,
            joint_index=joint_index,
            link_index=link_index,
            link_names=link_names,
            T_base_inertial=T_bi,
            cid=self.cid,
            _q_index=np.array([joint_index[n] for n in model.joint_names], dtype=int),
        )
        self._hands[id(model)] = loaded
        self._hand_bodies[digest] = loaded
        return loaded

    # ------------------------------------------------------------------ objects
    def object(self, obj) -> int:
        """The pybullet body id of ``obj`` (a compound of its convex parts) at the origin."""
        hit = self._by_id.get(id(obj))
        if hit is not None and hit[0] is obj:
            return hit[1]
        key = object_key(obj)
        if key in self._objects:
            self._by_id[id(obj)] = (obj, self._objects[key])
            return self._objects[key]
        pb = _pb()
        radius = sphere_radius(obj)
        if radius is not None:
            shape = pb.createCollisionShape(pb.GEOM_SPHERE, radius=radius, physicsClientId=self.cid)
            path = "(exact sphere)"
        else:
            path = obj.export_parts_obj(self.cache_dir / f"{key}.obj")
            shape = pb.createCollisionShape(
                pb.GEOM_MESH, fileName=str(path), physicsClientId=self.cid
            )
        if shape < 0:
            raise RuntimeError(
                f"object {obj.name!r}: pybullet could not make a collision shape from {path}; "
                "expected convex parts with at least 4 non-coplanar vertices each."
            )
        body = pb.createMultiBody(0.0, shape, physicsClientId=self.cid)
        # Bullet pads convex hulls with a 1 mm collision margin: gaps and contact points would
        # be measured from a surface 1 mm outside the object. Remove it.
        pb.changeDynamics(body, -1, collisionMargin=0.0, physicsClientId=self.cid)
        self._objects[key] = body
        self._by_id[id(obj)] = (obj, body)
        return body

    def close(self) -> None:
        """Disconnect the client."""
        pb = _pb()
        if pb.isConnected(self.cid):
            pb.disconnect(self.cid)
        self._hands.clear()
        self._hand_bodies.clear()
        self._objects.clear()
        self._by_id.clear()
        if self._remove_cache is not None:
            self._remove_cache()  # pybullet read the URDF and OBJ files when it loaded them


def _remove_own_folder(path: Path, owner_pid: int) -> None:
    """Remove the client's temporary folder ``path`` if this process (``owner_pid``) made it."""
    if os.getpid() == owner_pid:
        shutil.rmtree(path, ignore_errors=True)


_CLIENT: SimClient | None = None


def get_client() -> SimClient:
    """The process's :class:`SimClient` (created on first use; a forked worker gets its own)."""
    global _CLIENT
    if _CLIENT is None or _CLIENT.pid != os.getpid():
        _CLIENT = SimClient()
    return _CLIENT
