"""The sweep engines give the same table: local processes, a Dask LocalCluster (two workers on loopback),
and a Dask sweep that loses a worker mid-sweep (its chunk runs again; every sample is there)."""

from __future__ import annotations

import os
import signal
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from storm_core.sweep import SweepResult, local_cluster, sweep

OVER = ["leg1.P=-0.04:0.04:6", "height=0.3:0.5:3"]
CHUNK = 4


def _same(a: SweepResult, b: SweepResult) -> None:
    assert a.names == b.names and len(a) == len(b)
    for name in a.names:
        x, y = a[name], b[name]
        if x.dtype.kind == "f":
            np.testing.assert_array_equal(x, y)  # NaN == NaN here; the same chunks give the same bits
        else:
            assert list(x) == list(y), name


@pytest.fixture(scope="module")
def single() -> SweepResult:
    return sweep("3-rps", OVER, chunk=CHUNK)


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    distributed = pytest.importorskip("dask.distributed")
    cluster = local_cluster(2, memory_limit="1GiB")  # two processes of one thread on loopback, no dashboard
    c = distributed.Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


def test_local_processes_give_the_single_process_table(single: SweepResult) -> None:
    _same(single, sweep("3-rps", OVER, chunk=CHUNK, workers=2))


def test_dask_gives_the_single_process_table(single: SweepResult, client: Any) -> None:
    _same(single, sweep("3-rps", OVER, chunk=CHUNK, dask=client))
    address = client.scheduler.address
    _same(single, sweep("3-rps", OVER, chunk=CHUNK, dask=address))


def test_a_worker_killed_mid_sweep_has_its_chunk_retried(single: SweepResult, client: Any) -> None:
    pids = client.run(os.getpid)  # worker address -> process id
    killed: list[tuple[str, int]] = []

    def kill_one(index: int, n: int) -> None:
        if killed:
            return
        # after the first chunk comes back: kill a worker that holds a chunk (lost with it)
        busy = [w for w, keys in client.processing().items() if keys and w in pids]
        if busy:
            os.kill(pids[busy[0]], signal.SIGKILL)
            killed.append((busy[0], len(client.processing()[busy[0]])))

    r = sweep("3-rps", OVER, chunk=CHUNK, dask=client, on_chunk=kill_one)
    assert killed
    assert len(r) == len(single)
    _same(single, r)
