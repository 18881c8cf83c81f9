"""Smoke run of bench/bench_analysis.py --quick: it exits 0 and prints its table (no timing assertions)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "bench" / "bench_analysis.py"


def test_quick_benchmark_exits_0_and_prints_the_table() -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    result = subprocess.run(
        [sys.executable, str(SCRIPT), "--quick"],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
        env=env,
    )
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert "N = 2000" in out, out
    header = r"model\s+analyze_batch\s+configs/s\s+bare SVD\s+ratio\s+cofactor\s+ratio\s+analyze\(q\)"
    assert re.search(header, out), out
    for model in ("exechon", "3-rps"):
        # one row per model: batch time, rate, SVD time, ratio, cofactor time, ratio, single time, 3 verdicts
        row = (
            rf"^{re.escape(model)}\s+[\d.]+ ms\s+\d+\s+[\d.]+ ms\s+[\d.]+x\s+[\d.]+ ms\s+[\d.]+x\s+\d+ µs"
            r"\s+(PASS|FAIL)\s+(PASS|FAIL)\s+(PASS|FAIL)$"
        )
        assert re.search(row, out, re.MULTILINE), f"no row for {model}:\n{out}"
        # both models are 1T2R at every closed configuration (STORM Sec. III; Hunt 1983 for the 3-RPS)
        assert re.search(rf"^{re.escape(model)}: .*motion types 1T2R: 2000$", out, re.MULTILINE), out
