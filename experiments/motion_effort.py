"""Task motion effort of hand-chosen grasps (dissertation 5.1-5.2, Figs. 26, 29-31).

    taskgrasp run motion_effort [derivative=spline] [criterion=q_se] [arms.puma560.friction=true]

For the light bulb, hammer and cup tasks (built-in SYNTHETIC task motions), every grasp in the
config is priced on both arms: path tracking on the 8 IK branches, pinocchio RNEA with the hand
and tool as payload (+ the task's contact wrench through J^T), Q_e and Q_se of the best branch.
Logs a table per grasp, per-branch details, a Fig. 26-style bar chart, and per task and arm the
wrist / joint / torque trajectories of the best branch (Figs. 29-31 style).
"""

from __future__ import annotations

import hydra
import mlflow
import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from experiments._tracking import tracked_run
from taskgrasp.kinematics.builtin_motions import BUILTIN_MOTIONS
from taskgrasp.kinematics.effort import grasp_motion_effort
from taskgrasp.kinematics.tracking import flange_trajectory
from taskgrasp.models.arms import ARMS, Payload
from taskgrasp.viz.motion import plot_effort_bars, plot_grasp_motions


def arm_spec(arm_cfg):
    """The ArmSpec of an ``conf/arm`` option (with its limits overrides)."""
    spec = (
        ARMS[arm_cfg.name](pedestal=arm_cfg.pedestal)
        if "pedestal" in arm_cfg
        else ARMS[arm_cfg.name]()
    )
    changes = {}
    if arm_cfg.get("velocity_limit") is not None:
        changes["velocity_limit"] = tuple(float(v) for v in arm_cfg.velocity_limit)
    if arm_cfg.get("acceleration_limit") is not None:
        changes["acceleration_limit"] = tuple(float(v) for v in arm_cfg.acceleration_limit)
    return spec.with_dh(**changes) if changes else spec


def translation(xyz) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = np.asarray(xyz, float)
    return T


def grasp_pose(grasp_cfg) -> np.ndarray:
    """``T_object_wrist`` from a position, a z axis (approach) and an x axis (object axes)."""
    z = np.asarray(grasp_cfg.z_axis, float)
    z /= np.linalg.norm(z)
    x = np.asarray(grasp_cfg.x_axis, float)
    x = x - (x @ z) * z
    x /= np.linalg.norm(x)
    T = translation(grasp_cfg.position)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    return T


def hand_payload(arm_cfg) -> Payload:
    hand = arm_cfg.hand
    return Payload(float(hand.mass), tuple(float(c) for c in hand.com), None, str(hand.name))


@hydra.main(config_path="../conf", config_name="experiment/motion_effort", version_base="1.3")
def main(cfg: DictConfig) -> None:
    if cfg.tms_source != "builtin":
        raise SystemExit(
            f"taskgrasp: error: tms_source={cfg.tms_source!r}: only 'builtin' task motions exist "
            "so far (a TMS dataset arrives with the task-model datasets)."
        )
    with tracked_run(cfg) as run:
        mlflow.set_tag("taskgrasp.data_source", "synthetic")
        rows, branch_rows = [], []
        motions_for_figures: dict[tuple[str, str], dict] = {}
        for arm_key, arm_cfg in cfg.arms.items():
            spec = arm_spec(arm_cfg)
            T_base_task = translation(arm_cfg.task_origin)
            T_flange_wrist = translation(arm_cfg.flange_to_wrist)
            for task, task_cfg in cfg.tasks.items():
                motion = BUILTIN_MOTIONS[task](**OmegaConf.to_container(task_cfg.params))
                per_grasp = {}
                for grasp_name, grasp_cfg in task_cfg.grasps.items():
                    grasp = grasp_pose(grasp_cfg)
                    result = grasp_motion_effort(
                        spec,
                        motion.times,
                        motion.T_task_object,
                        grasp,
                        T_base_task=T_base_task,
                        T_flange_wrist=T_flange_wrist,
                        hand=hand_payload(arm_cfg),
                        tool_mass=motion.tool_mass,
                        wrench_object=motion.wrench if cfg.use_task_wrench else None,
                        motor_inertia=bool(arm_cfg.motor_inertia),
                        friction=bool(arm_cfg.friction),
                        weights=list(arm_cfg.weights),
                        criterion=cfg.criterion,
                        derivative=cfg.derivative,
                        max_step=float(arm_cfg.max_step),
                    )
                    rows.append(
                        {
                            "arm": arm_key,
                            "task": task,
                            "grasp": grasp_name,
                            "feasible": result.feasible,
                            "q_e": result.q_e,
                            "q_se": result.q_se,
                            "best_branch": result.label or "-",
                            "feasible_branches": int(result.track.feasible.sum()),
                            "reason": _reason_summary(result),
                        }
                    )
                    for branch in result.branch_table():
                        branch_rows.append(
                            {"arm": arm_key, "task": task, "grasp": grasp_name, **branch}
                        )
                    if result.feasible:
                        b = result.best_branch
                        flange = flange_trajectory(
                            motion.T_task_object, grasp, T_base_task, T_flange_wrist
                        )
                        per_grasp[grasp_name] = {
                            "times": motion.times,
                            "wrist": flange[:, :3, 3],
                            "q": result.track.q[b],
                            "tau": result.tau[b],
                            "label": result.label,
                            "q_e": result.q_e,
                        }
                        run.log_metrics({f"q_e.{arm_key}.{task}.{grasp_name}": result.q_e})
                    else:
                        per_grasp[grasp_name] = {"reason": result.reason}
                motions_for_figures[(task, arm_key)] = per_grasp
        table = pd.DataFrame(rows)
        run.log_table(table, "motion_effort")
        run.log_table(pd.DataFrame(branch_rows), "motion_effort_branches")
        run.log_table(_dissertation_comparison(cfg, table), "dissertation_comparison")
        run.log_metrics(
            {
                "grasps_evaluated": len(table),
                "grasps_feasible": int(table["feasible"].sum()),
            }
        )
        run.log_figure(plot_effort_bars(table, source_label="synthetic"), "motion_effort_bars")
        for (task, arm_key), per_grasp in motions_for_figures.items():
            figure = plot_grasp_motions(task, arm_key, per_grasp, source_label="synthetic")
            run.log_figure(figure, f"trajectories_{task}_{arm_key}")
        shown = table.drop(columns=["reason"])
        print(shown.to_string(index=False, float_format="%.4g"))
        for row in rows:
            if not row["feasible"]:
                print(f"{row['arm']} {row['task']} {row['grasp']}: {row['reason']}")
        print(f"motion_effort (SYNTHETIC task motions): logged to run {run.run_id}")


def _reason_summary(result) -> str:
    """``ok``, or the count of each branch failure reason (details: the branch table)."""
    if result.feasible:
        return "ok"
    counts = pd.Series(result.track.reason).value_counts()
    return "unreachable: " + ", ".join(f"{why} x{n}" for why, n in counts.items())


def _dissertation_comparison(cfg, table: pd.DataFrame) -> pd.DataFrame:
    """Published numbers beside ours (different trajectories and arm inertials: orders only)."""

    def q_e(arm, task, grasp):
        row = table[(table.arm == arm) & (table.task == task) & (table.grasp == grasp)]
        return float(row.q_e.iloc[0]) if len(row) else float("nan")

    fanuc = "fanuc_lrmate200ic"
    top, side = q_e(fanuc, "light_bulb", "G1_top_aligned"), q_e(fanuc, "light_bulb", "G3_side")
    oblique = q_e(fanuc, "light_bulb", "G2_oblique")
    return pd.DataFrame(
        [
            {
                "quantity": "bulb grasp aligned with the axis: Q_e (FANUC)",
                "dissertation": cfg.dissertation.bulb_upper_grasp_q_e,
                "taskgrasp (synthetic TMS, estimated inertials)": f"{top:.4g}",
            },
            {
                "quantity": "bulb: aligned grasp needs less effort than the side grasp",
                "dissertation": "yes (Fig. 27)",
                "taskgrasp (synthetic TMS, estimated inertials)": (
                    "yes" if top < side else ("side unreachable" if np.isnan(side) else "no")
                ),
            },
            {
                "quantity": "bulb: aligned grasp needs less effort than the oblique grasp",
                "dissertation": "(not tested)",
                "taskgrasp (synthetic TMS, estimated inertials)": "yes" if top < oblique else "no",
            },
        ]
    )


if __name__ == "__main__":
    main()
