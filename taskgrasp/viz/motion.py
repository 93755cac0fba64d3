"""Figures of the task motion effort criterion (dissertation Figs. 26, 29-31 style).

Built with :class:`matplotlib.figure.Figure` directly (no pyplot state); save with
``fig.savefig(path)``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

__all__ = ["plot_effort_bars", "plot_grasp_motions", "plot_pareto"]

_JOINT_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def plot_effort_bars(table: pd.DataFrame, *, source_label: str = "synthetic") -> Figure:
    """Q_e per task and grasp, one panel per arm (log scale); unreachable grasps are marked.

    Parameters
    ----------
    table : DataFrame
        Columns ``arm, task, grasp, feasible, q_e``.
    source_label : str
        Shown in the title (e.g. ``"synthetic"`` task motions).
    """
    arms = list(dict.fromkeys(table["arm"]))
    fig = Figure(figsize=(5.5 * len(arms), 4.2), layout="constrained")
    axes = fig.subplots(1, len(arms), squeeze=False)[0]
    for ax, arm in zip(axes, arms, strict=True):
        sub = table[table["arm"] == arm]
        tasks = list(dict.fromkeys(sub["task"]))
        width = 0.8 / max(sub.groupby("task").size().max(), 1)
        finite = sub["q_e"][np.isfinite(sub["q_e"])]
        floor = finite.min() / 3 if len(finite) else 1.0
        ticks, tick_labels = [], []
        for i, task in enumerate(tasks):
            rows = sub[sub["task"] == task].reset_index(drop=True)
            for j, row in rows.iterrows():
                x = i - 0.4 + width * (j + 0.5)
                ticks.append(x)
                tick_labels.append(
                    f"{row['grasp'].split('_')[0]}\n{task}"
                    if j == 0
                    else row["grasp"].split("_")[0]
                )
                if row["feasible"] and np.isfinite(row["q_e"]):
                    ax.bar(x, row["q_e"], width * 0.9, color=f"C{j}")
                    ax.text(
                        x, row["q_e"], f"{row['q_e']:.3g}", ha="center", va="bottom", fontsize=7
                    )
                else:
                    ax.bar(x, floor, width * 0.9, color="none", edgecolor="grey", hatch="//")
                    ax.text(
                        x,
                        floor,
                        "unreachable",
                        rotation=90,
                        ha="center",
                        va="bottom",
                        fontsize=7,
                        color="grey",
                    )
        ax.set_xticks(ticks, tick_labels, fontsize=7)
        ax.set_yscale("log")
        ax.set_ylabel(r"$Q_e = \int \tau^T W \tau\, dt$  [N$^2$m$^2$s]")
        ax.set_title(f"{arm}")
    fig.suptitle(f"Task motion effort per grasp ({source_label.upper()} task motions)")
    return fig


def plot_grasp_motions(
    task: str,
    arm: str,
    motions: Mapping[str, Mapping[str, np.ndarray]],
    *,
    source_label: str = "synthetic",
) -> Figure:
    """Wrist path, joint angles and joint torques of the best branch, one row per grasp.

    Parameters
    ----------
    task, arm : str
    motions : mapping grasp name -> dict
        With ``times (N,)``, ``wrist (N, 3)`` (flange positions in the arm base frame, m),
        ``q (N, 6)`` rad and ``tau (N, 6)`` N m of the best branch, plus ``label`` and ``q_e``;
        an infeasible grasp has ``reason`` instead.
    """
    names = list(motions)
    fig = Figure(figsize=(13, 2.6 * len(names) + 0.6), layout="constrained")
    axes = fig.subplots(len(names), 3, squeeze=False)
    for row, name in zip(axes, names, strict=True):
        m = motions[name]
        if "q" not in m:
            for ax in row:
                ax.set_axis_off()
            first = m.get("reason", "").removeprefix("no feasible branch: ").split(";")
            lines = "\n".join(part.strip() for part in first[:4])
            text = row[1].text(
                0.5,
                0.5,
                f"{name}: INFEASIBLE (no branch tracks the motion)\n{lines}\n...",
                ha="center",
                va="center",
                fontsize=7,
            )
            text.set_in_layout(False)
            continue
        t = m["times"]
        for k, axis_name in enumerate("xyz"):
            row[0].plot(t, m["wrist"][:, k] - m["wrist"][0, k], label=axis_name)
        row[0].set_ylabel(f"{name}\nflange - start [m]")
        row[0].legend(fontsize=7, loc="best")
        for j in range(6):
            row[1].plot(t, np.rad2deg(m["q"][:, j]), color=_JOINT_COLOURS[j], label=f"q{j + 1}")
            row[2].plot(t, m["tau"][:, j], color=_JOINT_COLOURS[j], label=f"tau{j + 1}")
        row[1].set_ylabel("joint angle [deg]")
        row[2].set_ylabel("joint torque [N m]")
        row[1].set_title(f"branch {m['label']}", fontsize=9)
        row[2].set_title(f"Q_e = {m['q_e']:.4g}", fontsize=9)
        row[1].legend(fontsize=6, ncol=3, loc="best")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(
        f"{task} on {arm}: wrist, joint and torque trajectories ({source_label.upper()} "
        "task motion)"
    )
    return fig


def plot_pareto(
    q_w: Sequence[float], q_e: Sequence[float], names: Sequence[str], front: Sequence[bool]
) -> Figure:
    """Scatter of (Q_w, Q_e) with the Pareto front (max Q_w, min Q_e) highlighted."""
    q_w, q_e, front = np.asarray(q_w, float), np.asarray(q_e, float), np.asarray(front, bool)
    fig = Figure(figsize=(5, 4), layout="constrained")
    ax = fig.subplots()
    ax.scatter(q_w[~front], q_e[~front], color="grey", label="dominated")
    ax.scatter(q_w[front], q_e[front], color="tab:red", label="Pareto front")
    for x, y, name in zip(q_w, q_e, names, strict=True):
        ax.annotate(name, (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("task wrench coverage Q_w")
    ax.set_ylabel("motion effort Q_e")
    ax.legend(fontsize=8)
    return fig
