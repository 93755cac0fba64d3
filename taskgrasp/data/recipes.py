"""Dataset recipes: a named builder, its parameters and a seed -> a published version.

A recipe is plain data (its YAML lives in ``conf/dataset/``). The functions here take the
registry of builders (``{name: (params, rng) -> table}``) as an argument: the data layer knows
how to run a builder, not which ones exist. The built-in builders (objects, glove synthesis,
simulated tasks) live above the packages that define them, in :mod:`taskgrasp.catalog`.
Building the same recipe twice gives the same rows and therefore the same content digest.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from .errors import RecipeError
from .manifest import SOURCES, Manifest, Provenance
from .refs import Version, check_name
from .store import DatasetStore

#: A builder makes a dataset's rows: ``(params, rng) -> table``.
Builder = Callable[[dict[str, Any], np.random.Generator], pa.Table]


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
        Name of the builder in a registry of builders (the built-in ones:
        :data:`taskgrasp.catalog.BUILDERS`); checked by :func:`check_builder`.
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
        if not isinstance(self.builder, str) or not self.builder:
            raise ValueError(f"recipe {self.name}: builder must be a name; got {self.builder!r}")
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


def check_builder(recipe: DatasetRecipe, builders: Mapping[str, Builder]) -> Builder:
    """The builder of ``recipe`` in ``builders``.

    Raises
    ------
    ValueError
        If ``builders`` has no builder of that name (the message lists the known ones).
    """
    if recipe.builder not in builders:
        raise ValueError(
            f"recipe {recipe.name}: builder {recipe.builder!r} is unknown; known builders: "
            f"{', '.join(builders)}"
        )
    return builders[recipe.builder]


def generate_table(recipe: DatasetRecipe, builders: Mapping[str, Builder]) -> pa.Table:
    """Run the recipe's builder with a generator seeded by ``recipe.seed``; write nothing."""
    build = check_builder(recipe, builders)
    return build(dict(recipe.params), np.random.default_rng(recipe.seed))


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
    store: DatasetStore,
    recipe: DatasetRecipe,
    builders: Mapping[str, Builder],
    *,
    code_commit: str = "unknown",
) -> Manifest:
    """Run the recipe's builder (from ``builders``) and publish the result as
    ``recipe.name@recipe.version``.

    Raises
    ------
    DatasetExistsError
        If the version exists already (nothing is written).
    DatasetStoreError
        If the store cannot be written (checked before the rows are generated).
    """
    store.check_writable(recipe.name)
    table = generate_table(recipe, builders)
    card = Path(recipe.card).read_text(encoding="utf-8") if recipe.card else None
    return store.write(
        recipe.name,
        recipe.version,
        table,
        kind=recipe.kind,
        provenance=recipe_provenance(recipe, code_commit),
        card=card,
    )


#: Recipe keys an override may not change: they say what the builder produces and how it is
#: labelled (a synthetic builder's rows must never be published as ``source recorded``).
FIXED_KEYS = ("source", "builder", "kind")


def _refuse_fixed_overrides(path: Path, overrides: Sequence[str]) -> None:
    for item in overrides:
        key = item.split("=", 1)[0].strip().lstrip("+~")
        if key in FIXED_KEYS:
            raise RecipeError(
                f"{path}: {key!r} cannot be overridden ({item!r}): it is fixed by the recipe's "
                "builder; override params.* or seed, or write a new recipe"
            )


def load_recipe(
    path: Path,
    *,
    version: str | None = None,
    overrides: Sequence[str] = (),
    root: Path,
    builders: Mapping[str, Builder],
) -> DatasetRecipe:
    """Compose the recipe YAML at ``path`` with dotted ``key=value`` overrides.

    Parameters
    ----------
    path : Path
        The recipe file, e.g. ``conf/dataset/twc.yaml``.
    version : str, optional
        Build this version instead of the recipe's.
    overrides : sequence of str
        ``key=value`` items (OmegaConf dot-list), e.g. ``params.n_trials=3``.
    root : Path
        Folder a relative ``card`` path is resolved against (the project root).
    builders : mapping
        The registry the recipe's ``builder`` must name.

    Raises
    ------
    RecipeError
        If the file is missing, does not parse, names a missing card, or is not a valid recipe
        (each message names the file and the fix).
    """
    if not path.is_file():
        known = ", ".join(sorted(p.stem for p in path.parent.glob("*.yaml"))) or "none"
        folder = path.parent.relative_to(root) if path.parent.is_relative_to(root) else path.parent
        raise RecipeError(f"no recipe {path}; recipes in {folder}/: {known}")
    _refuse_fixed_overrides(path, overrides)
    try:
        config = OmegaConf.merge(OmegaConf.load(path), OmegaConf.from_dotlist(list(overrides)))
        data = OmegaConf.to_container(config, resolve=True)
    except OmegaConfBaseException as err:
        raise RecipeError(f"{path}: {err}".replace("\n", " ")) from None
    if version is not None:
        data["version"] = version
    if data.get("card"):
        card = Path(data["card"])
        data["card"] = str(card if card.is_absolute() else root / card)
        if not Path(data["card"]).is_file():
            raise RecipeError(f"{path}: the dataset card {data['card']} does not exist")
    try:
        recipe = DatasetRecipe.from_dict(data)
        check_builder(recipe, builders)
    except ValueError as err:
        raise RecipeError(f"{path}: {err}") from None
    return recipe
