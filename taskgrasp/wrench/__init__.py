"""Grasp wrench space and quality metrics (dissertation chapter 4; METHOD.md section 2).

Wrenches are ``[fx, fy, fz, tx, ty, tz]`` in the object frame, torque about the centre of mass
divided by a characteristic length (metres) recorded with every grasp wrench space.

Modules: :mod:`~.cones` (linearised friction cones), :mod:`~.grasp_matrix` (grasp matrix and
primitive wrenches), :mod:`~.hull` (qhull facets, Minkowski sums), :mod:`~.gws` (the polytope:
force closure, membership, gauge), :mod:`~.coverage` (Q(k) curves), :mod:`~.metrics` (metrics
and the :data:`METRICS` registry), :mod:`~.robust` (Monte Carlo robust quality), :mod:`~.batch`
(many grasps, several cores), :mod:`~.benchmark` (timings, no MLflow/Hydra).
"""

from .batch import (
    BatchEvaluation,
    GraspEvaluation,
    evaluate_grasp,
    evaluate_grasps,
    evaluate_wrench_space,
)
from .cones import cone_edges_local, friction_cone_edges, tangent_basis
from .coverage import CoverageCurve, coverage_curve
from .errors import DegenerateGraspError, WrenchError, WrenchInputError, WrenchSpaceTooLargeError
from .grasp_matrix import characteristic_length, contact_frames, grasp_matrix, primitive_wrenches
from .gws import GraspWrenchSpace
from .metrics import (
    METRICS,
    epsilon_l1,
    epsilon_linf,
    k0,
    k_min,
    task_coverage,
    task_ellipsoid,
    volume,
)
from .robust import RobustQuality, robust_quality

__all__ = [
    "METRICS",
    "BatchEvaluation",
    "CoverageCurve",
    "DegenerateGraspError",
    "GraspEvaluation",
    "GraspWrenchSpace",
    "RobustQuality",
    "WrenchError",
    "WrenchInputError",
    "WrenchSpaceTooLargeError",
    "characteristic_length",
    "cone_edges_local",
    "contact_frames",
    "coverage_curve",
    "epsilon_l1",
    "epsilon_linf",
    "evaluate_grasp",
    "evaluate_grasps",
    "evaluate_wrench_space",
    "friction_cone_edges",
    "grasp_matrix",
    "k0",
    "k_min",
    "primitive_wrenches",
    "robust_quality",
    "tangent_basis",
    "task_coverage",
    "task_ellipsoid",
    "volume",
]
