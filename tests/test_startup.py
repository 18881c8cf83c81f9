"""A fast start (issue 10): what ``import storm_core``, ``storm list`` and ``storm analyze`` import.

sympy (about a second to import) and scipy (scipy.optimize, scipy.sparse: half a second) are loaded
only by the exact and LP computations that need them, MuJoCo and the rendering libraries only by the
subcommands that simulate or draw. Asserted on ``sys.modules`` of a fresh interpreter, not on wall
time (bench/bench_startup.py measures that); each case runs from an empty folder, so the installed
package is imported.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

#: Packages the fast path must not import (top-level names).
HEAVY = ("sympy", "scipy", "mujoco", "dm_control", "matplotlib", "trimesh", "yourdfpy", "mediapy",
         "gymnasium")

#: Runs the ``storm`` command line in-process, then prints the imported modules as JSON on stderr's
#: last line (stdout carries the command's own output).
_WRAPPER = """
import json, sys
from storm_sim.app.cli import main
try:
    code = main(sys.argv[1:])
except SystemExit as stop:  # --help
    code = stop.code
print(json.dumps(sorted(sys.modules)), file=sys.stderr)
sys.exit(code)
"""


def _modules(code: str, *args: str, cwd: Path) -> tuple[subprocess.CompletedProcess[str], set[str]]:
    result = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=120,
                            check=False, cwd=cwd)
    assert result.returncode == 0, result.stderr
    return result, set(json.loads(result.stderr.strip().splitlines()[-1]))


def _heavy(modules: set[str]) -> list[str]:
    return sorted({name.split(".")[0] for name in modules} & set(HEAVY))


def test_import_storm_core_imports_no_sympy_scipy_or_mujoco(tmp_path: Path) -> None:
    code = "import json, sys, storm_core; print(json.dumps(sorted(sys.modules)), file=sys.stderr)"
    _, modules = _modules(code, cwd=tmp_path)
    assert "storm_core" in modules and "numpy" in modules
    assert "scipy.optimize" not in modules and "sympy" not in modules
    assert _heavy(modules) == []


def test_every_public_name_still_imports(tmp_path: Path) -> None:
    import storm_core

    missing = [name for name in storm_core.__all__ if not hasattr(storm_core, name)]
    assert missing == []


@pytest.mark.parametrize("argv", [["list"], ["analyze", "3-rps"], ["analyze", "four-bar", "--json"],
                                  ["--help"]], ids=" ".join)
def test_list_and_analyze_import_no_sympy_scipy_or_mujoco(argv: list[str], tmp_path: Path) -> None:
    result, modules = _modules(_WRAPPER, *argv, cwd=tmp_path)
    assert _heavy(modules) == [], result.stdout
    if argv[0] == "analyze":
        assert "DOF" in result.stdout or '"dof"' in result.stdout, result.stdout


def test_analyze_of_a_mechanism_xml_imports_no_sympy_scipy_or_mujoco(tmp_path: Path) -> None:
    import storm_assets

    path = storm_assets.asset_path("mechanisms", "3-rps.xml")
    assert path.is_file()
    result, modules = _modules(_WRAPPER, "analyze", str(path), cwd=tmp_path)
    assert _heavy(modules) == [], result.stdout
    # the 3-RPS: one translation, two rotations (STORM Sec. III; Hunt 1983)
    assert "1T2R" in result.stdout, result.stdout


def test_the_exact_and_lp_paths_load_their_libraries_when_used(tmp_path: Path) -> None:
    """Lazy imports still work: the exact method pulls in sympy, force closure's linear program
    scipy.optimize (the default closed form of a small chain needs no scipy)."""
    result, modules = _modules(_WRAPPER, "analyze", "3-rps", "--method", "exact", cwd=tmp_path)
    assert "sympy" in modules and "1T2R" in result.stdout, result.stdout
    for method, loads_scipy in (("lp", True), ("auto", False)):
        code = (
            "import json, sys, storm_core\n"
            f"closure = storm_core.force_closure([[1.0, -1.0]], method={method!r})\n"
            "assert closure.force_closed, closure\n"
            "print(json.dumps(sorted(sys.modules)), file=sys.stderr)\n"
        )
        _, modules = _modules(code, cwd=tmp_path)
        assert ("scipy.optimize" in modules) == loads_scipy, method
