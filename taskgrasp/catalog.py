"""The catalogue of built-in datasets: which builder makes each recipe of ``conf/dataset/``.

The data layer (:mod:`taskgrasp.data.recipes`) knows how to load, run and publish a recipe
given a registry of builders; this module is that registry for the builders the project ships
(objects, glove synthesis, simulated tasks), and the recipe functions bound to it. It sits above
the packages whose builders it lists and below the command line and the planner, which resolve
datasets through it.

    recipe = load_recipe("twc")                     # conf/dataset/twc.yaml
    build_dataset(DatasetStore(root), recipe, code_commit=paths.code_commit())
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import fields
from typing import Any

import numpy as np
import pyarrow as pa

from taskgrasp import paths
from taskgrasp.data import recipes
from taskgrasp.data.errors import RecipeError
from taskgrasp.data.manifest import Manifest
from taskgrasp.data.recipes import Builder, DatasetRecipe
from taskgrasp.data.store import DatasetStore
from taskgrasp.models.objects import object_set_table, thumb_placements_table
from taskgrasp.recognition.glove_synth import GloveSynthConfig, generate_glove_trajectories
from taskgrasp.tasks.datasets import tms_dataset, twc_dataset

__all__ = ["BUILDERS", "build_dataset", "check_recipe", "generate_table", "load_recipe"]


def _build_glove_synthetic(params: dict[str, Any], rng: np.random.Generator) -> pa.Table:
    return generate_glove_trajectories(GloveSynthConfig(**params), rng)


#: Built-in builders by the name a recipe's ``builder`` gives: ``(params, rng) -> table``.
BUILDERS: dict[str, Builder] = {
    "glove_synthetic": _build_glove_synthetic,
    "object_library": object_set_table,
    "thumb_labels": thumb_placements_table,
    "simulated_twc": twc_dataset,
    "simulated_tms": tms_dataset,
}


_TASK_PARAMS = frozenset({"tasks", "demonstrators", "trials", "dt"})

#: What each built-in builder produces (the recipe's ``source`` must say so) and the
#: ``params`` it accepts.
BUILDER_SOURCES: dict[str, str] = {
    "glove_synthetic": "synthetic",
    "object_library": "synthetic",
    "thumb_labels": "synthetic",
    "simulated_twc": "simulated",
    "simulated_tms": "simulated",
}
BUILDER_PARAMS: dict[str, frozenset[str]] = {
    "glove_synthetic": frozenset(f.name for f in fields(GloveSynthConfig)),
    "object_library": frozenset({"objects"}),
    "thumb_labels": frozenset({"objects"}),
    "simulated_twc": _TASK_PARAMS,
    "simulated_tms": _TASK_PARAMS,
}


def check_recipe(recipe: DatasetRecipe) -> DatasetRecipe:
    """Return ``recipe`` after checking its builder, its source and its params.

    Raises
    ------
    ValueError
        If :data:`BUILDERS` has no builder of that name (the known ones are listed), the
        recipe's ``source`` is not what the builder produces, or a param is unknown.
    """
    recipes.check_builder(recipe, BUILDERS)
    produces = BUILDER_SOURCES[recipe.builder]
    if recipe.source != produces:
        raise ValueError(
            f"recipe {recipe.name}: source is {recipe.source!r} but builder {recipe.builder} "
            f"produces {produces} data; set source: {produces}"
        )
    unknown = sorted(set(recipe.params) - BUILDER_PARAMS[recipe.builder])
    if unknown:
        raise ValueError(
            f"recipe {recipe.name}: unknown params {unknown} for builder {recipe.builder}; "
            f"known: {', '.join(sorted(BUILDER_PARAMS[recipe.builder]))}"
        )
    return recipe


def load_recipe(
    name: str, version: str | None = None, overrides: Sequence[str] = ()
) -> DatasetRecipe:
    """Compose ``conf/dataset/<name>.yaml`` with dotted ``key=value`` overrides.

    Raises
    ------
    taskgrasp.data.errors.RecipeError
        If there is no such recipe, it does not parse, or is not valid.
    """
    path = paths.conf_dir() / "dataset" / f"{name}.yaml"
    recipe = recipes.load_recipe(
        path, version=version, overrides=overrides, root=paths.project_root(), builders=BUILDERS
    )
    try:
        return check_recipe(recipe)
    except ValueError as err:
        raise RecipeError(f"{path}: {err}") from None


def generate_table(recipe: DatasetRecipe) -> pa.Table:
    """Run the recipe's built-in builder with a generator seeded by ``recipe.seed``."""
    return recipes.generate_table(recipe, BUILDERS)


def build_dataset(
    store: DatasetStore, recipe: DatasetRecipe, *, code_commit: str = "unknown"
) -> Manifest:
    """Run the recipe's built-in builder and publish ``recipe.name@recipe.version`` in
    ``store`` (see :func:`taskgrasp.data.recipes.build_dataset`)."""
    return recipes.build_dataset(store, recipe, BUILDERS, code_commit=code_commit)
