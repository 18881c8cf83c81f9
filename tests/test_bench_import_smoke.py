"""Smoke run of bench/bench_import.py: it runs to the end and prints its figures (no timing assertions)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parent.parent / "bench" / "bench_import.py"


def test_quick_benchmark_exits_0_and_prints_every_figure() -> None:
    result = subprocess.run([sys.executable, str(SCRIPT), "--quick"], capture_output=True, text=True,
                            timeout=300, check=False)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    for what in ("load 7-joint URDF (storm_core.io.load_model)", "analyze URDF arm at a random pose",
                 "+ singularity check (6 nearby poses)", "analyze 3-rps (library)",
                 "load gymnasium pusher.xml (storm_sim.load, MJCF)"):
        row = rf"^\s*{re.escape(what)}\s+[\d.]+ ms$"
        assert re.search(row, out, re.MULTILINE), f"no row {what!r}:\n{out}"
    assert re.search(r"^storm analyze arm7\.urdf\s+\d+ ms wall", out, re.MULTILINE), out
    assert re.search(r"^storm analyze 3-rps\s+\d+ ms wall$", out, re.MULTILINE), out
    assert re.search(r"^  ratio [\d.]+x, target <= 1\.5x: (PASS|FAIL)$", out, re.MULTILINE), out
