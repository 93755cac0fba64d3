"""Synthetic data-glove grasp trajectories (a hand-motion model, not recorded data).

This module generates SYNTHETIC recordings shaped like the dissertation's grasp-type experiment
(section 6.4.1): a right-handed 14-sensor 5DT Data Glove 14 Ultra sampled at 100 Hz while a
subject closes the hand from fully open onto an everyday object with an instructed grasp type.
It is not the dissertation's recording (which is not available); it is a plausible, documented
hand-motion model meant for developing and testing the recognition pipeline (LPP, Hausdorff kNN,
final-pose LDA baseline and the known-object / left-out-object / left-out-user protocols).

Sensor values follow :data:`taskgrasp.data.schemas.GLOVE_SENSORS`: flexure sensors are
0 (extended) .. 1 (fully flexed). For the four abduction sensors this model reads the value as
the *spread* between adjacent fingers (0 together .. 1 fully spread), so power-sphere grasps
have large abduction values and adducted-thumb grasps small ones.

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
Subjects
    Each subject has a hand-size factor ``hand_scale`` (normal, mean 1, std ``hand_size_std``,
    clipped to [0.8, 1.2]) that scales the effective object size, a personal open posture
    (open posture + normal(0, 0.03) per sensor), per-sensor calibration gain (log-normal,
    std ``calibration_gain_std``, clipped to [0.6, 1.6]) and offset (normal, std
    ``calibration_offset_std``), giving the large inter-user variation the dissertation reports,
    and a personal speed (log-normal, std ``speed_std``, clipped to [0.7, 1.4]).
Trials
    Each trial draws a closing duration ``closing_duration_s * type_factor / (subject speed *
    trial speed)`` (trial speed log-normal, std ``trial_speed_std``), a still-open lead-in of
    0.10-0.25 s and a final hold of 0.15-0.30 s, onset jitter (normal, std ``timing_jitter``) and
    duration jitter (log-normal, std ``2 * timing_jitter``) per group, a monotone speed profile
    ``w(s) = s + a s (1 - s)`` with ``a`` uniform in [-0.3, 0.3], final-posture variability
    (normal, std ``posture_std`` per sensor) and start-posture variability (std 0.015).
Measurement
    ``reading = gain * posture + offset + noise`` with white noise (std ``noise_std``), clipped to
    [0, 1] and quantised to ``quantisation_bits`` bits: ``round(x * (2^b - 1)) / (2^b - 1)``
    (12 bits on the 5DT glove). Frames are sampled at ``rate_hz``; ``time_s`` is
    ``frame / rate_hz``.

Determinism: the table is a function of the config and the state of the ``numpy.random.Generator``
passed in; the same config and seed give an identical table.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import pyarrow as pa

from taskgrasp.data.schemas import GLOVE_N_SENSORS, GLOVE_SENSORS, GLOVE_TRAJECTORIES, GRASP_TYPES

__all__ = [
    "FINGER_GROUPS",
    "GLOVE_OBJECTS",
    "GRASP_MOTIONS",
    "OPEN_POSTURE",
    "GloveObject",
    "GloveSynthConfig",
    "GloveTrajectory",
    "GraspMotion",
    "closing_motion",
    "final_posture",
    "generate_glove_trajectories",
    "minimum_jerk",
    "trajectories_to_table",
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
_GROUP_NAMES: tuple[str, ...] = tuple(FINGER_GROUPS)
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

_OBJECTS_BY_NAME: Mapping[str, GloveObject] = MappingProxyType({o.name: o for o in GLOVE_OBJECTS})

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


def _group_timing_vectors(timing: Mapping[str, tuple[float, float]]) -> tuple[np.ndarray, ...]:
    """Per-sensor onset and duration, each shape (14,), from a per-group timing table."""
    onset = np.empty(GLOVE_N_SENSORS)
    duration = np.empty(GLOVE_N_SENSORS)
    for group, idx in FINGER_GROUPS.items():
        onset[list(idx)], duration[list(idx)] = timing[group]
    return onset, duration


def _interpolate_postures(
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
    onset, duration = _group_timing_vectors(motion.timing)
    final = final_posture(grasp_type, size_m, hand_scale)
    return _interpolate_postures(
        start_posture, final, np.asarray(phase, dtype=float), onset, duration
    )


# --------------------------------------------------------------------------------------------
# Configuration
# --------------------------------------------------------------------------------------------


def _require(ok: bool, message: str) -> None:
    if not ok:
        raise ValueError(message)


def _is_int(value: object) -> bool:
    return isinstance(value, int | np.integer) and not isinstance(value, bool)


def _is_nonneg_finite(value: object) -> bool:
    return isinstance(value, int | float) and math.isfinite(value) and value >= 0


@dataclass(frozen=True)
class GloveSynthConfig:
    """Settings of :func:`generate_glove_trajectories`.

    Parameters
    ----------
    n_subjects : int
        Number of subjects, 1..99 (ids "s01", "s02", ...).
    n_trials : int
        Trials per (subject, object, grasp type), 1..99.
    rate_hz : float
        Sampling rate, Hz.
    noise_std : float
        Standard deviation of the white sensor noise (sensor units, 0..1 scale).
    quantisation_bits : int or None
        ADC resolution; readings are rounded to ``2**bits - 1`` steps. None: no quantisation.
    objects : tuple of str or None
        Names of GLOVE_OBJECTS to use (None: all 18).
    closing_duration_s : float
        Nominal duration of the closing motion, s (before subject/trial speed).
    hand_size_std : float
        Standard deviation of the subjects' hand-size factor (mean 1).
    calibration_gain_std : float
        Standard deviation of log(gain) of each subject's per-sensor calibration.
    calibration_offset_std : float
        Standard deviation of each subject's per-sensor calibration offset (sensor units).
    speed_std : float
        Standard deviation of log(speed) of the subjects' personal speed.
    trial_speed_std : float
        Standard deviation of log(speed) between trials of one subject.
    timing_jitter : float
        Standard deviation of each group's onset per trial (fraction of the closing phase).
    posture_std : float
        Trial-to-trial standard deviation of the final posture per sensor (sensor units).
    """

    n_subjects: int = 4
    n_trials: int = 5
    rate_hz: float = 100.0
    noise_std: float = 0.004
    quantisation_bits: int | None = 12
    objects: tuple[str, ...] | None = None
    closing_duration_s: float = 1.0
    hand_size_std: float = 0.07
    calibration_gain_std: float = 0.15
    calibration_offset_std: float = 0.04
    speed_std: float = 0.15
    trial_speed_std: float = 0.08
    timing_jitter: float = 0.03
    posture_std: float = 0.025

    def __post_init__(self) -> None:
        for name in ("n_subjects", "n_trials"):
            value = getattr(self, name)
            _require(
                _is_int(value) and 1 <= value <= 99,
                f"GloveSynthConfig.{name} must be an integer in 1..99 (ids are two-digit); "
                f"got {value!r}. Pass e.g. {name}=4.",
            )
        _require(
            isinstance(self.rate_hz, int | float)
            and math.isfinite(self.rate_hz)
            and self.rate_hz > 0,
            f"GloveSynthConfig.rate_hz must be a positive finite number of Hz; got "
            f"{self.rate_hz!r}. The 5DT recording used rate_hz=100.0.",
        )
        _require(
            isinstance(self.closing_duration_s, int | float)
            and math.isfinite(self.closing_duration_s)
            and self.closing_duration_s > 0,
            f"GloveSynthConfig.closing_duration_s must be a positive number of seconds; got "
            f"{self.closing_duration_s!r}. Use e.g. 1.0.",
        )
        for name in (
            "noise_std",
            "hand_size_std",
            "calibration_gain_std",
            "calibration_offset_std",
            "speed_std",
            "trial_speed_std",
            "timing_jitter",
            "posture_std",
        ):
            value = getattr(self, name)
            _require(
                _is_nonneg_finite(value),
                f"GloveSynthConfig.{name} must be a finite number >= 0; got {value!r}. "
                f"Use 0 to switch this variation off.",
            )
        bits = self.quantisation_bits
        _require(
            bits is None or (_is_int(bits) and 1 <= bits <= 16),
            f"GloveSynthConfig.quantisation_bits must be an integer in 1..16 or None; got "
            f"{bits!r}. The 5DT glove has 12-bit sensors (quantisation_bits=12).",
        )
        if self.objects is not None:
            self._validate_objects()

    def _validate_objects(self) -> None:
        objects = self.objects
        _require(
            not isinstance(objects, str),
            f"GloveSynthConfig.objects must be a sequence of object names, not the string "
            f"{objects!r}; write objects=({objects!r},).",
        )
        names = tuple(objects)
        object.__setattr__(self, "objects", names)  # accept lists, store a hashable tuple
        _require(
            len(names) > 0,
            "GloveSynthConfig.objects is empty; pass None for all objects or at least one name.",
        )
        unknown = [n for n in names if n not in _OBJECTS_BY_NAME]
        _require(
            not unknown,
            f"GloveSynthConfig.objects names unknown objects {unknown}; expected names from "
            f"GLOVE_OBJECTS: {', '.join(_OBJECTS_BY_NAME)}.",
        )
        duplicates = sorted({n for n in names if names.count(n) > 1})
        _require(
            not duplicates,
            f"GloveSynthConfig.objects lists {duplicates} more than once; list each object once.",
        )

    def selected_objects(self) -> tuple[GloveObject, ...]:
        """The GLOVE_OBJECTS this config uses, in GLOVE_OBJECTS order."""
        if self.objects is None:
            return GLOVE_OBJECTS
        return tuple(o for o in GLOVE_OBJECTS if o.name in self.objects)


# --------------------------------------------------------------------------------------------
# Trajectories and the Arrow table
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class GloveTrajectory:
    """One glove recording: the rows of GLOVE_TRAJECTORIES sharing a ``trajectory_id``.

    Parameters
    ----------
    trajectory_id, subject, object, grasp_type : str
        Identity and labels.
    trial : int
        Trial number.
    time_s : numpy.ndarray, shape (n,)
        Seconds since the first frame, increasing.
    sensors : numpy.ndarray, shape (n, 14)
        Readings in GLOVE_SENSORS order, 0..1.
    """

    trajectory_id: str
    subject: str
    object: str
    grasp_type: str
    trial: int
    time_s: np.ndarray
    sensors: np.ndarray


def trajectories_to_table(trajectories: Iterable[GloveTrajectory]) -> pa.Table:
    """Stack trajectories into a table with exactly the GLOVE_TRAJECTORIES schema.

    Rows are sorted by ``trajectory_id``, then ``frame`` (0, 1, ... within a trajectory).

    Parameters
    ----------
    trajectories : iterable of GloveTrajectory
        Trajectories with unique ids.

    Returns
    -------
    pyarrow.Table
        One row per frame.
    """
    trajs = sorted(trajectories, key=lambda tr: tr.trajectory_id)
    ids = [tr.trajectory_id for tr in trajs]
    if len(set(ids)) != len(ids):
        dup = sorted({i for i in ids if ids.count(i) > 1})
        raise ValueError(f"trajectory ids must be unique; {dup} occur more than once.")
    counts = np.array([len(tr.time_s) for tr in trajs], dtype=np.int64)

    def repeat(values: list) -> np.ndarray:
        return np.repeat(np.array(values, dtype=object), counts)

    n_rows = int(counts.sum())
    frames = (
        np.concatenate([np.arange(c, dtype=np.int32) for c in counts])
        if trajs
        else np.zeros(0, np.int32)
    )
    time_s = (
        np.concatenate([np.asarray(tr.time_s, np.float64) for tr in trajs])
        if trajs
        else np.zeros(0)
    )
    sensors = (
        np.concatenate([np.asarray(tr.sensors, np.float32) for tr in trajs])
        if trajs
        else np.zeros((0, GLOVE_N_SENSORS), np.float32)
    )
    if sensors.shape != (n_rows, GLOVE_N_SENSORS):
        raise ValueError(
            f"sensor arrays must have shape (n_frames, {GLOVE_N_SENSORS}); stacked shape "
            f"{sensors.shape} for {n_rows} frames."
        )
    arrays = [
        pa.array(repeat(ids), pa.string()),
        pa.array(repeat([tr.subject for tr in trajs]), pa.string()),
        pa.array(repeat([tr.object for tr in trajs]), pa.string()),
        pa.array(repeat([tr.grasp_type for tr in trajs]), pa.string()),
        pa.array(np.repeat(np.array([tr.trial for tr in trajs], np.int16), counts), pa.int16()),
        pa.array(frames, pa.int32()),
        pa.array(time_s, pa.float64()),
        pa.FixedSizeListArray.from_arrays(
            pa.array(sensors.reshape(-1), pa.float32()), GLOVE_N_SENSORS
        ),
    ]
    return pa.Table.from_arrays(arrays, schema=GLOVE_TRAJECTORIES)


@dataclass(frozen=True, eq=False)
class _Subject:
    """Per-subject parameters drawn once."""

    subject_id: str
    hand_scale: float
    open_posture: np.ndarray  # (14,)
    gain: np.ndarray  # (14,)
    offset: np.ndarray  # (14,)
    speed: float


def _lognormal(rng: np.random.Generator, std: float, size: int | None = None) -> np.ndarray:
    return np.exp(rng.normal(0.0, std, size))


def _draw_subject(index: int, config: GloveSynthConfig, rng: np.random.Generator) -> _Subject:
    hand_scale = float(np.clip(rng.normal(1.0, config.hand_size_std), 0.8, 1.2))
    open_posture = np.clip(OPEN_POSTURE + rng.normal(0.0, 0.03, GLOVE_N_SENSORS), 0.0, 1.0)
    gain = np.clip(_lognormal(rng, config.calibration_gain_std, GLOVE_N_SENSORS), 0.6, 1.6)
    offset = rng.normal(0.0, config.calibration_offset_std, GLOVE_N_SENSORS)
    speed = float(np.clip(_lognormal(rng, config.speed_std), 0.7, 1.4))
    return _Subject(f"s{index + 1:02d}", hand_scale, open_posture, gain, offset, speed)


def _jittered_timing(
    motion: GraspMotion, jitter: float, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Per-sensor onset and duration (14,) with per-group trial jitter."""
    timing = {}
    for group in _GROUP_NAMES:
        onset, duration = motion.timing[group]
        onset = float(np.clip(onset + rng.normal(0.0, jitter), 0.0, 0.7))
        duration = float(np.clip(duration * _lognormal(rng, 2.0 * jitter), 0.2, 1.0 - onset))
        timing[group] = (onset, duration)
    return _group_timing_vectors(timing)


def _quantise(x: np.ndarray, bits: int | None) -> np.ndarray:
    if bits is None:
        return x
    levels = float(2**bits - 1)
    return np.round(x * levels) / levels


def _synth_trial(
    subject: _Subject,
    obj: GloveObject,
    grasp_type: str,
    trial: int,
    config: GloveSynthConfig,
    rng: np.random.Generator,
) -> GloveTrajectory:
    """Draw one trial: timing, postures, calibration, noise, quantisation."""
    motion = GRASP_MOTIONS[grasp_type]
    trial_speed = float(np.clip(_lognormal(rng, config.trial_speed_std), 0.75, 1.33))
    closing_s = config.closing_duration_s * motion.duration_factor / (subject.speed * trial_speed)
    lead_s = rng.uniform(0.10, 0.25)
    hold_s = rng.uniform(0.15, 0.30)
    warp = rng.uniform(-0.3, 0.3)
    onset, duration = _jittered_timing(motion, config.timing_jitter, rng)
    start = np.clip(subject.open_posture + rng.normal(0.0, 0.015, GLOVE_N_SENSORS), 0.0, 1.0)
    final = final_posture(grasp_type, obj.size_m, subject.hand_scale)
    final = np.clip(final + rng.normal(0.0, config.posture_std, GLOVE_N_SENSORS), 0.0, 1.0)

    n_frames = max(2, int(round((lead_s + closing_s + hold_s) * config.rate_hz)) + 1)
    time_s = np.arange(n_frames) / config.rate_hz
    s = np.clip((time_s - lead_s) / closing_s, 0.0, 1.0)
    phase = s + warp * s * (1.0 - s)  # monotone for |warp| < 1
    posture = _interpolate_postures(start, final, phase, onset, duration)

    reading = subject.gain * posture + subject.offset
    reading = reading + rng.normal(0.0, config.noise_std, reading.shape)
    reading = _quantise(np.clip(reading, 0.0, 1.0), config.quantisation_bits)
    return GloveTrajectory(
        trajectory_id=f"{subject.subject_id}-{obj.name}-{grasp_type}-t{trial:02d}",
        subject=subject.subject_id,
        object=obj.name,
        grasp_type=grasp_type,
        trial=trial,
        time_s=time_s,
        sensors=reading.astype(np.float32),
    )


def generate_glove_trajectories(config: GloveSynthConfig, rng: np.random.Generator) -> pa.Table:
    """Generate synthetic grasp trajectories (see the module docstring for the model).

    Every subject grasps every selected object with each of its grasp types ``n_trials``
    times. Subject parameters are drawn first (subject order), then the trials in the order
    subject, object (GLOVE_OBJECTS order), grasp type, trial.

    Parameters
    ----------
    config : GloveSynthConfig
        Experiment size and model parameters.
    rng : numpy.random.Generator
        Source of every random draw; the same seed and config give an identical table.

    Returns
    -------
    pyarrow.Table
        Schema exactly GLOVE_TRAJECTORIES, one row per frame, sorted by ``trajectory_id``
        (e.g. "s01-screwdriver-small_wrap-t03") then ``frame``; ``time_s`` in s.
    """
    if not isinstance(config, GloveSynthConfig):
        raise TypeError(
            f"generate_glove_trajectories expects a GloveSynthConfig; got "
            f"{type(config).__name__}. Build one with GloveSynthConfig(...)."
        )
    if not isinstance(rng, np.random.Generator):
        raise TypeError(
            f"generate_glove_trajectories expects a numpy.random.Generator; got "
            f"{type(rng).__name__}. Pass numpy.random.default_rng(seed)."
        )
    subjects = [_draw_subject(i, config, rng) for i in range(config.n_subjects)]
    trajectories = [
        _synth_trial(subject, obj, grasp_type, trial, config, rng)
        for subject in subjects
        for obj in config.selected_objects()
        for grasp_type in obj.grasp_types
        for trial in range(1, config.n_trials + 1)
    ]
    return trajectories_to_table(trajectories)
