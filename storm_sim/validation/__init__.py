"""Validation by simulation: predicted mobility, motion patterns and cable force closure checked in MuJoCo.

Names are imported on first use (:mod:`storm_sim._lazy`): importing this package loads no MuJoCo.
"""

from typing import TYPE_CHECKING

from storm_sim._lazy import lazy_exports

if TYPE_CHECKING:
    from storm_sim.validation._cable_sim import CableHold as CableHold
    from storm_sim.validation._cable_sim import GiveWay as GiveWay
    from storm_sim.validation._cable_sim import cable_checks as cable_checks
    from storm_sim.validation._cable_sim import give_way as give_way
    from storm_sim.validation._cable_sim import hold_wrench as hold_wrench
    from storm_sim.validation._cable_sim import random_wrenches as random_wrenches
    from storm_sim.validation._cable_sim import unresisted_direction as unresisted_direction
    from storm_sim.validation._check import Check as Check
    from storm_sim.validation._check import Thresholds as Thresholds
    from storm_sim.validation._compare import compare as compare
    from storm_sim.validation._motion import Excitation as Excitation
    from storm_sim.validation._motion import Runs as Runs
    from storm_sim.validation._motion import Scale as Scale
    from storm_sim.validation._motion import mechanism_scale as mechanism_scale
    from storm_sim.validation._motion import mobility_matrix as mobility_matrix
    from storm_sim.validation._motion import simulate as simulate
    from storm_sim.validation._observation import Observation as Observation
    from storm_sim.validation._observation import full_cycle as full_cycle
    from storm_sim.validation._observation import mobility_kind as mobility_kind
    from storm_sim.validation._observation import observe as observe
    from storm_sim.validation._pattern import MotionPattern as MotionPattern
    from storm_sim.validation._pattern import follow_path as follow_path
    from storm_sim.validation._pattern import motion_pattern as motion_pattern
    from storm_sim.validation._pattern import sweep_path as sweep_path
    from storm_sim.validation._prediction import Prediction as Prediction
    from storm_sim.validation._probe import Probes as Probes
    from storm_sim.validation._probe import probe as probe
    from storm_sim.validation._validation import Validation as Validation
    from storm_sim.validation._validation import open_target as open_target
    from storm_sim.validation._validation import predict as predict
    from storm_sim.validation._validation import summary_table as summary_table
    from storm_sim.validation._validation import validate as validate
    from storm_sim.validation._windows import CoordinateReader as CoordinateReader
    from storm_sim.validation._windows import Samples as Samples
    from storm_sim.validation._windows import sample_windows as sample_windows

#: Public name -> the private module it lives in.
_EXPORTS: dict[str, str] = {
    "CoordinateReader": "storm_sim.validation._windows",
    "Excitation": "storm_sim.validation._motion",
    "Probes": "storm_sim.validation._probe",
    "Runs": "storm_sim.validation._motion",
    "Samples": "storm_sim.validation._windows",
    "Scale": "storm_sim.validation._motion",
    "mechanism_scale": "storm_sim.validation._motion",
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
    "open_target": "storm_sim.validation._validation",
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
    "give_way": "storm_sim.validation._cable_sim",
    "hold_wrench": "storm_sim.validation._cable_sim",
    "random_wrenches": "storm_sim.validation._cable_sim",
    "unresisted_direction": "storm_sim.validation._cable_sim",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
__all__ = list(_EXPORTS)
