"""Where the project keeps its configs, datasets and tracking store."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path


def project_root() -> Path:
    """The taskgrasp checkout: ``$TASKGRASP_ROOT``, else the folder above the package.

    The checkout holds ``conf/``, ``datasets/`` (cards and built data), ``experiments/`` and the
    local MLflow store ``mlruns/``.
    """
    env = os.environ.get("TASKGRASP_ROOT")
    return Path(env).resolve() if env else Path(__file__).resolve().parent.parent


def conf_dir() -> Path:
    """The Hydra config folder ``<root>/conf``."""
    return project_root() / "conf"


def datasets_root() -> str:
    """The dataset store: ``$TASKGRASP_DATASETS`` (a path or pyarrow URI) or ``<root>/datasets``."""
    return os.environ.get("TASKGRASP_DATASETS") or str(project_root() / "datasets")


def code_commit() -> str:
    """The git commit of the checkout, ``+dirty`` when tracked files have uncommitted changes.

    Returns ``"unknown"`` outside a git checkout (e.g. an installed wheel).
    """
    root = project_root()
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=root,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return commit + ("+dirty" if dirty else "")
