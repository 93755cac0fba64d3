"""Locality Preserving Projections (He & Niyogi 2003; dissertation section 6.1.1, eq. 6.1).

LPP finds a linear map ``y = A^T (x - mean)`` that keeps neighbouring points close: with a
sparse kNN graph ``W`` (heat-kernel weights ``exp(-||xi - xj||^2 / t)``), degree matrix
``C = diag(W 1)`` and Laplacian ``L = C - W``, the columns of ``A`` are the generalised
eigenvectors of

    X L X^T a = lambda X C X^T a                                         (eq. 6.1)

with the smallest eigenvalues. Here the points are rows, so ``X L X^T`` is ``Xc^T L Xc`` with
``Xc`` the data centred on the degree-weighted mean; both matrices are only ``d x d``.

Stability and the trivial solution: the centring makes ``Xc^T C 1 = 0``, so the constant
embedding (the trivial eigenvector of Laplacian eigenmaps) is outside the search space. The
right-hand matrix ``B = Xc^T C Xc`` is reduced to its numerical range (eigenvalues above
``rtol * max``; directions in which the data do not vary, e.g. a constant channel, are removed
instead of being returned as zero-cost projections), optionally ridge-regularised by
``reg * trace(B) / d``, and the problem is solved as an ordinary symmetric eigenproblem in the
``B``-whitened coordinates. Memory is O(N k + N d): the graph is a sparse matrix with at most
``k`` entries per row (before symmetrisation) and no N x N matrix is formed.
"""

from __future__ import annotations

import numbers

import numpy as np
import scipy.linalg
import scipy.sparse as sp
from scipy.spatial import cKDTree
from sklearn.base import BaseEstimator, TransformerMixin, _fit_context
from sklearn.utils._param_validation import Interval, StrOptions
from sklearn.utils.validation import check_is_fitted, validate_data

__all__ = ["LocalityPreservingProjection", "knn_graph", "lpp_matrices"]


def knn_graph(
    X: np.ndarray,
    n_neighbors: int,
    y: np.ndarray | None = None,
    t: float | None = None,
    graph: str = "within_class",
) -> tuple[sp.csr_matrix, float]:
    """Symmetric sparse kNN graph with heat-kernel weights.

    Parameters
    ----------
    X : numpy.ndarray, shape (N, D)
        Points (rows).
    n_neighbors : int
        Neighbours per point (capped at the number of other points available).
    y : numpy.ndarray, shape (N,), optional
        Class labels. None: unsupervised graph. Given: edges only join points of the same
        class: ``graph="within_class"`` takes each point's k nearest neighbours among its own
        class; ``graph="masked"`` takes the k nearest among all points and deletes the edges
        between classes (the literal reading of the dissertation's w_ij rule).
    t : float, optional
        Heat-kernel parameter (units of squared distance). None: the mean squared length of
        the graph's edges. ``numpy.inf``: binary weights (all 1).
    graph : {"within_class", "masked"}
        See ``y``.

    Returns
    -------
    W : scipy.sparse.csr_matrix, shape (N, N)
        Symmetric (``max(W, W^T)``), non-negative, zero diagonal.
    t : float
        The heat-kernel parameter used.
    """
    n = X.shape[0]
    rows, cols, dist = [], [], []
    if y is None or graph == "masked":
        blocks = [np.arange(n)]
    else:
        blocks = [np.flatnonzero(y == label) for label in np.unique(y)]
    for members in blocks:
        k = min(n_neighbors, len(members) - 1)
        if k < 1:
            continue
        points = X[members]
        d, j = cKDTree(points).query(points, k=k + 1, workers=-1)
        d, j = d.reshape(len(members), k + 1), j.reshape(len(members), k + 1)
        # the query point itself is among its neighbours; drop it (also for duplicates)
        own = j == np.arange(len(members))[:, None]
        keep_self = ~own.any(axis=1)  # a duplicate pushed the point itself out: drop the last
        own[keep_self, -1] = True
        d = d[~own].reshape(len(members), k)
        j = j[~own].reshape(len(members), k)
        rows.append(np.repeat(members, k))
        cols.append(members[j.ravel()])
        dist.append(d.ravel())
    if rows:
        rows_a, cols_a, dist_a = np.concatenate(rows), np.concatenate(cols), np.concatenate(dist)
    else:
        rows_a = cols_a = np.zeros(0, dtype=np.intp)
        dist_a = np.zeros(0)
    if y is not None and graph == "masked":
        same = y[rows_a] == y[cols_a]
        rows_a, cols_a, dist_a = rows_a[same], cols_a[same], dist_a[same]
    sq = dist_a**2
    if t is None:
        t = float(sq.mean()) if sq.size and sq.mean() > 0 else 1.0
    weights = np.ones_like(sq) if np.isinf(t) else np.exp(-sq / t)
    W = sp.csr_matrix((weights, (rows_a, cols_a)), shape=(n, n))
    W = W.maximum(W.T).tocsr()  # no self-loops: each point's own index was removed above
    W.eliminate_zeros()
    return W, float(t)


def lpp_matrices(X: np.ndarray, W: sp.spmatrix) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The d x d matrices of eq. 6.1 for rows ``X`` and graph ``W``.

    Returns
    -------
    A : numpy.ndarray, shape (D, D)
        ``Xc^T L Xc`` (left-hand side).
    B : numpy.ndarray, shape (D, D)
        ``Xc^T C Xc`` (right-hand side).
    mean : numpy.ndarray, shape (D,)
        Degree-weighted mean used for centring (plain mean when the graph has no edges).
    """
    degree = np.asarray(W.sum(axis=1)).ravel()
    total = degree.sum()
    mean = (degree @ X) / total if total > 0 else X.mean(axis=0)
    Xc = X - mean
    B = Xc.T @ (degree[:, None] * Xc)
    A = B - Xc.T @ (W @ Xc)
    return (A + A.T) / 2.0, (B + B.T) / 2.0, mean


class LocalityPreservingProjection(TransformerMixin, BaseEstimator):
    """Locality Preserving Projections as a scikit-learn transformer.

    Parameters
    ----------
    n_components : int, default 3
        Output dimension (the dissertation's d = 3). Capped at the numerical rank of the data;
        the number used is ``n_components_``.
    n_neighbors : int, default 5
        k of the kNN graph.
    t : float or None, default None
        Heat-kernel parameter, in squared input units. None: the mean squared edge length of
        the graph (recorded in ``t_``). ``numpy.inf``: binary weights.
    supervised : bool, default True
        Use the labels passed to ``fit`` (edges only between points of the same class, as in
        the dissertation). Without labels, or with False, the graph is unsupervised.
    graph : {"within_class", "masked"}, default "within_class"
        Supervised graph rule, see :func:`knn_graph`.
    reg : float, default 0.0
        Ridge added to the right-hand matrix, as a fraction of its mean eigenvalue.
    rtol : float, default 1e-10
        Directions whose right-hand eigenvalue is below ``rtol`` times the largest are removed.

    Attributes
    ----------
    components_ : numpy.ndarray, shape (n_components_, n_features_in_)
        Projection directions (rows), ``B``-orthonormal, ordered by increasing eigenvalue.
    eigenvalues_ : numpy.ndarray, shape (n_components_,)
        Generalised eigenvalues (locality cost per unit of weighted variance), ascending.
    mean_ : numpy.ndarray, shape (n_features_in_,)
        Centre subtracted before projecting.
    t_ : float
        Heat-kernel parameter used.
    n_components_ : int
    n_edges_ : int
        Number of (undirected) graph edges.
    """

    _parameter_constraints: dict = {
        "n_components": [Interval(numbers.Integral, 1, None, closed="left")],
        "n_neighbors": [Interval(numbers.Integral, 1, None, closed="left")],
        "t": [Interval(numbers.Real, 0, None, closed="right"), None],
        "supervised": ["boolean"],
        "graph": [StrOptions({"within_class", "masked"})],
        "reg": [Interval(numbers.Real, 0, None, closed="left")],
        "rtol": [Interval(numbers.Real, 0, 1, closed="left")],
    }

    def __init__(
        self,
        *,
        n_components=3,
        n_neighbors=5,
        t=None,
        supervised=True,
        graph="within_class",
        reg=0.0,
        rtol=1e-10,
    ):
        self.n_components = n_components
        self.n_neighbors = n_neighbors
        self.t = t
        self.supervised = supervised
        self.graph = graph
        self.reg = reg
        self.rtol = rtol

    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y=None):
        """Fit the projection on rows ``X`` (shape (N, D)), labels ``y`` (shape (N,)) optional."""
        X = validate_data(self, X, dtype=np.float64, ensure_min_samples=2)
        labels = None
        if self.supervised and y is not None:
            labels = np.asarray(y)
            if labels.shape != (X.shape[0],):
                raise ValueError(
                    f"y must have shape ({X.shape[0]},) (one label per row of X); got "
                    f"{labels.shape}."
                )
        W, self.t_ = knn_graph(X, self.n_neighbors, labels, self.t, self.graph)
        self.n_edges_ = int(W.nnz // 2)
        A, B, self.mean_ = lpp_matrices(X, W)
        if self.n_edges_ == 0:  # no neighbours at all: fall back to the covariance
            B = (X - self.mean_).T @ (X - self.mean_)
            A = np.zeros_like(B)
        if self.reg > 0:
            B = B + self.reg * np.trace(B) / B.shape[0] * np.eye(B.shape[0])
        s, U = scipy.linalg.eigh(B)
        keep = s > self.rtol * max(s.max(), 0.0) if s.max() > 0 else np.zeros_like(s, bool)
        if not keep.any():
            keep[-1] = True
            s = np.where(keep, 1.0, s)
        M = U[:, keep] / np.sqrt(s[keep])
        values, V = scipy.linalg.eigh(M.T @ A @ M)
        n = min(self.n_components, V.shape[1])
        components = (M @ V[:, :n]).T
        # deterministic sign: the largest-magnitude entry of each direction is positive
        signs = np.sign(components[np.arange(n), np.abs(components).argmax(axis=1)])
        self.components_ = components * np.where(signs == 0, 1.0, signs)[:, None]
        self.eigenvalues_ = values[:n]
        self.n_components_ = n
        return self

    def transform(self, X):
        """Project rows ``X`` (shape (N, D)) to shape (N, n_components_)."""
        check_is_fitted(self)
        X = validate_data(self, X, dtype=np.float64, reset=False)
        return (X - self.mean_) @ self.components_.T

    def get_feature_names_out(self, input_features=None):
        check_is_fitted(self)
        return np.asarray([f"lpp{i}" for i in range(self.n_components_)], dtype=object)
