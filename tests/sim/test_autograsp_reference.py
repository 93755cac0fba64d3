"""autograsp equals the implementation of commit fabe40f bit for bit on a fixed candidate set.

``autograsp_reference.npz`` holds, for seeded wrist poses of the Barrett, Shadow (with and
without self-collision checks) and parallel jaw on a sphere, a cylinder and the mug, what
autograsp returned before its pybullet round trips were reduced: the closed joints, the
contacts (points, inward normals, gaps, links), the failure label, the chains' stop reasons
and the step count. Regenerate (only on purpose, with the implementation to freeze) with
``PYTHONPATH=. python tests/sim/test_autograsp_reference.py --write``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from taskgrasp.sim import approach, autograsp, sample_palm_poses, wrist_from_palm

FIXTURE = Path(__file__).with_name("autograsp_reference.npz")
#: (hand, self_collision, candidates per object)
CASES = (
    ("barrett", False, 70),
    ("shadow", False, 50),
    ("shadow", True, 30),
    ("parallel_jaw", False, 70),
)
OBJECTS = ("sphere", "cylinder", "mug")


def _poses(hand, obj, n, seed):
    out = []
    for T_palm in sample_palm_poses(obj, np.random.default_rng(seed), n):
        T = approach(hand, obj, wrist_from_palm(hand, T_palm))
        if T is not None:
            out.append(T)
    return out


def _record(res) -> dict:
    c = res.contacts
    return {
        "q": res.q,
        "points": c.points,
        "normals": c.normals,
        "distances": c.distances,
        "links": "|".join(c.links),
        "failure": res.failure or "",
        "stopped": "|".join(f"{k}={v}" for k, v in sorted(res.stopped.items())),
        "breakaway": "|".join(f"{k}={v}" for k, v in sorted(res.breakaway.items())),
        "steps": res.steps,
    }


def _case(hand_name, self_collision) -> str:
    return f"{hand_name}-sc{int(self_collision)}"


def write_fixture() -> None:
    from taskgrasp.models.hands import HANDS
    from taskgrasp.models.objects import get_object

    arrays = {}
    for seed, (hand_name, sc, n) in enumerate(CASES):
        hand = HANDS[hand_name]()
        recs, objs, poses = [], [], []
        for obj_name in OBJECTS:
            obj = get_object(obj_name)
            for T in _poses(hand, obj, n, seed):
                recs.append(_record(autograsp(hand, obj, T, self_collision=sc)))
                objs.append(obj_name)
                poses.append(T)
        case = _case(hand_name, sc)
        arrays[f"{case}/object"] = np.array(objs)
        arrays[f"{case}/T"] = np.array(poses)
        arrays[f"{case}/n_contacts"] = np.array([len(r["points"]) for r in recs])
        for name in ("q", "steps", "links", "failure", "stopped", "breakaway"):
            arrays[f"{case}/{name}"] = np.array([r[name] for r in recs])
        for name in ("points", "normals", "distances"):
            arrays[f"{case}/{name}"] = np.concatenate([r[name] for r in recs])
    np.savez_compressed(FIXTURE, **arrays)


@pytest.fixture(scope="module")
def reference():
    with np.load(FIXTURE) as data:
        return {k: data[k] for k in data.files}


@pytest.mark.parametrize("case", [(h, sc) for h, sc, _ in CASES], ids=lambda c: _case(*c))
def test_autograsp_equals_the_frozen_reference(hands, objects, reference, case):
    hand_name, sc = case
    hand, ref = hands[hand_name], {}
    prefix = f"{_case(hand_name, sc)}/"
    ref = {k[len(prefix) :]: v for k, v in reference.items() if k.startswith(prefix)}
    assert len(ref["T"]) >= (60 if sc else 140)
    ends = np.cumsum(ref["n_contacts"])
    for i, (obj_name, T) in enumerate(zip(ref["object"], ref["T"], strict=True)):
        got = _record(autograsp(hand, objects[str(obj_name)], T, self_collision=sc))
        rows = slice(ends[i] - ref["n_contacts"][i], ends[i])
        for name, value in got.items():
            expected = (
                ref[name][rows] if name in ("points", "normals", "distances") else ref[name][i]
            )
            assert np.array_equal(np.asarray(value), expected), (i, name, value, expected)


if __name__ == "__main__":
    if sys.argv[1:] == ["--write"]:
        write_fixture()
        print(f"wrote {FIXTURE} ({FIXTURE.stat().st_size} bytes)")
