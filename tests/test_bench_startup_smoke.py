"""Smoke run of bench/bench_startup.py --quick: it exits 0 and prints its table (no timing assertions)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parent.parent / "bench" / "bench_startup.py"


def test_quick_benchmark_exits_0_and_prints_the_table(tmp_path: Path) -> None:
    result = subprocess.run([sys.executable, str(SCRIPT), "--quick"], capture_output=True, text=True,
                            timeout=300, check=False, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert re.search(r"command\s+best\s+median\s+CPU\s+vs pass\s+vs numpy\s+target\s+result", out), out
    number = r"[\d.]+s\s+[\d.]+s\s+[\d.]+s\s+[\d.]+x\s+[\d.]+x"
    for label in ("python -c pass", "import numpy"):  # the baselines: no target
        assert re.search(rf"^{re.escape(label)}\s+{number}$", out, re.MULTILINE), f"no {label} row:\n{out}"
    targets = (("import storm_core", "0.3"), ("storm list", "0.6"), ("storm analyze 3-rps", "0.6"))
    for label, target in targets:
        row = rf"^{re.escape(label)}\s+{number}\s+<= {target} s (PASS|FAIL)$"
        assert re.search(row, out, re.MULTILINE), f"no row for {label}:\n{out}"
        # whatever the machine's speed, the fast path imports none of the heavy libraries
        assert re.search(rf"^  {re.escape(label)}: heavy modules imported: none;", out, re.MULTILINE), out
        verdict = rf"^  (PASS|FAIL)  {re.escape(label)}: [\d.]+ s \(target {target} s\)$"
        assert re.search(verdict, out, re.MULTILINE), out
