"""The per-process pybullet client: cached hands/objects, exact spheres, pose placement."""

from __future__ import annotations

import numpy as np
import pybullet as pb
from _sim_testlib import palm_pose

from taskgrasp.sim import autograsp, get_client, wrist_from_palm
from taskgrasp.sim.client import SimClient, _remove_own_folder, sphere_radius


def test_one_client_and_no_reloading(hands, objects):
    client = get_client()
    assert get_client() is client
    hand, obj = hands["barrett"], objects["cylinder"]
    T = wrist_from_palm(hand, palm_pose(0.0, 0.1))
    autograsp(hand, obj, T)
    n_bodies = pb.getNumBodies(physicsClientId=client.cid)
    body_hand, body_obj = client.hand(hand).body, client.object(obj)
    for _ in range(5):
        autograsp(hand, obj, T)
    assert pb.getNumBodies(physicsClientId=client.cid) == n_bodies
    assert client.hand(hand).body == body_hand and client.object(obj) == body_obj


def test_a_client_removes_its_own_temporary_folder_and_only_in_its_own_process(hands, tmp_path):
    client = SimClient()
    client.hand(hands["barrett"])  # writes the URDF into the folder
    folder = client.cache_dir
    assert folder.name.startswith("taskgrasp-sim-") and any(folder.iterdir())
    client.close()
    assert not folder.exists()
    # a folder given by the caller is theirs: kept after close
    given = SimClient(cache_dir=tmp_path / "cache")
    given.hand(hands["barrett"])
    given.close()
    assert any((tmp_path / "cache").iterdir())
    # the clean-up of a client inherited by a forked child (another pid) leaves the folder
    (tmp_path / "theirs").mkdir()
    _remove_own_folder(tmp_path / "theirs", owner_pid=-1)
    assert (tmp_path / "theirs").is_dir()


def test_sphere_detection(objects):
    assert sphere_radius(objects["sphere"]) == np.float64(objects["sphere"].characteristic_length)
    assert sphere_radius(objects["cylinder"]) is None
    assert sphere_radius(objects["mug"]) is None


def test_link_frames_match_model_fk(hands):
    """pybullet's URDF link frames at a random posture equal HandModel.fk (wrist composed)."""
    client = get_client()
    rng = np.random.default_rng(1)
    for name in ("barrett", "shadow", "parallel_jaw"):
        hand = hands[name]
        lh = client.hand(hand)
        q = rng.uniform(hand.lower, hand.upper)
        T = wrist_from_palm(hand, palm_pose(37.0, 0.3), q)
        lh.set_wrist(T)
        lh.set_q(q)
        fk = hand.fk(q)
        for link, i in lh.link_index.items():
            if i < 0 or link not in fk:
                continue
            pos = pb.getLinkState(lh.body, i, physicsClientId=client.cid)[4]
            np.testing.assert_allclose(pos, (T @ fk[link])[:3, 3], atol=1e-6)


def test_rebuilt_equal_hand_reuses_the_body():
    from taskgrasp.models.hands import HANDS

    client = get_client()
    a = client.hand(HANDS["barrett"]())
    n = pb.getNumBodies(physicsClientId=client.cid)
    b = client.hand(HANDS["barrett"]())
    assert b.body == a.body and pb.getNumBodies(physicsClientId=client.cid) == n
