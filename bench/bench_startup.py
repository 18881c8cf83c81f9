"""Issue 10: start-up time of ``import storm_core``, ``storm list`` and ``storm analyze 3-rps``.

Each command runs as a fresh subprocess of this interpreter, from an empty temporary folder (so the
*installed* packages are imported, as a user gets them, not the source tree next to this script), with
the BLAS/OpenMP thread counts set to 1. In the same run and the same way it times two baselines: the
interpreter alone (``python -c pass``) and ``python -c "import numpy"``, which every command needs.

For each command it prints the best and the median wall time of ``--runs`` runs (after one warm-up run
that fills the file cache), the CPU time of the best run (user + system: less sensitive to other
processes on a loaded machine), the ratios to both baselines, the modules the command imports that
the fast path must not (sympy, scipy, MuJoCo, matplotlib, trimesh, yourdfpy, dm_control, found from one
extra ``-X importtime`` run, which also gives its largest top-level imports) and PASS/FAIL against the
targets: ``import storm_core`` at most 0.3 s, ``storm list`` and ``storm analyze 3-rps`` at most 0.6 s
of wall time.

Usage: ``python bench/bench_startup.py [--runs 10] [--quick] [--strict]`` (``--quick``: 3 runs). Exit
status 0 whatever the figures (a benchmark, not a test), unless ``--strict`` and a target is missed.
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

#: Modules the fast path must leave alone (imported only by the exact / LP paths and the MuJoCo side).
HEAVY = ("sympy", "scipy", "mujoco", "matplotlib", "trimesh", "yourdfpy", "dm_control")


@dataclass(frozen=True)
class Command:
    """One measured command: a label, the arguments after ``python``, its target (s) or ``None``."""

    label: str
    args: tuple[str, ...]
    target: float | None = None


@dataclass(frozen=True)
class Timing:
    best: float
    median: float
    cpu: float  # user + system seconds of the best run


def _storm_script() -> tuple[str, ...]:
    """How to run ``storm``: the console script beside this interpreter, else ``-m storm_sim.app.cli``."""
    script = Path(sys.executable).parent / "storm"
    return (str(script),) if script.is_file() else ("-m", "storm_sim.app.cli")


def commands() -> list[Command]:
    storm = _storm_script()
    return [
        Command("python -c pass", ("-c", "pass")),
        Command("import numpy", ("-c", "import numpy")),
        Command("import storm_core", ("-c", "import storm_core"), 0.3),
        Command("storm list", (*storm, "list"), 0.6),
        Command("storm analyze 3-rps", (*storm, "analyze", "3-rps"), 0.6),
    ]


def _env() -> dict[str, str]:
    env = dict(os.environ)
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        env[var] = "1"
    env.pop("PYTHONPATH", None)  # the installed packages, not a source tree
    return env


def run_once(args: tuple[str, ...], cwd: str, env: dict[str, str]) -> tuple[float, float]:
    """``(wall, cpu)`` seconds of one run of ``python *args`` (its output discarded; it must exit 0)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, *args], cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True, check=False, timeout=120)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"python {' '.join(args)} failed ({done.returncode}): {done.stderr.strip()}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def measure(args: tuple[str, ...], runs: int, cwd: str, env: dict[str, str]) -> Timing:
    """Best and median wall time of ``runs`` runs after one warm-up run; CPU time of the best one."""
    run_once(args, cwd, env)
    results = [run_once(args, cwd, env) for _ in range(runs)]
    best = min(results)
    return Timing(best=best[0], median=statistics.median(w for w, _ in results), cpu=best[1])


_IMPORT_LINE = re.compile(r"^import time:\s+(\d+) \|\s+(\d+) \|( *)(\S+)$")


def imports(
    args: tuple[str, ...], cwd: str, env: dict[str, str]
) -> tuple[list[str], list[tuple[str, float]]]:
    """``(heavy, top)``: the :data:`HEAVY` packages ``python *args`` imports, and its four largest
    top-level imports ``(module, seconds)`` (cumulative), from one ``-X importtime`` run."""
    done = subprocess.run([sys.executable, "-X", "importtime", *args], cwd=cwd, env=env,
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, check=False,
                          timeout=120)
    heavy: set[str] = set()
    top: list[tuple[str, float]] = []
    for line in done.stderr.splitlines():
        match = _IMPORT_LINE.match(line)
        if match is None:
            continue
        cumulative, depth, module = int(match[2]), len(match[3]), match[4]
        if module.split(".")[0] in HEAVY:
            heavy.add(module.split(".")[0])
        if depth == 1:
            top.append((module, cumulative * 1e-6))
    top.sort(key=lambda item: -item[1])
    return sorted(heavy), top[:4]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10, help="timed runs per command (default 10)")
    parser.add_argument("--quick", action="store_true", help="smoke run: 3 runs per command")
    parser.add_argument("--strict", action="store_true", help="exit 1 when a target is missed")
    args = parser.parse_args(argv)
    runs = 3 if args.quick else args.runs
    if runs < 1:
        parser.error("--runs: must be at least 1")
    env = _env()
    with tempfile.TemporaryDirectory() as cwd:
        where = subprocess.run([sys.executable, "-c", "import storm_core; print(storm_core.__file__)"],
                               cwd=cwd, env=env, capture_output=True, text=True, check=True).stdout.strip()
        print(f"start-up times of fresh subprocesses, wall time: best and median of {runs} runs after a "
              "warm-up")
        print(f"{os.cpu_count()} CPUs; python {platform.python_version()} ({sys.executable}); "
              f"{platform.machine()} {_cpu_name()}")
        print(f"storm_core from {Path(where).parent}")
        print(f"load average before the run: {_load()}")
        print()
        header = (f"{'command':<22} {'best':>8} {'median':>8} {'CPU':>8} {'vs pass':>8} {'vs numpy':>9}  "
                  f"{'target':<8} result")
        print(header)
        print("-" * len(header))
        timings: dict[str, Timing] = {}
        verdicts: list[tuple[str, bool]] = []
        details: list[str] = []
        for command in commands():
            timing = measure(command.args, runs, cwd, env)
            timings[command.label] = timing
            base, numpy = timings.get("python -c pass", timing), timings.get("import numpy", timing)
            target, result = "", ""
            if command.target is not None:
                ok = timing.best <= command.target
                target, result = f"<= {command.target:.1f} s", "PASS" if ok else "FAIL"
                verdicts.append((f"{command.label}: {timing.best:.3f} s (target {command.target:.1f} s)", ok))
                heavy, top = imports(command.args, cwd, env)
                listed = ", ".join(f"{name} {seconds:.3f} s" for name, seconds in top)
                details.append(f"  {command.label}: heavy modules imported: {', '.join(heavy) or 'none'}; "
                               f"largest top-level imports: {listed}")
                if heavy:
                    verdicts.append((f"{command.label}: imports {', '.join(heavy)}", False))
            print(f"{command.label:<22} {timing.best:>7.3f}s {timing.median:>7.3f}s {timing.cpu:>7.3f}s "
                  f"{timing.best / base.best:>7.1f}x {timing.best / numpy.best:>8.2f}x  {target:<8} "
                  f"{result}".rstrip())
    print()
    print("imports (one -X importtime run each):")
    print("\n".join(details))
    print()
    print("targets (wall time, best run):")
    for text, ok in verdicts:
        print(f"  {'PASS' if ok else 'FAIL'}  {text}")
    print(f"load average after the run: {_load()}")
    if args.quick:
        print("(--quick: few runs, the figures are not representative)")
    failed = [text for text, ok in verdicts if not ok]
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
