"""Build of the one compiled part, :mod:`storm_core.analysis._kernel`
(the lean single-configuration analysis).

Everything else is in pyproject.toml. The extension is optional: without a C compiler the install goes on
and the reference path (:func:`storm_core.analysis._run._run`) computes the same in Python (slower).
``scripts/run.sh`` installs the compiler on Debian, and a test checks that the kernel is installed.
"""

from setuptools import Extension, setup

setup(
    ext_modules=[
        Extension(
            "storm_core.analysis._kernel",
            sources=["storm_core/analysis/_kernel.c"],
            extra_compile_args=["-O2", "-std=c99"],
            optional=True,
        )
    ]
)
