"""Issue 3: speed of the mobility analysis of the Exechon and the 3-RPS, on one core.

Usage: ``python bench/bench_analysis.py [--quick] [N]`` from the repository root (default N = 100000,
``--quick``: N = 2000). For each model (from the registry: ``load_mechanism("exechon")``, ``"3-rps"``) it
closes random actuated values, tiles them to N configurations and measures, in the same run:

* ``analyze_batch(m, qs)`` (default method) end to end;
* the bare batched SVDs of the same matrices: ``np.linalg.svd`` once on each leg screw stack
  ``mechanism.leg_screws(qs)[l] (N, k_l, 6)`` and once on the platform constraint stack (the leg
  constraint wrenches stacked, ``(N, Σ (6 − order_l), 6)``) — the baseline of the issue;
* ``batch_reciprocal(..., method="cofactor")`` on the same stacks (a second baseline);
* one single-configuration ``analyze(m, q)`` *and reading* ``dof``, ``motion_type``,
  ``platform_constraints`` and ``platform_twists`` (the results are lazy: descriptions, systems, the
  end effector of a hybrid, the locked systems are built on first access, so the figure includes
  building the two platform systems (from their computed rows; their readable bases, the
  descriptions, are built only when read); the time of the call alone is printed after the table, for
  information), by the compiled kernel ``storm_core/analysis/_kernel.c`` — and, as its baseline in the same
  run, by the reference path (``storm_core.analysis._run._run``, the one Python implementation: what an
  install without a C compiler runs).

The script measures the source tree, so the kernel must be built in place first
(``python setup.py build_ext --inplace``); it says so when it is not.

Prints configs/s, the ratio ``analyze_batch`` time / bare SVD time and PASS/FAIL against the targets
(>= 300,000 configs/s, issue 12; ratio <= 3x; single ``analyze`` <= 200 µs). ``analyze_batch`` runs the
compiled kernel's batch (``storm_core/analysis/_kernel_batch.c``: the kinematics and Algorithm 1 per
configuration in C, one call for all N). Times are wall times (best of a few
repeats) with the BLAS/OpenMP thread counts set to 1 before numpy is imported. Exit status 0 whatever the
figures (a benchmark, not a test). The three batch measurements are interleaved repeats: run after the
large SVD outputs are freed, ``analyze_batch`` is measurably slower (allocator state), so each figure is
the best over the same sequence.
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

import storm_core.analysis._single as _single  # noqa: E402
from storm_core import Mechanism, analyze, analyze_batch  # noqa: E402
from storm_core.library import load_mechanism  # noqa: E402
from storm_core.screws import batch_reciprocal  # noqa: E402

MODELS = ("exechon", "3-rps")
TARGET_RATE = 300_000.0  # configurations per second (issue 12; issue 3 asked for 100,000)
TARGET_RATIO = 3.0  # analyze_batch time / bare batched SVD time
TARGET_SINGLE = 200e-6  # seconds per analyze call
DISTINCT = 2000  # distinct closed configurations, tiled to N


def best(f: Callable[[], object], repeats: int) -> float:
    """Best wall time (seconds) of ``repeats`` calls of ``f`` (after one warm-up call)."""
    f()
    out = np.inf
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        out = min(out, time.perf_counter() - t)
    return float(out)


def per_call(f: Callable[[], object], n: int, repeats: int = 3) -> float:
    """Best over ``repeats`` of the mean wall time of ``n`` calls (seconds per call)."""
    return best(lambda: [f() for _ in range(n)], repeats) / n


def closed_configurations(m: Mechanism, n: int, rng: np.random.Generator) -> np.ndarray:
    """``(n, nq)`` closed configurations: random actuated values, loops closed, tiled to ``n``."""
    k = min(DISTINCT, n)
    q0 = np.zeros((k, m.nq))
    q0[:, m.actuated_indices] = 0.05 * rng.standard_normal((k, m.actuated_indices.size))
    c = m.close(q0)
    good = c.q[c.converged]
    if good.shape[0] == 0:
        raise SystemExit(f"{m.name}: no configuration closed")
    return np.tile(good, (n // good.shape[0] + 1, 1))[:n]


def stacks(m: Mechanism, qs: np.ndarray) -> list[np.ndarray]:
    """The matrices of the analysis: each leg's screw stack ``(N, k_l, 6)`` and the platform constraint
    stack ``(N, Σ (6 − order_l), 6)`` (the leg constraint wrenches, computed here untimed)."""
    legs = [np.ascontiguousarray(s) for s in m.leg_screws(qs)]
    con = []
    for s in legs:
        r = batch_reciprocal(s, method="cofactor")
        con.append(r.coords[:, : 6 - int(r.orders.min())])
    return [*legs, np.ascontiguousarray(np.concatenate(con, axis=1))]


def bench_model(name: str, n: int, repeats: int, rng: np.random.Generator) -> dict[str, float]:
    m = load_mechanism(name)
    qs = closed_configurations(m, n, rng)
    mats = stacks(m, qs)
    # interleaved repeats (best of each), so that the three measurements see the same machine state
    t_batch = t_svd = t_cof = np.inf
    for _ in range(repeats):
        t_batch = min(t_batch, best(lambda: analyze_batch(m, qs), 1))
        t_svd = min(t_svd, best(lambda: [np.linalg.svd(a) for a in mats], 1))
        t_cof = min(t_cof, best(lambda: [batch_reciprocal(a, method="cofactor") for a in mats], 1))
    def single() -> object:
        a = analyze(m, qs[0])
        return a.dof, a.motion_type, a.platform_constraints, a.platform_twists

    calls = 200 if n >= 10_000 else 50
    t_single = per_call(single, calls)
    t_call = per_call(lambda: analyze(m, qs[0]), calls)
    kernel = _single._HAVE_KERNEL
    _single._HAVE_KERNEL = False  # the reference path (the baseline: no compiled kernel)
    try:
        t_numpy = per_call(single, calls)
    finally:
        _single._HAVE_KERNEL = kernel
    res = analyze_batch(m, qs[:DISTINCT])
    return {
        "n": n,
        "batch": t_batch,
        "svd": t_svd,
        "cofactor": t_cof,
        "single": t_single,
        "call": t_call,
        "numpy": t_numpy,
        "shapes": " ".join("x".join(str(d) for d in a.shape[1:]) for a in mats),  # type: ignore[dict-item]
        "types": ", ".join(f"{k}: {v}" for k, v in res.motion_type_counts.items()),  # type: ignore[dict-item]
    }


def verdict(ok: bool) -> str:
    return "PASS" if ok else "FAIL"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("n", nargs="?", type=int, default=None, help="configurations per call (default 100000)")
    p.add_argument("--quick", action="store_true", help="N = 2000 (smoke run)")
    args = p.parse_args(argv)
    n = args.n if args.n is not None else (2000 if args.quick else 100_000)
    if n < 1:
        p.error("n: must be at least 1")
    repeats = 2 if args.quick else 3
    rng = np.random.default_rng(0)
    print(f"issue-3 analysis benchmark: N = {n}, one core (OMP/OPENBLAS/MKL_NUM_THREADS=1), numpy "
          f"{np.__version__}, wall time, best of {repeats}")
    if _single.kernel_available():
        print(f"compiled kernel: {_single._compiled.__file__}")
    else:
        print("compiled kernel: NOT BUILT in this tree (python setup.py build_ext --inplace); analyze(q) "
              "below is the reference path")
    header = (f"{'model':8s} {'analyze_batch':>14s} {'configs/s':>10s} {'bare SVD':>10s} {'ratio':>6s} "
              f"{'cofactor':>10s} {'ratio':>6s} {'analyze(q)':>11s}  rate  ratio single")
    print(header)
    print("-" * len(header))
    rows = []
    for name in MODELS:
        r = bench_model(name, n, repeats, rng)
        rows.append((name, r))
        rate = n / r["batch"]
        ratio = r["batch"] / r["svd"]
        print(f"{name:8s} {r['batch'] * 1e3:11.1f} ms {rate:10.0f} {r['svd'] * 1e3:7.1f} ms {ratio:5.2f}x "
              f"{r['cofactor'] * 1e3:7.1f} ms {r['batch'] / r['cofactor']:5.2f}x "
              f"{r['single'] * 1e6:8.0f} µs  "
              f"{verdict(rate >= TARGET_RATE)}  {verdict(ratio <= TARGET_RATIO)}  "
              f"{verdict(r['single'] <= TARGET_SINGLE)}")
    print(f"targets: >= {TARGET_RATE:,.0f} configs/s; analyze_batch / bare SVD <= {TARGET_RATIO:g}x; "
          f"analyze(q) <= {TARGET_SINGLE * 1e6:.0f} µs")
    print("analyze(q) call alone (core numbers; nothing read): "
          + ", ".join(f"{name} {r['call'] * 1e6:.0f} µs" for name, r in rows))
    print("analyze(q) by the reference path (no kernel), same run: "
          + ", ".join(f"{name} {r['numpy'] * 1e6:.0f} µs ({r['numpy'] / r['single']:.1f}x the kernel's)"
                      for name, r in rows))
    for name, r in rows:
        print(f"{name}: stacks (k x 6 per configuration) {r['shapes']}; motion types {r['types']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
