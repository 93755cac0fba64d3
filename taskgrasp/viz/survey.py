"""Figures of a preference survey: selection rates per object, like the dissertation's Figs. 46-47.

Built with :class:`matplotlib.figure.Figure` directly (no pyplot state).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

__all__ = ["plot_selection_rates"]


def plot_selection_rates(
    per_object: pd.DataFrame, first: str, second: str, *, title: str = ""
) -> Figure:
    """Per hand, grouped bars per object: the % of shown grasps of ``first`` and ``second``
    that were selected, with Wilson 95 % intervals as error bars.

    Parameters
    ----------
    per_object : DataFrame
        :func:`taskgrasp.survey.analysis.selection_rates` with ``per_object=True``.
    first, second : str
        The planners, drawn left and right in each object's pair.
    title : str
        Figure title (say where the responses come from, e.g. SYNTHETIC scripted raters).
    """
    hands = sorted(per_object["hand"].unique())
    fig = Figure(figsize=(max(6.0, 0.55 * per_object["object"].nunique() + 2), 3.2 * len(hands)))
    for i, hand in enumerate(hands):
        ax = fig.add_subplot(len(hands), 1, i + 1)
        h = per_object[per_object["hand"] == hand]
        objects = sorted(h["object"].unique())
        x = np.arange(len(objects))
        for offset, planner, colour in ((-0.2, first, "tab:blue"), (0.2, second, "tab:orange")):
            r = h[h["planner"] == planner].set_index("object").reindex(objects)
            err = np.vstack([r["pct"] - r["ci_low_pct"], r["ci_high_pct"] - r["pct"]])
            ax.bar(x + offset, r["pct"], width=0.4, color=colour, label=planner, yerr=err,
                   capsize=2, error_kw={"linewidth": 0.8})  # fmt: skip
        ax.set_xticks(x, objects, rotation=35, ha="right", fontsize=8)
        ax.set_ylim(0, 105)
        ax.set_ylabel("% of shown grasps selected")
        ax.set_title(hand, fontsize=10)
        ax.legend(fontsize=8, loc="upper right")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig
