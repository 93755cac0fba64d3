"""URDF import: <mesh scale>, <inertial> mass and inertia (rotated by its rpy), collision
primitives and files, package:// paths, several links, bad values."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
import trimesh

from taskgrasp import paths
from taskgrasp.models.objects import (
    InertiaMismatchWarning,
    MassValueError,
    UrdfError,
    import_object,
    import_urdf,
)

OCRTOC = paths.project_root().parent / "shared" / "meshes" / "ocrtoc"
#: A 100 x 60 x 40 mm box mesh, read at scale 0.5: 50 x 30 x 20 mm.
BOX = (0.10, 0.06, 0.04)


def box_inertia(mass: float, size) -> np.ndarray:
    """Closed form: I_xx = m (b^2 + c^2) / 12, ..."""
    a, b, c = size
    return mass / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def write_urdf(path: Path, body: str, name: str = "thing") -> Path:
    path.write_text(f'<?xml version="1.0"?>\n<robot name="{name}">\n{body}\n</robot>\n')
    return path


def inertial(mass: float, inertia: np.ndarray, rpy: str = "0 0 0", xyz: str = "0 0 0") -> str:
    i = np.asarray(inertia, dtype=float).tolist()
    return (
        f'<inertial><origin xyz="{xyz}" rpy="{rpy}"/><mass value="{mass}"/>'
        f'<inertia ixx="{i[0][0]!r}" ixy="{i[0][1]!r}" ixz="{i[0][2]!r}" iyy="{i[1][1]!r}" '
        f'iyz="{i[1][2]!r}" izz="{i[2][2]!r}"/></inertial>'
    )


@pytest.fixture
def box_file(tmp_path) -> Path:
    path = tmp_path / "meshes" / "box.obj"
    path.parent.mkdir()
    trimesh.creation.box(BOX).export(path)
    return path


def test_scale_and_inertial_mass_are_read(tmp_path, box_file):
    scaled = np.multiply(BOX, 0.5)
    body = (
        f'<link name="body">{inertial(0.7, box_inertia(0.7, scaled))}'
        '<visual><geometry><mesh filename="meshes/box.obj" scale="0.5 0.5 0.5"/></geometry>'
        "</visual></link>"
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the URDF inertia agrees with the mesh: no warning
        obj = import_urdf(write_urdf(tmp_path / "box.urdf", body))
    assert obj.name == "thing" and obj.mass == 0.7 and "URDF <inertial>" in obj.mass_source
    # object frame: axes by increasing moment -> the longest side along x
    np.testing.assert_allclose(obj.dimensions, scaled, atol=1e-12)
    np.testing.assert_allclose(obj.inertia, box_inertia(0.7, scaled), atol=1e-12)
    assert obj.import_info["inertia_difference"] == pytest.approx(0, abs=1e-9)
    assert obj.import_info["visual"][0]["scale"] == [0.5, 0.5, 0.5]


def test_inertia_origin_rpy_rotates_the_urdf_inertia(tmp_path, box_file):
    scaled = np.multiply(BOX, 0.5)
    # the inertial frame turned 90 deg about z: its x is the box's y
    turned = box_inertia(0.7, scaled)[[1, 0, 2]][:, [1, 0, 2]]
    body = (
        f'<link name="body">{inertial(0.7, turned, rpy="0 0 1.5707963267948966")}'
        '<visual><geometry><mesh filename="meshes/box.obj" scale="0.5 0.5 0.5"/></geometry>'
        "</visual></link>"
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        obj = import_urdf(write_urdf(tmp_path / "turned.urdf", body))
    assert obj.import_info["inertia_difference"] == pytest.approx(0, abs=1e-9)
    # unrotated, the same numbers are wrong by 2 |I_xx - I_yy| / |I| and warn
    body = body.replace('rpy="0 0 1.5707963267948966"', 'rpy="0 0 0"')
    with pytest.warns(InertiaMismatchWarning, match=r"differs from the mesh's by \d+ %"):
        import_urdf(write_urdf(tmp_path / "wrong.urdf", body))


def test_collision_primitives_and_mesh_parts(tmp_path, box_file):
    body = (
        '<link name="body"><visual><geometry><mesh filename="meshes/box.obj"/></geometry>'
        '</visual><collision><origin xyz="0.02 0 0"/><geometry><box size="0.06 0.06 0.04"/>'
        '</geometry></collision><collision><origin xyz="-0.03 0 0" rpy="0 1.5707963267948966 0"/>'
        '<geometry><cylinder radius="0.02" length="0.04"/></geometry></collision></link>'
    )
    obj = import_urdf(write_urdf(tmp_path / "prims.urdf", body), density=500)
    assert len(obj.parts) == 2 and all(p.is_convex for p in obj.parts)
    assert obj.import_info["collision"] == "given"
    assert [e["kind"] for e in obj.import_info["collision_elements"]] == ["box", "cylinder"]
    design = [p.copy().apply_transform(obj.T_design_object) for p in obj.parts]
    box = min(design, key=lambda p: abs(p.volume - 0.06 * 0.06 * 0.04))
    np.testing.assert_allclose(box.bounds, [[-0.01, -0.03, -0.02], [0.05, 0.03, 0.02]], atol=1e-9)
    assert obj.mass == pytest.approx(500 * np.prod(BOX), rel=1e-9)


def test_package_paths_are_found_beside_the_urdf_or_reported(tmp_path, box_file):
    urdf_dir = tmp_path / "urdf"
    urdf_dir.mkdir()
    body = (
        '<link name="l"><visual><geometry><mesh filename="package://pkg/meshes/box.obj"/>'
        "</geometry></visual></link>"
    )
    obj = import_urdf(write_urdf(urdf_dir / "pkg.urdf", body))
    np.testing.assert_allclose(np.sort(obj.dimensions), np.sort(BOX), atol=1e-12)
    missing = body.replace("meshes/box.obj", "meshes/gone.obj")
    with pytest.raises(UrdfError, match=r"'package://pkg/meshes/gone.obj' not found.*Fix:"):
        import_urdf(write_urdf(urdf_dir / "missing.urdf", missing))


def test_several_links_need_a_choice(tmp_path, box_file):
    link = (
        '<link name="{}"><visual><geometry><box size="0.05 0.04 0.03"/></geometry></visual></link>'
    )
    path = write_urdf(tmp_path / "two.urdf", link.format("a") + link.format("b"))
    with pytest.raises(UrdfError, match=r"2 links have geometry.*link='a'"):
        import_urdf(path)
    assert import_urdf(path, link="b").import_info["link"] == "b"


@pytest.mark.parametrize(
    "mass, expected",
    [("-2", r"mass value> -2.0 \(float\); expected a finite number > 0"),
     ("heavy", r"mass value> 'heavy' \(str\); expected a finite number > 0")],
)  # fmt: skip
def test_bad_urdf_mass_is_one_clear_error(tmp_path, mass, expected):
    body = (
        f'<link name="l"><inertial><mass value="{mass}"/></inertial><visual><geometry>'
        '<box size="0.05 0.04 0.03"/></geometry></visual></link>'
    )
    with pytest.raises(MassValueError, match=expected):
        import_urdf(write_urdf(tmp_path / "bad.urdf", body))


def test_not_a_urdf(tmp_path):
    with pytest.raises(UrdfError, match="not valid XML"):
        import_urdf(write_urdf(tmp_path / "broken.urdf", "<link"))
    with pytest.raises(Exception, match="is a directory, not a URDF file"):
        import_urdf(tmp_path)


@pytest.mark.meshes
@pytest.mark.skipif(not OCRTOC.is_dir(), reason=f"ocrtoc meshes not found at {OCRTOC}")
def test_scanned_drill_urdf_at_half_scale(tmp_path):
    mesh = OCRTOC / "power_drill.obj"
    body = (
        f'<link name="drill"><inertial><mass value="0.9"/></inertial><visual><geometry>'
        f'<mesh filename="{mesh}" scale="0.5 0.5 0.5"/></geometry></visual><collision>'
        f'<geometry><mesh filename="{mesh}" scale="0.5 0.5 0.5"/></geometry></collision></link>'
    )
    # no <origin> in the <inertial>: the COM is taken at the link origin, which is not the
    # mesh's centre of mass (half of the full-size drill's COM offset)
    with pytest.warns(InertiaMismatchWarning, match=r"mm from the mesh's centre of mass"):
        obj = import_urdf(write_urdf(tmp_path / "drill.urdf", body))
    full = import_object(mesh)
    assert obj.import_info["com_offset_m"] == pytest.approx(
        0.5 * np.linalg.norm(full.T_design_object[:3, 3]), rel=1e-9
    )
    np.testing.assert_allclose(obj.dimensions, 0.5 * full.dimensions, rtol=1e-9)
    assert obj.mass == 0.9 and obj.volume == pytest.approx(full.volume / 8, rel=1e-9)
    assert len(obj.parts) == len(full.parts)  # the collision file's V-HACD parts
    assert obj.import_info["collision_elements"][0]["collision"] == "file_parts"
