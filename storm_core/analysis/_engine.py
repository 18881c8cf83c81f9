"""The one engine behind :func:`storm_core.analyze` and :func:`storm_core.analyze_batch`.

Three implementations compute the same analysis, all as the one raw result :class:`_Raw`:

* ``"reference"`` — :func:`storm_core.analysis._run._run`, Python and numpy: every method ("svd",
  "cofactor", "exact"), every mechanism (sub-loops, couplings), any number of configurations, every system.
  It is the oracle the two others are tested against, and the fallback of an install without a C compiler.
* ``"kernel"`` — :func:`storm_core.analysis._single.single`, the compiled kernel: one configuration, method
  "svd", the free systems (the locked ones and a hybrid's end effector are computed on first access by the
  reference path); not with couplings or beyond its fixed buffers.
* ``"batch"`` — :func:`storm_core.analysis._fast.fast_batch`, the compiled kernel's batch: many
  configurations, method "cofactor", the orders and margins only (no bases); not with sub-loops or
  couplings.

:func:`choose` is the one place that says which of them runs; :func:`compute` runs it. Forcing a path
(``path=``, for the tests and benchmarks) that does not apply is an error, never a silent fallback.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from storm_core._validate import FloatArray
from storm_core.analysis._fast import batch_available, fast_batch
from storm_core.analysis._results import _Parts, _RunParts, _SingleParts
from storm_core.analysis._run import SUMMARY, _Raw, _run
from storm_core.analysis._single import kernel_available, plan_of, single
from storm_core.mechanism._mechanism import Mechanism

#: Which implementation computes an analysis (see the module docstring); "auto": :func:`choose` decides.
Path = Literal["auto", "reference", "kernel", "batch"]
PATHS = ("auto", "reference", "kernel", "batch")

#: What the caller reads: "analysis" one configuration, every free system (program frame, joint points),
#: for :class:`~storm_core.analysis.Analysis`; "orders" the orders and margins of N configurations;
#: "bases" those and the world-frame systems of :class:`~storm_core.analysis.BatchBases`.
Want = Literal["analysis", "orders", "bases"]

#: Configurations per block of a batch on the reference path (the arrays of a block stay in cache).
BATCH_CHUNK = 4096

#: The systems that ``want="bases"`` keeps besides the orders and margins.
BASES = ("plat_twists", "leg_con", "ee_rows")


@dataclass(frozen=True)
class Computed:
    """The result of :func:`compute`: which ``path`` ran, the raw arrays, (``want="analysis"``) the per-leg
    parts an :class:`~storm_core.analysis.Analysis` reads and (the kernel) the platform systems in world
    coordinates."""

    path: str
    raw: _Raw
    parts: _Parts | None
    world: FloatArray | None = None  # the kernel's platform twists, then (row 6 on) constraints, world frame


def choose(mech: Mechanism, method: str, want: Want) -> str:
    """The path that computes ``want`` of ``mech`` with ``method`` (the one rule):

    * one configuration read as an analysis, method "svd": the C kernel when it is installed and takes the
      mechanism (:func:`storm_core.analysis._single.plan_of`);
    * orders and margins of many configurations, method "cofactor": the batch path when the kernel is
      installed and takes the mechanism (:func:`storm_core.analysis._fast.batch_available`);
    * everything else — other methods, the bases of a batch, sub-loops in a batch, couplings, no compiler —
      the reference path.
    """
    if want == "analysis" and method == "svd" and kernel_available() and plan_of(mech) is not None:
        return "kernel"
    if want == "orders" and method == "cofactor" and batch_available(mech):
        return "batch"
    return "reference"


def compute(mech: Mechanism, qq: FloatArray, method: str, tol: float, *, want: Want, locked: bool = True,
            path: Path = "auto") -> Computed:
    """The analysis of ``mech`` at ``qq (N, nq)`` (checked arguments; ``tol`` the effective tolerance) by
    ``path`` ("auto": :func:`choose`). ``want="analysis"`` needs ``N = 1`` and leaves the locked systems to
    first access; else ``locked`` says whether the locked (actuation) systems are computed."""
    if path not in PATHS:
        raise ValueError(f"path: must be one of {', '.join(PATHS)}, got {path!r}")
    chosen = choose(mech, method, want) if path == "auto" else path
    if want == "analysis":
        if qq.shape[0] != 1:
            raise ValueError(f"q: expected one configuration, got {qq.shape[0]}")
        return _one(mech, qq, method, tol, chosen, forced=path != "auto")
    if chosen == "kernel":
        raise ValueError("path 'kernel' computes one configuration's analysis, not a batch's orders or bases")
    if chosen == "batch" and (want != "orders" or method != "cofactor" or not batch_available(mech)):
        raise ValueError(f"path 'batch' does not apply: it computes orders and margins (got {want!r}) with "
                         f"method 'cofactor' (got {method!r}) by the compiled kernel, of mechanisms without "
                         "sub-loops or couplings")
    n = qq.shape[0]
    work = qq if n else np.zeros((1, mech.nq))  # no configuration: the arrays of one, cut to none
    fast = fast_batch(mech, work, tol, locked) if chosen == "batch" else None  # one call, all of them
    if fast is not None:
        return Computed(chosen, _Raw.summary(*(getattr(fast, name)[:n] for name in SUMMARY)), None)
    keep = SUMMARY + (BASES if want == "bases" else ())
    blocks = []
    for a in range(0, work.shape[0], BATCH_CHUNK):  # the reference path by blocks that stay in cache
        block = work[a : a + BATCH_CHUNK]
        raw = _run(mech, block, method, tol, points=False, locked=locked, rows=want == "bases",
                   world=want == "bases")
        blocks.append({name: getattr(raw, name) for name in keep})
    arrays = {name: np.concatenate([b[name] for b in blocks])[:n] for name in keep}
    raw = _Raw.summary(*(arrays[name] for name in SUMMARY))
    if want == "bases":
        raw = replace(raw, **{name: arrays[name] for name in BASES})
    return Computed(chosen, raw, None)


def _one(mech: Mechanism, qq: FloatArray, method: str, tol: float, chosen: str, forced: bool) -> Computed:
    """One configuration read as an analysis, by the kernel or the reference path."""
    if chosen == "batch":
        raise ValueError("path 'batch' computes orders and margins of a batch, not one configuration's "
                         "analysis")
    if chosen == "kernel":
        plan = plan_of(mech) if method == "svd" and kernel_available() else None
        out = single(mech, plan, qq[0], tol) if plan is not None else None
        if out is not None:
            return Computed("kernel", out[0], _SingleParts(mech, out[0], out[1]), out[2])
        if forced:
            raise ValueError("path 'kernel' does not apply: it needs the compiled kernel, method 'svd' and a "
                             "mechanism without couplings within the kernel's buffers")
    raw = _run(mech, qq, method, tol, locked=False, ee=False, world=False)
    return Computed("reference", raw, _RunParts(raw))
