"""Smoke run of bench/bench_gui.py --quick --no-browser: it exits 0 and prints its lines (no timing
assertions; the browser part runs in tests/test_gui.py's way and is left out here to keep the suite short)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parent.parent / "bench" / "bench_gui.py"


@pytest.mark.mujoco
def test_quick_benchmark_exits_0_and_prints_its_lines(tmp_path: Path) -> None:
    result = subprocess.run([sys.executable, str(SCRIPT), "--quick", "--no-browser"], capture_output=True,
                            text=True, timeout=300, check=False, cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    out = result.stdout
    ms = r"median [\d.]+ ms, p90 [\d.]+ ms"
    assert re.search(rf"^server   3-rps: slider change -> scene update sent: {ms} \(n=5\)$", out, re.M), out
    assert re.search(rf"^         baselines: Design.snapshot {ms}; bare analyze {ms}; "
                     r"update / bare analyze = \d+x$", out, re.M), out
    assert re.search(rf"^         Design.snapshot with bases \(patterns off\) {ms}; with patterns / bases = "
                     r"[\d.]+x$", out, re.M), out
    m = re.search(r"^drag     3-rps: 10 states back to back: (\d+) analysed, (\d+) dropped", out, re.M)
    assert m and int(m.group(1)) + int(m.group(2)) == 10 and int(m.group(1)) >= 1, out
