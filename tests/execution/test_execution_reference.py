"""The executor equals the implementation of commit e6f5755 bit for bit on a fixed trial set.

``execution_reference.npz`` holds the inputs and the outcomes of executions made before the
executor's per-step Python was reduced (issue #18): planned Barrett grasps of the computer
mouse (mouse sliding, power) and the power adapter (plug insertion, precision), two each,
under 3 seeded pose errors, replaying 3 recorded demonstrations with their wrench and with
the zero-wrench control; a light bulb grasp replaying the start of its screwing demonstration
(the ratchet: regrasps); the planned mug grasp's hold check and 2 perturbed lifts from the
table, one of them rendered; parallel-jaw trials (independent joint motors); and two tasks
*performed* in an environment (the mouse's motion in free space, the bulb's socket with its
virtual thread).
Stored per trial: the labels, the fail time and message, the slip and contact traces, the
wrist rotation, the regrasps, the backoff and any frames.

The same pybullet calls in the same order with the same arguments give the same physics, so
everything is compared with ``np.array_equal``. Regenerate the outcomes (only on purpose,
with the implementation to freeze) with ``PYTHONPATH=. python
tests/execution/test_execution_reference.py --write``; ``--inputs`` also re-plans the grasps
and re-reads the demonstrations (needs the twc/tms datasets under ``TASKGRASP_DATASETS``).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from taskgrasp.execution.executor import (
    ExecutionParams,
    Executor,
    PerturbationDraw,
    TaskDisturbance,
)
from taskgrasp.execution.runs import zero_wrench
from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import get_object

FIXTURE = Path(__file__).with_name("execution_reference.npz")
#: ExecutionResult fields compared (wall_seconds is a timing, draw an input)
FIELDS = ("success", "failure", "phase", "fail_time", "message", "max_wrist_rotation",
          "regrasps", "backoff", "sim_seconds", "times", "phase_trace", "slip_position",
          "slip_angle", "n_contacts", "normal_force")  # fmt: skip
RENDER = (64, 48)


# ---------------------------------------------------------------------------- inputs
def _dist_arrays(name: str, d: TaskDisturbance) -> dict:
    meta = {"name": d.name, "source": d.source, "environment": d.environment,
            "env_params": d.env_params}  # fmt: skip
    out = {f"dist/{name}/times": d.times, f"dist/{name}/wrench": d.wrench,
           f"dist/{name}/meta": np.array(json.dumps(meta))}  # fmt: skip
    if d.T_task_tool is not None:
        out[f"dist/{name}/T_task_tool"] = d.T_task_tool
    return out


def _grasp_arrays(name: str, g) -> dict:
    q0 = getattr(g, "q_start", None)
    return {f"grasp/{name}/T_object_wrist": np.asarray(g.T_object_wrist, float),
            f"grasp/{name}/q_start": np.asarray(q0 if q0 is not None else [], float),
            f"grasp/{name}/q": np.asarray(g.q, float)}  # fmt: skip


def _draw_arrays(name: str, d: PerturbationDraw) -> dict:
    return {f"draw/{name}/T_error": d.T_error,
            f"draw/{name}/scales": np.array([d.friction_scale, d.mass_scale])}  # fmt: skip


def _cut(d: TaskDisturbance, n: int) -> TaskDisturbance:
    T = None if d.T_task_tool is None else d.T_task_tool[:n]
    return TaskDisturbance(d.name, d.times[:n], d.wrench[:n], T, d.source, d.environment,
                           d.env_params)  # fmt: skip


def build_inputs() -> dict:  # pragma: no cover - run by hand with --inputs
    """Plan the grasps and read the demonstrations of the reference trials (the datasets
    under ``TASKGRASP_DATASETS``, quick planner settings); returns the fixture's inputs."""
    import pyarrow.compute as pc

    from taskgrasp import paths
    from taskgrasp.data.store import DatasetStore
    from taskgrasp.execution.runs import (
        budget_tip_force,
        pick_reachable,
        plan_task_grasps,
        unit_seed,
    )
    from taskgrasp.execution.types import Perturbation, performed_task, task_disturbance
    from taskgrasp.planning import plan
    from taskgrasp.planning.evaluate import table_support
    from taskgrasp.planning.inputs import default_ref
    from taskgrasp.sim import approach, evaluate_candidate, sample_palm_poses, wrist_from_palm
    from taskgrasp.tasks.spec import load_task

    store = DatasetStore(paths.datasets_root())
    twc, tms = (store.load(default_ref(k)) for k in ("twc", "tms"))
    arrays, cases = {}, []
    pert = Perturbation(position=0.01, angle_deg=3.0)
    base = {"hold_time": 0.5, "pos_tol": 0.03, "angle_tol_deg": 20.0, "friction": 0.9}

    def case(hand, obj, grasp, params, draw=None, dist=None, support="none", frames=0, zero=False):
        cases.append({"hand": hand, "object": obj, "grasp": grasp, "params": params,
                      "draw": draw, "dist": dist, "zero": zero, "support": support,
                      "frames": frames})  # fmt: skip

    def demos(task):
        rows = twc.filter(pc.equal(twc["task"], task)).select(["demonstrator", "trial"])
        return sorted(set(zip(rows["demonstrator"].to_pylist(), rows["trial"].to_pylist(),
                              strict=True)))  # fmt: skip

    for task, gtype, n_seeds in (("mouse_sliding", "power", 3),
                                 ("plug_insertion", "precision", 3),
                                 ("bulb_screwing", "power", 1)):  # fmt: skip
        tool = load_task(task).tool
        planned = plan_task_grasps(tool, task, grasp_type=gtype, max_labels=2, top_n=2, mu=0.9)
        grasps = [planned["coverage"][0], planned["epsilon"][0]][: 2 if n_seeds > 1 else 1]
        k = max(planned["k0"], get_object(tool).mass * 9.81)
        params = {**base, "tip_force": budget_tip_force(k, "barrett")}
        keys = demos(task)[:n_seeds]
        for i, (dem, trial) in enumerate(keys):
            d = task_disturbance(twc, tms, task, dem, int(trial))
            if task == "bulb_screwing":
                d = _cut(d, 200)  # 2 s: three strokes of the ratchet
            arrays.update(_dist_arrays(f"{task}/{i}", d))
            arrays.update(_draw_arrays(f"{task}/{i}",
                                       pert.sample(np.random.default_rng(unit_seed(0, task)
                                                                         + [i]))))  # fmt: skip
        for j, g in enumerate(grasps):
            arrays.update(_grasp_arrays(f"{task}/{j}", g))
            for zero in (False, True):
                for i in range(n_seeds):
                    case("barrett", tool, f"{task}/{j}", params, f"{task}/{i}", f"{task}/{i}",
                         zero=zero)  # fmt: skip
        if task in ("mouse_sliding", "bulb_screwing"):  # performed in the environment
            dem, trial = keys[0]
            d = _cut(performed_task(tms, task, dem, int(trial)), 150)
            if task == "mouse_sliding":  # its table overlaps every pre-grasp: the motion alone
                d = TaskDisturbance(d.name, d.times, d.wrench, d.T_task_tool, d.source,
                                    "free_space")  # fmt: skip
            arrays.update(_dist_arrays(f"{task}/env", d))
            with Executor(HANDS["barrett"](), ExecutionParams(**params)) as ex:
                j = next((j for j, g in enumerate(grasps)
                          if ex.reach_failure(get_object(tool), g, disturbance=d) is None),
                         0)  # fmt: skip
            case("barrett", tool, f"{task}/{j}", params, None, f"{task}/env")

    mug = get_object("mug")
    res = plan("mug", "barrett", task=None, grasp_type="power", rank="epsilon", seed=0,
               support=table_support(mug), planner="thumb_refine", max_labels=4, top_n=20,
               mu=0.9)  # fmt: skip
    _, g = pick_reachable(HANDS["barrett"](), mug, res.grasps, "table")
    arrays.update(_grasp_arrays("mug", g))
    case("barrett", "mug", "mug", base, None, None, "table")  # the hold check
    for i in range(2):
        arrays.update(
            _draw_arrays(f"mug/{i}", pert.sample(np.random.default_rng(unit_seed(0, "mug") + [i])))
        )
        case("barrett", "mug", "mug", base, f"mug/{i}", None, "table", frames=3 * i)

    jaw, cyl = HANDS["parallel_jaw"](), get_object("cylinder")
    q0 = jaw.zero()
    with Executor(jaw, ExecutionParams(**base)) as ex:  # the first sampled grasp that holds
        for T_palm in sample_palm_poses(cyl, np.random.default_rng(3), 40):
            T = approach(jaw, cyl, wrist_from_palm(jaw, T_palm, q0), q0)
            if T is None or not (gj := evaluate_candidate(jaw, cyl, T, q0)[0]).success:
                continue
            if ex.holds(cyl, gj, support="table").success:
                break
    arrays.update(_grasp_arrays("jaw", gj))
    arrays.update(_draw_arrays("jaw", pert.sample(np.random.default_rng(5))))
    zero = TaskDisturbance.zero(0.5)
    still = TaskDisturbance("still", zero.times, zero.wrench,
                            np.repeat(np.eye(4)[None], len(zero.times), 0))  # fmt: skip
    arrays.update(_dist_arrays("still", still))
    case("parallel_jaw", "cylinder", "jaw", base, "jaw", None, "table")
    case("parallel_jaw", "cylinder", "jaw", base, "jaw", "still", "none")
    arrays["cases"] = np.array([json.dumps(c) for c in cases])
    return arrays


# ---------------------------------------------------------------------------- running
def _dist(data: dict, name: str | None):
    if name is None:
        return None
    meta = json.loads(str(data[f"dist/{name}/meta"]))
    return TaskDisturbance(meta["name"], data[f"dist/{name}/times"], data[f"dist/{name}/wrench"],
                           data.get(f"dist/{name}/T_task_tool"), meta["source"],
                           meta["environment"], meta["env_params"])  # fmt: skip


def _grasp(data: dict, name: str) -> dict:
    q0 = data[f"grasp/{name}/q_start"]
    return {"T_object_wrist": data[f"grasp/{name}/T_object_wrist"],
            "q_start": q0 if len(q0) else None, "q": data[f"grasp/{name}/q"]}  # fmt: skip


def _draw(data: dict, name: str | None):
    if name is None:
        return None
    f, m = data[f"draw/{name}/scales"]
    return PerturbationDraw(data[f"draw/{name}/T_error"], float(f), float(m))


def run_cases(data: dict, only=None) -> list[dict]:
    """The outcome of every case of ``data`` (one executor per hand, parameters and render,
    reused over its cases in order, as :func:`~taskgrasp.execution.runs.run_unit` does)."""
    cases = [json.loads(str(c)) for c in data["cases"]]
    out: list = [None] * len(cases)
    groups: dict = {}
    for i, c in enumerate(cases):
        key = (c["hand"], json.dumps(c["params"], sort_keys=True), c["frames"] > 0)
        groups.setdefault(key, []).append(i)
    for (hand, params, render), idx in groups.items():
        with Executor(HANDS[hand](), ExecutionParams(**json.loads(params)),
                      render=RENDER if render else None) as ex:  # fmt: skip
            for i in idx:
                if only is not None and i not in only:
                    continue
                c = cases[i]
                dist = _dist(data, c["dist"])
                if c["zero"]:
                    dist = zero_wrench(dist)
                r = ex.execute(get_object(c["object"]), _grasp(data, c["grasp"]),
                               draw=_draw(data, c["draw"]), disturbance=dist,
                               support=c["support"], frames=c["frames"])  # fmt: skip
                rec = {f: getattr(r, f) for f in FIELDS}
                rec["failure"], rec["phase"] = rec["failure"] or "", rec["phase"] or ""
                rec["frame_times"] = np.array([t for t, _, _ in r.frames])
                rec["frame_phases"] = np.array([ph for _, ph, _ in r.frames])
                rec["frames"] = np.array([im for _, _, im in r.frames], dtype=np.uint8)
                out[i] = rec
    return out


def write_fixture(inputs: bool = False) -> None:  # pragma: no cover - run by hand
    if inputs:
        data = build_inputs()
    else:
        with np.load(FIXTURE) as f:
            data = {k: f[k] for k in f.files if not k.startswith("out/")}
    for i, rec in enumerate(run_cases(data)):
        for name, value in rec.items():
            data[f"out/{i}/{name}"] = np.asarray(value)
    np.savez_compressed(FIXTURE, **data)


# ---------------------------------------------------------------------------- test
def _same(a: np.ndarray, b: np.ndarray) -> bool:
    """Exact equality, NaN equal to NaN (the fail time of a successful trial)."""
    if a.dtype.kind == "f" and b.dtype.kind == "f":
        return np.array_equal(a, b, equal_nan=True)
    return np.array_equal(a, b)


@pytest.fixture(scope="module")
def reference():
    with np.load(FIXTURE) as data:
        return {k: data[k] for k in data.files}


def test_the_reference_covers_every_path(reference):
    """The frozen trials exercise what they are there for: successes and failures, the
    ratchet, the environments, frames, both drives."""
    cases = [json.loads(str(c)) for c in reference["cases"]]
    out = [{k.split("/")[2]: reference[k] for k in reference if k.startswith(f"out/{i}/")}
           for i in range(len(cases))]  # fmt: skip
    assert len(cases) == 33
    assert {bool(o["success"]) for o in out} == {True, False}
    assert any(int(o["regrasps"]) > 0 for o in out)
    assert any(len(o["frames"]) == 3 for o in out)
    assert {c["hand"] for c in cases} == {"barrett", "parallel_jaw"}
    env = [o for c, o in zip(cases, out, strict=True) if c["dist"] and c["dist"].endswith("env")]
    assert len(env) == 2 and all(len(o["times"]) > 0 for o in env)


def test_the_executor_equals_the_frozen_reference(reference):
    got = run_cases(reference)
    for i, rec in enumerate(got):
        for name, value in rec.items():
            expected = reference[f"out/{i}/{name}"]
            assert _same(np.asarray(value), expected), (i, name, value, expected)


if __name__ == "__main__":
    if sys.argv[1:] in (["--write"], ["--inputs"]):
        write_fixture(inputs=sys.argv[1:] == ["--inputs"])
        print(f"wrote {FIXTURE} ({FIXTURE.stat().st_size} bytes)")
