"""Recipes: the same recipe built twice gives the same content digest."""

from __future__ import annotations

import pytest

from taskgrasp.data.recipes import DatasetRecipe, build_dataset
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
    return DatasetRecipe(**{**fields, **changes})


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
    ],
)
def test_bad_recipes_are_refused(changes, message):
    with pytest.raises(ValueError, match=message):
        recipe(**changes)


def test_from_dict_names_unknown_keys():
    with pytest.raises(ValueError, match=r"unknown keys \['colour'\]"):
        DatasetRecipe.from_dict({"colour": "red"})
