"""A SYNTHESISED force/torque sensor recording of screwdriving (not a real sensor recording).

Used to exercise :mod:`taskgrasp.tasks.ft_import` end to end when no real recording is at hand
(the shipped file ``data/synthesised_ft_recording/``). The model is quasi-static and
deliberately independent of the pybullet demonstrations, so comparing it with the simulated
``twc`` shows how two different models of the same task differ, nothing more.

Model, per trial (tool frame = the screwdriver's principal frame, COM origin, +x toward the
blade; the tool is held blade down, +x along world -z, tilted by a small angle):

- phases: hold above the screw (no contact), push and turn ``turns`` revolutions at a
  min-jerk spin profile, seat (torque spike), lift off (no contact);
- contact at the blade tip ``r = (L, 0, 0)``: axial reaction ``-N(t)`` along x (``N`` = the
  push, N), a lateral wobble ``0.05 N`` turning with the blade, and the thread's friction torque
  ``-Q(t)`` about x opposing the spin (``Q`` grows with depth, spikes when seated); torque about
  the COM ``r x f + (-Q, 0, 0)``;
- the sensor sits in the handle between the hand and the shaft and reads the hand's wrench on
  the tool, ``-(contact + weight)`` (inertial terms neglected), in its own frame
  ``T_tool_sensor``, in mN and N mm, plus white noise;
- the orientation ``R_world_tool`` per sample (as a motion tracker would give it) is written as
  a scalar-last quaternion.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

__all__ = [
    "FT_COLUMNS",
    "SENSOR_T_TOOL_SENSOR",
    "synthesise_screwdriver_ft",
    "to_sensor",
    "write_synthesised_recording",
]

#: CSV columns of the synthesised recording (sensor frame; mN and N mm; time in ms).
FT_COLUMNS = ("Fx_mN", "Fy_mN", "Fz_mN", "Tx_Nmm", "Ty_Nmm", "Tz_Nmm")

#: The synthesised sensor's pose in the tool frame: 30 mm behind the COM in the handle, its z
#: axis along the tool's -x (toward the hand), turned 30 degrees about that axis.
SENSOR_T_TOOL_SENSOR = np.eye(4)
SENSOR_T_TOOL_SENSOR[:3, :3] = (
    Rotation.from_euler("y", -90, degrees=True) * Rotation.from_euler("z", 30, degrees=True)
).as_matrix()
SENSOR_T_TOOL_SENSOR[:3, 3] = [-0.030, 0.0, 0.0]


def to_sensor(w_tool: np.ndarray, T_tool_sensor: np.ndarray) -> np.ndarray:
    """Inverse of :func:`taskgrasp.tasks.ft_import.sensor_to_tool`: tool-frame wrenches about
    the COM, (n, 6) N and N m -> sensor frame, torque about the sensor origin."""
    R, p = T_tool_sensor[:3, :3], T_tool_sensor[:3, 3]
    f, tau = w_tool[:, :3], w_tool[:, 3:]
    return np.hstack([f @ R, (tau - np.cross(p, f)) @ R])


def _mj(u):
    u = np.clip(u, 0.0, 1.0)
    return u**3 * (10 - 15 * u + 6 * u**2)


def synthesise_screwdriver_ft(
    rng: np.random.Generator,
    *,
    trials: int = 3,
    rate_hz: float = 250.0,
    mass_kg: float = 0.097,
    blade_m: float = 0.163,
    noise: bool = True,
) -> tuple[pd.DataFrame, dict]:
    """Synthesised screwdriving F/T samples and the wrenches they were made from.

    Parameters
    ----------
    rng : numpy.random.Generator
        Draws each trial's push (6-12 N), spin rate (5-8 rad/s), turns (6-8), tilt
        (+-0.05 rad) and the noise.
    trials : int
    rate_hz : float
        Sensor sampling rate, Hz.
    mass_kg, blade_m : float
        Tool mass (kg) and COM-to-blade distance along +x (m): the library screwdriver's.
    noise : bool
        Add sensor noise (sd 20 mN, 0.5 N mm); False gives exact samples (tests).

    Returns
    -------
    frame : pandas.DataFrame
        Columns ``trial, time_ms, Fx_mN..Tz_Nmm, qx, qy, qz, qw``.
    truth : dict
        ``contact`` and ``gravity`` (n, 6) tool-frame wrenches about the COM (N, N m),
        ``T_tool_sensor``, ``mass_kg``.
    """
    dt = 1.0 / rate_hz
    frames, contacts, gravities = [], [], []
    R_flip = np.column_stack([[0, 0, -1.0], [1.0, 0, 0], [0, -1.0, 0]])  # tool +x = world -z
    for trial in range(trials):
        push, rate = rng.uniform(6.0, 12.0), rng.uniform(5.0, 8.0)
        turns, tilt = rng.uniform(6.0, 8.0), rng.uniform(-0.05, 0.05)
        t_turn = 2 * np.pi * turns / rate  # min-jerk spin with mean rate ``rate``
        n_free, n_turn, n_seat = round(0.3 / dt), round(t_turn / dt), round(0.3 / dt)
        n = 2 * n_free + n_turn + n_seat
        k = np.arange(n)
        u = np.clip((k - n_free) / n_turn, 0, 1)
        theta = 2 * np.pi * turns * _mj(u)
        touching = (k >= n_free) & (k < n_free + n_turn + n_seat)
        ramp = np.clip((k - n_free) / (0.1 / dt), 0, 1)  # push builds up over 0.1 s
        N = push * ramp * touching
        seated = (k >= n_free + n_turn) & touching
        Q = (0.05 + 0.4 * u) * N / push * touching + 0.6 * seated * N / push
        wob = 0.05 * N
        phase = theta + rng.uniform(0, 2 * np.pi)
        f = np.column_stack([-N, wob * np.cos(phase), wob * np.sin(phase)])
        tau = np.column_stack([-Q, -blade_m * f[:, 2], blade_m * f[:, 1]])
        contact = np.hstack([f, tau])
        R = Rotation.from_euler("z", -theta[:, None]) * Rotation.from_euler("y", tilt)
        R = R * Rotation.from_matrix(R_flip)
        g_tool = R.inv().apply([0.0, 0.0, -9.81]) * mass_kg
        gravity = np.hstack([g_tool, np.zeros_like(g_tool)])
        reading = to_sensor(-(contact + gravity), SENSOR_T_TOOL_SENSOR)
        reading = reading * 1e3  # N -> mN, N m -> N mm
        if noise:
            reading = reading + rng.normal(0, [20.0] * 3 + [0.5] * 3, reading.shape)
        q = R.as_quat()
        frame = pd.DataFrame(reading, columns=FT_COLUMNS)
        frame.insert(0, "time_ms", k * dt * 1e3)
        frame.insert(0, "trial", trial)
        frame[["qx", "qy", "qz", "qw"]] = q
        frames.append(frame)
        contacts.append(contact)
        gravities.append(gravity)
    truth = {
        "contact": np.concatenate(contacts),
        "gravity": np.concatenate(gravities),
        "T_tool_sensor": SENSOR_T_TOOL_SENSOR.copy(),
        "mass_kg": mass_kg,
    }
    return pd.concat(frames, ignore_index=True), truth


#: First lines of the shipped file: what it is, stated where nobody can miss it.
BANNER = (
    "# SYNTHESISED SENSOR RECORDING - NOT A REAL FORCE/TORQUE SENSOR RECORDING.\n"
    "# Made by taskgrasp.tasks.ft_synth (quasi-static screwdriving model, seed {seed}); see\n"
    "# README.md beside this file. Sensor frame readings in mN and N mm; time in ms;\n"
    "# qx,qy,qz,qw = R_world_tool (scalar-last) as a motion tracker would give it.\n"
)


def write_synthesised_recording(
    path, *, seed: int = 0, trials: int = 3, rate_hz: float = 100.0
) -> pd.DataFrame:
    """Write the synthesised screwdriving recording to ``path`` (CSV, banner comment lines
    first) and return its rows. Deterministic for ``seed``."""
    frame, _ = synthesise_screwdriver_ft(np.random.default_rng(seed), trials=trials,
                                         rate_hz=rate_hz)  # fmt: skip
    with open(path, "w", encoding="utf-8", newline="") as fh:
        fh.write(BANNER.format(seed=seed))
        # 0.1 mN and 0.01 N mm: far below the 20 mN / 0.5 N mm noise
        digits = {"time_ms": 3, **dict.fromkeys(FT_COLUMNS[:3], 1)}
        digits |= {**dict.fromkeys(FT_COLUMNS[3:], 2), **dict.fromkeys(("qx", "qy", "qz", "qw"), 7)}
        frame.round(digits).to_csv(fh, index=False)
    return frame


if __name__ == "__main__":  # python -m taskgrasp.tasks.ft_synth OUT.csv [SEED]
    import sys

    out = sys.argv[1] if len(sys.argv) > 1 else "synthesised_screwdriver_ft.csv"
    rows = write_synthesised_recording(out, seed=int(sys.argv[2]) if len(sys.argv) > 2 else 0)
    print(f"wrote {len(rows)} SYNTHESISED samples to {out}")
