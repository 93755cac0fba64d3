"""Label transfer by shape registration: a library object's own mesh, moved and rescaled, gets
its labels back within a millimetre or two of the originals mapped through the known transform;
rejection measures the distance before projection (analytic box case); the wrong-object check
fires for the library hammer's labels on a scanned hammer; publishing round-trips."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from taskgrasp import paths
from taskgrasp.data.store import DatasetStore
from taskgrasp.models.objects import get_object
from taskgrasp.models.objects.auto_labels import auto_labels
from taskgrasp.models.objects.label_datasets import (
    labels_table,
    next_labels_version,
    publish_labels,
    transfer_config,
)
from taskgrasp.models.objects.label_transfer import (
    Registration,
    best_match,
    initial_rotations,
    similarity,
    transfer_labels,
)
from taskgrasp.models.objects.labels import (
    AXES,
    LabelsMismatchError,
    check_labels_on_surface,
    label_object,
)
from taskgrasp.models.objects.mesh_import import import_object
from taskgrasp.models.objects.model import make_object_model
from taskgrasp.planning.inputs import load_labels

OCRTOC = paths.project_root().parent / "shared" / "meshes" / "ocrtoc"


def _moved(name: str, seed: int, scale: float = 1.05):
    """The library object's design mesh under a random rotation, translation and scale, rebuilt
    as an ObjectModel; with the known map ``K`` from the source to the new object frame."""
    src = get_object(name)
    rng = np.random.default_rng(seed)
    M = np.eye(4)
    M[:3, :3] = scale * Rotation.random(rng=rng).as_matrix()
    M[:3, 3] = rng.uniform(-0.2, 0.2, 3)
    mesh = src.design_mesh.copy()
    mesh.apply_transform(M)
    tgt = make_object_model(
        f"{name}_moved", mesh, density=src.density, mass_source="test", source="imported"
    )
    K = np.linalg.inv(tgt.T_design_object) @ M @ src.T_design_object
    return src, tgt, K


def _snap(d):
    return ("+x", "+y", "+z")[int(np.argmax(np.abs(d)))]


@pytest.mark.parametrize(("name", "seed"), [("hammer", 1), ("mug", 2), ("power_drill", 3)])
def test_moved_and_rescaled_object_gets_its_labels_back(name, seed):
    src, tgt, K = _moved(name, seed)
    labels = label_object(src, np.random.default_rng(0))
    tr = transfer_labels(tgt, src, labels)
    truth = labels.positions @ K[:3, :3].T + K[:3, 3]
    err = np.linalg.norm(tr.labels.positions - truth[tr.source_index], axis=1)
    # measured (seeds above): median 0.1-0.7 mm, max <= 1.1 mm; the issue asks "a few mm"
    assert np.median(err) < 1.5e-3 and err.max() < 3e-3
    assert len(tr.labels) >= 0.95 * len(labels) and tr.n_rejected_distance == 0
    assert tr.scale == pytest.approx(1.05, rel=0.01)
    R_true = K[:3, :3] / 1.05
    angle = Rotation.from_matrix(tr.registration.rotation @ R_true.T).magnitude()
    assert np.rad2deg(angle) < 1.0
    # regions come across; directions are the originals' axes turned by the known rotation
    np.testing.assert_array_equal(tr.labels.regions, labels.regions[tr.source_index])
    want = [_snap(R_true @ d) for d in labels.directions[tr.source_index]]
    assert list(tr.labels.axes) == want
    assert set(tr.labels.sources) == {"transferred"} and tr.labels.object == tgt.name
    check_labels_on_surface(tgt, tr.labels, tol=1e-6)  # projected onto the target's surface
    cos = np.abs(np.einsum("ij,ij->i", tr.labels.directions, tr.labels.normals))
    assert cos.max() <= 0.5


def test_per_axis_scales_recover_a_stretched_object():
    src = get_object("hammer")
    S = np.diag([1.1, 0.9, 1.0])  # along the hammer's principal axes (they stay principal)
    rng = np.random.default_rng(8)
    G = np.eye(4)
    G[:3, :3] = Rotation.random(rng=rng).as_matrix()
    G[:3, 3] = rng.uniform(-0.1, 0.1, 3)
    M = G @ np.diag([1.1, 0.9, 1.0, 1.0])
    mesh = src.mesh.copy()
    mesh.apply_transform(M)
    tgt = make_object_model("stretched", mesh, density=1.0, mass_source="test", source="imported")
    K = np.linalg.inv(tgt.T_design_object) @ M
    labels = label_object(src, np.random.default_rng(0))
    tr = transfer_labels(tgt, src, labels, scaling="axes")
    np.testing.assert_allclose(tr.registration.scales, np.diag(S), atol=0.01)
    truth = labels.positions @ K[:3, :3].T + K[:3, 3]
    err = np.linalg.norm(tr.labels.positions - truth[tr.source_index], axis=1)
    assert np.median(err) < 1.5e-3 and err.max() < 3e-3  # measured 0.15 / 0.27 mm
    # none is off the surface; the stretch tilts slanted faces, so labels near the 60-degree
    # limit lose their direction (12 of 81 here)
    assert tr.n_rejected_distance == 0 and len(tr.labels) >= 0.8 * len(labels)
    uniform = transfer_labels(tgt, src, labels, scaling="uniform")
    assert uniform.rms > 1.5 * tr.rms  # one scale cannot fit a stretch
    best = transfer_labels(tgt, src, labels)  # default: the model that carries more labels
    assert len(best.labels) == max(len(tr.labels), len(uniform.labels))


def test_similarity_recovers_a_known_transform():
    rng = np.random.default_rng(4)
    x = rng.normal(size=(50, 3))
    R = Rotation.random(rng=rng).as_matrix()
    s, t = 0.7, np.array([0.3, -1.0, 2.0])
    s_fit, R_fit, t_fit = similarity(x, s * x @ R.T + t)
    assert s_fit == pytest.approx(s, rel=1e-12)
    np.testing.assert_allclose(R_fit, R, atol=1e-12)
    np.testing.assert_allclose(t_fit, t, atol=1e-12)


def test_initial_rotations_are_proper_and_add_swaps_only_for_tied_moments():
    hammer, sphere = get_object("hammer"), get_object("sphere")
    starts = initial_rotations(hammer, hammer)
    assert len(starts) == 4  # hammer moments are well apart: the 4 sign flips only
    assert len(initial_rotations(sphere, sphere)) == 16  # three ties: 4 + 3 x 4
    for rot in initial_rotations(sphere, sphere):
        np.testing.assert_allclose(rot @ rot.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(rot) == pytest.approx(1.0)


def test_rejection_measures_the_mapped_point_before_projection():
    box = get_object("box")  # 0.08 x 0.06 x 0.04 m, object axes = design axes
    labels = label_object(box, np.random.default_rng(9))
    shift = np.array([0.0, 0.0, 0.003])  # a known registration: 3 mm up
    T = np.eye(4)
    T[:3, 3] = shift
    reg = Registration(T, 1.0, np.eye(3), 0.0, 1.0, 0, 0)
    tr = transfer_labels(box, box, labels, tol=0.002, registration=reg)
    # analytic distance of a point to the box surface
    half = box.dimensions / 2
    q = labels.positions + shift
    outside = np.linalg.norm(np.clip(np.abs(q) - half, 0, None), axis=1)
    inside = np.min(half - np.abs(q), axis=1)
    expect = np.where(outside > 0, outside, np.clip(inside, 0, None))
    np.testing.assert_allclose(tr.distances, expect, atol=1e-9)
    assert tr.n_rejected_distance == int((expect > 0.002).sum()) > 0
    top = np.abs(labels.normals[:, 2]) > 0.99
    assert tr.distances[top & (labels.normals[:, 2] > 0)] == pytest.approx(0.003, abs=1e-9)


def test_best_match_ranks_the_object_itself_first():
    _, tgt, _ = _moved("hammer", 5, scale=0.97)
    names = ["mug", "hammer", "screwdriver", "banana", "frying_pan"]
    ranking = best_match(tgt, {n: get_object(n) for n in names})
    assert [n for n, _ in ranking][0] == "hammer"
    assert ranking[0][1] < 0.5 * ranking[1][1]
    assert sorted(n for n, _ in ranking) == sorted(names)


@pytest.mark.meshes
def test_library_hammer_labels_on_a_scanned_hammer_are_refused():
    path = OCRTOC / "mini_claw_hammer_1.obj"
    if not path.is_file():
        pytest.skip(f"ocrtoc meshes not found at {OCRTOC}")
    scan = import_object(path, name="hammer")  # named like the library hammer
    library = get_object("hammer")
    labels = label_object(library, np.random.default_rng(0))
    check_labels_on_surface(library, labels)  # its own labels pass
    with pytest.raises(LabelsMismatchError, match=r"mm \(median.*belong to another object"):
        check_labels_on_surface(scan, labels)
    tr = transfer_labels(scan, library, labels)
    check_labels_on_surface(scan, tr.labels)  # transferred ones lie on the scan
    assert tr.n_rejected == tr.n_source - len(tr.labels)


@pytest.mark.meshes
@pytest.mark.parametrize(
    ("scan", "expected"), [("mug", "mug"), ("phillips_screwdriver", "screwdriver")]
)
def test_best_match_of_shared_scans(scan, expected):
    path = OCRTOC / f"{scan}.obj"
    if not path.is_file():
        pytest.skip(f"ocrtoc meshes not found at {OCRTOC}")
    names = ["mug", "screwdriver", "hammer", "beer_bottle", "spoon", "cup"]
    ranking = best_match(import_object(path), {n: get_object(n) for n in names})
    assert ranking[0][0] == expected


def test_publish_round_trip(tmp_path):
    store = DatasetStore(tmp_path / "store")
    src, tgt, _ = _moved("mug", 7)
    tgt = make_object_model(
        "my_mug", tgt.design_mesh, density=src.density, mass_source="test", source="imported"
    )
    auto = auto_labels(tgt, np.random.default_rng(11), n=20)
    first = publish_labels(store, auto, method="auto", config={"n": 20}, seed=11)
    assert first.ref == "thumb_placements_my_mug@1.0.0" and first.kind == "thumb_placements"
    assert first.provenance.source == "synthetic"
    assert first.provenance.config == {"method": "auto", "n": 20}
    tr = transfer_labels(tgt, src, label_object(src, np.random.default_rng(0)))
    second = publish_labels(store, tr.labels, method="transfer", config=transfer_config(tr))
    assert second.version == "1.0.1"  # the next free version; 1.0.0 is untouched
    assert str(next_labels_version(store, "thumb_placements_my_mug")) == "1.0.2"
    config = second.provenance.config
    assert config["method"] == "transfer" and config["source_object"] == "mug"
    assert config["registration_rms_m"] == pytest.approx(tr.rms)
    json.dumps(config)
    assert store.load(first.ref).equals(labels_table([auto]))
    back = load_labels(store, "my_mug", ref=second.ref)
    np.testing.assert_array_equal(back.positions, tr.labels.positions)
    np.testing.assert_array_equal(back.axes, tr.labels.axes)
    np.testing.assert_array_equal(back.regions, tr.labels.regions)
    for d, a in zip(back.directions, back.axes, strict=True):
        np.testing.assert_array_equal(d, AXES[a])
    with pytest.raises(ValueError, match="method"):
        publish_labels(store, auto, method="guess", config={})


def test_transfer_refuses_labels_of_another_object():
    hammer, mug = get_object("hammer"), get_object("mug")
    with pytest.raises(ValueError, match="labels are of 'hammer'"):
        transfer_labels(mug, mug, label_object(hammer, np.random.default_rng(0)))
