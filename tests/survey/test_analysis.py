"""Survey statistics against published worked examples and hand-computed cases."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from taskgrasp.survey.analysis import (
    agreement,
    fleiss_kappa,
    paired_test,
    position_bias,
    selection_rates,
    wilson,
)

#: Fleiss (1971)'s worked example as printed in most texts: 10 subjects, 14 raters, 5
#: categories; P-bar = 0.378, P_e = 0.213, kappa = 0.210.
FLEISS_TABLE = [
    [0, 0, 0, 0, 14],
    [0, 2, 6, 4, 2],
    [0, 0, 3, 5, 6],
    [0, 3, 9, 2, 0],
    [2, 2, 8, 1, 1],
    [7, 7, 0, 0, 0],
    [3, 2, 6, 3, 0],
    [2, 5, 3, 2, 2],
    [6, 5, 2, 1, 0],
    [0, 2, 2, 3, 7],
]


def test_fleiss_kappa_of_the_worked_example():
    assert fleiss_kappa(np.array(FLEISS_TABLE)) == pytest.approx(0.20993, abs=5e-5)


def test_fleiss_kappa_is_one_for_full_agreement_and_rejects_ragged_tables():
    assert fleiss_kappa(np.array([[5, 0], [0, 5], [5, 0]])) == pytest.approx(1.0)
    assert math.isnan(fleiss_kappa(np.array([[5, 0], [5, 0]])))  # one category: undefined
    with pytest.raises(ValueError, match="same number of raters"):
        fleiss_kappa(np.array([[5, 0], [3, 1]]))


def test_wilson_interval_is_the_closed_form():
    k, n, z = 12, 13, stats.norm.ppf(0.975)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    assert wilson(k, n) == pytest.approx((centre - half, centre + half), abs=1e-12)
    assert all(math.isnan(x) for x in wilson(0, 0))


def _responses(choices: dict) -> pd.DataFrame:
    """Rows from ``{(participant, object): {planner: (selected, position)}}``, Barrett hand."""
    rows = []
    for (participant, obj), shown in choices.items():
        for planner, (selected, position) in shown.items():
            rows.append(dict(participant=participant, hand="barrett", object=obj,
                             page=f"barrett:{obj}", grasp_id=f"{obj}-{planner}", planner=planner,
                             position=position, n_positions=2, selected=selected))  # fmt: skip
    return pd.DataFrame(rows)


def test_rates_paired_test_and_agreement_of_known_choices():
    # 4 participants x 2 objects; participant p3 prefers B on the bowl
    choices = {}
    for p in ("p0", "p1", "p2", "p3"):
        choices[(p, "mug")] = {"A": (True, 0), "B": (False, 1)}
        choices[(p, "bowl")] = {"A": (p != "p3", 1), "B": (p in ("p2", "p3"), 0)}
    df = _responses(choices)
    rates = selection_rates(df).set_index("planner")
    assert rates.loc["A", "shown"] == 8 and rates.loc["A", "selected"] == 7
    assert rates.loc["A", "pct"] == pytest.approx(87.5)
    assert rates.loc["B", "pct"] == pytest.approx(25.0)
    lo, hi = wilson(7, 8)
    assert rates.loc["A", "ci_low_pct"] == pytest.approx(100 * lo)
    assert rates.loc["A", "ci_high_pct"] == pytest.approx(100 * hi)
    per_object = selection_rates(df, per_object=True).set_index(["object", "planner"])
    assert per_object.loc[("bowl", "B"), "pct"] == pytest.approx(50.0)
    # per participant A - B: p0, p1: 100 %; p2: 50 %; p3: 0 -> Wilcoxon on [100, 100, 50]
    test = paired_test(df, "A", "B").iloc[0]
    assert test["participants"] == 4 and test["nonzero"] == 3
    assert test["mean_difference_pct"] == pytest.approx(62.5)
    expected = stats.wilcoxon([100.0, 100.0, 50.0])
    assert test["p_value"] == pytest.approx(expected.pvalue)
    # kappa over the 4 grasps, 4 raters each: counts (selected, not) per grasp
    counts = np.array([[4, 0], [0, 4], [3, 1], [2, 2]])
    assert agreement(df).iloc[0]["kappa"] == pytest.approx(fleiss_kappa(counts))


def test_paired_test_without_differences_gives_no_p_value():
    choices = {(p, "mug"): {"A": (True, 0), "B": (True, 1)} for p in ("p0", "p1")}
    test = paired_test(_responses(choices), "A", "B").iloc[0]
    assert test["nonzero"] == 0 and math.isnan(test["p_value"])


def test_position_bias_counts_by_display_position_and_tests_independence():
    choices = {}
    for k in range(6):  # whatever is shown first is selected; the second never
        first, second = ("A", "B") if k % 2 else ("B", "A")
        choices[(f"p{k}", "mug")] = {first: (True, 0), second: (False, 1)}
    rates, tests = position_bias(_responses(choices))
    assert list(rates["pct"]) == [100.0, 0.0]
    expected = stats.chi2_contingency([[6, 0], [0, 6]], correction=False)
    assert tests.iloc[0]["chi2"] == pytest.approx(expected.statistic)
    assert tests.iloc[0]["p_value"] == pytest.approx(expected.pvalue)
    # and no planner preference at all: A and B were each selected 3 times out of 6
    assert set(selection_rates(_responses(choices))["pct"]) == {50.0}
