"""STORM-Sim, MuJoCo side: physics readouts, screw overlays and simulation checks.

The screw-theory math lives in :mod:`storm_core`, which imports no MuJoCo; this package couples it to
MuJoCo models (joint screws from simulation state, cable tensions, platform twists, rendering).
"""

from typing import TYPE_CHECKING, Any

# Public names and the private module each lives in. They are imported on first use, so that
# `import storm_sim` (and `storm --help`) does not load MuJoCo.
_EXPORTS: dict[str, str] = {
    "JointScrews": "storm_sim._readouts",
    "body_twist": "storm_sim._readouts",
    "body_twist_jacobian": "storm_sim._readouts",
    "joint_screws": "storm_sim._readouts",
    # Screw overlays and off-screen rendering (issue 5).
    "OverlayStyle": "storm_sim._overlay",
    "PencilOverlay": "storm_sim._overlay",
    "PlaneOverlay": "storm_sim._overlay",
    "ScrewOverlay": "storm_sim._overlay",
    "OverlayRenderer": "storm_sim._render",
    "RenderBackendError": "storm_sim._gl",
    "select_backend": "storm_sim._gl",
    "RenderQuality": "storm_sim._render",
    "SceneOverflowError": "storm_sim._render",
    "ScrewOverlayCallback": "storm_sim._render",
    "frame_camera": "storm_sim._render",
    "render_still": "storm_sim._render",
    "screw_overlay_callback": "storm_sim._render",
    "write_png": "storm_sim._render",
    "VideoInfo": "storm_sim._video",
    "render_video": "storm_sim._video",
    # MuJoCo models from mechanisms and back (issue 4, Models).
    "ClosureGaps": "storm_sim._mjcf",
    "Rollout": "storm_sim._mjcf",
    "SimMechanism": "storm_sim._mjcf",
    "build_sim": "storm_sim._mjcf",
    "closure_gaps": "storm_sim._mjcf",
    "menagerie_folders": "storm_sim._mjcf",
    "random_rollout": "storm_sim._mjcf",
    "sim_leg_screws": "storm_sim._mjcf",
    "warning_counts": "storm_sim._mjcf",
    "write_menagerie": "storm_sim._mjcf",
    "mechanism_from_file": "storm_sim._from_mujoco",
    "load": "storm_sim._load",
    "model_from_mujoco": "storm_sim._load",
    "mechanism_from_mujoco": "storm_sim._from_mujoco",
    "graph_from_mujoco": "storm_sim._from_mujoco",
    "loop_gaps": "storm_sim._from_mujoco",
    "close_loops": "storm_sim._from_mujoco",
    # Mechanism scenes (overlays from the analysis at the simulated state), videos, the demo (issue 5).
    "GhostStates": "storm_sim._scenes",
    "scene_camera": "storm_sim._scenes",
    "RECLOSE_TOL": "storm_sim._scenes",
    "MechanismScene": "storm_sim._scenes",
    "SceneOptions": "storm_sim._scenes",
    "SceneVideo": "storm_sim._scenes",
    "analysis_overlays": "storm_sim._scenes",
    "instantaneous_motion": "storm_sim._scenes",
    "joint_planes": "storm_sim._scenes",
    "render_mechanism": "storm_sim._scenes",
    "replay_video": "storm_sim._scenes",
    "simulate_video": "storm_sim._scenes",
    "RobotRender": "storm_sim._foreign",
    "render_robot_file": "storm_sim._foreign",
    "fit_camera": "storm_sim._framing",
    "DemoSettings": "storm_sim._demo",
    "run_demo": "storm_sim._demo",
    # Validation by simulation (issue 4): readouts, excitation, checks, motion pattern, cables.
    "StateReadout": "storm_sim._state",
    "cable_lines": "storm_sim._state",
    "read_state": "storm_sim._state",
    "tendon_path": "storm_sim._state",
    "CoordinateReader": "storm_sim._motion",
    "Excitation": "storm_sim._motion",
    "Probes": "storm_sim._motion",
    "Runs": "storm_sim._motion",
    "Samples": "storm_sim._motion",
    "Scale": "storm_sim._motion",
    "mobility_matrix": "storm_sim._motion",
    "probe": "storm_sim._motion",
    "sample_windows": "storm_sim._motion",
    "simulate": "storm_sim._motion",
    "Check": "storm_sim._validation",
    "Observation": "storm_sim._validation",
    "Prediction": "storm_sim._validation",
    "Thresholds": "storm_sim._validation",
    "Validation": "storm_sim._validation",
    "compare": "storm_sim._validation",
    "full_cycle": "storm_sim._validation",
    "mobility_kind": "storm_sim._validation",
    "observe": "storm_sim._validation",
    "predict": "storm_sim._validation",
    "summary_table": "storm_sim._validation",
    "validate": "storm_sim._validation",
    "MotionPattern": "storm_sim._pattern",
    "follow_path": "storm_sim._pattern",
    "motion_pattern": "storm_sim._pattern",
    "sweep_path": "storm_sim._pattern",
    "CableHold": "storm_sim._cable_sim",
    "GiveWay": "storm_sim._cable_sim",
    "cable_checks": "storm_sim._cable_sim",
    "chain_statics": "storm_sim._cable_sim",
    "give_way": "storm_sim._cable_sim",
    "hold_wrench": "storm_sim._cable_sim",
    "random_wrenches": "storm_sim._cable_sim",
    "unresisted_direction": "storm_sim._cable_sim",
}

if TYPE_CHECKING:
    __version__: str
    from storm_sim._readouts import JointScrews as JointScrews
    from storm_sim._readouts import body_twist as body_twist
    from storm_sim._readouts import body_twist_jacobian as body_twist_jacobian
    from storm_sim._readouts import joint_screws as joint_screws


def _version() -> str:
    # importlib.metadata takes some 50 ms to import: looked up on first use, like the names above.
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("storm-sim")
    except PackageNotFoundError:  # Running from a source tree that was never installed.
        return "0.0.0+unknown"


def __getattr__(name: str) -> Any:
    if name == "__version__":
        globals()["__version__"] = value = _version()
        return value
    if name in _EXPORTS:
        import importlib

        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'storm_sim' has no attribute {name!r}")


__all__ = ["__version__", *_EXPORTS]
