"""Benchmark of the contact simulator: candidate grasps evaluated per second.

    taskgrasp run benchmark_sim [benchmark.quick=true]

One candidate = wrist pose -> autograsp (kinematic closing in pybullet) -> contacts -> L1
epsilon (mu 0.9, 8-edge pyramids, dissertation 6.4.2). Wrist poses: palm poses sampled around
each object (seeded), each moved to contact with ``approach`` before timing (approach is timed
separately); for the parallel jaw, antipodal pad placements
(:func:`taskgrasp.planning.antipodal.antipodal_wrist_poses`, the open jaw centred on a pair of
opposite surface points, one random approach angle per pair, ``benchmark.jaw_clearance``), its
pads scored as soft fingers (``PAD_TORSION``) as its planner does: the palm sampler gives the
jaw almost no two-pad grasp. The jaw's library objects are ``benchmark.objects_by_hand``
(the box instead of the sphere, which its pads cannot span without the body hitting it).
For the Barrett, Shadow and jaw on three objects: candidates/s in one process,
the share of the time spent in autograsp (the peer in the same run: the wrench-space hull of
the same contacts), and the rate with 2 worker processes (each with its own pybullet client)
against one. ``rate_1proc_hull_always`` is the same poses with the hull built for every grasp
(``closure_pretest=False``, the path before issue #18), the peer of the exact closure
pre-test in the same run, with the largest epsilon difference between the two.
Goal (issue #4): >= 300 Barrett candidates/s per core on primitive objects
(issue #18, :data:`GOALS`: Barrett >= 350, Shadow >= 150 on primitives and >= 80 on scanned
meshes, parallel jaw >= 500 on primitives). ``two_contact_frac``: candidates closed with
exactly two contacts.

Profile (issue #18): the same poses evaluated once more in this process under
:func:`taskgrasp.sim.profiling.profile_candidates`, which splits a candidate into pybullet
calls, contact extraction, primitive wrenches, the wrench-space hull, metrics and the rest
(Python), in ms per candidate and share, with the pybullet round trips per candidate (table
``candidate_profile``; the timed passes above run unprofiled).

Scanned meshes: ``benchmark.scans`` (file stems in ``benchmark.scan_folder``, real multi-part
convex decompositions, imported with their parts as the compound collision shape) are
benchmarked as objects ``scan_<stem>`` after the library objects; when the folder is absent
they are skipped with one printed line. Timings on a shared 2-core machine are noisy.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig

from experiments._objects import project_path
from experiments._tracking import tracked_run

PRIMITIVES = ("sphere", "box", "cylinder", "torus", "cone")
#: Candidates of the dissertation's tote-tool search (METHOD.md section 4; section 6.3.2).
TOTE_CANDIDATES = 40_250
_STATE: dict = {}
#: Goals of issue #18 per core on a quiet machine (primitives / scanned meshes).
GOALS = {
    "barrett": ">= 350 primitives, >= 200 scans",
    "shadow": ">= 150 primitives, >= 80 scans",
    "parallel_jaw": ">= 500 primitives",
}


def _object(spec: str):
    """A library object by name, or a scanned mesh by its ``.obj`` path (``scan_<stem>``)."""
    from taskgrasp.models.objects import get_object, import_object

    if spec.endswith(".obj"):
        key = ("object", spec)
        if key not in _STATE:
            _STATE[key] = import_object(Path(spec), name=object_name(spec))
        return _STATE[key]
    return get_object(spec)


def object_name(spec: str) -> str:
    """The table name of an object spec: the library name, or ``scan_<stem>`` for a mesh."""
    return f"scan_{Path(spec).stem}" if spec.endswith(".obj") else spec


def _models(hand_name: str, obj_name: str):
    from taskgrasp.models.hands import HANDS

    key = (hand_name, obj_name)
    if key not in _STATE:
        hand = _STATE.get(hand_name) or HANDS[hand_name]()
        _STATE[hand_name] = hand
        _STATE[key] = (hand, _object(obj_name))
    return _STATE[key]


def _hand_kwargs(hand) -> dict:
    """The pre-grasp and contact model of a hand's candidates: the jaw starts open and its
    pads are soft fingers (:data:`~taskgrasp.planning.antipodal.PAD_TORSION`, as its planner
    scores them); the other hands start at ``zero()`` with hard fingers."""
    from taskgrasp.planning.antipodal import PAD_TORSION

    if hand.name == "parallel_jaw":
        return {"q_start": hand.upper.copy(), "torsional_friction": PAD_TORSION}
    return {"q_start": None, "torsional_friction": None}


def _evaluate(hand_name: str, obj_name: str, poses: np.ndarray, pretest: bool = True):
    """Signed epsilon (NaN for a failure) of every wrist pose; in the calling process.
    ``pretest=False``: the wrench-space hull for every grasp (the path before issue #18)."""
    from taskgrasp.sim import evaluate_candidate

    hand, obj = _models(hand_name, obj_name)
    kw = _hand_kwargs(hand)
    return np.array(
        [
            evaluate_candidate(
                hand,
                obj,
                T,
                kw["q_start"],
                torsional_friction=kw["torsional_friction"],
                closure_pretest=pretest,
            )[1].epsilon
            for T in poses
        ]
    )


def _warm(hand_name: str, obj_name: str, pose: np.ndarray) -> int:
    _evaluate(hand_name, obj_name, pose[None])
    return os.getpid()


def _candidate_poses(hand_name, obj_name, n, rng, jaw_clearance=0.002):
    """Up to ``n`` wrist poses and the sampling time per candidate (s): palm poses moved to
    contact for the Barrett and Shadow, antipodal pad placements for the parallel jaw."""
    from taskgrasp.planning.antipodal import antipodal_wrist_poses
    from taskgrasp.sim import approach, sample_palm_poses, wrist_from_palm

    hand, obj = _models(hand_name, obj_name)
    t0 = time.perf_counter()
    if hand.name == "parallel_jaw":
        poses = antipodal_wrist_poses(hand, obj, rng, n, clearance=jaw_clearance)
        return poses, (time.perf_counter() - t0) / n
    poses = []
    for T_palm in sample_palm_poses(obj, rng, n):
        T = approach(hand, obj, wrist_from_palm(hand, T_palm))
        if T is not None:
            poses.append(T)
    return np.array(poses), (time.perf_counter() - t0) / n


def _profile(hand_name: str, obj_name: str, poses: np.ndarray):
    """Signed epsilons and the :class:`CandidateProfile` of the poses, profiled, in this
    process."""
    from taskgrasp.sim.profiling import profile_candidates

    with profile_candidates() as prof:
        t0 = time.perf_counter()
        eps = _evaluate(hand_name, obj_name, poses)
        prof.add_total(time.perf_counter() - t0, len(poses))
    return eps, prof


def bench_pair(
    hand_name, obj_name, n, rng, pool, workers, jaw_clearance=0.002
) -> tuple[dict | None, list[dict]]:
    """Rates of one hand on one object (one process and ``workers`` processes) and the
    per-stage profile rows of one candidate; ``(None, [])`` when no candidate pose exists
    (the jaw cannot span the object)."""
    from taskgrasp.sim import autograsp

    hand, obj = _models(hand_name, obj_name)
    poses, t_approach = _candidate_poses(hand_name, obj_name, n, rng, jaw_clearance)
    if len(poses) < max(workers, 2):
        return None, []
    _evaluate(hand_name, obj_name, poses[:2])  # load hand + object in this client
    q_start = _hand_kwargs(hand)["q_start"]
    t0 = time.perf_counter()
    results = [autograsp(hand, obj, T, q_start) for T in poses]
    t_auto = (time.perf_counter() - t0) / len(poses)
    t0 = time.perf_counter()
    eps = _evaluate(hand_name, obj_name, poses)
    t_one = time.perf_counter() - t0
    t0 = time.perf_counter()
    eps_hull = _evaluate(hand_name, obj_name, poses, pretest=False)
    t_hull = time.perf_counter() - t0
    for _ in range(workers):  # every worker loads the models before timing
        pool.submit(_warm, hand_name, obj_name, poses[0]).result()
    list(pool.map(_warm, [hand_name] * workers, [obj_name] * workers, [poses[0]] * workers))
    chunks = np.array_split(poses, workers)
    t0 = time.perf_counter()
    parts = list(pool.map(_evaluate, [hand_name] * workers, [obj_name] * workers, chunks))
    t_many = time.perf_counter() - t0
    eps_many = np.concatenate(parts)
    eps_prof, prof = _profile(hand_name, obj_name, poses)
    name = object_name(obj_name)
    stages = [{"hand": hand_name, "object": name, **r} for r in prof.rows()]
    failures = pd.Series([r.failure or "ok" for r in results]).value_counts().to_dict()
    rate_one = len(poses) / t_one
    row = {
        "hand": hand_name,
        "object": name,
        "primitive": obj_name in PRIMITIVES,
        "candidates": len(poses),
        "force_closure_frac": float(np.mean(np.nan_to_num(eps, nan=-1.0) > 0)),
        "failed": int(sum(v for k, v in failures.items() if k != "ok")),
        "mean_contacts": float(np.mean([len(r.contacts) for r in results])),
        "two_contact_frac": float(np.mean([len(r.contacts) == 2 for r in results])),
        "ms_approach": 1e3 * t_approach,
        "ms_autograsp": 1e3 * t_auto,
        "ms_candidate": 1e3 * t_one / len(poses),
        "autograsp_share": t_auto * len(poses) / t_one,
        "rate_1proc": rate_one,
        "rate_1proc_hull_always": len(poses) / t_hull,
        "max_abs_diff_hull_always": float(np.nanmax(np.abs(eps - eps_hull), initial=0.0)),
        "closure_same_hull_always": bool(
            np.array_equal(np.nan_to_num(eps, nan=-1) > 0, np.nan_to_num(eps_hull, nan=-1) > 0)
        ),
        f"rate_{workers}proc": len(poses) / t_many,
        "speedup": (len(poses) / t_many) / rate_one,
        "identical": bool(
            np.array_equal(eps, eps_many, equal_nan=True)
            and np.array_equal(eps, eps_prof, equal_nan=True)
        ),
        "ms_profiled": 1e3 * prof.seconds["total"] / len(poses),
        "pybullet_calls": prof.pybullet_calls_per_candidate(),
    }
    return row, stages


def object_specs(b, hand_name: str | None = None) -> list[str]:
    """The library objects (``benchmark.objects_by_hand[hand_name]`` when given, else
    ``benchmark.objects``), then the scanned meshes found (paths); prints a line for scans
    skipped because the folder or a file is absent."""
    by_hand = b.get("objects_by_hand") or {}
    specs = list(by_hand.get(hand_name) or b.objects)
    scans = list(b.get("scans") or [])
    if not scans:
        return specs
    folder = project_path(b.scan_folder)
    if not folder.is_dir():
        print(f"scanned meshes skipped: {folder} is absent ({', '.join(scans)} not benchmarked)")
        return specs
    for stem in scans:
        path = folder / f"{stem}.obj"
        if path.is_file():
            specs.append(str(path))
        else:
            print(f"scanned mesh skipped: {path} is absent")
    return specs


def profile_summary(stages: pd.DataFrame) -> pd.DataFrame:
    """Per hand (mean over its objects): ms per candidate and share of every stage, wide."""
    mean = stages.groupby(["hand", "stage"], sort=False)[["ms_per_candidate", "share"]].mean()
    wide = mean.unstack("stage")
    wide.columns = [f"{'ms' if a == 'ms_per_candidate' else 'share'}_{b}" for a, b in wide.columns]
    return wide.reset_index()


@hydra.main(config_path="../conf", config_name="experiment/benchmark_sim", version_base="1.3")
def main(cfg: DictConfig) -> None:
    import multiprocessing

    b = cfg.benchmark
    rng = np.random.default_rng(cfg.seed)
    rows, stage_rows = [], []
    with tracked_run(cfg) as run:
        run.label_source("simulated")
        ctx = multiprocessing.get_context("fork")
        clearance = float(b.get("jaw_clearance", 0.002))
        with ProcessPoolExecutor(max_workers=b.workers, mp_context=ctx) as pool:
            for hand_name in b.hands:
                n = int(b.candidates[hand_name]) // (10 if b.quick else 1)
                for spec in object_specs(b, hand_name):
                    row, stages = bench_pair(
                        hand_name, spec, max(n, 4), rng, pool, b.workers, clearance
                    )
                    if row is None:
                        print(f"{hand_name} on {object_name(spec)}: no candidate pose, skipped")
                        continue
                    rows.append(row)
                    stage_rows += stages
                    print(f"{hand_name} on {row['object']}: {row['rate_1proc']:.0f} candidates/s")
        table = pd.DataFrame(rows)
        run.log_table(table, "candidates_per_second")
        stages = pd.DataFrame(stage_rows)
        run.log_table(stages, "candidate_profile")
        summary = profile_summary(stages)
        run.log_table(summary, "candidate_profile_by_hand")
        barrett = table[(table["hand"] == "barrett") & table["primitive"]]
        rate = float(barrett["rate_1proc"].mean())
        context = pd.DataFrame(
            [
                {
                    "search": "tote tool, 161 thumb labels x ~250 candidates (dissertation 6.3.2)",
                    "candidates": TOTE_CANDIDATES,
                    "barrett_primitive_rate_per_core": rate,
                    "seconds_one_core": TOTE_CANDIDATES / rate,
                    "seconds_two_workers": TOTE_CANDIDATES
                    / float(barrett[f"rate_{b.workers}proc"].mean()),
                }
            ]
        )
        run.log_table(context, "dissertation_context")
        shadow = table[table["hand"] == "shadow"]
        jaw = table[(table["hand"] == "parallel_jaw") & table["primitive"]]
        metrics = {
            "barrett_primitive_rate_per_core_min": barrett["rate_1proc"].min(),
            "barrett_primitive_rate_per_core_mean": barrett["rate_1proc"].mean(),
            "shadow_rate_per_core_mean": shadow["rate_1proc"].mean(),
            "parallel_jaw_primitive_rate_per_core_mean": jaw["rate_1proc"].mean(),
            "barrett_autograsp_ms_mean": barrett["ms_autograsp"].mean(),
            "speedup_min": table["speedup"].min(),
            "results_identical": float(table["identical"].all()),
        }
        for r in summary.to_dict("records"):
            for k, v in r.items():
                if k != "hand":
                    metrics[f"{r['hand']}_profile_{k}"] = float(v)
        run.log_metrics(metrics)
        with pd.option_context("display.width", 250, "display.max_columns", 30):
            print(table.to_string(index=False, float_format="%.3g"))
            print("Profile of one candidate (ms per candidate, mean over the hand's objects):")
            print(summary.to_string(index=False, float_format="%.3g"))
        if len(barrett):
            print(
                f"Barrett on primitives: {metrics['barrett_primitive_rate_per_core_min']:.0f}-"
                f"{barrett['rate_1proc'].max():.0f} candidates/s per core (goal 300); autograsp "
                f"{metrics['barrett_autograsp_ms_mean']:.2f} ms of each candidate; {b.workers} "
                f"workers >= {metrics['speedup_min']:.2f}x one"
                + ("  [quick: sizes too small to mean anything]" if b.quick else "")
            )
        for hand_name, goal in GOALS.items():
            part = table[table["hand"] == hand_name]
            if len(part):
                print(
                    f"{hand_name} candidates/s per core (issue #18 goals: {goal}): "
                    + ", ".join(
                        f"{r['object']} {r['rate_1proc']:.0f}" for r in part.to_dict("records")
                    )
                )


if __name__ == "__main__":
    main()
