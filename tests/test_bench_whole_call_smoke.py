"""Smoke run of bench/bench_whole_call.py --quick: it exits 0 and prints a row per library parallel and
hybrid mechanism, with the figures from the builder and from the XML file, and the cold table (no timing
assertions)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

from storm_core import library_names
from storm_core.library import load_mechanism

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "bench" / "bench_whole_call.py"


def test_quick_benchmark_exits_0_and_prints_a_row_per_mechanism() -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    result = subprocess.run([sys.executable, str(SCRIPT), "--quick"], capture_output=True, text=True,
                            timeout=300, check=False, env=env)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    header = (r"mechanism\s+topology\s+bare\s+whole\s+ratio\s+target\s+whole xml\s+ratio\s+build\s+build xml"
              r"\s+analyze\+read")
    assert re.search(header, out), out
    names = [n for n in library_names() if load_mechanism(n).topology in ("parallel", "hybrid")]
    assert names
    for name in names:
        row = (rf"^{re.escape(name)}\s+(parallel|hybrid)\s+[\d.]+ ms\s+[\d.]+ ms\s+[\d.]+x\s+(PASS|FAIL)"
               r"\s+[\d.]+ ms\s+[\d.]+x\s+[\d.]+ ms\s+[\d.]+ ms\s+[\d.]+ ms\s+[\d.]+x$")
        assert re.search(row, out, re.MULTILINE), f"no row for {name}:\n{out}"
    assert re.search(r"^target: .* median ratio [\d.]+x \(from the builder\), [\d.]+x \(from the XML file\)$",
                     out, re.MULTILINE), out
    assert re.search(r"^target: analyze \+ read everything .* median ratio [\d.]+x, worst [\d.]+x$", out,
                     re.MULTILINE), out
    for name in names:  # the cold table: a new parameter set or file, built and analyzed once
        cold = rf"^{re.escape(name)}\s+[\d.]+ ms\s+[\d.]+x\s+[\d.]+ ms\s+[\d.]+x$"
        assert re.search(cold, out, re.MULTILINE), f"no cold row for {name}:\n{out}"
    assert re.search(r"^cold median ratio [\d.]+x \(builder\), [\d.]+x \(XML\)$", out, re.MULTILINE), out
