"""Build of the one compiled part, :mod:`storm_core.analysis._kernel`
(the lean single-configuration analysis and the batch analysis).

Everything else is in pyproject.toml. The extension is optional: without a C compiler the install goes on
and the reference path (:func:`storm_core.analysis._run._run`) computes the same in Python (slower).
``scripts/run.sh`` installs the compiler on Debian, and a test checks that the kernel is installed.
``-fno-math-errno`` lets sqrt compile to one instruction (nothing reads errno); no flag changes rounding.
The module carries the hash of the sources it was built from (:func:`kernel_source_hash`, the same
function storm_core uses): an in-place build left from older sources is then recognised and not used.
"""

import hashlib
from pathlib import Path

from setuptools import Extension, setup

KERNEL_DIR = Path(__file__).resolve().parent / "storm_core" / "analysis"


def kernel_source_hash(folder: Path) -> str:
    """SHA-256 (hex, first 16) of the kernel's C sources and header in ``folder``, by file name order
    (storm_core.analysis._single computes the same)."""
    digest = hashlib.sha256()
    for path in sorted([*folder.glob("_kernel*.c"), *folder.glob("_kernel*.h")], key=lambda p: p.name):
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


setup(
    ext_modules=[
        Extension(
            "storm_core.analysis._kernel",
            sources=[
                "storm_core/analysis/_kernel.c",
                "storm_core/analysis/_kernel_kin.c",
                "storm_core/analysis/_kernel_batch.c",
                "storm_core/analysis/_kernel_cables.c",
                "storm_core/analysis/_kernel_describe.c",
                "storm_core/analysis/_kernel_read.c",
                "storm_core/analysis/_kernel_text.c",
            ],
            depends=["storm_core/analysis/_kernel.h"],
            extra_compile_args=["-O3", "-std=c99", "-fno-math-errno",
                                f'-DSTORM_KERNEL_SOURCE="{kernel_source_hash(KERNEL_DIR)}"'],
            optional=True,
        )
    ]
)
