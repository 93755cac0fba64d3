r"""A recorded-like glove fixture: SYNTHETIC header-less files shaped like a real recording set.

This is generated data, written by the project to exercise the importer and the recognition
pipelines the way a real data-glove recording set does; it is never a recording and must be
imported with ``--source synthetic``. :func:`write_recorded_like` writes::

    FOLDER/FIXTURE.md                          what this is (SYNTHETIC), seed and parameters
    FOLDER/<object>/<YYYYMMDD>_<HHMMSS>.txt    one grasp per file, no header

Every line has 33 fields: a packet counter, a time stamp in seconds (starting at 0 in every
file: the clock resets between runs), the 23 sensors of :data:`SENSORS` as raw integers
0..1000, then two IMU quaternions (``hand`` and ``forearm``, w, x, y, z; unit, w > 0). Values
are separated by ``","`` in even-numbered files and ``", "`` in odd-numbered ones. Two sessions
a week apart (the date in the file name). Built-in obstacles:

- ``p_little`` (:data:`PINNED`) reads exactly 1000 in every frame of the first session (a
  saturated sensor) and varies in the second: a session-confounded channel;
- ``wrist_abd`` (:data:`STUCK`) is stuck at 500 +- 1;
- ``thumb_cross`` (:data:`SWITCH`) is a two-level switch (0 or 1000);
- about a third of the files have a gap (4-9 packets lost: the counter jumps, the time too).

The class signal: each object has a final hand posture (a shared base plus an object offset of
``separation``); each grasp closes from an open posture to its object's posture plus a
per-grasp deviation (``posture_std``) and a per-session offset (``session_std``), with sensor
noise (``noise_std``), all in 0..1 units before the raw 0..1000 rounding. With the defaults raw
Hausdorff 5-NN separates the classes well but not perfectly once the three broken channels
are left out (see the tests).

From the shell (writes the files and prints the import command)::

    python -m taskgrasp.recognition.recorded_fixture FOLDER [--seed 0] [--per-class-session 14]
"""

from __future__ import annotations

import argparse
import json
import shlex
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

__all__ = [
    "OBJECTS",
    "PINNED",
    "SENSORS",
    "SENSOR_GROUPS",
    "STUCK",
    "SWITCH",
    "FixtureConfig",
    "RecordedLike",
    "write_recorded_like",
]

#: The six object classes.
OBJECTS = ("ball", "bottle", "card", "mug", "pen", "scissors")

#: Sensor groups of the fixture's glove (23 sensors).
SENSOR_GROUPS: dict[str, tuple[str, ...]] = {
    "bend": tuple(
        f"{f}_{j}" for f in ("thumb", "index", "middle", "ring", "little") for j in ("mp", "pip")
    ),  # fmt: skip
    "palm": ("palm_arch", "thumb_cross"),
    "pressure": ("p_thumb", "p_index", "p_middle", "p_ring", "p_little"),
    "abduction": ("thumb_index_abd", "index_middle_abd", "middle_ring_abd", "ring_little_abd"),
    "wrist": ("wrist_flex", "wrist_abd"),
}
#: Sensor names, in field order.
SENSORS: tuple[str, ...] = tuple(s for group in SENSOR_GROUPS.values() for s in group)
#: Pinned at full scale in every file of the first session.
PINNED = "p_little"
#: Stuck channel (500 +- 1).
STUCK = "wrist_abd"
#: Two-level switch-like channel (0 or 1000).
SWITCH = "thumb_cross"
#: Objects whose grasps usually close the thumb-crossing switch.
THUMB_CROSSING = ("card", "pen", "scissors")
#: IMU names; each writes w, x, y, z.
IMUS = ("hand", "forearm")
SESSION_DATES = ("20240312", "20240319")
RAW_MAX = 1000


@dataclass(frozen=True)
class FixtureConfig:
    """Size and signal of the fixture (0..1 units unless stated).

    Parameters
    ----------
    n_per_class_session : int
        Grasps per object and session (14 gives 168 files, as in the real set).
    separation : float
        Std of each object's offset from the shared final posture.
    posture_std : float
        Std of a grasp's final posture about its object's.
    session_std : float
        Std of the per-session, per-channel offset.
    noise_std : float
        Sensor noise std per frame.
    rate_hz : float
        Nominal packet rate, Hz (time steps jitter by +- 20 %).
    gap_fraction : float
        Share of files with one gap of 4-9 lost packets.
    """

    n_per_class_session: int = 14
    separation: float = 0.06
    posture_std: float = 0.05
    session_std: float = 0.04
    noise_std: float = 0.01
    rate_hz: float = 100.0
    gap_fraction: float = 0.33


@dataclass(frozen=True)
class RecordedLike:
    """What :func:`write_recorded_like` wrote.

    Attributes
    ----------
    folder : pathlib.Path
        The fixture folder.
    files : tuple of pathlib.Path
        The recordings, sorted by relative path.
    lines : dict of pathlib.Path to int
        Data lines (frames) per file.
    sessions : dict of pathlib.Path to str
        Session (recording date) per file.
    labels : dict of pathlib.Path to str
        Object per file.
    gaps : dict of pathlib.Path to int
        Lost packets per file (0 for files without a gap).
    columns : tuple of str
        Names of the 33 fields, for ``--columns``.
    imu_columns : tuple of str
        The IMU fields, for ``--imu-columns``.
    """

    folder: Path
    files: tuple[Path, ...]
    lines: dict[Path, int]
    sessions: dict[Path, str]
    labels: dict[Path, str]
    gaps: dict[Path, int]
    columns: tuple[str, ...]
    imu_columns: tuple[str, ...]

    def import_argv(self, name: str, version: str = "1.0.0") -> list[str]:
        """The ``taskgrasp datasets import-glove`` arguments that import this fixture."""
        groups = ";".join(f"{g}={','.join(m)}" for g, m in SENSOR_GROUPS.items())
        return [
            "datasets", "import-glove", str(self.folder), "--name", name, "--version", version,
            "--no-header", "--columns", ",".join(self.columns),
            "--imu-columns", ",".join(self.imu_columns), "--sensor-groups", groups,
            "--label-kind", "object", "--raw-range", "0", str(RAW_MAX),
            "--session-from", r"filename:(?P<session>\d{8})_", "--max-gap-s", "0.2",
            "--source", "synthetic", "--licence", "CC0-1.0 (generated by taskgrasp)",
        ]  # fmt: skip


def _smoothstep(s: np.ndarray) -> np.ndarray:
    s = np.clip(s, 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


def _times(n: int, config: FixtureConfig, rng: np.random.Generator) -> np.ndarray:
    """Jittered packet times from 0 s, shape (n,)."""
    step = 1.0 / config.rate_hz
    return np.r_[0.0, np.cumsum(step * rng.uniform(0.8, 1.2, n - 1))]


def _postures(
    target: np.ndarray, t: np.ndarray, config: FixtureConfig, rng: np.random.Generator
) -> np.ndarray:
    """Open-to-grasp sensor trajectory, shape (n, 23), 0..1."""
    d = len(SENSORS)
    start = np.clip(rng.uniform(0.10, 0.25, d) + rng.normal(0, 0.02, d), 0, 1)
    lead, closing = rng.uniform(0.2, 0.4), rng.uniform(0.8, 1.2)
    onset = rng.uniform(0.0, 0.15, d)  # per-channel lag, fraction of the closing
    phase = _smoothstep(((t[:, None] - lead) / closing - onset) / (1 - onset))
    x = start + (target - start) * phase
    return np.clip(x + rng.normal(0, config.noise_std, x.shape), 0, 1)


def _quaternions(t: np.ndarray, obj: int, rng: np.random.Generator) -> np.ndarray:
    """Two unit quaternions (w > 0) per frame, shape (n, 8): slow object-dependent turns."""
    out = []
    for k in range(len(IMUS)):
        axis = rng.normal(0, 1, 3) + np.eye(3)[k]
        axis /= np.linalg.norm(axis)
        angle = 0.3 + 0.15 * obj / len(OBJECTS) + 0.4 * _smoothstep(t / t[-1]) * rng.uniform(0.5, 1)
        half = angle[:, None] / 2
        out.append(np.hstack([np.cos(half), np.sin(half) * axis]))
    return np.hstack(out)


def _raw_sensors(x: np.ndarray, obj: int, session: int, rng: np.random.Generator) -> np.ndarray:
    """Raw integer readings 0..1000 with the pinned, stuck and switch channels (the switch
    closes during the grasp with probability 0.8 for objects of :data:`THUMB_CROSSING`, 0.2
    for the others)."""
    raw = np.rint(x * RAW_MAX).astype(int)
    n = len(raw)
    if session == 0:
        raw[:, SENSORS.index(PINNED)] = RAW_MAX
    raw[:, SENSORS.index(STUCK)] = 500 + rng.integers(-1, 2, n)
    p_on = 0.8 if OBJECTS[obj] in THUMB_CROSSING else 0.2
    on = rng.integers(n // 3, 2 * n // 3) if rng.uniform() < p_on else n
    raw[:, SENSORS.index(SWITCH)] = np.where(np.arange(n) >= on, RAW_MAX, 0)
    return raw


def _drop_gap(n: int, config: FixtureConfig, rng: np.random.Generator) -> np.ndarray:
    """Indices of the packets kept (a block of 4-9 dropped in ``gap_fraction`` of files)."""
    keep = np.ones(n, bool)
    if rng.uniform() < config.gap_fraction:
        start = int(rng.integers(n // 4, 3 * n // 4))
        keep[start : start + int(rng.integers(4, 10))] = False
    return np.flatnonzero(keep)


def _lines(counter: np.ndarray, t: np.ndarray, raw: np.ndarray, quat: np.ndarray, sep: str) -> str:
    rows = []
    for c, ti, r, q in zip(counter, t, raw, quat, strict=True):
        fields = [str(c), f"{ti:.3f}", *map(str, r), *(f"{v:.6f}" for v in q)]
        rows.append(sep.join(fields))
    return "\n".join(rows) + "\n"


def write_recorded_like(
    folder: str | Path, rng: np.random.Generator, config: FixtureConfig | None = None
) -> RecordedLike:
    """Write the SYNTHETIC recorded-like fixture (see the module docstring) into ``folder``.

    Parameters
    ----------
    folder : str or pathlib.Path
        Created if missing; must not already hold recordings.
    rng : numpy.random.Generator
        Source of every random draw: the same seed and config write identical files.
    config : FixtureConfig, optional
        Size and signal (default :class:`FixtureConfig()`: 168 files).

    Returns
    -------
    RecordedLike
        The files written, their lines, sessions, labels and gaps, and the import fields.
    """
    config = config or FixtureConfig()
    root = Path(folder)
    if root.exists() and any(root.rglob("*.txt")):
        raise FileExistsError(f"{root} already holds .txt files; give an empty folder")
    d = len(SENSORS)
    base = rng.uniform(0.35, 0.75, d)
    protos = np.clip(base + rng.normal(0, config.separation, (len(OBJECTS), d)), 0.05, 0.95)
    offsets = rng.normal(0, config.session_std, (len(SESSION_DATES), d))
    files, lines, sessions, labels, gaps = [], {}, {}, {}, {}
    index = 0
    for s, date in enumerate(SESSION_DATES):
        counter0 = int(rng.integers(0, 50_000))
        clock = 9 * 3600 + int(rng.integers(0, 1800))
        for _ in range(config.n_per_class_session):
            for o, obj in enumerate(OBJECTS):
                n = int(rng.integers(180, 260))
                t = _times(n, config, rng)
                target = np.clip(
                    protos[o] + offsets[s] + rng.normal(0, config.posture_std, d), 0, 1
                )
                raw = _raw_sensors(_postures(target, t, config, rng), o, s, rng)
                quat = _quaternions(t, o, rng)
                keep = _drop_gap(n, config, rng)
                clock += int(rng.integers(20, 90))
                hh, mm, ss = clock // 3600, clock // 60 % 60, clock % 60
                path = root / obj / f"{date}_{hh:02d}{mm:02d}{ss:02d}.txt"
                path.parent.mkdir(parents=True, exist_ok=True)
                counter = counter0 + np.arange(n)
                sep = "," if index % 2 == 0 else ", "
                path.write_text(_lines(counter[keep], t[keep], raw[keep], quat[keep], sep))
                counter0 += n + int(rng.integers(5, 50))
                files.append(path)
                lines[path], sessions[path], labels[path] = len(keep), date, obj
                gaps[path] = n - len(keep)
                index += 1
    imu_columns = tuple(f"{imu}_q{c}" for imu in IMUS for c in "wxyz")
    (root / "FIXTURE.md").write_text(
        "# SYNTHETIC recorded-like glove fixture\n\nGenerated by "
        "taskgrasp.recognition.recorded_fixture.write_recorded_like; NOT a recording. Import "
        "with --source synthetic.\n\nconfig: " + json.dumps(asdict(config)) + "\n"
    )
    return RecordedLike(
        folder=root,
        files=tuple(sorted(files, key=lambda p: p.relative_to(root).as_posix())),
        lines=lines, sessions=sessions, labels=labels, gaps=gaps,
        columns=("counter", "time", *SENSORS, *imu_columns), imu_columns=imu_columns,
    )  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    """Write the fixture into FOLDER and print the ``taskgrasp`` command that imports it."""
    parser = argparse.ArgumentParser(
        prog="python -m taskgrasp.recognition.recorded_fixture",
        description="Write the SYNTHETIC recorded-like glove fixture (not a recording).",
    )
    parser.add_argument("folder")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--per-class-session", type=int, default=FixtureConfig.n_per_class_session)
    parser.add_argument("--name", default="recorded_like", help="dataset name in the command")
    args = parser.parse_args(argv)
    config = FixtureConfig(n_per_class_session=args.per_class_session)
    fixture = write_recorded_like(args.folder, np.random.default_rng(args.seed), config)
    print(f"wrote {len(fixture.files)} SYNTHETIC files, {sum(fixture.lines.values())} lines")
    print(shlex.join(["taskgrasp", *fixture.import_argv(args.name)]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
