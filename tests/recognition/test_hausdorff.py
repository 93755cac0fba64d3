"""Hausdorff distances: exact agreement with scipy, analytic cases, the trajectory kNN."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.distance import cdist, directed_hausdorff
from sklearn.model_selection import StratifiedKFold, cross_val_score
from sklearn.pipeline import Pipeline

from taskgrasp.recognition.classifiers import TrajectoryKNNClassifier, TrajectoryLPP
from taskgrasp.recognition.hausdorff import (
    directed_hausdorff_distance,
    hausdorff_distance,
    mean_pairwise_distance,
    modified_hausdorff_distance,
    pairwise_trajectory_distances,
)
from taskgrasp.recognition.trajectories import as_trajectory_array


def _scipy_hausdorff(a, b):
    return max(directed_hausdorff(a, b)[0], directed_hausdorff(b, a)[0])


def _random_sets(seed, n, dim, smooth=False):
    rng = np.random.default_rng(seed)
    sets = []
    for _ in range(n):
        m = int(rng.integers(1, 40))
        pts = rng.normal(size=(m, dim))
        sets.append(np.cumsum(pts, axis=0) * 0.1 if smooth else pts)
    return sets


def test_analytic_cases():
    X = np.array([[0.0]])
    Y = np.array([[0.0], [1.0]])
    assert directed_hausdorff_distance(X, Y) == 0.0
    assert directed_hausdorff_distance(Y, X) == 1.0
    assert hausdorff_distance(X, Y) == 1.0
    assert mean_pairwise_distance(X, Y) == 0.5
    assert modified_hausdorff_distance(X, Y) == 0.5  # max(0, mean(0, 1))
    # trajectory Y part of trajectory X (Fig. 34a): the distance of the far end points
    t = np.linspace(0, 1, 11)[:, None]
    line = np.hstack([t, 0 * t, 0 * t])
    assert hausdorff_distance(line, line[:6]) == pytest.approx(0.5)


@pytest.mark.parametrize("dim", [1, 2, 3, 5, 14])
@pytest.mark.parametrize("smooth", [False, True])
def test_all_pairs_equal_scipy_exactly(dim, smooth):
    sets = _random_sets(dim * 10 + smooth, 25, dim, smooth)
    expected = np.array([[_scipy_hausdorff(a, b) for b in sets] for a in sets])
    for backend in ("numba", "numpy"):
        got = pairwise_trajectory_distances(sets, backend=backend)
        assert np.array_equal(got, expected), backend  # bit for bit
        assert np.all(np.diag(got) == 0)
    single = np.array([[hausdorff_distance(a, b) for b in sets] for a in sets])
    assert np.array_equal(single, expected)


def test_train_by_test_matrix_equals_scipy_exactly():
    train = _random_sets(1, 30, 3, smooth=True)
    test = _random_sets(2, 7, 3, smooth=True)
    got = pairwise_trajectory_distances(test, train)
    expected = np.array([[_scipy_hausdorff(a, b) for b in train] for a in test])
    assert got.shape == (7, 30)
    assert np.array_equal(got, expected)
    for a in test[:3]:
        for b in train[:3]:
            assert directed_hausdorff_distance(a, b) == directed_hausdorff(a, b)[0]


@pytest.mark.parametrize("metric", ["modified_hausdorff", "mean_pairwise"])
def test_mean_variants_match_brute_force(metric):
    sets = _random_sets(3, 12, 3)

    def brute(a, b):
        D = cdist(a, b)
        if metric == "mean_pairwise":
            return D.mean()
        return max(D.min(axis=1).mean(), D.min(axis=0).mean())

    expected = np.array([[brute(a, b) for b in sets] for a in sets])
    for backend in ("numba", "numpy"):
        got = pairwise_trajectory_distances(sets, sets, metric=metric, backend=backend)
        np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-14)


def test_errors_name_the_problem():
    with pytest.raises(ValueError, match="same number of channels"):
        pairwise_trajectory_distances([np.zeros((3, 2))], [np.zeros((3, 3))])
    with pytest.raises(ValueError, match="unknown trajectory metric"):
        pairwise_trajectory_distances([np.zeros((3, 2))], metric="frechet")
    with pytest.raises(ValueError, match="n_frames >= 1"):
        hausdorff_distance(np.zeros((0, 2)), np.zeros((1, 2)))


def _toy_trajectories(seed=0, n_per=12):
    """Three classes of 2-D curves that share start and end points but differ on the way."""
    rng = np.random.default_rng(seed)
    trajs, labels = [], []
    for label, bend in enumerate((-1.0, 0.0, 1.0)):
        for _ in range(n_per):
            n = int(rng.integers(30, 60))
            s = np.linspace(0, 1, n)
            curve = np.column_stack([s, bend * np.sin(np.pi * s), 0.5 * s])
            trajs.append(curve + rng.normal(0, 0.05, curve.shape))
            labels.append(f"type{label}")
    return as_trajectory_array(trajs), np.array(labels)


def test_trajectory_knn_in_pipeline_with_cross_val_score():
    X, y = _toy_trajectories()
    pipe = Pipeline(
        [("lpp", TrajectoryLPP(n_components=2)), ("knn", TrajectoryKNNClassifier(n_neighbors=5))]
    )
    scores = cross_val_score(pipe, X, y, cv=StratifiedKFold(4, shuffle=True, random_state=0))
    assert scores.mean() > 0.9
    knn = TrajectoryKNNClassifier(n_neighbors=5).fit(X, y)
    assert knn.knn_.n_neighbors == 5
    np.testing.assert_array_equal(knn.predict(X[:3]), y[:3])
    assert knn.predict_proba(X[:2]).shape == (2, 3)


def test_knn_votes_over_the_five_nearest_by_hausdorff():
    X, y = _toy_trajectories(seed=1, n_per=6)
    knn = TrajectoryKNNClassifier(n_neighbors=5).fit(X[1:], y[1:])
    D = pairwise_trajectory_distances(X[:1], X[1:])[0]
    nearest = y[1:][np.argsort(D, kind="stable")[:5]]
    labels, counts = np.unique(nearest, return_counts=True)
    assert knn.predict(X[:1])[0] == labels[np.argmax(counts)]
