"""Object library and mesh import: mass properties against trimesh and closed forms, frames,
every ocrtoc mesh, and bad input (millimetres, no volume, non-manifold, holes)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from taskgrasp import paths
from taskgrasp.models.objects import (
    OBJECTS,
    PRIMITIVES,
    TABLE4,
    TASK_TOOLS,
    MeshUnitsError,
    NonManifoldError,
    NotWatertightError,
    ZeroVolumeError,
    get_object,
    mass_properties,
)
from taskgrasp.models.objects.library import YCB_MASSES
from taskgrasp.models.objects.mesh_import import import_object

OCRTOC = paths.project_root().parent / "shared" / "meshes" / "ocrtoc"
OCRTOC_FILES = sorted(OCRTOC.glob("*.obj")) if OCRTOC.is_dir() else []


def test_library_has_table4_tools_and_primitives():
    assert len(TABLE4) == 19 and len(TASK_TOOLS) == 5 and len(PRIMITIVES) == 5
    assert set(OBJECTS) == set(TABLE4) | set(TASK_TOOLS) | set(PRIMITIVES)


@pytest.mark.parametrize("name", sorted(OBJECTS))
def test_object_frame_mass_properties_match_trimesh(name):
    obj = get_object(name)
    mesh = obj.mesh
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    peer = mesh.copy()
    peer.density = obj.mass / peer.volume
    assert peer.mass == pytest.approx(obj.mass, rel=1e-9)
    np.testing.assert_allclose(peer.center_mass, 0.0, atol=1e-9)  # COM at the origin
    np.testing.assert_allclose(obj.inertia, peer.moment_inertia, rtol=0, atol=1e-9 * obj.mass)
    # principal axes: the inertia is diagonal, moments increasing along x, y, z
    off = obj.inertia - np.diag(np.diag(obj.inertia))
    assert np.abs(off).max() <= 1e-8 * np.trace(obj.inertia)
    assert np.all(np.diff(np.diag(obj.inertia)) >= -1e-9 * np.trace(obj.inertia))
    assert np.linalg.det(obj.T_design_object[:3, :3]) == pytest.approx(1.0)
    # characteristic length = largest COM-to-surface distance (a vertex, for a polyhedron)
    radii = np.linalg.norm(trimesh.sample.sample_surface(mesh, 4000, seed=1)[0], axis=1)
    assert radii.max() <= obj.characteristic_length + 1e-12
    assert obj.characteristic_length == pytest.approx(
        np.linalg.norm(mesh.vertices, axis=1).max(), rel=1e-12
    )
    assert radii.max() > 0.8 * obj.characteristic_length
    np.testing.assert_allclose(obj.dimensions, mesh.extents)
    assert 0.005 < obj.dimensions.max() < 0.5 and 0.001 < obj.mass < 3.0


@pytest.mark.parametrize("name", sorted(YCB_MASSES))
def test_published_ycb_masses_are_used_exactly(name):
    published = {
        "banana": 0.066,
        "mug": 0.118,
        "hammer": 0.665,
        "kitchen_knife": 0.031,
        "frying_pan": 0.950,
        "screwdriver": 0.097,
        "power_drill": 0.895,
        "spoon": 0.030,
    }  # fmt: skip  (shared/reference/MODELS.md)
    assert get_object(name).mass == published[name]


def test_cup_density_mass_within_the_ycb_cup_range():
    assert 0.013 <= get_object("cup").mass <= 0.038  # MODELS.md: YCB cups 0.013-0.038 kg


def _closed_forms(name):
    """(mass from density x exact volume, principal moments) of the primitives' design dims."""
    rho = 1000.0
    if name == "sphere":
        r = 0.04
        m = rho * 4 / 3 * np.pi * r**3
        return m, np.full(3, 0.4 * m * r**2)
    if name == "box":
        a, b, c = 0.08, 0.06, 0.04
        m = rho * a * b * c
        return m, np.sort([m / 12 * (b * b + c * c), m / 12 * (a * a + c * c),
                           m / 12 * (a * a + b * b)])  # fmt: skip
    if name == "cylinder":
        r, h = 0.03, 0.10
        m = rho * np.pi * r * r * h
        return m, np.sort([m / 12 * (3 * r * r + h * h)] * 2 + [m * r * r / 2])
    if name == "cone":  # about the COM (h/4 above the base)
        r, h = 0.04, 0.10
        m = rho * np.pi * r * r * h / 3
        return m, np.sort([3 / 20 * m * r * r + 3 / 80 * m * h * h] * 2 + [0.3 * m * r * r])
    if name == "torus":
        big, r = 0.05, 0.015
        m = rho * 2 * np.pi**2 * big * r * r
        axial = m * (big * big + 0.75 * r * r)
        return m, np.sort([axial, m * (big * big / 2 + 5 / 8 * r * r),
                           m * (big * big / 2 + 5 / 8 * r * r)])  # fmt: skip
    raise KeyError(name)


@pytest.mark.parametrize("name", PRIMITIVES)
def test_primitives_match_closed_forms(name):
    obj = get_object(name)
    mass, moments = _closed_forms(name)
    # tessellation: the icosphere / 128-gon meshes are within 1.5 % of the exact solids
    assert obj.mass == pytest.approx(mass, rel=0.015)
    np.testing.assert_allclose(np.diag(obj.inertia) / obj.mass, moments / mass, rtol=0.02)


def test_mass_properties_of_an_offset_rotated_box_are_exact():
    rot = trimesh.transformations.random_rotation_matrix(np.random.default_rng(3).random(3))
    rot[:3, 3] = (0.3, -0.2, 0.1)
    box = trimesh.creation.box(extents=(0.1, 0.2, 0.3), transform=rot)
    volume, com, inertia = mass_properties(box.vertices, box.faces, 6.0)
    assert volume == pytest.approx(0.006, rel=1e-12)
    np.testing.assert_allclose(com, (0.3, -0.2, 0.1), atol=1e-12)
    local = np.diag([6 / 12 * (0.04 + 0.09), 6 / 12 * (0.01 + 0.09), 6 / 12 * (0.01 + 0.04)])
    np.testing.assert_allclose(inertia, rot[:3, :3] @ local @ rot[:3, :3].T, atol=1e-12)


def test_export_obj_round_trips(tmp_path: Path):
    obj = get_object("mug")
    back = trimesh.load(obj.export_obj(tmp_path / "mug.obj"), force="mesh")
    assert back.volume == pytest.approx(obj.volume, rel=1e-6)
    parts = import_object(obj.export_parts_obj(tmp_path / "mug_parts.obj"))
    assert len(parts.parts) == len(obj.parts)


def test_exported_obj_files_load_in_pybullet(tmp_path: Path):
    import pybullet

    obj = get_object("hammer")
    client = pybullet.connect(pybullet.DIRECT)
    try:
        for path, flags in (
            (obj.export_parts_obj(tmp_path / "parts.obj"), 0),
            (obj.export_obj(tmp_path / "mesh.obj"), pybullet.GEOM_FORCE_CONCAVE_TRIMESH),
        ):
            shape = pybullet.createCollisionShape(
                pybullet.GEOM_MESH, fileName=str(path), flags=flags, physicsClientId=client
            )
            assert shape >= 0
            body = pybullet.createMultiBody(0, shape, physicsClientId=client)
            lo, hi = pybullet.getAABB(body, physicsClientId=client)
            # pybullet pads AABBs by its collision margin (a few mm)
            np.testing.assert_allclose(np.subtract(hi, lo), obj.dimensions, atol=0.01)
    finally:
        pybullet.disconnect(client)


@pytest.mark.meshes
@pytest.mark.skipif(not OCRTOC_FILES, reason=f"ocrtoc meshes not found at {OCRTOC}")
@pytest.mark.parametrize("path", OCRTOC_FILES, ids=lambda p: p.stem)
def test_every_ocrtoc_mesh_imports(path: Path):
    obj = import_object(path, licence="MIT")
    raw = trimesh.load(path, force="mesh")
    assert len(obj.parts) >= 1 and all(p.is_convex for p in obj.parts)
    assert obj.mesh.is_watertight and obj.volume > 0
    assert 0.05 < obj.dimensions.max() < 0.4  # household objects, metres
    # the surface is the union of the parts: at least the largest part, at most their sum
    vols = [p.volume for p in obj.parts]
    assert max(vols) * (1 - 1e-6) <= obj.volume <= sum(vols) * (1 + 1e-6)
    np.testing.assert_allclose(np.sort(obj.mesh.extents), np.sort(raw.extents), atol=0.02)
    peer = obj.mesh.copy()
    peer.density = obj.density
    np.testing.assert_allclose(obj.inertia, peer.moment_inertia, atol=1e-9 * obj.mass)


@pytest.mark.meshes
@pytest.mark.skipif(not OCRTOC_FILES, reason=f"ocrtoc meshes not found at {OCRTOC}")
def test_ocrtoc_mug_in_millimetres_is_refused_then_accepted(tmp_path: Path):
    src = OCRTOC / "mug.obj"
    scaled = tmp_path / "mug_mm.obj"
    scaled.write_text(
        "\n".join(
            "v " + " ".join(str(1000 * float(x)) for x in line.split()[1:4])
            if line.startswith("v ")
            else line
            for line in src.read_text().splitlines()
        )
    )
    with pytest.raises(MeshUnitsError, match=r"millimetres.*units='mm'"):
        import_object(scaled)
    mm = import_object(scaled, units="mm")
    assert mm.volume == pytest.approx(import_object(src).volume, rel=1e-6)


def test_box_in_millimetres_gives_the_units_error(tmp_path: Path):
    path = tmp_path / "box.stl"
    trimesh.creation.box(extents=(80.0, 60.0, 40.0)).export(path)
    with pytest.raises(MeshUnitsError, match="units='mm'"):
        import_object(path)
    assert import_object(path, units="mm").volume == pytest.approx(80 * 60 * 40 * 1e-9)


def test_flat_closed_mesh_has_no_volume(tmp_path: Path):
    # a double-sided square: every edge has two faces (closed), but it encloses nothing
    path = tmp_path / "sheet.obj"
    path.write_text(
        "v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nf 1 2 3\nf 1 3 4\nf 2 1 4\nf 2 4 3\n"
    )
    with pytest.raises(ZeroVolumeError, match="volume"):
        import_object(path)
    with pytest.raises(ZeroVolumeError, match="flat"):
        import_object(path, repair="convex_hull")


def test_two_flat_parts_have_no_volume(tmp_path: Path):
    path = tmp_path / "parts.obj"
    path.write_text(
        "o a\nv 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf 1 2 3\n"
        "o b\nv 0 0 0.05\nv 0.1 0 0.05\nv 0 0.1 0.05\nf 4 5 6\n"
    )
    with pytest.raises(ZeroVolumeError, match="part 0 is flat"):
        import_object(path)


def test_non_manifold_mesh_is_refused(tmp_path: Path):
    # two tetrahedra sharing one edge plus a fin on it: the edge has 3+ faces
    a = trimesh.creation.box(extents=(0.05, 0.05, 0.05))
    b = a.copy()
    b.apply_translation((0.05, 0.05, 0))  # touches a along one edge only
    merged = trimesh.util.concatenate([a, b])
    path = tmp_path / "nonmanifold.ply"
    merged.export(path)
    with pytest.raises(NonManifoldError, match="more than two faces"):
        import_object(path)


def test_open_mesh_without_repair_is_refused(tmp_path: Path):
    box = trimesh.creation.box(extents=(0.05, 0.05, 0.05))
    box.update_faces(np.arange(len(box.faces)) != 0)  # punch a hole
    path = tmp_path / "open.stl"
    box.export(path)
    with pytest.raises(NotWatertightError, match="repair="):
        import_object(path, repair="none")
    fixed = import_object(path)  # a one-triangle hole is filled
    assert fixed.volume == pytest.approx(0.05**3, rel=1e-6)  # STL stores float32


def test_unknown_format_names_the_supported_ones(tmp_path: Path):
    path = tmp_path / "object.xyz"
    path.write_text("")
    with pytest.raises(ValueError, match="obj, stl, ply, glb"):
        import_object(path)


def test_glb_imports(tmp_path: Path):
    path = tmp_path / "cyl.glb"
    trimesh.creation.cylinder(radius=0.03, height=0.1, sections=64).export(path)
    obj = import_object(path, mass=0.2)
    assert obj.mass == 0.2 and obj.dimensions.max() == pytest.approx(0.1)
