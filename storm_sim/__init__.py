"""STORM-Sim, MuJoCo side: physics readouts, screw overlays and simulation checks.

The screw-theory math lives in :mod:`storm_core`, which imports no MuJoCo; this package couples it to
MuJoCo models (joint screws from simulation state, cable tensions, platform twists, rendering).
"""

from typing import TYPE_CHECKING, Any

from storm_sim._lazy import lazy_exports

# Public names and the subpackage each lives in. They are imported on first use (storm_sim._lazy), so
# that `import storm_sim` (and `storm --help`) does not load MuJoCo.
_EXPORTS: dict[str, str] = {
    "JointScrews": "storm_sim.readouts",
    "body_twist": "storm_sim.readouts",
    "body_twist_jacobian": "storm_sim.readouts",
    "joint_screws": "storm_sim.readouts",
    # Screw overlays and off-screen rendering (issue 5).
    "OverlayStyle": "storm_sim.render",
    "PencilOverlay": "storm_sim.render",
    "PlaneOverlay": "storm_sim.render",
    "ScrewOverlay": "storm_sim.render",
    "OverlayRenderer": "storm_sim.render",
    "RenderBackendError": "storm_sim.render",
    "select_backend": "storm_sim.render",
    "RenderQuality": "storm_sim.render",
    "SceneOverflowError": "storm_sim.render",
    "ScrewOverlayCallback": "storm_sim.render",
    "frame_camera": "storm_sim.render",
    "render_still": "storm_sim.render",
    "screw_overlay_callback": "storm_sim.render",
    "write_png": "storm_sim.render",
    "VideoInfo": "storm_sim.render",
    "render_video": "storm_sim.render",
    # MuJoCo models from mechanisms and back (issue 4, Models).
    "ClosureGaps": "storm_sim.model",
    "Rollout": "storm_sim.model",
    "SimMechanism": "storm_sim.model",
    "build_sim": "storm_sim.model",
    "closure_gaps": "storm_sim.model",
    "menagerie_folders": "storm_sim.model",
    "random_rollout": "storm_sim.model",
    "sim_leg_screws": "storm_sim.model",
    "warning_counts": "storm_sim.model",
    "write_menagerie": "storm_sim.model",
    "mechanism_from_file": "storm_sim.model",
    "load": "storm_sim.model",
    "model_from_mujoco": "storm_sim.model",
    "mechanism_from_mujoco": "storm_sim.model",
    "graph_from_mujoco": "storm_sim.model",
    "loop_gaps": "storm_sim.model",
    "close_loops": "storm_sim.model",
    # Mechanism scenes (overlays from the analysis at the simulated state), videos, the demo (issue 5).
    "GhostStates": "storm_sim.render",
    "scene_camera": "storm_sim.render",
    "RECLOSE_TOL": "storm_sim.render",
    "MechanismScene": "storm_sim.render",
    "SceneOptions": "storm_sim.render",
    "SceneVideo": "storm_sim.render",
    "analysis_overlays": "storm_sim.render",
    "instantaneous_motion": "storm_sim.render",
    "joint_planes": "storm_sim.render",
    "render_mechanism": "storm_sim.render",
    "replay_video": "storm_sim.render",
    "simulate_video": "storm_sim.render",
    "RobotRender": "storm_sim.render",
    "render_robot_file": "storm_sim.render",
    "fit_camera": "storm_sim.render",
    "DemoSettings": "storm_sim.app",
    "run_demo": "storm_sim.app",
    # Validation by simulation (issue 4): readouts, excitation, checks, motion pattern, cables.
    "StateReadout": "storm_sim.readouts",
    "cable_lines": "storm_sim.readouts",
    "read_state": "storm_sim.readouts",
    "tendon_path": "storm_sim.readouts",
    "CoordinateReader": "storm_sim.validation",
    "Excitation": "storm_sim.validation",
    "Probes": "storm_sim.validation",
    "Runs": "storm_sim.validation",
    "Samples": "storm_sim.validation",
    "Scale": "storm_sim.validation",
    "mobility_matrix": "storm_sim.validation",
    "probe": "storm_sim.validation",
    "sample_windows": "storm_sim.validation",
    "simulate": "storm_sim.validation",
    "Check": "storm_sim.validation",
    "Observation": "storm_sim.validation",
    "Prediction": "storm_sim.validation",
    "Thresholds": "storm_sim.validation",
    "Validation": "storm_sim.validation",
    "compare": "storm_sim.validation",
    "full_cycle": "storm_sim.validation",
    "mobility_kind": "storm_sim.validation",
    "observe": "storm_sim.validation",
    "predict": "storm_sim.validation",
    "summary_table": "storm_sim.validation",
    "validate": "storm_sim.validation",
    "MotionPattern": "storm_sim.validation",
    "follow_path": "storm_sim.validation",
    "motion_pattern": "storm_sim.validation",
    "sweep_path": "storm_sim.validation",
    "CableHold": "storm_sim.validation",
    "GiveWay": "storm_sim.validation",
    "cable_checks": "storm_sim.validation",
    "give_way": "storm_sim.validation",
    "hold_wrench": "storm_sim.validation",
    "random_wrenches": "storm_sim.validation",
    "unresisted_direction": "storm_sim.validation",
}

if TYPE_CHECKING:
    __version__: str
    from storm_sim.app import DemoSettings as DemoSettings
    from storm_sim.app import run_demo as run_demo
    from storm_sim.model import ClosureGaps as ClosureGaps
    from storm_sim.model import Rollout as Rollout
    from storm_sim.model import SimMechanism as SimMechanism
    from storm_sim.model import build_sim as build_sim
    from storm_sim.model import close_loops as close_loops
    from storm_sim.model import closure_gaps as closure_gaps
    from storm_sim.model import graph_from_mujoco as graph_from_mujoco
    from storm_sim.model import load as load
    from storm_sim.model import loop_gaps as loop_gaps
    from storm_sim.model import mechanism_from_file as mechanism_from_file
    from storm_sim.model import mechanism_from_mujoco as mechanism_from_mujoco
    from storm_sim.model import menagerie_folders as menagerie_folders
    from storm_sim.model import model_from_mujoco as model_from_mujoco
    from storm_sim.model import random_rollout as random_rollout
    from storm_sim.model import sim_leg_screws as sim_leg_screws
    from storm_sim.model import warning_counts as warning_counts
    from storm_sim.model import write_menagerie as write_menagerie
    from storm_sim.readouts import JointScrews as JointScrews
    from storm_sim.readouts import StateReadout as StateReadout
    from storm_sim.readouts import body_twist as body_twist
    from storm_sim.readouts import body_twist_jacobian as body_twist_jacobian
    from storm_sim.readouts import cable_lines as cable_lines
    from storm_sim.readouts import joint_screws as joint_screws
    from storm_sim.readouts import read_state as read_state
    from storm_sim.readouts import tendon_path as tendon_path
    from storm_sim.render import RECLOSE_TOL as RECLOSE_TOL
    from storm_sim.render import GhostStates as GhostStates
    from storm_sim.render import MechanismScene as MechanismScene
    from storm_sim.render import OverlayRenderer as OverlayRenderer
    from storm_sim.render import OverlayStyle as OverlayStyle
    from storm_sim.render import PencilOverlay as PencilOverlay
    from storm_sim.render import PlaneOverlay as PlaneOverlay
    from storm_sim.render import RenderBackendError as RenderBackendError
    from storm_sim.render import RenderQuality as RenderQuality
    from storm_sim.render import RobotRender as RobotRender
    from storm_sim.render import SceneOptions as SceneOptions
    from storm_sim.render import SceneOverflowError as SceneOverflowError
    from storm_sim.render import SceneVideo as SceneVideo
    from storm_sim.render import ScrewOverlay as ScrewOverlay
    from storm_sim.render import ScrewOverlayCallback as ScrewOverlayCallback
    from storm_sim.render import VideoInfo as VideoInfo
    from storm_sim.render import analysis_overlays as analysis_overlays
    from storm_sim.render import fit_camera as fit_camera
    from storm_sim.render import frame_camera as frame_camera
    from storm_sim.render import instantaneous_motion as instantaneous_motion
    from storm_sim.render import joint_planes as joint_planes
    from storm_sim.render import render_mechanism as render_mechanism
    from storm_sim.render import render_robot_file as render_robot_file
    from storm_sim.render import render_still as render_still
    from storm_sim.render import render_video as render_video
    from storm_sim.render import replay_video as replay_video
    from storm_sim.render import scene_camera as scene_camera
    from storm_sim.render import screw_overlay_callback as screw_overlay_callback
    from storm_sim.render import select_backend as select_backend
    from storm_sim.render import simulate_video as simulate_video
    from storm_sim.render import write_png as write_png
    from storm_sim.validation import CableHold as CableHold
    from storm_sim.validation import Check as Check
    from storm_sim.validation import CoordinateReader as CoordinateReader
    from storm_sim.validation import Excitation as Excitation
    from storm_sim.validation import GiveWay as GiveWay
    from storm_sim.validation import MotionPattern as MotionPattern
    from storm_sim.validation import Observation as Observation
    from storm_sim.validation import Prediction as Prediction
    from storm_sim.validation import Probes as Probes
    from storm_sim.validation import Runs as Runs
    from storm_sim.validation import Samples as Samples
    from storm_sim.validation import Scale as Scale
    from storm_sim.validation import Thresholds as Thresholds
    from storm_sim.validation import Validation as Validation
    from storm_sim.validation import cable_checks as cable_checks
    from storm_sim.validation import compare as compare
    from storm_sim.validation import follow_path as follow_path
    from storm_sim.validation import full_cycle as full_cycle
    from storm_sim.validation import give_way as give_way
    from storm_sim.validation import hold_wrench as hold_wrench
    from storm_sim.validation import mobility_kind as mobility_kind
    from storm_sim.validation import mobility_matrix as mobility_matrix
    from storm_sim.validation import motion_pattern as motion_pattern
    from storm_sim.validation import observe as observe
    from storm_sim.validation import predict as predict
    from storm_sim.validation import probe as probe
    from storm_sim.validation import random_wrenches as random_wrenches
    from storm_sim.validation import sample_windows as sample_windows
    from storm_sim.validation import simulate as simulate
    from storm_sim.validation import summary_table as summary_table
    from storm_sim.validation import sweep_path as sweep_path
    from storm_sim.validation import unresisted_direction as unresisted_direction
    from storm_sim.validation import validate as validate


def _version() -> str:
    # importlib.metadata takes some 50 ms to import: looked up on first use, like the names above.
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("storm-sim")
    except PackageNotFoundError:  # Running from a source tree that was never installed.
        return "0.0.0+unknown"


_exported, __dir__ = lazy_exports(__name__, _EXPORTS)


def __getattr__(name: str) -> Any:
    if name == "__version__":
        globals()["__version__"] = value = _version()
        return value
    return _exported(name)


__all__ = ["__version__", *_EXPORTS]
