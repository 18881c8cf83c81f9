"""The page's simulated motions, computed away from the browser: the MuJoCo validation's excitation from
the page's widgets (:func:`page_excitation`), its own run as mechanism configurations to replay
(:func:`validation_frames`) with its verdict per check (:func:`validation_markdown`), and a path of the
actuated coordinates along the predicted platform freedoms (:func:`freedom_path`: a first-order motion of
the closed loops, continued with :meth:`storm_core.Mechanism.close` at every frame)."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

#: Fraction of each slider's range the freedom animation travels either side of the start.
FREEDOM_FRACTION = 0.25
#: The page's validation runs at most this many simulated seconds each and this many runs (a video is
#: rendered of the first: the page waits for it).
MAX_RUN_SECONDS = 30.0
MAX_RUNS = 8


def page_excitation(seconds: float, seed: float, runs: float) -> Any:
    """The :class:`storm_sim.validation.Excitation` of the page's widgets: ``runs`` runs of ``seconds``
    simulated seconds each, seeds ``seed, seed + 1, ...``; a ``ValueError`` naming the widget otherwise."""
    from storm_sim.validation import Excitation

    s = float(seconds)
    if not (math.isfinite(s) and 0.0 < s <= MAX_RUN_SECONDS):
        raise ValueError(f"validation: run length: expected seconds in (0, {MAX_RUN_SECONDS:g}], "
                         f"got {seconds!r}")
    first, count = float(seed), float(runs)
    if not (math.isfinite(first) and first.is_integer() and first >= 0):
        raise ValueError(f"validation: excitation seed: expected an integer >= 0, got {seed!r}")
    if not (math.isfinite(count) and count.is_integer() and 1 <= count <= MAX_RUNS):
        raise ValueError(f"validation: runs: expected an integer in 1..{MAX_RUNS}, got {runs!r}")
    return Excitation(seconds=s, seeds=tuple(range(int(first), int(first) + int(count))))


def validation_frames(validation: Any, fps: float) -> FloatArray:
    """``(n_frames, nq)``: the mechanism coordinates of the validation's first simulated run (the seed
    :attr:`Excitation.seeds` ``[0]``, recorded by :func:`storm_sim.validation.simulate` from the assembled
    keyframe), sampled at ``fps`` frames per simulated second; read from each recorded MuJoCo state by
    :meth:`SimMechanism.coordinates` (spherical angles nearest the previous frame's)."""
    obs = validation.observation
    sim, runs = obs.sim, obs.runs
    qpos = np.asarray(runs.qpos[0], dtype=float)
    if qpos.shape[1] != sim.model.nq:
        raise ValueError(f"validation run: {qpos.shape[1]} MuJoCo coordinates, the model has {sim.model.nq}")
    finite = np.flatnonzero(np.all(np.isfinite(qpos), axis=1))
    last = int(finite[-1]) if finite.size == qpos.shape[0] else max(0, int(finite.size) - 1)
    every = max(1, int(round(1.0 / (float(fps) * runs.timestep))))
    data = sim.make_data()
    frames: list[FloatArray] = []
    hint = np.asarray(sim.q0, dtype=float)
    for step in range(0, last + 1, every):
        data.qpos[:] = qpos[step]
        mujoco.mj_kinematics(sim.model, data)
        hint = sim.coordinates(data, hint)
        frames.append(hint)
    return np.array(frames, dtype=float).reshape(-1, sim.mechanism.nq)


def validation_markdown(validation: Any) -> str:
    """The validation's verdict and one line per check: passed / FAIL / not decided, prediction against
    simulation, the figure against its threshold."""
    ex = validation.observation.excitation
    dt = float(validation.observation.runs.timestep)
    seeds = ", ".join(str(k) for k in ex.seeds)
    lines = [f"**validation: {validation.verdict}** ({len(ex.seeds)} run(s), seed(s) {seeds}, "
             f"{ex.seconds:g} s = {round(ex.seconds / dt)} steps of {1e3 * dt:g} ms each)", ""]
    for c in validation.checks:
        mark = ("pass" if c.passed else "FAIL") if c.decided else "not decided"
        lines.append(f"- **{mark}** {c.name}: predicted {c.predicted}; observed {c.observed} "
                     f"({c.value:.3g} vs {c.threshold:.3g})")
    return "\n".join(lines)


def freedom_direction(mechanism: Any, q: npt.ArrayLike) -> FloatArray:
    """``(n_act,)``: the actuated joint rates of one first-order motion of the closed loops at ``q`` that
    uses every freedom (the sum of the basis of :func:`storm_sim.render.instantaneous_motion`, whose rows
    give the platform its predicted freedom twists), largest entry 1; zeros when nothing moves."""
    from storm_sim.render import instantaneous_motion

    act = mechanism.actuated_indices
    basis = instantaneous_motion(mechanism, q)
    if basis.shape[0] == 0 or act.size == 0:
        return np.zeros(act.size)
    rates = basis[:, act].sum(axis=0)
    big = float(np.abs(rates).max())
    if big < 1e-9:  # the freedoms cancel in the sum: the first one alone
        rates = basis[0, act]
        big = float(np.abs(rates).max())
    out: FloatArray = rates / big if big > 1e-9 else np.zeros(act.size)
    return out


def freedom_path(design: Any, q: npt.ArrayLike, frames: int,
                 fraction: float = FREEDOM_FRACTION) -> tuple[FloatArray, FloatArray]:
    """``(values (N, n_act), q (N, nq))``: the sliders and closed configurations of an animation along the
    platform freedoms from ``q``: the actuated joints move together along :func:`freedom_direction` up to
    ``fraction`` of the slider ranges and back, then the other way and back (about ``frames`` points in
    all); the loops closed at every point by continuation from ``q``
    (:func:`storm_sim.validation.follow_path`), each way turning back where they stop closing."""
    from storm_sim.validation import follow_path

    mech = design.mechanism
    q0 = np.asarray(q, dtype=float)
    d = freedom_direction(mech, q0)
    if not np.any(d):
        raise ValueError(f"{design.label}: no first-order motion of the actuated joints to animate")
    lo = np.array([s.lower for s in design.sliders], dtype=float)
    hi = np.array([s.upper for s in design.sliders], dtype=float)
    moving = np.abs(d) > 1e-9
    amp = fraction * float(np.min((hi - lo)[moving] / np.abs(d[moving])))
    start = q0[mech.actuated_indices]
    n = max(2, int(frames) // 4 + 1)
    values: list[FloatArray] = []
    qs: list[FloatArray] = []
    for sign in (1.0, -1.0):
        way = np.clip(start + sign * amp * np.linspace(0.0, 1.0, n)[:, None] * d, lo, hi)
        got, _, reached = follow_path(mech, way, q0)
        values += [way[:reached], way[:reached][-2::-1]]
        qs += [got[:reached], got[:reached][-2::-1]]
    out_v, out_q = np.concatenate(values), np.concatenate(qs)
    if out_v.shape[0] < 2:
        raise ValueError(f"{design.label}: the loops do not close along the freedom motion")
    return out_v, out_q
