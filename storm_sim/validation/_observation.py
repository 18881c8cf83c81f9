"""Observations: a simulated mechanism shaken, read out, probed, and its states projected onto closed
configurations (:func:`observe`); and how the mechanism can move from its assembled configuration
(:func:`mobility_kind`: open, rigid, full-cycle or first-order).
"""

from __future__ import annotations

import time
import weakref
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from storm_core import Mechanism, analyze
from storm_core.tolerances import CLOSE_SOLVE_TOL
from storm_sim.model._mjcf import SimMechanism
from storm_sim.validation._check import FINITE_STEP
from storm_sim.validation._motion import Excitation, Runs, Scale, mechanism_scale, simulate
from storm_sim.validation._probe import Probes, probe
from storm_sim.validation._windows import Samples, sample_windows

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]


@dataclass(frozen=True)
class Observation:
    """A simulated mechanism shaken by ``excitation`` and read out (see the module docstring).

    ``runs``: the recorded runs; ``samples``: the windows; ``q (K, nq)``: the centre states projected onto
    closed configurations, ``converged (K,)`` whether the projection closed the loops, ``projection
    (K,)`` how far it moved them (radians, lengths divided by ``scale.length``); ``scale``; ``seconds``:
    wall-clock time of the simulation and of the read-out.
    """

    sim: SimMechanism
    excitation: Excitation
    runs: Runs
    samples: Samples
    probes: Probes
    scale: Scale
    q: FloatArray
    converged: BoolArray
    projection: FloatArray
    mobility: str
    closure_after_step: float
    seconds: dict[str, float] = field(default_factory=dict)

    @property
    def mechanism(self) -> Mechanism:
        return self.sim.mechanism

    @property
    def full_cycle(self) -> bool:
        """The loops follow the actuators (or there are none): :func:`mobility_kind` gives "full-cycle" or
        "open"."""
        return self.mobility in ("full-cycle", "open")

    @property
    def speed_floor(self) -> float:
        """``u_min``: the scaled speed a free direction gains over one probe (``acceleration · L · n dt``)."""
        return self.probes.expected


def _coordinate_scale(mech: Mechanism, length: float) -> FloatArray:
    """Per coordinate: 1 for angles, ``1 / L`` for lengths (slides)."""
    return np.array([1.0 / length if c.kind == "P" else 1.0 for c in mech.coordinates])


def observe(sim: SimMechanism, excitation: Excitation | None = None, *,
            finite_step: float = FINITE_STEP) -> Observation:
    """Shake ``sim`` (:func:`storm_sim.validation._motion.simulate`), read the windows, probe them
    (:func:`storm_sim.validation._probe.probe`) and project their centre states onto closed configurations.

    A closed-loop mechanism that is rigid at the assembled configuration, or mobile there to first order
    only (its loops cannot follow a step of ``finite_step`` of an actuator, :func:`mobility_kind`), has no
    other closed configuration nearby: every simulated state is then the assembled configuration moved
    within the constraints' compliance (along its first-order freedoms), and is analysed there."""
    ex = excitation or Excitation()
    mech = sim.mechanism
    scale = mechanism_scale(sim)
    t0 = time.perf_counter()
    runs = simulate(sim, ex)
    t1 = time.perf_counter()
    samples = sample_windows(sim, runs, ex)
    probes = probe(sim, runs, samples, ex)
    t2 = time.perf_counter()
    kind, err = _mobility(sim, finite_step, scale.length)
    q_sim = np.nan_to_num(samples.q)
    if kind == "open":
        q, converged = q_sim, np.ones(q_sim.shape[0], bool)
    elif kind != "full-cycle":
        q = np.tile(sim.q0, (q_sim.shape[0], 1))
        converged = np.ones(q_sim.shape[0], bool)
    else:
        closed = mech.close(q_sim, fixed=[], tol=CLOSE_SOLVE_TOL, max_iter=20)
        q, converged = np.asarray(closed.q), np.asarray(closed.converged, bool)
    converged &= np.all(np.isfinite(samples.q), axis=1)
    cs = _coordinate_scale(mech, scale.length)
    projection = np.max(np.abs(q - q_sim) * cs, axis=1) if q.size else np.zeros(q.shape[0])
    t3 = time.perf_counter()
    return Observation(sim, ex, runs, samples, probes, scale, q, converged, projection, kind, err,
                       {"simulate": t1 - t0, "probe": t2 - t1, "project": t3 - t2})


def full_cycle(mechanism: Mechanism, q0: npt.ArrayLike | None = None, step: float = FINITE_STEP,
               length: float = 1.0) -> tuple[bool, float]:
    """Whether the loops still close after each actuated coordinate moves by ``step`` (radians;
    lengths times ``length``) from ``q0`` (default: the reference), and the largest closure error left
    (metres / radians). Open chains are trivially full-cycle."""
    q = np.zeros(mechanism.nq) if q0 is None else np.asarray(q0, dtype=float)
    act = mechanism.actuated_indices
    if not mechanism.program.closures.shape[0] or act.size == 0:
        return True, 0.0
    trial = np.tile(q, (act.size, 1))
    kinds = np.array([mechanism.coordinates[i].kind for i in act])
    trial[np.arange(act.size), act] += np.where(kinds == "P", step * length, step)
    res = mechanism.close(trial, tol=CLOSE_SOLVE_TOL, max_iter=30)
    return bool(np.all(res.converged)), float(np.max(res.error))


def mobility_kind(mechanism: Mechanism, q0: npt.ArrayLike | None = None, step: float = FINITE_STEP,
                  length: float = 1.0) -> tuple[str, float]:
    """How ``mechanism`` can move from the closed configuration ``q0``: "open" (no loops), "rigid" (the
    analysis finds no platform freedom there), "full-cycle" (the loops follow a step of every actuator,
    :func:`full_cycle`) or "first-order" (mobile there, yet the loops cannot follow); and the closure
    error after the step."""
    q = np.zeros(mechanism.nq) if q0 is None else np.asarray(q0, dtype=float)
    if not mechanism.program.closures.shape[0]:
        return "open", 0.0
    cycle, err = full_cycle(mechanism, q, step, length)
    if cycle:
        return "full-cycle", err
    if analyze(mechanism, q).dof == 0:
        return "rigid", err
    return "first-order", err


_MOBILITY: weakref.WeakKeyDictionary[SimMechanism, dict[tuple[float, float], tuple[str, float]]] = (
    weakref.WeakKeyDictionary())


def _mobility(sim: SimMechanism, step: float, length: float) -> tuple[str, float]:
    """:func:`mobility_kind` at the assembled configuration, once per simulated mechanism and step."""
    cache = _MOBILITY.setdefault(sim, {})
    key = (step, length)
    if key not in cache:
        cache[key] = mobility_kind(sim.mechanism, sim.q0, step, length)
    return cache[key]


__all__ = ["Observation", "full_cycle", "mobility_kind", "observe"]
