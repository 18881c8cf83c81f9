"""Issue 12: speed of force closure and tension distribution of the library's small cable chains, on one core.

Usage: ``python bench/bench_cables.py [--quick] [N]`` from the repository root (default N = 2000
configurations for the batched rows, ``--quick``: N = 100). For each chain (``load_mechanism("cable-2r")``,
``"cable-3r"``) it measures, in the same run:

* ``mechanism.force_closure(q)`` at one configuration (statics from one forward-kinematics pass, the
  closed-form positive null vector) against the path it replaces: the five calls chained by hand
  (``joint_screws``, ``attachment_points``, ``cable_wrench``, ``structure_matrix``, ``force_closure``) with
  the linear program (``method="lp"``, HiGHS);
* ``mechanism.tensions(wrench, link, q)`` (the optimal vertex) against the same chain with the two-phase
  linear program (``tensions_for_wrench(..., method="lp")``);
* the bare solvers on the structure matrix: ``force_closure(A)`` and ``tensions_for_torque(A, τ)``, each
  against ``method="lp"``;
* batched over N configurations: ``mechanism.force_closure_batch(qs)`` and ``mechanism.tensions(wrenches,
  links, qs)`` (configurations per second) against the batched linear programs on the same structure
  matrices (one block-diagonal program per call).

Prints µs per call, the ratio baseline / new and PASS/FAIL against the target (one force closure and one
tension distribution of a small chain under 200 µs). Times are wall times with the BLAS/OpenMP thread
counts set to 1: the best of many rounds, each timing one short batch of every call in turn (10 calls
of a new path, 1 of a linear program; the new paths and the programs in separate rounds, so that no
program cools the caches between the new ones), so that on a shared machine every figure sees the same
load and the best is an uninterrupted batch; the load average is printed beside them.
Exit status 0 whatever the figures (a benchmark, not a test).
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

from storm_core import (  # noqa: E402
    Mechanism,
    batch_force_closure,
    force_closure,
    structure_matrix,
    tensions_for_torque,
    tensions_for_wrench,
)
from storm_core.cables import cable_wrench  # noqa: E402
from storm_core.library import load_mechanism  # noqa: E402

MODELS = ("cable-2r", "cable-3r")
TARGET = 200e-6  # seconds per force closure / tension distribution of a small chain
T_MIN, T_MAX = 0.5, 50.0  # tension bounds (N)


def interleaved(calls: dict[str, tuple[Callable[[], object], int]], rounds: int) -> dict[str, float]:
    """Seconds per call of each ``name: (f, n)``: the best over ``rounds`` of the mean wall time of a batch of
    ``n`` calls, the batches of all the calls interleaved round by round (after one warm-up call each), so
    that on a shared machine every figure sees the same load and the best is an uninterrupted batch."""
    out = {}
    for name, (f, _) in calls.items():
        f()
        out[name] = np.inf
    for _ in range(rounds):
        for name, (f, n) in calls.items():
            t = time.perf_counter()
            for _ in range(n):
                f()
            out[name] = min(out[name], (time.perf_counter() - t) / n)
    return out


def chained_structure(m: Mechanism, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The path the Mechanism methods replace: joint twists and structure matrix from five calls."""
    twists = m.joint_screws(q)
    anchors = np.array([c.anchor for c in m.cables])
    wrenches = cable_wrench(anchors, m.attachment_points(q)).coords
    links = np.array([c.link for c in m.cables])
    return twists, structure_matrix(twists, wrenches, links)


def bench_model(name: str, n: int, rounds: int, rng: np.random.Generator) -> dict[str, float]:
    m = load_mechanism(name)
    q = 0.1 * np.arange(1, m.nq + 1)
    wrench = np.array([0.3, -0.2, 0.0, 0.0, 0.0, 0.05])
    link = m.nq
    statics = m.cable_statics(q)
    a, tau = statics.structure, statics.torques_for_wrench(wrench, link)
    # the answers agree before anything is timed
    old_fc = force_closure(chained_structure(m, q)[1], method="lp")
    assert m.force_closure(q).force_closed == old_fc.force_closed
    assert abs(m.force_closure(q).margin - old_fc.margin) < 1e-9
    new_t = m.tensions(wrench, link, q, t_min=T_MIN, t_max=T_MAX).require()
    old_t = tensions_for_torque(a, tau, T_MIN, T_MAX, method="lp").require()
    assert abs(float(new_t.sum() - old_t.sum())) < 1e-7

    def old_closure() -> object:
        return force_closure(chained_structure(m, q)[1], method="lp")

    def old_tensions() -> object:
        twists, s = chained_structure(m, q)
        return tensions_for_wrench(twists, s, wrench, link, T_MIN, T_MAX, method="lp")

    qs = rng.uniform(-0.3, 0.3, (n, m.nq))  # near the assembled pose, where the layouts are force-closed
    wrenches = 0.05 * rng.standard_normal((n, 6))
    links = rng.integers(1, m.nq + 1, n)
    big = m.cable_statics(qs)
    taus = big.torques_for_wrench(wrenches, links)
    new, old = 10, 1  # calls per batch: the new paths, the linear programs
    out = interleaved({  # the new paths among themselves: a linear program between them would cool the caches
        "fc": (lambda: m.force_closure(q), new),
        "tens": (lambda: m.tensions(wrench, link, q, t_min=T_MIN, t_max=T_MAX), new),
        "fc_bare": (lambda: force_closure(a), new),
        "tens_bare": (lambda: tensions_for_torque(a, tau, T_MIN, T_MAX), new),
    }, rounds)
    out.update(interleaved({
        "fc_old": (old_closure, old),
        "tens_old": (old_tensions, old),
        "fc_bare_lp": (lambda: force_closure(a, method="lp"), old),
        "tens_bare_lp": (lambda: tensions_for_torque(a, tau, T_MIN, T_MAX, method="lp"), old),
    }, max(2, rounds // 4)))
    batched = interleaved({
        "batch_fc": (lambda: m.force_closure_batch(qs), 1),
        "batch_fc_lp": (lambda: batch_force_closure(big.structure, method="lp"), 1),
        "batch_tens": (lambda: m.tensions(wrenches, links, qs, t_min=T_MIN, t_max=T_MAX), 1),
        "batch_tens_lp": (lambda: tensions_for_torque(big.structure, taus, T_MIN, T_MAX, method="lp"), 1),
    }, max(2, rounds // 20))
    out.update({k: v / n for k, v in batched.items()})
    out["closed"] = float(np.mean(m.force_closure_batch(qs).force_closed))
    out["feasible"] = float(np.mean(m.tensions(wrenches, links, qs, t_min=T_MIN, t_max=T_MAX).feasible))
    return out


def verdict(ok: bool) -> str:
    return "PASS" if ok else "FAIL"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("n", nargs="?", type=int, default=None, help="configurations of the batched rows (2000)")
    p.add_argument("--quick", action="store_true", help="N = 100 and fewer calls (smoke run)")
    args = p.parse_args(argv)
    n = args.n if args.n is not None else (100 if args.quick else 2000)
    if n < 1:
        p.error("n: must be at least 1")
    rounds = 10 if args.quick else 200
    rng = np.random.default_rng(0)
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"issue-12 cable benchmark: N = {n}, one core (OMP/OPENBLAS/MKL_NUM_THREADS=1), numpy "
          f"{np.__version__}, wall time, best of {rounds} interleaved rounds; load average {load}")
    header = (f"{'chain':9s} {'call':22s} {'new':>10s} {'baseline':>10s} {'ratio':>8s}  target")
    print(header)
    print("-" * len(header))
    for name in MODELS:
        r = bench_model(name, n, rounds, rng)
        rows = [("force_closure(q)", r["fc"], r["fc_old"], True),
                ("tensions(w, link, q)", r["tens"], r["tens_old"], True),
                ("force_closure(A)", r["fc_bare"], r["fc_bare_lp"], False),
                ("tensions_for_torque(A)", r["tens_bare"], r["tens_bare_lp"], False),
                ("force_closure_batch", r["batch_fc"], r["batch_fc_lp"], False),
                ("tensions batch", r["batch_tens"], r["batch_tens_lp"], False)]
        for label, new, old, judged in rows:
            mark = verdict(new <= TARGET) if judged else "-"
            print(f"{name:9s} {label:22s} {new * 1e6:7.1f} µs {old * 1e6:7.0f} µs {old / new:7.1f}x  {mark}")
        print(f"{name}: batched rows per configuration ({1 / r['batch_fc']:,.0f} force closures/s, "
              f"{1 / r['batch_tens']:,.0f} tension distributions/s); force-closed at "
              f"{100 * r['closed']:.0f}% of the {n} random configurations, loads held within the bounds at "
              f"{100 * r['feasible']:.0f}% (the others go to the linear program for their shortfall)")
    print(f"target: force_closure(q) and tensions(w, link, q) of a small chain <= {TARGET * 1e6:.0f} µs; "
          "baseline: the chained calls with the linear programs (HiGHS), same run")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
