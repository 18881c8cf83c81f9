"""Smoke run of bench/bench_build_sim.py --quick: it exits 0 and prints its table (no timing assertions)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parent.parent / "bench" / "bench_build_sim.py"

pytestmark = pytest.mark.mujoco


def test_quick_benchmark_exits_0_and_prints_a_row_per_family_and_size(tmp_path: Path) -> None:
    result = subprocess.run([sys.executable, str(SCRIPT), "--quick"], capture_output=True, text=True,
                            timeout=300, check=False, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert re.search(r"family\s+legs\s+build_sim\s+per leg\s+vs 3 legs\s+compile\s+ratio", out), out
    for family in ("UPS", "Delta"):
        for legs in (3, 6):
            row = rf"^{family}\s+{legs}\s+[\d.]+ms\s+[\d.]+ms\s+[\d.]+x\s+[\d.]+ms\s+[\d.]+x$"
            assert re.search(row, out, re.MULTILINE), f"no row for {family} {legs}:\n{out}"
        assert re.search(rf"^{family}: per-leg time at 6 legs / at 3 legs: [\d.]+x", out, re.MULTILINE), out
