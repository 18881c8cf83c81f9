"""One check of a validation (:class:`Check`) and the pass limits of the checks (:class:`Thresholds`).

The checks themselves are in :mod:`storm_sim.validation._compare`; what each compares is described in
:mod:`storm_sim.validation._validation`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

#: (a): RMS over windows of the twist's relative component outside the predicted freedom system.
FREEDOM_TOL = 0.05
#: (b): relative singular value above which a direction of the window's twist increments counts.
SPAN_TOL = 0.1
#: (c): RMS over windows of the largest relative power of a predicted constraint wrench.
WORK_TOL = 0.05
#: (d): largest loop-closure gap, as a fraction of the model size ``L``.
GAP_TOL = 1e-3
#: (e): the sampled states are "on" closed configurations when their projection distance is at most
#: this many times their loop gap (scaled: metres / L and radians).
FINITE_RATIO = 30.0
#: (e): the actuated step (radians; lengths times L) of the kinematic full-cycle test.
FINITE_STEP = 1e-2
#: (b): probed states whose predicted freedoms are this close to dependent (the smallest kept relative
#: singular value of the analysis' rank decisions, leg twists and platform constraints) are near a
#: singularity, where the dimension is ill-conditioned on both sides: reported, not judged.
NEAR_SINGULAR = 0.01


@dataclass(frozen=True)
class Thresholds:
    """Pass limits of the checks (see the module docstring)."""

    freedom_tol: float = FREEDOM_TOL
    span_tol: float = SPAN_TOL
    work_tol: float = WORK_TOL
    gap_tol: float = GAP_TOL
    finite_ratio: float = FINITE_RATIO
    finite_step: float = FINITE_STEP
    near_singular: float = NEAR_SINGULAR


@dataclass(frozen=True)
class Check:
    """One comparison of the prediction with the simulation: ``name``, ``passed``, the ``predicted`` and
    ``observed`` statements, the figure compared (``value``) with its ``threshold`` (``value <=
    threshold`` passes unless ``detail`` says otherwise), the supporting ``figures``, and ``decided``:
    ``False`` when the run gave nothing to judge (too short: no full window, no probed state), in which
    case ``passed`` is ``False`` too and the validation is inconclusive, not a disagreement."""

    name: str
    passed: bool
    predicted: str
    observed: str
    value: float
    threshold: float
    detail: str
    figures: dict[str, Any] = field(default_factory=dict)
    decided: bool = True

    def line(self) -> str:
        mark = ("ok  " if self.passed else "FAIL") if self.decided else "n/a "
        return (f"  [{mark}] {self.name:<8} predicted {self.predicted}; observed {self.observed} "
                f"({self.detail})")


__all__ = ["Check", "FINITE_RATIO", "FINITE_STEP", "FREEDOM_TOL", "GAP_TOL", "NEAR_SINGULAR", "SPAN_TOL",
           "Thresholds", "WORK_TOL"]
