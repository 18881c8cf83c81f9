"""Where the chunks of a sweep run: this process (the default), local processes, or a Dask cluster. Every
engine evaluates the same chunks with the same function and returns their columns in chunk order, so the
tables are identical (tests/test_sweep_engines.py). A progress bar (tqdm) counts samples, with a rate and
an ETA."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import numpy as np

from storm_core.sweep._evaluate import ChunkTask, evaluate_chunk

Columns = dict[str, np.ndarray]
#: Called after each finished chunk with ``(chunk index, samples in it)`` (progress, tests).
OnChunk = Callable[[int, int], None]

#: Retries of a chunk on Dask (a worker lost mid-chunk does not count: the scheduler runs it again).
DASK_RETRIES = 3


def _progress(total: int, show: bool, desc: str) -> Any:
    from tqdm import tqdm  # type: ignore[import-untyped]

    return tqdm(total=total, desc=desc, unit="sample", unit_scale=total >= 10_000, disable=not show,
                smoothing=0.1, mininterval=0.5)


def _in_process(tasks: Sequence[ChunkTask]) -> Iterator[tuple[int, Columns]]:
    for i, t in enumerate(tasks):
        yield i, evaluate_chunk(t)


def _processes(tasks: Sequence[ChunkTask], workers: int) -> Iterator[tuple[int, Columns]]:
    from concurrent.futures import ProcessPoolExecutor, as_completed

    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(evaluate_chunk, t): i for i, t in enumerate(tasks)}
        for f in as_completed(futures):
            yield futures[f], f.result()


def _dask(tasks: Sequence[ChunkTask], client: Any) -> Iterator[tuple[int, Columns]]:
    from dask.distributed import as_completed

    futures = client.map(evaluate_chunk, list(tasks), retries=DASK_RETRIES, pure=False)
    index = {f.key: i for i, f in enumerate(futures)}
    try:
        for f in as_completed(futures):  # type: ignore[no-untyped-call]
            yield index[f.key], f.result()
    finally:
        client.cancel(futures)


def local_cluster(n_workers: int = 2, *, memory_limit: str = "2GiB") -> Any:
    """A ``dask.distributed.LocalCluster`` for sweeps: ``n_workers`` processes of one thread on loopback,
    no dashboard; the workers' statistical profiler off and glibc's default malloc trimming kept (Dask sets
    ``MALLOC_TRIM_THRESHOLD_`` in its workers, which makes the sweep's many temporary arrays about twice as
    slow). Close it (a context manager) when done."""
    import dask
    from dask.distributed import LocalCluster

    with dask.config.set({"distributed.worker.profile.enabled": False,
                          "distributed.nanny.pre-spawn-environ": {}}):
        return LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,  # type: ignore[no-untyped-call]
                            host="127.0.0.1", dashboard_address=None, memory_limit=memory_limit)


def connect(address: str) -> Any:
    """A ``dask.distributed.Client`` of the scheduler at ``address`` (``tcp://HOST:PORT``); a scheduler
    that does not answer is a one-line ``ValueError``."""
    try:
        from dask.distributed import Client
    except ImportError:
        raise ValueError("--dask: dask.distributed is not installed (pip install 'dask[distributed]')"
                         ) from None
    try:
        return Client(address, timeout=10)  # type: ignore[no-untyped-call]
    except (OSError, TimeoutError, ValueError) as exc:
        raise ValueError(f"--dask {address}: cannot connect to a Dask scheduler ({exc})") from None


def run_chunks(tasks: Sequence[ChunkTask], *, workers: int = 1, client: Any = None, progress: bool = False,
               on_chunk: OnChunk | None = None) -> list[Columns]:
    """The columns of every chunk, in chunk order: on ``client`` (Dask) if given, else in ``workers``
    local processes (1: this process)."""
    if workers < 1 or workers > (os.cpu_count() or 1) * 8:
        raise ValueError(f"--workers: expected 1..{(os.cpu_count() or 1) * 8}, got {workers}")
    total = sum(len(t) for t in tasks)
    if client is not None:
        stream, desc = _dask(tasks, client), "sweep (dask)"
    elif workers > 1 and len(tasks) > 1:
        stream, desc = _processes(tasks, workers), f"sweep ({workers} processes)"
    else:
        stream, desc = _in_process(tasks), "sweep"
    out: list[Columns | None] = [None] * len(tasks)
    with _progress(total, progress, desc) as bar:
        for i, cols in stream:
            out[i] = cols
            bar.update(len(tasks[i]))
            if on_chunk is not None:
                on_chunk(i, len(tasks[i]))
    missing = [i for i, c in enumerate(out) if c is None]
    if missing:
        raise RuntimeError(f"sweep: chunks {missing[:5]} returned no result")
    return [c for c in out if c is not None]


__all__ = ["DASK_RETRIES", "OnChunk", "connect", "local_cluster", "run_chunks"]
