"""Issue 12: the cost of building a Mechanism, against the bare analysis, on the library's mechanisms.

Usage: ``python bench/bench_build.py [--quick]`` from the repository root. For each registered mechanism it
measures, in the same run, on one core:

* ``build``: the model's builder (``LIBRARY.get(name).builder()``, what ``load_mechanism(name)`` runs for
  a parameter set it has not built yet; it keeps the mechanisms it built): its joints, legs and the
  ``Mechanism`` (joint names given to the unnamed joints, names and couplings checked);
* ``+compile``: the build and the compiled kinematic program (``m.program``, which the first analysis of a
  mechanism needs: elementary screws, link names, leg plans);
* ``analyze``: the bare ``analyze(m)`` on a mechanism built beforehand (the baseline);

and prints both times with their ratios to ``analyze`` (best of a few repeats of the mean over a batch of
calls). Exit status 0 whatever the figures (a benchmark, not a test).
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

from storm_core import analyze, library_names  # noqa: E402
from storm_core.library import LIBRARY, load_mechanism  # noqa: E402


def per_call(fn: Callable[[], object], calls: int, repeats: int) -> float:
    """Best over ``repeats`` of the mean CPU time (``time.process_time``) of ``calls`` calls."""
    best = np.inf
    for _ in range(repeats):
        t0 = time.process_time()
        for _ in range(calls):
            fn()
        best = min(best, (time.process_time() - t0) / calls)
    return float(best)


def bench(name: str, calls: int, repeats: int) -> tuple[float, float, float]:
    """``(build, build + compile, analyze)`` seconds per call for the registered mechanism ``name``."""
    m = load_mechanism(name)
    analyze(m)  # warm: the mechanism's cached plans, as a user's second call
    builder = LIBRARY.get(name).builder  # a new build each call (load_mechanism would return the kept one)
    build = per_call(builder, calls, repeats)
    compiled = per_call(lambda: builder().program, calls, repeats)
    bare = per_call(lambda: analyze(m), calls, repeats)
    return build, compiled, bare


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="a few calls per figure (smoke run)")
    args = parser.parse_args(argv)
    calls, repeats = (3, 1) if args.quick else (30, 5)
    names = library_names()[:3] if args.quick else library_names()
    heads = ("build", "+compile", "analyze", "build/an", "+comp/an")
    print(f"{'mechanism':32s} " + " ".join(f"{h:>9s}" for h in heads))
    ratios = []
    for name in names:
        build, compiled, bare = bench(name, calls, repeats)
        ratios.append(compiled / bare)
        print(f"{name:32s} {build * 1e3:8.3f}ms {compiled * 1e3:8.3f}ms {bare * 1e3:8.3f}ms "
              f"{build / bare:8.2f}x {compiled / bare:8.2f}x")
    print(f"build + compile / analyze: median {float(np.median(ratios)):.2f}x, largest {max(ratios):.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
