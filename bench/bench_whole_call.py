"""Issue 12: the whole user call against the bare analysis, on the library's parallel and hybrid mechanisms.

Usage: ``python bench/bench_whole_call.py [--quick]`` from the repository root. For each library mechanism
whose topology is parallel or hybrid it measures, in the same run, on one core:

* ``bare``: ``analyze(m, q)`` on a mechanism built beforehand, nothing read (the results are lazy);
* ``whole``: build the mechanism (``load_mechanism(name)``), ``analyze`` it at ``q`` and read every result:
  DOF, motion type, each leg's constraint system with its order and described screws, the platform's
  constraints and freedoms (orders and described screws).

``q`` is a closed configuration near the reference (small random actuated values, closed by
``Mechanism.close``; the reference configuration when that does not converge). Prints, per mechanism,
both times (best of a few repeats of the mean over a batch of calls) and their ratio, then PASS/FAIL
against the target (whole <= 3x bare); for information, the two parts of the whole call alone: the build
and the analysis with every result read, on a mechanism built beforehand. Exit status 0 whatever the
figures (a benchmark, not a test).
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"  # one core: set before numpy is imported

import argparse  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

# Measure the source tree this script sits in, not whatever copy happens to be installed.
_REPO = Path(__file__).resolve().parent.parent
if (_REPO / "storm_core" / "__init__.py").exists():
    sys.path.insert(0, str(_REPO))

from storm_core import Analysis, Mechanism, analyze, library_names  # noqa: E402
from storm_core.library import load_mechanism  # noqa: E402

TARGET_RATIO = 3.0  # whole call / bare analyze


def configuration(m: Mechanism, rng: np.random.Generator) -> np.ndarray:
    """A closed configuration near the reference (the reference when the closure does not converge)."""
    q0 = np.zeros((1, m.nq))
    q0[0, m.actuated_indices] = 0.05 * rng.standard_normal(m.actuated_indices.size)
    closed = m.close(q0)
    return np.asarray(closed.q[0] if bool(closed.converged[0]) else np.zeros(m.nq))


def read_everything(a: Analysis) -> int:
    """Read every result a user reads; returns a count so that nothing is optimized away."""
    count = a.dof + len(a.motion_type)
    for leg in a.legs:
        count += leg.constraints.order + len(leg.constraint_descriptions)
        count += sum(len(d.text) for d in leg.constraint_descriptions)
    count += a.platform_constraints.order + a.platform_twists.order
    count += sum(len(d.text) for d in a.platform_constraint_descriptions)
    count += sum(len(d.text) for d in a.platform_twist_descriptions)
    return count


def per_call(fn: Callable[[], object], calls: int, repeats: int) -> float:
    """Best over ``repeats`` of the mean wall time of ``calls`` calls."""
    best = np.inf
    for _ in range(repeats):
        t0 = time.process_time()
        for _ in range(calls):
            fn()
        best = min(best, (time.process_time() - t0) / calls)
    return float(best)


def bench(name: str, calls: int, repeats: int, rng: np.random.Generator
          ) -> tuple[str, float, float, float, float]:
    m = load_mechanism(name)
    q = configuration(m, rng)
    analyze(m, q)  # warm: the mechanism's cached plans, as a user's second call

    def whole() -> int:
        return read_everything(analyze(load_mechanism(name), q))

    whole()
    t_bare = per_call(lambda: analyze(m, q), calls, repeats)
    t_whole = per_call(whole, calls, repeats)
    t_build = per_call(lambda: load_mechanism(name), calls, repeats)
    t_read = per_call(lambda: read_everything(analyze(m, q)), calls, repeats)
    return m.topology, t_bare, t_whole, t_build, t_read


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="few calls (smoke run)")
    args = p.parse_args(argv)
    calls, repeats = (3, 1) if args.quick else (30, 3)
    rng = np.random.default_rng(0)
    names = [n for n in library_names() if load_mechanism(n).topology in ("parallel", "hybrid")]
    print(f"issue-12 whole-call benchmark: {calls} calls x best of {repeats}, one core, wall time")
    width = max(len(n) for n in names)
    header = (f"{'mechanism':{width}s} {'topology':9s} {'bare analyze':>13s} {'whole call':>11s} "
              f"{'ratio':>7s}  target {'build':>9s} {'analyze+read':>12s}")
    print(header)
    print("-" * len(header))
    ratios = []
    for name in names:
        topology, t_bare, t_whole, t_build, t_read = bench(name, calls, repeats, rng)
        ratio = t_whole / t_bare
        ratios.append(ratio)
        verdict = "PASS" if ratio <= TARGET_RATIO else "FAIL"
        print(f"{name:{width}s} {topology:9s} {t_bare * 1e3:10.3f} ms {t_whole * 1e3:8.3f} ms {ratio:6.1f}x"
              f"  {verdict}   {t_build * 1e3:6.3f} ms {t_read * 1e3:9.3f} ms")
    print(f"target: whole call (build + analyze + read everything) <= {TARGET_RATIO:g}x the bare analyze; "
          f"median ratio {float(np.median(ratios)):.1f}x")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
