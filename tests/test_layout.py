"""The layout that shows the architecture (issue 12): subpackages by concept, small files and functions,
no import cycles, and ``storm_sim`` using only public names of ``storm_core``.

Checked on the source tree (not the installed copy). The allowlists below (``OVER_*``, ``CYCLES``,
``PRIVATE_USE``) held the violations left when the layout was introduced; they are empty now and may
only stay so: an entry that is no longer a violation fails the test too.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
PACKAGES = ("storm_core", "storm_sim")
MAX_FILE_LINES = 600
MAX_FUNCTION_LINES = 80

#: Files still over MAX_FILE_LINES (path relative to the repository).
OVER_FILE: set[str] = set()
#: Functions still over MAX_FUNCTION_LINES ("path:qualified name").
OVER_FUNCTION: set[str] = set()
#: Import cycles still present (each as the sorted tuple of its modules).
CYCLES: set[tuple[str, ...]] = set()
#: storm_sim modules that still import private names of storm_core ("module: storm_core.private.module").
PRIVATE_USE: set[str] = set()


def _sources() -> list[Path]:
    return sorted(p for pkg in PACKAGES for p in (REPO / pkg).rglob("*.py"))


def _module(path: Path) -> str:
    parts = list(path.relative_to(REPO).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _rel(path: Path) -> str:
    return path.relative_to(REPO).as_posix()


def test_subpackages_by_concept() -> None:
    core = {p.name for p in (REPO / "storm_core").iterdir() if (p / "__init__.py").is_file()}
    sim = {p.name for p in (REPO / "storm_sim").iterdir() if (p / "__init__.py").is_file()}
    assert {"screws", "mechanism", "analysis", "cables", "io", "library"} <= core
    assert {"model", "readouts", "validation", "render", "app"} <= sim


def _long_files() -> set[str]:
    return {_rel(p) for p in _sources() if len(p.read_text().splitlines()) > MAX_FILE_LINES}


def test_no_file_over_the_limit() -> None:
    found = _long_files()
    assert not found - OVER_FILE, f"files over {MAX_FILE_LINES} lines: {sorted(found - OVER_FILE)}"
    assert not OVER_FILE - found, f"now within the limit, remove from OVER_FILE: {sorted(OVER_FILE - found)}"


def _functions(node: ast.AST, prefix: str = "") -> list[tuple[str, int]]:
    """(qualified name, length in lines) of every function under ``node``, methods and nested ones too."""
    out: list[tuple[str, int]] = []
    for child in ast.iter_child_nodes(node):
        if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            name = f"{prefix}{child.name}"
            if not isinstance(child, ast.ClassDef):
                out.append((name, (child.end_lineno or child.lineno) - child.lineno + 1))
            out.extend(_functions(child, name + "."))
    return out


def _long_functions() -> set[str]:
    return {f"{_rel(path)}:{name}" for path in _sources()
            for name, length in _functions(ast.parse(path.read_text())) if length > MAX_FUNCTION_LINES}


def test_no_function_over_the_limit() -> None:
    found = _long_functions()
    over, fixed = sorted(found - OVER_FUNCTION), sorted(OVER_FUNCTION - found)
    assert not over, f"functions over {MAX_FUNCTION_LINES} lines: {over}"
    assert not fixed, f"now short enough, remove from OVER_FUNCTION: {fixed}"


def _imports() -> dict[str, set[str]]:
    """Module -> the project modules it imports anywhere (module level or inside functions)."""
    modules = {_module(p): p for p in _sources()}
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        targets: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                base = node.module
                for alias in node.names:
                    sub = f"{base}.{alias.name}"
                    targets.add(sub if sub in modules else base)
            elif isinstance(node, ast.Import):
                targets.update(a.name for a in node.names)
        graph[name] = {t for t in targets if t in modules and t != name}
    return graph


def _cycles(graph: dict[str, set[str]]) -> set[tuple[str, ...]]:
    """Strongly connected components of more than one module (Tarjan), package facades left out."""
    facades = {m for m in graph
               if m in PACKAGES or m.count(".") == 1 and not m.rsplit(".", 1)[1].startswith("_")}
    nodes = [m for m in graph if m not in facades]
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: set[tuple[str, ...]] = set()

    def strong(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v] - facades:
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.add(tuple(sorted(comp)))

    for v in nodes:
        if v not in index:
            strong(v)
    return out


def test_no_import_cycles() -> None:
    found = _cycles(_imports())
    assert not found - CYCLES, f"import cycles: {sorted(found - CYCLES)}"
    assert not CYCLES - found, f"gone, remove from CYCLES: {sorted(CYCLES - found)}"


def _private_use() -> set[str]:
    found: set[str] = set()
    for module, targets in _imports().items():
        if module.startswith("storm_sim"):
            for t in targets:
                if t.startswith("storm_core") and any(part.startswith("_") for part in t.split(".")):
                    found.add(f"{module}: {t}")
    return found


def test_storm_sim_uses_public_storm_core_only() -> None:
    found = _private_use()
    private = sorted(found - PRIVATE_USE)
    assert not private, f"storm_sim imports private storm_core modules: {private}"
    assert not PRIVATE_USE - found, f"gone, remove from PRIVATE_USE: {sorted(PRIVATE_USE - found)}"


@pytest.mark.parametrize("package", ["storm_core", "storm_sim"])
def test_modules_behind_one_curated_init(package: str) -> None:
    # every module file inside a subpackage is private (its name starts with "_"), except the CLI
    public = [_rel(p) for p in (REPO / package).rglob("*.py")
              if p.parent != REPO / package and not p.name.startswith("_") and p.name != "cli.py"]
    assert not public, f"public module files (name them _x.py): {public}"
