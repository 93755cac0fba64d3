"""Dataset recipes: a named builder, its parameters and a seed -> a published version.

A recipe is plain data (its YAML lives in ``conf/dataset/``); :data:`BUILDERS` maps the
recipe's ``builder`` to the function that makes the rows. Building the same recipe twice gives
the same rows and therefore the same content digest.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from .manifest import SOURCES, Manifest, Provenance
from .refs import Version, check_name
from .store import DatasetStore


def _build_glove_synthetic(params: dict[str, Any], rng: np.random.Generator) -> pa.Table:
    from taskgrasp.recognition.glove_synth import GloveSynthConfig, generate_glove_trajectories

    return generate_glove_trajectories(GloveSynthConfig(**params), rng)


def _build_object_set(params: dict[str, Any], rng: np.random.Generator) -> pa.Table:
    from taskgrasp.models.objects import object_set_table

    return object_set_table(params, rng)


def _build_thumb_placements(params: dict[str, Any], rng: np.random.Generator) -> pa.Table:
    from taskgrasp.models.objects import thumb_placements_table

    return thumb_placements_table(params, rng)


def _build_twc(params: dict[str, Any], rng: np.random.Generator) -> pa.Table:
    from taskgrasp.tasks.datasets import twc_dataset

    return twc_dataset(params, rng)


def _build_tms(params: dict[str, Any], rng: np.random.Generator) -> pa.Table:
    from taskgrasp.tasks.datasets import tms_dataset

    return tms_dataset(params, rng)


#: Builders by name: ``(params, rng) -> table``.
BUILDERS: dict[str, Callable[[dict[str, Any], np.random.Generator], pa.Table]] = {
    "glove_synthetic": _build_glove_synthetic,
    "object_library": _build_object_set,
    "thumb_labels": _build_thumb_placements,
    "simulated_twc": _build_twc,
    "simulated_tms": _build_tms,
}


@dataclass(frozen=True)
class DatasetRecipe:
    """How to build one dataset version.

    Parameters
    ----------
    name : str
        Dataset name, e.g. ``glove_trajectories``.
    version : str
        ``MAJOR.MINOR.PATCH`` of the version the recipe builds.
    kind : str
        Schema key in :data:`taskgrasp.data.schemas.SCHEMAS`.
    builder : str
        Key in :data:`BUILDERS`.
    source : str
        One of ``synthetic``, ``simulated``, ``recorded``, ``imported``.
    seed : int
        Seed of the ``numpy.random.Generator`` handed to the builder.
    params : dict
        Keyword arguments of the builder.
    licence : str, optional
        Licence of the data.
    card : str, optional
        Path of the dataset card (Markdown) copied into the version as ``meta/README.md``.
    """

    name: str
    version: str
    kind: str
    builder: str
    source: str
    seed: int
    params: dict[str, Any] = field(default_factory=dict)
    licence: str | None = None
    card: str | None = None

    def __post_init__(self):
        check_name(self.name)
        Version.parse(self.version)
        if self.builder not in BUILDERS:
            raise ValueError(
                f"recipe {self.name}: builder {self.builder!r} is unknown; known builders: "
                f"{', '.join(BUILDERS)}"
            )
        if self.source not in SOURCES:
            raise ValueError(
                f"recipe {self.name}: source {self.source!r} is not one of {', '.join(SOURCES)}"
            )

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> DatasetRecipe:
        """Build from a plain dict (a resolved config), naming unknown or missing keys."""
        known = set(cls.__dataclass_fields__)
        unknown = sorted(set(data) - known)
        if unknown:
            raise ValueError(
                f"dataset recipe has unknown keys {unknown}; allowed keys: {sorted(known)}"
            )
        try:
            return cls(**data)
        except TypeError as err:
            raise ValueError(f"dataset recipe is incomplete: {err}") from None


def generate_table(recipe: DatasetRecipe) -> pa.Table:
    """Run the recipe's builder with a generator seeded by ``recipe.seed``; write nothing."""
    return BUILDERS[recipe.builder](dict(recipe.params), np.random.default_rng(recipe.seed))


def recipe_provenance(recipe: DatasetRecipe, code_commit: str = "unknown") -> Provenance:
    """The provenance of a version built from ``recipe``."""
    return Provenance(
        generator=recipe.builder,
        source=recipe.source,
        config=dict(recipe.params),
        seed=recipe.seed,
        code_commit=code_commit,
        licence=recipe.licence,
    )


def build_dataset(
    store: DatasetStore, recipe: DatasetRecipe, *, code_commit: str = "unknown"
) -> Manifest:
    """Run the recipe's builder and publish the result as ``recipe.name@recipe.version``.

    Raises
    ------
    DatasetExistsError
        If the version exists already (nothing is written).
    """
    table = generate_table(recipe)
    card = Path(recipe.card).read_text(encoding="utf-8") if recipe.card else None
    return store.write(
        recipe.name,
        recipe.version,
        table,
        kind=recipe.kind,
        provenance=recipe_provenance(recipe, code_commit),
        card=card,
    )
