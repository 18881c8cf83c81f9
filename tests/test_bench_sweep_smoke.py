"""Smoke run of bench/bench_sweep.py --quick: it exits 0 and prints its lines (no timing assertions)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "bench" / "bench_sweep.py"


def test_quick_benchmark_exits_0_and_prints_its_lines() -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    result = subprocess.run([sys.executable, str(SCRIPT), "--quick"], capture_output=True, text=True,
                            timeout=300, check=False, env=env)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert "N = 2000 random samples" in out, out
    # every sample of +-3 cm leg lengths assembles
    assert re.search(r"^sweep, one process\s+[\d.]+ s\s+[\d,]+ samples/s\s+\(2000 of 2000 assembled\)$", out,
                     re.MULTILINE), out
    assert re.search(r"^overhead: sweep / \(close \+ analyze_batch\) = [\d.]+x\s+(PASS|FAIL).*without the "
                     r"transmission indices [\d.]+x\s+(PASS|FAIL)", out,
                     re.MULTILINE), out
    assert re.search(r"^engines, M = \d+: 1 worker .* 2 local workers .*x\s+(PASS|FAIL)", out,
                     re.MULTILINE), out
    assert re.search(r"^dask LocalCluster \(2 workers\): [\d.]+ s", out, re.MULTILINE), out
