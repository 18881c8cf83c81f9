"""Smoke run of bench/bench_validate.py: it runs to the end and prints its table (no timing assertions)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parent.parent / "bench" / "bench_validate.py"


def test_quick_benchmark_exits_0_and_prints_a_row_per_model() -> None:
    result = subprocess.run([sys.executable, str(SCRIPT), "--quick"], capture_output=True, text=True,
                            timeout=300, check=False)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert re.search(r"model\s+steps\s+bare steps/s\s+rollout/s\s+valid\. steps/s\s+ratio", out), out
    for name in ("four-bar", "3-rps"):
        # steps, three rates, a ratio, the trajectory check (last states agree) and a verdict
        row = rf"^{re.escape(name)}\s+500\s+[\d,]+\s+[\d,]+\s+[\d,]+\s+[\d.]+x\s+(\S+)\s+-\s+(PASS|FAIL)$"
        match = re.search(row, out, re.MULTILINE)
        assert match, f"no row for {name}:\n{out}"
        assert float(match.group(1)) < 1e-9  # the bare loop replays the validation's trajectory
    assert re.search(r"^worst ratio [\d.]+x \(target <= 1\.5x\)$", out, re.MULTILINE), out
