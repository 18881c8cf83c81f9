"""Public names imported on first use (PEP 562), for the ``__init__`` of every storm_sim package.

``import storm_sim`` and ``storm --help`` must not load MuJoCo, and ``MUJOCO_GL`` has to be chosen
(:func:`storm_sim.render.select_backend`) before MuJoCo's first import; a package that imported its
modules eagerly would break both, and would tie the import order of the packages together (model and
readouts use each other). So each package ``__init__`` maps its public names to the private module each
lives in and imports that module when a name is first read. The same names are imported under
``TYPE_CHECKING`` for mypy; tests/test_public_api.py checks that the two lists agree.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping, Sequence
from typing import Any


def lazy_exports(
    package: str, exports: Mapping[str, str], subpackages: Sequence[str] = ()
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` for ``package``, whose public names live in the modules in ``exports``;
    the ``subpackages`` are imported on first use too (``storm_sim.render`` after ``import storm_sim``)."""

    def getattr_(name: str) -> Any:
        module = exports.get(name)
        if module is not None:
            value = getattr(importlib.import_module(module), name)
        elif name in subpackages:
            value = importlib.import_module(f"{package}.{name}")
        else:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        setattr(sys.modules[package], name, value)  # Later reads find it without this call.
        return value

    def dir_() -> list[str]:
        return sorted({*vars(sys.modules[package]), *exports, *subpackages})

    return getattr_, dir_
