"""Issue 14: speed of a sweep of the 3-RPS, and of its engines.

Usage: ``python bench/bench_sweep.py [--quick] [N] [--engine-n M]`` from the repository root (default
N = 1,000,000 random samples of the three actuated leg lengths within ±0.03 m, all of which assemble;
``--quick``: N = 2000). In the same run it measures:

* the sweep in one process (``storm_core.sweep.sweep``: chunks of 4096, closing each sample's loops,
  ``analyze_batch``, the transmission indices, the table) against its parts on the same samples:
  ``Mechanism.close`` on the same blocks from the same start (``start_guess``), ``analyze_batch`` on
  the closed configurations, and both
  together (the baseline of the machinery's overhead, target within 1.3x; with and without the
  transmission indices, which the parts do not compute); the ratio to ``analyze_batch``
  alone says how much of a sweep is closing loops;
* two local worker processes against one (``workers=2`` vs ``workers=1``, M samples; target >= 1.7x on 2
  cores, which needs both cores free);
* a Dask ``LocalCluster`` (``storm_core.sweep.local_cluster``: two worker processes, one thread each,
  loopback, the workers' profiler off and no ``MALLOC_TRIM_THRESHOLD_``) against the two local processes
  on the same M samples (default M = N / 4, at least 2000).

Times are wall times with the BLAS/OpenMP thread counts set to 1 before numpy is imported; the machine is
whatever runs this (a shared one is noisy: compare ratios in the same run). Exit status 0 whatever the
figures (a benchmark, not a test).
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"  # one core per process: set before numpy is imported

import argparse  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

_REPO = Path(__file__).resolve().parent.parent
if (_REPO / "storm_core" / "__init__.py").exists():
    sys.path.insert(0, str(_REPO))

from storm_core import analyze_batch, load  # noqa: E402
from storm_core.sweep import CLOSE_ITERATIONS, SWEEP_CHUNK, sweep  # noqa: E402

MODEL = "3-rps"
OVER = ["leg1.P=-0.03:0.03", "leg2.P=-0.03:0.03", "leg3.P=-0.03:0.03"]
TARGET_OVERHEAD = 1.3  # sweep time / (close + analyze_batch) time
TARGET_WORKERS = 1.7  # one worker's time / two workers' time


def _parts(n: int, seed: int) -> tuple[float, float, float]:
    """Seconds of closing the same samples (the sweep's blocks) and of ``analyze_batch`` on the closed
    configurations, and of the transmission indices (for the breakdown)."""
    from storm_core.sweep import start_guess, transmission_indices, transmission_plan

    m = load(MODEL)
    rng = np.random.default_rng(seed)
    values = -0.03 + 0.06 * rng.random((n, 3))
    t0 = time.perf_counter()
    q0 = start_guess(m, values)  # the sweep's first-order start
    qs = np.concatenate([m.close(q0[a : a + SWEEP_CHUNK], max_iter=CLOSE_ITERATIONS).q
                         for a in range(0, n, SWEEP_CHUNK)])
    t1 = time.perf_counter()
    for a in range(0, n, SWEEP_CHUNK):
        analyze_batch(m, qs[a : a + SWEEP_CHUNK])
    t2 = time.perf_counter()
    plan = transmission_plan(m)
    for a in range(0, n, SWEEP_CHUNK):
        transmission_indices(m, qs[a : a + SWEEP_CHUNK], plan)
    t3 = time.perf_counter()
    return t1 - t0, t2 - t1, t3 - t2


def _timed(**kwargs: object) -> tuple[float, int]:
    t0 = time.perf_counter()
    r = sweep(MODEL, OVER, **kwargs)  # type: ignore[arg-type]
    return time.perf_counter() - t0, int(r["assembled"].sum())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("n", nargs="?", type=int, default=None, help="samples (default 1000000)")
    parser.add_argument("--quick", action="store_true", help="N = 2000 (the smoke test)")
    parser.add_argument("--engine-n", type=int, default=None, help="samples of the engine comparison")
    args = parser.parse_args(argv)
    n = args.n or (2000 if args.quick else 1_000_000)
    m_eng = args.engine_n or max(2000, n // 4)
    seed = 0
    print(f"bench_sweep: {MODEL}, N = {n} random samples of {', '.join(OVER)}; chunk {SWEEP_CHUNK}; "
          f"{os.cpu_count()} CPUs, load {os.getloadavg()[0]:.2f}")
    t_sweep, ok = _timed(samples=n, seed=seed)
    t_close, t_batch, t_trans = _parts(n, seed)
    rate = n / t_sweep
    over = t_sweep / (t_close + t_batch)
    print(f"sweep, one process      {t_sweep:8.2f} s  {rate:10,.0f} samples/s  ({ok} of {n} assembled)")
    print(f"  close (same blocks)   {t_close:8.2f} s  {n / t_close:10,.0f} samples/s")
    print(f"  analyze_batch         {t_batch:8.2f} s  {n / t_batch:10,.0f} samples/s")
    print(f"  transmission indices  {t_trans:8.2f} s  {n / t_trans:10,.0f} samples/s")
    t_bare, _ = _timed(samples=n, seed=seed, transmission=False)
    bare = t_bare / (t_close + t_batch)
    print(f"sweep without indices   {t_bare:8.2f} s  {n / t_bare:10,.0f} samples/s")
    print(f"overhead: sweep / (close + analyze_batch) = {over:.2f}x  "
          f"{'PASS' if over <= TARGET_OVERHEAD else 'FAIL'} (target <= {TARGET_OVERHEAD}x); without the "
          f"transmission indices {bare:.2f}x  {'PASS' if bare <= TARGET_OVERHEAD else 'FAIL'}; "
          f"sweep / analyze_batch alone = {t_sweep / t_batch:.1f}x")
    t1, _ = _timed(samples=m_eng, seed=1, workers=1)
    t2, _ = _timed(samples=m_eng, seed=1, workers=2)
    speed = t1 / t2
    print(f"engines, M = {m_eng}: 1 worker {t1:.2f} s ({m_eng / t1:,.0f}/s), 2 local workers {t2:.2f} s "
          f"({m_eng / t2:,.0f}/s): {speed:.2f}x  {'PASS' if speed >= TARGET_WORKERS else 'FAIL'} "
          f"(target >= {TARGET_WORKERS}x)")
    try:
        from dask.distributed import Client

        from storm_core.sweep import local_cluster
    except ImportError:
        print("dask: not installed, skipped")
        return 0
    with local_cluster(2) as cluster, Client(cluster) as client:
        _timed(samples=SWEEP_CHUNK, seed=2, dask=client)  # the workers import the package once
        t3, _ = _timed(samples=m_eng, seed=1, dask=client)
    print(f"dask LocalCluster (2 workers): {t3:.2f} s ({m_eng / t3:,.0f}/s): {t2 / t3:.2f}x the 2 local "
          "workers")
    return 0


if __name__ == "__main__":
    sys.exit(main())
