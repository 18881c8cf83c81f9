"""STORM-Sim, MuJoCo side: physics readouts, screw overlays and simulation checks.

The screw-theory math lives in :mod:`storm_core`, which imports no MuJoCo; this package couples it to
MuJoCo models (joint screws from simulation state, cable tensions, platform twists, rendering).
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__: str = version("storm-sim")
except PackageNotFoundError:  # Running from a source tree that was never installed.
    __version__ = "0.0.0+unknown"

from typing import TYPE_CHECKING, Any

# Public names and the private module each lives in. They are imported on first use, so that
# `import storm_sim` (and `storm --help`) does not load MuJoCo.
_EXPORTS: dict[str, str] = {
    "JointScrews": "storm_sim._readouts",
    "body_twist": "storm_sim._readouts",
    "body_twist_jacobian": "storm_sim._readouts",
    "joint_screws": "storm_sim._readouts",
}

if TYPE_CHECKING:
    from storm_sim._readouts import JointScrews as JointScrews
    from storm_sim._readouts import body_twist as body_twist
    from storm_sim._readouts import body_twist_jacobian as body_twist_jacobian
    from storm_sim._readouts import joint_screws as joint_screws


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        import importlib

        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'storm_sim' has no attribute {name!r}")


__all__ = ["__version__", *_EXPORTS]
