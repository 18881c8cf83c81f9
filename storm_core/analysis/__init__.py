"""Mobility and constraint analysis (STORM Sec. II-E, III): one configuration or a batch."""

from storm_core.analysis._analysis import (
    CLOSURE_TOL,
    ActuationAnalysis,
    Analysis,
    BatchAnalysis,
    BatchBases,
    LegAnalysis,
    analyze,
    analyze_batch,
    cgk_count,
    motion_type,
    rotation_count,
)
from storm_core.analysis._single import kernel_available, kernel_line_screws, kernel_null_stack, kernel_svd
from storm_core.analysis._singular import PoseCheck, nearby_analyses, pose_check

__all__ = [
    # one configuration
    "CLOSURE_TOL", "ActuationAnalysis", "Analysis", "LegAnalysis", "analyze",
    # many configurations
    "BatchAnalysis", "BatchBases", "analyze_batch",
    # counts and names
    "cgk_count", "motion_type", "rotation_count",
    # singular poses
    "PoseCheck", "nearby_analyses", "pose_check",
    # the compiled kernel's SVD of small matrices (readouts of simulated states)
    "kernel_available", "kernel_line_screws", "kernel_null_stack", "kernel_svd",
]
