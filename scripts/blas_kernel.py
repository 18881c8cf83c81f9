"""Another OpenBLAS kernel this CPU supports, for a second run of the numerics-sensitive tests.

numpy and scipy ship OpenBLAS built for many CPUs; at start-up it picks the kernel of the newest
instruction set the CPU has, unless ``OPENBLAS_CORETYPE`` names another one. Floating-point results
can then differ in their last bits (another summation order, FMA or not), so CI runs the tests marked
``numerics`` a second time under the kernel one generation below the default (``scripts/run.sh``).

    python scripts/blas_kernel.py                  # the default kernel, the alternative, on stderr
    python scripts/blas_kernel.py --alternative    # only the alternative's name, on stdout

The alternative is chosen from the CPU's flags (``/proc/cpuinfo``), so that it runs on Intel and AMD,
and is kept only if threadpoolctl then reports that numpy's OpenBLAS really uses it. ``--alternative``
exits 3 (and prints nothing) when there is none: a CPU with a single kernel, or a BLAS that is not
OpenBLAS.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

#: OpenBLAS x86-64 kernels by generation (newest first) with the CPU flags each needs. A kernel that
#: OpenBLAS reports under another name (Zen runs Haswell's kernels, SapphireRapids SkylakeX's) counts
#: as that generation.
KERNELS: tuple[tuple[str, int, frozenset[str]], ...] = (
    ("SkylakeX", 4, frozenset({"avx512f", "avx512cd", "avx512bw", "avx512dq", "avx512vl"})),
    ("Haswell", 3, frozenset({"avx2", "fma"})),
    ("Sandybridge", 2, frozenset({"avx"})),
    ("Nehalem", 1, frozenset({"sse4_2"})),
)
GENERATION: dict[str, int] = {
    "sapphirerapids": 4, "cooperlake": 4, "skylakex": 4,
    "zen": 3, "haswell": 3, "excavator": 3,
    "sandybridge": 2, "steamroller": 2, "piledriver": 2, "bulldozer": 2,
    "nehalem": 1, "barcelona": 1, "penryn": 1, "dunnington": 1, "atom": 1, "core2": 1,
}

#: OpenBLAS's aliases (``driver/others/dynamic.c``): a kernel that a build leaves out runs on the tables
#: of the next older one (numpy's OpenBLAS builds Prescott, Nehalem, Sandybridge, Haswell and SkylakeX:
#: ``OPENBLAS_CORETYPE=Zen`` runs Haswell's, Cooperlake SkylakeX's, Core2 Prescott's), and OpenBLAS
#: reports the tables it runs under the first name of its list that maps to them: Prescott's as
#: "Katmai" (the 32-bit names are Prescott's tables on x86-64). Per kernel, the next older one.
OLDER: dict[str, str] = {
    "sapphirerapids": "skylakex", "cooperlake": "skylakex", "skylakex": "haswell", "zen": "haswell",
    "haswell": "sandybridge", "excavator": "sandybridge", "steamroller": "sandybridge",
    "piledriver": "sandybridge", "bulldozer": "sandybridge", "sandybridge": "nehalem",
    "bobcat": "core2", "barcelona": "nehalem", "atom": "nehalem", "nano": "nehalem", "nehalem": "prescott",
    "penryn": "core2", "dunnington": "core2", "opteron": "core2", "opteron_sse3": "core2",
    "core2": "prescott",
    "katmai": "prescott", "coppermine": "prescott", "northwood": "prescott", "banias": "prescott",
    "athlon": "prescott",
}
#: The names OpenBLAS reports Prescott's tables under (the first of its list that maps to them).
PRESCOTT_NAMES = frozenset({"katmai", "coppermine", "northwood", "prescott"})


def reported_names(kernel: str) -> frozenset[str]:
    """The names (lower case) threadpoolctl may report while OpenBLAS runs ``OPENBLAS_CORETYPE=kernel``:
    the kernel's own and those of the older ones it falls back to (:data:`OLDER`), with the aliases of
    Prescott's tables (:data:`PRESCOTT_NAMES`: ``Prescott`` is reported as ``Katmai``)."""
    out: set[str] = set()
    name: str | None = kernel.lower()
    while name is not None and name not in out:
        out.add(name)
        name = OLDER.get(name)
    if "prescott" in out:
        out |= PRESCOTT_NAMES
    return frozenset(out)


def runs(kernel: str, libraries: list[dict[str, str]]) -> bool:
    """Whether every OpenBLAS in ``libraries`` (threadpoolctl's) reports a name of ``kernel``'s tables."""
    names = reported_names(kernel)
    return bool(libraries) and all(str(lib.get("architecture")).lower() in names for lib in libraries)


#: Run in a fresh interpreter: which OpenBLAS kernels numpy and scipy.linalg load (threadpoolctl).
_PROBE = """
import json
import numpy, scipy.linalg
from threadpoolctl import threadpool_info
print(json.dumps([{k: i.get(k) for k in ("prefix", "version", "architecture", "filepath")}
                  for i in threadpool_info() if i.get("internal_api") == "openblas"]))
"""


def cpu_flags(cpuinfo: Path = Path("/proc/cpuinfo")) -> frozenset[str]:
    """The CPU's feature flags (the first ``flags`` line of ``/proc/cpuinfo``; empty if there is none)."""
    try:
        text = cpuinfo.read_text(encoding="utf-8", errors="replace")
    except OSError:
        return frozenset()
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "flags":
            return frozenset(value.split())
    return frozenset()


def loaded_kernels(coretype: str | None) -> list[dict[str, str]]:
    """The OpenBLAS libraries numpy and scipy load with ``OPENBLAS_CORETYPE=coretype`` (unset: ``None``)."""
    env = dict(os.environ)
    env.pop("OPENBLAS_CORETYPE", None)
    if coretype is not None:
        env["OPENBLAS_CORETYPE"] = coretype
    out = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True,
                         timeout=120, check=True)
    libraries: list[dict[str, str]] = json.loads(out.stdout)
    return libraries


def candidates(flags: frozenset[str], default: str) -> list[str]:
    """Kernels the CPU supports below the default's generation, newest first."""
    below = GENERATION.get(default.lower())
    if below is None:
        return []
    return [name for name, generation, needs in KERNELS if generation < below and needs <= flags]


Libraries = list[dict[str, str]]


def alternative(flags: frozenset[str] | None = None) -> tuple[str | None, Libraries, Libraries]:
    """``(name, default, used)``: the first candidate kernel that numpy's and scipy's OpenBLAS then
    really use (:func:`runs`: under one of its names, and not the default's), else ``None``; the OpenBLAS
    libraries as loaded by default and as loaded with it."""
    default = loaded_kernels(None)
    if not default or not default[0].get("architecture"):
        return None, default, []
    for name in candidates(cpu_flags() if flags is None else flags, str(default[0]["architecture"])):
        used = loaded_kernels(name)
        reported = {str(lib.get("architecture")).lower() for lib in used}
        if runs(name, used) and not reported & {str(lib.get("architecture")).lower() for lib in default}:
            return name, default, used
    return None, default, []


def _describe(libraries: Libraries) -> str:
    """``SkylakeX (numpy.libs, OpenBLAS 0.3.31), ...``: each library's kernel, folder and version."""
    rows = sorted(libraries, key=lambda lib: str(lib.get("filepath")))
    return ", ".join(f"{lib.get('architecture')} ({Path(str(lib.get('filepath'))).parent.name}, OpenBLAS "
                     f"{lib.get('version')})" for lib in rows)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--alternative", action="store_true",
                        help="print only the alternative kernel's name (exit 3 if there is none)")
    args = parser.parse_args(argv)
    name, default, used = alternative()
    print(f"OpenBLAS kernel by default: {_describe(default) or 'none (numpy does not use OpenBLAS)'}",
          file=sys.stderr)
    if name is None:
        print("no other OpenBLAS kernel for this CPU", file=sys.stderr)
        return 3 if args.alternative else 0
    print(f"OpenBLAS kernel with OPENBLAS_CORETYPE={name}: {_describe(used)}", file=sys.stderr)
    if args.alternative:
        print(name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
