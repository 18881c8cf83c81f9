"""Validation by simulation (issue 4, "Mobility"): the screw analysis against what MuJoCo does.

Each library model (or any mechanism) is built as a MuJoCo model (:func:`storm_sim.build_sim`) and
shaken (:mod:`storm_sim.validation._motion`: random servo set points and random whitened platform wrenches
through ``data.xfrc_applied``, several seeds, gravity on). Along every run, windows are read out every
``every`` seconds: the platform twist and the mechanism coordinates at the window's centre. The
coordinates are projected onto the nearest closed configuration (:meth:`storm_core.Mechanism.close`
with nothing held; the simulated loops close only to the solver's tolerance) and the mechanism is
analysed there, all windows in one batch (the batched analysis of :mod:`storm_core.analysis._analysis`). The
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
    (:func:`storm_sim.validation._probe.probe`):
    seven branches of ``n = 10`` steps, actuators relaxed, gravity, Coriolis and damping of the state
    compensated, one unpushed and six pushed by computed joint forces ``(M + D t) a`` whose joint
    accelerations ``a`` give the platform the acceleration ``acceleration · L`` along each scaled direction
    (through the platform Jacobian on the motions the loops allow: the excitation reaches every direction
    the simulated model can move in equally, whatever its masses and damping,
    :func:`storm_sim.validation._probe.probe_forces`); the differences of the final twists are the observed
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
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from storm_core import Mechanism
from storm_sim.model._mjcf import SimMechanism, build_sim
from storm_sim.validation._cable_sim import cable_checks
from storm_sim.validation._check import Check, Thresholds
from storm_sim.validation._compare import compare
from storm_sim.validation._motion import Excitation
from storm_sim.validation._observation import Observation, observe
from storm_sim.validation._prediction import Prediction


def predict(observation: Observation) -> Prediction:
    """The analysis at the observation's closed configurations (batched)."""
    return Prediction.of(observation.mechanism, observation.q)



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

    from storm_core import load as load_core
    from storm_core.io import registered_names
    from storm_sim.model._file_dynamics import simulate_file
    from storm_sim.model._load import load

    paths = tuple(package_paths)
    if target in registered_names() or not Path(target).is_file():
        if tip is not None or base is not None:
            flag = "--tip" if tip is not None else "--base"
            raise ValueError(f"{flag}: {target!r} is not a file with a tree to pick a chain from")
        return load_core(target, package_paths=paths, allow_outside=allow_outside)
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


__all__ = ["Validation", "open_target", "predict", "summary_table", "validate"]
