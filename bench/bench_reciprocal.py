"""Benchmark: reciprocal screw systems of many random systems, batched against per-system loops.

For each order n = 1..5 it draws N random n-systems (each screw: a unit axis direction uniform on the
sphere, through a point uniform in the cube [-1, 1]³ m, pitch normal with σ = 0.1 m) and times, in the
same run and on one core:

* ``batch_reciprocal(screws, "svd")`` and ``batch_reciprocal(screws, "cofactor")`` on all N systems, end
  to end (input check, scale-aware normalization, kernel, mapping back, unit screws);
* a Python loop of ``scipy.linalg.null_space(A Δ)`` over the first few thousand of the same systems,
  scaled to systems per second;
* ``exact_reciprocal`` (sympy's fraction-free ``nullspace`` on the rationals the floats stand for) over
  a handful of them.

Each timing is the best of a few repetitions after a warm-up call. The targets (issue text): for every
order the faster batched method is at least 30x the scipy loop, and for 5-systems it reaches 1,000,000
systems/s. A sample of the batched results is also checked against scipy (same subspace, reciprocal).

Usage: ``python bench/bench_reciprocal.py [--n 100000] [--quick] [--strict]``.
"""

from __future__ import annotations

import os

# One core: fixed before numpy is imported (OPENBLAS_CORETYPE, if set by the machine, is left alone).
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import scipy.linalg  # noqa: E402
import sympy  # noqa: E402

# Measure the source tree this script sits in, not whatever copy happens to be installed.
_REPO = Path(__file__).resolve().parent.parent
if (_REPO / "storm_core" / "__init__.py").exists():
    sys.path.insert(0, str(_REPO))

import storm_core  # noqa: E402
from storm_core.screws import SWAP, batch_reciprocal, exact_reciprocal  # noqa: E402

RATIO_TARGET = 30.0
RATE_TARGET_5 = 1_000_000.0
METHODS = ("svd", "cofactor")


def random_systems(rng: np.random.Generator, n_sys: int, order: int) -> np.ndarray:
    """``(n_sys, order, 6)`` screws [s; p × s + h s] with random axes, points and pitches."""
    s = rng.standard_normal((n_sys, order, 3))
    s /= np.linalg.norm(s, axis=-1, keepdims=True)
    p = rng.uniform(-1.0, 1.0, (n_sys, order, 3))
    h = rng.normal(0.0, 0.1, (n_sys, order, 1))
    out: np.ndarray = np.concatenate([s, np.cross(p, s) + h * s], axis=-1)
    return out


def best_time(fn: Callable[[], object], repeats: int) -> float:
    """Best wall-clock time of ``repeats`` calls, after one warm-up call."""
    fn()
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def scipy_loop(rows: np.ndarray) -> list[np.ndarray]:
    """The per-system baseline: the null space of ``A Δ`` (eq. 6) of each system, one at a time."""
    return [scipy.linalg.null_space(a[:, SWAP]) for a in rows]


def exact_loop(rows: np.ndarray) -> list[object]:
    return [exact_reciprocal(a) for a in rows]


def check_sample(rows: np.ndarray, method: str, reference: list[np.ndarray]) -> tuple[float, float]:
    """Largest relative reciprocal product ``|a ∘ x| / (|a| |x|)`` of the batched result, and the
    largest distance of its unit screws from scipy's null space (both 0 when they agree)."""
    result = batch_reciprocal(rows, method)
    if np.any(result.orders != rows.shape[1]):
        return float("inf"), float("inf")
    x = result.uniform()
    prod = np.einsum("nki,nji->nkj", rows[..., SWAP], x)
    scale = np.linalg.norm(rows, axis=-1)[:, :, None] * np.linalg.norm(x, axis=-1)[:, None, :]
    unit = x / np.linalg.norm(x, axis=-1, keepdims=True)
    q = np.stack(reference)  # (M, 6, 6 - n), orthonormal columns
    outside = unit - unit @ q @ q.transpose(0, 2, 1)
    return float(np.max(np.abs(prod) / scale)), float(np.max(np.linalg.norm(outside, axis=-1)))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=100_000, help="systems per order for the batched methods")
    parser.add_argument("--quick", action="store_true", help="smoke run: few loop systems, one repetition")
    parser.add_argument("--strict", action="store_true", help="exit 1 when a target is missed")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.n < 1:
        parser.error("--n: must be at least 1")
    n_loop = min(args.n, 200 if args.quick else 3000)
    n_exact = 2 if args.quick else 10
    repeats = 1 if args.quick else 5
    rng = np.random.default_rng(args.seed)

    print(f"reciprocal screw systems, one core: N = {args.n:,} batched, {n_loop:,} in the scipy loop, "
          f"{n_exact} exact; best of {repeats} after a warm-up")
    print(f"{os.cpu_count()} CPUs; python {platform.python_version()}, numpy {np.__version__}, "
          f"scipy {scipy.__version__}, sympy {sympy.__version__}; {platform.machine()} {_cpu_name()}")
    print(f"storm_core from {Path(storm_core.__file__).parent}")
    threads = ", ".join(f"{v}={os.environ.get(v)}" for v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                                                              "MKL_NUM_THREADS", "OPENBLAS_CORETYPE"))
    print(f"threads: {threads}; load average before the run: {_load()}")
    print()
    header = f"{'order':>5}  {'method':<22} {'systems/s':>12}  {'vs scipy loop':>13}  {'target':<24} result"
    print(header)
    print("-" * len(header))
    verdicts: list[tuple[str, bool]] = []
    checks: list[tuple[int, str, float, float]] = []
    for order in range(1, 6):
        rows = random_systems(rng, args.n, order)
        loop_rows = rows[:n_loop]
        base = n_loop / best_time(lambda r=loop_rows: scipy_loop(r), repeats)
        exact = n_exact / best_time(lambda r=rows[:n_exact]: exact_loop(r), 1)
        rates = {m: args.n / best_time(lambda m=m, r=rows: batch_reciprocal(r, m), repeats) for m in METHODS}
        best = max(METHODS, key=lambda m: rates[m])
        print(f"{order:>5}  {'scipy null_space loop':<22} {base:>12,.0f}  {1.0:>12.1f}x")
        print(f"{order:>5}  {'sympy exact (per sys.)':<22} {exact:>12,.1f}  {exact / base:>12.4f}x")
        for m in METHODS:
            target, result = "", ""
            if m == best:
                ok = rates[m] >= RATIO_TARGET * base
                target, result = f">= {RATIO_TARGET:.0f}x", "PASS" if ok else "FAIL"
                verdicts.append((f"order {order}: batched {m} {rates[m] / base:.1f}x the scipy loop", ok))
                if order == 5:
                    ok5 = rates[m] >= RATE_TARGET_5
                    target += f", >= {RATE_TARGET_5:,.0f}/s"
                    result += "/" + ("PASS" if ok5 else "FAIL")
                    verdicts.append((f"order 5: batched {m} {rates[m]:,.0f} systems/s", ok5))
            print(f"{order:>5}  {'batched ' + m:<22} {rates[m]:>12,.0f}  {rates[m] / base:>12.1f}x  "
                  f"{target:<24} {result}".rstrip())
        reference = scipy_loop(loop_rows)
        for m in METHODS:
            resid, apart = check_sample(loop_rows, method=m, reference=reference)
            checks.append((order, m, resid, apart))
        print()
    print(f"check on the {n_loop:,} loop systems of each order: "
          "max |a∘x|/(|a||x|), max distance of a unit result screw from scipy's null space")
    for order, m, resid, apart in checks:
        good = resid < 1e-9 and apart < 1e-8
        print(f"  order {order} {m:<8} {resid:.1e}  {apart:.1e}  {'ok' if good else 'DISAGREES'}")
        if not good:
            verdicts.append((f"order {order}: batched {m} disagrees with scipy", False))
    print()
    print("targets (the faster batched method against the scipy loop, same systems, same run):")
    for text, ok in verdicts:
        print(f"  {'PASS' if ok else 'FAIL'}  {text}")
    failed = [text for text, ok in verdicts if not ok]
    print(f"load average after the run: {_load()}")
    if args.quick:
        print("(--quick: small counts, the figures are not representative)")
    return 1 if (failed and args.strict) else 0


def _load() -> str:
    try:
        return ", ".join(f"{x:.1f}" for x in os.getloadavg())
    except OSError:
        return "unknown"


def _cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


if __name__ == "__main__":
    sys.exit(main())
