"""STORM-Sim, MuJoCo side: physics readouts, screw overlays and simulation checks.

The screw-theory math lives in :mod:`storm_core`, which imports no MuJoCo; this package couples it to
MuJoCo models (joint screws from simulation state, cable tensions, platform twists, rendering).
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__: str = version("storm-sim")
except PackageNotFoundError:  # Running from a source tree that was never installed.
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
