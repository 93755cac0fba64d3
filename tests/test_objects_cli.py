"""``taskgrasp objects import|list|show``: store, find by name, one-line errors."""

from __future__ import annotations

from pathlib import Path

import pytest
import trimesh

from taskgrasp import cli
from taskgrasp.data.store import DatasetStore


@pytest.fixture
def box_file(tmp_path) -> Path:
    path = tmp_path / "Small-Box.stl"
    trimesh.creation.box((0.08, 0.05, 0.03)).export(path)
    return path


def run(root, *argv):
    return cli.main(["--root", str(root), *argv])


def test_import_list_show(tmp_path, box_file, capsys):
    root = tmp_path / "store"
    assert run(root, "objects", "import", str(box_file), "--mass", "0.2", "--licence", "CC0") == 0
    out = capsys.readouterr().out
    assert "small_box: stored as object_small_box@1.0.0" in out and "mass 0.2 kg" in out
    assert "taskgrasp plan object=small_box" in out
    # again: the same version; the per-command --root works too
    argv = ["objects", "import", str(box_file), "--mass", "0.2", "--licence", "CC0"]
    assert cli.main([*argv[:2], "--root", str(root), *argv[2:]]) == 0
    assert "already stored as object_small_box@1.0.0" in capsys.readouterr().out
    assert DatasetStore(root).versions("object_small_box")[-1].patch == 0
    assert run(root, "objects", "list") == 0
    out = capsys.readouterr().out
    assert "small_box" in out and "object_small_box@1.0.0" in out and "hammer" in out
    assert run(root, "objects", "show", "small_box") == 0
    out = capsys.readouterr().out
    assert "mass: 0.2 kg" in out and "digest: sha256:" in out and "T_file_object" in out
    assert "80.0 50.0 30.0 mm" in out  # dimensions along the principal axes


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["objects", "import", "{dir}"], "is a directory, not a mesh file"),
        (["objects", "import", "{dir}/none.obj"], "no such file"),
        (["objects", "import", "{box}", "--name", "hammer"], "pass --name my_hammer"),
        (["objects", "import", "{box}", "--mass", "-1"], "expected a finite number > 0 in kg"),
        (["objects", "import", "{box}", "--density", "0"], "expected a finite number > 0"),
        (["objects", "show", "nothing"], "taskgrasp objects import PATH"),
    ],
)
def test_user_mistakes_give_one_line(tmp_path, box_file, capsys, argv, expected):
    argv = [a.format(dir=tmp_path, box=box_file) for a in argv]
    assert run(tmp_path / "store", *argv) == cli.EXIT_USAGE
    err = capsys.readouterr().err.strip()
    assert expected in err and len(err.splitlines()) == 1 and err.startswith("taskgrasp: error:")


def test_hull_warning_is_one_line(tmp_path, capsys):
    block = trimesh.creation.box((0.12, 0.08, 0.03))
    slot = trimesh.creation.box(
        (0.08, 0.06, 0.04), transform=trimesh.transformations.translation_matrix((0, 0.02, 0))
    )
    path = tmp_path / "u.obj"
    trimesh.boolean.difference([block, slot], engine="manifold").export(path)
    assert run(tmp_path / "store", "objects", "import", str(path), "--decompose", "hull") == 0
    err = capsys.readouterr().err.strip()
    assert err.startswith("taskgrasp: warning:") and "71 % more volume" in err
    assert len(err.splitlines()) == 1
