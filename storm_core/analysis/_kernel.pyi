"""Type stub of the compiled kernel (storm_core/analysis/_kernel.c, _kernel_kin.c, _kernel_batch.c,
_kernel_cables.c, _kernel_describe.c, _kernel_read.c, _kernel_text.c): the lean single-configuration
analysis, the batch analysis, a cable chain at one configuration and the readable bases of screw systems."""

from typing import Any

import numpy as np
import numpy.typing as npt

source_hash: str

def svd(
    a: npt.NDArray[np.float64],
    m: int,
    n: int,
    zero_column: float,
    s: npt.NDArray[np.float64],
    vh: npt.NDArray[np.float64],
    /,
) -> int: ...
def null_stack(
    rows: npt.NDArray[np.float64],
    count: int,
    m: int,
    tol: float,
    zero_column: float,
    vh: npt.NDArray[np.float64],
    order: npt.NDArray[np.int64],
    s: npt.NDArray[np.float64],
    /,
) -> int: ...
def line_screws(
    axis: npt.NDArray[np.float64],
    anchor: npt.NDArray[np.float64],
    steps: npt.NDArray[np.int64],
    joints: npt.NDArray[np.int64],
    lin: npt.NDArray[np.int64],
    rev: npt.NDArray[np.float64],
    coef: npt.NDArray[np.float64],
    centre: npt.NDArray[np.float64],
    out: npt.NDArray[np.float64],
    /,
) -> None: ...
def rotation_log(
    rot: npt.NDArray[np.float64], rotation_sine: float, out: npt.NDArray[np.float64], /
) -> None: ...
def run(
    sizes: npt.NDArray[np.int64],
    ints: npt.NDArray[np.int64],
    reals: npt.NDArray[np.float64],
    q: npt.NDArray[np.float64],
    tol: float,
    rules: npt.NDArray[np.float64],
    screws: npt.NDArray[np.float64],
    poses: npt.NDArray[np.float64],
    constraints: npt.NDArray[np.float64],
    twists: npt.NDArray[np.float64],
    subs: npt.NDArray[np.float64],
    iout: npt.NDArray[np.int64],
    fout: npt.NDArray[np.float64],
    world: npt.NDArray[np.float64],
    /,
) -> int: ...
def cable_statics(
    sizes: npt.NDArray[np.int64],
    ints: npt.NDArray[np.int64],
    reals: npt.NDArray[np.float64],
    q: npt.NDArray[np.float64],
    rules: npt.NDArray[np.float64],
    cable_ints: npt.NDArray[np.int64],
    cable_reals: npt.NDArray[np.float64],
    twists: npt.NDArray[np.float64],
    ends: npt.NDArray[np.float64],
    wrenches: npt.NDArray[np.float64],
    structure: npt.NDArray[np.float64],
    /,
) -> int: ...
def batch(
    sizes: npt.NDArray[np.int64],
    ints: npt.NDArray[np.int64],
    reals: npt.NDArray[np.float64],
    qs: npt.NDArray[np.float64],
    n: int,
    tol: float,
    rules: npt.NDArray[np.float64],
    systems: npt.NDArray[np.int64],
    locked: bool,
    out_i: npt.NDArray[np.int64],
    out_f: npt.NDArray[np.float64],
    /,
) -> int: ...
def force_closure(
    a: npt.NDArray[np.float64],
    n: int,
    m: int,
    tol: float,
    vertex_tol: float,
    zero_column: float,
    null_vector: npt.NDArray[np.float64],
    numbers: npt.NDArray[np.float64],
    zero_rows: npt.NDArray[np.int64],
    /,
) -> int: ...
def tensions(
    a: npt.NDArray[np.float64],
    n: int,
    m: int,
    tau: npt.NDArray[np.float64],
    lo: npt.NDArray[np.float64],
    hi: npt.NDArray[np.float64],
    row_tol: float,
    vertex_tol: float,
    singular_det: float,
    t: npt.NDArray[np.float64],
    numbers: npt.NDArray[np.float64],
    /,
) -> int: ...
def describe(
    rows: npt.NDArray[np.float64],
    systems: npt.NDArray[np.int64],
    refs: npt.NDArray[np.float64],
    rules: npt.NDArray[np.float64],
    numbers: npt.NDArray[np.float64],
    coords: npt.NDArray[np.float64],
    views: tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]],
    cls: type,
    words: tuple[str, ...],
    /,
) -> tuple[list[tuple[Any, ...]], list[npt.NDArray[np.float64]]] | None: ...
def format_numbers(values: npt.NDArray[np.float64], /) -> list[str]: ...
def generators(
    rows: npt.NDArray[np.float64],
    count: int,
    k: int,
    origin: npt.NDArray[np.float64],
    out: npt.NDArray[np.float64],
    counts: npt.NDArray[np.int64],
    /,
) -> None: ...
def joint_points(
    poses: npt.NDArray[np.float64],
    count: int,
    index: npt.NDArray[np.int64],
    local: npt.NDArray[np.float64],
    origin: npt.NDArray[np.float64],
    weights: npt.NDArray[np.float64],
    n_refs: int,
    points: npt.NDArray[np.float64],
    refs: npt.NDArray[np.float64],
    /,
) -> None: ...
