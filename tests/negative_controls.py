"""Negative controls shared by the validation tests (tests/test_validation.py, tests/test_validate_arms.py):
deliberately wrong predictions that the checks must catch on a real simulation.

Each helper takes one :class:`storm_sim.validation.Observation`, makes the wrong prediction from the right
one, and asserts what must fail and by how much (the thresholds of :class:`storm_sim.Thresholds`: span 0.1,
work and freedoms 0.05, with a margin). Returns the right prediction.
"""

from __future__ import annotations

import numpy as np

from storm_sim.validation import Observation, Prediction, compare, predict


def assert_dropped_constraint_caught(obs: Observation) -> Prediction:
    """One platform constraint dropped: one freedom too many, so the weakest predicted direction is not
    seen in the probes (``rho_d < 0.1``: the span fails)."""
    right = predict(obs)
    wrong = right.dropping(0)
    assert np.all(wrong.dof == right.dof + 1)
    span = {c.name: c for c in compare(wrong, obs)}["span"]
    assert not span.passed and span.figures["rho_d"] < 0.1
    return right


def assert_added_constraint_caught(obs: Observation) -> Prediction:
    """A constraint added (``[v; ω]`` of the first freedom, which does work on it): one freedom too few, so
    the work, the freedoms and the span all fail, each clearly (the unpredicted direction moves)."""
    right = predict(obs)
    wrong = right.adding()
    assert np.all(wrong.dof == right.dof - 1)
    checks = {c.name: c for c in compare(wrong, obs)}
    assert not checks["work"].passed and checks["work"].value > 0.1
    assert not checks["freedoms"].passed and checks["freedoms"].value > 0.1
    assert not checks["span"].passed and checks["span"].figures["rho_d1"] > 0.1
    return right
