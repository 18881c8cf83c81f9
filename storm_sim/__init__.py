"""STORM-Sim, MuJoCo side: physics readouts, screw overlays and simulation checks.

The screw-theory math lives in :mod:`storm_core`, which imports no MuJoCo; this package couples it to
MuJoCo models (joint screws from simulation state, cable tensions, platform twists, rendering).
"""

from typing import TYPE_CHECKING, Any

# Public names and the private module each lives in. They are imported on first use, so that
# `import storm_sim` (and `storm --help`) does not load MuJoCo.
_EXPORTS: dict[str, str] = {
    "JointScrews": "storm_sim.readouts._readouts",
    "body_twist": "storm_sim.readouts._readouts",
    "body_twist_jacobian": "storm_sim.readouts._readouts",
    "joint_screws": "storm_sim.readouts._readouts",
    # Screw overlays and off-screen rendering (issue 5).
    "OverlayStyle": "storm_sim.render._overlay",
    "PencilOverlay": "storm_sim.render._overlay",
    "PlaneOverlay": "storm_sim.render._overlay",
    "ScrewOverlay": "storm_sim.render._overlay",
    "OverlayRenderer": "storm_sim.render._render",
    "RenderBackendError": "storm_sim.render._gl",
    "select_backend": "storm_sim.render._gl",
    "RenderQuality": "storm_sim.render._render",
    "SceneOverflowError": "storm_sim.render._render",
    "ScrewOverlayCallback": "storm_sim.render._render",
    "frame_camera": "storm_sim.render._render",
    "render_still": "storm_sim.render._render",
    "screw_overlay_callback": "storm_sim.render._render",
    "write_png": "storm_sim.render._render",
    "VideoInfo": "storm_sim.render._video",
    "render_video": "storm_sim.render._video",
    # MuJoCo models from mechanisms and back (issue 4, Models).
    "ClosureGaps": "storm_sim.model._mjcf",
    "Rollout": "storm_sim.model._mjcf",
    "SimMechanism": "storm_sim.model._mjcf",
    "build_sim": "storm_sim.model._mjcf",
    "closure_gaps": "storm_sim.model._mjcf",
    "menagerie_folders": "storm_sim.model._mjcf",
    "random_rollout": "storm_sim.model._mjcf",
    "sim_leg_screws": "storm_sim.model._mjcf",
    "warning_counts": "storm_sim.model._mjcf",
    "write_menagerie": "storm_sim.model._mjcf",
    "mechanism_from_file": "storm_sim.model._from_mujoco",
    "load": "storm_sim.model._load",
    "model_from_mujoco": "storm_sim.model._load",
    "mechanism_from_mujoco": "storm_sim.model._from_mujoco",
    "graph_from_mujoco": "storm_sim.model._from_mujoco",
    "loop_gaps": "storm_sim.model._from_mujoco",
    "close_loops": "storm_sim.model._from_mujoco",
    # Mechanism scenes (overlays from the analysis at the simulated state), videos, the demo (issue 5).
    "GhostStates": "storm_sim.render._scenes",
    "scene_camera": "storm_sim.render._scenes",
    "RECLOSE_TOL": "storm_sim.render._scenes",
    "MechanismScene": "storm_sim.render._scenes",
    "SceneOptions": "storm_sim.render._scenes",
    "SceneVideo": "storm_sim.render._scenes",
    "analysis_overlays": "storm_sim.render._scenes",
    "instantaneous_motion": "storm_sim.render._scenes",
    "joint_planes": "storm_sim.render._scenes",
    "render_mechanism": "storm_sim.render._scenes",
    "replay_video": "storm_sim.render._scenes",
    "simulate_video": "storm_sim.render._scenes",
    "RobotRender": "storm_sim.render._foreign",
    "render_robot_file": "storm_sim.render._foreign",
    "fit_camera": "storm_sim.render._framing",
    "DemoSettings": "storm_sim.app._demo",
    "run_demo": "storm_sim.app._demo",
    # Validation by simulation (issue 4): readouts, excitation, checks, motion pattern, cables.
    "StateReadout": "storm_sim.readouts._state",
    "cable_lines": "storm_sim.readouts._state",
    "read_state": "storm_sim.readouts._state",
    "tendon_path": "storm_sim.readouts._state",
    "CoordinateReader": "storm_sim.validation._windows",
    "Excitation": "storm_sim.validation._motion",
    "Probes": "storm_sim.validation._probe",
    "Runs": "storm_sim.validation._motion",
    "Samples": "storm_sim.validation._windows",
    "Scale": "storm_sim.validation._motion",
    "mobility_matrix": "storm_sim.validation._motion",
    "probe": "storm_sim.validation._probe",
    "sample_windows": "storm_sim.validation._windows",
    "simulate": "storm_sim.validation._motion",
    "Check": "storm_sim.validation._check",
    "Observation": "storm_sim.validation._observation",
    "Prediction": "storm_sim.validation._prediction",
    "Thresholds": "storm_sim.validation._check",
    "Validation": "storm_sim.validation._validation",
    "compare": "storm_sim.validation._compare",
    "full_cycle": "storm_sim.validation._observation",
    "mobility_kind": "storm_sim.validation._observation",
    "observe": "storm_sim.validation._observation",
    "predict": "storm_sim.validation._validation",
    "summary_table": "storm_sim.validation._validation",
    "validate": "storm_sim.validation._validation",
    "MotionPattern": "storm_sim.validation._pattern",
    "follow_path": "storm_sim.validation._pattern",
    "motion_pattern": "storm_sim.validation._pattern",
    "sweep_path": "storm_sim.validation._pattern",
    "CableHold": "storm_sim.validation._cable_sim",
    "GiveWay": "storm_sim.validation._cable_sim",
    "cable_checks": "storm_sim.validation._cable_sim",
    "chain_statics": "storm_sim.validation._cable_sim",
    "give_way": "storm_sim.validation._cable_sim",
    "hold_wrench": "storm_sim.validation._cable_sim",
    "random_wrenches": "storm_sim.validation._cable_sim",
    "unresisted_direction": "storm_sim.validation._cable_sim",
}

if TYPE_CHECKING:
    __version__: str
    from storm_sim.readouts._readouts import JointScrews as JointScrews
    from storm_sim.readouts._readouts import body_twist as body_twist
    from storm_sim.readouts._readouts import body_twist_jacobian as body_twist_jacobian
    from storm_sim.readouts._readouts import joint_screws as joint_screws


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
