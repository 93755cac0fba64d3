"""Build a blinded preference survey from planned grasps: ``taskgrasp survey build``.

    taskgrasp survey build comparison_grasps [--per-planner 1] [--name NAME]

Dissertation 6.4.2 (Figs. 46-47): for each object, the grasps of both planners were shown "randomly
ordered, and the color of the object models and hand models were set the same", and people
selected every grasp they would want a robot to use. For each object x hand that every planner
of the sources has a grasp for, the top ``per_planner`` grasps of each planner (lowest ``rank``)
are rendered identically: the same colours, camera direction, lighting and view box for every
grasp of a page (a cube centred on the object that holds all the page's hands), contacts as
red dots, no titles or overlays. Each grasp gets a random id (:func:`secrets.token_hex`) and the
rows are shuffled, so neither the id nor the table order tells the planner.

Two versions are published with the same number: ``survey_<name>@1.0.N`` (kind
``survey_items``: ids, pages, stills, 3-D views; what ``survey serve`` reads) and
``survey_<name>_key@1.0.N`` (kind ``survey_key``: id -> planner, source row, scores; what
``survey export`` joins and the browser never sees).
"""

from __future__ import annotations

import functools
import io
import json
import secrets
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import pyarrow as pa

from taskgrasp import paths
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.refs import DatasetRef
from taskgrasp.data.schemas import SURVEY_ITEMS, SURVEY_KEY
from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects.stored import resolve_object
from taskgrasp.sim.render import display_mesh, hand_meshes, plot_grasp

__all__ = [
    "SURVEY_VERSION",
    "SurveyBuild",
    "build_survey",
    "key_name",
    "load_key",
    "select_grasps",
    "survey_name",
]

#: (major, minor) of the survey datasets this code writes.
SURVEY_VERSION = (1, 0)
#: Faces of the object in a page's interactive view (the hand's primitives are small).
VIEW_FACES = 1500
#: Camera of every still (degrees), and its size (inches at 100 dpi).
ELEV, AZIM, STILL_INCHES, STILL_DPI = 22.0, -58.0, 4.0, 100
_OBJECT_RGB = (200, 190, 170)
_HAND_RGB = (70, 110, 190)
_PALM_RGB = (40, 60, 110)


@dataclass(frozen=True)
class SurveyBuild:
    """What :func:`build_survey` published: the two refs and the pages left out."""

    items_ref: str
    key_ref: str
    pages: int
    grasps: int
    skipped: tuple[str, ...]


def survey_name(name: str) -> str:
    """Dataset name of a survey's items: ``survey_<name>``."""
    return name if name.startswith("survey_") else f"survey_{name}"


def key_name(items_name: str) -> str:
    """Dataset name of a survey's key: ``<items name>_key``."""
    return f"{items_name}_key"


@functools.cache
def _hand_key(model_name: str) -> str:
    """``barrett`` for ``barrett_bh8_280`` (a grasps row records the hand model's name)."""
    for key, factory in HANDS.items():
        if model_name in (key, factory().name):
            return key
    raise ValueError(
        f"grasps row names hand {model_name!r}, which is not a taskgrasp hand ({', '.join(HANDS)})"
    )


def _object_spec(row: dict) -> str:
    """What :func:`resolve_object` takes for a grasps row's ``object_ref``."""
    ref = row["object_ref"]
    if ref.startswith("library:"):
        return ref[len("library:") :]
    if ref.startswith("file:"):
        return ref[len("file:") :]
    return ref


def select_grasps(rows: list[dict], per_planner: int) -> tuple[dict, list[str]]:
    """The grasps a survey shows, per page.

    Parameters
    ----------
    rows : list of dict
        ``grasps`` rows, each with ``source`` (its version) added.
    per_planner : int
        Grasps per planner and page: the lowest ``rank`` of each.

    Returns
    -------
    pages : dict
        ``"<hand>:<object>" -> [row, ...]`` for pages where every planner has a grasp.
    skipped : list of str
        Pages left out, with the planners they lack.
    """
    planners = sorted({r["planner"] for r in rows})
    by_page: dict[str, dict[str, list[dict]]] = {}
    for r in rows:
        page = f"{_hand_key(r['hand'])}:{r['object']}"
        by_page.setdefault(page, {}).setdefault(r["planner"], []).append(r)
    pages, skipped = {}, []
    for page in sorted(by_page):
        missing = [p for p in planners if p not in by_page[page]]
        if missing:
            skipped.append(f"{page} (no grasp of {', '.join(missing)})")
            continue
        chosen = []
        for p in planners:
            chosen += sorted(by_page[page][p], key=lambda r: r["rank"])[:per_planner]
        pages[page] = chosen
    return pages, skipped


class _Contacts(SimpleNamespace):
    """Contact points (n, 3) and inward normals (n, 3), object frame, m; ``len`` is n."""

    def __len__(self) -> int:
        return len(self.points)


def _result(row: dict) -> SimpleNamespace:
    """What the renderers take (q, wrist pose, contacts) from a grasps row."""
    return SimpleNamespace(
        q=np.asarray(row["q"], float),
        T_object_wrist=np.asarray(row["T_object_wrist"], float).reshape(4, 4),
        contacts=_Contacts(
            points=np.asarray(row["contact_points"], float).reshape(-1, 3),
            normals=np.asarray(row["contact_normals"], float).reshape(-1, 3),
        ),
        failure=None,
    )


def _shown_links(hand, q, T):
    """The hand's primitives a survey shows (as :func:`plot_grasp`: no non-palm base link)."""
    palm = set(hand.palm_links)
    return [
        (link, m)
        for link, m in hand_meshes(hand, q, T)
        if not (link == hand.base_link and link not in palm)
    ]


def _page_box(obj, hand, results) -> tuple[np.ndarray, float]:
    """Centre (3,) and half-width (m) of the view cube of a page: centred on the object's
    bounding box (so the object sits at the same place in every still) and holding every
    shown hand of the page."""
    lo, hi = obj.mesh.vertices.min(axis=0), obj.mesh.vertices.max(axis=0)
    centre = (lo + hi) / 2
    pts = [obj.mesh.vertices]
    for r in results:
        pts += [m.vertices for _, m in _shown_links(hand, r.q, r.T_object_wrist)]
    return centre, 1.02 * float(np.abs(np.vstack(pts) - centre).max())


def render_still(result, hand, obj, centre, half) -> bytes:
    """PNG of one grasp: fixed camera and view box, no axes, no title, no metadata."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(STILL_INCHES, STILL_INCHES))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    plot_grasp(result, hand, obj, ax=ax, title=" ", elev=ELEV, azim=AZIM, normal_length=1e-9)
    for set_lim, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre, strict=True):
        set_lim(c - half, c + half)
    ax.set_box_aspect((1, 1, 1), zoom=1.3)  # mplot3d leaves a wide margin around the cube
    ax.set_axis_off()
    fig.subplots_adjust(0, 0, 1, 1)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=STILL_DPI, metadata={"Software": None})
    return buf.getvalue()


def _mesh_part(mesh, rgb) -> dict:
    """A mesh as the viewer's JSON part: vertices rounded to 0.1 mm, faces, colour."""
    return {
        "rgb": list(rgb),
        "v": np.round(np.asarray(mesh.vertices, float), 4).tolist(),
        "f": np.asarray(mesh.faces, int).tolist(),
    }


def view_json(result, hand, obj) -> str:
    """The grasp's scene for the page's 3-D viewer (object frame, metres); see SURVEY_ITEMS."""
    palm = set(hand.palm_links)
    parts = [_mesh_part(display_mesh(obj.mesh, VIEW_FACES), _OBJECT_RGB)]
    for link, m in _shown_links(hand, result.q, result.T_object_wrist):
        parts.append(_mesh_part(m, _PALM_RGB if link in palm else _HAND_RGB))
    return json.dumps({"parts": parts}, separators=(",", ":"))


def _source_rows(store, sources: list[str], planners: list[str] | None):
    """The grasps rows of ``sources`` (each with its ``source`` ref) of the ``planners``
    asked, and the planners found; refuses other kinds and fewer than two planners."""
    rows = []
    for spec in sources:
        ref = store.resolve(spec)
        manifest = store.manifest(ref)
        if manifest.kind != "grasps":
            raise ValueError(
                f"{ref} is a {manifest.kind} dataset; survey build takes grasps versions "
                "(taskgrasp grasps list)"
            )
        if "object_ref" not in manifest.schema.names:
            raise ValueError(f"{ref} is grasps 1.0 (no object reference); plan it again")
        for r in store.load(ref).to_pylist():
            if planners is None or r["planner"] in planners:
                rows.append({**r, "source": str(ref)})
    found = sorted({r["planner"] for r in rows})
    if len(found) < 2:
        raise ValueError(
            f"a survey compares planners, but {', '.join(sources)} hold grasps of "
            f"{', '.join(found) or 'no planner'}"
            + (f" (of those asked: {', '.join(planners)})" if planners else "")
            + "; give grasps versions of at least two planners"
        )
    return rows, found


def build_survey(
    store,
    sources: list[str],
    *,
    name: str | None = None,
    per_planner: int = 1,
    planners: list[str] | None = None,
    progress: bool = False,
) -> SurveyBuild:
    """Render and publish a blinded survey of the grasps in ``sources``.

    Parameters
    ----------
    store : DatasetStore
    sources : list of str
        ``grasps`` versions (``name`` or ``name@version``; newest when no version). Together
        they must hold at least two planners.
    name : str, optional
        Survey name: publishes ``survey_<name>`` and ``survey_<name>_key`` (next ``1.0.N``);
        default: the first source's dataset name.
    per_planner : int
        Grasps per planner on each page (the dissertation showed one).
    planners : list of str, optional
        Only these planners (default: every planner in the sources).
    progress : bool
        A progress bar over the grasps rendered.

    Returns
    -------
    SurveyBuild
    """
    from tqdm.auto import tqdm

    if per_planner < 1:
        raise ValueError(f"per_planner must be >= 1, got {per_planner}")
    rows, found = _source_rows(store, sources, planners)
    pages, skipped = select_grasps(rows, per_planner)
    if not pages:
        raise ValueError("no object x hand has grasps of every planner: " + "; ".join(skipped))
    rng = secrets.SystemRandom()
    items, keys = [], []
    objects: dict = {}
    bar = tqdm(total=sum(map(len, pages.values())), desc="renders", unit="grasp",
               disable=not progress)  # fmt: skip
    for page, chosen in pages.items():
        hand_key, object_name = page.split(":", 1)
        hand = HANDS[hand_key]()
        spec = _object_spec(chosen[0])
        if spec not in objects:
            objects[spec] = resolve_object(store, spec)
        obj = objects[spec]
        results = [_result(r) for r in chosen]
        centre, half = _page_box(obj, hand, results)
        for r, res in zip(chosen, results, strict=True):
            gid = secrets.token_hex(8)
            items.append(dict(grasp_id=gid, page=page, hand=hand_key, object=object_name,
                              still_png=render_still(res, hand, obj, centre, half),
                              view_json=view_json(res, hand, obj)))  # fmt: skip
            keys.append(dict(grasp_id=gid, page=page, hand=hand_key, object=object_name,
                             planner=r["planner"], source=r["source"], source_rank=r["rank"],
                             epsilon=r["epsilon"], coverage=r["coverage"]))  # fmt: skip
            bar.update()
    bar.close()
    rng.shuffle(items)  # the table's order says nothing of the planner either
    items_name = survey_name(name or store.resolve(sources[0]).name)
    config = {"sources": sorted({r["source"] for r in rows}), "per_planner": per_planner,
              "planners": found, "pages": sorted(pages), "skipped": skipped,
              "camera": {"elev": ELEV, "azim": AZIM}}  # fmt: skip
    provenance = Provenance(
        generator="taskgrasp.survey.build",
        source="simulated",
        config=config,
        seed=None,
        code_commit=paths.code_commit(),
        licence="MIT",
    )
    # the key claims the number (two builds at once take different ones); the items follow it
    key = store.write_next(key_name(items_name), SURVEY_VERSION,
                           pa.Table.from_pylist(keys, SURVEY_KEY), kind="survey_key",
                           provenance=provenance, card=_card(items_name, "key"))  # fmt: skip
    shown = store.write(items_name, key.version, pa.Table.from_pylist(items, SURVEY_ITEMS),
                        kind="survey_items", provenance=provenance,
                        card=_card(items_name, "items"))  # fmt: skip
    return SurveyBuild(shown.ref, key.ref, len(pages), len(items), tuple(skipped))


def _card(items_name: str, part: str) -> str:
    """The dataset card of a survey's items or key."""
    what = (
        "the blinded grasps of a preference survey (served by `taskgrasp survey serve`): "
        "random ids, pages, stills and 3-D views; no planner names"
        if part == "items"
        else f"the key of `{items_name}`: which planner and source row each grasp id comes "
        "from; never served to participants"
    )
    return (
        f"# {items_name if part == 'items' else key_name(items_name)}\n\n"
        f"SIMULATED grasps (taskgrasp planners and autograsp), rendered by taskgrasp: {what}.\n"
        "Dissertation 6.4.2, Figs. 46-47.\n"
    )


def load_key(store, items_ref: str) -> dict[str, dict]:
    """``grasp_id -> key row`` of a survey's items version (its ``_key`` of the same version)."""
    ref = store.resolve(items_ref)
    key_ref = DatasetRef(key_name(ref.name), ref.version)
    return {r["grasp_id"]: r for r in store.load(key_ref).to_pylist()}
