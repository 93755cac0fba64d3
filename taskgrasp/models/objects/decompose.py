"""Convex decomposition of a single-part concave mesh into collision parts, and its quality.

A concave object simulated as its convex hull is wrong where it matters: fingers rest on the
hull, up to centimetres off the real surface (issue #15: 2.2x hull/mesh volume for a drill).
:func:`decompose` splits a watertight mesh into convex parts whose union follows the surface.

Methods (a registry of callables, :data:`DECOMPOSERS`):

- ``"coacd"``: CoACD (Wei et al., SIGGRAPH 2022; the ``coacd`` package, MIT), collision-aware
  cutting with a concavity threshold; deterministic for a given ``seed``. The default
  (:data:`DEFAULT_METHOD`), chosen on :func:`compare_decompositions` measurements (see
  ``taskgrasp run benchmark_objects`` and the issue note).
- ``"vhacd"``: V-HACD as built into pybullet (BSD); registered by :mod:`taskgrasp.sim.vhacd`
  because only the ``sim`` layer imports pybullet (the ``taskgrasp`` command loads it).
  Deterministic (no random draw).

All meshes are in the caller's (design) frame, metres.

Why CoACD (measured with :func:`compare_decompositions`, 3000 surface points; single-part
surfaces of the shared ocrtoc scans and of library objects; wall times on 2 cores shared with
other jobs, so compare within a row). ``ratio`` = V(union of parts) / V(mesh); ``out`` = max /
95th-percentile distance of the parts' outer surface from the true mesh, mm:

==================  =====  ==============================  ==============================
mesh                hull   CoACD (defaults below)          V-HACD (pybullet, 200k voxels)
                    exc.   s / parts / ratio / out         s / parts / ratio / out
==================  =====  ==============================  ==============================
scan power_drill    74 %   1.3 / 3 / 1.001 / 1.0, 0.05     1.5 / 3 / 1.143 / 2.9, 2.3
scan scissors      109 %   8.5 / 16 / 1.007 / 1.2, 0.17    2.5 / 10 / 1.304 / 8.2, 3.6
scan mug           184 %   128 / 32 / 1.210 / 6.2, 3.6     13 / 28 / 1.486 / 10.6, 3.8
scan claw hammer   113 %   7.9 / 11 / 1.005 / 1.0, 0.22    1.8 / 5 / 1.232 / 5.6, 3.4
library mug        328 %   24 / 32 / 1.068 / 1.9, 0.65     6.9 / 14 / 1.640 / 6.6, 3.5
library banana      43 %   4.5 / 6 / 1.013 / 1.3, 0.54     1.2 / 2 / 1.246 / 6.9, 6.0
library hammer     147 %   0.7 / 2 / 1.001 / 0.3, 0.10     0.7 / 2 / 1.138 / 1.7, 1.6
library power_drill 95 %   3.9 / 7 / 1.000 / 0.2, 0.01     0.8 / 3 / 1.188 / 12.4, 6.7
==================  =====  ==============================  ==============================

CoACD follows the surface 3-10x closer on every mesh at a similar time, except hollow
thin-walled objects (mugs), where it reaches the 32-part cap and takes 4-10x longer
(``decompose="vhacd"`` is the faster, looser choice there). V-HACD's voxels grow every part
by about half a voxel (13-30 % extra volume). The convex hull is 0.4-3.3x too big and its
surface up to 57 mm off (scanned drill).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import trimesh

#: Hull volume above the mesh volume (relative) beyond which a hull is a poor collision shape.
HULL_EXCESS_WARN = 0.20
#: The decomposition used by ``import_object(decompose="auto")``.
DEFAULT_METHOD = "coacd"
#: Default parameters per method: moderate quality at a few seconds for a scanned object.
DEFAULT_PARAMS: dict[str, dict] = {
    "coacd": {
        # the surfaces handed over are watertight 2-manifolds already (import checks it);
        # CoACD's own remeshing (preprocess "auto"/"on", a 50^3 voxel manifold) measured
        # 18x slower and looser on the hammer scan (129 s, 16 % excess vs 7 s, 1 %)
        "preprocess_mode": "off",
        "threshold": 0.02,
        "max_convex_hull": 32,
        "preprocess_resolution": 50,
        "resolution": 2000,
        "mcts_nodes": 20,
        "mcts_iterations": 100,
        "mcts_max_depth": 3,
        "seed": 0,
    },
    "vhacd": {"resolution": 200_000, "concavity": 0.0025, "maxNumVerticesPerCH": 64},
}


class DecompositionError(ValueError):
    """A convex decomposition could not be made (unknown method, no parts, bad mesh)."""


def hull_excess(mesh: trimesh.Trimesh) -> float:
    """Convex-hull volume over mesh volume, minus one (0 for a convex mesh).

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Watertight mesh (any frame, metres).

    Returns
    -------
    float
        ``V(hull) / V(mesh) - 1``; e.g. 1.2 means the hull holds 120 % more than the object.
    """
    volume = abs(float(mesh.volume))
    if not volume > 0:
        raise DecompositionError(
            f"mesh with {len(mesh.faces)} faces encloses no volume; expected a closed solid"
        )
    return float(mesh.convex_hull.volume) / volume - 1.0


def _as_convex(parts: list[trimesh.Trimesh], min_volume: float) -> list[trimesh.Trimesh]:
    """The convex hull of each part (the methods return hulls up to round-off), tiny ones out."""
    out = []
    for p in parts:
        if len(p.vertices) < 4:
            continue
        centred = p.vertices - p.vertices.mean(axis=0)
        if np.linalg.matrix_rank(centred, tol=1e-9) < 3:
            continue
        hull = p.convex_hull
        if hull.volume > min_volume:
            out.append(hull)
    return out


def _coacd(mesh: trimesh.Trimesh, **params) -> list[trimesh.Trimesh]:
    import coacd  # C++ extension, loaded only when a decomposition is made

    coacd.set_log_level("error")
    result = coacd.run_coacd(
        coacd.Mesh(np.asarray(mesh.vertices, float), np.asarray(mesh.faces, np.int32)),
        **params,
    )
    return [trimesh.Trimesh(np.asarray(v), np.asarray(f), process=True) for v, f in result]


#: ``name -> f(mesh, **params) -> parts`` (design frame). ``vhacd`` is added by taskgrasp.sim.
DECOMPOSERS: dict[str, Callable[..., list[trimesh.Trimesh]]] = {"coacd": _coacd}


def register_decomposer(name: str, function: Callable[..., list[trimesh.Trimesh]]) -> None:
    """Add a decomposition method to :data:`DECOMPOSERS` (used by :mod:`taskgrasp.sim.vhacd`)."""
    DECOMPOSERS[name] = function


def decompose(mesh: trimesh.Trimesh, method: str = DEFAULT_METHOD, **params):
    """Convex parts whose union approximates a watertight mesh.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Single watertight part, design frame, metres.
    method : {"coacd", "vhacd"}
        See the module docstring. ``"vhacd"`` needs :mod:`taskgrasp.sim.vhacd` imported.
    **params
        Method parameters overriding :data:`DEFAULT_PARAMS` (CoACD: ``threshold``, ``seed``,
        ``max_convex_hull``, ...; V-HACD: ``resolution``, ``concavity``, ...).

    Returns
    -------
    list of trimesh.Trimesh
        Convex parts (each its own convex hull) in the mesh's frame, largest first.
    """
    if method not in DECOMPOSERS:
        hint = (
            " (pybullet's V-HACD is registered by taskgrasp.sim.vhacd: import it, as the "
            "taskgrasp command does)"
            if method == "vhacd"
            else ""
        )
        raise DecompositionError(
            f"decomposition method {method!r} is not available; expected one of "
            f"{', '.join(sorted(DECOMPOSERS))}{hint}. Fix: method='{DEFAULT_METHOD}'"
        )
    merged = {**DEFAULT_PARAMS.get(method, {}), **params}
    raw = DECOMPOSERS[method](mesh, **merged)
    parts = _as_convex(raw, min_volume=1e-9 * abs(float(mesh.volume)))
    if not parts:
        raise DecompositionError(
            f"{method} returned no solid part for a mesh of {len(mesh.faces)} faces; expected "
            "at least one. Fix: check the mesh is closed, or use decompose='hull'"
        )
    return sorted(parts, key=lambda p: -p.volume)


def parts_union(parts: list[trimesh.Trimesh]) -> trimesh.Trimesh:
    """The union of convex parts as one watertight mesh (manifold3d booleans)."""
    if len(parts) == 1:
        return parts[0].copy()
    return trimesh.boolean.union(parts, engine="manifold")


@dataclass(frozen=True)
class DecompositionQuality:
    """How well convex parts follow a mesh (all lengths metres, volumes relative to the mesh).

    Attributes
    ----------
    method : str
    seconds : float
        Wall time of the decomposition.
    n_parts : int
    volume_ratio : float
        ``V(union of parts) / V(mesh)``.
    excess : float
        ``V(union - mesh) / V(mesh)``: material the parts add.
    missing : float
        ``V(mesh - union) / V(mesh)``: material the parts lose.
    out_max, out_p95 : float
        Max and 95th-percentile distance from points on the parts' outer surface
        (:func:`outer_surface_points`) to the true mesh: how far a finger resting on a part
        can be off the object.
    in_max, in_p95 : float
        The same from points on the true mesh to the surface of the parts' union (faces left
        inside the union by touching parts can only shorten it).
    """

    method: str
    seconds: float
    n_parts: int
    volume_ratio: float
    excess: float
    missing: float
    out_max: float
    out_p95: float
    in_max: float
    in_p95: float


def _planes(part: trimesh.Trimesh) -> tuple[np.ndarray, np.ndarray]:
    """Outward unit normals (k, 3) and offsets (k,) of a convex part's face planes."""
    hull = part.convex_hull
    normals = np.asarray(hull.face_normals)
    return normals, np.einsum("ij,ij->i", normals, hull.triangles[:, 0])


def outer_surface_points(
    parts: list[trimesh.Trimesh],
    n: int,
    rng: np.random.Generator,
    tol: float = 1e-4,
) -> np.ndarray:
    """Points on the outer surface of a union of convex parts (what a finger can touch).

    Draws ``n`` points on all parts' faces (by area), then drops those inside or within
    ``tol`` of another part: faces where parts touch or overlap are not outer surface.

    Parameters
    ----------
    parts : list of trimesh.Trimesh
        Convex parts, one frame, metres.
    n : int
        Points drawn before the inner ones are dropped.
    rng : numpy.random.Generator
    tol : float
        Metres (0.1 mm): a point closer than this to another part counts as inside it (the
        methods leave gaps of ~1e-5 m between parts cut apart by one plane).

    Returns
    -------
    (m, 3) float array, m <= n
    """
    areas = np.array([p.area for p in parts])
    counts = rng.multinomial(n, areas / areas.sum())
    kept = []
    planes = [_planes(p) for p in parts]
    for i, (part, count) in enumerate(zip(parts, counts, strict=True)):
        if count == 0:
            continue
        points, _ = trimesh.sample.sample_surface(part, int(count), seed=rng)
        inner = np.zeros(len(points), dtype=bool)
        for j, (normals, offsets) in enumerate(planes):
            if j != i:
                inner |= (points @ normals.T - offsets).max(axis=1) <= tol
        kept.append(points[~inner])
    return np.vstack(kept) if kept else np.empty((0, 3))


def surface_deviation(points: np.ndarray, target: trimesh.Trimesh) -> np.ndarray:
    """Distances (n,) from points (n, 3) to ``target``'s surface, metres."""
    _, distance, _ = trimesh.proximity.closest_point(target, np.asarray(points, float))
    return np.asarray(distance)


def decomposition_quality(
    mesh: trimesh.Trimesh,
    parts: list[trimesh.Trimesh],
    *,
    method: str = "",
    seconds: float = float("nan"),
    n_points: int = 4000,
    rng: np.random.Generator | None = None,
) -> DecompositionQuality:
    """Measure how well ``parts`` (convex, same frame) follow the watertight ``mesh``."""
    rng = rng if rng is not None else np.random.default_rng(0)
    union = parts_union(parts)
    volume = abs(float(mesh.volume))
    extra = trimesh.boolean.difference([union, mesh], engine="manifold")
    lost = trimesh.boolean.difference([mesh, union], engine="manifold")
    out = surface_deviation(outer_surface_points(parts, n_points, rng), mesh)
    inn = surface_deviation(trimesh.sample.sample_surface(mesh, n_points, seed=rng)[0], union)
    return DecompositionQuality(
        method=method,
        seconds=float(seconds),
        n_parts=len(parts),
        volume_ratio=float(union.volume) / volume,
        excess=abs(float(extra.volume)) / volume if len(extra.faces) else 0.0,
        missing=abs(float(lost.volume)) / volume if len(lost.faces) else 0.0,
        out_max=float(out.max()),
        out_p95=float(np.percentile(out, 95)),
        in_max=float(inn.max()),
        in_p95=float(np.percentile(inn, 95)),
    )


def compare_decompositions(
    mesh: trimesh.Trimesh,
    methods: dict[str, dict] | None = None,
    *,
    n_points: int = 4000,
    rng: np.random.Generator | None = None,
) -> list[DecompositionQuality]:
    """Decompose ``mesh`` with each method and measure time and quality.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Watertight single-part mesh, metres.
    methods : dict, optional
        ``label -> {"method": name, **params}``; default: every registered method with its
        default parameters, plus the convex hull (``"hull"``) as the reference.
    n_points : int
        Surface points per deviation measure.
    rng : numpy.random.Generator, optional
        Draws the surface points (default seed 0).

    Returns
    -------
    list of DecompositionQuality
        One per entry, in order; ``method`` holds the label.
    """
    if methods is None:
        methods = {"hull": {"method": "hull"}} | {m: {"method": m} for m in sorted(DECOMPOSERS)}
    rng = rng if rng is not None else np.random.default_rng(0)
    rows = []
    for label, spec in methods.items():
        spec = dict(spec)
        name = spec.pop("method", label)
        start = time.perf_counter()
        parts = [mesh.convex_hull] if name == "hull" else decompose(mesh, name, **spec)
        seconds = time.perf_counter() - start
        rows.append(
            decomposition_quality(
                mesh, parts, method=label, seconds=seconds, n_points=n_points, rng=rng
            )
        )
    return rows
