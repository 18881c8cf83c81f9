"""Issue 16: an environment step against the bare MuJoCo loop, with and without the screw information.

Usage: ``python bench/bench_envs.py [--quick]`` from the repository root (``--quick``: fewer rounds and
models). For each environment (``storm/Mechanism-v0`` on the library's parallel mechanisms, the cable chain,
``storm/Deployment-v0``, ``storm/CableHold-v0``; made with ``gymnasium.make``, so with its wrappers) it
measures, in the same run and interleaved round by round:

* ``bare``: the bare loop, ``frame_skip`` calls of ``mujoco.mj_step`` on the environment's own model and
  a copy of its data (the baseline);
* ``plain``: ``env.step`` with ``analysis=False`` (observation, reward, no screw information);
* ``screw``: ``env.step`` with the screw information at every step (``analysis_every=1``: DOF, motion
  type, freedoms, twist residual and margins from MuJoCo's joint screws; a cable chain's force-closure
  margin in ``storm/CableHold-v1``);
* ``screw/k``: the same every ``K`` steps (``analysis_every=K``; the residual still at every step).

Prints µs per step, steps per second, the ratio ``plain / bare`` (target <= 2) and the screw information's
cost ``screw − plain`` and ``screw/k − plain`` in µs per step (target <= 100 µs on the parallel mechanisms),
PASS/FAIL for each of the three, and the load average. Times are wall times with the BLAS/OpenMP thread
counts set to 1: the best of many rounds, each a batch of ``STEPS`` steps of every variant in turn from the
same seeded state (resets between batches are not timed). Exit status 0 whatever the figures (a benchmark,
not a test).
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"  # one core: set before numpy is imported
os.environ.setdefault("MUJOCO_GL", "egl")

import argparse  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from typing import Any  # noqa: E402

import gymnasium as gym  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import storm_envs  # noqa: E402, F401  (registers the ids)

#: (label, environment id, arguments, judged against the 0.1 ms target: a parallel mechanism)
CASES: tuple[tuple[str, str, dict[str, Any], bool], ...] = (
    ("3-rps", "storm/Mechanism-v0", {"model": "3-rps"}, True),
    ("3-upu", "storm/Mechanism-v0", {"model": "3-upu"}, True),
    ("delta", "storm/Mechanism-v0", {"model": "delta"}, True),
    ("gough-stewart", "storm/Mechanism-v0", {"model": "gough-stewart"}, True),
    ("exechon", "storm/Mechanism-v0", {"model": "exechon"}, True),
    ("four-bar", "storm/Mechanism-v0", {"model": "four-bar"}, True),
    ("deployment", "storm/Deployment-v0", {}, True),
    ("cable-hold", "storm/CableHold-v0", {}, False),
)
QUICK = ("3-rps", "deployment", "cable-hold")
STEPS = 20  # steps per timed batch
EVERY = 5  # the "every k steps" variant
RATIO_TARGET = 2.0
SCREW_TARGET = 100e-6  # seconds per step added by the screw information


def batch(env: Any, actions: np.ndarray, seed: int) -> Callable[[], float]:
    """A timed batch: reset (untimed), then ``len(actions)`` steps; returns seconds per step."""
    def run() -> float:
        env.reset(seed=seed)
        done = 0
        t = time.perf_counter()
        for a in actions:
            _, _, terminated, truncated, _ = env.step(a)
            done += 1
            if terminated or truncated:  # the episode ended: time the steps it had
                break
        return (time.perf_counter() - t) / done
    return run


def bare(env: Any, seed: int) -> Callable[[], float]:
    """The bare loop on the environment's model: ``frame_skip`` ``mj_step`` per step, ``STEPS`` steps."""
    u = env.unwrapped
    model = u.model
    data = mujoco.MjData(model)

    def run() -> float:
        u.reset(seed=seed)
        mujoco.mj_copyData(data, model, u.data)
        t = time.perf_counter()
        for _ in range(STEPS):
            for _ in range(u.frame_skip):
                mujoco.mj_step(model, data)
        return (time.perf_counter() - t) / STEPS
    return run


def bench_case(env_id: str, kwargs: dict[str, Any], rounds: int) -> dict[str, float]:
    envs = {
        "plain": gym.make(env_id, analysis=False, **kwargs),
        "screw": gym.make(env_id, **kwargs),
        "every": gym.make(env_id, analysis_every=EVERY, **kwargs),
    }
    space = envs["plain"].action_space
    space.seed(0)
    actions = np.array([space.sample() for _ in range(STEPS)])
    calls = {"bare": bare(envs["plain"], 0)}
    calls.update({k: batch(e, actions, 0) for k, e in envs.items()})
    best = {k: np.inf for k in calls}
    for f in calls.values():
        f()  # warm-up
    for _ in range(rounds):
        for k, f in calls.items():
            best[k] = min(best[k], f())
    for e in envs.values():
        e.close()
    return best


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer rounds and models (smoke run)")
    args = parser.parse_args(argv)
    rounds = 3 if args.quick else 30
    cases = [c for c in CASES if not args.quick or c[0] in QUICK]
    print(f"bench_envs: {STEPS} steps per batch, best of {rounds} rounds, frame_skip 20, "
          f"load average {os.getloadavg()[0]:.2f}")
    print(f"{'env':<14} {'bare':>9} {'plain':>9} {'screw':>9} {'screw/' + str(EVERY):>9} {'steps/s':>9} "
          f"{'ratio':>6} {'+screw':>9} {'+screw/' + str(EVERY):>10}  target")
    for label, env_id, kwargs, judged in cases:
        t = bench_case(env_id, kwargs, rounds)
        ratio = t["plain"] / t["bare"]
        extra, extra_k = t["screw"] - t["plain"], t["every"] - t["plain"]
        def verdict(ok: bool) -> str:
            return "PASS" if ok else "FAIL"

        mark = verdict(ratio <= RATIO_TARGET)  # plain vs bare, then the screw information each / k steps
        mark += f" {verdict(extra <= SCREW_TARGET)} {verdict(extra_k <= SCREW_TARGET)}" if judged else " - -"
        print(f"{label:<14} {t['bare'] * 1e6:7.0f} µs {t['plain'] * 1e6:6.0f} µs {t['screw'] * 1e6:6.0f} µs "
              f"{t['every'] * 1e6:6.0f} µs {1.0 / t['plain']:9.0f} {ratio:5.2f}x {extra * 1e6:6.0f} µs "
              f"{extra_k * 1e6:7.0f} µs  {mark}")
    print("target column: plain <= 2x bare; +screw <= 100 µs; +screw/k <= 100 µs (- where not judged)")
    print(f"targets: plain <= {RATIO_TARGET:g}x bare; the screw information adds <= "
          f"{SCREW_TARGET * 1e6:.0f} µs per step on the parallel mechanisms; "
          f"load average now {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
