"""Test helpers shared between modules, imported as ``tests._helpers`` (never through a
conftest by name: under xdist ``from conftest import`` may resolve to another folder's conftest).

``make_glove_table`` builds the small glove table of the ``glove_table`` fixture; subprocess
scripts of the store tests import it from here too (the project root is on their path).
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa

from taskgrasp.data.schemas import GLOVE_N_SENSORS, GLOVE_TRAJECTORIES


def make_glove_table(n_traj: int = 6, frames: int = 50, seed: int = 0) -> pa.Table:
    """A small table with the glove schema: ``n_traj`` ramps of ``frames`` frames each."""
    rng = np.random.default_rng(seed)
    n = n_traj * frames
    traj = np.repeat(np.arange(n_traj), frames)
    frame = np.tile(np.arange(frames, dtype=np.int32), n_traj)
    values = np.clip(
        frame[:, None] / frames + rng.normal(0, 0.01, (n, GLOVE_N_SENSORS)), 0, 1
    ).astype(np.float32)
    arrays = [
        pa.array([f"t{i:03d}" for i in traj]),
        pa.array([f"s{i % 2 + 1:02d}" for i in traj]),
        pa.array(["mug"] * n),
        pa.array(["large_wrap" if i % 2 else "tripod" for i in traj]),
        pa.array((traj % 5).astype(np.int16)),
        pa.array(frame),
        pa.array(frame / 100.0),
        pa.FixedSizeListArray.from_arrays(pa.array(values.ravel()), GLOVE_N_SENSORS),
    ]
    return pa.Table.from_arrays(arrays, schema=GLOVE_TRAJECTORIES)
