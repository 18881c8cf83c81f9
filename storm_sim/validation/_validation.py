"""Validation by simulation (issue 4, "Mobility"): the screw analysis against what MuJoCo does.

Each library model (or any mechanism) is built as a MuJoCo model (:func:`storm_sim.build_sim`) and
shaken (:mod:`storm_sim.validation._motion`: random servo set points and random whitened platform wrenches
through
``data.xfrc_applied``, several seeds, gravity on). Along every run, windows are read out every
``every`` seconds: the platform twist and the mechanism coordinates at the window's centre. The
coordinates are projected onto the nearest closed configuration (:meth:`storm_core.Mechanism.close`
with nothing held; the simulated loops close only to the solver's tolerance) and the mechanism is
analysed there, all windows in one batch (:func:`storm_core.analyze_batch` with its bases). The
:class:`Prediction` holds, per window, the platform freedom system (the reciprocal of the span of the
leg constraints, STORM Algorithm 1) and the leg constraint wrenches.

Checks, in the scaled units of :class:`storm_sim.validation._motion.Scale` (twists ``[L ω; v_c]``, wrenches
``[m_c / L; f]``, both about the model's centre, ``L`` its RMS size), with the speed floor
``u_min = acceleration · L · n dt`` (the speed a free direction gains over one probe of ``n`` steps;
slower twists are compliance, not motion, and are measured against ``u_min``):

(a) **freedoms** — the observed platform twist lies in the predicted freedom system: per window
    ``r = |t̂ − P t̂| / max(|t̂|, u_min)`` (``P`` the orthogonal projection on the span of the scaled
    predicted twists); passes when the RMS over windows is ``<= freedom_tol`` (0.05);
(b) **span** — the twists observed over a short window span as many dimensions as the predicted DOF.
    Every ``probe_every`` seconds the run is branched at a window's centre
    (:func:`storm_sim.validation._motion.probe`):
    seven branches of ``n = 10`` steps, actuators relaxed, gravity, Coriolis and damping of the state
    compensated, one unpushed and six pushed by computed joint forces ``(M + D t) a`` whose joint
    accelerations ``a`` give the platform the acceleration ``acceleration · L`` along each scaled direction
    (through the platform Jacobian on the motions the loops allow: the excitation reaches every direction
    the simulated model can move in equally, whatever its masses and damping,
    :func:`storm_sim.validation._motion.probe_forces`); the differences of the final twists are the observed
    twists. Their singular values relative to
    ``max(σ_1, u_min)``, ``ρ_i``; the observed dimension counts ``ρ_i > span_tol`` (0.1). Passes when,
    in the median over the probed states, the weakest predicted direction is above it (``ρ_d > span_tol``:
    every predicted freedom moves) and the strongest unpredicted one below it (``ρ_{d+1} <= span_tol``:
    nothing else moves). States where the analysis itself is within ``near_singular`` (0.01) of a rank
    change are reported, not judged;
(c) **work** — no predicted constraint wrench does work on the observed twist: per window the largest
    ``|ŵ · t̂| / (|ŵ| max(|t̂|, u_min))`` over the leg constraint wrenches (``ŵ · t̂ = w ∘ t``, eq. 3);
    passes when the RMS over windows is ``<= work_tol`` (0.05);
(d) **closure** — the simulation is fit for the comparison: finite states, no MuJoCo warnings, loop gaps
    below ``gap_tol · L`` (1e-3 L), every sampled state projected onto a closed configuration;
(e) **finite** (closed loops) — full-cycle, first-order or no mobility, predicted by
    :func:`mobility_kind` (the analysis at the assembled configuration and whether the loops follow a step
    of ``finite_step`` of each actuator) and observed by how far the simulated states lie from closed
    configurations against their loop gaps (``projection / gap``: about 1 when the loops follow the motion
    or the mechanism only gives way by compliance, large when it moves along a first-order freedom, whose
    gap grows with the square of the motion); agrees when first-order goes with ``> finite_ratio`` (30).
    A rigid or first-order mechanism has no other closed configuration nearby: its states are analysed at
    the assembled configuration.

A hybrid also gets (a) for the end effector ("ee-free"); a cable chain the cable checks of
:func:`storm_sim.validation._cable_sim.cable_checks`. A :class:`Validation` holds the checks;
:meth:`Validation.report` prints them, :meth:`Validation.to_dict` gives the figures (JSON-ready),
:attr:`Validation.verdict` says "agrees", "DISAGREES" (a check failed) or "INCONCLUSIVE" (the run was too
short to judge some checks: no full window, no probed state; ``storm validate`` exits 3),
:func:`summary_table` one row per model. A wrong prediction (:meth:`Prediction.dropping`,
:meth:`Prediction.adding`) is caught by (a)-(c).
"""

from __future__ import annotations

import math
import os
import time
import weakref
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import numpy.typing as npt

from storm_core import DEFAULT_RTOL, Mechanism, analyze, analyze_batch, batch_reciprocal, motion_type
from storm_sim.model._mjcf import SimMechanism, build_sim
from storm_sim.validation._motion import (
    Excitation,
    Probes,
    Runs,
    Samples,
    Scale,
    mechanism_scale,
    probe,
    sample_windows,
    simulate,
)

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]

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


# ---- predictions ------------------------------------------------------------------------------

def _rank_of_rotations(twists: FloatArray, dof: IntArray, tol: float) -> IntArray:
    """Rank of the rotation parts ``ω`` of the valid twist rows (relative singular values > ``tol``)."""
    w = twists[..., :3] * (np.arange(twists.shape[1])[None, :] < dof[:, None])[..., None]
    norms = np.linalg.norm(w, axis=2, keepdims=True)
    w = np.divide(w, norms, out=np.zeros_like(w), where=norms > 1e-12)
    sv = np.linalg.svd(w, compute_uv=False)
    top = sv[:, :1]
    out: IntArray = np.sum(sv > tol * np.where(top > 0, top, 1.0), axis=1).astype(np.int64) * (top[:, 0] > 0)
    return out


@dataclass(frozen=True)
class Prediction:
    """The analysis at ``K`` configurations ``q (K, nq)``.

    ``twists (K, 6, 6)``: the platform freedom system, rows ``< dof[k]`` valid (world Plücker
    coordinates, ``[ω; v]``); ``dof (K,)``, ``rotations (K,)``; ``wrenches (K, m, 6)``: the constraint
    wrenches whose work is checked, rows ``< n_wrenches[k]`` valid (the leg constraint systems, or the
    modified platform constraints of :meth:`dropping` / :meth:`adding`); ``ee_twists (K, 6, 6)``,
    ``ee_dof (K,)``: the end-effector freedoms of a hybrid (the platform's otherwise); ``margin (K,)``:
    the smallest kept relative singular value of the analysis' rank decisions (leg twist systems and
    platform constraints; small near a singularity); ``label``.
    """

    q: FloatArray
    twists: FloatArray
    dof: IntArray
    rotations: IntArray
    wrenches: FloatArray
    n_wrenches: IntArray
    ee_twists: FloatArray
    ee_dof: IntArray
    margin: FloatArray
    label: str = "storm_core analysis"
    tol: float = DEFAULT_RTOL

    @classmethod
    def of(cls, mechanism: Mechanism, q: npt.ArrayLike, *, tol: float = DEFAULT_RTOL) -> Prediction:
        """The screw analysis of ``mechanism`` at closed configurations ``q (K, nq)``, batched."""
        qq = np.asarray(q, dtype=float).reshape(-1, mechanism.nq)
        res = analyze_batch(mechanism, qq, method="svd", tol=tol, actuation=False, bases=True)
        assert res.bases is not None
        dof = res.dof
        rows = np.arange(6)[None, :]
        twists = res.bases.platform_twists * (rows < dof[:, None])[..., None]
        n_legs = res.leg_orders.shape[1]
        counts = 6 - res.leg_orders  # (K, L)
        valid = (rows[:, None, :] < counts[..., None]).reshape(qq.shape[0], 6 * n_legs)
        cons = res.bases.leg_constraints.reshape(qq.shape[0], 6 * n_legs, 6)
        order = np.argsort(~valid, axis=1, kind="stable")  # valid rows first
        wrenches = np.take_along_axis(cons, order[..., None], axis=1) * np.take_along_axis(
            valid, order, axis=1)[..., None]
        n_w = valid.sum(axis=1).astype(np.int64)
        if mechanism.carried:
            ee = _span_basis(res.bases.end_effector_twists, res.end_effector_dof)
            ee_dof = res.end_effector_dof
        else:
            ee, ee_dof = twists, dof
        kept = np.concatenate([res.bases.leg_smallest_kept, res.smallest_kept[:, None]], axis=1)
        margin = np.min(np.where(np.isfinite(kept), kept, 1.0), axis=1)
        rotations = res.rotations
        return cls(qq, twists, dof, rotations, wrenches, n_w, ee, ee_dof, margin, tol=tol)

    @property
    def motion_types(self) -> list[str]:
        """Motion type of each configuration ("1T2R", ...)."""
        return [motion_type(int(d - r), int(r)) for d, r in zip(self.dof, self.rotations, strict=True)]

    def platform_constraints(self) -> tuple[FloatArray, IntArray]:
        """An independent basis ``(K, 6, 6)`` of the platform constraint system (the reciprocal of the
        freedoms; rows ``< 6 − dof`` valid) and its order."""
        rec = batch_reciprocal(self.twists, tol=self.tol)
        order = (6 - rec.orders).astype(np.int64)
        rows = rec.coords * (np.arange(6)[None, :] < order[:, None])[..., None]
        return rows, order

    def _from_constraints(self, rows: FloatArray, label: str) -> Prediction:
        nonzero = np.any(rows != 0, axis=2)
        rows = np.take_along_axis(rows, np.argsort(~nonzero, axis=1, kind="stable")[..., None], axis=1)
        rec = batch_reciprocal(rows, tol=self.tol)
        dof = (6 - rec.orders).astype(np.int64)
        twists = rec.coords * (np.arange(6)[None, :] < dof[:, None])[..., None]
        n_w = np.sum(np.any(rows != 0, axis=2), axis=1).astype(np.int64)
        return Prediction(self.q, twists, dof, _rank_of_rotations(twists, dof, 1e-6), rows, n_w, twists, dof,
                          self.margin, label, self.tol)

    def dropping(self, index: int = 0) -> Prediction:
        """A deliberately wrong prediction: the platform constraints without their basis wrench ``index``
        (one freedom too many wherever the platform is constrained at all)."""
        rows, order = self.platform_constraints()
        keep = np.ones(6, bool)
        keep[index] = False
        cut = rows[:, keep]
        return self._from_constraints(cut, f"{self.label}, constraint {index} dropped")

    def adding(self, wrench: npt.ArrayLike | None = None) -> Prediction:
        """A deliberately wrong prediction: the platform constraints plus ``wrench (6,)`` or ``(K, 6)``
        (default: ``[v; ω]`` of the first predicted freedom, which does work on it), one freedom too few."""
        rows, _ = self.platform_constraints()
        if wrench is None:
            first = self.twists[:, 0]
            extra = np.concatenate([first[:, 3:], first[:, :3]], axis=1)
        else:
            extra = np.broadcast_to(np.asarray(wrench, dtype=float), (self.q.shape[0], 6))
        return self._from_constraints(np.concatenate([rows, extra[:, None]], axis=1),
                                      f"{self.label}, one constraint added")


def _span_basis(rows: FloatArray, order: IntArray) -> FloatArray:
    """Rows ``(K, 6, 6)``: an orthonormal basis (in world Plücker coordinates) of the span of ``rows
    (K, k, 6)``, first ``order`` rows valid."""
    _, _, vt = np.linalg.svd(rows, full_matrices=True)
    out: FloatArray = vt * (np.arange(6)[None, :] < order[:, None])[..., None]
    return out


# ---- observations -----------------------------------------------------------------------------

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
    (:func:`storm_sim.validation._motion.probe`) and project their centre states onto closed configurations.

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
        closed = mech.close(q_sim, fixed=[], tol=1e-12, max_iter=20)
        q, converged = np.asarray(closed.q), np.asarray(closed.converged, bool)
    converged &= np.all(np.isfinite(samples.q), axis=1)
    cs = _coordinate_scale(mech, scale.length)
    projection = np.max(np.abs(q - q_sim) * cs, axis=1) if q.size else np.zeros(q.shape[0])
    t3 = time.perf_counter()
    return Observation(sim, ex, runs, samples, probes, scale, q, converged, projection, kind, err,
                       {"simulate": t1 - t0, "probe": t2 - t1, "project": t3 - t2})


def predict(observation: Observation) -> Prediction:
    """The analysis at the observation's closed configurations (batched)."""
    return Prediction.of(observation.mechanism, observation.q)


# ---- checks -----------------------------------------------------------------------------------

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


def _orthonormal(rows: FloatArray, order: IntArray) -> FloatArray:
    """Orthonormal bases ``(K, 6, 6)`` of the spans of the first ``order`` rows (scaled coordinates)."""
    masked = rows * (np.arange(rows.shape[1])[None, :] < order[:, None])[..., None]
    return _span_basis(masked, order)


def _outside(basis: FloatArray, t: FloatArray) -> FloatArray:
    """``|t − P t|`` for bases ``(K, 6, 6)`` (zero rows allowed) and vectors ``(K, 6)``."""
    inside = np.einsum("kij,ki->kj", basis, np.einsum("kij,kj->ki", basis, t))
    out: FloatArray = np.linalg.norm(t - inside, axis=1)
    return out


def _dof_text(dof: IntArray, types: list[str]) -> str:
    values, counts = np.unique(dof, return_counts=True)
    if values.size == 1:
        return f"DOF {int(values[0])} ({types[0]})"
    parts = ", ".join(f"{int(v)} in {int(c)}" for v, c in zip(values, counts, strict=True))
    return f"DOF {parts} windows"


def freedom_check(pred: Prediction, obs: Observation, thr: Thresholds, *,
                  end_effector: bool = False) -> Check:
    """(a): the observed platform (end-effector) twist lies in the predicted freedom system."""
    sc = obs.scale
    floor = obs.speed_floor
    t = sc.twists(obs.samples.centre_ee_twists if end_effector else obs.samples.centre_twists)
    rows = sc.twists(pred.ee_twists if end_effector else pred.twists)
    dof = pred.ee_dof if end_effector else pred.dof
    basis = _orthonormal(rows, dof)
    speed = np.linalg.norm(t, axis=1)
    ratio = _outside(basis, t) / np.maximum(speed, max(floor, 1e-300))
    ratio = np.where(np.isfinite(ratio), ratio, 1.0)
    rms = float(np.sqrt(np.mean(ratio**2))) if ratio.size else 0.0
    name = "ee-free" if end_effector else "freedoms"
    what = "end-effector" if end_effector else "platform"
    predicted = (f"{what} twists in the predicted {_dof_text(dof, pred.motion_types)}" if not end_effector
                 else f"end-effector twists in the predicted DOF {int(np.median(dof))}")
    return Check(name, rms <= thr.freedom_tol, predicted,
                 f"relative residual {rms:.2e} (RMS), {float(ratio.max()):.2e} (max)", rms, thr.freedom_tol,
                 f"RMS residual {rms:.2e} <= {thr.freedom_tol:g}" if rms <= thr.freedom_tol
                 else f"RMS residual {rms:.2e} > {thr.freedom_tol:g}",
                 {"rms": rms, "max": float(ratio.max()) if ratio.size else 0.0,
                  "median_speed": float(np.median(speed)) if speed.size else 0.0, "speed_floor": floor,
                  "windows": int(ratio.size)})


def span_check(pred: Prediction, obs: Observation, thr: Thresholds) -> Check:
    """(b): the probed twists span as many dimensions as the predicted DOF (probed states near a
    singularity, ``margin < near_singular``, are reported but not judged)."""
    pr = obs.probes
    if pr.responses.shape[0] == 0:
        return Check("span", False, _dof_text(pred.dof, pred.motion_types), "no probes (run too short)",
                     math.inf, thr.span_tol, "no state was probed", {})
    dof = pred.dof[pr.window]
    regular = pred.margin[pr.window] >= thr.near_singular
    sv = np.linalg.svd(pr.responses, compute_uv=False)  # (P, 6)
    rel = sv / np.maximum(sv[:, :1], max(pr.expected, 1e-300))
    observed = np.sum(rel > thr.span_tol, axis=1)
    padded = np.concatenate([np.ones((rel.shape[0], 1)), rel, np.zeros((rel.shape[0], 1))], axis=1)
    rows = np.arange(rel.shape[0])
    weakest = padded[rows, dof]  # rho_d (1 when d = 0)
    strongest = padded[rows, dof + 1]  # rho_{d+1} (0 when d = 6)
    judged = np.flatnonzero(regular)
    types = [pred.motion_types[i] for i in pr.window]
    figures: dict[str, Any] = {
        "median_singular_values": [float(x) for x in np.median(rel[judged] if judged.size else rel, axis=0)],
        "probed": int(rel.shape[0]), "near_singular": int(rel.shape[0] - judged.size),
        "mujoco_free_directions": {str(int(v)): int(c) for v, c in
                                   zip(*np.unique(pr.free, return_counts=True), strict=True)},
        "expected_response": pr.expected, "probe_steps": pr.steps}
    if judged.size == 0:
        return Check("span", False, _dof_text(dof, types),
                     f"all {rel.shape[0]} probed states near a singularity", math.inf, thr.span_tol,
                     "nothing to judge", figures)
    med_w, med_s = float(np.median(weakest[judged])), float(np.median(strongest[judged]))
    ok = med_w > thr.span_tol and med_s <= thr.span_tol
    agree = float(np.mean(observed[judged] == dof[judged]))
    values, counts = np.unique(observed[judged], return_counts=True)
    obs_text = "dimension " + "/".join(f"{int(v)}" for v in values)
    skipped = rel.shape[0] - judged.size
    where = f"{judged.size} probed states" + (f", {skipped} near-singular skipped" if skipped else "")
    dims = {str(int(v)): int(c) for v, c in zip(values, counts, strict=True)}
    figures.update({"rho_d": med_w, "rho_d1": med_s, "agreement": agree, "observed_dimensions": dims})
    return Check("span", ok, _dof_text(dof[judged], [types[i] for i in judged]),
                 f"{obs_text} (agrees at {100 * agree:.0f}% of {where})", med_s, thr.span_tol,
                 f"median rho_d {med_w:.3f} > {thr.span_tol:g} >= rho_d+1 {med_s:.2e}" if ok else
                 f"median rho_d {med_w:.3f}, rho_d+1 {med_s:.2e} vs {thr.span_tol:g}", figures)


def work_check(pred: Prediction, obs: Observation, thr: Thresholds) -> Check:
    """(c): no predicted constraint wrench does work on the observed platform twist."""
    sc = obs.scale
    floor = obs.speed_floor
    t = sc.twists(obs.samples.centre_twists)
    w = sc.wrenches(pred.wrenches)  # (K, m, 6)
    valid = np.arange(w.shape[1])[None, :] < pred.n_wrenches[:, None]
    norms = np.linalg.norm(w, axis=2)
    speed = np.maximum(np.linalg.norm(t, axis=1), max(floor, 1e-300))
    power = np.abs(np.einsum("kmi,ki->km", w, t)) / (np.where(norms > 0, norms, 1.0) * speed[:, None])
    power = np.where(valid, power, 0.0)
    worst = power.max(axis=1) if power.shape[1] else np.zeros(power.shape[0])
    rms = float(np.sqrt(np.mean(worst**2))) if worst.size else 0.0
    n = int(np.median(pred.n_wrenches)) if pred.n_wrenches.size else 0
    return Check("work", rms <= thr.work_tol, f"{n} constraint wrenches do no work",
                 f"relative power {rms:.2e} (RMS), {float(worst.max()) if worst.size else 0.0:.2e} (max)",
                 rms, thr.work_tol,
                 f"RMS |w o t| / (|w||t|) {rms:.2e} {'<=' if rms <= thr.work_tol else '>'} {thr.work_tol:g}",
                 {"rms": rms, "max": float(worst.max()) if worst.size else 0.0, "wrenches": n})


def closure_check(obs: Observation, thr: Thresholds) -> Check:
    """(d): the simulation stayed fit for the comparison."""
    L = obs.scale.length
    gap = float(np.nanmax(obs.samples.gap)) if obs.samples.gap.size else 0.0
    angle = float(np.nanmax(obs.samples.gap_angle)) if obs.samples.gap_angle.size else 0.0
    finite = obs.runs.finite
    warns = obs.runs.warnings
    conv = float(np.mean(obs.converged)) if obs.converged.size else 1.0
    ok = finite and not warns and gap <= thr.gap_tol * L and bool(np.all(obs.converged))
    problems = []
    if not finite:
        problems.append("non-finite state")
    if warns:
        problems.append("MuJoCo warnings " + ", ".join(f"{k} x{v}" for k, v in warns.items()))
    if gap > thr.gap_tol * L:
        problems.append(f"loop gap {gap:.2e} m > {thr.gap_tol:g} L")
    if conv < 1.0:
        problems.append(f"{100 * (1 - conv):.0f}% of the states do not project onto closed configurations")
    return Check("closure", ok, "loops closed", f"largest gap {gap:.2e} m, {angle:.2e} rad; "
                 f"{100 * conv:.0f}% projected", gap / L, thr.gap_tol,
                 "; ".join(problems) if problems else f"gap {gap / L:.1e} L <= {thr.gap_tol:g} L",
                 {"gap": gap, "gap_angle": angle, "projected": conv, "finite": finite,
                  "warnings": dict(warns),
                  "projection": float(np.max(obs.projection)) if obs.projection.size else 0.0})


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
    res = mechanism.close(trial, tol=1e-12, max_iter=30)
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


def finite_check(obs: Observation, thr: Thresholds) -> Check | None:
    """(e): full-cycle, first-order or no mobility, predicted (:func:`mobility_kind`) and observed (how far
    the simulated states lie from closed configurations, against their loop gaps: near for full-cycle
    motion and for a rigid mechanism's compliance, far for motion along first-order freedoms).
    ``None`` for open chains."""
    if obs.mobility == "open":
        return None
    L = obs.scale.length
    kind, err = obs.mobility, obs.closure_after_step
    gap = obs.samples.gap / L + obs.samples.gap_angle
    ratio = obs.projection / np.maximum(gap, 1e-12)
    ratio = np.where(np.isfinite(ratio), ratio, np.inf)
    med = float(np.median(ratio)) if ratio.size else 0.0
    observed = med <= thr.finite_ratio
    pred_text = {"full-cycle": "full-cycle mobility",
                 "rigid": f"rigid (closure error {err:.1e} after an actuator step)",
                 "first-order": f"first-order mobility only (closure error {err:.1e} after an actuator step)",
                 }[kind]
    obs_text = (f"states on closed configurations (projection/gap {med:.3g})" if observed else
                f"states off every closed configuration (projection/gap {med:.3g})")
    return Check("finite", (kind != "first-order") == observed, pred_text, obs_text, med, thr.finite_ratio,
                 f"median projection/gap {med:.3g} {'<=' if observed else '>'} {thr.finite_ratio:g}",
                 {"mobility": kind, "closure_error_after_step": err, "median_ratio": med,
                  "max_projection": float(np.max(obs.projection)) if obs.projection.size else 0.0})


def compare(prediction: Prediction, observation: Observation, thresholds: Thresholds | None = None
            ) -> tuple[Check, ...]:
    """Checks (a)-(e) of the module docstring (the end-effector freedom check too, for a hybrid)."""
    thr = thresholds or Thresholds()
    checks = [freedom_check(prediction, observation, thr), span_check(prediction, observation, thr),
              work_check(prediction, observation, thr)]
    if observation.mechanism.carried:
        checks.append(freedom_check(prediction, observation, thr, end_effector=True))
    checks.append(closure_check(observation, thr))
    fin = finite_check(observation, thr)
    if fin is not None:
        checks.append(fin)
    return tuple(_undecided(c, observation) for c in checks)


#: Checks that judge the simulated motion (undecided on a run too short to show any).
MOTION_CHECKS = ("freedoms", "span", "work", "ee-free", "finite")


def _undecided(check: Check, obs: Observation) -> Check:
    """``check`` marked undecided when the run gave it nothing to judge: no full window (the run is shorter
    than the excitation's ``window``) for the motion checks, no probed state or only near-singular ones
    for the span."""
    ex = obs.excitation
    reason = ""
    if check.name in MOTION_CHECKS and (ex.seconds < ex.window or obs.samples.q.shape[0] == 0):
        reason = f"run of {ex.seconds:g} s shorter than one window of {ex.window:g} s"
    elif check.name == "span" and not check.passed and math.isinf(check.value):
        probed = obs.probes.responses.shape[0]
        reason = (f"no state was probed: runs shorter than {ex.probe_every:g} s" if probed == 0
                  else "every probed state near a singularity")
    if not reason:
        return check
    return replace(check, passed=False, decided=False, detail=f"inconclusive: {reason}")


# ---- one validation ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Validation:
    """The validation of one mechanism: its ``name``, the ``checks`` and the run's figures."""

    name: str
    checks: tuple[Check, ...]
    observation: Observation = field(repr=False)
    prediction: Prediction = field(repr=False)
    seconds: dict[str, float] = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        """Every check agrees."""
        return all(c.passed for c in self.checks)

    @property
    def verdict(self) -> str:
        """"agrees" (every check passes), "DISAGREES" (a decided check fails) or "INCONCLUSIVE" (the decided
        checks pass, but the run was too short for some: :attr:`Check.decided`)."""
        if any(c.decided and not c.passed for c in self.checks):
            return "DISAGREES"
        return "agrees" if self.passed else "INCONCLUSIVE"

    def check(self, name: str) -> Check:
        """The check called ``name``."""
        for c in self.checks:
            if c.name == name:
                return c
        raise ValueError(f"name: no check {name!r} (checks: {', '.join(c.name for c in self.checks)})")

    def report(self) -> str:
        """Each check, prediction against simulation, with figures."""
        obs = self.observation
        ex = obs.excitation
        steps = obs.runs.steps * len(ex.seeds)
        head = (f"{self.name}: {self.verdict} — {len(ex.seeds)} seed(s) x "
                f"{ex.seconds:g} s ({steps} steps), {obs.samples.q.shape[0]} windows, "
                f"L = {obs.scale.length:.3g} m")
        return "\n".join([head, *(c.line() for c in self.checks)])

    def to_dict(self) -> dict[str, Any]:
        """The figures as plain data (JSON-ready)."""
        ex = self.observation.excitation
        return {"name": self.name, "passed": self.passed, "verdict": self.verdict,
                "excitation": {"seconds": ex.seconds, "seeds": list(ex.seeds),
                               "acceleration": ex.acceleration, "window": ex.window, "every": ex.every,
                               "gravity": ex.gravity},
                "length_scale": self.observation.scale.length,
                "checks": [{"name": c.name, "passed": c.passed, "predicted": c.predicted,
                            "observed": c.observed, "value": c.value, "threshold": c.threshold,
                            "detail": c.detail, "figures": c.figures, "decided": c.decided}
                           for c in self.checks],
                "seconds": dict(self.seconds)}


def summary_table(results: list[Validation] | tuple[Validation, ...]) -> str:
    """One row of figures per validation: predicted DOF, observed dimension, (a) residual, (b) ``ρ_d`` and
    ``ρ_{d+1}``, (c) power, (d) gap / L, (e) projection / gap, the other checks, and the verdict."""
    head = (f"{'model':<20} {'DOF':>4} {'obs':>4} {'(a) resid':>9} {'(b) rho_d':>9} {'rho_d+1':>8} "
            f"{'(c) work':>8} {'gap/L':>7} {'proj/gap':>8}  {'other':<20} result")
    lines = [head, "-" * len(head)]
    for r in results:
        c = {x.name: x for x in r.checks}
        span = c["span"].figures
        dof = int(np.median(r.prediction.dof)) if r.prediction.dof.size else -1
        dims = span.get("observed_dimensions", {})
        obs = max(dims, key=lambda k: dims[k]) if dims else "-"
        fin = f"{c['finite'].value:8.3g}" if "finite" in c else f"{'-':>8}"
        others = [x for x in r.checks if x.name not in ("freedoms", "span", "work", "closure", "finite")]
        other = ",".join(f"{x.name}:{('ok' if x.passed else 'FAIL') if x.decided else 'n/a'}"
                         for x in others) or "-"
        rho_d, rho_d1 = span.get("rho_d", math.nan), span.get("rho_d1", math.nan)
        lines.append(f"{r.name:<20} {dof:>4} {obs:>4} {c['freedoms'].value:9.2e} {rho_d:9.3f} {rho_d1:8.1e} "
                     f"{c['work'].value:8.1e} {c['closure'].value:7.1e} {fin}  {other:<20} "
                     f"{r.verdict}")
    return "\n".join(lines)


def validate(target: Mechanism | SimMechanism, excitation: Excitation | None = None, *,
             thresholds: Thresholds | None = None, name: str | None = None) -> Validation:
    """Validate the screw analysis of ``target`` (a mechanism, built with :func:`storm_sim.build_sim`, or an
    already built simulation) against MuJoCo: :func:`observe`, :func:`predict`, :func:`compare`."""
    t0 = time.perf_counter()
    sim = target if isinstance(target, SimMechanism) else build_sim(_mechanism(target))
    t1 = time.perf_counter()
    thr = thresholds or Thresholds()
    obs = observe(sim, excitation, finite_step=thr.finite_step)
    t2 = time.perf_counter()
    pred = predict(obs)
    checks = compare(pred, obs, thr)
    mech = sim.mechanism
    if mech.cables and mech.topology == "serial":
        from storm_sim.validation._cable_sim import cable_checks

        checks = (*checks, *cable_checks(sim, seed=obs.excitation.seeds[0]))
    t3 = time.perf_counter()
    seconds = {"build": t1 - t0, **obs.seconds, "analysis": t3 - t2, "total": t3 - t0}
    return Validation(name or sim.mechanism.name or "mechanism", checks, obs, pred, seconds)


def open_target(target: str, *, tip: str | None = None, base: str | None = None,
                package_paths: Iterable[str | os.PathLike[str]] = (),
                allow_outside: bool = False) -> Mechanism | SimMechanism:
    """What ``storm validate NAME|FILE`` validates: a registered model or a file's mechanism
    (:func:`storm_sim.load`, any format; ``tip`` / ``base`` pick a chain of a tree; ``package_paths`` and
    ``allow_outside`` say where its meshes may be read); a URDF, SDF or MJCF robot is simulated with its
    own link masses, inertias, joint damping (and MJCF armature),
    :func:`storm_sim.model._file_dynamics.simulate_file`."""
    from pathlib import Path

    from storm_core import open_mechanism
    from storm_core.io._files import registered_names
    from storm_sim.model._file_dynamics import simulate_file
    from storm_sim.model._load import load

    paths = tuple(package_paths)
    if target in registered_names() or not Path(target).is_file():
        if tip is not None or base is not None:
            flag = "--tip" if tip is not None else "--base"
            raise ValueError(f"{flag}: {target!r} is not a file with a tree to pick a chain from")
        return open_mechanism(target, package_paths=paths, allow_outside=allow_outside)
    imported = load(target, tip=tip, base=base, package_paths=paths, allow_outside=allow_outside)
    if imported.format in ("urdf", "sdf", "mjcf"):
        return simulate_file(imported.mechanism, target, imported.format, imported.links,
                             package_paths=paths, allow_outside=allow_outside)
    return imported.mechanism


def _mechanism(target: object) -> Mechanism:
    if not isinstance(target, Mechanism):
        raise ValueError(f"target: expected a storm_core Mechanism or a SimMechanism, "
                         f"got {type(target).__name__}")
    return target


__all__ = ["Check", "FINITE_RATIO", "FREEDOM_TOL", "GAP_TOL", "MOTION_CHECKS", "NEAR_SINGULAR", "Observation",
           "Prediction",
           "SPAN_TOL", "Thresholds", "Validation", "WORK_TOL", "compare", "full_cycle", "mobility_kind",
           "observe", "open_target", "predict", "summary_table", "validate"]
