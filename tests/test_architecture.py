"""The architecture rules of ARCHITECTURE.md that the import-linter contract does not state.

The layer contract itself (``[tool.importlinter]`` in pyproject.toml) runs in ``make test`` as
``lint-imports``. These tests add: no import cycle between taskgrasp modules; no function-local
import of a taskgrasp module except the documented ones below; heavy optional dependencies are
imported where used, so importing the library does not load them.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import grimp
import networkx as nx

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "taskgrasp"

#: Function-local imports of taskgrasp modules that are allowed: ``(file, module) -> reason``.
#: Only an optional heavy dependency may justify one (a taskgrasp module that imports pybullet,
#: pinocchio or mujoco at module level, imported where used so ``import taskgrasp`` stays
#: fast); never a cycle. Today no taskgrasp module imports a heavy dependency at module level
#: (they import it inside the functions that use it), so there is none.
ALLOWED: dict[tuple[str, str], str] = {}


#: Never loaded by importing the library (imported inside the functions that use them).
HEAVY = ("pybullet", "pinocchio", "mujoco")


def _module_of(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _target(node: ast.Import | ast.ImportFrom, importer: str, is_package: bool) -> list[str]:
    """The taskgrasp modules an import statement names (relative ones resolved)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names if a.name.split(".")[0] == "taskgrasp"]
    if node.level == 0:
        return [node.module] if (node.module or "").split(".")[0] == "taskgrasp" else []
    base = importer.split(".")
    base = base[: len(base) - node.level + (1 if is_package else 0)]
    return [".".join(base + ([node.module] if node.module else []))]


def function_local_imports(package: Path = PACKAGE) -> list[tuple[str, int, str, str]]:
    """Every import of a taskgrasp module inside a function body of the package ``package``.

    Returns
    -------
    list of (file, line, function, module)
        ``file`` relative to the package's parent folder; ``module`` the imported module,
        relative imports resolved.
    """
    root = package.parent
    found = set()
    for path in sorted(package.rglob("*.py")):
        importer = _module_of(path, root)
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for fn in ast.walk(tree):
            if not isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef):
                continue
            for node in ast.walk(fn):
                if isinstance(node, ast.Import | ast.ImportFrom):
                    for module in _target(node, importer, path.name == "__init__.py"):
                        rel = path.relative_to(root).as_posix()
                        found.add((rel, node.lineno, fn.name, module))
    return sorted(found)


def test_the_scan_sees_function_local_imports(tmp_path):
    """The scanner finds absolute and relative imports in functions and methods, not at the
    top of a file."""
    pkg = tmp_path / "taskgrasp" / "sub"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text("from .a import f\n")
    (pkg / "a.py").write_text(
        "import numpy\nfrom taskgrasp import paths\n\n"
        "def f():\n    from taskgrasp.wrench import k0\n    import numpy.linalg\n\n"
        "class C:\n    def m(self):\n        from ..data import errors\n        from . import b\n"
    )
    assert function_local_imports(tmp_path / "taskgrasp") == [
        ("taskgrasp/sub/a.py", 5, "f", "taskgrasp.wrench"),
        ("taskgrasp/sub/a.py", 10, "m", "taskgrasp.data"),
        ("taskgrasp/sub/a.py", 11, "m", "taskgrasp.sub"),
    ]


def test_no_function_local_import_of_a_taskgrasp_module():
    """A taskgrasp module imported inside a function hides a dependency from the top of the
    file (and from a reader); it must be at module level unless documented in ALLOWED."""
    documented = set(ALLOWED)
    offending = [
        f"{file}:{line} in {fn}(): imports {module}"
        for file, line, fn, module in function_local_imports()
        if (file, module) not in documented
    ]
    assert not offending, (
        "function-local imports of taskgrasp modules; move them to the top of the file (an "
        "optional heavy dependency may instead be listed in ALLOWED with its reason):\n"
        + "\n".join(offending)
    )


def test_every_documented_exception_still_exists():
    """An ALLOWED entry that matches no import is stale: delete it."""
    present = {(file, module) for file, _, _, module in function_local_imports()}
    stale = sorted(set(ALLOWED) - present)
    assert not stale, f"entries that match no function-local import; delete them: {stale}"


def _module_graph() -> nx.DiGraph:
    graph = grimp.build_graph("taskgrasp", cache_dir=None)
    g = nx.DiGraph()
    g.add_nodes_from(graph.modules)
    for module in graph.modules:
        g.add_edges_from((module, m) for m in graph.find_modules_directly_imported_by(module))
    return g


def test_no_import_cycle_between_taskgrasp_modules():
    """No set of taskgrasp modules imports itself round (module-level and function-local
    imports both count)."""
    g = _module_graph()
    assert g.has_edge("taskgrasp.planning.inputs", "taskgrasp.catalog")  # built from the sources
    cycles = [sorted(c) for c in nx.strongly_connected_components(g) if len(c) > 1]
    assert not cycles, f"import cycles: {cycles}"


def test_importing_the_library_loads_no_heavy_optional_dependency():
    """pybullet, pinocchio and mujoco load only when a function that needs them runs; so
    does nothing on ``import taskgrasp`` beyond the package itself (no numba, no sklearn)."""
    code = (
        "import sys, taskgrasp\n"
        "bare = [m for m in ('numba', 'sklearn', 'numpy', 'pybullet') if m in sys.modules]\n"
        "import taskgrasp.cli, taskgrasp.execution, taskgrasp.planning, taskgrasp.sim\n"
        "import taskgrasp.kinematics, taskgrasp.models.hands, taskgrasp.models.arms\n"
        f"print(bare, [m for m in {HEAVY!r} if m in sys.modules])\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.strip()
    assert out == "[] []"
