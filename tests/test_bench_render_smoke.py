"""Smoke run of bench/bench_render.py (--quick): it runs to the end and exits 0; no timing checks."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parent.parent / "bench" / "bench_render.py"

pytestmark = [pytest.mark.mujoco, pytest.mark.render]


def test_bench_render_quick_runs() -> None:
    env = dict(os.environ)
    env.setdefault("MUJOCO_GL", "egl")
    done = subprocess.run([sys.executable, str(BENCH), "--quick"], capture_output=True, text=True, env=env,
                          timeout=600)
    assert done.returncode == 0, done.stderr
    assert "frames/s" in done.stdout and "overlay cost" in done.stdout
