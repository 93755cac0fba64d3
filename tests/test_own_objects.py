"""The README's path for a user's own object, command by command, on a concave mesh:
``objects import`` (convex decomposition), ``plan`` with automatic labels and a wrench-spec
task for each hand, ``grasps export``; the exported contacts lie on the file's true surface."""

from __future__ import annotations

import json

import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from taskgrasp.cli import main
from taskgrasp.data.store import DatasetStore
from taskgrasp.models.objects import load_stored_object
from taskgrasp.planning.inputs import resolve_labels

#: The U's pose in its file: turned and moved, so the file frame is not the object frame.
EULER_DEG, OFFSET = (20.0, -35.0, 60.0), (0.2, 0.1, -0.05)


@pytest.fixture(scope="module")
def u_file(tmp_path_factory):
    """A 120 x 80 x 30 mm block with an 80 x 50 mm slot (a U: its hull is 12/7 of its volume),
    one watertight part, in a turned and moved file frame."""
    block = trimesh.creation.box(extents=(0.12, 0.08, 0.03))
    slot = trimesh.creation.box(extents=(0.08, 0.05, 0.04))
    slot.apply_translation((0.0, 0.015 + 1e-4, 0.0))  # open on the +y side
    u = trimesh.boolean.difference([block, slot], engine="manifold")
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", EULER_DEG, degrees=True).as_matrix()
    T[:3, 3] = OFFSET
    u.apply_transform(T)
    path = tmp_path_factory.mktemp("mesh") / "u_block.obj"
    u.export(path)
    return path


@pytest.fixture(scope="module")
def root(tmp_path_factory, u_file):
    root = tmp_path_factory.mktemp("store")
    assert main(["--root", str(root), "objects", "import", str(u_file), "--name", "my_u",
                 "--mass", "0.2"]) == 0  # fmt: skip
    return root


def _plan_and_export(root, tmp_path, *pairs):
    assert main(["--root", str(root), "plan", "object=my_u", "task=wrench:lift_hold",
                 "render=0", *pairs]) == 0  # fmt: skip
    store = DatasetStore(root)
    latest = max(store.versions("grasps"))
    out = tmp_path / "grasps.json"
    assert main(["--root", str(root), "grasps", "export", f"grasps@{latest}", "--out",
                 str(out)]) == 0  # fmt: skip
    return json.loads(out.read_text(encoding="utf-8"))


@pytest.mark.parametrize(
    "pairs",
    [
        ("hand=barrett", "labels=auto", "max_labels=4"),
        ("hand=shadow", "grasp_type=precision", "labels=auto", "max_labels=3"),
        ("hand=parallel_jaw", "budget=200"),
    ],
    ids=["barrett", "shadow", "parallel_jaw"],
)
def test_grasps_of_a_concave_import_touch_its_true_surface(root, u_file, tmp_path, pairs):
    exported = _plan_and_export(root, tmp_path, *pairs)
    grasps = exported["grasps"]
    assert grasps and all(g["scores"]["force_closure"] for g in grasps)
    surface = trimesh.load(u_file, force="mesh")
    points = np.vstack([np.asarray(g["contacts"]["file"]["points"]) for g in grasps])
    _, distance, _ = trimesh.proximity.closest_point(surface, points)
    # the collision parts follow the U within ~0.5 mm; the hull would leave the slot's mouth
    # 40 mm off the true surface
    assert distance.max() < 1e-3
    assert grasps[0]["mesh_digest"].startswith("sha256:")


def test_auto_labels_are_saved_and_found_by_the_next_plan(root, tmp_path):
    _plan_and_export(root, tmp_path, "hand=barrett", "labels=auto", "max_labels=2")
    store = DatasetStore(root)
    ref = f"thumb_placements_my_u@{max(store.versions('thumb_placements_my_u'))}"
    assert set(store.load(ref)["source"].to_pylist()) == {"automatic"}
    # without labels=..., a plan of the object reads its own latest labels
    labels, source = resolve_labels(store, load_stored_object(store, "my_u"))
    assert source == ref and len(labels) == store.manifest(ref).num_rows


@pytest.mark.parametrize(
    ("pairs", "expected"),
    [
        (("object=mug", "mass=0.3"), "apply to a mesh or URDF file imported on the way"),
        (("object=no_such_thing",), "is not a library object, a stored object"),
        (("object=my_u", "labels=transfer:nothing"), "'nothing' has no labels"),
        (("object=my_u", "task=wrench:nothing"), "nothing"),
        (("object=my_u", "hand=parallel_jaw", "grasp_type=power"), "needs a palm contact"),
        (("object=my_u", "rank=coverage"), "rank=coverage needs a task"),
    ],
)
def test_a_bad_own_object_request_is_one_line(root, capsys, pairs, expected):
    assert main(["--root", str(root), "plan", *pairs, "render=0", "save=false"]) != 0
    err = capsys.readouterr().err.strip()
    assert err.startswith("taskgrasp: error:") and len(err.splitlines()) == 1
    assert expected in err
