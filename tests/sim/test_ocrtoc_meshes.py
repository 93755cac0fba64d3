"""Every imported OCRTOC mesh (real, imperfect multi-part geometry) gets contacts."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from _sim_testlib import open_posture

from taskgrasp import paths
from taskgrasp.models.objects.mesh_import import import_object
from taskgrasp.sim import approach, autograsp, sample_palm_poses, wrist_from_palm

OCRTOC = paths.project_root().parent / "shared" / "meshes" / "ocrtoc"
FILES = sorted(OCRTOC.glob("*.obj")) if OCRTOC.is_dir() else []

pytestmark = pytest.mark.meshes


@pytest.mark.skipif(not FILES, reason=f"{OCRTOC} is absent (../shared/meshes not available)")
@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_autograsp_gets_contacts_on_imported_mesh(hands, path):
    obj = import_object(path)
    hand = hands["barrett"]
    q0 = open_posture(hand)
    rng = np.random.default_rng(0)
    for T_palm in sample_palm_poses(obj, rng, 20):
        T = approach(hand, obj, wrist_from_palm(hand, T_palm, q0), q0)
        if T is None:
            continue
        result = autograsp(hand, obj, T, q0)
        if result.success:
            break
    else:
        pytest.fail(f"no autograsp with contacts on {path.name} from 20 poses")
    c = result.contacts
    assert len(c) >= 1
    _, dist, _ = trimesh.proximity.closest_point(obj.mesh, c.points)
    assert dist.max() < 1e-3  # on the imported object's surface, object frame
    assert np.allclose(np.linalg.norm(c.normals, axis=1), 1.0)
