"""Mapping a task onto another object (analytic cases) and refusing a task of another tool."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from taskgrasp.kinematics.builtin_motions import light_bulb_screw
from taskgrasp.models.objects import get_object
from taskgrasp.models.objects.library import build_object
from taskgrasp.models.objects.mesh_import import import_object
from taskgrasp.models.objects.model import make_object_model
from taskgrasp.tasks.mapping import (
    TaskToolMismatchError,
    check_task_tool,
    map_task_motion,
    map_task_wrenches,
    scale_factors,
)
from taskgrasp.tasks.wrench_spec import G, WrenchSpec, wrench_task


def variant(name, source, *, scale=1.0, rotation=None, mass=None):
    """``source``'s design mesh scaled (same density) and/or rotated: a new object."""
    mesh = source.design_mesh.copy()
    mesh.apply_scale(scale)
    if rotation is not None:
        M = np.eye(4)
        M[:3, :3] = rotation
        mesh.apply_transform(M)
    kw = {"mass": mass} if mass is not None else {"density": source.density}
    return make_object_model(name, mesh, mass_source="test", source="imported", **kw)


def spec(*components):
    return WrenchSpec.from_dict({"frame": "object", "components": list(components)}, name="t")


def test_a_pure_weight_twc_maps_exactly_onto_the_targets_weight():
    src, tgt = get_object("hammer"), get_object("screwdriver")
    weight = spec({"type": "weight", "frequency": 1, "up": [0.2, 0.3, 1.0], "tilt_deg": [0, 80]})
    w_src = wrench_task(weight, src, np.random.default_rng(0), 300)
    w_tgt = wrench_task(weight, tgt, np.random.default_rng(0), 300)
    for scale in ("mass", "mass_size"):
        mapped = map_task_wrenches(w_src, src, tgt, scale=scale)
        np.testing.assert_allclose(mapped, w_tgt, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(
        np.linalg.norm(mapped[:, :3], axis=1), tgt.mass * G, rtol=1e-12
    )  # the screwdriver's weight, not the hammer's
    np.testing.assert_array_equal(map_task_wrenches(w_src, src, tgt, scale="none"), w_src)


def test_mass_size_maps_a_force_at_a_point_onto_the_scaled_point():
    src = get_object("hammer")
    s = 1.3
    tgt = variant("big_hammer", src, scale=s)
    k_f, k_t = scale_factors(src, tgt, "mass_size")
    np.testing.assert_allclose([k_f, k_t], [s**3, s**4], rtol=1e-6)  # same density
    r, F = np.array([0.1, 0.02, 0.01]), 7.0
    push = {"type": "force", "frequency": 1, "direction": [0.3, -1, 0.2], "magnitude": F}
    w_src = wrench_task(spec({**push, "point": list(r)}), src, np.random.default_rng(0), 5)
    # the same push of a tool s times larger: k_f times the force at the point s r
    w_tgt = wrench_task(
        spec({**push, "point": list(s * r), "magnitude": k_f * F}), tgt, np.random.default_rng(0), 5
    )
    np.testing.assert_allclose(map_task_wrenches(w_src, src, tgt), w_tgt, rtol=1e-5, atol=1e-12)


def test_mass_rule_keeps_the_lever_arm():
    src = get_object("hammer")
    tgt = variant("heavy_hammer", src, mass=2.0 * src.mass)
    w = np.array([[1.0, 2.0, 3.0, 0.1, 0.2, 0.3]])
    np.testing.assert_allclose(map_task_wrenches(w, src, tgt, scale="mass"), 2.0 * w)


def test_rotation_keeps_the_physical_wrench_in_the_world():
    src = get_object("mug")
    M = Rotation.from_euler("zyx", [0.4, 1.1, -0.3]).as_matrix()
    tgt = variant("turned_mug", src, rotation=M)
    # the same physical mug, modelled turned by M: object frames relate by
    R = tgt.T_design_object[:3, :3].T @ M @ src.T_design_object[:3, :3]
    w = np.random.default_rng(1).normal(size=(20, 6))
    mapped = map_task_wrenches(w, src, tgt, R_target_source=R)
    to_file_t, to_file_s = tgt.T_design_object[:3, :3], M @ src.T_design_object[:3, :3]
    for cols in (slice(0, 3), slice(3, 6)):  # forces and torques
        np.testing.assert_allclose(
            mapped[:, cols] @ to_file_t.T, w[:, cols] @ to_file_s.T, atol=1e-12
        )
    assert np.isclose(scale_factors(src, tgt)[1], 1.0)  # same object: no size change


def test_a_registration_rotation_rotates_forces_and_torques():
    h = get_object("hammer")
    R = Rotation.from_rotvec([0.3, -1.2, 0.5]).as_matrix()
    assert not np.allclose(R, R.T)
    w = np.array([[1.0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 2.0, 0]])
    mapped = map_task_wrenches(w, h, h, R_target_source=R)
    np.testing.assert_allclose(mapped[0, :3], R[:, 0], atol=1e-15)  # v_target = R v_source
    np.testing.assert_allclose(mapped[1, 3:], 2.0 * R[:, 1], atol=1e-15)


def test_a_rigid_transform_moves_the_torque_reference():
    src = tgt = get_object("hammer")
    T = np.eye(4)
    T[:3, 3] = [0.0, 0.1, 0.0]  # the source COM sits 0.1 m along +y of the target's
    w = np.array([[1.0, 0, 0, 0, 0, 0]])
    # (0, 0.1, 0) x (1, 0, 0) = (0, 0, -0.1)
    np.testing.assert_allclose(
        map_task_wrenches(w, src, tgt, R_target_source=T), [[1.0, 0, 0, 0, 0, -0.1]], atol=1e-15
    )


@pytest.mark.parametrize(
    "R, match",
    [
        (2 * np.eye(3), "not a rotation"),
        (np.diag([1.0, 1.0, -1.0]), "not a rotation"),
        (np.eye(2), "expected a \\(3, 3\\) rotation"),
    ],
)
def test_not_a_rotation_is_refused(R, match):
    h = get_object("hammer")
    with pytest.raises(ValueError, match=match):
        map_task_wrenches(np.zeros((1, 6)), h, h, R_target_source=R)


def test_bad_scale_and_shape_are_refused():
    h = get_object("hammer")
    with pytest.raises(ValueError, match="expected one of none, mass, mass_size"):
        map_task_wrenches(np.zeros((1, 6)), h, h, scale="size")
    with pytest.raises(ValueError, match="expected \\(n, 6\\)"):
        map_task_wrenches(np.zeros((3, 3)), h, h)


def test_task_motion_is_re_expressed_with_the_targets_mass():
    src = get_object("light_bulb")
    tgt = variant("big_bulb", src, scale=1.2)
    motion = light_bulb_screw(mass=src.mass)
    R = Rotation.from_euler("x", 90, degrees=True).as_matrix()  # target z = source -y ...
    out = map_task_motion(motion, src, tgt, R, scale="none")
    Rs, Rt = motion.T_task_object[:, :3, :3], out.T_task_object[:, :3, :3]
    np.testing.assert_allclose(Rt, Rs @ R.T, atol=1e-12)
    np.testing.assert_allclose(out.T_task_object[:, :3, 3], motion.T_task_object[:, :3, 3])
    # the contact force in the task frame is the same physical force
    f_task_src = np.einsum("nij,nj->ni", Rs, motion.wrench[:, :3])
    f_task_tgt = np.einsum("nij,nj->ni", Rt, out.wrench[:, :3])
    np.testing.assert_allclose(f_task_tgt, f_task_src, atol=1e-12)
    assert out.tool_mass == tgt.mass and np.isclose(tgt.mass / src.mass, 1.2**3)
    assert out.source == "mapped from synthetic" and out.params["mapping"]["scale"] == "none"
    np.testing.assert_array_equal(out.times, motion.times)
    scaled = map_task_motion(motion, src, tgt)  # mass_size: torque x 1.2^4 with R = I
    np.testing.assert_allclose(scaled.wrench[:, 5], 1.2**4 * motion.wrench[:, 5], rtol=1e-6)
    assert motion.tool_mass == src.mass  # the input is not modified


def test_the_library_tool_itself_passes():
    check_task_tool("hammer", get_object("hammer"))
    check_task_tool("hammer", build_object("hammer"))  # rebuilt: same mesh and mass


def test_an_imported_mesh_named_like_the_library_tool_is_refused(tmp_path: Path):
    path = tmp_path / "hammer.obj"
    get_object("hammer").design_mesh.export(path)
    twin = import_object(path, name="hammer", mass=get_object("hammer").mass)
    with pytest.raises(TaskToolMismatchError, match="is imported") as err:
        check_task_tool("hammer", twin)
    msg = str(err.value)
    assert "\n" not in msg and "task_from=hammer" in msg and "task=wrench:<spec>" in msg


def test_another_object_or_a_changed_library_object_is_refused():
    with pytest.raises(TaskToolMismatchError, match="the object is 'mug'"):
        check_task_tool("hammer", get_object("mug"))
    h = get_object("hammer")
    heavier = make_object_model("hammer", h.design_mesh, mass=2 * h.mass, mass_source="test",
                                source="procedural")  # fmt: skip
    with pytest.raises(TaskToolMismatchError, match="differs from the library's"):
        check_task_tool("hammer", heavier)
    with pytest.raises(TaskToolMismatchError, match="not a library object"):
        check_task_tool("my_tool", h)
