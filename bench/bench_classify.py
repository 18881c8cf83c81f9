"""Benchmark: naming screw systems by type (classify_system) against computing their reciprocals, same run.

For each order n = 1..5 it draws N systems: half random n-systems (unit axis directions uniform on the
sphere, through points uniform in [-1, 1]³ m, pitch normal with σ = 0.1 m) and half special systems of
Table III (pencils, bundles, fields, couples, ... by order) moved by random rigid motions; and times, on one
core, after a warm-up:

* ``classify_batch(screws)``: the type and data of every system (principal screws, decisions, sentence);
  4- and 5-systems through their reciprocals;
* ``batch_reciprocal(screws)``: the reciprocal systems of the same systems, batched (the baseline the
  issue names);
* ``ScrewSystem(rows).reciprocal()`` one system at a time (the per-system reciprocal call).

It prints systems per second and the ratios (classification time over each reciprocal time). No target:
the figures say what naming costs next to the reciprocal computation.

Usage: ``python bench/bench_classify.py [--n 2000] [--quick]``.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections import Counter  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

_REPO = Path(__file__).resolve().parent.parent
if (_REPO / "storm_core" / "__init__.py").exists():
    sys.path.insert(0, str(_REPO))

from storm_core.screws import ScrewSystem, batch_reciprocal, classify_batch  # noqa: E402

X, Y, Z = np.eye(3)


def _line(p: np.ndarray, d: np.ndarray, h: float = 0.0) -> np.ndarray:
    d = d / np.linalg.norm(d)
    return np.concatenate([d, np.cross(p, d) + h * d])


def _couple(d: np.ndarray) -> np.ndarray:
    return np.concatenate([np.zeros(3), d / np.linalg.norm(d)])


def special(order: int) -> list[np.ndarray]:
    """Table III systems of this order (local frame)."""
    o, a = np.zeros(3), 0.3
    by_order = {
        1: [[_line(o, X)], [_couple(Z)]],
        2: [[_line(o, X), _line(o, Y)], [_line(o, Z), _line(a * X, Z)], [_couple(X), _couple(Y)]],
        3: [[_line(o, X), _line(o, Y), _line(o, Z)], [_couple(X), _couple(Y), _couple(Z)],
            [_line(o, X), _line(o, Y), _line(a * Y, X)]],
        4: [[_couple(X), _couple(Y), _couple(Z), _line(o, Z)],
            [_line(o, X), _line(o, Y), _line(o, Z), _couple(X)]],
        5: [[_line(o, Y), _line(o, Z), _line(a * X, Y), _line(a * X, Z), _line(a * Y, X)]],
    }
    return [np.array(rows) for rows in by_order[order]]


def _rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.standard_normal((3, 3)))
    return q * np.sign(np.diag(r))


def systems(rng: np.random.Generator, n_sys: int, order: int) -> np.ndarray:
    """``(n_sys, order, 6)``: random systems and moved special ones, alternating."""
    out = np.empty((n_sys, order, 6))
    shapes = special(order)
    for i in range(n_sys):
        if i % 2:
            rows = shapes[(i // 2) % len(shapes)]
            rot, shift = _rotation(rng), rng.uniform(-1.0, 1.0, 3)
            s = rows[:, :3] @ rot.T
            out[i] = np.concatenate([s, rows[:, 3:] @ rot.T + np.cross(shift, s)], axis=1)
        else:
            s = rng.standard_normal((order, 3))
            s /= np.linalg.norm(s, axis=1, keepdims=True)
            p = rng.uniform(-1.0, 1.0, (order, 3))
            out[i] = np.concatenate([s, np.cross(p, s) + rng.normal(0.0, 0.1, (order, 1)) * s], axis=1)
    return out


def best_time(fn: Callable[[], object], repeats: int) -> float:
    fn()
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=2000, help="systems per order (default 2000)")
    parser.add_argument("--quick", action="store_true", help="one repetition (smoke run)")
    args = parser.parse_args(argv)
    repeats = 1 if args.quick else 3
    rng = np.random.default_rng(13)
    print(f"bench_classify: N = {args.n} systems per order, one core, python {platform.python_version()}, "
          f"numpy {np.__version__}")
    print(f"{'order':>5}  {'classify/s':>12}  {'batch recip/s':>14}  {'recip loop/s':>13}  "
          f"{'vs batch':>9}  {'vs loop':>8}  types")
    for order in range(1, 6):
        arr = systems(rng, args.n, order)
        t_class = best_time(lambda a=arr: classify_batch(a, "wrench"), repeats)
        t_batch = best_time(lambda a=arr: batch_reciprocal(a), repeats)
        t_loop = best_time(lambda a=arr: [ScrewSystem(rows).reciprocal() for rows in a], repeats)
        kinds = Counter(t.kind for t in classify_batch(arr, "wrench"))
        top = ", ".join(f"{k} {v}" for k, v in kinds.most_common(3))
        n = args.n
        print(f"{order:>5}  {n / t_class:>12,.0f}  {n / t_batch:>14,.0f}  {n / t_loop:>13,.0f}  "
              f"{t_class / t_batch:>8.1f}x  {t_class / t_loop:>7.1f}x  {top}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
