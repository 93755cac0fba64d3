"""The GraspIt!-style annealer: Metropolis rule, schedule, budget accounting, determinism and
that it finds force-closure grasps better than random candidates with the same budget."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import get_object
from taskgrasp.planning.annealing import (
    acceptance_probability,
    anneal,
    anneal_space,
    contact_energy,
    default_restarts,
    metropolis_accept,
    posture_space,
    random_search,
    step_scale,
    temperature,
)
from taskgrasp.planning.evaluate import Evaluator
from taskgrasp.planning.thumb import PlanningInputError


@pytest.fixture(scope="module")
def barrett():
    return HANDS["barrett"]()


@pytest.fixture(scope="module")
def objects():
    return {n: get_object(n) for n in ("sphere", "box")}


def best_epsilon(evaluations) -> float:
    """Best force-closure epsilon, -1 when none is force closure."""
    return max((e.epsilon for e in evaluations if e.force_closure), default=-1.0)


# ---------------------------------------------------------------------------- pure rules
def test_metropolis_analytic():
    assert acceptance_probability(1.0, 0.5, 0.1) == 1.0  # downhill
    assert acceptance_probability(0.3, 0.3, 0.0) == 1.0  # equal energy, even at T = 0
    assert acceptance_probability(0.0, 1.0, 0.5) == pytest.approx(math.exp(-2.0))
    assert acceptance_probability(-0.2, 0.1, 0.3) == pytest.approx(math.exp(-1.0))
    assert acceptance_probability(0.0, 1e-9, 0.0) == 0.0  # uphill at T = 0
    p = math.exp(-2.0)
    assert metropolis_accept(0.0, 1.0, 0.5, p - 1e-9)
    assert not metropolis_accept(0.0, 1.0, 0.5, p + 1e-9)
    assert metropolis_accept(1.0, 0.0, 1e-12, 0.999999)
    with pytest.raises(PlanningInputError, match="temperature >= 0"):
        acceptance_probability(0.0, 1.0, -1.0)
    with pytest.raises(PlanningInputError, match="finite energies"):
        acceptance_probability(float("nan"), 1.0, 1.0)


def test_schedule_is_exponential():
    t0, c, n = 0.1, 7.0, 11
    T = np.array([temperature(k, n, t0, c) for k in range(n)])
    assert T[0] == pytest.approx(t0)
    assert T[-1] == pytest.approx(t0 * math.exp(-c))
    assert np.allclose(T[1:] / T[:-1], math.exp(-c / (n - 1)))  # constant cooling ratio
    assert temperature(0, 1, t0, c) == t0
    s = [step_scale(t, t0, 3.0) for t in T]
    assert s[0] == 1.0 and s[-1] == pytest.approx(math.exp(-c / 3))
    assert np.all(np.diff(s) < 0)


def test_posture_spaces(barrett):
    ps = posture_space(barrett)
    assert ps.names == ("spread", "flexion")
    q = ps.posture([0.4, 0.9])
    c = barrett.extra["coupling"]
    for k in (1, 2, 3):
        assert q[barrett.joint_index(f"f{k}_proximal")] == pytest.approx(0.9)
        assert q[barrett.joint_index(f"f{k}_distal")] == pytest.approx(0.9 * c)
    assert q[barrett.joint_index("f1_spread")] == q[barrett.joint_index("f2_spread")] == 0.4
    assert ps.upper[1] == pytest.approx(0.5 * barrett.extra["flex_motor_max"])

    shadow = HANDS["shadow"]()
    ss = posture_space(shadow)
    E, o = np.asarray(shadow.eigengrasps), np.asarray(shadow.eigengrasp_origin)
    # abduction eigengrasp: +-0.349 rad limits over 1/sqrt(3) entries
    assert ss.lower[1] == pytest.approx(-0.349 * math.sqrt(3), rel=1e-3)
    assert ss.upper[1] == pytest.approx(0.349 * math.sqrt(3), rel=1e-3)
    for a in (ss.lower, ss.upper, 0.5 * (ss.lower + ss.upper)):
        raw = o + a @ E  # inside the bounds no joint is clipped
        assert np.all(raw >= shadow.lower - 1e-9) and np.all(raw <= shadow.upper + 1e-9)
        assert np.allclose(ss.posture(a), raw)


# ---------------------------------------------------------------------------- energy
def test_contact_energy_far_and_approaching(barrett, objects):
    from taskgrasp.sim.autograsp import wrist_from_palm

    obj = objects["sphere"]
    L = obj.characteristic_length
    q = barrett.zero()

    def facing(distance):
        T_palm = np.eye(4)  # palm z toward the object: palm at +x looking along -x
        T_palm[:3, :3] = np.array([[0, 0, -1], [0, 1, 0], [1, 0, 0.0]])
        T_palm[:3, 3] = [distance, 0, 0]
        return wrist_from_palm(barrett, T_palm, q)

    # every gap beyond the query range (2 L + 5 cm) and the palm facing the object: exactly
    # the clipped mean gap, no overlap and no misalignment term
    assert contact_energy(barrett, obj, facing(1.0), q) == pytest.approx((2 * L + 0.05) / L)
    # the palm facing away adds the full alignment weight
    away = facing(1.0) @ np.diag([-1.0, 1.0, -1.0, 1.0])
    from taskgrasp.planning.annealing import W_ALIGN

    assert contact_energy(barrett, obj, away, q) == pytest.approx((2 * L + 0.05) / L + W_ALIGN)
    # closer (fingers still outside) -> lower energy
    e = [contact_energy(barrett, obj, facing(d), q) for d in (0.15, 0.12, 0.09)]
    assert e[0] > e[1] > e[2] > 0


# ---------------------------------------------------------------------------- budget & seeds
def test_budget_accounting_and_meta(barrett, objects):
    ev = Evaluator(barrett, objects["sphere"], None)
    calls = []
    out = anneal(ev, budget=37, seed=3, restarts=2, progress=calls.append)
    assert ev.n_evaluations == 37 and len(out) == 37 and len(calls) == 37
    assert [e.index for e in out] == list(range(37))
    assert [e.meta["step"] for e in out] == list(range(37))
    chains = [e.meta["chain"] for e in out]
    assert [chains.count(c) for c in range(3)] == [13, 12, 12]
    prev = None
    for e in out:
        m = e.meta
        assert m["planner"] == "anneal" and math.isfinite(m["energy"])
        if e.force_closure:
            assert m["energy"] == pytest.approx(-e.epsilon)
        else:
            assert m["energy"] >= 0.0
        if m["chain_step"] == 0:
            assert m["accepted"] and m["current_energy"] == m["energy"]
        else:
            if m["energy"] <= prev["current_energy"]:  # downhill moves are always accepted
                assert m["accepted"]
            expect = m["energy"] if m["accepted"] else prev["current_energy"]
            assert m["current_energy"] == expect
            assert m["temperature"] < prev["temperature"]
        prev = m
    # the random baseline is charged the same way
    ev2 = Evaluator(barrett, objects["sphere"], None)
    assert len(random_search(ev2, budget=23, seed=0)) == 23 and ev2.n_evaluations == 23


def test_same_seed_same_evaluations(barrett, objects):
    def run(seed):
        return anneal(Evaluator(barrett, objects["box"], None), budget=40, seed=seed)

    a, b, c = run(5), run(5), run(6)
    for x, y in zip(a, b, strict=True):
        assert np.array_equal(x.T_object_wrist, y.T_object_wrist)
        assert np.array_equal(x.q, y.q) and x.rejected == y.rejected
        assert x.meta["accepted"] == y.meta["accepted"]
        assert np.array_equal(x.epsilon, y.epsilon, equal_nan=True)
    assert not np.array_equal(a[0].T_object_wrist, c[0].T_object_wrist)
    assert {e.meta["chain"] for e in a} == {0}  # budget 40: one chain by default


def test_default_restarts():
    budgets = (1, 249, 499, 500, 999, 1000, 2000)
    assert tuple(map(default_restarts, budgets)) == (0, 0, 0, 1, 2, 3, 7)


# ---------------------------------------------------------------------------- quality
# Observed best epsilon at budget 300, seed 0 (defaults): sphere 0.485, box 0.402.
@pytest.mark.parametrize(("name", "margin"), [("sphere", 0.4), ("box", 0.3)])
def test_finds_force_closure(barrett, objects, name, margin):
    obj = objects[name]
    out = anneal(Evaluator(barrett, obj, None), budget=300, seed=0)
    best = max((e for e in out if e.force_closure), key=lambda e: e.epsilon)
    assert best.epsilon > margin
    assert len(best.contacts) >= 3 and best.contacts.n_links >= 3
    # the planner's number is the Evaluator's: a fresh evaluation of that pose agrees
    again = Evaluator(barrett, obj, None)(best.T_object_wrist, best.q_start)
    assert again.force_closure and again.epsilon == pytest.approx(best.epsilon, abs=1e-9)


def test_beats_random_candidates(barrett, objects):
    """Best epsilon over seeds 0-2 at budget 150 on the sphere. Observed: anneal 0.49, 0.47,
    0.59 (mean 0.51); random candidates facing the object 0.33, 0.34, 0.32 (mean 0.33);
    uniform random poses: no force closure at all."""
    obj = objects["sphere"]
    sa, facing, uniform = [], [], []
    for s in range(3):
        sa.append(best_epsilon(anneal(Evaluator(barrett, obj, None), budget=150, seed=s)))
        facing.append(
            best_epsilon(
                random_search(Evaluator(barrett, obj, None), budget=150, seed=s, facing=True)
            )
        )
        uniform.append(
            best_epsilon(random_search(Evaluator(barrett, obj, None), budget=150, seed=s))
        )
    assert np.mean(sa) > np.mean(facing) + 0.12
    assert np.mean(sa) > np.mean(uniform) + 0.3
    assert min(sa) > max(facing)


# ---------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(budget=0, seed=0), "budget must be an integer >= 1"),
        (dict(budget=True, seed=0), "budget must be an integer"),
        (dict(budget=2.5, seed=0), "budget must be an integer"),
        (dict(budget=5, seed=-1), "seed must be an integer >= 0"),
        (dict(budget=3, seed=0, restarts=3), r"at least restarts \+ 1"),
        (dict(budget=5, seed=0, t0=0.0), "t0 must be a finite number > 0"),
        (dict(budget=5, seed=0, cooling=float("nan")), "cooling must be a finite number"),
        (dict(budget=5, seed=0, position_step=-1.0), "position_step must be"),
    ],
)
def test_bad_arguments(barrett, objects, kwargs, match):
    ev = Evaluator(barrett, objects["sphere"], None)
    with pytest.raises(PlanningInputError, match=match):
        anneal(ev, **kwargs)
    assert ev.n_evaluations == 0


def test_not_an_evaluator(barrett):
    with pytest.raises(PlanningInputError, match="expected a taskgrasp.planning.evaluate"):
        anneal(barrett, budget=5, seed=0)
    with pytest.raises(PlanningInputError, match="expected a taskgrasp.planning.evaluate"):
        random_search("sphere", budget=5, seed=0)


def test_space_radius(barrett, objects):
    obj = objects["box"]
    sp = anneal_space(barrett, obj)
    reach = np.linalg.norm(barrett.fingertip_positions(barrett.zero()), axis=1).max()
    assert sp.radius == pytest.approx(obj.characteristic_length + reach)
    out = anneal(Evaluator(barrett, obj, None), budget=30, seed=1)
    assert all(np.linalg.norm(e.T_object_wrist[:3, 3]) <= sp.radius + 1e-12 for e in out)


def test_rotation_steps_pivot_on_the_palm(objects):
    """A pure rotation step leaves the palm centre where it was (Shadow: 33 cm from its wrist)."""
    from taskgrasp.planning.annealing import _neighbour

    shadow = HANDS["shadow"]()
    sp = anneal_space(shadow, objects["sphere"])
    rng = np.random.default_rng(0)
    R = Rotation.from_rotvec([0.3, -0.2, 0.1]).as_matrix()
    p = np.array([0.05, 0.3, -0.1])
    a = 0.5 * (sp.posture.lower + sp.posture.upper)
    p2, R2, a2 = _neighbour(sp, rng, p, R, a, 1.0, (0.0, 0.3, 0.0))
    assert np.allclose(p2 + R2 @ sp.pivot, p + R @ sp.pivot, atol=1e-12)
    assert np.linalg.norm(Rotation.from_matrix(R2 @ R.T).as_rotvec()) > 0.05
    assert np.allclose(R2.T @ R2, np.eye(3)) and np.array_equal(a2, a)
    assert np.linalg.norm(sp.pivot) == pytest.approx(0.328, abs=0.01)
