"""Every tolerance of storm_core, named and documented once (the public names of
:mod:`storm_core._tolerances`): rank decisions are relative to the largest singular value, closure
tolerances absolute in radians and the mechanism's length unit. storm_sim takes its tolerances from here.
"""

from storm_core._tolerances import (
    ABSOLUTE_LENGTH_NOISE,
    ANALYSIS_RTOL_RANGE,
    CABLE_ZERO_LENGTH,
    CLOSE_SOLVE_TOL,
    CLOSED_TOL,
    CLOSURE_MARGIN_TOL,
    CLOSURE_TOL,
    COMMON_POINT_TOL,
    DEFAULT_RTOL,
    DIRECTION_TOL,
    FINITE_PITCH_RATIO,
    HAT_ZERO,
    HAT_ZERO_OF_TOL,
    LENGTH_NOISE,
    MIN_EXTENT,
    NEAR_SINGULAR_FACTOR,
    PRINT_ZERO,
    RESOLUTION_OF_TOL,
    ROTATION_SINE,
    SINGULAR_DET,
    SVD_ZERO_COLUMN,
    TENSION_FEAS_TOL,
    VERTEX_TOL,
    ZERO_PITCH_TOL,
    hat_zero,
    kernel_rules,
)

__all__ = [
    # rank decisions
    "DEFAULT_RTOL", "NEAR_SINGULAR_FACTOR", "HAT_ZERO_OF_TOL", "HAT_ZERO", "hat_zero", "ANALYSIS_RTOL_RANGE",
    "FINITE_PITCH_RATIO", "LENGTH_NOISE", "ABSOLUTE_LENGTH_NOISE", "MIN_EXTENT", "RESOLUTION_OF_TOL",
    "SVD_ZERO_COLUMN", "kernel_rules",
    # readable bases
    "DIRECTION_TOL", "ZERO_PITCH_TOL", "COMMON_POINT_TOL", "PRINT_ZERO",
    # loop closure
    "CLOSURE_TOL", "CLOSED_TOL", "CLOSE_SOLVE_TOL", "ROTATION_SINE",
    # cables
    "CLOSURE_MARGIN_TOL", "TENSION_FEAS_TOL", "CABLE_ZERO_LENGTH", "VERTEX_TOL", "SINGULAR_DET",
]
