"""Small real plans of the two planners a survey compares, shared by the survey tests."""

from __future__ import annotations

from taskgrasp.planning import plan


def plan_both(store, obj: str = "mug", *, top_n: int = 1, budget: int = 40) -> list:
    """The thumb-constrained grid (one label, power type) and the GraspIt!-style annealer
    (``budget`` evaluations) on ``obj`` with the Barrett hand: two PlanResults."""
    return [
        plan(obj, "barrett", grasp_type="power", planner="thumb_grid", max_labels=1, top_n=top_n,
             store=store),
        plan(obj, "barrett", grasp_type=None, planner="graspit_sa", budget=budget, top_n=top_n,
             store=store),
    ]  # fmt: skip
