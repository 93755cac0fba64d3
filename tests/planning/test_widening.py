"""thumb_refine does not give up: widening after a coarse pass that scores nothing."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import get_object
from taskgrasp.models.objects.labels import label_object
from taskgrasp.planning.evaluate import Evaluation, Evaluator
from taskgrasp.planning.plan import PlanResult, failure_advice
from taskgrasp.planning.search import (
    WIDENING_PHASES,
    closure_residual,
    coarse_to_fine,
    more_label_batches,
    palm_gap,
    score_key,
    search_summary,
)
from taskgrasp.planning.thumb import SearchGrid
from taskgrasp.sim.contacts import Contacts


@pytest.fixture(scope="module")
def barrett():
    return HANDS["barrett"]()


@pytest.fixture(scope="module")
def box_labels():
    obj = get_object("box")
    return obj, label_object(obj, np.random.default_rng(0))


def _fc(evals):
    return [e for e in evals if e.scored and e.force_closure]


def test_successful_coarse_path_is_unchanged(barrett):
    """The case of test_coarse_to_fine_spends_fewer_evaluations...: the numbers of the
    unwidened coarse_to_fine of main (commit 2a6931a): 716 evaluations, best at evaluation
    595 with epsilon 0.30879819347952836, 257 force-closure grasps."""
    obj = get_object("cylinder")
    labels = label_object(obj, np.random.default_rng(0))
    ids = range(0, len(labels), len(labels) // 7)
    ev = Evaluator(barrett, obj, "precision")
    out = coarse_to_fine(ev, labels, SearchGrid.dissertation(), label_ids=ids)
    best = max(out, key=score_key)
    assert len(out) == ev.n_evaluations == 716
    assert best.index == 595 and best.epsilon == pytest.approx(0.30879819347952836, abs=1e-12)
    assert len(_fc(out)) == 257
    assert {e.meta["phase"] for e in out} == {"coarse", "refine"}


def test_widening_finds_force_closure_when_the_coarse_pass_scores_nothing(barrett, box_labels):
    """Barrett power on the box, label 7, a 20-degree coarse grid: none of the 56 coarse
    candidates is scored (the palm misses or the hand collides); the near misses by palm gap
    lead to force-closure power grasps (observed: the first at evaluation 61)."""
    obj, labels = box_labels
    kw = dict(label_ids=[7], coarse=4, both_directions=False)
    plain_ev = Evaluator(barrett, obj, "power")
    plain = coarse_to_fine(plain_ev, labels, SearchGrid(), widen=False, **kw)
    assert len(plain) == 56 and not any(e.scored for e in plain)
    ev = Evaluator(barrett, obj, "power")
    out = coarse_to_fine(ev, labels, SearchGrid(), **kw)
    # honest budget: one evaluation per candidate, in order
    assert ev.n_evaluations == len(out) and [e.index for e in out] == list(range(len(out)))
    # the widened search starts as the unwidened one
    assert [e.rejected for e in out[:56]] == [e.rejected for e in plain]
    np.testing.assert_allclose([e.T_object_wrist for e in out[:56]],
                               [e.T_object_wrist for e in plain])  # fmt: skip
    phases = [e.meta["phase"] for e in out]
    assert phases[:56] == ["coarse"] * 56 and phases[56] == "near_miss"
    fc = _fc(out)
    assert fc and fc[0].meta["phase"] == "near_miss" and fc[0].index == 60
    assert all(e.palm_contact for e in fc) and max(e.epsilon for e in fc) > 0.1
    # after the first force closure, ordinary refinement polishes around the best
    assert phases[-1] == "refine"
    s = search_summary(out)
    assert s["unwidened_evaluations"] == 56 and not s["unwidened_found"]
    assert s["found"] and s["first_found"] == 61 and s["evaluations"] == len(out)
    # the residual the near misses were ranked by: the palm gap of a palm_required candidate
    miss = next(e for e in out if e.rejected == "palm_required")
    tier, gap = closure_residual(miss, ev)
    assert tier == 1 and gap == pytest.approx(palm_gap(barrett, obj, miss.T_object_wrist, miss.q))
    assert gap > 0


def test_grid_fallback_spends_its_stated_budget_nearest_misses_first(barrett, box_labels):
    """With refinement and near misses switched off (refine_top=0) the grid phase runs; it
    spends at most widen_budget evaluations, in chunks, and starts in the coarse cell with the
    smallest residual."""
    obj, labels = box_labels
    ev = Evaluator(barrett, obj, "power")
    out = coarse_to_fine(ev, labels, SearchGrid(), label_ids=[7], coarse=4, both_directions=False,
                         refine_top=0, widen_budget=40, widen_chunk=16)  # fmt: skip
    grid = [e for e in out if e.meta["phase"] == "grid_fallback"]
    assert 0 < len(grid) <= 40 and ev.n_evaluations == len(out)
    coarse = [e for e in out if e.meta["phase"] == "coarse"]
    best = min(coarse, key=lambda e: closure_residual(e, ev))
    first = grid[0].meta
    # the first grid cell lies within the best coarse cell (half a coarse step = 10 degrees)
    assert abs(first["flexion"] - best.meta["flexion"]) <= np.deg2rad(10) + 1e-9
    assert abs(first["pitch"] - best.meta["pitch"]) <= np.deg2rad(10) + np.deg2rad(2.5) + 1e-9
    # no widening at all when widen=False
    ev2 = Evaluator(barrett, obj, "power")
    plain = coarse_to_fine(ev2, labels, SearchGrid(), label_ids=[7], coarse=4, widen=False,
                           both_directions=False, refine_top=0)  # fmt: skip
    assert not {e.meta["phase"] for e in plain} & set(WIDENING_PHASES)


def test_more_label_batches_are_farthest_point_ordered():
    """Labels on a line at x = 0, 0.25, .., 2.5 (exact binary fractions), label 0 tried: the
    farthest (10), then the middle (5), then the first of those 0.5 from every tried one (2),
    then (7), ..."""
    x = np.arange(11) * 0.25
    labels = SimpleNamespace(positions=np.c_[x, np.zeros(11), np.zeros(11)])
    batches = more_label_batches(labels, [0], 3)
    assert batches[0] == [10, 5, 2] and batches[1][0] == 7
    assert sorted(sum(batches, [])) == list(range(1, 11))
    assert [len(b) for b in batches] == [3, 3, 3, 1]
    assert more_label_batches(labels, range(11), 3) == []


def test_failure_advice_says_what_was_tried_and_what_to_try():
    def ev(rejected, phase):
        return Evaluation(np.eye(4), np.zeros(2), np.zeros(2), Contacts.empty(), rejected,
                          meta={"phase": phase})  # fmt: skip

    evals = [ev("palm_required", "coarse")] * 3 + [ev("initial_collision", "near_miss")] * 2
    evals += [ev("palm_required", "more_labels")] * 4 + [ev("palm_required", "grid_fallback")]
    r = PlanResult("banana", "shadow_hand", None, "power", "thumb_refine", "epsilon", [], evals,
                   1.0, config={"max_labels": 8, "budget": 2000})  # fmt: skip
    text = failure_advice(r)
    assert "in 10 evaluations" in text and "'palm_required': 8" in text
    assert "coarse 3, near_miss 2, more_labels 4, grid_fallback 1" in text
    assert "grasp_type=precision): 8 candidates" in text
    assert "max_labels=8 was given" in text and "planner=graspit_sa" in text
    grid = PlanResult("banana", "barrett_bh8_280", None, "precision", "thumb_grid", "epsilon", [],
                      [ev("degenerate", "grid")] * 2, 1.0, config={})  # fmt: skip
    text = failure_advice(grid)
    assert "widened" not in text and "every label was used" in text
    assert "grasp_type=precision" not in text
    jaw = PlanResult("mug", "parallel_jaw", None, "precision", "antipodal", "epsilon", [], [],
                     1.0, config={"budget": 100})  # fmt: skip
    text = failure_advice(jaw)
    assert "grasp_type=precision" not in text and "budget=100" in text and "85 mm" in text
