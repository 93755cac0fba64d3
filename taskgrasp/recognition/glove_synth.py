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
The noise-free motion (objects, final postures, closing timing) is in
:mod:`taskgrasp.recognition.glove_motion`; the table is written by
:mod:`taskgrasp.recognition.glove_table`. This module holds the generator's settings
(:class:`GloveSynthConfig`) and draws subjects and trials around the motion model:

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
from dataclasses import dataclass

import numpy as np
import pyarrow as pa

from taskgrasp.data.schemas import GLOVE_N_SENSORS

from .glove_motion import (
    FINGER_GROUPS,
    GLOVE_OBJECTS,
    GRASP_MOTIONS,
    GROUP_NAMES,
    OBJECTS_BY_NAME,
    OPEN_POSTURE,
    GloveObject,
    GraspMotion,
    closing_motion,
    final_posture,
    group_timing_vectors,
    interpolate_postures,
    minimum_jerk,
)
from .glove_table import GloveTrajectory, trajectories_to_table

#: The motion model and table names are re-exported: ``glove_synth`` was their home before
#: the split, and callers import them from here.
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
        unknown = [n for n in names if n not in OBJECTS_BY_NAME]
        _require(
            not unknown,
            f"GloveSynthConfig.objects names unknown objects {unknown}; expected names from "
            f"GLOVE_OBJECTS: {', '.join(OBJECTS_BY_NAME)}.",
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
# Subjects, trials and the generator
# --------------------------------------------------------------------------------------------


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
    for group in GROUP_NAMES:
        onset, duration = motion.timing[group]
        onset = float(np.clip(onset + rng.normal(0.0, jitter), 0.0, 0.7))
        duration = float(np.clip(duration * _lognormal(rng, 2.0 * jitter), 0.2, 1.0 - onset))
        timing[group] = (onset, duration)
    return group_timing_vectors(timing)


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
    posture = interpolate_postures(start, final, phase, onset, duration)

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
