"""Automatic thumb labels: on the surface with outward normals and admissible directions, none
in a slot narrower than the pad or at the bottom of a deep pocket (analytic solids), spread
evenly, deterministic, on every shared scan; label_object on a non-library object."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from taskgrasp import paths
from taskgrasp.models.objects import get_object
from taskgrasp.models.objects.auto_labels import (
    PAD_RADIUS,
    access_depth,
    auto_candidates,
    auto_labels,
    farthest_points,
    pad_clearance,
)
from taskgrasp.models.objects.labels import (
    AXES,
    MAX_NORMAL_COS,
    NoLabelSpecsError,
    RegionSpec,
    demonstrated_pose,
    label_object,
)
from taskgrasp.models.objects.mesh_import import import_object
from taskgrasp.models.objects.model import make_object_model

OCRTOC = paths.project_root().parent / "shared" / "meshes" / "ocrtoc"
OCRTOC_FILES = sorted(OCRTOC.glob("*.obj")) if OCRTOC.is_dir() else []

# design frame of the cut block (m): 120 x 80 x 50, top at z = 0.025
SLOT_X, SLOT_W = -0.030, 0.008  # a slot across the block, narrower than the 20 mm pad
POCKET_X, POCKET_W = 0.030, 0.030  # a square pocket wide enough for the pad
CUT_DEPTH = 0.035  # both cuts end 35 mm below the top, z = -0.010


def _cut_block():
    block = trimesh.creation.box(extents=(0.12, 0.08, 0.05))
    slot = trimesh.creation.box(extents=(SLOT_W, 0.1, CUT_DEPTH + 0.01))
    slot.apply_translation((SLOT_X, 0, 0.025 - CUT_DEPTH + (CUT_DEPTH + 0.01) / 2))
    pocket = trimesh.creation.box(extents=(POCKET_W, POCKET_W, CUT_DEPTH + 0.01))
    pocket.apply_translation((POCKET_X, 0, 0.025 - CUT_DEPTH + (CUT_DEPTH + 0.01) / 2))
    mesh = trimesh.boolean.difference([block, slot, pocket], engine="manifold")
    return make_object_model(
        "cut_block", mesh, density=700.0, mass_source="test density", source="imported"
    )


def _in_slot(design):
    return (np.abs(design[:, 0] - SLOT_X) < SLOT_W / 2 + 1e-9) & (design[:, 2] > -0.010 - 1e-9)


def _on_pocket_floor(design):
    inside = np.all(np.abs(design[:, :2] - [POCKET_X, 0]) < POCKET_W / 2 + 1e-9, axis=1)
    return inside & (np.abs(design[:, 2] + 0.010) < 1e-9)


def _check_labels(obj, labels):
    _, dist, _ = trimesh.proximity.closest_point(obj.mesh, labels.positions)
    assert dist.max() < 1e-6
    np.testing.assert_allclose(np.linalg.norm(labels.normals, axis=1), 1.0, atol=1e-9)
    step = 2e-4  # outward: a small step along the normal leaves the solid
    assert obj.mesh.contains(labels.positions + step * labels.normals).mean() < 0.05
    assert obj.mesh.contains(labels.positions - step * labels.normals).mean() > 0.95
    for d, a in zip(labels.directions, labels.axes, strict=True):
        np.testing.assert_array_equal(d, AXES[a])
    cosines = np.abs(np.einsum("ij,ij->i", labels.directions, labels.normals))
    assert cosines.max() <= MAX_NORMAL_COS
    assert set(labels.regions) == {"auto"} and set(labels.sources) == {"automatic"}


def test_no_label_in_a_slot_narrower_than_the_pad_or_deep_in_a_pocket():
    obj = _cut_block()
    labels = auto_labels(obj, np.random.default_rng(3), n=80)
    assert len(labels) == 80
    _check_labels(obj, labels)
    design = obj.to_design(labels.positions)
    assert not _in_slot(design).any()
    assert not _on_pocket_floor(design).any()
    # why: in the slot the pad sphere at p + r n cuts the opposite wall; the pocket floor is
    # reachable by the pad but 25 mm deep (pad centre 10 mm above the floor, top 35 mm above)
    cand = auto_candidates(obj, np.random.default_rng(3), n_candidates=4000)
    cd = obj.to_design(cand.positions)
    slot, floor = _in_slot(cd), _on_pocket_floor(cd)
    assert slot.sum() > 50 and floor.sum() > 20
    assert not cand.pad_fits[slot].any() and not cand.keep[slot].any()
    assert not cand.keep[floor].any()
    # the pocket's walls near its rim stay labelled: the depth cut is not a ban on concavities
    pocket_wall = (np.abs(np.abs(cd[:, 0] - POCKET_X) - POCKET_W / 2) < 1e-9) & (cd[:, 2] > 0.015)
    assert cand.keep[pocket_wall].mean() > 0.5


def test_access_depth_and_clearance_analytic():
    obj = _cut_block()
    # pad centre 10 mm above the pocket floor's centre: the straight way out is up, 25 mm
    floor_centre = obj.to_object(np.array([[POCKET_X, 0.0, -0.010]]))
    up = obj.to_object(np.array([[0, 0, 1.0]])) - obj.to_object(np.zeros((1, 3)))
    depth = access_depth(obj.mesh, floor_centre, up, PAD_RADIUS)
    np.testing.assert_allclose(depth, [0.025], atol=1e-9)
    # convex solid: the pad touches only at p, clearance = r exactly, depth 0
    box = get_object("box")
    p = np.array([[0.01, 0.005, 0.02], [0.04, 0.0, 0.0]])  # top face, +x face (0.08 x 0.06 x 0.04)
    n = np.array([[0, 0, 1.0], [1.0, 0, 0]])
    np.testing.assert_allclose(pad_clearance(box.mesh, p, n), PAD_RADIUS, atol=1e-12)
    np.testing.assert_allclose(access_depth(box.mesh, p, n), 0.0, atol=1e-12)
    # in the 8 mm slot the pad centre lies 2 mm beyond the opposite wall, inside the solid
    wall = obj.to_object(np.array([[SLOT_X - SLOT_W / 2, 0.0, 0.0]]))
    into_slot = obj.to_object(np.array([[1.0, 0, 0]])) - obj.to_object(np.zeros((1, 3)))
    np.testing.assert_allclose(
        pad_clearance(obj.mesh, wall, into_slot), PAD_RADIUS - SLOT_W, atol=1e-9
    )


@pytest.mark.parametrize("name", ["hammer", "mug", "torus", "banana", "tote_tool"])
def test_library_objects(name):
    obj = get_object(name)
    labels = auto_labels(obj, np.random.default_rng(0))
    assert len(labels) == 60
    _check_labels(obj, labels)


def test_deterministic_spread_and_lazy_equals_eager():
    obj = get_object("mug")
    a = auto_labels(obj, np.random.default_rng(5), n=30, n_candidates=900)
    b = auto_labels(obj, np.random.default_rng(5), n=30, n_candidates=900)
    c = auto_labels(obj, np.random.default_rng(6), n=30, n_candidates=900)
    np.testing.assert_array_equal(a.positions, b.positions)
    assert not np.array_equal(a.positions, c.positions)
    # the lazy ray test picks exactly what testing every candidate first picks
    cand = auto_candidates(obj, np.random.default_rng(5), n_candidates=900)
    kept = np.flatnonzero(cand.keep)
    eager = kept[farthest_points(cand.positions[kept], 30)]
    np.testing.assert_array_equal(a.positions, cand.positions[eager])
    # farthest-point sampling spreads: its closest pair is farther apart than a random subset's
    first = cand.positions[kept[:30]]

    def closest_pair(p):
        d = np.linalg.norm(p[:, None] - p[None], axis=2)
        return d[np.triu_indices(len(p), 1)].min()

    assert closest_pair(a.positions) > 3 * closest_pair(first)


def test_all_axes_gives_one_label_per_admissible_axis():
    obj = get_object("box")
    first = auto_labels(obj, np.random.default_rng(1), n=20)
    every = auto_labels(obj, np.random.default_rng(1), n=20, axes="all")
    # on a box face two of the three axes are tangent (cos 0), the normal's axis is not
    assert len(every) == 2 * len(first) == 40
    assert set(map(tuple, np.unique(every.positions, axis=0))) == set(map(tuple, first.positions))


def test_bad_arguments_are_one_line_errors():
    obj = get_object("box")
    with pytest.raises(ValueError, match="n=0"):
        auto_labels(obj, np.random.default_rng(0), n=0)
    with pytest.raises(ValueError, match="prefer"):
        auto_labels(obj, np.random.default_rng(0), prefer=("x",))
    # a regular octahedron's faces all face along (+-1, +-1, +-1) / sqrt(3): |axis . n| = 0.577
    # > 0.5 for every axis, so no thumb direction is admissible anywhere
    v = 0.03 * np.vstack([np.eye(3), -np.eye(3)])
    octahedron = make_object_model(
        "octahedron",
        trimesh.convex.convex_hull(v),
        mass=0.1,
        mass_source="test",
        source="imported",
    )
    with pytest.raises(
        ValueError, match=r"none of 2400 surface points is graspable.*admissible at 0"
    ):
        auto_labels(octahedron, np.random.default_rng(0))


def test_label_object_without_specs_on_a_new_object_names_the_fix():
    block = _cut_block()
    with pytest.raises(NoLabelSpecsError, match="auto_labels") as err:
        label_object(block, np.random.default_rng(0))
    assert not isinstance(err.value, KeyError) and "\n" not in str(err.value)


def test_demonstrated_pose_is_optional_and_falls_back_to_a_region_sample():
    box = get_object("box")  # the top of 'all' faces +z: z alone is never admissible there
    spec = RegionSpec("all", ((0, 0, 1),), 12)
    with pytest.raises(ValueError, match="demonstrated=False"):
        demonstrated_pose(box, spec)
    labels = label_object(box, np.random.default_rng(2), (spec,))
    assert len(labels) == 13 and labels.sources[-1] == "demonstrated"
    assert any(np.array_equal(labels.positions[-1], p) for p in labels.positions[:-1])
    none = label_object(box, np.random.default_rng(2), (spec,), demonstrated=False)
    assert len(none) == 12 and "demonstrated" not in set(none.sources)
    np.testing.assert_array_equal(none.positions, labels.positions[:-1])


@pytest.mark.meshes
@pytest.mark.skipif(not OCRTOC_FILES, reason=f"ocrtoc meshes not found at {OCRTOC}")
@pytest.mark.parametrize("path", OCRTOC_FILES, ids=lambda p: p.stem)
def test_every_shared_scan_gets_automatic_labels(path: Path):
    obj = import_object(path)
    labels = auto_labels(obj, np.random.default_rng(0))
    assert len(labels) == 60
    _check_labels(obj, labels)
