"""Benchmark of the recognition kernels, each against a peer measured in the same run.

taskgrasp run benchmark_recognition [benchmark.n_trajectories=1000] [benchmark.scipy_subset=60]

1. All-pairs Hausdorff matrix of ``n_trajectories`` trajectories of ``frames`` frames in 3-D
   (synthetic glove trajectories projected by LPP, resampled to equal length; and, as a harder
   case, 3-D random walks) with :func:`pairwise_trajectory_distances`, against a Python loop
   over ``scipy.spatial.distance.directed_hausdorff`` (both directions per pair). The scipy
   loop is timed on all pairs among the first ``scipy_subset`` trajectories and extrapolated
   to all pairs (per-pair time x number of pairs); the subset's matrix is checked for exact
   equality. Goal: >= 40x.
2. LPP fit on ``lpp_frames`` x 14 glove frames (median of ``repeats``), and peak memory of fits
   on growing N (tracemalloc, which numpy reports to), to show memory linear in N. Goal: fit
   under 0.5 s. For scale: a dense N x N float64 graph would need 8 N^2 bytes.

Timings on a shared 2-core machine are noisy; the ratios are what the report shows.
"""

from __future__ import annotations

import time
import tracemalloc

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig
from scipy.spatial.distance import directed_hausdorff

from experiments._tracking import tracked_run
from taskgrasp import paths
from taskgrasp.data.store import DatasetStore
from taskgrasp.recognition.glove_synth import GloveSynthConfig, generate_glove_trajectories
from taskgrasp.recognition.hausdorff import pairwise_trajectory_distances
from taskgrasp.recognition.lpp import LocalityPreservingProjection
from taskgrasp.recognition.trajectories import stack_frames, trajectories_from_table


def _resample_frames(traj: np.ndarray, frames: int) -> np.ndarray:
    """Linear interpolation over the frame index to exactly ``frames`` frames."""
    src = np.linspace(0.0, 1.0, len(traj))
    dst = np.linspace(0.0, 1.0, frames)
    return np.column_stack([np.interp(dst, src, traj[:, c]) for c in range(traj.shape[1])])


def glove_trajectories_3d(n: int, frames: int, rng: np.random.Generator) -> list[np.ndarray]:
    """``n`` synthetic glove trajectories, LPP-projected to 3-D, ``frames`` frames each."""
    n_subjects = int(np.ceil(n / 230))  # 230 recordings per subject with 5 trials
    table = generate_glove_trajectories(GloveSynthConfig(n_subjects=n_subjects), rng)
    tset = trajectories_from_table(table)
    pick = np.linspace(0, len(tset) - 1, n).round().astype(int)
    frames_all, owner = stack_frames(tset.X)
    lpp = LocalityPreservingProjection(n_components=3).fit(frames_all, tset.y[owner])
    return [_resample_frames(lpp.transform(tset.X[i]), frames) for i in pick]


def random_walks_3d(n: int, frames: int, rng: np.random.Generator) -> list[np.ndarray]:
    return [np.cumsum(rng.normal(0, 0.05, (frames, 3)), axis=0) for _ in range(n)]


def bench_hausdorff(name: str, trajs: list[np.ndarray], subset: int) -> dict:
    pairwise_trajectory_distances(trajs[:3])  # compiled code loaded before timing
    t0 = time.perf_counter()
    ours = pairwise_trajectory_distances(trajs)
    ours_s = time.perf_counter() - t0
    sub = trajs[:subset]
    t0 = time.perf_counter()
    ref = np.zeros((subset, subset))
    for i in range(subset):
        for j in range(i + 1, subset):
            ref[i, j] = ref[j, i] = max(
                directed_hausdorff(sub[i], sub[j])[0], directed_hausdorff(sub[j], sub[i])[0]
            )
    loop_s = time.perf_counter() - t0
    n, pairs_sub = len(trajs), subset * (subset - 1) // 2
    scipy_all = loop_s / pairs_sub * n * (n - 1) / 2
    return {
        "case": name,
        "trajectories": n,
        "frames": trajs[0].shape[0],
        "dim": trajs[0].shape[1],
        "ours_s": ours_s,
        "scipy_loop_pairs_timed": pairs_sub,
        "scipy_loop_s_timed": loop_s,
        "scipy_loop_s_all_pairs_extrapolated": scipy_all,
        "speedup": scipy_all / ours_s,
        "goal_speedup": 40.0,
        "exact_on_subset": bool(np.array_equal(ours[:subset, :subset], ref)),
    }


def bench_lpp(frames: np.ndarray, labels: np.ndarray, sizes, repeats: int, rng) -> pd.DataFrame:
    rows = []
    for n in sizes:
        pick = rng.choice(len(frames), size=min(n, len(frames)), replace=False)
        X, y = frames[pick], labels[pick]
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            LocalityPreservingProjection().fit(X, y)
            times.append(time.perf_counter() - t0)
        tracemalloc.start()
        LocalityPreservingProjection().fit(X, y)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        rows.append(
            {
                "frames": len(X),
                "dim": X.shape[1],
                "fit_s_median": float(np.median(times)),
                "peak_mb": peak / 1e6,
                "peak_bytes_per_frame": peak / len(X),
                "dense_graph_mb_would_be": 8.0 * len(X) ** 2 / 1e6,
            }
        )
    return pd.DataFrame(rows)


@hydra.main(
    config_path="../conf", config_name="experiment/benchmark_recognition", version_base="1.3"
)
def main(cfg: DictConfig) -> None:
    with tracked_run(cfg) as run:
        b = cfg.benchmark
        rng = np.random.default_rng(cfg.seed)
        rows = [
            bench_hausdorff(
                "synthetic glove, LPP 3-D",
                glove_trajectories_3d(b.n_trajectories, b.frames, rng),
                b.scipy_subset,
            ),
            bench_hausdorff(
                "3-D random walks",
                random_walks_3d(b.n_trajectories, b.frames, rng),
                b.scipy_subset,
            ),  # fmt: skip
        ]
        hausdorff = pd.DataFrame(rows)
        run.log_table(hausdorff, "hausdorff_benchmark")

        store = DatasetStore(paths.datasets_root())
        manifest = run.use_dataset(store, cfg.dataset)
        tset = trajectories_from_table(store.load(manifest.ref))
        frames, owner = stack_frames(tset.X)
        sizes = sorted({*b.lpp_scaling, b.lpp_frames})
        lpp = bench_lpp(frames, tset.y[owner], sizes, b.repeats, rng)
        run.log_table(lpp, "lpp_benchmark")
        at = lpp.loc[lpp["frames"] == b.lpp_frames].iloc[0]
        run.log_metrics(
            {
                "hausdorff_speedup_glove": rows[0]["speedup"],
                "hausdorff_speedup_random_walk": rows[1]["speedup"],
                "hausdorff_ours_s_glove": rows[0]["ours_s"],
                "hausdorff_exact": float(all(r["exact_on_subset"] for r in rows)),
                "lpp_fit_s": float(at["fit_s_median"]),
                "lpp_peak_mb": float(at["peak_mb"]),
                "lpp_peak_bytes_per_frame": float(at["peak_bytes_per_frame"]),
            }
        )
        with pd.option_context("display.width", 200, "display.max_columns", 20):
            print(hausdorff.to_string(index=False, float_format="%.3g"))
            print(lpp.to_string(index=False, float_format="%.3g"))
        print(f"logged to run {run.run_id}")


if __name__ == "__main__":
    main()
