"""Build of the one compiled part, :mod:`storm_core.analysis._kernel`
(the lean single-configuration analysis and the batch analysis).

Everything else is in pyproject.toml. The extension is optional: without a C compiler the install goes on
and the reference path (:func:`storm_core.analysis._run._run`) computes the same in Python (slower).
``scripts/run.sh`` installs the compiler on Debian, and a test checks that the kernel is installed.
``-fno-math-errno`` lets sqrt compile to one instruction (nothing reads errno); no flag changes rounding.
"""

from setuptools import Extension, setup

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
            extra_compile_args=["-O3", "-std=c99", "-fno-math-errno"],
            optional=True,
        )
    ]
)
