"""The screw information of an environment step: DOF, motion type, freedoms, twist residual, margins.

Two probes with one interface (``reset(q, data)``, ``probe(q, twist, data) -> info entries``):

* :class:`LiveProbe` (the default): STORM's analysis of the simulated state from MuJoCo's joint screws
  (:class:`storm_sim.readouts.LiveAnalysis`: ``xanchor``/``xaxis`` of the simulation, whose loops its
  equality constraints keep closed; a few batched SVDs, no Gauss-Newton), every ``every`` steps;
* :class:`ClosedProbe`: ``storm_core.analyze`` (the C kernel) at the nearest closed configuration
  (``Mechanism.close`` holding the actuated coordinates), for mechanisms the live analysis does not
  cover (couplings).

Both measure the relative residual of the observed platform twist against the predicted freedoms, in the
scaled units of :class:`storm_sim.validation.Scale` (twists ``[L ω; v_c]`` about the model's centre), as
``storm validate`` does (storm_sim/validation/_validation.py, check (a)): ``|t̂ − P t̂| / max(|t̂|, floor)``
with ``P`` the orthogonal projection on the scaled freedoms.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from storm_core import Analysis, Mechanism, analyze
from storm_sim import Thresholds
from storm_sim.readouts import LiveAnalysis, LiveState
from storm_sim.render import RECLOSE_TOL
from storm_sim.validation import Scale

FloatArray = npt.NDArray[np.float64]

#: The observed twist agrees with the prediction when its relative residual is at most this
#: (``storm validate``'s freedom tolerance).
FREEDOM_TOL: float = Thresholds().freedom_tol


class LiveProbe:
    """The live analysis (:class:`storm_sim.readouts.LiveAnalysis`) every ``every`` steps, the twist
    residual against its freedoms at every step.

    Info entries: ``dof``, ``motion_type``, ``freedoms (dof, 6)`` (world unit twists ``[ω; v]``),
    ``twist_residual``, ``prediction_holds`` (residual <= :data:`FREEDOM_TOL`), ``constraint_margin``
    (smallest kept over largest singular value of the platform constraints), with ``locked`` analyses
    ``singularity_margin`` (``σ₆ / σ₁`` of the constraints with the actuators locked: 0 at an actuation
    singularity),
    ``analysis_age`` (steps since the analysis was taken) and ``analysis_stale`` (the state was not
    finite: the previous analysis was kept).
    """

    def __init__(self, live: LiveAnalysis, floor: float, every: int = 1) -> None:
        self.live = live
        self.floor = float(floor)
        self.every = int(every)
        self.state: LiveState | None = None
        self.age = 0

    def reset(self, q: FloatArray, data: Any) -> None:
        """Analyse the start state (the reset's own observation reports it at age 0)."""
        self.state = self.live(data)
        self.age = -1

    def __call__(self, q: FloatArray, twist: FloatArray, data: Any) -> dict[str, Any]:
        self.age += 1
        stale = False
        if self.age >= self.every or self.state is None:
            if np.isfinite(q).all():
                self.state = self.live(data)
                self.age = 0
            else:
                stale = True
        st = self.state
        assert st is not None  # reset() analysed the start
        residual = self.live.residual(st, twist, self.floor)
        out: dict[str, Any] = {
            "dof": st.dof,
            "motion_type": st.motion_type,
            "freedoms": st.freedoms.copy(),
            "twist_residual": residual,
            "prediction_holds": bool(residual <= FREEDOM_TOL),
            "constraint_margin": st.constraint_margin,
            "analysis_age": self.age,
            "analysis_stale": stale,
        }
        if self.live.locked:
            out["singularity_margin"] = st.singularity_margin
        return out


class ClosedProbe:
    """``storm_core.analyze`` at the nearest closed configuration every ``every`` steps.

    ``mechanism``; ``scale``: the units of the residual; ``floor``: the twist norm floor (m/s, scaled).
    The read coordinates are closed (``Mechanism.close`` holding the actuated coordinates at their
    simulated values, the passive ones absorbing the simulation's loop gap; else with nothing held) and
    analysed. Info entries as :class:`LiveProbe` (the constraint margin: the platform decision's smallest
    kept singular value; no actuation margin) and ``closure_gap`` (largest
    coordinate change, rad or m, that closes the loops at the read state).
    """

    def __init__(self, mechanism: Mechanism, scale: Scale, floor: float, every: int = 1) -> None:
        self.mechanism = mechanism
        self.scale = scale
        self.floor = float(floor)
        self.every = int(every)
        self.analysis: Analysis | None = None
        self._basis = np.zeros((6, 0))  # orthonormal columns spanning the scaled predicted freedoms
        self.age = 0
        self.gap = 0.0

    def reset(self, q: FloatArray, data: Any = None) -> None:
        """Start over at the closed configuration ``q``."""
        self.analysis = None
        self.age = -1  # the reset's own observation reports this analysis at age 0
        self._analyse(q)

    def _analyse(self, q: FloatArray) -> bool:
        try:
            a = analyze(self.mechanism, q)
        except ValueError:
            return False
        self.analysis = a
        rows = self.scale.twists(np.asarray(a.plat_rows, dtype=float).reshape(-1, 6))
        if rows.shape[0]:
            u, s, _ = np.linalg.svd(rows.T, full_matrices=False)
            self._basis = u[:, s > 1e-12 * max(float(s[0]), 1e-300)]
        else:
            self._basis = np.zeros((6, 0))
        return True

    def _closed(self, q: FloatArray) -> tuple[FloatArray, bool]:
        mech = self.mechanism
        if float(np.asarray(mech.closure_error(q))) <= RECLOSE_TOL:
            self.gap = 0.0
            return q, True
        res = mech.close(q, tol=1e-12, max_iter=15)
        if not bool(res.converged):
            res = mech.close(q, fixed=[], tol=1e-12, max_iter=15)
        ok = bool(res.converged)
        closed = np.asarray(res.q, dtype=float)
        self.gap = float(np.max(np.abs(closed - q))) if ok else math.inf
        return closed, ok

    def __call__(self, q: FloatArray, twist: FloatArray, data: Any = None) -> dict[str, Any]:
        self.age += 1
        stale = False
        if self.age >= self.every:
            ok = bool(np.all(np.isfinite(q)))
            closed, ok = self._closed(q) if ok else (q, False)
            stale = not (ok and self._analyse(closed))
            self.age = 0 if not stale else self.age
        a = self.analysis
        assert a is not None  # reset() analysed a closed configuration
        t = self.scale.twists(np.asarray(twist, dtype=float))
        outside = t - self._basis @ (self._basis.T @ t)
        residual = float(np.linalg.norm(outside)) / max(float(np.linalg.norm(t)), self.floor)
        decision = a.platform_decision
        return {
            "dof": int(a.dof),
            "motion_type": str(a.motion_type),
            "freedoms": np.array(a.plat_rows, dtype=float).reshape(-1, 6),  # independent unit screws
            "twist_residual": residual,
            "prediction_holds": bool(residual <= FREEDOM_TOL),
            "constraint_margin": float(decision.smallest_kept),
            "analysis_age": self.age,
            "analysis_stale": stale,
            "closure_gap": self.gap,
        }


__all__ = ["FREEDOM_TOL", "ClosedProbe", "LiveProbe"]
