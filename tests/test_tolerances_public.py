"""storm_core.tolerances: the public names of every tolerance of storm_core (storm_core._tolerances), the one
place storm_sim takes its tolerances from."""

from __future__ import annotations

import re
from pathlib import Path

import storm_core._tolerances as private
import storm_core.tolerances as public

STORM_SIM = Path(__file__).resolve().parent.parent / "storm_sim"


def test_every_tolerance_has_its_public_name() -> None:
    functions = ("hat_zero", "kernel_rules")
    named = {n for n in vars(private) if not n.startswith("_") and (n.isupper() or n in functions)}
    assert named == set(public.__all__)
    for name in named:
        assert getattr(public, name) is getattr(private, name)


def test_storm_sim_closes_loops_at_named_tolerances() -> None:
    """No ``close(..., tol=1e-12)`` or ``err > 1e-7`` literal: the closing solves and the closure checks
    of storm_sim use storm_core.tolerances (CLOSE_SOLVE_TOL, CLOSURE_TOL, CLOSED_TOL)."""
    bare = re.compile(r"\.close\(.*\btol=\d|def close\w*\(.*\btol: float = \d|\berr > \d"
                      r"|closure_error\([^)]*\)\) > \d")
    found = [f"{p.relative_to(STORM_SIM.parent)}:{i}" for p in sorted(STORM_SIM.rglob("*.py"))
             for i, line in enumerate(p.read_text().splitlines(), 1) if bare.search(line)]
    assert found == []
