"""Smoke run of bench/bench_build.py --quick: it exits 0 and prints its table (no timing assertions)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parent.parent / "bench" / "bench_build.py"


def test_quick_benchmark_exits_0_and_prints_a_row_per_mechanism(tmp_path: Path) -> None:
    result = subprocess.run([sys.executable, str(SCRIPT), "--quick"], capture_output=True, text=True,
                            timeout=300, check=False, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert re.search(r"mechanism\s+build\s+\+compile\s+analyze\s+build/an\s+\+comp/an", out), out
    for name in ("four-bar", "deployable-four-bar", "deployable-four-bar-first-order"):
        row = rf"^{re.escape(name)}\s+[\d.]+ms\s+[\d.]+ms\s+[\d.]+ms\s+[\d.]+x\s+[\d.]+x$"
        assert re.search(row, out, re.MULTILINE), f"no row for {name}:\n{out}"
    assert re.search(r"^build \+ compile / analyze: median [\d.]+x, largest [\d.]+x$", out, re.MULTILINE), out
