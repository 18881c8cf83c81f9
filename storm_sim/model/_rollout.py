"""Random-actuation rollouts of a simulated mechanism: piecewise-linear random set points, every loop-closure
gap measured at every step (issue 4: the loops stay closed under random actuation)."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from storm_sim.model._gaps import warning_counts
from storm_sim.model._settings import FloatArray
from storm_sim.model._sim import SimMechanism


@dataclass(frozen=True)
class Rollout:
    """A simulated run under random actuation (:func:`random_rollout`): ``steps`` of the model's time
    step (``duration`` s simulated), per loop-closing equality (``closures``) the largest gap
    ``max_distance (n,)`` (m) and ``max_angle (n,)`` (rad) over the run, MuJoCo's non-zero
    ``warnings`` counters and whether the state stayed ``finite``."""

    steps: int
    duration: float
    closures: tuple[str, ...]
    max_distance: FloatArray
    max_angle: FloatArray
    warnings: dict[str, int]
    finite: bool

    @property
    def worst_distance(self) -> float:
        return float(self.max_distance.max()) if self.max_distance.size else 0.0

    @property
    def worst_angle(self) -> float:
        return float(self.max_angle.max()) if self.max_angle.size else 0.0


def random_controls(model: mujoco.MjModel, steps: int, start: npt.ArrayLike, *, seed: int = 0,
                    hold: float = 0.25) -> FloatArray:
    """``(steps, nu)`` controls: piecewise linear from ``start`` through points drawn uniformly in each
    actuator's ``ctrlrange`` every ``hold`` seconds (so servos see ramps, not steps)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed: must be a non-negative integer (of the random actuation), got {seed!r}")
    rng = np.random.default_rng(seed)
    lo, hi = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
    every = max(1, int(round(hold / model.opt.timestep)))
    n_knots = steps // every + 2
    knots = rng.uniform(lo, hi, size=(n_knots, model.nu))
    knots[0] = np.clip(np.asarray(start, dtype=float), lo, hi)
    t = np.arange(steps) / every
    k = np.floor(t).astype(np.int64)
    frac = (t - k)[:, None]
    out: FloatArray = (1.0 - frac) * knots[k] + frac * knots[k + 1]
    return out


def random_rollout(sim: SimMechanism, duration: float = 5.0, *, seed: int = 0, hold: float = 0.25,
                   q: npt.ArrayLike | None = None, chunk: int = 500) -> Rollout:
    """Step ``sim`` for ``duration`` simulated seconds from the assembled configuration (or ``q``) under
    random actuation (:func:`random_controls`), measuring every loop-closure gap at every step."""
    model = sim.model
    data = sim.make_data(q)
    steps = int(round(duration / model.opt.timestep))
    ctrl = random_controls(model, steps, data.ctrl, seed=seed, hold=hold)
    probe = sim._gaps
    n = len(probe.names)
    max_d, max_a = np.zeros(n), np.zeros(n)
    xpos = np.zeros((chunk, model.nbody, 3))
    xmat = np.zeros((chunk, model.nbody, 9))
    xquat = np.zeros((chunk, model.nbody, 4))
    finite = True
    i = 0
    while i < steps:
        m = min(chunk, steps - i)
        for k in range(m):
            data.ctrl[:] = ctrl[i + k]
            mujoco.mj_step(model, data)
            xpos[k] = data.xpos
            xmat[k] = data.xmat
            xquat[k] = data.xquat
        i += m
        if n:
            dist, ang = probe.measure(xpos[:m], xmat[:m], xquat[:m])
            max_d = np.maximum(max_d, dist.max(axis=0))
            max_a = np.maximum(max_a, ang.max(axis=0))
        if not (np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))):
            finite = False
            break
    return Rollout(i, i * float(model.opt.timestep), probe.names, max_d, max_a, warning_counts(data), finite)

