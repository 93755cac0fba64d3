"""Convex decomposition: an analytic concave solid (a U block), the hull warning, the
collision geometry chosen on import, and the surface deviation on a concave scanned drill."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
import trimesh

import taskgrasp.sim.vhacd  # noqa: F401  (registers method="vhacd")
from taskgrasp import paths
from taskgrasp.models.objects import ConvexHullWarning, import_object
from taskgrasp.models.objects.decompose import (
    DECOMPOSERS,
    DecompositionError,
    compare_decompositions,
    decompose,
    decomposition_quality,
    hull_excess,
    outer_surface_points,
    surface_deviation,
)

OCRTOC = paths.project_root().parent / "shared" / "meshes" / "ocrtoc"


def u_block() -> trimesh.Trimesh:
    """A 120 x 80 x 30 mm block with an 80 mm wide, 50 mm deep slot through it (a U).

    Volume 0.12*0.08*0.03 - 0.08*0.05*0.03 = 1.68e-4 m^3; its hull is the block, 2.88e-4 m^3.
    """
    block = trimesh.creation.box((0.12, 0.08, 0.03))
    slot = trimesh.creation.box(
        (0.08, 0.06, 0.04), transform=trimesh.transformations.translation_matrix((0, 0.02, 0))
    )
    return trimesh.boolean.difference([block, slot], engine="manifold")


@pytest.fixture(scope="module")
def u_mesh() -> trimesh.Trimesh:
    return u_block()


@pytest.fixture(scope="module")
def u_parts(u_mesh) -> list[trimesh.Trimesh]:
    return decompose(u_mesh, "coacd")


def test_hull_excess_is_analytic(u_mesh):
    assert hull_excess(u_mesh) == pytest.approx(2.88 / 1.68 - 1, rel=1e-9)
    assert hull_excess(trimesh.creation.box((0.1, 0.05, 0.02))) == pytest.approx(0, abs=1e-9)


def test_coacd_parts_are_convex_and_fill_the_u(u_mesh, u_parts):
    assert 3 <= len(u_parts) <= 6
    for part in u_parts:
        assert part.is_watertight and part.is_convex
        assert part.volume == pytest.approx(part.convex_hull.volume, rel=1e-9)
    rows = compare_decompositions(u_mesh, {"hull": {"method": "hull"}}, n_points=2000)
    q = decomposition_quality(u_mesh, u_parts, n_points=2000)
    assert q.volume_ratio == pytest.approx(1.0, abs=0.01)
    assert q.excess < 0.01 and q.missing < 0.01
    assert q.out_max < 5e-4  # a finger on a part is within 0.5 mm of the U
    # the hull: 12/7 of the volume; its farthest outer point is the slot's mouth, 40 mm from
    # the slot's walls (x = +-0.04)
    assert rows[0].volume_ratio == pytest.approx(2.88 / 1.68, rel=1e-9)
    assert 0.035 < rows[0].out_max <= 0.04 + 1e-9


def test_coacd_is_deterministic_for_a_seed(u_mesh, u_parts):
    again = decompose(u_mesh, "coacd")
    assert len(again) == len(u_parts)
    for a, b in zip(again, u_parts, strict=True):
        np.testing.assert_array_equal(np.sort(a.vertices, axis=0), np.sort(b.vertices, axis=0))


def test_vhacd_parts_are_convex_and_close_to_the_volume(u_mesh):
    parts = decompose(u_mesh, "vhacd")  # default 200k voxels: 4 parts, ratio 1.09 measured
    assert len(parts) >= 3 and all(p.is_convex for p in parts)
    q = decomposition_quality(u_mesh, parts, n_points=1000)
    # voxelised: the parts grow the surface by about half a voxel, never by the slot
    assert q.volume_ratio == pytest.approx(1.0, abs=0.15) and q.missing < 0.02


def test_unknown_or_unregistered_method_says_what_to_use(u_mesh, monkeypatch):
    with pytest.raises(DecompositionError, match=r"expected one of .*method='coacd'"):
        decompose(u_mesh, "nope")
    monkeypatch.delitem(DECOMPOSERS, "vhacd")
    with pytest.raises(DecompositionError, match=r"taskgrasp\.sim\.vhacd"):
        decompose(u_mesh, "vhacd")


def test_outer_surface_points_drop_faces_between_parts():
    # two unit cubes side by side: the shared face x = 0 is inside, not outer surface
    a = trimesh.creation.box(
        (1, 1, 1), transform=trimesh.transformations.translation_matrix((-0.5, 0, 0))
    )
    b = trimesh.creation.box(
        (1, 1, 1), transform=trimesh.transformations.translation_matrix((0.5, 0, 0))
    )
    points = outer_surface_points([a, b], 6000, np.random.default_rng(0))
    assert not np.any(np.abs(points[:, 0]) < 1e-9)
    assert len(points) == pytest.approx(6000 * 10 / 12, rel=0.05)  # 10 of 12 unit faces
    box = trimesh.creation.box((2, 1, 1))
    assert surface_deviation(points, box).max() < 1e-9


@pytest.fixture(scope="module")
def u_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("u") / "u_part.obj"
    u_block().export(path)
    return path


def test_import_auto_decomposes_a_concave_single_part(u_file):
    obj = import_object(u_file)
    assert obj.import_info["collision"] == "coacd" and len(obj.parts) >= 3
    assert obj.import_info["hull_excess"] == pytest.approx(5 / 7, rel=1e-6)
    assert "coacd decomposition" in obj.description and "seed=0" in obj.description
    assert sum(p.volume for p in obj.parts) == pytest.approx(obj.volume, rel=0.01)


def test_import_hull_warns_with_the_excess_and_the_fix(u_file):
    with pytest.warns(ConvexHullWarning, match=r"71 % more volume.*decompose='auto'"):
        obj = import_object(u_file, decompose="hull")
    assert len(obj.parts) == 1 and obj.import_info["collision"] == "hull"


def test_convex_mesh_keeps_its_hull_without_warning(tmp_path):
    path = tmp_path / "box.stl"
    trimesh.creation.box((0.1, 0.05, 0.02)).export(path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for how in ("auto", "hull"):
            obj = import_object(path, decompose=how)
            assert len(obj.parts) == 1 and obj.import_info["collision"] == "hull"


@pytest.mark.meshes
@pytest.mark.skipif(not OCRTOC.is_dir(), reason=f"ocrtoc meshes not found at {OCRTOC}")
def test_scanned_drill_parts_follow_the_true_surface(tmp_path):
    """The drill scan's surface as one single-part OBJ: hull 74 % too big, CoACD parts within
    1.5 mm (measured: max 1.0 mm, 95th percentile 0.05 mm; the hull: 57 mm)."""
    surface = import_object(OCRTOC / "power_drill.obj").design_mesh
    path = tmp_path / "drill_single.obj"
    surface.export(path)
    obj = import_object(path)
    assert obj.import_info["collision"] == "coacd"
    assert obj.import_info["hull_excess"] == pytest.approx(0.744, abs=0.01)
    rng = np.random.default_rng(0)
    points = outer_surface_points(list(obj.parts), 4000, rng)
    distance = surface_deviation(points, obj.mesh)
    assert distance.max() < 1.5e-3 and np.percentile(distance, 95) < 2.5e-4
    hull = surface_deviation(outer_surface_points([obj.mesh.convex_hull], 4000, rng), obj.mesh)
    assert hull.max() > 0.03


def test_pybullet_sees_the_slot_only_with_the_decomposition(u_file, tmp_path):
    """A ray down the U's slot (design y from +0.1 to -0.1 at x = z = 0) hits the slot's
    bottom (y = -0.01) on the decomposed parts, the hull's top face (y = +0.04) on the hull,
    each about 1 mm early: pybullet's collision margin around convex shapes (measured
    1.01 mm)."""
    import pybullet

    client = pybullet.connect(pybullet.DIRECT)
    try:
        for how, expected in (("auto", -0.01), ("hull", 0.04)):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ConvexHullWarning)
                obj = import_object(u_file, decompose=how)
            path = obj.export_parts_obj(tmp_path / f"u_{how}.obj")
            shape = pybullet.createCollisionShape(
                pybullet.GEOM_MESH, fileName=str(path), physicsClientId=client
            )
            body = pybullet.createMultiBody(0, shape, physicsClientId=client)
            start, end = obj.to_object(np.array([[0, 0.1, 0], [0, -0.1, 0]]))
            hit = pybullet.rayTest(start.tolist(), end.tolist(), physicsClientId=client)[0]
            assert hit[0] == body
            hit_design = obj.to_design(np.array([hit[3]]))[0]
            assert 0 < hit_design[1] - expected < 1.5e-3
            pybullet.removeBody(body, physicsClientId=client)
    finally:
        pybullet.disconnect(client)
