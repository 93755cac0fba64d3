"""An existing task carried onto another object, explicitly, and the refusal to do it silently.

A task wrench cluster (TWC) or task motion sequence (TMS) is recorded or simulated with one
tool: its rows are in that tool's object frame (COM origin, principal axes) and their size
follows that tool's mass and length. Using them on another object needs a stated mapping:

- **Frames**: ``R_target_source`` (3, 3) rotates source object-frame vectors into the target's
  object frame (``v_target = R v_source``). The default, the identity, matches the principal
  axes (long with long, ...). A rotation from a registration may be given instead, or a 4x4
  rigid transform ``T_target_source`` (the source COM at ``t`` in the target frame): the
  torque is then transported, ``tau' = R tau + t x (R f)``.
- **Scale** (``scale=``):

  ``"mass_size"`` (default)
      forces x ``m_t / m_s``, torques x ``(m_t / m_s) (L_t / L_s)`` (``L`` the characteristic
      length). Assumes the task's wrenches are dominated by the tool's own gravity and
      inertia under the same motion (``f = m (a - g)`` scales with mass) and that the torques
      are moments of such forces at points of the tool, whose lever arms scale with its size.
      The rotational inertia term ``I alpha`` scales as ``m L^2`` instead; it is neglected.
  ``"mass"``
      forces and torques x ``m_t / m_s`` (the same lever arms: the task acts at the same
      points, e.g. two tools of one size and different material).
  ``"none"``
      only the rotation. A contact force set by the environment (an insertion's friction, a
      surface's stiffness, a cut's resistance) does not scale with the tool's mass.

:func:`check_task_tool` refuses a task whose tool is not this very object (names are not
enough: an imported mesh called ``hammer`` is not the library hammer).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from taskgrasp.kinematics.builtin_motions import TaskMotion
from taskgrasp.models.objects import OBJECTS, get_object

from .spec import TaskSpecError

__all__ = [
    "SCALES",
    "TaskToolMismatchError",
    "check_task_tool",
    "map_task_motion",
    "map_task_wrenches",
    "mapped_source",
    "scale_factors",
]

#: Scaling rules of :func:`map_task_wrenches`.
SCALES = ("none", "mass", "mass_size")


class TaskToolMismatchError(TaskSpecError):
    """A task's wrenches belong to another object than the one being planned on."""


def scale_factors(source_obj, target_obj, scale: str = "mass_size") -> tuple[float, float]:
    """``(k_force, k_torque)`` of a mapping rule (see the module docstring)."""
    if scale not in SCALES:
        raise ValueError(f"scale={scale!r}; expected one of {', '.join(SCALES)}")
    if scale == "none":
        return 1.0, 1.0
    k_m = float(target_obj.mass) / float(source_obj.mass)
    if scale == "mass":
        return k_m, k_m
    return k_m, k_m * float(target_obj.characteristic_length) / float(
        source_obj.characteristic_length
    )


def _transform(R_target_source) -> tuple[np.ndarray, np.ndarray]:
    """(R (3, 3), t (3,)) from ``None``, a rotation or a 4x4 rigid transform."""
    if R_target_source is None:
        return np.eye(3), np.zeros(3)
    T = np.asarray(R_target_source, float)
    if T.shape == (4, 4):
        if not np.allclose(T[3], [0, 0, 0, 1]):
            raise ValueError(f"T_target_source: last row must be [0, 0, 0, 1]; found {T[3]}")
        R, t = T[:3, :3], T[:3, 3].copy()
    elif T.shape == (3, 3):
        R, t = T, np.zeros(3)
    else:
        raise ValueError(
            f"R_target_source: expected a (3, 3) rotation or a (4, 4) rigid transform; found "
            f"shape {T.shape}"
        )
    if not (np.allclose(R.T @ R, np.eye(3), atol=1e-6) and np.linalg.det(R) > 0):
        raise ValueError(
            "R_target_source is not a rotation (orthonormal, det +1); pass the rotation of the "
            "registration only (sizes are scaled by scale=, a reflection is not a rigid match)"
        )
    return R, t


def map_task_wrenches(
    w, source_obj, target_obj, *, R_target_source=None, scale: str = "mass_size"
) -> np.ndarray:
    """Carry TWC rows of ``source_obj`` onto ``target_obj``.

    Parameters
    ----------
    w : (n, 6) array
        Wrenches on the source tool, its object frame, N and N m about its COM.
    source_obj, target_obj : ObjectModel
    R_target_source : (3, 3) or (4, 4) array, optional
        Source object frame -> target object frame (default identity: principal axes
        matched); a 4x4 also moves the torque reference by its translation (m, target frame).
    scale : {"mass_size", "mass", "none"}
        See the module docstring.

    Returns
    -------
    (n, 6) array
        Wrenches on the target tool, its object frame, N and N m about its COM.
    """
    w = np.asarray(w, float)
    if w.ndim != 2 or w.shape[1] != 6:
        raise ValueError(f"w: expected (n, 6) wrenches; found shape {w.shape}")
    R, t = _transform(R_target_source)
    k_f, k_t = scale_factors(source_obj, target_obj, scale)
    f = k_f * (w[:, :3] @ R.T)
    tau = k_t * (w[:, 3:] @ R.T) + np.cross(t, f)
    return np.hstack([f, tau])


def mapped_source(source: str) -> str:
    """The source label of data mapped from data of ``source`` (e.g. ``mapped from simulated``)."""
    return f"mapped from {source}"


def map_task_motion(
    motion: TaskMotion, source_obj, target_obj, R_target_source=None, *, scale: str = "mass_size"
) -> TaskMotion:
    """Carry a task motion of ``source_obj`` onto ``target_obj``.

    The target moves so that its frame stays matched to the source's: ``T_task_target =
    T_task_source @ inv(T_target_source)`` (the same COM path when the frames share their
    origin). The tool mass becomes the target's, so gravity and inertia are recomputed from it
    by the dynamics; the contact wrench (gravity excluded) is mapped by
    :func:`map_task_wrenches` with ``scale`` (use ``"none"`` when the environment sets the
    contact force).

    Parameters
    ----------
    motion : TaskMotion
    source_obj, target_obj : ObjectModel
    R_target_source : (3, 3) or (4, 4) array, optional
    scale : {"mass_size", "mass", "none"}

    Returns
    -------
    TaskMotion
        Source label ``mapped from <motion.source>``; ``params["mapping"]`` records the rule.
    """
    R, t = _transform(R_target_source)
    T_target_source = np.eye(4)
    T_target_source[:3, :3], T_target_source[:3, 3] = R, t
    T_task_target = np.asarray(motion.T_task_object, float) @ np.linalg.inv(T_target_source)
    wrench = map_task_wrenches(
        motion.wrench, source_obj, target_obj, R_target_source=T_target_source, scale=scale
    )
    k_f, k_t = scale_factors(source_obj, target_obj, scale)
    mapping = {
        "from": source_obj.name,
        "to": target_obj.name,
        "scale": scale,
        "k_force": k_f,
        "k_torque": k_t,
        "T_target_source": T_target_source.tolist(),
    }
    return replace(
        motion,
        name=f"{motion.name} on {target_obj.name}",
        T_task_object=T_task_target,
        wrench=wrench,
        tool_mass=float(target_obj.mass),
        source=mapped_source(motion.source),
        description=f"{motion.description} (mapped from {source_obj.name} onto "
        f"{target_obj.name}, scale={scale})",
        params={**motion.params, "mapping": mapping},
    )


def _same_geometry(a, b) -> bool:
    va, vb = np.asarray(a.mesh.vertices), np.asarray(b.mesh.vertices)
    return (
        va.shape == vb.shape
        and np.allclose(va, vb, rtol=0, atol=1e-9)
        and np.isclose(a.mass, b.mass, rtol=1e-9, atol=0)
    )


def check_task_tool(task_tool: str, obj) -> None:
    """Refuse a task whose wrenches belong to another object than ``obj``.

    ``task_tool`` is the library tool a task was demonstrated with. ``obj`` is accepted only if
    it is that library object itself: procedural, same name, same mesh and mass. An imported
    object named like a library one, or a library object of another name, is refused.

    Raises
    ------
    TaskToolMismatchError
        One line naming both objects and the fix (map it with ``task_from=<tool>`` or give a
        wrench spec ``task=wrench:<spec>``).
    """
    reason = None
    if task_tool not in OBJECTS:
        reason = f"{task_tool!r} is not a library object"
    elif obj.name != task_tool:
        reason = f"the object is {obj.name!r}"
    elif obj.source != "procedural":
        reason = f"the object {obj.name!r} is {obj.source}, not the library's {task_tool!r}"
    elif obj is not get_object(task_tool) and not _same_geometry(obj, get_object(task_tool)):
        reason = f"the object {obj.name!r} differs from the library's {task_tool!r} (mesh or mass)"
    if reason is not None:
        raise TaskToolMismatchError(
            f"the task's wrenches belong to the tool {task_tool!r} (its frame, mass and size) but "
            f"{reason}; fix: map it explicitly with task_from={task_tool} or give a wrench spec "
            "task=wrench:<spec>"
        )
