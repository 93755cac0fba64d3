"""The run fingerprint changes with its config, datasets, code, packages and named files only."""

from __future__ import annotations

import subprocess

import pytest

from experiments import _fingerprint as fp

CONFIG = {
    "experiment": {"name": "glove_summary"},
    "seed": 0,
    "summary": {"max_per_type": 4, "sensors": ["thumb_mp", "index_mp"]},
    "dataset": {"name": "glove_trajectories", "version": "1.0.0", "params": {"t": float("inf")}},
    "tracking": {"uri": None},
    "skip_unchanged": False,
}
DATASETS = {"glove_trajectories@1.0.0": "a" * 64, "twc@1.1.0": "absent"}
PACKAGES = {"python": "3.11.7", "numpy": "2.4.6", "scipy": "1.17.1"}
CODE = "c" * 64


def _fingerprint(config=CONFIG, datasets=DATASETS, code=CODE, packages=PACKAGES, files=""):
    return fp.fingerprint(config, datasets, code, packages, files)


def _with(config: dict, dotted: str, value) -> dict:
    """A deep copy of ``config`` with ``dotted`` set to ``value``."""
    import copy

    out = copy.deepcopy(config)
    node = out
    *parents, last = dotted.split(".")
    for part in parents:
        node = node[part]
    node[last] = value
    return out


def test_same_inputs_same_fingerprint_whatever_the_key_order():
    reordered = dict(reversed(list(CONFIG.items())))
    reordered["summary"] = {"sensors": ["thumb_mp", "index_mp"], "max_per_type": 4}
    first = _fingerprint()
    assert len(first) == 64 and int(first, 16) >= 0
    assert _fingerprint(reordered, dict(reversed(list(DATASETS.items())))) == first


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("summary.max_per_type", 3),
        ("summary.max_per_type", 4.0000001),
        ("summary.sensors", ["index_mp", "thumb_mp"]),  # a list's order matters
        ("seed", 1),
        ("dataset.version", "1.0.1"),
        ("dataset.params.t", 1e308),
    ],
)
def test_a_config_value_changes_it(key, value):
    assert _fingerprint(_with(CONFIG, key, value)) != _fingerprint()


@pytest.mark.parametrize(
    ("key", "value"), [("tracking.uri", "sqlite:////elsewhere/mlflow.db"), ("skip_unchanged", True)]
)
def test_where_to_log_and_whether_to_run_do_not(key, value):
    assert _fingerprint(_with(CONFIG, key, value)) == _fingerprint()


def test_a_dataset_digest_or_version_changes_it():
    base = _fingerprint()
    assert _fingerprint(datasets={**DATASETS, "glove_trajectories@1.0.0": "b" * 64}) != base
    assert _fingerprint(datasets={**DATASETS, "twc@1.1.0": "d" * 64}) != base  # now built
    assert _fingerprint(datasets={**DATASETS, "tms@1.1.0": "e" * 64}) != base  # one more read
    assert _fingerprint(datasets=dict(DATASETS)) == base


def test_code_packages_and_files_change_it():
    base = _fingerprint()
    assert _fingerprint(code="d" * 64) != base
    assert _fingerprint(packages={**PACKAGES, "numpy": "2.4.7"}) != base
    assert _fingerprint(packages={**PACKAGES, "pybullet": "3.2.7"}) != base
    assert _fingerprint(files="f" * 64) != base
    assert _fingerprint(files=fp.UNHASHABLE) is None  # never reused


def _git(root, *args):
    subprocess.run(
        ["git", "-c", "user.name=t", "-c", "user.email=t@t", *args],
        cwd=root, check=True, capture_output=True,
    )  # fmt: skip


@pytest.fixture
def checkout(tmp_path):
    """A git checkout with taskgrasp/, conf/ and an ignored and an unrelated file."""
    (tmp_path / "taskgrasp").mkdir()
    (tmp_path / "conf").mkdir()
    (tmp_path / "taskgrasp" / "a.py").write_text("x = 1\n")
    (tmp_path / "conf" / "c.yaml").write_text("k: 1\n")
    (tmp_path / "README.md").write_text("readme\n")
    (tmp_path / ".gitignore").write_text("*.pyc\nconf/local/\n")
    _git(tmp_path, "init", "-q")
    _git(tmp_path, "add", ".")
    _git(tmp_path, "commit", "-q", "-m", "first")
    return tmp_path


def test_code_part_counts_uncommitted_and_untracked_source_only(checkout):
    folders = ("taskgrasp", "experiments", "conf")
    base = fp.code_part(checkout, folders)
    assert fp.code_part(checkout, folders) == base
    # outside the code folders, ignored files and caches: no change
    (checkout / "README.md").write_text("changed\n")
    (checkout / "taskgrasp" / "a.pyc").write_bytes(b"\0cache")
    (checkout / "conf" / "local").mkdir()
    (checkout / "conf" / "local" / "mine.yaml").write_text("k: 2\n")
    assert fp.code_part(checkout, folders) == base
    # an uncommitted edit of a source file changes it; committing the edit keeps the new value
    (checkout / "taskgrasp" / "a.py").write_text("x = 2\n")
    edited = fp.code_part(checkout, folders)
    assert edited != base
    _git(checkout, "commit", "-q", "-am", "edit")
    assert fp.code_part(checkout, folders) == edited
    # a new, untracked (not ignored) config file changes it; removing it restores the value
    (checkout / "conf" / "new.yaml").write_text("k: 3\n")
    assert fp.code_part(checkout, folders) != edited
    (checkout / "conf" / "new.yaml").unlink()
    assert fp.code_part(checkout, folders) == edited
    # a renamed file changes it (the paths are hashed too)
    (checkout / "taskgrasp" / "a.py").rename(checkout / "taskgrasp" / "b.py")
    assert fp.code_part(checkout, folders) != edited


def test_code_part_without_git_hashes_the_folders(tmp_path):
    (tmp_path / "conf").mkdir()
    (tmp_path / "conf" / "c.yaml").write_text("k: 1\n")
    base = fp.code_part(tmp_path, ("conf",))
    (tmp_path / "conf" / "__pycache__").mkdir()
    (tmp_path / "conf" / "__pycache__" / "x.pyc").write_bytes(b"\0")
    assert fp.code_part(tmp_path, ("conf",)) == base
    (tmp_path / "conf" / "c.yaml").write_text("k: 2\n")
    assert fp.code_part(tmp_path, ("conf",)) != base


def test_files_named_by_the_config_are_hashed(tmp_path):
    root = tmp_path / "project"
    (root / "conf").mkdir(parents=True)
    meshes = tmp_path / "shared" / "meshes"
    meshes.mkdir(parents=True)
    (meshes / "mug.obj").write_text("v 0 0 0\n")
    config = {"objects_dir": "../shared/meshes", "objects": ["mug"], "name": "mug"}
    assert fp.named_paths(config, root) == [meshes.resolve()]
    base = fp.files_part(config, root)
    assert fp.files_part({"objects": ["mug"]}, root) != base  # nothing named
    (meshes / "mug.obj").write_text("v 0 0 1\n")
    changed = fp.files_part(config, root)
    assert changed != base
    (meshes / "bowl.obj").write_text("v 0 0 0\n")
    assert fp.files_part(config, root) != changed
    # a path inside the code folders is code (hashed there), a URI is no file
    named = {"a": "./conf", "b": "sqlite:///x/y", "tracking": "../shared"}
    assert fp.named_paths(named, root) == []


def test_a_too_large_folder_is_unhashable(tmp_path, monkeypatch):
    (tmp_path / "big").mkdir()
    for i in range(4):
        (tmp_path / "big" / f"{i}.txt").write_text(str(i))
    monkeypatch.setattr(fp, "MAX_FOLDER_FILES", 3)
    assert fp.files_part({"d": "./big"}, tmp_path) == fp.UNHASHABLE
    monkeypatch.setattr(fp, "MAX_FOLDER_FILES", 4)
    assert fp.files_part({"d": "./big"}, tmp_path) != fp.UNHASHABLE


def test_package_versions_list_the_key_dependencies():
    versions = fp.package_versions()
    for name in ("python", "numpy", "scipy", "pybullet", "pin", "trimesh", "scikit-learn"):
        assert versions[name] not in ("", None)
    import numpy

    assert versions["numpy"] == numpy.__version__
    assert fp.package_versions(("no-such-distribution-xyz",))["no-such-distribution-xyz"] == (
        "absent"
    )


def test_recipe_refs_are_the_default_dataset_versions():
    refs = fp.recipe_refs()
    assert "twc@1.1.0" in refs and "glove_trajectories@1.0.0" in refs
    assert len(refs) == 5
