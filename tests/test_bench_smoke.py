"""Smoke run of bench/bench_reciprocal.py: it runs to the end and prints its table (no timing assertions)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parent.parent / "bench" / "bench_reciprocal.py"


def test_quick_benchmark_exits_0_and_prints_the_table() -> None:
    result = subprocess.run(
        [sys.executable, str(SCRIPT), "--quick", "--n", "2000"],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert re.search(r"order\s+method\s+systems/s\s+vs scipy loop\s+target\s+result", out), out
    for order in range(1, 6):
        for method in ("scipy null_space loop", "batched svd", "batched cofactor"):
            # one row per order and method: the order, the method, a rate and a ratio
            row = rf"^\s*{order}\s+{re.escape(method)}\s+[\d,.]+\s+[\d.]+x"
            assert re.search(row, out, re.MULTILINE), f"no row for order {order}, {method}:\n{out}"
    # each order's faster batched method is judged against the 30x target, and order 5 also at 1,000,000/s
    verdict = r"^\s+(?:PASS|FAIL)\s+order (\d): batched \w+ [\d.]+x the scipy loop$"
    verdicts = re.findall(verdict, out, re.MULTILINE)
    assert verdicts == ["1", "2", "3", "4", "5"], out
    assert re.search(r"^\s+(PASS|FAIL)\s+order 5: batched \w+ [\d,]+ systems/s$", out, re.MULTILINE), out
    # the sample check found the batched results reciprocal and equal to scipy's null spaces
    assert "DISAGREES" not in out, out
