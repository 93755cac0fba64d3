"""The tests' warm starter (tests/_warm.py) gives what a cold ``python -m`` gives."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest


@pytest.mark.parametrize(
    ("args", "code"),
    [
        (["json.tool", "--sort-keys", "{data}"], 0),  # output on stdout
        (["json.tool", "{missing}"], 2),  # an error: exit code and message on stderr
        (["json.tool", "{bad}"], 1),  # an uncaught error in the module
        (["site"], 0),  # sys.path (the working folder first) and the user site from the env
    ],
)
def test_a_warm_child_exits_and_prints_as_a_cold_process(warm_starter, tmp_path, args, code):
    (tmp_path / "data.json").write_text('{"b": [1, 2], "a": "x"}')
    (tmp_path / "bad.json").write_text("{nope")
    names = {"data": tmp_path / "data.json", "missing": tmp_path / "none.json",
             "bad": tmp_path / "bad.json"}  # fmt: skip
    module, *rest = [a.format(**names) for a in args]
    env = dict(os.environ, PYTHONUSERBASE=str(tmp_path / "user"))
    cold = subprocess.run([sys.executable, "-m", module, *rest], cwd=warm_starter.cwd, env=env,
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    warm = warm_starter.run(module, rest, env, 120)
    assert (warm.returncode, warm.stdout, warm.stderr) == (
        cold.returncode, cold.stdout, cold.stderr)  # fmt: skip
    assert warm.returncode == code
    if module == "site":
        assert f"USER_BASE: '{tmp_path / 'user'}'" in warm.stdout
