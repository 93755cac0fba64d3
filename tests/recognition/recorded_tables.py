"""Recorded-like glove tables built by the tests (not real data), schema glove_recordings.

23 channels (bend, palm arch, thumb cross-over, pressure, abduction), 2 IMUs, 2 sessions,
6 object classes. Constructed channels with a known screening verdict:

``press_4``  constant at 0.5 everywhere;
``abd_3``    stuck: 0.3 + uniform noise of 0.004 (1-99 % range < 0.01);
``press_3``  two-level: 0.2, then 0.8 from a random frame on;
``palm_arch`` pinned at exactly 1.0 in every recording of session ``s1``; in ``s2`` a loose
             contact: a random level in 0..1 per recording with a small drift (no class
             information), as the recorded set in issue 16 had.
The other channels move from an open hand to a class-specific final pose (smoothstep) with
noise and a small per-session offset.
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa

from taskgrasp.data.glove_layout import GloveLayout, glove_recordings_schema

BEND = tuple(f"bend_{i}" for i in range(12))
PRESSURE = tuple(f"press_{i}" for i in range(5))
ABDUCTION = tuple(f"abd_{i}" for i in range(4))
SENSORS = (*BEND, "palm_arch", "thumb_cross", *PRESSURE, *ABDUCTION)
LAYOUT = GloveLayout(
    sensors=SENSORS,
    groups={"bend": BEND, "pressure": PRESSURE, "abduction": ABDUCTION},
    imu=("hand", "forearm"),
    label_kind="object",
)
OBJECTS = ("mug", "pen", "ball", "bottle", "key", "plate")
CONSTANT, STUCK, TWO_LEVEL, PINNED = "press_4", "abd_3", "press_3", "palm_arch"


def recorded_like_table(
    rng: np.random.Generator,
    n_per_class: int = 6,
    frames: int = 30,
    sessions: tuple[str, ...] = ("s1", "s2"),
    objects: tuple[str, ...] = OBJECTS,
    pinned_session: str = "s1",
    separation: float = 1.0,
    noise: float = 0.02,
) -> pa.Table:
    """A glove_recordings table: ``n_per_class`` recordings per object and session.

    ``separation`` scales the spread of the classes' final poses around 0.5 (1: 0.15..0.85);
    ``noise`` is the frame noise (standard deviation, sensor units).
    """
    d = len(SENSORS)
    poses = 0.5 + separation * rng.uniform(-0.35, 0.35, (len(objects), d))
    open_hand = rng.uniform(0.0, 0.15, d)
    ramp = np.linspace(0, 1, frames)
    ramp = ramp * ramp * (3 - 2 * ramp)
    cols = {k: [] for k in ("trajectory_id", "subject", "session", "object", "grasp_type",
                            "trial", "frame", "time_s")}  # fmt: skip
    sensors, imu = [], []
    for session in sessions:
        offset = rng.normal(0, 0.02, d)
        for c, obj in enumerate(objects):
            for trial in range(n_per_class):
                x = open_hand + ramp[:, None] * (poses[c] - open_hand) + offset
                x = x + rng.normal(0, noise, (frames, d))
                x[:, SENSORS.index(CONSTANT)] = 0.5
                x[:, SENSORS.index(STUCK)] = 0.3 + rng.uniform(0, 0.004, frames)
                switch = rng.integers(1, frames)
                x[:, SENSORS.index(TWO_LEVEL)] = np.where(np.arange(frames) >= switch, 0.8, 0.2)
                if session == pinned_session:
                    x[:, SENSORS.index(PINNED)] = 1.0
                else:
                    level = rng.uniform(0.0, 1.0)
                    x[:, SENSORS.index(PINNED)] = level + rng.normal(0, 0.01, frames).cumsum()
                sensors.append(np.clip(x, 0.0, 1.0))
                q = rng.normal(size=(frames, 8))
                imu.append(q / np.linalg.norm(q.reshape(frames, 2, 4), axis=2).repeat(4, 1))
                tid = f"{session}-{obj}-{trial:02d}"
                for key, value in (("trajectory_id", tid), ("subject", "u1"),
                                   ("session", session), ("object", obj), ("grasp_type", ""),
                                   ("trial", trial + 1)):  # fmt: skip
                    cols[key] += [value] * frames
                cols["frame"] += list(range(frames))
                cols["time_s"] += list(np.arange(frames) / 50.0)
    schema = glove_recordings_schema(LAYOUT)
    flat = np.concatenate(sensors).astype(np.float32)
    arrays = {k: pa.array(v, type=schema.field(k).type) for k, v in cols.items()}
    arrays["sensors"] = pa.FixedSizeListArray.from_arrays(pa.array(flat.ravel()), d)
    arrays["imu"] = pa.FixedSizeListArray.from_arrays(
        pa.array(np.concatenate(imu).astype(np.float32).ravel()), 8
    )
    return pa.Table.from_arrays([arrays[n] for n in schema.names], schema=schema)
