"""Sweeps: DOF, motion type, constraint and actuation singularities, margins and transmission indices over
a grid or random samples of actuated coordinates and design parameters, on one core, local processes or a
Dask cluster (``storm sweep``; the MuJoCo check of swept samples is :mod:`storm_sim.app`'s)."""

from storm_core.sweep._engines import DASK_RETRIES, connect, local_cluster, run_chunks
from storm_core.sweep._evaluate import CLOSE_ITERATIONS, COLUMNS, ChunkTask, evaluate_chunk, start_guess
from storm_core.sweep._result import SweepResult
from storm_core.sweep._spec import (
    MAX_SAMPLES,
    SWEEP_CHUNK,
    Axis,
    ModelSource,
    Variable,
    grid_samples,
    random_samples,
)
from storm_core.sweep._sweep import nominal_dof, sweep
from storm_core.sweep._transmission import (
    TransmissionPlan,
    pair_index,
    transmission_indices,
    transmission_plan,
)

__all__ = [
    # the sweep and its table
    "sweep", "SweepResult", "COLUMNS", "nominal_dof",
    # what is swept
    "Axis", "ModelSource", "Variable", "grid_samples", "random_samples", "MAX_SAMPLES",
    # chunks and engines
    "SWEEP_CHUNK", "CLOSE_ITERATIONS", "ChunkTask", "evaluate_chunk", "start_guess", "run_chunks", "connect",
    "DASK_RETRIES", "local_cluster",
    # transmission indices (Wang, Liu et al. 2010)
    "TransmissionPlan", "pair_index", "transmission_indices", "transmission_plan",
]
