"""Figures of grasp-type recognition: per-type rates (Fig. 43), LPP embedding (Fig. 33), confusion.

Figures are built with :class:`matplotlib.figure.Figure` directly (no pyplot state).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

__all__ = ["plot_confusions", "plot_embedding_3d", "plot_per_type_rates"]


def _source_suffix(source_label: str) -> str:
    return f" ({source_label.upper()} data)" if source_label else ""


def plot_per_type_rates(
    per_type: Mapping[str, pd.DataFrame], title: str = "", source_label: str = ""
) -> Figure:
    """Grouped bars of the recognition rate per grasp type, one bar per method (Fig. 43).

    Parameters
    ----------
    per_type : mapping of method name -> DataFrame
        Index: grasp type; columns ``rate``, ``ci_low``, ``ci_high`` (0..1), as
        :meth:`~taskgrasp.recognition.protocols.CVResult.per_type` returns.
    title : str
    source_label : str
        e.g. "synthetic"; shown in the title.

    Returns
    -------
    matplotlib.figure.Figure
        x: grasp type, y: recognition rate (%) with Wilson 95 % intervals as error bars.
    """
    methods = list(per_type)
    classes = list(per_type[methods[0]].index)
    fig = Figure(figsize=(max(8.0, 0.75 * len(classes) + 2), 4.2), layout="constrained")
    ax = fig.subplots()
    width = 0.8 / max(len(methods), 1)
    x = np.arange(len(classes))
    for i, method in enumerate(methods):
        frame = per_type[method].reindex(classes)
        rate = 100 * frame["rate"].to_numpy(dtype=float)
        err = np.clip(
            np.vstack(
                [
                    rate - 100 * frame["ci_low"].to_numpy(dtype=float),
                    100 * frame["ci_high"].to_numpy(dtype=float) - rate,
                ]
            ),
            0.0,
            None,
        )  # rounding can put a bound a hair inside the rate
        ax.bar(x + (i - (len(methods) - 1) / 2) * width, rate, width, label=method, yerr=err,
               capsize=2, error_kw={"linewidth": 0.8})  # fmt: skip
    ax.set_xticks(x, [c.replace("_", " ") for c in classes], rotation=40, ha="right")
    ax.set_ylabel("recognition rate (%)")
    ax.set_ylim(0, 105)
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title((title or "Recognition rate per grasp type") + _source_suffix(source_label))
    return fig


def plot_embedding_3d(
    trajectories: Sequence[np.ndarray],
    labels: Sequence[str],
    source_label: str = "",
    max_per_class: int | None = None,
) -> Figure:
    """3-D LPP embedding of trajectories, one colour per grasp type (Fig. 33).

    Parameters
    ----------
    trajectories : sequence of numpy.ndarray, each (n_i, >= 3)
        Projected trajectories (the first three components are drawn).
    labels : sequence of str, length N
    source_label : str
    max_per_class : int, optional
        Draw at most this many trajectories per class (evenly spread; deterministic).
    """
    labels = np.asarray(labels)
    classes = list(dict.fromkeys(sorted(labels)))
    fig = Figure(figsize=(8.5, 7.0), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    handles = []
    cmap = [f"C{i % 10}" for i in range(len(classes))]
    styles = ["-", "--", ":"]
    for ci, label in enumerate(classes):
        members = np.flatnonzero(labels == label)
        if max_per_class is not None and len(members) > max_per_class:
            members = members[np.linspace(0, len(members) - 1, max_per_class).round().astype(int)]
        style = styles[(ci // 10) % len(styles)]
        for i in members:
            z = np.asarray(trajectories[i])
            ax.plot(z[:, 0], z[:, 1], z[:, 2], color=cmap[ci], linestyle=style, linewidth=0.6,
                    alpha=0.7)  # fmt: skip
        handles.append(Line2D([], [], color=cmap[ci], linestyle=style, label=label))
    ax.set_xlabel("LPP 1")
    ax.set_ylabel("LPP 2")
    ax.set_zlabel("LPP 3")
    ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_title("Trajectories in the 3-D LPP space" + _source_suffix(source_label))
    return fig


def plot_confusions(
    confusions: Mapping[str, pd.DataFrame], source_label: str = "", ncols: int = 2
) -> Figure:
    """Row-normalised confusion matrices (true class rows, predicted columns), one per panel.

    Parameters
    ----------
    confusions : mapping of panel title -> DataFrame of counts (square, same labels)
    source_label : str
    ncols : int
    """
    names = list(confusions)
    nrows = -(-len(names) // ncols)
    fig = Figure(figsize=(5.2 * ncols, 4.8 * nrows), layout="constrained")
    axes = np.atleast_1d(fig.subplots(nrows, ncols, squeeze=False).ravel())
    image = None
    for ax, name in zip(axes, names, strict=False):
        counts = confusions[name]
        total = counts.sum(axis=1).to_numpy(dtype=float)[:, None]
        rates = np.divide(counts.to_numpy(dtype=float), total, where=total > 0,
                          out=np.zeros(counts.shape))  # fmt: skip
        image = ax.imshow(rates, vmin=0, vmax=1, cmap="Blues")
        ticks = [str(c).replace("_", " ") for c in counts.columns]
        ax.set_xticks(range(len(ticks)), ticks, rotation=60, ha="right", fontsize=7)
        ax.set_yticks(range(len(ticks)), [str(c).replace("_", " ") for c in counts.index],
                      fontsize=7)  # fmt: skip
        ax.set_xlabel("predicted")
        ax.set_ylabel("true")
        ax.set_title(name, fontsize=9)
    for ax in axes[len(names) :]:
        ax.set_visible(False)
    if image is not None:
        fig.colorbar(image, ax=axes[: len(names)].tolist(), shrink=0.6, label="rate")
    fig.suptitle("Confusion matrices" + _source_suffix(source_label))
    return fig
