"""Import + analysis of a robot file against the same analysis of a library model, in one run.

Usage: ``python bench/bench_import.py [--quick] [--repeat R]`` from the repository root (``PYTHONPATH=.``).

The script writes a 7-joint URDF arm (axes z y z y z y z, 0.3 m apart, a fixed tool flange; inertials so
MuJoCo compiles it too) into a temporary folder and times, best of ``--repeat``:

- in Python: ``storm_core.io.load_model`` of the URDF (parse, link graph, mechanism), one ``analyze`` at a
  random pose, and the singularity check of that pose (:func:`storm_core.analysis._singular.pose_check`: six
  nearby poses
  analysed); the same ``analyze`` + check of the library model ``3-rps``; ``storm_sim.load`` of
  gymnasium's ``pusher.xml`` (MuJoCo compiles it) for comparison;
- the command: ``storm analyze FILE`` (the URDF, in a fresh interpreter: start-up, imports, import,
  analysis, check, report) against ``storm analyze 3-rps`` (wall time).

Target: ``storm analyze FILE`` at most 1.5x ``storm analyze NAME`` (exit 1 otherwise; ``--quick`` only
smoke-tests, exit 0).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

TARGET = 1.5
LIBRARY_MODEL = "3-rps"
INERTIAL = ('<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/>'
            "</inertial>")
AXES = ["0 0 1", "0 1 0", "0 0 1", "0 1 0", "0 0 1", "0 1 0", "0 0 1"]


def arm_urdf() -> str:
    """The 7-joint arm."""
    links = "".join(f'<link name="{n}">{INERTIAL}</link>' for n in [*(f"link{i}" for i in range(8)), "tool0"])
    joints = "".join(
        f'<joint name="j{i + 1}" type="revolute"><parent link="link{i}"/><child link="link{i + 1}"/>'
        f'<origin xyz="0 0 {0.1 if i == 0 else 0.3}"/><axis xyz="{AXES[i]}"/>'
        '<limit lower="-2.9" upper="2.9" effort="100" velocity="1"/></joint>' for i in range(7))
    tool = ('<joint name="flange" type="fixed"><parent link="link7"/><child link="tool0"/>'
            '<origin xyz="0 0 0.1"/></joint>')
    return f'<?xml version="1.0"?><robot name="arm7">{links}{joints}{tool}</robot>'


def best(fn: Callable[[], object], repeat: int, inner: int = 1) -> float:
    """Best-of-``repeat`` seconds per call of ``fn`` (each timing ``inner`` calls)."""
    fn()  # warm-up: first-call plans and caches are not the figure
    out = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(inner):
            fn()
        out = min(out, (time.perf_counter() - t0) / inner)
    return out


def command(args: list[str], repeat: int) -> float:
    """Best wall time of ``python -m storm_sim.app.cli ARGS`` (output discarded; a failure stops the run)."""
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))

    def run() -> None:
        result = subprocess.run([sys.executable, "-m", "storm_sim.app.cli", *args], capture_output=True,
                                text=True, check=False, env=env)
        if result.returncode != 0:
            raise SystemExit(f"storm {' '.join(args)} failed: {result.stderr.strip()}")

    return best(run, repeat)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one repeat, smoke test (exit 0)")
    parser.add_argument("--repeat", type=int, default=5, help="timings per figure, best taken (default 5)")
    args = parser.parse_args()
    repeat = 1 if args.quick else args.repeat
    inner = 3 if args.quick else 50

    import storm_core
    from storm_core import analyze
    from storm_core.analysis._singular import pose_check
    from storm_core.library import load_mechanism

    folder = Path(tempfile.mkdtemp(prefix="bench_import_"))
    urdf = folder / "arm7.urdf"
    urdf.write_text(arm_urdf(), encoding="utf-8")
    model = storm_core.io.load_model(urdf)
    q = model.random_q(1)
    library = load_mechanism(LIBRARY_MODEL)
    rows: list[tuple[str, float]] = [
        ("load 7-joint URDF (storm_core.io.load_model)",
         best(lambda: storm_core.io.load_model(urdf), repeat, inner)),
        ("analyze URDF arm at a random pose", best(lambda: analyze(model.mechanism, q), repeat, inner)),
        ("  + singularity check (6 nearby poses)",
         best(lambda: pose_check(analyze(model.mechanism, q), model), repeat, inner)),
        (f"analyze {LIBRARY_MODEL} (library)", best(lambda: analyze(library), repeat, inner)),
        (f"  + singularity check ({LIBRARY_MODEL})",
         best(lambda: pose_check(analyze(library)), repeat, inner)),
    ]
    spec = importlib.util.find_spec("gymnasium")
    if spec is not None and spec.submodule_search_locations:
        import storm_sim

        assets = Path(next(iter(spec.submodule_search_locations))) / "envs" / "mujoco" / "assets"
        pusher = assets / "pusher.xml"
        rows.append(("load gymnasium pusher.xml (storm_sim.load, MJCF)",
                     best(lambda: storm_sim.load(pusher, tip="tips_arm"), repeat, max(1, inner // 5))))
    print("import and analysis, one core; best of", repeat, "x", inner, "calls")
    print(f"{'what':<52}{'time':>12}")
    print("-" * 64)
    for what, seconds in rows:
        print(f"{what:<52}{seconds * 1e3:>9.3f} ms")
    cmd_file = command(["analyze", str(urdf)], repeat)
    cmd_name = command(["analyze", LIBRARY_MODEL], repeat)
    ratio = cmd_file / cmd_name
    verdict = "PASS" if ratio <= TARGET else "FAIL"
    print()
    print(f"storm analyze {urdf.name:<14} {cmd_file * 1e3:8.0f} ms wall (fresh interpreter)")
    print(f"storm analyze {LIBRARY_MODEL:<14} {cmd_name * 1e3:8.0f} ms wall")
    print(f"  ratio {ratio:.2f}x, target <= {TARGET}x: {verdict}")
    if args.quick:
        return 0
    return 0 if verdict == "PASS" else 1


if __name__ == "__main__":
    sys.exit(main())
