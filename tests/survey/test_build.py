"""`survey build` on real plans: blinded items, a separate key, one camera per page."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from taskgrasp.data.store import DatasetStore
from taskgrasp.models.objects import get_object
from taskgrasp.planning import plan
from taskgrasp.planning.dataset import save_grasps
from taskgrasp.survey.build import build_survey, load_key
from tests.survey._plans import plan_both

PLANNERS = ("thumb_grid", "graspit_sa")


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    """A store with grasps of two planners on the mug (two each), and of one on the banana."""
    store = DatasetStore(tmp_path_factory.mktemp("survey") / "datasets")
    mug = plan_both(store, "mug", top_n=2, budget=60)
    banana = plan("banana", "barrett", grasp_type=None, planner="graspit_sa", budget=30,
                  top_n=1, store=store)  # fmt: skip
    assert all(r.grasps for r in mug) and banana.grasps
    both = save_grasps(store, mug, name="mug_grasps")
    one = save_grasps(store, [banana], name="banana_grasps")
    return store, both.ref, one.ref


def test_items_are_blinded_and_the_key_says_which_planner(planned):
    store, mug, banana = planned
    built = build_survey(store, [mug, banana], name="t")
    assert built.items_ref == "survey_t@1.0.0" and built.key_ref == "survey_t_key@1.0.0"
    assert built.pages == 1 and built.grasps == 2  # the banana has one planner only
    assert built.skipped == ("barrett:banana (no grasp of thumb_grid)",)
    items = store.load(built.items_ref).to_pylist()
    key = load_key(store, built.items_ref)
    assert {r["grasp_id"] for r in items} == set(key)
    assert all(re.fullmatch(r"[0-9a-f]{16}", r["grasp_id"]) for r in items)
    # nothing served names a planner: not the columns, ids, pages, views or stills
    assert store.manifest(built.items_ref).schema.names == [
        "grasp_id", "page", "hand", "object", "still_png", "view_json"
    ]  # fmt: skip
    for r in items:
        text = " ".join([r["grasp_id"], r["page"], r["view_json"]]).lower()
        for clue in ("thumb", "graspit", "planner", "_sa", "rank"):
            assert clue not in text
        assert b"atplotlib" not in r["still_png"] and b"thumb" not in r["still_png"]
    # the key: one grasp of each planner (its rank 0), with the source's scores
    source = store.load(mug).to_pandas().set_index(["planner", "rank"])
    assert sorted(k["planner"] for k in key.values()) == sorted(PLANNERS)
    for k in key.values():
        assert k["source"] == mug and k["source_rank"] == 0
        assert k["epsilon"] == source.loc[(k["planner"], 0), "epsilon"]


def test_every_grasp_of_a_page_is_drawn_the_same_way(planned):
    store, mug, _ = planned
    built = build_survey(store, [mug], name="cam", per_planner=2)
    items = store.load(built.items_ref).to_pylist()
    assert len(items) == 4  # two of each planner
    assert sorted(k["source_rank"] for k in load_key(store, built.items_ref).values()) == [
        0, 0, 1, 1
    ]  # fmt: skip
    sizes = {r["still_png"][16:24] for r in items}  # PNG IHDR: width, height
    assert sizes == {(400).to_bytes(4, "big") * 2}
    obj = get_object("mug")
    lo, hi = obj.mesh.bounds
    for r in items:
        parts = json.loads(r["view_json"])["parts"]
        assert parts[0]["rgb"] == [200, 190, 170]  # the object first, the same colour always
        v = np.array(parts[0]["v"])
        assert (v >= lo - 1e-4).all() and (v <= hi + 1e-4).all()  # object frame, metres
        assert len(parts) > 1 and all(p["rgb"] in ([70, 110, 190], [40, 60, 110])
                                      for p in parts[1:])  # fmt: skip


def test_a_source_of_one_planner_is_refused(planned):
    store, _, banana = planned
    with pytest.raises(ValueError, match="at least two planners"):
        build_survey(store, [banana], name="one")
    with pytest.raises(ValueError, match="survey build takes grasps versions"):
        build_survey(store, [build_survey(store, [planned[1]], name="x").items_ref])
