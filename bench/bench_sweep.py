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
  on the same samples (default M = N / 4, at least 2000).

Times are wall times with the BLAS/OpenMP thread counts set to 1 before numpy is imported; the machine is
whatever runs this. The load of a shared machine drifts within a run, so the compared figures are taken
interleaved: the one-process figures segment by segment (65,536 samples: the sweep, the sweep without the
indices, then the parts on the same samples), the engines in three rounds of M / 3 samples each. Exit
status 0 whatever the figures (a benchmark, not a test).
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
from storm_core.sweep import CLOSE_ITERATIONS, SWEEP_CHUNK, SweepResult, sweep  # noqa: E402

MODEL = "3-rps"
OVER = ["leg1.P=-0.03:0.03", "leg2.P=-0.03:0.03", "leg3.P=-0.03:0.03"]
TARGET_OVERHEAD = 1.3  # sweep time / (close + analyze_batch) time
TARGET_WORKERS = 1.7  # one worker's time / two workers' time
SEGMENT = 16 * SWEEP_CHUNK  # samples per interleaved segment of the one-process comparison
ROUNDS = 3  # interleaved rounds of the engine comparison


def _parts(values: np.ndarray) -> tuple[float, float, float]:
    """Seconds of closing the samples ``values (n, 3)`` as the sweep does (its blocks, its start), of
    ``analyze_batch`` on the closed configurations, and of the transmission indices (the breakdown)."""
    from storm_core.sweep import start_guess, transmission_indices, transmission_plan

    m = load(MODEL)
    n = values.shape[0]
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


def _timed(**kwargs: object) -> tuple[float, SweepResult]:
    t0 = time.perf_counter()
    r = sweep(MODEL, OVER, **kwargs)  # type: ignore[arg-type]
    return time.perf_counter() - t0, r


def _one_process(n: int) -> None:
    """The sweep against its parts, interleaved segment by segment (the load of a shared machine drifts)."""
    sums = np.zeros(5)  # sweep, sweep without indices, close, analyze_batch, indices
    ok = 0
    for k, a in enumerate(range(0, n, SEGMENT)):
        size = min(SEGMENT, n - a)
        t_sweep, r = _timed(samples=size, seed=k)
        t_bare, _ = _timed(samples=size, seed=k, transmission=False)
        values = np.stack([r[v.name] for v in r.variables], axis=1)
        sums += (t_sweep, t_bare, *_parts(values))
        ok += int(r["assembled"].sum())
    t_sweep, t_bare, t_close, t_batch, t_trans = sums
    over, bare = t_sweep / (t_close + t_batch), t_bare / (t_close + t_batch)
    print(f"sweep, one process      {t_sweep:8.2f} s  {n / t_sweep:10,.0f} samples/s  "
          f"({ok} of {n} assembled)")
    print(f"  close (same blocks)   {t_close:8.2f} s  {n / t_close:10,.0f} samples/s")
    print(f"  analyze_batch         {t_batch:8.2f} s  {n / t_batch:10,.0f} samples/s")
    print(f"  transmission indices  {t_trans:8.2f} s  {n / t_trans:10,.0f} samples/s")
    print(f"sweep without indices   {t_bare:8.2f} s  {n / t_bare:10,.0f} samples/s")
    print(f"overhead: sweep / (close + analyze_batch) = {over:.2f}x  "
          f"{'PASS' if over <= TARGET_OVERHEAD else 'FAIL'} (target <= {TARGET_OVERHEAD}x); without the "
          f"transmission indices {bare:.2f}x  {'PASS' if bare <= TARGET_OVERHEAD else 'FAIL'}; "
          f"sweep / analyze_batch alone = {t_sweep / t_batch:.1f}x")


def _engines(m_eng: int) -> None:
    """One worker, two local workers and Dask, in interleaved rounds of a third of ``m_eng`` each."""
    third = max(m_eng // ROUNDS, 1)
    t = np.zeros(3)
    client = cluster = None
    try:
        from dask.distributed import Client

        from storm_core.sweep import local_cluster

        cluster = local_cluster(2)
        client = Client(cluster)
        _timed(samples=SWEEP_CHUNK, seed=99, dask=client)  # the workers import the package once
    except ImportError:
        print("dask: not installed, skipped")
    for k in range(ROUNDS):
        t[0] += _timed(samples=third, seed=100 + k, workers=1)[0]
        t[1] += _timed(samples=third, seed=100 + k, workers=2)[0]
        if client is not None:
            t[2] += _timed(samples=third, seed=100 + k, dask=client)[0]
    m = third * ROUNDS
    speed = t[0] / t[1]
    print(f"engines, M = {m}: 1 worker {t[0]:.2f} s ({m / t[0]:,.0f}/s), 2 local workers {t[1]:.2f} s "
          f"({m / t[1]:,.0f}/s): {speed:.2f}x  {'PASS' if speed >= TARGET_WORKERS else 'FAIL'} "
          f"(target >= {TARGET_WORKERS}x)")
    if client is not None and cluster is not None:
        print(f"dask LocalCluster (2 workers): {t[2]:.2f} s ({m / t[2]:,.0f}/s): {t[1] / t[2]:.2f}x the 2 "
              "local workers")
        client.close()
        cluster.close()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("n", nargs="?", type=int, default=None, help="samples (default 1000000)")
    parser.add_argument("--quick", action="store_true", help="N = 2000 (the smoke test)")
    parser.add_argument("--engine-n", type=int, default=None, help="samples of the engine comparison")
    args = parser.parse_args(argv)
    n = args.n or (2000 if args.quick else 1_000_000)
    m_eng = args.engine_n or max(2000, n // 4)
    print(f"bench_sweep: {MODEL}, N = {n} random samples of {', '.join(OVER)}; chunk {SWEEP_CHUNK}; "
          f"{os.cpu_count()} CPUs, load {os.getloadavg()[0]:.2f}")
    _timed(samples=SWEEP_CHUNK, seed=98)  # imports and first calls outside the figures
    _one_process(n)
    _engines(m_eng)
    print(f"load at the end {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
