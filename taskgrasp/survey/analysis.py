"""Statistics of a preference survey (dissertation Figs. 46-47) from ``survey_responses`` rows.

All functions take the responses as a pandas DataFrame with the ``survey_responses`` columns
(one row per participant x page x grasp shown) and return DataFrames:

- :func:`selection_rates`: per hand x planner (and per object) the share of shown grasps that
  were selected, with Wilson 95 % intervals. With one grasp per planner and page this is the
  dissertation's "on average, 92.31 % selected the grasps resulting from our approach" (the
  mean over objects of the share of participants who chose that planner's grasp). The interval
  treats every shown grasp as independent, which answers from one participant are not: it is
  narrower than a participant-level one (the paired test below is per participant).
- :func:`paired_test`: per hand, each participant's selection rate of one planner minus the
  other's, tested with the Wilcoxon signed-rank test (two-sided; zero differences dropped, as
  in Wilcoxon's original test).
- :func:`fleiss_kappa` / :func:`agreement`: Fleiss' kappa of the participants' select / not
  select choices over the grasps of a hand (participants who answered every page).
- :func:`position_bias`: selection rate by display position, with a chi-square test of
  independence of position and choice.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

__all__ = [
    "DISSERTATION_PCT",
    "agreement",
    "fleiss_kappa",
    "paired_test",
    "position_bias",
    "selection_rates",
    "wilson",
]

#: Dissertation 6.4.2 (Figs. 46-47): % of the 13 participants' choices per hand, (its
#: thumb-constrained planner, GraspIt!). A reference beside results, never a target.
DISSERTATION_PCT = {"barrett": (92.31, 5.77), "shadow": (85.77, 10.38)}


def wilson(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a proportion ``k / n`` (NaNs when ``n`` is 0)."""
    if n == 0:
        return (np.nan, np.nan)
    ci = stats.binomtest(int(k), int(n)).proportion_ci(confidence, method="wilson")
    return (float(ci.low), float(ci.high))


def _rates(df: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    g = df.groupby(keys, sort=True)["selected"]
    out = pd.DataFrame({"shown": g.size(), "selected": g.sum().astype(int)}).reset_index()
    out["pct"] = 100.0 * out["selected"] / out["shown"]
    ci = [wilson(k, n) for k, n in zip(out["selected"], out["shown"], strict=True)]
    out["ci_low_pct"] = [100.0 * lo for lo, _ in ci]
    out["ci_high_pct"] = [100.0 * hi for _, hi in ci]
    return out


def selection_rates(df: pd.DataFrame, *, per_object: bool = False) -> pd.DataFrame:
    """Share of shown grasps selected, per hand x planner (x object), with Wilson 95 % CIs.

    Returns
    -------
    DataFrame
        ``hand, [object,] planner, shown, selected, pct, ci_low_pct, ci_high_pct``.
    """
    keys = ["hand", "object", "planner"] if per_object else ["hand", "planner"]
    return _rates(df, keys)


def paired_test(df: pd.DataFrame, first: str, second: str) -> pd.DataFrame:
    """Per hand: participants' selection rate of ``first`` minus ``second``, Wilcoxon test.

    Returns
    -------
    DataFrame
        ``hand, first, second, participants, mean_first_pct, mean_second_pct,
        mean_difference_pct, nonzero, statistic, p_value`` (p is NaN when every difference is
        zero or fewer than one participant answered both).
    """
    rows = []
    for hand, h in df.groupby("hand", sort=True):
        rate = h.pivot_table(index="participant", columns="planner", values="selected",
                             aggfunc="mean")  # fmt: skip
        if first not in rate or second not in rate:
            continue
        rate = rate[[first, second]].dropna()
        d = 100.0 * (rate[first] - rate[second]).to_numpy()
        nonzero = int(np.count_nonzero(d))
        if nonzero:
            res = stats.wilcoxon(d, zero_method="wilcox", alternative="two-sided")
            stat, p = float(res.statistic), float(res.pvalue)
        else:
            stat = p = np.nan
        rows.append(dict(hand=hand, first=first, second=second, participants=len(d),
                         mean_first_pct=100.0 * float(rate[first].mean()),
                         mean_second_pct=100.0 * float(rate[second].mean()),
                         mean_difference_pct=float(d.mean()) if len(d) else np.nan,
                         nonzero=nonzero, statistic=stat, p_value=p))  # fmt: skip
    return pd.DataFrame(rows)


def fleiss_kappa(counts: np.ndarray) -> float:
    """Fleiss' kappa of an (items, categories) table of how many raters chose each category.

    Every row must sum to the same number of raters n >= 2. Returns NaN when the expected
    agreement is 1 (every rating in one category: kappa is undefined).
    """
    counts = np.asarray(counts, float)
    n = counts.sum(axis=1)
    if counts.ndim != 2 or len(counts) == 0 or not np.all(n == n[0]) or n[0] < 2:
        raise ValueError(
            "fleiss_kappa needs an (items, categories) table whose rows all sum to the same "
            f"number of raters >= 2; got row sums {sorted(set(n.tolist()))}"
        )
    n = n[0]
    p_cat = counts.sum(axis=0) / counts.sum()
    p_item = ((counts**2).sum(axis=1) - n) / (n * (n - 1))
    p_bar, p_e = p_item.mean(), float((p_cat**2).sum())
    return float((p_bar - p_e) / (1.0 - p_e)) if p_e < 1.0 else np.nan


def agreement(df: pd.DataFrame) -> pd.DataFrame:
    """Fleiss' kappa per hand over its grasps, from participants who answered every page.

    Returns
    -------
    DataFrame
        ``hand, participants, grasps, kappa``.
    """
    rows = []
    pages = df.groupby("participant")["page"].nunique()
    complete = pages.index[pages == df["page"].nunique()]
    for hand, h in df[df["participant"].isin(complete)].groupby("hand", sort=True):
        sel = h.groupby("grasp_id")["selected"].agg(["sum", "size"])
        raters = int(sel["size"].max()) if len(sel) else 0
        if raters < 2:
            rows.append(dict(hand=hand, participants=raters, grasps=len(sel), kappa=np.nan))
            continue
        counts = np.column_stack([sel["sum"], sel["size"] - sel["sum"]])
        rows.append(dict(hand=hand, participants=raters, grasps=len(sel),
                         kappa=fleiss_kappa(counts)))  # fmt: skip
    return pd.DataFrame(rows)


def position_bias(df: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Selection rate by display position (0 = first shown), per hand, and a chi-square test.

    Returns
    -------
    rates : DataFrame
        ``hand, position, shown, selected, pct, ci_low_pct, ci_high_pct``.
    tests : DataFrame
        ``hand, chi2, dof, p_value`` of independence of position and choice (NaN when a
        position or a choice never occurs).
    """
    rates = _rates(df, ["hand", "position"])
    tests = []
    for hand, h in rates.groupby("hand", sort=True):
        table = np.column_stack([h["selected"], h["shown"] - h["selected"]])
        if len(table) < 2 or (table.sum(axis=0) == 0).any():
            tests.append(dict(hand=hand, chi2=np.nan, dof=np.nan, p_value=np.nan))
            continue
        res = stats.chi2_contingency(table, correction=False)
        tests.append(dict(hand=hand, chi2=float(res.statistic), dof=int(res.dof),
                          p_value=float(res.pvalue)))  # fmt: skip
    return rates, pd.DataFrame(tests)
