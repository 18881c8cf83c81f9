"""The sweep entry point, :func:`sweep`: samples (a grid or random) over actuated coordinates and design
parameters, split into chunks, evaluated on an engine, joined into one :class:`SweepResult`."""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from storm_core.analysis import analyze_batch
from storm_core.mechanism import Mechanism
from storm_core.sweep._engines import OnChunk, connect, run_chunks
from storm_core.sweep._evaluate import ChunkTask
from storm_core.sweep._result import SweepResult, joined
from storm_core.sweep._spec import (
    SWEEP_CHUNK,
    Axis,
    ModelSource,
    grid_samples,
    random_samples,
    variables_of,
)

PathLike = str | os.PathLike[str]


def nominal_dof(source: ModelSource) -> int:
    """The DOF at the reference configuration of the default design (the registered model's literature
    value when it has one): a sample with another DOF is constraint singular."""
    mech = source.build()
    return int(analyze_batch(mech, np.zeros((1, mech.nq))).dof[0])


def sweep(model: str | PathLike | Mechanism, over: Sequence[str | Axis], *, samples: int | None = None,
          seed: int = 0, workers: int = 1, dask: Any = None, chunk: int = SWEEP_CHUNK, progress: bool = False,
          transmission: bool = True, on_chunk: OnChunk | None = None) -> SweepResult:
    """Sweep ``model`` (a registered name, a mechanism XML / URDF / SDF file, or a :class:`Mechanism`) over
    the axes ``over`` (``"leg1.P=-0.05:0.05:11"``, ``"height=0.3:0.6:4"``, or :class:`Axis`): a grid (every
    axis with its number of points), or ``samples`` random samples (``seed``; axes ``"name=lo:hi"``).

    Unswept actuated coordinates stay at 0 and unswept design parameters at their defaults. Engines:
    ``workers`` local processes (1: this process), or ``dask``: a ``dask.distributed.Client`` or a
    scheduler address ``"tcp://HOST:PORT"``. ``chunk`` samples per task; ``progress``: a tqdm bar on
    stderr; ``transmission=False`` skips the transmission indices (NaN; about a fifth of a 3-RPS sweep).
    The table is the same for every engine (see :class:`SweepResult` for the columns).
    """
    source = ModelSource.of(model)
    axes = tuple(a if isinstance(a, Axis) else Axis.parse(a) for a in over)
    if not axes:
        raise ValueError("--over: give at least one NAME=LOW:HIGH[:N] to sweep")
    if not 1 <= chunk <= 1_000_000:
        raise ValueError(f"chunk: expected 1..1000000 samples, got {chunk}")
    reference = source.build()
    variables = variables_of(source, reference, axes)
    if samples is None:
        values, sampling = grid_samples(axes), "grid"
    else:
        values, sampling = random_samples(axes, samples, seed), f"random (seed {seed})"
    dof = nominal_dof(source)
    tasks = [ChunkTask(source, variables, a, values[a : a + chunk], dof, transmission)
             for a in range(0, len(values), chunk)]
    client = connect(dask) if isinstance(dask, str) else dask
    try:
        parts = run_chunks(tasks, workers=workers, client=client, progress=progress, on_chunk=on_chunk)
    finally:
        if isinstance(dask, str):
            client.close()
    return joined(source.name, variables, parts, dof, sampling)


__all__ = ["nominal_dof", "sweep"]
