"""Every plan key with a range is refused before the search, in one line naming key and fix."""

import math

import pytest

from taskgrasp.planning import PlanningInputError, plan
from taskgrasp.planning.request import RANGES, check_values

BAD = {
    "top_n": 0, "n_jobs": -1, "budget": 2.5, "effort_top": 0, "finalist_top": 0,
    "max_labels": 0, "twc_samples": 0, "seed": -1, "m": 2, "finalist_m": 2, "mu": 0.0,
    "f_max": -1.0, "weight": 1.5, "threshold": -0.1, "rank": "eps",
    "both_directions": "yes", "progress": 1,
}  # fmt: skip


def test_every_ranged_key_has_a_bad_case():
    assert set(BAD) == set(RANGES)


@pytest.mark.parametrize("key", sorted(BAD))
def test_a_bad_value_names_its_key_and_an_example(key):
    with pytest.raises(PlanningInputError) as err:
        check_values("t", {key: BAD[key]})
    text = str(err.value)
    assert text.startswith(f"{key}: expected ") and f"(e.g. {key}=" in text and "\n" not in text


def test_good_values_and_none_pass():
    check_values("t", {"top_n": 1, "mu": 0.5, "f_max": math.inf, "weight": 0.0,
                       "max_labels": None, "finalist_m": None, "rank": "serial"})  # fmt: skip


def test_nan_and_booleans_are_not_numbers():
    for key, value in (("mu", math.nan), ("top_n", True), ("weight", math.nan)):
        with pytest.raises(PlanningInputError, match=key):
            check_values("t", {key: value})


@pytest.mark.parametrize("rank", ["coverage", "weighted", "serial"])
def test_task_rankings_need_a_task(rank):
    with pytest.raises(PlanningInputError, match=f"rank={rank} needs a task"):
        check_values(None, {"rank": rank})


def test_plan_refuses_before_loading_anything(tmp_path):
    # an empty store: a search would need the labels dataset; the check comes first
    with pytest.raises(PlanningInputError, match="rank: expected one of"):
        plan("mug", "barrett", rank="eps", store=tmp_path)
