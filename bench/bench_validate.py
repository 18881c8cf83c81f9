"""Cost of validation by simulation against bare stepping, per library model, in one run.

Usage: ``python bench/bench_validate.py [--quick] [--seconds S] [--seeds K] [--repeat R]`` from the
repository root (``PYTHONPATH=.``). For each registered model: the mobility validation
(:func:`storm_sim.validation._observation.observe`, ``predict``, ``compare``: the runs with their readouts,
the probes,
the closure projection and the batched analysis) against *bare* ``mj_step`` — a Python loop stepping
``sim.model`` through the very same control sequence (actuator commands and ``xfrc_applied``), from the
same keyframe, which reproduces the validation's trajectory (checked: the last state agrees). Also shown:
the same controls through ``mujoco.rollout`` without any readout. Times are the best of ``--repeat`` runs
(wall clock); steps/s count the main runs' steps (seeds x seconds / timestep). The cable checks of
``storm validate`` (separate short runs) are timed on their own and not in the ratio.

Target: validation at most 1.5x bare ``mj_step`` on every model (exit 1 otherwise; ``--quick`` only
smoke-tests, exit 0).
"""

from __future__ import annotations

import argparse
import sys
import time

import mujoco
import numpy as np
from mujoco import rollout

from storm_core import library_names
from storm_core.library import load_mechanism
from storm_sim.model import SimMechanism, build_sim
from storm_sim.validation import Excitation, Observation, compare, observe, predict
from storm_sim.validation._motion import _CTRL_XFRC, _FULL

TARGET = 1.5


def bare_steps(sim: SimMechanism, controls: np.ndarray) -> tuple[float, np.ndarray]:
    """Seconds to step ``sim.model`` through ``controls (R, T, nu + 6 nbody)`` in a Python loop, and the
    ``qpos`` before the last step of each run."""
    model = sim.model
    data = mujoco.MjData(model)
    nu = model.nu
    last = np.zeros((controls.shape[0], model.nq))
    t0 = time.perf_counter()
    for r in range(controls.shape[0]):
        mujoco.mj_resetDataKeyframe(model, data, 0)
        mujoco.mj_forward(model, data)
        run = controls[r]
        xfrc = run[:, nu:].reshape(run.shape[0], model.nbody, 6)
        for t in range(run.shape[0]):
            data.ctrl[:] = run[t, :nu]
            data.xfrc_applied[:] = xfrc[t]
            if t == run.shape[0] - 1:
                last[r] = data.qpos
            mujoco.mj_step(model, data)
    return time.perf_counter() - t0, last


def bare_rollout(sim: SimMechanism, controls: np.ndarray) -> float:
    """Seconds for ``mujoco.rollout`` of the same controls on ``sim.model`` (no readout)."""
    model = sim.model
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    state = np.zeros(mujoco.mj_stateSize(model, _FULL))
    mujoco.mj_getState(model, data, state, _FULL)
    t0 = time.perf_counter()
    rollout.rollout(model, data, np.tile(state, (controls.shape[0], 1)), controls, control_spec=_CTRL_XFRC)
    return time.perf_counter() - t0


def validation(sim: SimMechanism, ex: Excitation) -> tuple[float, Observation, bool]:
    t0 = time.perf_counter()
    obs = observe(sim, ex)
    checks = compare(predict(obs), obs)
    return time.perf_counter() - t0, obs, all(c.passed for c in checks)


def cable_time(sim: SimMechanism) -> float:
    from storm_sim.validation import cable_checks

    t0 = time.perf_counter()
    cable_checks(sim)
    return time.perf_counter() - t0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="two models, 0.5 s, one seed, one repeat")
    parser.add_argument("--seconds", type=float, default=2.0)
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    names = ("four-bar", "3-rps") if args.quick else library_names()
    seconds, seeds, repeat = (0.5, 1, 1) if args.quick else (args.seconds, args.seeds, args.repeat)
    ex = Excitation(seconds=seconds, seeds=tuple(range(seeds)))
    print(f"validation vs bare mj_step, {seeds} seed(s) x {seconds:g} s per model, best of {repeat}")
    w = max(len(n) for n in names)
    head = (f"{'model':<{w}} {'steps':>6} {'bare steps/s':>12} {'rollout/s':>10} {'valid. steps/s':>14} "
            f"{'ratio':>6} {'same traj.':>10} {'cables s':>8}  result")
    print(head)
    print("-" * len(head))
    worst = 0.0
    for name in names:
        sim = build_sim(load_mechanism(name))
        validation(sim, ex)  # warm-up (imports, caches)
        t_val, obs, agrees = min((validation(sim, ex) for _ in range(repeat)), key=lambda x: x[0])
        controls = obs.runs.controls
        t_bare, last = min((bare_steps(sim, controls) for _ in range(repeat)), key=lambda x: x[0])
        t_roll = min(bare_rollout(sim, controls) for _ in range(repeat))
        same = float(np.max(np.abs(last - obs.runs.qpos[:, -1])))
        steps = controls.shape[0] * controls.shape[1]
        ratio = t_val / t_bare
        worst = max(worst, ratio)
        cables = f"{cable_time(sim):8.2f}" if sim.mechanism.cables else f"{'-':>8}"
        verdict = ("PASS" if ratio <= TARGET else "FAIL") + ("" if agrees else " (validation disagrees)")
        print(f"{name:<{w}} {steps:>6} {steps / t_bare:12,.0f} {steps / t_roll:10,.0f} "
              f"{steps / t_val:14,.0f} {ratio:5.2f}x {same:10.1e} {cables}  {verdict}", flush=True)
    print(f"worst ratio {worst:.2f}x (target <= {TARGET}x)")
    if args.quick:
        return 0
    return 0 if worst <= TARGET else 1


if __name__ == "__main__":
    sys.exit(main())
