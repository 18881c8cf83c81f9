"""STORM-Sim, MuJoCo side: physics readouts, screw overlays and simulation checks.

The screw-theory math lives in :mod:`storm_core`, which imports no MuJoCo; this package couples it to
MuJoCo models (joint screws from simulation state, cable tensions, platform twists, rendering). The top
level holds what a user calls: :func:`build_sim` and :func:`load` (models), the readouts, the overlays
and scenes with :func:`render_mechanism` / :func:`simulate_video` (pictures), :func:`validate`. Everything
else is public in its subpackage: :mod:`storm_sim.model`, :mod:`storm_sim.readouts`,
:mod:`storm_sim.render`, :mod:`storm_sim.validation`, :mod:`storm_sim.app` (the ``storm`` command and
the demo); ``import storm_sim`` makes them reachable as attributes too.
"""

from typing import TYPE_CHECKING, Any

from storm_sim._lazy import lazy_exports

#: The subpackages, imported on first use like the names below.
SUBPACKAGES = ("model", "readouts", "render", "validation", "app")

# Public names and the subpackage each lives in. They are imported on first use (storm_sim._lazy), so
# that `import storm_sim` (and `storm --help`) does not load MuJoCo.
_EXPORTS: dict[str, str] = {
    # MuJoCo models of mechanisms, and mechanisms read from MuJoCo files.
    "SimMechanism": "storm_sim.model",
    "build_sim": "storm_sim.model",
    "load": "storm_sim.model",
    "mechanism_from_file": "storm_sim.model",
    "write_menagerie": "storm_sim.model",
    # Screw readouts of a simulated state.
    "JointScrews": "storm_sim.readouts",
    "body_twist": "storm_sim.readouts",
    "joint_screws": "storm_sim.readouts",
    "StateReadout": "storm_sim.readouts",
    "read_state": "storm_sim.readouts",
    # Screw overlays (STORM Table I), stills and videos.
    "OverlayStyle": "storm_sim.render",
    "PencilOverlay": "storm_sim.render",
    "PlaneOverlay": "storm_sim.render",
    "ScrewOverlay": "storm_sim.render",
    "OverlayRenderer": "storm_sim.render",
    "RenderQuality": "storm_sim.render",
    "ScrewOverlayCallback": "storm_sim.render",
    "RenderBackendError": "storm_sim.render",
    "render_still": "storm_sim.render",
    "VideoInfo": "storm_sim.render",
    "render_video": "storm_sim.render",
    "MechanismScene": "storm_sim.render",
    "SceneOptions": "storm_sim.render",
    "SceneVideo": "storm_sim.render",
    "render_mechanism": "storm_sim.render",
    "replay_video": "storm_sim.render",
    "simulate_video": "storm_sim.render",
    # Validation by simulation.
    "Check": "storm_sim.validation",
    "Excitation": "storm_sim.validation",
    "Thresholds": "storm_sim.validation",
    "Validation": "storm_sim.validation",
    "validate": "storm_sim.validation",
}

if TYPE_CHECKING:
    __version__: str
    from storm_sim.model import SimMechanism as SimMechanism
    from storm_sim.model import build_sim as build_sim
    from storm_sim.model import load as load
    from storm_sim.model import mechanism_from_file as mechanism_from_file
    from storm_sim.model import write_menagerie as write_menagerie
    from storm_sim.readouts import JointScrews as JointScrews
    from storm_sim.readouts import StateReadout as StateReadout
    from storm_sim.readouts import body_twist as body_twist
    from storm_sim.readouts import joint_screws as joint_screws
    from storm_sim.readouts import read_state as read_state
    from storm_sim.render import MechanismScene as MechanismScene
    from storm_sim.render import OverlayRenderer as OverlayRenderer
    from storm_sim.render import OverlayStyle as OverlayStyle
    from storm_sim.render import PencilOverlay as PencilOverlay
    from storm_sim.render import PlaneOverlay as PlaneOverlay
    from storm_sim.render import RenderBackendError as RenderBackendError
    from storm_sim.render import RenderQuality as RenderQuality
    from storm_sim.render import SceneOptions as SceneOptions
    from storm_sim.render import SceneVideo as SceneVideo
    from storm_sim.render import ScrewOverlay as ScrewOverlay
    from storm_sim.render import ScrewOverlayCallback as ScrewOverlayCallback
    from storm_sim.render import VideoInfo as VideoInfo
    from storm_sim.render import render_mechanism as render_mechanism
    from storm_sim.render import render_still as render_still
    from storm_sim.render import render_video as render_video
    from storm_sim.render import replay_video as replay_video
    from storm_sim.render import simulate_video as simulate_video
    from storm_sim.validation import Check as Check
    from storm_sim.validation import Excitation as Excitation
    from storm_sim.validation import Thresholds as Thresholds
    from storm_sim.validation import Validation as Validation
    from storm_sim.validation import validate as validate


def _version() -> str:
    # importlib.metadata takes some 50 ms to import: looked up on first use, like the names above.
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("storm-sim")
    except PackageNotFoundError:  # Running from a source tree that was never installed.
        return "0.0.0+unknown"


_exported, __dir__ = lazy_exports(__name__, _EXPORTS, SUBPACKAGES)


def __getattr__(name: str) -> Any:
    if name == "__version__":
        globals()["__version__"] = value = _version()
        return value
    return _exported(name)


__all__ = ["__version__", *_EXPORTS]
