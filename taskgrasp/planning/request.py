"""Checks of a plan's scalar arguments, before anything is loaded or searched.

Every keyword of :func:`taskgrasp.planning.plan` with a numeric range or a fixed set of values
is checked here, so a bad value is one line naming the key, what it expects and an example,
instead of a failure deep in the search (or after it).
"""

from __future__ import annotations

import math
from collections.abc import Callable

from .select import RANKINGS
from .thumb import PlanningInputError

__all__ = ["RANGES", "check_values"]


def _is_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _is_real(v) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and not math.isnan(v)


def _int_at_least(low: int) -> tuple[Callable, str]:
    return (lambda v: _is_int(v) and v >= low), f"an integer >= {low}"


#: key -> (test, what it expects, an example value). ``None`` passes for keys whose default is
#: None (they are optional); every other value must pass the test.
RANGES: dict[str, tuple[Callable, str, object]] = {
    "top_n": (*_int_at_least(1), 5),
    "n_jobs": (*_int_at_least(1), 2),
    "budget": (*_int_at_least(1), 2000),
    "effort_top": (*_int_at_least(1), 10),
    "finalist_top": (*_int_at_least(1), 10),
    "max_labels": (*_int_at_least(1), 8),
    "twc_samples": (*_int_at_least(1), 500),
    "seed": (*_int_at_least(0), 0),
    "m": (*_int_at_least(3), 8),
    "finalist_m": (*_int_at_least(3), 16),
    "mu": (lambda v: _is_real(v) and 0 < v < math.inf, "a finite number > 0", 0.9),
    "f_max": (lambda v: _is_real(v) and v > 0, "a number > 0 (N; inf = no cap)", 20.0),
    "weight": (lambda v: _is_real(v) and 0 <= v <= 1, "a number in [0, 1]", 0.5),
    "threshold": (lambda v: _is_real(v) and 0 <= v <= 1, "a number in [0, 1]", 0.9),
    "rank": (lambda v: v in RANKINGS, f"one of {', '.join(RANKINGS)}", "coverage"),
    "both_directions": (lambda v: isinstance(v, bool), "true or false", True),
    "progress": (lambda v: isinstance(v, bool), "true or false", True),
}


def check_values(task: str | None, values: dict) -> None:
    """Refuse a value out of its range (:data:`RANGES`) or a ranking the request cannot use.

    Parameters
    ----------
    task : str or None
        The plan's task (``rank=coverage`` and the effort rankings need one).
    values : dict
        Keyword arguments of :func:`~taskgrasp.planning.plan` (others are ignored).

    Raises
    ------
    PlanningInputError
        ``<key>: expected <what>; found <value> (e.g. <key>=<example>)``.
    """
    for key, value in values.items():
        if key not in RANGES or value is None:
            continue
        test, what, example = RANGES[key]
        if not test(value):
            raise PlanningInputError(
                f"{key}: expected {what}; found {value!r} (e.g. {key}={example})"
            )
    rank = values.get("rank")
    if rank in ("coverage", "weighted", "serial") and not task:
        raise PlanningInputError(
            f"rank={rank} needs a task (the coverage of its wrenches); give task=<name> or "
            "task=wrench:<spec>, or rank=epsilon"
        )
