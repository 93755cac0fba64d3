"""Every config in conf/ composes, and every experiment's primary config composes."""

from __future__ import annotations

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
        want = OmegaConf.to_container(OmegaConf.load(path))
        for name in users:
            with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
                cfg = compose(f"experiment/{name}", overrides=[f"{group}={path.stem}"])
            assert {k: OmegaConf.to_container(cfg)[k] for k in want} == want, name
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
