"""The second run of the numerics tests under another OpenBLAS kernel (issue 10; scripts/blas_kernel.py).

CI (scripts/run.sh) runs ``pytest -m numerics`` again with ``OPENBLAS_CORETYPE`` set to the kernel
one generation below the CPU's default. These tests check that choice on hand-made CPU flag sets,
and that numpy's OpenBLAS (reported by threadpoolctl) then really runs the requested kernel.
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import pytest

SCRIPT = Path(__file__).resolve().parent.parent / "scripts" / "blas_kernel.py"

pytestmark = pytest.mark.numerics


def _script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("blas_kernel", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


blas_kernel = _script()

# Flags (abridged to the ones that matter) of CPUs of each kind.
AVX512 = frozenset("sse4_2 avx avx2 fma avx512f avx512cd avx512bw avx512dq avx512vl".split())  # Xeon
ZEN2 = frozenset("sse4_2 avx avx2 fma".split())  # AMD EPYC Rome: no AVX-512
SANDY = frozenset("sse4_2 avx".split())  # AVX without FMA


@pytest.mark.parametrize(("flags", "default", "expected"), [
    (AVX512, "SkylakeX", ["Haswell", "Sandybridge", "Nehalem"]),
    (AVX512, "SapphireRapids", ["Haswell", "Sandybridge", "Nehalem"]),  # runs SkylakeX's kernels
    (AVX512, "Zen", ["Sandybridge", "Nehalem"]),  # AMD Zen 4 reported as Zen
    (ZEN2, "Zen", ["Sandybridge", "Nehalem"]),
    (ZEN2, "Haswell", ["Sandybridge", "Nehalem"]),
    (SANDY, "Sandybridge", ["Nehalem"]),
    (frozenset({"sse4_2"}), "Nehalem", []),  # nothing older in the list
    (AVX512, "ARMV8", []),  # not an x86 kernel: no alternative
])
def test_candidates_are_older_kernels_the_cpu_supports(flags: frozenset[str], default: str,
                                                       expected: list[str]) -> None:
    assert blas_kernel.candidates(flags, default) == expected


@pytest.mark.parametrize(("kernel", "reported", "ran"), [
    ("Prescott", "Katmai", True),  # numpy's OpenBLAS: Prescott's tables go by the first name, Katmai
    ("Prescott", "Prescott", True),
    ("Core2", "Katmai", True),  # a build without Core2's tables runs Prescott's
    ("Zen", "Haswell", True),
    ("Cooperlake", "SkylakeX", True),
    ("SkylakeX", "SkylakeX", True),
    ("Haswell", "SkylakeX", False),  # a newer kernel: OPENBLAS_CORETYPE was not obeyed
    ("Haswell", "Zen", False),
    ("Nehalem", "Sandybridge", False),
    ("Sandybridge", "Katmai", True),  # falls back all the way
])
def test_openblas_aliases(kernel: str, reported: str, ran: bool) -> None:
    assert blas_kernel.runs(kernel, [{"architecture": reported}]) is ran
    assert (reported.lower() in blas_kernel.reported_names(kernel)) is ran
    assert not blas_kernel.runs(kernel, [])


def test_cpu_flags_reads_the_flags_line(tmp_path: Path) -> None:
    cpuinfo = tmp_path / "cpuinfo"
    cpuinfo.write_text("processor\t: 0\nmodel name\t: X\nflags\t\t: fpu sse4_2 avx2\n\nprocessor\t: 1\n")
    assert blas_kernel.cpu_flags(cpuinfo) == {"fpu", "sse4_2", "avx2"}
    assert blas_kernel.cpu_flags(tmp_path / "missing") == frozenset()


def _architectures(coretype: str | None) -> list[str]:
    """The kernel of each OpenBLAS numpy and scipy load in a fresh interpreter, by threadpoolctl."""
    return [str(lib["architecture"]) for lib in blas_kernel.loaded_kernels(coretype)]


def test_the_alternative_kernel_is_the_one_numpy_then_uses() -> None:
    name, default, used = blas_kernel.alternative()
    if not default:
        pytest.skip("numpy does not use OpenBLAS here")
    if name is None:
        pytest.skip(f"no other OpenBLAS kernel for this CPU (default {default[0]['architecture']})")
    names = blas_kernel.reported_names(name)
    assert not {a.lower() for a in _architectures(None)} & names
    assert {a.lower() for a in _architectures(name)} <= names
    assert {str(lib["architecture"]).lower() for lib in used} <= names
    # and the command line run.sh calls prints just that name
    out = subprocess.run([sys.executable, str(SCRIPT), "--alternative"], capture_output=True, text=True,
                         timeout=300, check=False)
    assert out.returncode == 0 and out.stdout.strip() == name, out.stderr
    assert "OpenBLAS kernel by default:" in out.stderr


def test_this_run_uses_the_requested_kernel() -> None:
    """Under ``OPENBLAS_CORETYPE`` (the second CI run) numpy in this very process runs that kernel."""
    requested = os.environ.get("OPENBLAS_CORETYPE")
    if not requested:
        pytest.skip("OPENBLAS_CORETYPE not set: the default kernel")
    import numpy  # noqa: F401  # loads its OpenBLAS
    from threadpoolctl import threadpool_info

    kernels = [i.get("architecture") for i in threadpool_info() if i.get("internal_api") == "openblas"]
    assert kernels, json.dumps(threadpool_info())
    # under one of its names (OpenBLAS reports Prescott's tables as "Katmai"): blas_kernel.reported_names
    assert {str(k).lower() for k in kernels} <= blas_kernel.reported_names(requested), kernels
