"""Re-scoring the planner's finalists with a finer friction cone (issue #13 item 6).

Three-finger grasps of a sphere (radius 0.04 m, COM at the origin). Whether a ranking flip is
real is decided independently of the code under test: the pyramid of cones.py is inscribed in
the friction cone, so a pyramid with coefficient ``mu / cos(pi / m)`` circumscribes it and
``eps(inscribed 32) <= eps(true cone) <= eps(circumscribed 32)``.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from taskgrasp.planning import Evaluation, PlanningInputError, TaskWrenches
from taskgrasp.planning.finalists import rank_changes, rescore, rescore_finalists
from taskgrasp.sim.contacts import Contacts
from taskgrasp.wrench import GraspWrenchSpace, coverage_curve

MU, R, L = 0.9, 0.04, 0.04
SPHERE = SimpleNamespace(characteristic_length=L)

# Contact directions from the centre (found by a seeded search, then rounded): A beats B with
# 8-edge pyramids, B beats A with 16 edges, and B is truly better (sandwich below).
A = [[0.512, -0.473, -0.649], [0.388, 0.875, 0.184], [-0.656, -0.348, 0.842]]
B = [[0.774, 0.774, 0.322], [0.236, -0.347, -1.069], [-0.971, -0.115, 0.366]]
WEAK = [[1.0, 0.0, 0.0], [-0.5, 0.85, 0.0], [-0.3, -0.6, 0.75]]  # eps 0.29 (8 edges) vs 0.39
POOR = [[1.0, 0.0, 0.5], [0.2, 1.0, 0.3], [-0.2, -0.6, 0.8]]  # all in the upper half: 0.04


def _contacts(dirs) -> Contacts:
    d = np.asarray(dirs, float)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    k = len(d)
    return Contacts(R * d, -d, np.zeros(k), tuple(f"link{i}" for i in range(k)),
                    np.zeros(k, bool), np.ones(k, bool))  # fmt: skip


def _eps(dirs, m, mu=MU) -> float:
    c = _contacts(dirs)
    return GraspWrenchSpace.from_contacts(c.points, c.normals, char_length=L, mu=mu, m=m).epsilon


def _planned(dirs_list, task=None) -> list[Evaluation]:
    """Candidates scored as the planner scores them (8 edges, mu 0.9)."""
    out = []
    for i, dirs in enumerate(dirs_list):
        raw = Evaluation(np.eye(4), np.zeros(4), np.zeros(4), _contacts(dirs), None, index=i,
                         meta={"label": i})  # fmt: skip
        e = rescore(raw, L, m=8, mu=MU, task=task)
        e.meta.pop("cone")
        out.append(e)
    return out


def test_the_constructed_flip_is_real():
    assert _eps(A, 8) > _eps(B, 8) > 0  # the planner's pyramid prefers A
    assert _eps(A, 16) < _eps(B, 16)
    # A's true epsilon is below its circumscribed bound, B's above its inscribed one
    assert _eps(A, 32, MU / np.cos(np.pi / 32)) < _eps(B, 32)


def test_finer_cone_reranks_the_finalists_without_touching_the_inputs():
    cands = _planned([WEAK, A, POOR, B])
    before = [(e.epsilon, e.volume, dict(e.meta)) for e in cands]
    out = rescore_finalists(cands, SPHERE, top=3, m=16, mu=MU)
    assert [e.index for e in out] == [3, 1, 0]  # B, A, WEAK; POOR is not a finalist
    np.testing.assert_array_equal(rank_changes(out), [1, 0, 2])
    for e in out:
        c = e.contacts
        gws = GraspWrenchSpace.from_contacts(c.points, c.normals, char_length=L, mu=MU, m=16)
        assert e.epsilon == gws.epsilon and e.volume == gws.volume and e.force_closure
        assert e.meta["cone"]["m"] == 16 and e.meta["label"] == e.index
        assert e.meta["cone"]["epsilon_before"] == cands[e.index].epsilon
        assert e.epsilon >= cands[e.index].epsilon  # 16 edges contain the 8 (phase 0)
        assert e is not cands[e.index]
    assert [(e.epsilon, e.volume, e.meta) for e in cands] == before
    assert np.isnan(out[0].coverage) and np.isnan(out[0].k_min)  # no task, as the Evaluator


def test_nothing_changes_when_the_gaps_exceed_the_discretisation():
    cands = _planned([POOR, A, WEAK])
    out = rescore_finalists(cands, SPHERE, top=10, m=16)
    assert [e.index for e in out] == [1, 2, 0]  # the planner's own epsilon order
    np.testing.assert_array_equal(rank_changes(out), [0, 1, 2])
    assert [e.index for e in rescore_finalists(cands, SPHERE, top=1, m=32)] == [1]


def test_coverage_ranking_is_redone_with_the_finer_cone():
    # task wrenches the grasp must supply: a downward push and small torques (N, torque / L)
    rng = np.random.default_rng(4)
    w = np.column_stack([rng.normal(0, 0.3, (60, 2)), rng.normal(-1.5, 0.3, 60),
                         rng.normal(0, 0.2, (60, 3))])  # fmt: skip
    task = TaskWrenches("push", w, k0=4.0)
    cands = _planned([A, B, WEAK], task=task)
    out = rescore_finalists(cands, SPHERE, top=3, m=16, task=task)
    assert out[0].meta["cone"]["coverage_before"] == cands[out[0].index].coverage
    for e in out:
        c = e.contacts
        gws = GraspWrenchSpace.from_contacts(c.points, c.normals, char_length=L, mu=MU, m=16)
        curve = coverage_curve(gws, w)
        assert e.coverage == curve(4.0) and e.k_min == curve.k_min
        old = cands[e.index]
        assert e.coverage >= old.coverage and e.k_min <= old.k_min  # a larger GWS
    key = [(-e.coverage, e.k_min, -e.epsilon) for e in out]
    assert key == sorted(key)  # select.rank's coverage order: Q, then k_min, then epsilon


def test_unscored_and_open_candidates_are_left_out():
    cands = _planned([A, B])
    rejected = Evaluation(np.eye(4), np.zeros(4), np.zeros(4), Contacts.empty(), "no_contact")
    weak = _planned([POOR])[0]
    weak.force_closure, weak.epsilon = False, -0.1
    out = rescore_finalists([rejected, *cands, weak], SPHERE, top=5, m=16)
    assert [e.index for e in out] == [1, 0]
    assert rescore_finalists([rejected], SPHERE) == []


def test_bad_requests_are_clear_errors():
    cands = _planned([A, B])
    with pytest.raises(PlanningInputError, match="weighted/serial need the motion effort"):
        rescore_finalists(cands, SPHERE, rank="weighted")
    with pytest.raises(PlanningInputError, match="needs task=TaskWrenches"):
        rescore_finalists(cands, SPHERE, rank="coverage")
    with pytest.raises(PlanningInputError, match="top must be >= 1"):
        rescore_finalists(cands, SPHERE, top=0)
    with pytest.raises(PlanningInputError, match="ObjectModel"):
        rescore_finalists(cands, 0.04)
    rejected = Evaluation(np.eye(4), np.zeros(4), np.zeros(4), Contacts.empty(), "degenerate")
    with pytest.raises(PlanningInputError, match="was rejected"):
        rescore(rejected, L)
