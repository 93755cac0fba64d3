"""Thumb-placement labels: on the surface, outward unit normals, admissible unit directions
along object axes, Fig. 40's 161 tote-handle labels, deterministic datasets."""

from __future__ import annotations

import dataclasses

import numpy as np
import pyarrow as pa
import pytest
import trimesh

from taskgrasp.catalog import build_dataset, generate_table
from taskgrasp.data.recipes import DatasetRecipe
from taskgrasp.data.schemas import SCHEMAS
from taskgrasp.data.store import DatasetStore
from taskgrasp.models.objects import OBJECTS, get_object
from taskgrasp.models.objects.labels import (
    AXES,
    LABEL_SPECS,
    MAX_NORMAL_COS,
    RegionSpec,
    label_object,
    sample_region,
)


def test_every_library_object_has_label_specs():
    assert set(LABEL_SPECS) == set(OBJECTS)
    assert MAX_NORMAL_COS == 0.5


@pytest.mark.parametrize("name", sorted(OBJECTS))
def test_labels_lie_on_the_surface_with_outward_normals(name):
    obj = get_object(name)
    labels = label_object(obj, np.random.default_rng(7))
    assert len(labels) == sum(s.n for s in LABEL_SPECS[name]) + 1
    _, dist, tri = trimesh.proximity.closest_point(obj.mesh, labels.positions)
    assert dist.max() < 1e-6
    np.testing.assert_allclose(np.linalg.norm(labels.normals, axis=1), 1.0, atol=1e-9)
    # outward: a small step along the normal leaves the solid, a step against it enters
    step = 2e-4
    outside = obj.mesh.contains(labels.positions + step * labels.normals)
    inside = obj.mesh.contains(labels.positions - step * labels.normals)
    assert outside.mean() < 0.05 and inside.mean() > 0.95  # thin walls/edges allow a few
    np.testing.assert_allclose(np.linalg.norm(labels.directions, axis=1), 1.0, atol=1e-12)
    for d, a in zip(labels.directions, labels.axes, strict=True):
        np.testing.assert_array_equal(d, AXES[a])  # along an object axis
    cosines = np.abs(np.einsum("ij,ij->i", labels.directions, labels.normals))
    assert cosines.max() <= 0.5  # roughly tangent: >= 60 deg from the normal (labels.py)
    assert list(labels.sources).count("demonstrated") == 1


def test_tote_handle_has_161_labels_coloured_y_on_top_and_z_on_the_sides():
    obj = get_object("tote_tool")
    labels = label_object(obj, np.random.default_rng(0))
    handle = labels.regions == "handle"
    assert handle.sum() == 161  # dissertation 6.3.2: 161 labels on the handle
    # the bar runs along object x (the long axis); its top takes y, its sides z (Fig. 40)
    design_normals = labels.normals[handle] @ obj.T_design_object[:3, :3].T
    top = design_normals[:, 2] > 0.9
    side = np.abs(design_normals[:, 1]) > 0.9
    assert top.any() and side.any()
    design_dirs = labels.directions[handle] @ obj.T_design_object[:3, :3].T
    np.testing.assert_allclose(np.abs(design_dirs[top, 1]), 1.0)
    np.testing.assert_allclose(np.abs(design_dirs[side, 2]), 1.0)


def test_impossible_region_is_a_clear_error():
    box = get_object("box")  # 0.08 x 0.06 x 0.04 m: object axes = design axes
    top = dataclasses.replace(box, regions={"top": ((-1, -1, 0.02 - 1e-9), (1, 1, 1))})
    p, n, a = sample_region(top, RegionSpec("top", ((1, 0, 0),), 20), np.random.default_rng(0))
    np.testing.assert_allclose(n, [[0, 0, 1]] * 20, atol=1e-12)
    assert set(a) == {"+x"} and np.allclose(p[:, 2], 0.02)
    with pytest.raises(ValueError, match="admissible labels"):  # z is the top's normal
        sample_region(top, RegionSpec("top", ((0, 0, 1),), 5), np.random.default_rng(0))
    with pytest.raises(KeyError, match="no region"):
        sample_region(box, RegionSpec("handle", ((1, 0, 0),), 5), np.random.default_rng(0))


def test_labels_are_deterministic_per_seed():
    obj = get_object("mug")
    a = label_object(obj, np.random.default_rng(5))
    b = label_object(obj, np.random.default_rng(5))
    c = label_object(obj, np.random.default_rng(6))
    np.testing.assert_array_equal(a.positions, b.positions)
    assert not np.array_equal(a.positions, c.positions)


def _recipe(name, kind, builder, objects):
    return DatasetRecipe(
        name=name,
        version="1.0.0",
        kind=kind,
        builder=builder,
        source="synthetic",
        seed=11,
        params={"objects": objects},
    )


@pytest.mark.parametrize(
    ("name", "builder"), [("object_set", "object_library"), ("thumb_placements", "thumb_labels")]
)
def test_datasets_build_twice_with_the_same_digest(tmp_path, name, builder):
    objects = ["mug", "tote_tool", "sphere", "hammer"]
    recipe = _recipe(name, name, builder, objects)
    first = build_dataset(DatasetStore(str(tmp_path / "a")), recipe)
    second = build_dataset(DatasetStore(str(tmp_path / "b")), recipe)
    assert first.digest == second.digest and first.num_rows == second.num_rows
    table = DatasetStore(str(tmp_path / "a")).load(first.ref)
    assert table.schema.equals(SCHEMAS[name])
    other = generate_table(
        DatasetRecipe(**{**recipe.__dict__, "seed": 12, "params": {"objects": objects}})
    )
    if name == "thumb_placements":  # the seed moves the sampled points
        assert not other.equals(table)
    else:  # the library is procedural: the seed changes nothing
        assert other.equals(table)


def test_object_set_rows_match_the_models():
    table = generate_table(_recipe("object_set", "object_set", "object_library", ["hammer"]))
    row = table.to_pylist()[0]
    obj = get_object("hammer")
    assert row["mass"] == obj.mass == 0.665
    np.testing.assert_allclose(np.reshape(row["inertia"], (3, 3)), obj.inertia)
    np.testing.assert_allclose(row["dimensions"], obj.dimensions)
    assert row["characteristic_length"] == obj.characteristic_length
    assert row["source"] == "procedural" and "YCB" in row["mass_source"]
    assert pa.types.is_fixed_size_list(table.schema.field("inertia").type)


def test_unknown_object_in_a_recipe_is_named():
    with pytest.raises(ValueError, match="teapot"):
        generate_table(_recipe("object_set", "object_set", "object_library", ["teapot"]))


def test_object_set_configs_name_library_objects():
    from omegaconf import OmegaConf

    from taskgrasp import paths

    for path in sorted((paths.conf_dir() / "object_set").glob("*.yaml")):
        names = OmegaConf.load(path).names
        assert names and set(names) <= set(OBJECTS), path


@pytest.mark.meshes
def test_labels_on_an_imported_ocrtoc_mesh():
    from taskgrasp import paths
    from taskgrasp.models.objects.mesh_import import import_object

    path = paths.project_root().parent / "shared" / "meshes" / "ocrtoc" / "power_drill.obj"
    if not path.is_file():
        pytest.skip(f"ocrtoc meshes not found at {path.parent}")
    obj = import_object(path)
    labels = label_object(obj, np.random.default_rng(1), (RegionSpec("all", ((1, 0, 0),), 30),))
    _, dist, _ = trimesh.proximity.closest_point(obj.mesh, labels.positions)
    assert len(labels) == 31 and dist.max() < 1e-6
    assert np.abs(np.einsum("ij,ij->i", labels.directions, labels.normals)).max() <= 0.5
