"""Issue 10: ``build_sim`` time for mechanisms of 6, 24, 48 and 96 legs (it must grow with the legs, not their
square or cube: the servo ranges once closed the loops for every actuator, ~legs² work, and one dense
decomposition of the whole closure Jacobian per build was ~legs³).

The mechanisms are the builders of ``tests/test_large_mechanisms.py``: n UPS legs (P actuated) and Clavel's
Delta with n legs (hips actuated). For each size it prints the best of ``--runs`` calls of
``storm_sim.build_sim`` (after one warm-up call; more while they take under half a second in all), the
time per leg and its ratio to the time per leg of the smallest size, and, as the baseline of the same
run, MuJoCo compiling the model file ``build_sim`` wrote (``MjModel.from_xml_string(sim.xml)``: the least
a model of that size costs). The last line per family is
the ratio ``(time / legs at 96 legs) / (time / legs at 6 legs)``: about 1 is linear, 16 quadratic (the
target: at most 1.5).

Usage: ``python bench/bench_build_sim.py [--runs 3] [--quick] [--legs 6 24 48 96]`` (``--quick``: 3 and 6
legs, one run, no extra calls).
Exit status 0 whatever the figures (a benchmark, not a test).
"""

from __future__ import annotations

import argparse
import functools
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import mujoco  # noqa: E402
from test_large_mechanisms import n_delta, n_ups  # noqa: E402

from storm_core import Mechanism  # noqa: E402
from storm_sim import build_sim  # noqa: E402

FAMILIES: dict[str, Callable[[int], Mechanism]] = {"UPS": n_ups, "Delta": n_delta}


def _best(call: Callable[[], object], runs: int, budget: float = 0.5) -> float:
    """The best of at least ``runs`` calls (after a warm-up), more while they take under ``budget`` s in
    all: a cheap call gets as many tries as a dear one gets time, so a loaded machine's slow spells reach
    the small sizes no more than the large ones."""
    call()  # warm-up
    best = float("inf")
    count, spent = 0, 0.0
    while count < runs or (spent < budget and count < 200):
        t0 = time.perf_counter()
        call()
        took = time.perf_counter() - t0
        best, count, spent = min(best, took), count + 1, spent + took
    return best


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="3 and 6 legs, one run")
    parser.add_argument("--legs", type=int, nargs="+", default=[6, 24, 48, 96], help="leg counts, ascending")
    args = parser.parse_args(argv)
    legs = (3, 6) if args.quick else tuple(args.legs)
    runs = 1 if args.quick else max(1, args.runs)
    print(f"build_sim, best of {runs} run(s); baseline: MuJoCo compiling the model file")
    versus = f"vs {legs[0]} legs"
    print(f"{'family':8s} {'legs':>4s} {'build_sim':>10s} {'per leg':>9s} {versus:>9s} {'compile':>9s} "
          f"{'ratio':>7s}")
    for family, make in FAMILIES.items():
        per_leg: dict[int, float] = {}
        for n in legs:
            mech = make(n)
            budget = 0.0 if args.quick else 0.5
            build = _best(functools.partial(build_sim, mech), runs, budget)
            xml = build_sim(mech).xml
            compile_s = _best(functools.partial(mujoco.MjModel.from_xml_string, xml), runs, budget)
            per_leg[n] = build / n
            print(f"{family:8s} {n:4d} {1e3 * build:8.1f}ms {1e3 * build / n:7.2f}ms "
                  f"{per_leg[n] / per_leg[legs[0]]:8.2f}x {1e3 * compile_s:7.1f}ms {build / compile_s:6.1f}x")
        last = legs[-1]
        print(f"{family}: per-leg time at {last} legs / at {legs[0]} legs: "
              f"{per_leg[last] / per_leg[legs[0]]:.2f}x (linear ~1, quadratic {last / legs[0]:g})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
