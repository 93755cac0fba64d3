"""`taskgrasp datasets build NAME ...`: several recipes in one process, overrides after options."""

from __future__ import annotations

import numpy as np

from taskgrasp import cli
from taskgrasp.data.store import DatasetStore
from taskgrasp.tasks import datasets as task_datasets


def run(root, *argv):
    return cli.main(["--root", str(root), "datasets", "build", *argv])


def test_several_recipes_in_one_command(tmp_path, capsys):
    assert run(tmp_path, "object_set", "thumb_placements") == 0
    store = DatasetStore(tmp_path)
    assert store.names() == ["object_set", "thumb_placements"]
    assert run(tmp_path, "object_set", "thumb_placements", "--exist-ok") == 0
    assert capsys.readouterr().out.count("up to date and verified") == 2


def test_overrides_may_follow_the_version_and_apply_to_one_recipe(tmp_path, capsys):
    assert run(tmp_path, "object_set", "--version", "9.0.0", "seed=3") == 0
    manifest = DatasetStore(tmp_path).manifest("object_set@9.0.0")
    assert manifest.provenance.seed == 3
    assert run(tmp_path, "object_set", "thumb_placements", "seed=3") == cli.EXIT_USAGE
    err = capsys.readouterr().err
    assert "one at a time" in err and "Traceback" not in err


def test_twc_and_tms_of_one_seed_share_one_simulation():
    params = {"tasks": ["mouse_sliding"], "demonstrators": 1, "trials": 1, "dt": 0.001}
    first = task_datasets.simulate_tasks(params, np.random.default_rng(5))
    again = task_datasets.simulate_tasks(dict(params), np.random.default_rng(5))
    assert again is first  # the tms build after the twc build re-uses the records
    other = task_datasets.simulate_tasks(params, np.random.default_rng(6))
    assert other is not first
    # a different seed is a different demonstration (its sampled noise differs)
    a, b = first[0][0].demo, other[0][0].demo
    assert not np.array_equal(a.wrench, b.wrench)
