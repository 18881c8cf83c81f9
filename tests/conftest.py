"""Shared test set-up: make ``tests/strategies.py`` importable as ``strategies`` (tests/ is not a package)."""

from __future__ import annotations

import sys
from pathlib import Path

TESTS = str(Path(__file__).resolve().parent)
if TESTS not in sys.path:
    sys.path.insert(0, TESTS)

# Off-screen rendering (storm_sim.render._render, tests/test_render.py): MuJoCo reads MUJOCO_GL when it is
# first imported, so set it here, before any test module imports mujoco.
import os  # noqa: E402

os.environ.setdefault("MUJOCO_GL", "egl")

# Hypothesis: a fixed example sequence, so that a CI run is reproducible (a failure is a real
# regression, not a new random draw); `--hypothesis-profile=explore` draws fresh examples.
from hypothesis import settings  # noqa: E402

settings.register_profile("ci", derandomize=True, database=None, deadline=None, print_blob=True)
settings.register_profile("explore", deadline=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
