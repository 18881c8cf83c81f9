"""Smoke run of bench/bench_cables.py --quick: it exits 0 and prints its table (no timing assertions)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "bench" / "bench_cables.py"


def test_quick_benchmark_exits_0_and_prints_the_table() -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    result = subprocess.run([sys.executable, str(SCRIPT), "--quick"], capture_output=True, text=True,
                            timeout=300, check=False, env=env)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert "N = 100" in out, out
    assert re.search(r"chain\s+call\s+new\s+baseline\s+ratio\s+target", out), out
    for chain in ("cable-2r", "cable-3r"):
        for call, judged in (("force_closure(q)", True), ("tensions(w, link, q)", True),
                             ("force_closure(A)", False), ("tensions_for_torque(A)", False),
                             ("force_closure_batch", False), ("tensions batch", False)):
            mark = r"(PASS|FAIL)" if judged else "-"
            row = rf"^{re.escape(chain)}\s+{re.escape(call)}\s+[\d.]+ µs\s+\d+ µs\s+[\d.]+x\s+{mark}$"
            assert re.search(row, out, re.MULTILINE), f"no {call} row for {chain}:\n{out}"
        summary = rf"^{re.escape(chain)}: batched rows .* force-closed at \d+% "
        assert re.search(summary, out, re.MULTILINE), out
