"""Cable-driven chains: cable wrenches, structure matrix, force closure, tensions."""

from storm_core.cables._cables import (
    CLOSURE_MARGIN_TOL,
    TENSION_FEAS_TOL,
    BatchForceClosure,
    ForceClosure,
    TensionDistribution,
    batch_force_closure,
    cable_wrench,
    force_closure,
    structure_matrix,
    tensions_for_torque,
    tensions_for_wrench,
    torques_for_wrench,
)

__all__ = [
    # wrenches and the structure matrix
    "cable_wrench", "structure_matrix", "torques_for_wrench",
    # force closure
    "CLOSURE_MARGIN_TOL", "BatchForceClosure", "ForceClosure", "batch_force_closure", "force_closure",
    # tension distribution
    "TENSION_FEAS_TOL", "TensionDistribution", "tensions_for_torque", "tensions_for_wrench",
]
