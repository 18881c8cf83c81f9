"""Speed of the mobility analysis: one configuration (``analyze``) and batches (``analyze_batch``).

Usage: ``python bench/bench_analysis.py [N]`` from the repository root (default N = 100000). Prints CPU
time (``time.process_time``, so other load on the machine counts less) and wall time, for the 3-RPS
(Hunt 1983) at the reference configuration and at closed configurations.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable

import numpy as np

from storm_core import Joint, Mechanism, analyze, analyze_batch


def three_rps() -> Mechanism:
    legs = []
    for k in range(3):
        t = 2 * np.pi * k / 3
        r = np.array([np.cos(t), np.sin(t), 0.0])
        b, p = r, 0.5 * r + [0.0, 0.0, 1.0]
        legs.append([Joint.revolute(b, [-np.sin(t), np.cos(t), 0.0]),
                     Joint.prismatic(p - b, point=b, actuated=True), Joint.spherical(p)])
    return Mechanism.parallel(legs, name="3-RPS")


def per_call(f: Callable[[], object], n: int) -> tuple[float, float]:
    """Best of three runs of n calls: (CPU seconds, wall seconds) per call."""
    f()
    cpu, wall = np.inf, np.inf
    for _ in range(3):
        c, w = time.process_time(), time.perf_counter()
        for _ in range(n):
            f()
        cpu = min(cpu, (time.process_time() - c) / n)
        wall = min(wall, (time.perf_counter() - w) / n)
    return cpu, wall


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
    m = three_rps()
    q = m.close(m.configuration({"leg1.P2": 0.05, "leg2.P2": -0.02})).q
    for label, f in (("analyze, reference", lambda: analyze(m)), ("analyze, closed q", lambda: analyze(m, q)),
                     ("analyze + actuation", lambda: analyze(m, q).actuation)):
        cpu, wall = per_call(f, 300)
        print(f"{label:24s} {cpu * 1e6:8.0f} µs CPU  {wall * 1e6:8.0f} µs wall")
    rng = np.random.default_rng(0)
    q0 = np.zeros((2000, m.nq))
    q0[:, m.actuated_indices] = 0.05 * rng.standard_normal((2000, 3))
    qs = np.tile(m.close(q0).q, (n // 2000 + 1, 1))[:n]
    for method, actuation in (("cofactor", True), ("cofactor", False), ("svd", True)):
        k = n if method == "cofactor" else max(n // 5, 1)
        c, w = time.process_time(), time.perf_counter()
        res = analyze_batch(m, qs[:k], method=method, actuation=actuation)  # type: ignore[arg-type]
        cpu, wall = time.process_time() - c, time.perf_counter() - w
        print(f"analyze_batch {method:8s} actuation={actuation!s:5s} N={k:7d}: {k / cpu:9.0f} configs/s CPU, "
              f"{k / wall:9.0f} configs/s wall  {res.motion_type_counts}")


if __name__ == "__main__":
    main()
