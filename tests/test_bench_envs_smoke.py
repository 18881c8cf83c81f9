"""Smoke run of bench/bench_envs.py --quick: it exits 0 and prints its table (no timing assertions)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parent.parent / "bench" / "bench_envs.py"

pytestmark = pytest.mark.mujoco


def test_quick_benchmark_exits_0_and_prints_the_table() -> None:
    env = dict(os.environ)
    env.setdefault("MUJOCO_GL", "egl")
    done = subprocess.run([sys.executable, str(SCRIPT), "--quick"], capture_output=True, text=True, env=env,
                          timeout=600, check=False)
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert re.search(r"env\s+bare\s+plain\s+screw\s+screw/5\s+steps/s\s+ratio", out), out
    for label in ("3-rps", "deployment", "cable-hold"):
        times = r"\s+\d+ µs" * 4
        row = rf"^{re.escape(label)}{times}\s+\d+\s+[\d.]+x\s+-?\d+ µs\s+-?\d+ µs\s+(PASS|FAIL)"
        assert re.search(row, out, re.MULTILINE), f"no row for {label}:\n{out}"
