"""LPP: scikit-learn conformance, agreement with a dense direct solution of eq. 6.1, the graph."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from scipy.spatial.distance import cdist
from sklearn.utils.estimator_checks import parametrize_with_checks

from taskgrasp.recognition.lpp import LocalityPreservingProjection, knn_graph, lpp_matrices


@parametrize_with_checks([LocalityPreservingProjection()])
def test_sklearn_check_estimator(estimator, check):
    check(estimator)


def _blobs(seed: int = 0, n_per: int = 25, dim: int = 6, n_classes: int = 3):
    rng = np.random.default_rng(seed)
    centres = rng.normal(0, 3, (n_classes, dim))
    X = np.concatenate([c + rng.normal(0, 1, (n_per, dim)) for c in centres])
    y = np.repeat(np.arange(n_classes), n_per)
    return X, y


def _dense_graph(X, y, k, t, masked):
    """Independent dense construction of the supervised heat-kernel kNN graph."""
    n = len(X)
    D = cdist(X, X, "sqeuclidean")
    W = np.zeros((n, n))
    for i in range(n):
        if masked:
            candidates = np.array([j for j in range(n) if j != i])
        else:
            candidates = np.array([j for j in range(n) if j != i and y[j] == y[i]])
        nearest = candidates[np.argsort(D[i, candidates], kind="stable")[:k]]
        for j in nearest:
            if y[j] == y[i]:
                W[i, j] = np.exp(-D[i, j] / t)
    return np.maximum(W, W.T)


@pytest.mark.parametrize("masked", [False, True])
def test_lpp_matches_dense_direct_solution_of_eq_6_1(masked):
    X, y = _blobs()
    k, t = 5, 4.0
    W = _dense_graph(X, y, k, t, masked)
    C = np.diag(W.sum(axis=1))
    L = C - W
    # eq. 6.1 with points as columns; X L X^T needs no centring (L 1 = 0), X C X^T is taken
    # about the degree-weighted mean, which removes the trivial (constant) solution
    Xt = X.T
    mean = (Xt @ W.sum(axis=1)) / W.sum()
    Xc = Xt - mean[:, None]
    values, vectors = scipy.linalg.eigh(Xt @ L @ Xt.T, Xc @ C @ Xc.T)
    lpp = LocalityPreservingProjection(
        n_components=3, n_neighbors=k, t=t, graph="masked" if masked else "within_class"
    ).fit(X, y)
    angles = scipy.linalg.subspace_angles(lpp.components_.T, vectors[:, :3])
    assert np.max(angles) < 1e-8
    np.testing.assert_allclose(lpp.eigenvalues_, values[:3], rtol=1e-9, atol=1e-12)
    # each direction itself (not only the subspace) agrees, up to sign
    for a, b in zip(lpp.components_, vectors[:, :3].T, strict=True):
        cos = abs(a @ b) / (np.linalg.norm(a) * np.linalg.norm(b))
        assert cos == pytest.approx(1.0, abs=1e-10)


@pytest.mark.parametrize("graph", ["within_class", "masked"])
def test_supervised_graph_has_no_edges_between_classes(graph):
    X, y = _blobs(seed=1, n_per=40)
    y = np.where(np.arange(len(y)) % 7 == 0, 3, y)  # a class scattered among the blobs
    W, _ = knn_graph(X, 5, y, None, graph)
    i, j = W.nonzero()
    assert len(i) > 0
    assert np.all(y[i] == y[j])
    assert (W != W.T).nnz == 0  # symmetric
    assert np.all(W.diagonal() == 0)
    assert W.nnz <= 2 * 5 * len(X)  # sparse: at most 2k entries per row


def test_within_class_graph_gives_every_point_k_neighbours():
    X, y = _blobs(seed=2)
    W, t = knn_graph(X, 4, y, None, "within_class")
    assert np.all(np.diff(W.indptr) >= 4)
    # the default heat-kernel parameter is the mean squared edge length
    D = cdist(X, X, "sqeuclidean")
    directed = [np.sort(D[a, y == y[a]])[1:5] for a in range(len(X))]
    assert t == pytest.approx(np.mean(directed), rel=1e-12)


def test_unsupervised_graph_ignores_labels():
    X, y = _blobs(seed=3)
    W_unsup, _ = knn_graph(X, 5, None, 1.0)
    lpp = LocalityPreservingProjection(supervised=False, t=1.0).fit(X, y)
    A, B, mean = lpp_matrices(X, W_unsup)
    values = scipy.linalg.eigh(A, B, eigvals_only=True)
    np.testing.assert_allclose(lpp.eigenvalues_, values[:3], rtol=1e-9)


def test_constant_channel_is_removed_not_returned_as_a_free_direction():
    X, y = _blobs(seed=4, dim=4)
    Xc = np.column_stack([X, np.full(len(X), 0.7)])
    lpp = LocalityPreservingProjection(n_components=3, t=4.0).fit(Xc, y)
    ref = LocalityPreservingProjection(n_components=3, t=4.0).fit(X, y)
    assert lpp.n_components_ == 3
    np.testing.assert_allclose(lpp.components_[:, -1], 0.0, atol=1e-12)
    angles = scipy.linalg.subspace_angles(lpp.components_[:, :4].T, ref.components_.T)
    assert np.max(angles) < 1e-8
    assert np.all(lpp.eigenvalues_ > 0)


def test_transform_is_affine_projection_and_components_are_b_orthonormal():
    X, y = _blobs(seed=5)
    lpp = LocalityPreservingProjection(n_components=2, t=2.0).fit(X, y)
    Z = lpp.transform(X)
    np.testing.assert_allclose(Z, (X - lpp.mean_) @ lpp.components_.T)
    W, _ = knn_graph(X, 5, y, 2.0)
    _, B, _ = lpp_matrices(X, W)
    np.testing.assert_allclose(lpp.components_ @ B @ lpp.components_.T, np.eye(2), atol=1e-9)


def test_memory_is_linear_graph_for_many_frames():
    rng = np.random.default_rng(6)
    X = rng.normal(size=(20000, 14))
    y = rng.integers(0, 12, 20000)
    lpp = LocalityPreservingProjection().fit(X, y)
    assert lpp.n_edges_ <= 5 * 20000  # never an N x N graph
    assert lpp.transform(X[:10]).shape == (10, 3)
