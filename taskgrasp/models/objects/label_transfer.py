"""Transfer thumb labels from a labelled object to a new one by shape matching.

The dissertation's future work (chapter 7): a novel object takes the labels of the most similar
labelled object. Here (issue #15, part 3b):

1. **Registration** (:func:`register`): a similarity ``p_target = s R p_source + t`` between the
   two object frames. Both meshes are already in their principal-axes frames (COM at the
   origin, axes by increasing moment, :mod:`.model`), so the rotation is close to one of the 4
   proper axis-sign flips; when two principal second moments of mass of an object are within
   :data:`MOMENT_TIE` of each other those axes may come out swapped, and the flips of the swap
   are tried as well. The scale starts at the geometric mean of the extents' ratios. Each start
   is refined by ICP on a coarse sample, the best two again on a fine one, and the lowest
   residual wins. ``scaling="axes"`` fits one scale per source principal axis instead,
   ``p_target = R (s * p_source) + t`` (objects of other proportions: a short claw hammer
   against the long library hammer); :func:`transfer_labels` tries both by default and keeps
   the one that carries more labels.
2. **ICP** (:func:`icp`): our own, over surface samples with scipy's ``cKDTree``, because the
   fit must be *symmetric*: ``trimesh.registration.icp`` matches source points to the target
   only, and with a free scale a one-sided fit can shrink the source onto part of the target
   (every source point finds a close target point while half of the target is left uncovered).
   Here each iteration pairs every source sample with its nearest target sample *and* every
   target sample with its nearest source sample, and solves the similarity in closed form
   (Umeyama 1991; :func:`axis_similarity` for per-axis scales). The residual is the RMS of the
   paired distances in the target frame (m): it includes the samples' spacing (about 1.6 mm
   for the library hammer against itself), so it ranks matches rather than measuring error.
3. **Carrying the labels** (:func:`transfer_labels`, :func:`carry_labels`): each label
   position is mapped by the registration; its distance to the target's triangle surface
   (exact closest point, before any projection) is measured, and labels farther than ``tol``
   (2 mm) are rejected. The rest are projected to the closest target surface point and take the
   target face's outward normal there; the direction is mapped (``R (s * d)``), snapped to the
   nearest target object axis, and the label is dropped when that axis is no longer admissible
   (``|axis . n| > MAX_NORMAL_COS``).
   Region names are kept; the source is ``transferred``.

:func:`best_match` ranks candidate objects by their coarse registration residual.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh
from scipy.spatial import cKDTree

from .labels import AXES, MAX_NORMAL_COS, ThumbLabels, sample_faces
from .model import ObjectModel

__all__ = [
    "MOMENT_TIE",
    "SCALINGS",
    "LabelTransfer",
    "Registration",
    "axis_similarity",
    "best_match",
    "carry_labels",
    "icp",
    "initial_rotations",
    "register",
    "similarity",
    "transfer_labels",
]

#: Registration models of :func:`transfer_labels`.
SCALINGS = ("best", "uniform", "axes")
#: Relative difference of two principal second moments of mass below which their axes may swap.
MOMENT_TIE = 0.2
_FLIPS = [np.diag(s) for s in ((1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1))]


@dataclass(frozen=True)
class Registration:
    """A similarity from a source object frame to a target object frame.

    Attributes
    ----------
    T_target_source : (4, 4) float array
        ``[[R diag(s), t], [0, 1]]``: ``p_target = R (s * p_source) + t`` (m); a similarity
        ``s R`` when the three scales are equal.
    scale : float
        Geometric mean of the scales (the scale of a similarity).
    rotation : (3, 3) float array
        ``R`` (proper rotation).
    rms : float
        Symmetric RMS distance of paired surface samples after the fit, m (target frame).
    inlier_fraction : float
        Fraction of the paired distances below the tolerance it was asked with.
    start : int
        Index of the winning start of :func:`initial_rotations`.
    iterations : int
    scales : (3,) float array
        Scale along each source principal axis (all ``scale`` for a similarity).
    scaling : str
        ``uniform`` or ``axes`` (:func:`register`).
    """

    T_target_source: np.ndarray
    scale: float
    rotation: np.ndarray
    rms: float
    inlier_fraction: float
    start: int
    iterations: int
    scales: np.ndarray | None = None
    scaling: str = "uniform"

    def __post_init__(self):
        if self.scales is None:
            object.__setattr__(self, "scales", np.full(3, float(self.scale)))


@dataclass(frozen=True)
class LabelTransfer:
    """Labels carried from a source object to a target, with how well the shapes matched.

    Attributes
    ----------
    labels : ThumbLabels
        On the target (object frame), region names from the source, source ``transferred``.
    source : str
        The source object's name.
    registration : Registration
    distances : (n_source,) float array
        Distance of each mapped source label to the target surface before projection, m.
    source_index : (n,) int array
        For each transferred label, the index of the source label it came from.
    n_source : int
        Labels offered.
    n_rejected_distance : int
        Dropped because their mapped point is more than ``tol`` off the target surface.
    n_rejected_direction : int
        Dropped because the snapped direction is not admissible at the target normal.
    tol : float
        m.
    """

    labels: ThumbLabels
    source: str
    registration: Registration
    distances: np.ndarray
    source_index: np.ndarray
    n_source: int
    n_rejected_distance: int
    n_rejected_direction: int
    tol: float

    @property
    def T_target_source(self) -> np.ndarray:
        """(4, 4) similarity of the registration."""
        return self.registration.T_target_source

    @property
    def scale(self) -> float:
        return self.registration.scale

    @property
    def rms(self) -> float:
        """Registration residual, m."""
        return self.registration.rms

    @property
    def n_rejected(self) -> int:
        return self.n_rejected_distance + self.n_rejected_direction


def similarity(x: np.ndarray, y: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Least-squares similarity ``y ~ s R x + t`` of paired points (Umeyama 1991).

    Parameters
    ----------
    x, y : (n, 3) float arrays, paired

    Returns
    -------
    s : float, R : (3, 3) proper rotation, t : (3,)
    """
    mx, my = x.mean(axis=0), y.mean(axis=0)
    xc, yc = x - mx, y - my
    u, sig, vt = np.linalg.svd(yc.T @ xc / len(x))
    d = np.ones(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        d[2] = -1
    rot = u @ np.diag(d) @ vt
    var_x = (xc**2).sum() / len(x)
    s = float((sig * d).sum() / var_x)
    return s, rot, my - s * rot @ mx


def _spread(obj: ObjectModel) -> np.ndarray:
    """Second moments of the mass along the object axes, ``int x_i^2 dm`` (kg m^2), (3,).

    From the principal inertia ``I_i = C_j + C_k``: ``C_i = (I_x + I_y + I_z) / 2 - I_i``. Axes
    are ambiguous when these tie, not when the moments of inertia do (an elongated object has
    ``I_y ~ I_z`` whatever its cross-section, both dominated by its length).
    """
    moments = np.diag(obj.inertia)
    return moments.sum() / 2 - moments


def initial_rotations(target: ObjectModel, source: ObjectModel) -> list[np.ndarray]:
    """Starting rotations source -> target: the 4 proper sign flips of the principal axes, and
    their products with a swap of two axes whose second moments of mass tie (:data:`MOMENT_TIE`)
    in either object. Returns a list of (3, 3) proper rotations, the identity first."""
    starts = list(_FLIPS)
    for i, j in ((0, 1), (1, 2), (0, 2)):
        tie = False
        for obj in (target, source):
            mi, mj = _spread(obj)[[i, j]]
            tie |= abs(mi - mj) <= MOMENT_TIE * max(mi, mj)
        if tie:
            swap = np.eye(3)[[j if k == i else i if k == j else k for k in range(3)]]
            swap[3 - i - j] *= -1  # keep det = +1
            starts += [f @ swap for f in _FLIPS]
    return starts


def _samples(obj: ObjectModel, n: int, rng: np.random.Generator) -> np.ndarray:
    points, _ = sample_faces(obj.mesh, np.arange(len(obj.mesh.faces)), n, rng)
    return points


def axis_similarity(
    x: np.ndarray, y: np.ndarray, rot: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Least-squares ``y ~ R (s * x) + t`` with one scale per source axis: one alternation.

    With the rotation fixed at ``rot`` the scales and the translation are a linear regression
    per axis of ``R^T y`` on ``x``; with those scales fixed the rotation and translation are an
    orthogonal Procrustes fit (Umeyama without scale) of ``s * x`` onto ``y``.

    Parameters
    ----------
    x, y : (n, 3) float arrays, paired
    rot : (3, 3) current rotation

    Returns
    -------
    s : (3,) positive scales, R : (3, 3) proper rotation, t : (3,)
    """
    w = y @ rot
    xc = x - x.mean(axis=0)
    wc = w - w.mean(axis=0)
    scales = np.clip((xc * wc).sum(axis=0) / (xc**2).sum(axis=0), 1e-3, None)
    sx = x * scales
    mx, my = sx.mean(axis=0), y.mean(axis=0)
    u, _, vt = np.linalg.svd((y - my).T @ (sx - mx))
    d = np.ones(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        d[2] = -1
    rot = u @ np.diag(d) @ vt
    return scales, rot, my - rot @ mx


def icp(
    x: np.ndarray,
    y: np.ndarray,
    s,
    rot: np.ndarray,
    t: np.ndarray,
    *,
    dense_x: np.ndarray | None = None,
    dense_y: np.ndarray | None = None,
    trees: tuple[cKDTree, cKDTree] | None = None,
    iterations: int = 60,
    rtol: float = 1e-4,
    scaling: str = "uniform",
):
    """Symmetric ICP of point sets ``x`` (source) onto ``y`` (target): ``y ~ R (s * x) + t``.

    Each of ``x`` is paired with its nearest point of ``dense_y`` and each of ``y`` with its
    nearest point of ``dense_x`` (mapped by the current transform).

    Parameters
    ----------
    x : (n, 3) source surface samples; y : (m, 3) target surface samples (m)
    s : float or (3,) array
        Starting scale (per source axis with ``scaling="axes"``).
    rot, t : starting rotation (3, 3) and translation (3,)
    dense_x, dense_y : (N, 3), (M, 3) float arrays, optional
        Denser samples of the same surfaces to pair with (default ``x`` and ``y``).
    trees : (cKDTree, cKDTree), optional
        Trees of ``dense_x`` and ``dense_y`` (built when not given).
    iterations : int
        At most this many updates.
    rtol : float
        Stop when the RMS improves by less than this fraction of itself.
    scaling : {"uniform", "axes"}
        A similarity (:func:`similarity`), or one scale per source principal axis
        (:func:`axis_similarity`).

    Returns
    -------
    s (3,), rot, t, rms (m), distances (n + m,) m, iterations used
    """
    dense_x = x if dense_x is None else dense_x
    dense_y = y if dense_y is None else dense_y
    tree_x, tree_y = trees if trees is not None else (cKDTree(dense_x), cKDTree(dense_y))
    s = np.broadcast_to(np.asarray(s, dtype=float), (3,)).copy()
    last = np.inf
    for k in range(iterations + 1):
        _, j = tree_y.query((x * s) @ rot.T + t)  # source -> target
        _, i = tree_x.query(((y - t) @ rot) / s)  # target -> source, in the source frame
        src = np.vstack([x, dense_x[i]])
        dst = np.vstack([dense_y[j], y])
        dist = np.linalg.norm((src * s) @ rot.T + t - dst, axis=1)
        rms = float(np.sqrt(np.mean(dist**2)))
        if k == iterations or last - rms < rtol * rms:
            return s, rot, t, rms, dist, k
        last = rms
        if scaling == "axes":
            s, rot, t = axis_similarity(src, dst, rot)
        else:
            scale, rot, t = similarity(src, dst)
            s = np.full(3, scale)
    raise AssertionError("unreachable")


def register(
    target: ObjectModel,
    source: ObjectModel,
    *,
    n_points: int = 1500,
    tree_points: int = 6000,
    coarse: tuple[int, int] = (300, 1500),
    refine: int = 2,
    scaling: str = "uniform",
    rng: np.random.Generator | None = None,
    tol: float = 0.002,
) -> Registration:
    """Best similarity source -> target over the starts of :func:`initial_rotations`.

    Every start runs ICP on a coarse sample; the ``refine`` best coarse fits run again on the
    fine sample, and the lowest fine residual wins.

    Parameters
    ----------
    target, source : ObjectModel
    n_points : int
        Fine stage: surface samples per object that are paired each iteration.
    tree_points : int
        Fine stage: surface samples per object they are paired with (their spacing bounds how
        well a pair can agree; the paired points are the first ``n_points`` of them).
    coarse : (int, int)
        ``(n_points, tree_points)`` of the coarse stage.
    refine : int
        Coarse fits refined; 0 returns the best coarse fit (what :func:`best_match` uses).
    scaling : {"uniform", "axes"}
        One scale (a similarity), or one per source principal axis (for objects of other
        proportions, e.g. a short claw hammer against a long one); starts from the extents'
        ratios along the axes the start rotation pairs.
    rng : numpy.random.Generator, optional
        Draws the samples; default ``default_rng(0)`` so the same objects register the same.
    tol : float
        Distance that counts as an inlier in :attr:`Registration.inlier_fraction`, m.

    Returns
    -------
    Registration
    """
    if scaling not in ("uniform", "axes"):
        raise ValueError(f"register: scaling={scaling!r}; expected 'uniform' or 'axes'")
    rng = np.random.default_rng(0) if rng is None else rng
    n_dense = max(tree_points, n_points, *coarse) if refine else max(coarse)
    ys, xs = _samples(target, n_dense, rng), _samples(source, n_dense, rng)
    s0 = float(np.exp(np.mean(np.log(target.dimensions / source.dimensions))))
    stages = [(coarse, list(enumerate(initial_rotations(target, source))), 30, 1e-3)]
    fits: list[Registration] = []
    for (n_pair, n_tree), starts, iterations, rtol in stages:
        n_tree = max(n_tree, n_pair)
        dense_x, dense_y = xs[:n_tree], ys[:n_tree]
        trees = (cKDTree(dense_x), cKDTree(dense_y))
        fits = []
        for k, start in starts:
            if isinstance(start, np.ndarray):  # a start rotation: scales from the extents
                pairs = np.abs(start).argmax(axis=0)  # source axis j -> target axis pairs[j]
                ratio = target.dimensions[pairs] / source.dimensions
                s = ratio if scaling == "axes" else s0
                s, rot, t = s, start, np.zeros(3)
            else:
                s, rot, t = start
            s, rot, t, rms, dist, it = icp(
                xs[:n_pair],
                ys[:n_pair],
                s,
                rot,
                t,
                dense_x=dense_x,
                dense_y=dense_y,
                trees=trees,
                iterations=iterations,
                rtol=rtol,
                scaling=scaling,
            )
            T = np.eye(4)
            T[:3, :3], T[:3, 3] = rot * s, t  # R diag(s)
            scale = float(np.exp(np.log(s).mean()))
            inliers = float(np.mean(dist <= tol))
            fits.append(Registration(T, scale, rot, rms, inliers, k, it, s.copy(), scaling))
        fits.sort(key=lambda f: f.rms)
        if refine and len(stages) == 1:
            best = [(f.start, (f.scales, f.rotation, f.T_target_source[:3, 3])) for f in fits]
            stages.append(((n_points, tree_points), best[:refine], 60, 1e-4))
    return fits[0]


def best_match(
    target: ObjectModel,
    candidates: dict[str, ObjectModel],
    *,
    n_points: int = 300,
    tree_points: int = 1500,
    rng: np.random.Generator | None = None,
) -> list[tuple[str, float]]:
    """Candidates ranked by coarse registration residual onto ``target`` (best first).

    Parameters
    ----------
    target : ObjectModel
    candidates : dict name -> ObjectModel
        E.g. the labelled library objects.
    n_points, tree_points : int
        Coarse sample counts (see :func:`register`).
    rng : numpy.random.Generator, optional
        Default ``default_rng(0)``; each candidate gets its own child generator.

    Returns
    -------
    list of (name, rms in m)
    """
    if not candidates:
        raise ValueError(f"best_match for {target.name}: no candidate objects given")
    rng = np.random.default_rng(0) if rng is None else rng
    seeds = rng.spawn(len(candidates))
    scores = [
        (name, register(target, obj, coarse=(n_points, tree_points), refine=0, rng=g).rms)
        for (name, obj), g in zip(candidates.items(), seeds, strict=True)
    ]
    return sorted(scores, key=lambda item: (item[1], item[0]))


def transfer_labels(
    target: ObjectModel,
    source: ObjectModel,
    source_labels: ThumbLabels,
    *,
    tol: float = 0.002,
    registration: Registration | None = None,
    scaling: str = "best",
    rng: np.random.Generator | None = None,
) -> LabelTransfer:
    """Carry ``source_labels`` onto ``target`` through a shape registration (module docstring).

    Parameters
    ----------
    target : ObjectModel
        The new object.
    source : ObjectModel
        The labelled object (``source_labels`` are in its object frame).
    source_labels : ThumbLabels
    tol : float
        Largest distance (m) of a mapped label to the target surface, measured before
        projection, for the label to be kept.
    registration : Registration, optional
        Use this instead of :func:`register` (e.g. a known transform).
    scaling : {"best", "uniform", "axes"}
        Registration model (:func:`register`): a similarity, one scale per principal axis, or
        (default) both, keeping the one that carries more labels (ties: the lower residual).
        On the 14 shared scans from their best-matching library objects a similarity kept 352
        labels, per-axis scales 397 and the better of the two 455 (neither wins everywhere:
        per-axis scales fit a short claw hammer to the long library hammer, 9 -> 37 labels,
        but lose the drill's handle, 32 -> 10).
    rng : numpy.random.Generator, optional
        Passed to :func:`register`.

    Returns
    -------
    LabelTransfer

    Raises
    ------
    ValueError
        If the labels are not ``source``'s, or ``tol`` is not positive.
    """
    if source_labels.object != source.name:
        raise ValueError(
            f"transfer_labels: the labels are of {source_labels.object!r}, the source object is "
            f"{source.name!r}; pass the source object's own labels"
        )
    if not tol > 0:
        raise ValueError(f"transfer_labels: tol={tol!r}; expected a distance > 0 in metres")
    if len(source_labels) == 0:
        raise ValueError(f"transfer_labels: {source.name} has no labels to transfer")
    if registration is not None:
        return carry_labels(target, source, source_labels, registration, tol)
    if scaling not in SCALINGS:
        raise ValueError(f"transfer_labels: scaling={scaling!r}; expected one of {SCALINGS}")
    modes = ("uniform", "axes") if scaling == "best" else (scaling,)
    tries = [
        carry_labels(
            target,
            source,
            source_labels,
            register(target, source, scaling=m, rng=rng, tol=tol),
            tol,
        )
        for m in modes
    ]
    return min(tries, key=lambda tr: (-len(tr.labels), tr.rms))


def carry_labels(
    target: ObjectModel,
    source: ObjectModel,
    source_labels: ThumbLabels,
    reg: Registration,
    tol: float = 0.002,
) -> LabelTransfer:
    """Step 3 of the module docstring: map, measure, reject, project, snap, for a registration."""
    T = reg.T_target_source
    mapped = source_labels.positions @ T[:3, :3].T + T[:3, 3]
    closest, dist, tri = trimesh.proximity.closest_point(target.mesh, mapped)
    near = dist <= tol
    normals = target.mesh.face_normals[tri]
    turned = (source_labels.directions * reg.scales) @ reg.rotation.T
    names = np.array([("+x", "+y", "+z")[int(np.argmax(np.abs(d)))] for d in turned])
    cosines = np.abs(np.einsum("ij,ij->i", normals, np.array([AXES[a] for a in names])))
    keep = near & (cosines <= MAX_NORMAL_COS)
    labels = ThumbLabels(
        object=target.name,
        positions=closest[keep],
        normals=normals[keep],
        directions=np.array([AXES[a] for a in names[keep]]).reshape(-1, 3),
        axes=names[keep],
        regions=np.asarray(source_labels.regions)[keep],
        sources=np.array(["transferred"] * int(keep.sum())),
    )
    return LabelTransfer(
        labels=labels,
        source=source.name,
        registration=reg,
        distances=np.asarray(dist),
        source_index=np.flatnonzero(keep),
        n_source=len(source_labels),
        n_rejected_distance=int((~near).sum()),
        n_rejected_direction=int((near & ~keep).sum()),
        tol=tol,
    )
