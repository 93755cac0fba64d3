"""Figures of executed grasps: slip over time, frame strips, success bars (matplotlib, Agg).

Every figure says that its numbers are SIMULATED (pybullet dynamics) and, where it shows
them, that the dissertation's are from its real Barrett hand + FANUC arm.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

__all__ = ["plot_frame_strip", "plot_slip_traces", "plot_success_bars", "pick_traces"]


def pick_traces(traces: list) -> list:
    """A success and a failure (a slip or drop with a trace) from ``traces``, if any."""
    ok = [t for t in traces if t["success"] and len(t["times"])]
    bad = [t for t in traces if t["failure"] in ("slip", "drop") and len(t["times"])]
    out = []
    if ok:
        out.append(max(ok, key=lambda t: t["times"][-1]))
    if bad:
        out.append(max(bad, key=lambda t: t["times"][-1]))
    return out


def plot_slip_traces(traces: list, *, pos_tol: float, angle_tol_deg: float, title: str = ""):
    """Slip (mm, deg) of the object in the hand over time for a few trials."""
    fig = Figure(figsize=(9.0, 3.6))
    ax_p, ax_a = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    for t in traces:
        lab = f"{t['unit']} trial {t['trial']}: " + ("success" if t["success"] else t["failure"])
        ax_p.plot(t["times"], 1e3 * np.asarray(t["position"]), label=lab)
        ax_a.plot(t["times"], np.rad2deg(t["angle"]), label=lab)
        phases = np.asarray(t["phase"])
        if "task" in phases:
            t0 = np.asarray(t["times"])[np.argmax(phases == "task")]
            for ax in (ax_p, ax_a):
                ax.axvline(t0, color="0.6", lw=0.8, ls=":")
    ax_p.axhline(1e3 * pos_tol, color="r", lw=0.8, ls="--", label="tolerance")
    ax_a.axhline(angle_tol_deg, color="r", lw=0.8, ls="--")
    ax_p.set(xlabel="time from lift start (s)", ylabel="object position slip (mm)")
    ax_a.set(xlabel="time from lift start (s)", ylabel="object rotation slip (deg)")
    ax_p.legend(fontsize=7, loc="upper left")
    fig.suptitle((title + "  " if title else "") + "SIMULATED (pybullet dynamics)", fontsize=9)
    fig.tight_layout()
    return fig


def plot_frame_strip(strips: dict, title: str = ""):
    """Rows of rendered frames: ``{row label: [(t, phase, (h, w, 3) uint8), ...]}``."""
    rows = [(k, v) for k, v in strips.items() if v]
    n = max((len(v) for _, v in rows), default=1)
    fig = Figure(figsize=(1.9 * n, 1.7 * max(len(rows), 1) + 0.3))
    for r, (label, frames) in enumerate(rows):
        for c, (t, phase, img) in enumerate(frames):
            ax = fig.add_subplot(len(rows), n, r * n + c + 1)
            ax.imshow(img)
            ax.set_xticks([]), ax.set_yticks([])
            ax.set_title(f"{phase} t={t:+.2f}s", fontsize=7)
            if c == 0:
                ax.set_ylabel(label, fontsize=7)
    fig.suptitle((title + "  " if title else "") + "SIMULATED (pybullet TinyRenderer)", fontsize=9)
    fig.tight_layout()
    return fig


def plot_success_bars(labels, ours, theirs, *, ours_label: str, theirs_label: str, title: str):
    """Grouped bars: our simulated success rates beside the dissertation's (in %)."""
    fig = Figure(figsize=(max(5.0, 0.8 * len(labels) + 2), 3.6))
    ax = fig.add_subplot(1, 1, 1)
    x = np.arange(len(labels))
    ax.bar(x - 0.2, 100 * np.asarray(ours, float), 0.4, label=ours_label)
    ax.bar(x + 0.2, 100 * np.asarray(theirs, float), 0.4, label=theirs_label, color="0.6")
    ax.set_xticks(x, labels, rotation=30, ha="right", fontsize=8)
    ax.set(ylabel="success rate (%)", ylim=(0, 105), title=title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig
