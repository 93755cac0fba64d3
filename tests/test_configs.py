"""Every config in conf/ composes, and every experiment's primary config composes."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from taskgrasp import paths
from taskgrasp.catalog import check_recipe
from taskgrasp.data.recipes import DatasetRecipe

CONF = paths.conf_dir()
GROUP_FILES = sorted(
    p
    for p in CONF.rglob("*.yaml")
    if p.parent != CONF and p.relative_to(CONF).parts[0] not in ("experiment", "local")
)
EXPERIMENTS = sorted(p.stem for p in (CONF / "experiment").glob("*.yaml"))


def _leaves(node, prefix=""):
    """``(dotted key, value)`` of every leaf of a nested dict (lists are leaves)."""
    if isinstance(node, dict) and node:
        for key, value in node.items():
            yield from _leaves(value, f"{prefix}{key}.")
    else:
        yield prefix.rstrip("."), node


def test_every_experiment_has_a_config_and_an_entry_point():
    scripts = sorted(p.stem for p in (paths.project_root() / "experiments").glob("[!_]*.py"))
    assert scripts == EXPERIMENTS


@pytest.mark.parametrize("name", EXPERIMENTS)
def test_experiment_config_composes(name):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose(f"experiment/{name}", return_hydra_config=True)
    assert cfg.experiment.name == name
    assert cfg.hydra.launcher.n_jobs == 2
    raw = OmegaConf.to_container(cfg.hydra, resolve=False)
    assert "%f" in raw["run"]["dir"] and "%f" in raw["sweep"]["dir"]
    OmegaConf.to_container(cfg, resolve=False)  # the whole config is well-formed


@pytest.mark.parametrize("path", GROUP_FILES, ids=lambda p: str(p.relative_to(CONF)))
def test_every_group_option_composes(path):
    group = path.parent.relative_to(CONF).as_posix()
    if path.read_text().startswith("# @package _global_"):
        # a global option (e.g. power=full) is selected in the experiments that list its group
        users = sorted(p.stem for p in (CONF / "experiment").glob("*.yaml")
                       if f"/{group}:" in p.read_text())  # fmt: skip
        assert users, f"no experiment lists the group {group!r} in its defaults"
        want = dict(_leaves(OmegaConf.to_container(OmegaConf.load(path))))
        for name in users:
            with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
                cfg = compose(f"experiment/{name}", overrides=[f"{group}={path.stem}"])
            got = dict(_leaves(OmegaConf.to_container(cfg)))
            assert {k: got.get(k, "MISSING") for k in want} == want, name
        return
    if group.startswith("hydra/"):  # Hydra's own groups: select the option in an experiment
        primary, override = "experiment/glove_summary", f"{group}={path.stem}"
    else:  # a group of ours: compose the option on its own
        primary, override = None, f"+{group}={path.stem}"
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose(primary, overrides=[override], return_hydra_config=True)
    node = OmegaConf.select(cfg, group.replace("/", "."))
    assert node is not None and len(node) > 0


@pytest.mark.parametrize("path", sorted((CONF / "dataset").glob("*.yaml")), ids=lambda p: p.stem)
def test_dataset_recipes_are_valid(path: Path):
    data = OmegaConf.to_container(OmegaConf.load(path), resolve=True)
    recipe = check_recipe(DatasetRecipe.from_dict(data))
    assert recipe.name == path.stem
    assert (paths.project_root() / recipe.card).is_file()


# -- the quick profile -----------------------------------------------------------------------

MAKEFILE = paths.project_root() / "Makefile"


def main_job() -> list[str]:
    """The experiments ``make reproduce`` (and ``make reproduce-quick``) run: ``MAIN_JOB``."""
    text = MAKEFILE.read_text().replace("\\\n", " ")
    return re.search(r"^MAIN_JOB := (.*)$", text, re.M).group(1).split()


RECIPES = {"reproduce": "experiments.$$name", "reproduce-quick": "experiments.$$name profile=quick"}


def test_the_main_job_lists_experiments_and_both_targets_run_it():
    job = main_job()
    assert len(job) == len(set(job)) >= 20 and set(job) <= set(EXPERIMENTS)
    text = MAKEFILE.read_text()
    recipes = {t: text.split(f"\n{t}: ", 1)[1].split("\n\n", 1)[0] for t in RECIPES}
    for target, runs in RECIPES.items():
        assert "for name in $(MAIN_JOB)" in recipes[target] and runs in recipes[target], target
    assert "reports.build --profile quick" in recipes["reproduce-quick"]


def _smaller(key: str, quick, full) -> bool | None:
    """True: ``quick`` asks for less than ``full``; False: as much; None: more (or unrelated)."""
    if full is None:  # null = everything (every label, every task): any bound is less
        return quick is not None or None
    if key.rsplit(".", 1)[-1] == "quick":  # benchmark.quick: the experiment's own smoke switch
        return (quick is True and full is False) or None
    if isinstance(full, bool) or isinstance(quick, bool):
        return None
    if isinstance(full, int | float) and isinstance(quick, int | float):
        if re.search("step|stride", key.rsplit(".", 1)[-1]):  # coarser grid/stride: less work
            return True if quick > full else (False if quick == full else None)
        return True if quick < full else (False if quick == full else None)
    if isinstance(full, list) and isinstance(quick, list):
        if len(quick) < len(full):
            return True
        return False if quick == full else None
    return False if quick == full else None


@pytest.mark.parametrize("name", main_job())
def test_quick_profile_composes_with_smaller_values(name):
    path = CONF / "profile" / name / "quick.yaml"
    assert path.is_file(), f"{name} has no quick profile"
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        full = OmegaConf.to_container(compose(f"experiment/{name}"), resolve=True)
        quick = OmegaConf.to_container(
            compose(f"experiment/{name}", overrides=["profile=quick"]), resolve=True
        )
    assert full["profile"] == {"name": "full"} and quick["profile"] == {"name": "quick"}
    full_leaves, quick_leaves = dict(_leaves(full)), dict(_leaves(quick))
    assert set(quick_leaves) - {"profile.name"} <= set(full_leaves)  # no misspelt key
    asked = dict(_leaves(OmegaConf.to_container(OmegaConf.load(path))))
    verdicts = {}
    for key in asked:
        assert key in full_leaves, f"{name}: quick sets {key}, which the experiment lacks"
        verdicts[key] = _smaller(key, quick_leaves[key], full_leaves[key])
        if isinstance(asked[key], str) and any(
            isinstance(v, list) and asked[key] in v for v in asked.values()
        ):  # a choice among the quick lists (e.g. the figure's protocol): neither more nor less
            verdicts[key] = False
    assert None not in verdicts.values(), f"{name}: not smaller: {verdicts}"
    assert any(verdicts.values()), f"{name}: nothing smaller than the defaults"
    # the rest of the config is the experiment's own
    assert {k: v for k, v in quick_leaves.items() if k not in asked and k != "profile.name"} == {
        k: v for k, v in full_leaves.items() if k not in asked and k != "profile.name"
    }
