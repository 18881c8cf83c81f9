"""Smoke run of bench/bench_classify.py: it runs to the end and prints one row per order (no timings
asserted)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parent.parent / "bench" / "bench_classify.py"


def test_quick_benchmark_prints_a_row_per_order() -> None:
    result = subprocess.run([sys.executable, str(SCRIPT), "--quick", "--n", "20"], capture_output=True,
                            text=True, timeout=300, check=False)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert re.search(r"order\s+classify/s\s+batch recip/s\s+recip loop/s\s+vs batch\s+vs loop", out), out
    for order in range(1, 6):
        row = rf"^\s+{order}\s+[\d,]+\s+[\d,]+\s+[\d,]+\s+[\d.]+x\s+[\d.]+x\s+\w"
        assert re.search(row, out, re.MULTILINE), out
    # the special systems are named: a pencil among the 2-systems, a bundle among the 3-systems
    assert "planar_pencil_concurrent" in out and "bundle" in out
