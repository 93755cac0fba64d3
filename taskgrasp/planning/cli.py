"""``taskgrasp plan key=value ...``: plan, print the ranked grasps, render them, save them.

    taskgrasp plan object=mug task=pour hand=barrett
    taskgrasp plan object=light_bulb task=bulb_screwing grasp_type=precision_sphere \\
        planner=thumb_grid rank=serial arm=puma560 n_jobs=2

Keys are the arguments of :func:`taskgrasp.planning.plan` plus ``out`` (folder of the renders,
default ``outputs/plan/<object>_<hand>_<time>``), ``render`` (top grasps rendered, default 3),
``render_parts`` (draw the object's collision parts instead of its surface, default false) and
``save`` (publish a ``grasps`` dataset version, and the thumb labels a plan made, default
true). A task may be given by a unique part of its name (``pour`` -> ``mug_lift_pour``) or as a
wrench specification (``task=wrench:lift_hold``). ``object`` may be a mesh or URDF file,
imported on the way with ``name``, ``mass``, ``density``, ``units`` and ``decompose`` as in
``taskgrasp objects import``.
"""

from __future__ import annotations

import inspect
from datetime import datetime
from pathlib import Path

from taskgrasp import paths
from taskgrasp.data.store import DatasetStore
from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import resolve_object
from taskgrasp.models.objects.label_datasets import publish_labels
from taskgrasp.models.objects.stored import looks_like_path
from taskgrasp.sim.render import plot_grasp, write_grasp_html

from .dataset import save_grasps
from .inputs import _table
from .plan import failure_advice, plan

__all__ = ["add_plan_parser", "cmd_plan"]

_EXTRA = {"out": None, "render": 3, "render_parts": False, "save": True}
#: Keys of a mesh/URDF file imported on the fly (``object=path``), as ``taskgrasp objects import``.
_IMPORT = ("name", "mass", "density", "units", "decompose")


_SCALARS = {"bool": (bool,), "int": (int,), "float": (int, float), "str": (str,)}


def _check_type(key: str, value) -> None:
    """Refuse a value of the wrong scalar type for a plan() keyword (from its annotation)."""
    param = inspect.signature(plan).parameters.get(key)
    if param is None or value is None:
        return
    names = {t.strip() for t in str(param.annotation).split("|")} & set(_SCALARS)
    if not names:
        return
    ok = tuple(t for n in names for t in _SCALARS[n])
    if isinstance(value, bool) and "bool" not in names or not isinstance(value, ok):
        raise ValueError(
            f"plan: {key} expects {' or '.join(sorted(names))}; found {value!r} "
            f"(e.g. {key}={param.default if param.default is not None else 16})"
        )


def _parse(pairs: list[str]) -> dict:
    from omegaconf import OmegaConf

    allowed = (set(inspect.signature(plan).parameters) - {"store", "obj", "grid"} | set(_EXTRA)
               | set(_IMPORT))  # fmt: skip
    out = {}
    for pair in pairs:
        if "=" not in pair:
            raise ValueError(f"plan: expected key=value, found {pair!r} (e.g. object=mug)")
        key = pair.split("=", 1)[0]
        if key not in allowed:
            raise ValueError(f"plan: unknown key {key!r}; keys: {', '.join(sorted(allowed))}")
        value = OmegaConf.to_container(OmegaConf.from_dotlist([pair]))[key]
        _check_type(key, value)
        out[key] = value
    if "object" not in out:
        raise ValueError("plan: give the object, e.g. `taskgrasp plan object=mug task=pour`")
    return out


def _resolve_task(store, task: str) -> str:
    """A task name from its exact name or a unique part of it (names from the twc dataset);
    a wrench specification ``wrench:<name|path>`` as it is."""
    if task.startswith("wrench:"):
        return task
    table, manifest = _table(store, "twc")
    names = sorted(set(table["task"].to_pylist()))
    if task in names:
        return task
    hits = [n for n in names if task in n]
    if len(hits) == 1:
        return hits[0]
    raise ValueError(
        f"plan: task {task!r} {'is ambiguous' if hits else 'is unknown'}; tasks in "
        f"{manifest.ref}: {', '.join(names)}"
    )


def _save_new_labels(store, result, asked, seed: int) -> None:
    """Publish labels made for this plan (``labels=auto`` / ``transfer...``) as the next
    ``thumb_placements_<object>`` version, so later plans of the object find them."""
    if not isinstance(asked, str) or not asked.startswith(("auto", "transfer")):
        return
    method = "auto" if asked.startswith("auto") else "transfer"
    manifest = publish_labels(store, result.labels, method=method,
                              config={"labels": result.config["labels"]}, seed=seed)  # fmt: skip
    print(f"saved {manifest.ref} ({manifest.num_rows} thumb labels, {result.config['labels']})")


def cmd_plan(args) -> int:
    from tabulate import tabulate

    kw = _parse(args.pairs)
    extra = {k: kw.pop(k, v) for k, v in _EXTRA.items()}
    store = DatasetStore(args.root)
    import_args = {k: kw.pop(k) for k in _IMPORT if k in kw}
    if import_args:
        if not looks_like_path(str(kw["object"])):
            raise ValueError(
                f"plan: {', '.join(import_args)} apply to a mesh or URDF file imported on the way "
                f"(object=path/to/mesh.obj); {kw['object']!r} is already a model (see "
                "`taskgrasp objects show`)"
            )
        kw["obj"] = resolve_object(store, str(kw["object"]), **import_args)
        kw["object"] = kw["obj"].name
    if kw.get("task"):
        kw["task"] = _resolve_task(store, str(kw["task"]))
    if kw.get("hand") == "parallel_jaw":
        kw.setdefault("grasp_type", "precision")  # the jaw has no palm for a power type
    kw.setdefault("progress", True)
    result = plan(store=store, **kw)
    table = result.table()
    print(
        f"{result.object} / {result.hand} / task {result.task or '-'} / type "
        f"{result.grasp_type or 'any'} / {result.planner}, ranked by {result.rank}: "
        f"{result.n_evaluations} evaluations in {result.seconds:.1f} s "
        f"({result.n_evaluations / max(result.seconds, 1e-9):.0f}/s); "
        f"best found after {result.evaluations_to_best} (SIMULATED grasps)"
    )
    if table.empty:
        print(failure_advice(result))
        return 1
    print(tabulate(table, headers="keys", floatfmt=".3f", showindex=False))
    if result.rank == "serial" and not result.grasps[0].effort >= 0:
        print(f"serial selection: no grasp with Q >= {kw.get('threshold', 0.9)} is reachable by "
              "the arm; the grasps are listed by coverage")  # fmt: skip
    n_render = int(extra["render"])
    if n_render > 0:
        stamp = datetime.now().strftime("%Y-%m-%d_%H-%M-%S")
        out = Path(extra["out"] or paths.project_root() / "outputs" / "plan"
                   / f"{result.object}_{kw.get('hand', 'barrett')}_{stamp}")  # fmt: skip
        out.mkdir(parents=True, exist_ok=True)
        hand, obj = HANDS[kw.get("hand", "barrett")](), result.obj
        for g in result.grasps[:n_render]:
            title = f"#{g.rank} epsilon {g.epsilon:.3f}"
            if g.coverage == g.coverage:  # a task was given (coverage is not NaN)
                title += f", Q(k0) {g.coverage:.2f}"
            parts = bool(extra["render_parts"])
            fig = plot_grasp(g, hand, obj, title=title, note="simulated grasp (taskgrasp plan)",
                             parts=parts)  # fmt: skip
            fig.savefig(out / f"grasp_{g.rank}.png", dpi=110)
            write_grasp_html(g, hand, obj, out / f"grasp_{g.rank}.html", parts=parts)
        print(f"renders: {out} (PNG + interactive HTML)")
    if extra["save"]:
        _save_new_labels(store, result, kw.get("labels"), kw.get("seed", 0))
        manifest = save_grasps(store, result)
        print(f"saved {manifest.ref} ({manifest.num_rows} grasps)")
    return 0


def add_plan_parser(commands) -> None:
    """Register ``plan`` on the ``taskgrasp`` command's sub-parsers."""
    p = commands.add_parser(
        "plan",
        help="plan grasps: taskgrasp plan object=mug task=pour hand=barrett [planner=...]",
        description=__doc__.split("\n\n", 1)[1],
    )
    p.add_argument("pairs", nargs="*", metavar="key=value")
    p.set_defaults(func=cmd_plan)
