"""Grasp renders: a PNG with hand + object + contacts, and GLB / HTML scenes that load back."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import trimesh
from _sim_testlib import open_posture, palm_pose

from taskgrasp.models.objects import get_object
from taskgrasp.sim import approach, autograsp, wrist_from_palm
from taskgrasp.sim.render import (
    MAX_PLOT_FACES,
    display_mesh,
    grasp_scene,
    hand_meshes,
    plot_grasp,
    write_grasp_glb,
    write_grasp_html,
)


def _grasp(hands, objects):
    hand, obj = hands["barrett"], objects["sphere"]
    q0 = open_posture(hand)
    T = approach(hand, obj, wrist_from_palm(hand, palm_pose(), q0), q0)
    return hand, obj, autograsp(hand, obj, T, q0)


def test_hand_meshes_follow_fk(hands):
    """Each rendered primitive sits at the model's shape pose composed with the wrist."""
    hand = hands["barrett"]
    q = hand.zero()
    T = np.eye(4)
    T[:3, 3] = [0.1, -0.2, 0.3]
    meshes = hand_meshes(hand, q, T)
    assert len(meshes) == len(hand.shapes)
    for (link, m), (shape, T_bs) in zip(meshes, hand.shape_poses(q), strict=True):
        assert link == shape.link
        np.testing.assert_allclose(m.bounding_box.centroid, (T @ T_bs)[:3, 3], atol=1e-3)


def test_png_and_scenes(tmp_path, hands, objects):
    hand, obj, result = _grasp(hands, objects)
    fig = plot_grasp(result, hand, obj)
    png = tmp_path / "grasp.png"
    fig.savefig(png, dpi=60)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    scene = grasp_scene(result, hand, obj)
    n_contact_nodes = sum(name.startswith("contact_") for name in scene.geometry)
    assert n_contact_nodes == len(result.contacts)
    glb = write_grasp_glb(result, hand, obj, tmp_path / "grasp.glb")
    back = trimesh.load(glb)
    assert len(back.geometry) == len(scene.geometry)
    html = write_grasp_html(result, hand, obj, tmp_path / "grasp.html").read_text()
    assert "<html" in html.lower() and len(html) > 100_000  # three.js + GLB embedded


def _silhouette_error(full, shown):
    bbox = np.abs(shown.bounds - full.bounds).max() / full.extents.max()
    return bbox, abs(shown.area / full.area - 1)


def test_large_meshes_are_decimated_to_the_face_budget_keeping_the_silhouette():
    r = 0.04
    sphere = trimesh.creation.icosphere(subdivisions=6, radius=r)  # 81,920 faces
    shown = display_mesh(sphere)
    assert len(shown.faces) <= MAX_PLOT_FACES == 6000
    bbox, area = _silhouette_error(sphere, shown)
    assert bbox < 0.01 and area < 0.01
    assert shown.area == pytest.approx(4 * np.pi * r**2, rel=0.01)  # the analytic sphere
    torus = get_object("torus").mesh  # 12,288 faces, non-convex
    bbox, area = _silhouette_error(torus, display_mesh(torus))
    assert bbox < 0.01 and area < 0.03
    small = get_object("hammer").mesh
    assert display_mesh(small) is small  # within the budget: drawn as it is
    # every k-th face (what the renders did before) drops half of the torus's surface
    every_other = torus.faces[::2]
    assert trimesh.Trimesh(torus.vertices, every_other).area / torus.area < 0.51


def test_png_of_a_large_mesh_and_of_the_collision_parts(hands, objects, tmp_path):
    hand, obj, result = _grasp(hands, objects)
    big = dataclasses.replace(obj, mesh=trimesh.creation.icosphere(subdivisions=6, radius=0.04))
    fig = plot_grasp(result, hand, big)
    polys = fig.axes[0].collections[0]
    assert len(polys.get_facecolor()) <= MAX_PLOT_FACES  # one colour per drawn polygon
    boxes = tuple(
        trimesh.creation.box(extents=(0.02, 0.02, 0.02)).apply_translation((x, 0, 0))
        for x in (-0.03, 0.0, 0.03)
    )
    split = dataclasses.replace(obj, parts=boxes)
    fig = plot_grasp(result, hand, split, parts=True)
    colours = [tuple(np.round(c.get_facecolor()[0], 6)) for c in fig.axes[0].collections[:3]]
    assert len(set(colours)) == 3 and all(0 < c[3] < 1 for c in colours)  # distinct, translucent
    fig.savefig(tmp_path / "parts.png", dpi=50)
    scene = grasp_scene(result, hand, split, parts=True)
    names = sorted(n for n in scene.geometry if n.startswith("part_"))
    assert names == ["part_0", "part_1", "part_2"]
    assert not any(n.startswith("object_") for n in scene.geometry)
    rgba = {tuple(scene.geometry[n].visual.face_colors[0]) for n in names}
    assert len(rgba) == 3 and all(c[3] < 255 for c in rgba)
