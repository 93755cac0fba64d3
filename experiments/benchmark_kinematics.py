"""Benchmark: motion effort of one grasp over a 1,000-waypoint trajectory, against a peer.

    taskgrasp run benchmark_kinematics [benchmark.waypoints=1000] [benchmark.repeats=7]

Side by side in one run, on the PUMA 560 (the peer's model; no payload, no motor inertia or
friction on either side, the peer's pedestal height d1 so the kinematics agree exactly):

- taskgrasp: vectorised analytic IK on all 8 branches + path tracking + pinocchio RNEA
  (``rneaInParallel``, one thread) on the feasible branches + Q_e;
- roboticstoolbox-python: ``ikine_a`` per pose for each of the 8 configurations, the same
  unwrapping / limit check / central differences in numpy, ``rne`` on each feasible branch;
- the RNEA time per waypoint against ``pin.rnea`` called in a tight Python loop.

Goals: >= 100x faster than the roboticstoolbox path; the whole effort under 20 ms. The machine
is shared (2 cores): timings are medians and still noisy.
"""

from __future__ import annotations

import statistics
import time
import warnings

import hydra
import mlflow
import numpy as np
import pandas as pd
from omegaconf import DictConfig

from experiments._tracking import tracked_run
from experiments.motion_effort import grasp_pose, translation
from taskgrasp.kinematics.builtin_motions import BUILTIN_MOTIONS
from taskgrasp.kinematics.dynamics import inverse_dynamics
from taskgrasp.kinematics.effort import evaluate_motion_effort
from taskgrasp.kinematics.ik import BRANCH_LABELS, solve_ik
from taskgrasp.kinematics.tracking import flange_trajectory
from taskgrasp.models.arms import build_arm, puma560


def _median_s(function, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def _peer_robot():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import roboticstoolbox as rtb

        robot = rtb.models.DH.Puma560().nofriction(coulomb=True, viscous=True)
    for link in robot.links:
        link.Jm = 0.0
    return robot


def peer_effort(robot, times: np.ndarray, T: np.ndarray, lower, upper) -> dict:
    """The same computation with roboticstoolbox-python: ikine_a + numpy tracking + rne."""
    best, feasible = np.inf, 0
    for label in BRANCH_LABELS:
        config = "".join(part[0] for part in label.split("-"))
        solution = robot.ikine_a(T, config)
        if not solution.success:
            continue
        q = np.unwrap(solution.q, axis=0)
        if np.abs(np.diff(q, axis=0)).max() > 0.5:
            continue
        for j in range(6):  # the same whole-trajectory 2 pi shifts as taskgrasp's tracker
            for k in (0, -1, 1, -2, 2):
                shifted = q[:, j] + 2 * np.pi * k
                if shifted.min() >= lower[j] - 1e-9 and shifted.max() <= upper[j] + 1e-9:
                    q[:, j] = shifted
                    break
        if np.any(q < lower - 1e-9) or np.any(q > upper + 1e-9):
            continue
        qd = np.gradient(q, times, axis=0, edge_order=2)
        qdd = np.gradient(qd, times, axis=0, edge_order=2)
        tau = robot.rne(q, qd, qdd)
        feasible += 1
        best = min(best, float(np.trapezoid(np.einsum("ni,ni->n", tau, tau), times)))
    return {"q_e": best, "feasible": feasible}


@hydra.main(
    config_path="../conf", config_name="experiment/benchmark_kinematics", version_base="1.3"
)
def main(cfg: DictConfig) -> None:
    bench = cfg.benchmark
    with tracked_run(cfg) as run:
        mlflow.set_tag("taskgrasp.data_source", "synthetic")
        robot = _peer_robot()
        d = list(puma560().d)
        d[0] = float(robot.links[0].d)  # the peer's pedestal height, so the kinematics agree
        spec = puma560().with_dh(d=tuple(d))
        arm = build_arm(spec)
        motion = BUILTIN_MOTIONS[bench.task](n=int(bench.waypoints))
        T = flange_trajectory(
            motion.T_task_object, grasp_pose(bench.grasp), translation(cfg.arm.task_origin)
        )
        t = motion.times
        n = len(t)
        lower, upper = np.asarray(spec.lower), np.asarray(spec.upper)

        ours = evaluate_motion_effort(arm, t, T)  # warm-up + the reference answer
        good = np.flatnonzero(ours.track.feasible)
        flat = [x[good].reshape(-1, 6) for x in (ours.track.q, ours.track.qd, ours.track.qdd)]
        q_loop = [np.ascontiguousarray(x) for x in flat]

        def pin_floor():
            import pinocchio as pin

            model, data = arm.model, arm.data
            for k in range(q_loop[0].shape[0]):
                pin.rnea(model, data, q_loop[0][k], q_loop[1][k], q_loop[2][k])

        s_total = _median_s(lambda: evaluate_motion_effort(arm, t, T), bench.repeats)
        s_ik = _median_s(lambda: solve_ik(spec, T), bench.repeats)
        s_rnea = _median_s(lambda: inverse_dynamics(arm, *flat), bench.repeats)
        s_floor = _median_s(pin_floor, bench.repeats)
        # worst case: RNEA on all 8 branches (as if every branch were feasible)
        all_q = np.moveaxis(np.nan_to_num(solve_ik(spec, T, apply_limits=False).q), 0, 1)
        all_q = np.unwrap(all_q, axis=1)
        all_qd = np.gradient(all_q, t, axis=1, edge_order=2)
        all8 = [x.reshape(-1, 6) for x in (all_q, all_qd, np.gradient(all_qd, t, axis=1))]
        s_rnea8 = _median_s(lambda: inverse_dynamics(arm, *all8), bench.repeats)
        peer = peer_effort(robot, t, T, lower, upper)
        s_peer = _median_s(lambda: peer_effort(robot, t, T, lower, upper), bench.peer_repeats)
        calls = max(len(good) * n, 1)
        rows = [
            {
                "step": "effort, 8 branches (IK + tracking + RNEA + Q_e)",
                "implementation": "taskgrasp",
                "median_ms": s_total * 1e3,
                "ratio_to_taskgrasp": 1.0,
            },
            {
                "step": "effort, 8 branches (ikine_a per pose + rne)",
                "implementation": "roboticstoolbox-python (peer)",
                "median_ms": s_peer * 1e3,
                "ratio_to_taskgrasp": s_peer / s_total,
            },
            {
                "step": "analytic IK, 8 branches, all waypoints",
                "implementation": "taskgrasp",
                "median_ms": s_ik * 1e3,
                "ratio_to_taskgrasp": s_ik / s_total,
            },
            {
                "step": f"RNEA on {len(good)} feasible branch(es) x {n}",
                "implementation": "taskgrasp (pin.rneaInParallel, 1 thread)",
                "median_ms": s_rnea * 1e3,
                "ratio_to_taskgrasp": s_rnea / s_total,
            },
            {
                "step": f"RNEA on {len(good)} feasible branch(es) x {n}",
                "implementation": "pin.rnea tight Python loop (floor)",
                "median_ms": s_floor * 1e3,
                "ratio_to_taskgrasp": s_floor / s_total,
            },
            {
                "step": f"RNEA on all 8 branches x {n} (worst case)",
                "implementation": "taskgrasp (pin.rneaInParallel, 1 thread)",
                "median_ms": s_rnea8 * 1e3,
                "ratio_to_taskgrasp": s_rnea8 / s_total,
            },
        ]
        table = pd.DataFrame(rows)
        speedup = s_peer / s_total
        diff = abs(ours.q_e - peer["q_e"]) if ours.feasible else float("nan")
        run.log_table(table, "kinematics_timing")
        run.log_metrics(
            {
                "waypoints": n,
                "feasible_branches": len(good),
                "peer_feasible_branches": peer["feasible"],
                "taskgrasp_effort_ms": s_total * 1e3,
                "peer_effort_ms": s_peer * 1e3,
                "speedup_vs_rtb": speedup,
                "ik_ms": s_ik * 1e3,
                "rnea_us_per_waypoint": s_rnea / calls * 1e6,
                "pin_rnea_loop_us": s_floor / calls * 1e6,
                "rnea_all8_ms": s_rnea8 * 1e3,
                "worst_case_effort_ms": (s_total - s_rnea + s_rnea8) * 1e3,
                "q_e": ours.q_e,
                "q_e_peer": peer["q_e"],
                "q_e_abs_diff": diff,
            }
        )
        print(table.to_string(index=False, float_format="%.3f"))
        print(
            f"{n} waypoints, feasible branches: taskgrasp {len(good)}, peer {peer['feasible']}; "
            f"Q_e taskgrasp {ours.q_e:.6f} vs peer {peer['q_e']:.6f} (|diff| {diff:.3g})"
        )
        print(
            f"speed-up over roboticstoolbox: {speedup:.0f}x "
            f"({'meets' if speedup >= 100 else 'MISSES'} the 100x goal); whole effort "
            f"{s_total * 1e3:.1f} ms ({'meets' if s_total < 0.02 else 'MISSES'} the 20 ms goal); "
            f"RNEA {s_rnea / calls * 1e6:.2f} us/waypoint vs pin.rnea loop "
            f"{s_floor / calls * 1e6:.2f} us"
        )


if __name__ == "__main__":
    main()
