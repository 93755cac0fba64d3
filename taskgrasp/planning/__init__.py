"""Task-based grasp planning (dissertation 6.3, 4.3, 5.2; issue #8).

- :mod:`~.thumb`: the thumb-constrained search space (pad frame, wrist from the thumb, grid).
- :mod:`~.evaluate`: one candidate -> autograsp -> epsilon, volume, coverage; type rules.
- :mod:`~.search`: the thumb grid and the coarse-to-fine optimiser.
- :mod:`~.annealing`: the unconstrained GraspIt!-style simulated-annealing baseline.
- :mod:`~.select`: ranking by epsilon, coverage, weighted sum or serial selection.
- :mod:`~.plan`: :func:`plan`, the front door; :mod:`~.dataset`: the ``grasps`` dataset.
"""

from .evaluate import Evaluation, Evaluator, TaskWrenches
from .plan import PLANNERS, PlannedGrasp, PlanResult, plan
from .thumb import PlanningInputError, SearchGrid

__all__ = [
    "PLANNERS",
    "Evaluation",
    "Evaluator",
    "PlanResult",
    "PlannedGrasp",
    "PlanningInputError",
    "SearchGrid",
    "TaskWrenches",
    "plan",
]
