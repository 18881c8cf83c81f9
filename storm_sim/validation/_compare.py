"""The checks (a)-(e) of a validation: the prediction against the observation (:func:`compare`; see
:mod:`storm_sim.validation._validation` for what each check compares and when it passes).
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
import numpy.typing as npt

from storm_sim.validation._check import Check, Thresholds
from storm_sim.validation._observation import Observation
from storm_sim.validation._prediction import Prediction, _span_basis

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]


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


__all__ = ["MOTION_CHECKS", "closure_check", "compare", "finite_check", "freedom_check", "span_check",
           "work_check"]
