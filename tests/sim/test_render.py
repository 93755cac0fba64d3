"""Grasp renders: a PNG with hand + object + contacts, and GLB / HTML scenes that load back."""

from __future__ import annotations

import numpy as np
import trimesh
from _sim_testlib import open_posture, palm_pose

from taskgrasp.sim import approach, autograsp, wrist_from_palm
from taskgrasp.sim.render import (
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
