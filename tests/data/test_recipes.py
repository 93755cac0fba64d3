"""Recipes: the same recipe built twice gives the same content digest."""

from __future__ import annotations

import numpy as np
import pyarrow as pa
import pytest
from omegaconf import OmegaConf

from taskgrasp.catalog import build_dataset, check_recipe
from taskgrasp.data.errors import RecipeError
from taskgrasp.data.recipes import DatasetRecipe, generate_table, load_recipe
from taskgrasp.data.store import DatasetStore


def recipe(**changes) -> DatasetRecipe:
    fields = dict(
        name="glove_trajectories",
        version="1.0.0",
        kind="glove_trajectories",
        builder="glove_synthetic",
        source="synthetic",
        seed=11,
        params={"n_subjects": 2, "n_trials": 1},
        licence="MIT",
    )
    return check_recipe(DatasetRecipe(**{**fields, **changes}))


def test_rebuild_gives_same_digest_and_other_seed_does_not(tmp_path):
    first = build_dataset(DatasetStore(tmp_path / "a"), recipe(), code_commit="abc")
    second = build_dataset(DatasetStore(tmp_path / "b"), recipe(), code_commit="def+dirty")
    assert first.digest == second.digest
    assert [f.sha256 for f in first.data_files] == [f.sha256 for f in second.data_files]
    assert second.provenance.code_commit == "def+dirty" and second.provenance.seed == 11
    assert second.provenance.config == {"n_subjects": 2, "n_trials": 1}
    other = build_dataset(DatasetStore(tmp_path / "c"), recipe(seed=12))
    assert other.digest != first.digest


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"builder": "nope"}, "builder 'nope' is unknown"),
        ({"source": "real"}, "not one of synthetic"),
        ({"version": "1"}, "MAJOR.MINOR.PATCH"),
        ({"name": "Glove"}, "not valid"),
        ({"source": "recorded"}, "builder glove_synthetic produces synthetic data"),
        ({"params": {"n_trials": 1, "bogus": 1}}, r"unknown params \['bogus'\]"),
    ],
)
def test_bad_recipes_are_refused(changes, message):
    with pytest.raises(ValueError, match=message):
        recipe(**changes)


def test_from_dict_names_unknown_keys():
    with pytest.raises(ValueError, match=r"unknown keys \['colour'\]"):
        DatasetRecipe.from_dict({"colour": "red"})


def _toy(params, rng):
    """A builder of n seeded uniform draws (the data layer runs any registry's builders)."""
    return pa.table({"x": rng.uniform(size=params["n"])})


def _write_recipe(folder, **changes):
    (folder / "conf" / "dataset").mkdir(parents=True)
    (folder / "cards").mkdir()
    (folder / "cards" / "toy.md").write_text("# toy\n")
    fields = {"name": "toy", "version": "1.0.0", "kind": "glove_trajectories",
              "builder": "toy", "source": "synthetic", "seed": 3, "params": {"n": 2},
              "card": "cards/toy.md", **changes}  # fmt: skip
    path = folder / "conf" / "dataset" / "toy.yaml"
    path.write_text(OmegaConf.to_yaml(fields))
    return path


def test_load_recipe_composes_overrides_and_runs_the_given_builders(tmp_path):
    path = _write_recipe(tmp_path)
    recipe = load_recipe(
        path, version="2.0.0", overrides=["params.n=4"], root=tmp_path, builders={"toy": _toy}
    )
    assert (recipe.version, recipe.params, recipe.seed) == ("2.0.0", {"n": 4}, 3)
    assert recipe.card == str(tmp_path / "cards" / "toy.md")
    table = generate_table(recipe, {"toy": _toy})
    expected = np.random.default_rng(3).uniform(size=4)
    assert table["x"].to_pylist() == expected.tolist()


@pytest.mark.parametrize(
    "changes, where, message",
    [
        ({}, "other.yaml", r"no recipe .*other.yaml; recipes in conf/dataset/: toy"),
        ({"builder": "nope"}, "toy.yaml", r"toy.yaml: .*'nope' is unknown; known builders: toy$"),
        ({"card": "cards/none.md"}, "toy.yaml", r"the dataset card .*none.md does not exist"),
        ({"colour": "red"}, "toy.yaml", r"unknown keys \['colour'\]"),
    ],
)  # fmt: skip
def test_load_recipe_errors_name_the_file_and_the_fix(tmp_path, changes, where, message):
    path = _write_recipe(tmp_path, **changes).parent / where
    with pytest.raises(RecipeError, match=message):
        load_recipe(path, root=tmp_path, builders={"toy": _toy})
