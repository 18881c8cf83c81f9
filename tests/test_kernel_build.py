"""The compiled kernel is the one built from this checkout's C sources, and a stale one is not used.

setup.py compiles the hash of the kernel's sources into the module (``source_hash``); storm_core compares it
with the sources beside the module when there are any (a source tree with an in-place build, as the
benchmarks in bench/ use): an in-place build left from older sources would otherwise be called with the
wrong arguments (a TypeError deep in an analysis) or, worse, compute with another layout of its tables.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from storm_core.analysis import _single
from storm_core.analysis._single import kernel_available, kernel_source_hash, stale_kernel

pytestmark = pytest.mark.skipif(not kernel_available(), reason="storm_core.analysis._kernel not built")

REPO = Path(__file__).resolve().parent.parent
SOURCES = REPO / "storm_core" / "analysis"


def test_the_installed_kernel_was_built_from_this_checkouts_sources() -> None:
    built = _single._kernel().source_hash
    assert len(built) == 16 and built == kernel_source_hash(SOURCES)
    assert stale_kernel(_single._kernel()) is None  # installed: no sources beside it to compare


def test_an_in_place_build_from_older_sources_is_reported_and_not_used(tmp_path: Path) -> None:
    tree = tmp_path / "src"
    shutil.copytree(REPO / "storm_core", tree / "storm_core",
                    ignore=shutil.ignore_patterns("__pycache__", "*.so"))
    so = Path(str(_single._kernel().__file__))
    shutil.copy(so, tree / "storm_core" / "analysis" / so.name)  # built from this checkout's sources ...
    env = {**os.environ, "PYTHONPATH": str(tree)}
    code = "import storm_core.analysis._single as s; print(s.kernel_available(), s.__file__)"
    probe = [sys.executable, "-c", code]
    fresh = subprocess.run(probe, env=env, capture_output=True, text=True, timeout=120)
    assert fresh.returncode == 0, fresh.stderr
    assert fresh.stdout.split()[0] == "True" and str(tree) in fresh.stdout
    assert "RuntimeWarning" not in fresh.stderr
    kin = tree / "storm_core" / "analysis" / "_kernel_kin.c"  # ... and then the sources change
    kin.write_text(kin.read_text() + "\n/* a later edit */\n")
    stale = subprocess.run(probe, env=env, capture_output=True, text=True, timeout=120)
    assert stale.returncode == 0, stale.stderr
    assert stale.stdout.split()[0] == "False"  # the Python reference computes instead
    assert "RuntimeWarning" in stale.stderr
    assert "built from other sources than those beside it" in stale.stderr
    assert "build_ext --inplace" in stale.stderr
