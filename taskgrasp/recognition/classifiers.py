"""Trajectory estimators and the recognition methods (dissertation 6.1-6.2, 6.4.1).

All estimators here take ``X`` = a 1-D object array of trajectories, each ``(n_i, d)`` (see
:func:`taskgrasp.recognition.trajectories.as_trajectory_array`), so they compose in a
:class:`sklearn.pipeline.Pipeline` and work with ``cross_val_score`` and ``GridSearchCV``.

Methods (:data:`METHODS`, name -> factory returning an unfitted Pipeline):

``lpp_hausdorff``
    The dissertation's method: supervised LPP on all training frames (time ignored, d = 3),
    Hausdorff distance between projected trajectories, kNN with k = 5.
``raw_hausdorff``
    Hausdorff kNN in the raw sensor space (no LPP).
``lda_final_pose_knn``
    The dissertation's baseline: LDA on the final grasp pose reduced to 3 dimensions, kNN
    (k = 5) in that space.
``final_pose_knn``
    kNN (k = 5, Euclidean) on the final grasp pose.
``lda_final_pose``
    LDA's own classifier on the full final pose.

Every method takes ``preprocess`` (:class:`GlovePreprocessor`) and ``screen``
(:class:`~taskgrasp.recognition.screening.ChannelScreen`: drop flagged channels, scale),
both fitted on the training trajectories only.
"""

from __future__ import annotations

import numbers
from collections.abc import Callable

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin, TransformerMixin
from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
from sklearn.neighbors import KNeighborsClassifier
from sklearn.pipeline import Pipeline
from sklearn.utils.validation import check_is_fitted

from taskgrasp.recognition.hausdorff import pairwise_trajectory_distances
from taskgrasp.recognition.lpp import LocalityPreservingProjection
from taskgrasp.recognition.preprocessing import GlovePreprocessor
from taskgrasp.recognition.screening import ChannelScreen
from taskgrasp.recognition.trajectories import as_trajectory_array, final_poses, stack_frames

__all__ = [
    "DISSERTATION_CONFIG",
    "CappedLDA",
    "METHODS",
    "FinalPose",
    "TrajectoryKNNClassifier",
    "TrajectoryLPP",
    "build_method",
]


def _check_labels(X: np.ndarray, y) -> np.ndarray:
    y = np.asarray(y)
    if y.shape != (len(X),):
        raise ValueError(
            f"y must have one label per trajectory, shape ({len(X)},); got shape {y.shape}."
        )
    return y


class TrajectoryLPP(TransformerMixin, BaseEstimator):
    """LPP fitted on the frames of the training trajectories, applied to every trajectory.

    Parameters
    ----------
    n_components, n_neighbors, t, supervised, graph, reg
        As :class:`~taskgrasp.recognition.lpp.LocalityPreservingProjection`; the supervised
        graph uses each frame's trajectory label.
    frame_stride : int, default 1
        Fit on every ``frame_stride``-th frame of each trajectory (all frames when 1). The
        projection is applied to all frames.

    Attributes
    ----------
    lpp_ : LocalityPreservingProjection
    n_frames_fit_ : int
        Frames the projection was fitted on.
    """

    def __init__(
        self,
        *,
        n_components=3,
        n_neighbors=5,
        t=None,
        supervised=True,
        graph="within_class",
        reg=0.0,
        frame_stride=1,
    ):
        self.n_components = n_components
        self.n_neighbors = n_neighbors
        self.t = t
        self.supervised = supervised
        self.graph = graph
        self.reg = reg
        self.frame_stride = frame_stride

    def fit(self, X, y=None):
        """Fit on trajectories ``X`` (object array of (n_i, d)) with labels ``y`` (N,)."""
        X = as_trajectory_array(X)
        if not isinstance(self.frame_stride, numbers.Integral) or self.frame_stride < 1:
            raise ValueError(f"frame_stride must be an integer >= 1; got {self.frame_stride!r}.")
        frames, owner = stack_frames([t[:: self.frame_stride] for t in X])
        labels = None if y is None else _check_labels(X, y)[owner]
        self.lpp_ = LocalityPreservingProjection(
            n_components=self.n_components,
            n_neighbors=self.n_neighbors,
            t=self.t,
            supervised=self.supervised,
            graph=self.graph,
            reg=self.reg,
        ).fit(frames, labels)
        self.n_frames_fit_ = int(len(frames))
        self.n_features_in_ = frames.shape[1]
        return self

    def transform(self, X):
        """Project every trajectory: object array of (n_i, n_components_)."""
        check_is_fitted(self)
        return as_trajectory_array([self.lpp_.transform(t) for t in as_trajectory_array(X)])


class FinalPose(TransformerMixin, BaseEstimator):
    """The final grasp pose of each trajectory (its last frame), shape (N, d). Stateless."""

    def fit(self, X, y=None):
        self.n_features_in_ = as_trajectory_array(X)[0].shape[1]
        return self

    def transform(self, X):
        return final_poses(X)


class CappedLDA(LinearDiscriminantAnalysis):
    """LDA whose dimension is capped at what a training fold allows, with a note.

    LDA has at most ``min(n_features, n_classes - 1)`` discriminant directions; a training fold
    that holds fewer classes than ``n_components + 1`` (e.g. 3 classes for LDA(3)) would make
    :class:`~sklearn.discriminant_analysis.LinearDiscriminantAnalysis` raise. This one fits
    with the capped dimension and says so in ``note_`` ("" when not capped).

    Attributes
    ----------
    n_components_used_ : int or None
    note_ : str
    """

    def fit(self, X, y):
        wanted = self.n_components
        allowed = min(np.shape(X)[1], len(np.unique(y)) - 1)
        self.note_ = ""
        if allowed < 1:
            raise ValueError(
                f"LDA needs at least 2 classes in the training part; it holds {len(np.unique(y))}"
            )
        if wanted is not None and wanted > allowed:
            self.note_ = (
                f"LDA dimension capped at {allowed} (asked {wanted}): the training part has "
                f"{len(np.unique(y))} classes and {np.shape(X)[1]} features"
            )
            self.n_components = allowed
            try:
                super().fit(X, y)
            finally:
                self.n_components = wanted
        else:
            super().fit(X, y)
        self.n_components_used_ = self.transform(np.asarray(X)[:1]).shape[1]
        return self


class TrajectoryKNNClassifier(ClassifierMixin, BaseEstimator):
    """kNN over trajectories: a pairwise trajectory distance + ``KNeighborsClassifier``.

    ``predict`` computes the test x train distance matrix with
    :func:`~taskgrasp.recognition.hausdorff.pairwise_trajectory_distances` and passes it to a
    ``KNeighborsClassifier(metric="precomputed")`` fitted on the training labels.

    Parameters
    ----------
    n_neighbors : int, default 5
        k (the dissertation's k = 5); capped at the number of training trajectories.
    metric : {"hausdorff", "modified_hausdorff", "mean_pairwise"}, default "hausdorff"
    weights : {"uniform", "distance"}, default "uniform"

    Attributes
    ----------
    X_fit_ : numpy.ndarray of object, shape (n_train,)
    knn_ : sklearn.neighbors.KNeighborsClassifier
    classes_ : numpy.ndarray
    """

    def __init__(self, *, n_neighbors=5, metric="hausdorff", weights="uniform"):
        self.n_neighbors = n_neighbors
        self.metric = metric
        self.weights = weights

    def fit(self, X, y):
        """Store the training trajectories ``X`` and labels ``y``."""
        X = as_trajectory_array(X)
        y = _check_labels(X, y)
        k = min(self.n_neighbors, len(X))
        self.knn_ = KNeighborsClassifier(n_neighbors=k, metric="precomputed", weights=self.weights)
        # KNeighborsClassifier only keeps the training matrix for queries without a test
        # matrix (kneighbors()), which this class never makes; predict passes test x train.
        self.knn_.fit(np.zeros((len(X), len(X))), y)
        self.X_fit_ = X
        self.classes_ = self.knn_.classes_
        self.n_features_in_ = X[0].shape[1]
        return self

    def distances(self, X) -> np.ndarray:
        """Distances from trajectories ``X`` to the training trajectories, (len(X), n_train)."""
        check_is_fitted(self)
        return pairwise_trajectory_distances(as_trajectory_array(X), self.X_fit_, self.metric)

    def predict(self, X):
        return self.knn_.predict(self.distances(X))

    def predict_proba(self, X):
        return self.knn_.predict_proba(self.distances(X))


def _prep_step(preprocess: bool | dict, screen: bool | dict = False) -> list:
    """The optional front steps: GlovePreprocessor ("prep") and ChannelScreen ("screen")."""
    steps = []
    if preprocess not in (False, None):
        steps.append(("prep", GlovePreprocessor(**({} if preprocess is True else preprocess))))
    if screen not in (False, None):
        steps.append(("screen", ChannelScreen(**({} if screen is True else screen))))
    return steps


def lpp_hausdorff(
    *,
    preprocess: bool | dict = False,
    screen: bool | dict = False,
    n_components: int = 3,
    n_neighbors_graph: int = 5,
    t: float | None = None,
    frame_stride: int = 1,
    k: int = 5,
    metric: str = "hausdorff",
    graph: str = "within_class",
    supervised: bool = True,
) -> Pipeline:
    """[GlovePreprocessor] -> [ChannelScreen] -> TrajectoryLPP -> TrajectoryKNNClassifier.

    Without ``preprocess`` and ``screen`` this is the dissertation's pipeline. ``screen`` is
    True or the keyword arguments of :class:`~taskgrasp.recognition.screening.ChannelScreen`.
    """
    return Pipeline(
        [
            *_prep_step(preprocess, screen),
            (
                "lpp",
                TrajectoryLPP(
                    n_components=n_components,
                    n_neighbors=n_neighbors_graph,
                    t=t,
                    supervised=supervised,
                    graph=graph,
                    frame_stride=frame_stride,
                ),
            ),
            ("knn", TrajectoryKNNClassifier(n_neighbors=k, metric=metric)),
        ]
    )


def raw_hausdorff(
    *,
    preprocess: bool | dict = False,
    screen: bool | dict = False,
    k: int = 5,
    metric: str = "hausdorff",
) -> Pipeline:
    """[GlovePreprocessor] -> [ChannelScreen] -> TrajectoryKNNClassifier, raw sensor space."""
    return Pipeline(
        [
            *_prep_step(preprocess, screen),
            ("knn", TrajectoryKNNClassifier(n_neighbors=k, metric=metric)),
        ]
    )


def final_pose_knn(
    *, preprocess: bool | dict = False, screen: bool | dict = False, k: int = 5
) -> Pipeline:
    """[GlovePreprocessor] -> [ChannelScreen] -> FinalPose -> kNN (Euclidean) on the pose."""
    return Pipeline(
        [
            *_prep_step(preprocess, screen),
            ("pose", FinalPose()),
            ("knn", KNeighborsClassifier(n_neighbors=k)),
        ]
    )


def lda_final_pose_knn(
    *,
    preprocess: bool | dict = False,
    screen: bool | dict = False,
    n_components: int = 3,
    k: int = 5,
) -> Pipeline:
    """[GlovePreprocessor] -> [ChannelScreen] -> FinalPose -> LDA (3-D) -> kNN: the baseline.

    The LDA dimension is capped at ``n_classes - 1`` of a training fold (:class:`CappedLDA`).
    """
    return Pipeline(
        [
            *_prep_step(preprocess, screen),
            ("pose", FinalPose()),
            ("lda", CappedLDA(n_components=n_components)),
            ("knn", KNeighborsClassifier(n_neighbors=k)),
        ]
    )


def lda_final_pose(*, preprocess: bool | dict = False, screen: bool | dict = False) -> Pipeline:
    """[GlovePreprocessor] -> [ChannelScreen] -> FinalPose -> LDA classifier on the pose."""
    return Pipeline(
        [
            *_prep_step(preprocess, screen),
            ("pose", FinalPose()),
            ("lda", LinearDiscriminantAnalysis()),
        ]
    )


#: Recognition methods by name: name -> factory(**params) -> unfitted Pipeline.
METHODS: dict[str, Callable[..., Pipeline]] = {
    "lpp_hausdorff": lpp_hausdorff,
    "raw_hausdorff": raw_hausdorff,
    "final_pose_knn": final_pose_knn,
    "lda_final_pose_knn": lda_final_pose_knn,
    "lda_final_pose": lda_final_pose,
}

#: The dissertation's configuration (section 6.4.1): supervised LPP to d = 3, kNN k = 5,
#: Hausdorff distance, no preprocessing.
DISSERTATION_CONFIG: dict = {
    "method": "lpp_hausdorff",
    "params": {"n_components": 3, "k": 5, "metric": "hausdorff", "preprocess": False},
}


def build_method(name: str, **params) -> Pipeline:
    """The unfitted pipeline of method ``name`` (a key of :data:`METHODS`) with ``params``."""
    if name not in METHODS:
        raise ValueError(f"unknown recognition method {name!r}; expected one of {sorted(METHODS)}.")
    return METHODS[name](**params)
