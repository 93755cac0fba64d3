"""The noise-free hand-motion model of the SYNTHETIC glove data (:mod:`.glove_synth`).

What a hand does when it closes onto an object with an instructed grasp type, before any
subject, trial or sensor variation: the sensor groups and the open hand, the objects and their
grasp types, each type's final posture and closing timing, and the minimum-jerk closing motion.
:mod:`.glove_synth` draws subjects and trials around it and measures them like a glove.

Model
-----
Objects
    :data:`GLOVE_OBJECTS` holds 18 everyday objects, each with a characteristic size ``size_m``
    (diameter of the grasped handle, body or ball, or the width of a flat object, in metres) and
    2-3 associated grasp types, so that each of the 12 grasp types has at least 3 objects (a
    left-out object never removes a class).
Final posture
    Each grasp type has a :class:`GraspMotion`: a final 14-sensor posture at a reference size
    ``size_ref_m``. The posture shifts with the *effective* size ``size_m / hand_scale``: the
    size difference ``clip(size_eff - size_ref_m, -0.04, 0.04)`` m changes the flexion of the
    fingers that close on the object by ``flex_per_m`` (negative: a bigger object means less
    flexion for a wrap and a wider aperture for a precision or sphere grasp) and the finger and
    thumb abduction by ``spread_per_m`` (positive for the sphere types). Fingers that only tuck
    away (e.g. ring and little finger in a tripod grasp) do not depend on size.
Closing motion
    The sensors are split into five groups: thumb (``thumb_mp``, ``thumb_ip``,
    ``thumb_index_abd``), index, middle, ring + little, and finger spread (the three abduction
    sensors between the fingers). During the closing phase ``s`` in [0, 1] each group moves from
    the open posture to the final posture along a minimum-jerk profile
    ``q(u) = 10 u^3 - 15 u^4 + 6 u^5`` with ``u = clip((s - onset) / duration, 0, 1)``; onset
    and duration are per type and group. The timing carries information the final pose does
    not: lateral pinch and small wrap end in similar postures, but in a lateral pinch the fingers
    curl first and the thumb closes last onto the side of the index finger, while in a small
    wrap fingers and thumb close together (dissertation, section 6.1).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from taskgrasp.data.schemas import GLOVE_N_SENSORS, GLOVE_SENSORS, GRASP_TYPES

__all__ = [
    "FINGER_GROUPS",
    "GLOVE_OBJECTS",
    "GRASP_MOTIONS",
    "GROUP_NAMES",
    "OBJECTS_BY_NAME",
    "OPEN_POSTURE",
    "GloveObject",
    "GraspMotion",
    "closing_motion",
    "final_posture",
    "group_timing_vectors",
    "interpolate_postures",
    "minimum_jerk",
]

# --------------------------------------------------------------------------------------------
# Sensor groups and the open hand
# --------------------------------------------------------------------------------------------

#: Sensor indices (into GLOVE_SENSORS) of each finger group that closes with one timing.
FINGER_GROUPS: Mapping[str, tuple[int, ...]] = MappingProxyType(
    {
        "thumb": (0, 1, 2),  # thumb_mp, thumb_ip, thumb_index_abd
        "index": (3, 4),
        "middle": (6, 7),
        "ring_little": (9, 10, 12, 13),
        "spread": (5, 8, 11),  # index_middle_abd, middle_ring_abd, ring_little_abd
    }
)
GROUP_NAMES: tuple[str, ...] = tuple(FINGER_GROUPS)
_FLEX_GROUPS: tuple[str, ...] = ("thumb", "index", "middle", "ring_little")
_THUMB_ABD = GLOVE_SENSORS.index("thumb_index_abd")

#: Nominal open hand before a grasp, shape (14,): fingers extended, thumb abducted, fingers
#: slightly spread.
OPEN_POSTURE: np.ndarray = np.array(
    [0.10, 0.08, 0.50, 0.06, 0.06, 0.35, 0.06, 0.06, 0.35, 0.06, 0.06, 0.35, 0.06, 0.06]
)
OPEN_POSTURE.setflags(write=False)

#: Largest size difference (m) from a type's reference size that still changes the posture.
_SIZE_SPAN_M = 0.04


def _posture(
    thumb: tuple[float, float, float],
    index: tuple[float, float],
    middle: tuple[float, float],
    ring_little: tuple[float, float],
    spread: float,
) -> tuple[float, ...]:
    """Assemble a 14-sensor posture (GLOVE_SENSORS order) from per-finger values.

    ``thumb`` is (mp, ip, thumb-index abduction); fingers are (mp, pip); ``spread`` is the
    abduction between the four fingers.
    """
    rl_mp, rl_pip = ring_little
    return (
        thumb[0], thumb[1], thumb[2],
        index[0], index[1], spread,
        middle[0], middle[1], spread,
        rl_mp, rl_pip, spread,
        rl_mp, rl_pip,
    )  # fmt: skip


# --------------------------------------------------------------------------------------------
# Objects
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class GloveObject:
    """An everyday object of the synthetic grasp experiment.

    Parameters
    ----------
    name : str
        Identifier (lower case, underscores; no ``-`` so trajectory ids stay parseable).
    size_m : float
        Characteristic size in metres: diameter of the grasped handle, body or ball, or the
        width of a flat object.
    grasp_types : tuple of str
        Grasp types (from GRASP_TYPES) a subject is asked to use on this object.
    """

    name: str
    size_m: float
    grasp_types: tuple[str, ...]


#: The 18 objects of the synthetic experiment (after the dissertation's Fig. 42) and their
#: associated grasp types; every grasp type has at least three objects.
GLOVE_OBJECTS: tuple[GloveObject, ...] = (
    GloveObject("screwdriver", 0.030, ("small_wrap", "adducted_thumb")),
    GloveObject("dry_erase_marker", 0.018, ("small_wrap", "tripod", "two_finger_thumb")),
    GloveObject("pen", 0.010, ("tripod", "two_finger_thumb", "one_finger_thumb")),
    GloveObject("water_bottle", 0.070, ("large_wrap", "medium_wrap")),
    GloveObject("mug", 0.080, ("large_wrap", "three_finger_thumb")),
    GloveObject("tennis_ball", 0.065, ("power_sphere", "precision_sphere")),
    GloveObject("apple", 0.075, ("power_sphere", "precision_sphere", "four_finger_thumb")),
    GloveObject("key", 0.024, ("lateral_pinch", "two_finger_thumb", "one_finger_thumb")),
    GloveObject("credit_card", 0.054, ("lateral_pinch", "four_finger_thumb", "one_finger_thumb")),
    GloveObject("book", 0.035, ("four_finger_thumb", "three_finger_thumb")),
    GloveObject("cd", 0.120, ("lateral_pinch", "three_finger_thumb")),
    GloveObject("coin", 0.024, ("tripod", "two_finger_thumb", "one_finger_thumb")),
    GloveObject(
        "tape_roll", 0.100, ("precision_sphere", "four_finger_thumb", "three_finger_thumb")
    ),
    GloveObject("bowl", 0.150, ("four_finger_thumb", "three_finger_thumb")),
    GloveObject("hammer", 0.035, ("medium_wrap", "adducted_thumb")),
    GloveObject("toothbrush", 0.015, ("small_wrap", "adducted_thumb", "lateral_pinch")),
    GloveObject("soda_can", 0.066, ("large_wrap", "medium_wrap", "precision_sphere")),
    GloveObject("golf_ball", 0.043, ("power_sphere", "precision_sphere", "tripod")),
)

OBJECTS_BY_NAME: Mapping[str, GloveObject] = MappingProxyType({o.name: o for o in GLOVE_OBJECTS})

# --------------------------------------------------------------------------------------------
# Grasp-type motion models
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class GraspMotion:
    """Final posture and closing timing of one grasp type.

    Parameters
    ----------
    final : tuple of 14 float
        Final posture at ``size_ref_m`` (GLOVE_SENSORS order, 0..1).
    size_ref_m : float
        Object size (m) at which ``final`` holds.
    flex_per_m : float
        Change of flexion of the ``active`` flexion groups per metre of effective size above
        ``size_ref_m`` (1/m; negative: bigger object, less flexion / wider aperture).
    spread_per_m : float
        Change of the abduction sensors (finger spread and thumb-index abduction) per metre
        of effective size above ``size_ref_m`` (1/m).
    active : tuple of str
        Flexion groups (of "thumb", "index", "middle", "ring_little") that close on the object
        and therefore depend on its size.
    timing : mapping of str to (float, float)
        Per group of FINGER_GROUPS: (onset, duration) as fractions of the closing phase, with
        onset + duration <= 1.
    duration_factor : float
        Closing duration of this type relative to the config's ``closing_duration_s``.
    """

    final: tuple[float, ...]
    size_ref_m: float
    flex_per_m: float
    spread_per_m: float
    active: tuple[str, ...]
    timing: Mapping[str, tuple[float, float]]
    duration_factor: float = 1.0


def _timing(
    thumb: tuple[float, float],
    fingers: tuple[float, float],
    spread: tuple[float, float],
    ring_little: tuple[float, float] | None = None,
) -> Mapping[str, tuple[float, float]]:
    """Timing table for the five groups; index and middle share ``fingers``."""
    return MappingProxyType(
        {
            "thumb": thumb,
            "index": fingers,
            "middle": fingers,
            "ring_little": fingers if ring_little is None else ring_little,
            "spread": spread,
        }
    )


_ALL_FLEX = _FLEX_GROUPS
_THUMB_INDEX_MIDDLE = ("thumb", "index", "middle")

#: Motion model of each of the 12 grasp types.
GRASP_MOTIONS: Mapping[str, GraspMotion] = MappingProxyType(
    {
        "large_wrap": GraspMotion(
            final=_posture((0.40, 0.30, 0.55), (0.45, 0.45), (0.48, 0.48), (0.50, 0.52), 0.20),
            size_ref_m=0.075, flex_per_m=-3.0, spread_per_m=0.0, active=_ALL_FLEX,
            timing=_timing(thumb=(0.10, 0.80), fingers=(0.05, 0.80), spread=(0.0, 0.60)),
            duration_factor=0.95,
        ),
        "medium_wrap": GraspMotion(
            final=_posture((0.55, 0.45, 0.45), (0.62, 0.62), (0.65, 0.65), (0.68, 0.70), 0.15),
            size_ref_m=0.045, flex_per_m=-4.0, spread_per_m=0.0, active=_ALL_FLEX,
            timing=_timing(thumb=(0.15, 0.80), fingers=(0.05, 0.80), spread=(0.0, 0.60)),
            duration_factor=0.95,
        ),
        "small_wrap": GraspMotion(
            final=_posture((0.64, 0.52, 0.28), (0.78, 0.81), (0.80, 0.84), (0.82, 0.86), 0.12),
            size_ref_m=0.020, flex_per_m=-5.0, spread_per_m=0.0, active=_ALL_FLEX,
            timing=_timing(thumb=(0.05, 0.85), fingers=(0.05, 0.85), spread=(0.05, 0.85)),
            duration_factor=0.95,
        ),
        "adducted_thumb": GraspMotion(
            final=_posture((0.15, 0.10, 0.08), (0.70, 0.72), (0.74, 0.76), (0.76, 0.80), 0.10),
            size_ref_m=0.030, flex_per_m=-4.0, spread_per_m=0.0,
            active=("index", "middle", "ring_little"),
            timing=_timing(thumb=(0.0, 0.60), fingers=(0.10, 0.80), spread=(0.0, 0.60)),
        ),
        "power_sphere": GraspMotion(
            final=_posture((0.45, 0.35, 0.75), (0.50, 0.55), (0.52, 0.58), (0.55, 0.60), 0.70),
            size_ref_m=0.070, flex_per_m=-3.0, spread_per_m=3.0, active=_ALL_FLEX,
            timing=_timing(thumb=(0.10, 0.80), fingers=(0.10, 0.80), spread=(0.0, 0.50)),
        ),
        "precision_sphere": GraspMotion(
            final=_posture((0.35, 0.25, 0.70), (0.40, 0.30), (0.42, 0.32), (0.45, 0.35), 0.65),
            size_ref_m=0.070, flex_per_m=-2.5, spread_per_m=3.0, active=_ALL_FLEX,
            timing=_timing(thumb=(0.15, 0.75), fingers=(0.15, 0.75), spread=(0.0, 0.50)),
            duration_factor=1.1,
        ),
        "tripod": GraspMotion(
            final=_posture((0.40, 0.30, 0.60), (0.45, 0.35), (0.60, 0.55), (0.65, 0.70), 0.25),
            size_ref_m=0.020, flex_per_m=-3.0, spread_per_m=1.0, active=_THUMB_INDEX_MIDDLE,
            timing=_timing(
                thumb=(0.20, 0.75), fingers=(0.20, 0.75), spread=(0.10, 0.60),
                ring_little=(0.0, 0.50),
            ),
            duration_factor=1.1,
        ),
        "lateral_pinch": GraspMotion(
            final=_posture((0.62, 0.46, 0.20), (0.74, 0.80), (0.80, 0.85), (0.82, 0.86), 0.12),
            size_ref_m=0.020, flex_per_m=-1.0, spread_per_m=0.0, active=("thumb",),
            timing=_timing(thumb=(0.55, 0.45), fingers=(0.0, 0.55), spread=(0.0, 0.50)),
        ),
        "four_finger_thumb": GraspMotion(
            final=_posture((0.40, 0.30, 0.65), (0.45, 0.35), (0.47, 0.37), (0.50, 0.40), 0.30),
            size_ref_m=0.045, flex_per_m=-3.0, spread_per_m=1.0, active=_ALL_FLEX,
            timing=_timing(thumb=(0.15, 0.75), fingers=(0.15, 0.75), spread=(0.05, 0.60)),
            duration_factor=1.1,
        ),
        "three_finger_thumb": GraspMotion(
            final=_posture((0.40, 0.30, 0.62), (0.45, 0.35), (0.47, 0.37), (0.58, 0.52), 0.25),
            size_ref_m=0.045, flex_per_m=-3.0, spread_per_m=1.0, active=_THUMB_INDEX_MIDDLE,
            timing=_timing(
                thumb=(0.15, 0.75), fingers=(0.15, 0.75), spread=(0.05, 0.60),
                ring_little=(0.05, 0.70),
            ),
            duration_factor=1.1,
        ),
        "two_finger_thumb": GraspMotion(
            final=_posture((0.42, 0.32, 0.58), (0.45, 0.40), (0.47, 0.42), (0.62, 0.66), 0.18),
            size_ref_m=0.020, flex_per_m=-3.0, spread_per_m=1.0, active=_THUMB_INDEX_MIDDLE,
            timing=_timing(
                thumb=(0.15, 0.75), fingers=(0.15, 0.75), spread=(0.05, 0.60),
                ring_little=(0.05, 0.75),
            ),
            duration_factor=1.1,
        ),
        "one_finger_thumb": GraspMotion(
            final=_posture((0.45, 0.40, 0.55), (0.50, 0.45), (0.40, 0.35), (0.45, 0.40), 0.30),
            size_ref_m=0.015, flex_per_m=-3.0, spread_per_m=1.0, active=("thumb", "index"),
            timing=_timing(thumb=(0.10, 0.80), fingers=(0.10, 0.80), spread=(0.05, 0.60)),
            duration_factor=1.1,
        ),
    }
)  # fmt: skip


def _check_grasp_type(grasp_type: str) -> GraspMotion:
    try:
        return GRASP_MOTIONS[grasp_type]
    except KeyError:
        raise ValueError(
            f"grasp_type {grasp_type!r} is not a known grasp type; expected one of "
            f"{', '.join(GRASP_TYPES)}."
        ) from None


# --------------------------------------------------------------------------------------------
# Noise-free motion model
# --------------------------------------------------------------------------------------------


def minimum_jerk(u: np.ndarray | float) -> np.ndarray:
    """Minimum-jerk position profile ``10 u^3 - 15 u^4 + 6 u^5``.

    Parameters
    ----------
    u : array_like
        Normalised time; values outside [0, 1] are clipped.

    Returns
    -------
    numpy.ndarray
        Fraction of the motion completed, same shape as ``u``, in [0, 1].
    """
    u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
    return u**3 * (10.0 + u * (-15.0 + 6.0 * u))


def _size_gain_vectors(motion: GraspMotion) -> tuple[np.ndarray, np.ndarray]:
    """Per-sensor masks (14,) of the flexion sensors and abduction sensors that follow size."""
    flex = np.zeros(GLOVE_N_SENSORS)
    for group in motion.active:
        idx = [i for i in FINGER_GROUPS[group] if i != _THUMB_ABD]
        flex[idx] = 1.0
    spread = np.zeros(GLOVE_N_SENSORS)
    spread[list(FINGER_GROUPS["spread"]) + [_THUMB_ABD]] = 1.0
    return flex, spread


def final_posture(grasp_type: str, size_m: float, hand_scale: float = 1.0) -> np.ndarray:
    """Nominal final posture of a grasp type on an object of a given size.

    Parameters
    ----------
    grasp_type : str
        One of GRASP_TYPES.
    size_m : float
        Characteristic object size, m.
    hand_scale : float, optional
        Hand-size factor of the subject (1 = average hand); the posture follows the effective
        size ``size_m / hand_scale``.

    Returns
    -------
    numpy.ndarray
        Posture, shape (14,), GLOVE_SENSORS order, in [0.02, 0.98].
    """
    motion = _check_grasp_type(grasp_type)
    if not (size_m > 0 and hand_scale > 0):
        raise ValueError(
            f"final_posture needs size_m > 0 and hand_scale > 0; got size_m={size_m!r}, "
            f"hand_scale={hand_scale!r}."
        )
    delta = float(np.clip(size_m / hand_scale - motion.size_ref_m, -_SIZE_SPAN_M, _SIZE_SPAN_M))
    flex_mask, spread_mask = _size_gain_vectors(motion)
    posture = (
        np.asarray(motion.final)
        + motion.flex_per_m * delta * flex_mask
        + motion.spread_per_m * delta * spread_mask
    )
    return np.clip(posture, 0.02, 0.98)


def group_timing_vectors(timing: Mapping[str, tuple[float, float]]) -> tuple[np.ndarray, ...]:
    """Per-sensor onset and duration, each shape (14,), from a per-group timing table."""
    onset = np.empty(GLOVE_N_SENSORS)
    duration = np.empty(GLOVE_N_SENSORS)
    for group, idx in FINGER_GROUPS.items():
        onset[list(idx)], duration[list(idx)] = timing[group]
    return onset, duration


def interpolate_postures(
    start: np.ndarray,
    final: np.ndarray,
    phase: np.ndarray,
    onset: np.ndarray,
    duration: np.ndarray,
) -> np.ndarray:
    """Minimum-jerk interpolation, per sensor, from ``start`` (14,) to ``final`` (14,).

    ``phase`` has shape (n,); ``onset`` and ``duration`` are per sensor (14,). Returns (n, 14).
    """
    u = (phase[:, None] - onset[None, :]) / duration[None, :]
    return start + (final - start) * minimum_jerk(u)


def closing_motion(
    grasp_type: str,
    size_m: float,
    phase: Sequence[float] | np.ndarray,
    hand_scale: float = 1.0,
    start: np.ndarray | None = None,
) -> np.ndarray:
    """Nominal (noise-free, calibration-free) closing motion of a grasp type.

    Parameters
    ----------
    grasp_type : str
        One of GRASP_TYPES.
    size_m : float
        Characteristic object size, m.
    phase : array_like, shape (n,)
        Closing phase, 0 = open hand, 1 = grasp complete.
    hand_scale : float, optional
        Hand-size factor (see :func:`final_posture`).
    start : numpy.ndarray, shape (14,), optional
        Start posture; default OPEN_POSTURE.

    Returns
    -------
    numpy.ndarray
        Postures, shape (n, 14), GLOVE_SENSORS order.
    """
    motion = _check_grasp_type(grasp_type)
    start_posture = OPEN_POSTURE if start is None else np.asarray(start, dtype=float)
    onset, duration = group_timing_vectors(motion.timing)
    final = final_posture(grasp_type, size_m, hand_scale)
    return interpolate_postures(
        start_posture, final, np.asarray(phase, dtype=float), onset, duration
    )
