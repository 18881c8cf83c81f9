"""Issue 12: the whole user call against the bare analysis, on the library's parallel and hybrid mechanisms.

Usage: ``python bench/bench_whole_call.py [--quick]`` from the repository root. For each library mechanism
whose topology is parallel or hybrid it measures, in the same run, on one core:

* ``bare``: ``analyze(m, q)`` on a mechanism built beforehand, nothing read (the results are lazy);
* ``whole``: build the mechanism (``load_mechanism(name)``), ``analyze`` it at ``q`` and read every result:
  DOF, motion type, each leg's constraint system with its order and described screws, the platform's
  constraints and freedoms (orders and described screws);
* ``whole xml``: the same with the mechanism read from its mechanism XML file
  (``storm_core.io.load_mechanism_xml``, the file written once beforehand by ``save_mechanism``).

``q`` is a closed configuration near the reference (small random actuated values, closed by
``Mechanism.close``; the reference configuration when that does not converge). Prints, per mechanism,
the times (best of a few repeats of the mean over a batch of calls; CPU time of this process,
``time.process_time``, so that other processes on a shared machine do not move the figures) and the
ratios whole/bare and whole xml/bare, then PASS/FAIL of the first against the target (whole <= 3x bare);
for information, the parts of the whole call alone: the build (from the builder, from the XML file) and
the analysis with every result read, on a mechanism built beforehand, with its ratio to the bare analyze
(target: 2x; the descriptions are made in one pass of the compiled kernel). ``load_mechanism`` and
``load_mechanism_xml`` give the mechanism built once for the same parameters / file content (a frozen
value, with the analysis plans it caches); a second table, "cold", measures the build that a new
parameter set or file pays: the builder called directly and ``read_mechanism_document`` (neither kept), plus
the first ``analyze`` (its plans), nothing read, and its ratio to the bare analyze. Exit status 0
whatever the figures (a benchmark, not a test).
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"  # one core: set before numpy is imported

import argparse  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import NamedTuple  # noqa: E402

import numpy as np  # noqa: E402

# Measure the source tree this script sits in, not whatever copy happens to be installed.
_REPO = Path(__file__).resolve().parent.parent
if (_REPO / "storm_core" / "__init__.py").exists():
    sys.path.insert(0, str(_REPO))

from storm_core import Analysis, Mechanism, analyze, library_names  # noqa: E402
from storm_core.io import load_mechanism_xml, read_mechanism_document, save_mechanism  # noqa: E402
from storm_core.library import LIBRARY, load_mechanism  # noqa: E402

TARGET_RATIO = 3.0  # whole call / bare analyze
READ_TARGET_RATIO = 2.0  # analyze + read everything / bare analyze, on a mechanism built beforehand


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


def per_call(fns: list[Callable[[], object]], calls: int, repeats: int) -> list[float]:
    """Per function, the best over ``repeats`` of the mean CPU time of ``calls`` calls; the functions take
    turns within each repeat, so that a change of load on a shared machine moves them alike."""
    best = [np.inf] * len(fns)
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            t0 = time.process_time()
            for _ in range(calls):
                fn()
            best[i] = min(best[i], (time.process_time() - t0) / calls)
    return [float(x) for x in best]


class Figures(NamedTuple):
    """Seconds per call of one mechanism (see the module doc)."""

    topology: str
    bare: float
    whole: float
    whole_xml: float
    build: float
    build_xml: float
    read: float
    cold: float = 0.0
    cold_xml: float = 0.0


def bench(name: str, calls: int, repeats: int, rng: np.random.Generator, folder: Path) -> Figures:
    m = load_mechanism(name)
    q = configuration(m, rng)
    analyze(m, q)  # warm: the mechanism's cached plans, as a user's second call
    path = save_mechanism(m, folder / f"{name}.xml")

    def whole() -> int:
        return read_everything(analyze(load_mechanism(name), q))

    def whole_xml() -> int:
        return read_everything(analyze(load_mechanism_xml(path), q))

    whole()
    whole_xml()
    builder = LIBRARY.get(name).builder
    fns: list[Callable[[], object]] = [
        lambda: analyze(m, q), whole, whole_xml, lambda: load_mechanism(name),
        lambda: load_mechanism_xml(path), lambda: read_everything(analyze(m, q)),
        lambda: analyze(builder(), q), lambda: analyze(read_mechanism_document(path).mechanism, q),
    ]
    return Figures(m.topology, *per_call(fns, calls, repeats))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="few calls (smoke run)")
    args = p.parse_args(argv)
    calls, repeats = (3, 1) if args.quick else (20, 7)
    rng = np.random.default_rng(0)
    names = [n for n in library_names() if load_mechanism(n).topology in ("parallel", "hybrid")]
    print(f"issue-12 whole-call benchmark: {calls} calls x best of {repeats}, one core, CPU time")
    width = max(len(n) for n in names)
    header = (f"{'mechanism':{width}s} {'topology':9s} {'bare':>9s} {'whole':>9s} {'ratio':>7s}  target "
              f"{'whole xml':>9s} {'ratio':>7s} {'build':>9s} {'build xml':>9s} {'analyze+read':>12s} "
              f"{'ratio':>7s}")
    print(header)
    print("-" * len(header))
    ratios, ratios_xml = [], []
    figures = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            f = bench(name, calls, repeats, rng, Path(tmp))
            figures.append((name, f))
            ratio, ratio_xml = f.whole / f.bare, f.whole_xml / f.bare
            ratios.append(ratio)
            ratios_xml.append(ratio_xml)
            verdict = "PASS" if ratio <= TARGET_RATIO else "FAIL"
            print(f"{name:{width}s} {f.topology:9s} {f.bare * 1e3:6.3f} ms {f.whole * 1e3:6.3f} ms "
                  f"{ratio:6.1f}x  {verdict}   {f.whole_xml * 1e3:6.3f} ms {ratio_xml:6.1f}x "
                  f"{f.build * 1e3:6.3f} ms {f.build_xml * 1e3:6.3f} ms {f.read * 1e3:9.3f} ms "
                  f"{f.read / f.bare:6.1f}x")
    print(f"target: whole call (build + analyze + read everything) <= {TARGET_RATIO:g}x the bare analyze; "
          f"median ratio {float(np.median(ratios)):.1f}x (from the builder), "
          f"{float(np.median(ratios_xml)):.1f}x (from the XML file)")
    reads = [f.read / f.bare for _, f in figures]
    print(f"target: analyze + read everything (a built mechanism) <= {READ_TARGET_RATIO:g}x the bare "
          f"analyze; median ratio {float(np.median(reads)):.1f}x, worst {max(reads):.1f}x")
    print("\ncold: a new parameter set or file, built and analyzed once (its plans), nothing read")
    print(f"{'mechanism':{width}s} {'cold':>9s} {'ratio':>7s} {'cold xml':>9s} {'ratio':>7s}")
    for name, f in figures:
        print(f"{name:{width}s} {f.cold * 1e3:6.3f} ms {f.cold / f.bare:6.1f}x "
              f"{f.cold_xml * 1e3:6.3f} ms {f.cold_xml / f.bare:6.1f}x")
    print(f"cold median ratio {float(np.median([f.cold / f.bare for _, f in figures])):.1f}x (builder), "
          f"{float(np.median([f.cold_xml / f.bare for _, f in figures])):.1f}x (XML)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
