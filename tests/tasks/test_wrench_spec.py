"""Wrench-specified tasks: physical cases (weight, r x f, friction cone), proportions, frames,
validation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from taskgrasp import paths
from taskgrasp.models.objects import get_object
from taskgrasp.models.objects.mesh_import import import_object
from taskgrasp.models.objects.model import make_object_model
from taskgrasp.tasks.wrench_spec import (
    SOURCE,
    G,
    WrenchSpec,
    WrenchSpecError,
    load_wrench_spec,
    resolve_axis,
    resolve_point,
    sample_wrench_spec,
    wrench_spec_names,
    wrench_spec_ref,
    wrench_task,
)

OCRTOC = paths.project_root().parent / "shared" / "meshes" / "ocrtoc"


def rotated_mug():
    """The library mug's design mesh, rotated and moved: a file frame far from the object's."""
    M = np.eye(4)
    M[:3, :3] = Rotation.from_euler("xyz", [0.7, -0.4, 1.9]).as_matrix()
    M[:3, 3] = [0.3, -0.2, 0.15]
    mesh = get_object("mug").design_mesh.copy()
    mesh.apply_transform(M)
    return make_object_model("my_mug", mesh, mass=0.4, mass_source="given 0.4 kg",
                             source="imported")  # fmt: skip


def spec(*components, frame="file"):
    return WrenchSpec.from_dict({"frame": frame, "components": list(components)}, name="t")


def angle_deg(a, b):
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    return np.rad2deg(np.arccos(np.clip((a * b).sum(-1), -1, 1)))


def test_weight_at_zero_tilt_is_mg_down_in_the_object_frame():
    obj = rotated_mug()
    R = obj.T_design_object[:3, :3]
    assert not np.allclose(R, np.eye(3), atol=0.1)
    w = wrench_task(spec({"type": "weight", "frequency": 1}), obj, np.random.default_rng(0), 50)
    expected = R.T @ np.array([0.0, 0.0, -0.4 * G])  # file +z is up: gravity is file -z
    np.testing.assert_allclose(w[:, :3], np.tile(expected, (50, 1)), atol=1e-12)
    assert np.array_equal(w[:, 3:], np.zeros((50, 3)))  # at the COM: no torque about it


def test_weight_tilt_zone_is_uniform_over_directions():
    obj = get_object("hammer")
    s = spec({"type": "weight", "frequency": 1, "up": "+y", "tilt_deg": [20, 70],
              "frame": "object"})  # fmt: skip
    w = wrench_task(s, obj, np.random.default_rng(1), 4000)
    np.testing.assert_allclose(np.linalg.norm(w[:, :3], axis=1), obj.mass * G, rtol=1e-12)
    tilt = angle_deg(-w[:, :3], np.array([0.0, 1.0, 0.0]))
    assert tilt.min() >= 20 - 1e-9 and tilt.max() <= 70 + 1e-9
    # area-uniform zone: cos(tilt) ~ U[cos 70, cos 20]; mean and sd of a uniform, 4000 draws
    c = np.cos(np.deg2rad(tilt))
    lo, hi = np.cos(np.deg2rad(70)), np.cos(np.deg2rad(20))
    sd = (hi - lo) / np.sqrt(12)
    assert abs(c.mean() - (lo + hi) / 2) < 4 * sd / np.sqrt(4000)
    assert abs(c.std() - sd) < 0.05 * sd
    # azimuth uniform: the horizontal components average to zero
    assert np.abs(w[:, [0, 2]].mean(0)).max() < 4 * obj.mass * G / np.sqrt(4000)


def test_force_at_a_point_gives_r_cross_f_exactly():
    obj = get_object("hammer")
    s = spec({"type": "force", "frequency": 1, "frame": "object", "direction": [1, 0, 0],
              "point": [0.0, 0.05, 0.0], "magnitude": [2.0, 8.0]})  # fmt: skip
    w = wrench_task(s, obj, np.random.default_rng(2), 200)
    fx = w[:, 0]
    assert fx.min() >= 2.0 and fx.max() <= 8.0 and fx.max() - fx.min() > 5.0
    np.testing.assert_array_equal(w[:, 1:3], 0.0)
    # (0, 0.05, 0) x (F, 0, 0) = (0, 0, -0.05 F)
    np.testing.assert_allclose(w[:, 3:], np.c_[0 * fx, 0 * fx, -0.05 * fx], atol=1e-15)


def test_force_in_file_frame_at_a_file_point_on_an_imported_object():
    obj = rotated_mug()
    p_file = obj.to_design(np.array([[0.01, 0.02, -0.015]]))[0]
    s = spec({"type": "force", "frequency": 1, "direction": [0, 0, 1], "point": list(p_file),
              "magnitude": 3.0})  # fmt: skip
    w = wrench_task(s, obj, np.random.default_rng(0), 5)
    R = obj.T_design_object[:3, :3]
    f = 3.0 * R.T @ np.array([0, 0, 1.0])
    np.testing.assert_allclose(w[0, :3], f, atol=1e-12)
    np.testing.assert_allclose(w[0, 3:], np.cross([0.01, 0.02, -0.015], f), atol=1e-12)


def test_contact_cone_never_leaves_its_half_angle_and_fills_it():
    obj = get_object("screwdriver")
    s = spec({"type": "contact_cone", "frequency": 1, "frame": "object", "direction": "-long",
              "point": "end:+long", "mu": 0.4, "magnitude": {"normal": [5.0, 4.0]}})  # fmt: skip
    w = wrench_task(s, obj, np.random.default_rng(3), 3000)
    f = w[:, :3]
    mag = np.linalg.norm(f, axis=1)
    assert (mag >= 0).all() and (mag == 0).sum() > 0  # normal(5, 4) clipped at 0: some zeros
    half = np.rad2deg(np.arctan(0.4))
    ang = angle_deg(f[mag > 0], np.array([-1.0, 0, 0]))
    assert ang.max() <= half + 1e-9 and ang.max() > 0.97 * half
    tip = np.array([obj.mesh.vertices[:, 0].max(), 0, 0])
    np.testing.assert_allclose(w[:, 3:], np.cross(tip, f), atol=1e-14)


def test_torque_is_a_pure_couple_about_the_long_axis_both_ways():
    obj = get_object("screwdriver")
    s = spec({"type": "torque", "frequency": 1, "axis": "long", "magnitude": [0.2, 1.0],
              "bidirectional": True})  # fmt: skip
    w = wrench_task(s, obj, np.random.default_rng(4), 400)
    np.testing.assert_array_equal(w[:, :3], 0.0)
    np.testing.assert_array_equal(w[:, 4:], 0.0)  # long = object x for the screwdriver
    assert 0.2 <= np.abs(w[:, 3]).min() and np.abs(w[:, 3]).max() <= 1.0
    assert 150 < (w[:, 3] > 0).sum() < 250  # signs ~ Binomial(400, 1/2): 4 sd = 40


def test_proportions_follow_the_frequencies_binomially():
    obj = get_object("hammer")
    s = spec({"type": "weight", "frequency": 1},
             {"type": "torque", "frequency": 3, "axis": "+z", "magnitude": 1.0})  # fmt: skip
    n = 4000
    w, which = sample_wrench_spec(s, obj, np.random.default_rng(5), n)
    k = int((which == 1).sum())
    assert abs(k - 0.75 * n) < 4 * np.sqrt(n * 0.75 * 0.25)
    # the rows are what their component says: torque rows have no force, weight rows no torque
    assert np.array_equal(np.abs(w[which == 1, 3:]).sum(1) > 0, np.ones(k, bool))
    np.testing.assert_array_equal(w[which == 1, :3], 0.0)
    np.testing.assert_array_equal(w[which == 0, 3:], 0.0)


def test_with_weight_adds_the_weight_with_the_weight_components_orientation():
    obj = get_object("hammer")
    s = spec({"type": "force", "frequency": 1, "frame": "object", "direction": "+x",
              "magnitude": 4.0, "with_weight": True},
             {"type": "weight", "frequency": 1e-9, "up": "+z", "frame": "object"})  # fmt: skip
    w, which = sample_wrench_spec(s, obj, np.random.default_rng(6), 20)
    assert (which == 0).all()
    np.testing.assert_allclose(w[:, :3], np.tile([4.0, 0, -obj.mass * G], (20, 1)), atol=1e-12)


def test_named_axes_and_points():
    obj = rotated_mug()
    order = np.argsort(-obj.dimensions)
    np.testing.assert_array_equal(resolve_axis("long", "file", obj), np.eye(3)[order[0]])
    np.testing.assert_array_equal(resolve_axis("-short", "object", obj), -np.eye(3)[order[2]])
    R = obj.T_design_object[:3, :3]
    np.testing.assert_allclose(resolve_axis("-y", "file", obj), -R[1], atol=1e-15)
    end = resolve_point(("end", "+z"), "file", obj)
    end_file = obj.to_design(end[None])[0]
    # on the file's vertical through the COM, at the height of the mesh's top
    np.testing.assert_allclose(end_file[:2], obj.T_design_object[:2, 3], atol=1e-12)
    assert np.isclose(end_file[2], obj.design_mesh.vertices[:, 2].max(), rtol=0, atol=1e-12)


def same_spec_in_both_frames(obj):
    """One physical spec written in the file frame and in the object frame."""
    R = obj.T_design_object[:3, :3]
    p_obj = 0.5 * obj.mesh.vertices[np.argmax(obj.mesh.vertices[:, 0])]
    d_file = np.array([0.3, -0.5, 0.8])
    up_file = np.array([0.0, 0.0, 1.0])

    def comps(frame):
        to = (lambda v: list(R.T @ v)) if frame == "object" else list
        p = list(p_obj) if frame == "object" else list(obj.to_design(p_obj[None])[0])
        return [
            {"type": "weight", "frequency": 1, "up": to(up_file), "tilt_deg": [0, 40]},
            {"type": "force", "frequency": 2, "direction": to(d_file), "point": p,
             "magnitude": {"normal": [6, 2]}, "with_weight": True},
            {"type": "contact_cone", "frequency": 1, "direction": to(-d_file), "point": p,
             "half_angle_deg": 25, "magnitude": [1, 5]},
            {"type": "torque", "frequency": 1, "axis": to(d_file), "magnitude": [0.1, 0.3]},
        ]  # fmt: skip

    return spec(*comps("file"), frame="file"), spec(*comps("object"), frame="object")


def test_file_and_object_frame_specs_give_the_same_rows():
    obj = rotated_mug()
    s_file, s_obj = same_spec_in_both_frames(obj)
    a = wrench_task(s_file, obj, np.random.default_rng(7), 300)
    b = wrench_task(s_obj, obj, np.random.default_rng(7), 300)
    np.testing.assert_allclose(a, b, atol=1e-12)
    assert np.abs(a[:, 3:]).max() > 0.01  # the point is off the COM: the torques are exercised


@pytest.mark.meshes
@pytest.mark.skipif(not OCRTOC.is_dir(), reason=f"{OCRTOC} is absent (shared meshes)")
def test_frames_agree_on_an_imported_scan():
    obj = import_object(OCRTOC / "power_drill.obj")
    assert not np.allclose(obj.T_design_object, np.eye(4), atol=1e-3)
    s_file, s_obj = same_spec_in_both_frames(obj)
    a = wrench_task(s_file, obj, np.random.default_rng(8), 300)
    b = wrench_task(s_obj, obj, np.random.default_rng(8), 300)
    np.testing.assert_allclose(a, b, atol=1e-12)


@pytest.mark.parametrize("name", wrench_spec_names())
def test_every_shipped_spec_builds_a_twc_on_library_and_imported_objects(name):
    s = load_wrench_spec(name)
    assert s.source == SOURCE == "specified" and s.description
    for obj in (get_object("hammer"), rotated_mug()):
        w = wrench_task(s, obj, np.random.default_rng(0), 200)
        assert w.shape == (200, 6) and np.isfinite(w).all()
        # every spec includes the weight: the mean force has a gravity part of ~ m g or less
        assert np.linalg.norm(w[:, :3], axis=1).max() > 0.5 * obj.mass * G


def test_shipped_lift_hold_is_the_weight_within_45_degrees():
    obj = rotated_mug()
    w = wrench_task("lift_hold", obj, np.random.default_rng(0), 500)
    up_obj = obj.T_design_object[:3, :3].T @ [0, 0, 1.0]
    tilt = angle_deg(-w[:, :3], up_obj)
    assert tilt.max() <= 45 + 1e-9 and tilt.max() > 40
    np.testing.assert_allclose(np.linalg.norm(w[:, :3], axis=1), 0.4 * G)


def test_same_seed_same_rows():
    obj = get_object("hammer")
    a = wrench_task("push_axial", obj, np.random.default_rng(11), 100)
    b = wrench_task("push_axial", obj, np.random.default_rng(11), 100)
    assert np.array_equal(a, b)


BAD = [
    ({"components": [{"type": "weight", "frequency": 1, "tilt": 3}]}, "unknown key 'tilt'"),
    ({"components": [{"type": "weight", "frequency": 1, "tilt_deg": [50, 10]}]}, "tilt_deg"),
    ({"components": [{"type": "weight", "frequency": 1, "frame": "world"}]}, "'frame' is 'world'"),
    ({"frame": "mesh", "components": [{"type": "weight", "frequency": 1}]}, "expected one of file"),
    ({"components": [{"type": "push", "frequency": 1}]}, "'type' is 'push'"),
    ({"components": []}, "non-empty list"),
    ({"comps": []}, "unknown key 'comps'"),
    ({"components": [{"type": "weight", "frequency": 0}]}, "'frequency' is 0"),
    ({"components": [{"type": "force", "frequency": 1, "direction": "+w", "magnitude": 1}]},
     "'direction' is '\\+w'"),
    ({"components": [{"type": "force", "frequency": 1, "direction": [0, 0, 0], "magnitude": 1}]},
     "zero vector"),
    ({"components": [{"type": "force", "frequency": 1, "direction": "+x", "magnitude": [5, 1]}]},
     "0 <= lo <= hi"),
    ({"components": [{"type": "force", "frequency": 1, "direction": "+x",
                      "magnitude": {"normal": [5, -1]}}]}, "sd -1"),
    ({"components": [{"type": "force", "frequency": 1, "direction": "+x",
                      "magnitude": {"gamma": [5, 1]}}]}, "expected one of \\{uniform"),
    ({"components": [{"type": "force", "frequency": 1, "direction": "+x"}]},
     "missing key 'magnitude'"),
    ({"components": [{"type": "torque", "frequency": 1, "axis": "z", "magnitude": 1,
                      "with_weight": True}]}, "needs a weight component"),
    ({"components": [{"type": "contact_cone", "frequency": 1, "direction": "z", "magnitude": 1,
                      "mu": 0.5, "half_angle_deg": 20}]}, "exactly one of 'half_angle_deg'"),
    ({"components": [{"type": "contact_cone", "frequency": 1, "direction": "z", "magnitude": 1,
                      "half_angle_deg": 95}]}, "< 90 degrees"),
    ({"components": [{"type": "force", "frequency": 1, "direction": "z", "magnitude": "lots"}]},
     "must be a number"),
    ({"components": [{"type": "force", "frequency": 1, "direction": "z", "magnitude": 1,
                      "with_weight": {"up": "+z", "frequency": 2}}]}, "unknown key 'frequency'"),
]  # fmt: skip


@pytest.mark.parametrize("data, match", BAD, ids=[m for _, m in BAD])
def test_bad_specs_are_one_line_errors_naming_the_key(data, match):
    with pytest.raises(WrenchSpecError, match=match) as err:
        WrenchSpec.from_dict(data, name="bad")
    assert "\n" not in str(err.value) and "'bad'" in str(err.value)


def test_a_point_off_the_tool_is_refused_when_resolved():
    s = spec(
        {"type": "force", "frequency": 1, "direction": "+x", "magnitude": 1, "point": [0, 0, 150.0]}
    )  # fmt: skip  (millimetres by mistake)
    with pytest.raises(WrenchSpecError, match="expected a point on the tool in metres"):
        wrench_task(s, get_object("mug"), np.random.default_rng(0), 10)


def test_loader_names_the_known_specs(tmp_path: Path):
    with pytest.raises(WrenchSpecError, match="lift_hold"):
        load_wrench_spec("no_such_spec")
    path = tmp_path / "mine.yaml"
    path.write_text("components:\n  - {type: weight, frequency: 1, tilt_deg: 10}\n")
    s = load_wrench_spec(path)
    assert s.name == "mine" and s.components[0].tilt_deg == (0.0, 10.0)


def test_task_argument_prefix():
    assert wrench_spec_ref("wrench:push_axial") == "push_axial"
    assert wrench_spec_ref("wrench:specs/mine.yaml") == "specs/mine.yaml"
    assert wrench_spec_ref("hammer_strike") is None
    with pytest.raises(WrenchSpecError, match="names no wrench spec"):
        wrench_spec_ref("wrench:")
