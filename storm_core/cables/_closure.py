"""Force closure of cable-driven chains from their structure matrix (Mustafa & Agrawal, IEEE T-RO 28(1),
2012; STORM Sec. III-D): enough cables, full rank, and a strictly positive null vector.

The positive null vector with the largest min/max tension ratio is found in closed form for null spaces
of dimension up to 2 (:func:`storm_core.cables._vertex.positive_null_direction`: every chain of the
library), else by the reference linear program (:func:`storm_core.cables._lp.positive_null_lp`);
``method="lp"`` uses the program for every system.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from storm_core._tolerances import CLOSURE_MARGIN_TOL, DEFAULT_RTOL, NEAR_SINGULAR_FACTOR, VERTEX_TOL
from storm_core._validate import BoolArray, FloatArray, IntArray, as_float_array, check_tolerance
from storm_core.analysis._single import force_closure_compiled, kernel_available
from storm_core.cables._lp import positive_null_lp
from storm_core.cables._vertex import positive_null_direction
from storm_core.screws._rank import RankDecision

#: How the positive null vector is found: "auto" (closed form where the null space has dimension 1 or 2,
#: the linear program elsewhere) or "lp" (the linear program everywhere, the reference).
ClosureMethod = Literal["auto", "lp"]


def structure_arrays(a: npt.ArrayLike, name: str = "A") -> FloatArray:
    arr = as_float_array(a, name)
    if arr.ndim < 2 or arr.shape[-2] == 0 or arr.shape[-1] == 0:
        raise ValueError(f"{name}: expected a structure matrix (..., n, m) with n, m >= 1, got {arr.shape}")
    return arr


def unit_rows(a: FloatArray, tol: float) -> tuple[FloatArray, FloatArray, BoolArray]:
    """Rows of ``a (..., n, m)`` scaled to unit norm, row norms ``(..., n)`` and zero rows ``(..., n)``.

    Scaling a joint's row changes neither the null space nor the rank, and removes the units
    (metres for a revolute joint's row, none for a prismatic joint's). A row whose norm is at most
    ``tol`` times the largest row norm of its matrix is rounding noise (a cable through the joint
    axis) and is set to zero rather than blown up to unit norm.
    """
    norms = np.sqrt(np.sum(a * a, axis=-1))
    if norms.min() < 1e-150:  # the squares may have underflowed: scale each row by its largest entry
        big = np.max(np.abs(a), axis=-1, keepdims=True)
        scaled = a / np.where(big > 0.0, big, 1.0)
        norms = big[..., 0] * np.sqrt(np.sum(scaled * scaled, axis=-1))
    top = norms.max(axis=-1, keepdims=True)
    zero = norms <= tol * top
    safe = np.where(zero, 1.0, norms)
    out: FloatArray = np.where(zero[..., None], 0.0, a / safe[..., None])
    return out, norms, zero



def _check_bounds(tension_bounds: Sequence[float] | None) -> tuple[float, float] | None:
    if tension_bounds is None:
        return None
    try:
        lo, hi = (float(v) for v in tension_bounds)
    except (TypeError, ValueError):
        raise ValueError(f"tension_bounds: expected (t_min, t_max), got {tension_bounds!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo < 0.0 or hi <= lo:
        raise ValueError(f"tension_bounds: need finite 0 <= t_min < t_max, got ({lo!r}, {hi!r})")
    return lo, hi


@dataclass(frozen=True)
class ForceClosure:
    """Force-closure analysis of one cable-driven chain (see :func:`force_closure`).

    ``null_vector (m,)``: the null vector of ``A`` with the largest min/max tension ratio, scaled to
    largest entry 1 (zeros when ``A`` has no null space); ``margin``: that ratio, ``min t / max t``
    (positive exactly when the tensions can all be positive, 1 when they can all be equal, 0 up to
    rounding otherwise); ``reason``: why the chain is not force-closed, ``None`` when it is.
    """

    force_closed: bool
    n_joints: int
    n_cables: int
    enough_cables: bool
    rank_decision: RankDecision
    full_rank: bool
    null_vector: FloatArray
    margin: float
    positive: bool
    margin_tol: float
    tension_bounds: tuple[float, float] | None
    fits_bounds: bool | None
    reason: str | None

    @property
    def rank(self) -> int:
        """Rank of the structure matrix (row-normalized, decided with ``rank_decision.tol``)."""
        return self.rank_decision.rank

    @property
    def near_boundary(self) -> bool:
        """True when the rank decision is near-singular or the margin is within 1000× ``margin_tol``."""
        return self.rank_decision.near_singular or abs(self.margin) < NEAR_SINGULAR_FACTOR * self.margin_tol

    def __str__(self) -> str:
        head = "force-closed" if self.force_closed else f"not force-closed: {self.reason}"
        return (
            f"{head} ({self.n_cables} cables, {self.n_joints} joints, {self.rank_decision}, "
            f"tension margin {self.margin:.4g})"
        )


@dataclass(frozen=True)
class BatchForceClosure:
    """Force-closure analysis of N chains with the same ``n`` and ``m``; :meth:`result` gives one.

    Arrays: ``force_closed``, ``full_rank``, ``positive`` ``(N,)`` bool; ``ranks (N,)``;
    ``smallest_kept``, ``largest_dropped`` ``(N,)`` relative singular values of the row-normalized
    ``A``; ``null_vectors (N, m)``; ``margins (N,)``; ``fits_bounds (N,)`` (all True without bounds).
    """

    n_joints: int
    n_cables: int
    ranks: IntArray
    smallest_kept: FloatArray
    largest_dropped: FloatArray
    null_vectors: FloatArray
    margins: FloatArray
    tol: float
    margin_tol: float
    tension_bounds: tuple[float, float] | None
    fits_bounds: BoolArray
    zero_rows: BoolArray

    @property
    def enough_cables(self) -> bool:
        """``m ≥ n + 1``: fewer cables than that can never be force-closed (tensions are one-sided)."""
        return self.n_cables >= self.n_joints + 1

    @property
    def full_rank(self) -> BoolArray:
        out: BoolArray = self.ranks == self.n_joints
        return out

    @property
    def positive(self) -> BoolArray:
        out: BoolArray = self.margins > self.margin_tol
        return out

    @property
    def force_closed(self) -> BoolArray:
        out: BoolArray = self.enough_cables & self.full_rank & self.positive & self.fits_bounds
        return out

    def __len__(self) -> int:
        return int(self.ranks.shape[0])

    def reason(self, i: int) -> str | None:
        """Why system ``i`` is not force-closed (failed checks joined by ``"; "``), or ``None``."""
        n, m = self.n_joints, self.n_cables
        parts: list[str] = []
        if not self.enough_cables:
            parts.append(f"only {m} cables for {n} DOF: need at least {n + 1}")
        rank, margin = int(self.ranks[i]), float(self.margins[i])
        if rank != n:
            missing = np.flatnonzero(self.zero_rows[i])
            joints = ", ".join(str(int(j) + 1) for j in missing)  # joints numbered from 1
            extra = f" (no cable has a moment about joint {joints})" if missing.size else ""
            parts.append(f"rank {rank} < {n}: the cables cannot produce every joint torque{extra}")
        if not margin > self.margin_tol:
            parts.append(
                "no strictly positive null vector: tensions cannot all be positive "
                f"(best min/max tension ratio {margin:.3g})"
            )
        elif self.tension_bounds is not None and not self.fits_bounds[i]:
            lo, hi = self.tension_bounds
            parts.append(
                f"tension margin {margin:.3g} does not exceed t_min/t_max = {lo / hi:.3g}: "
                "no internal tension state fits the bounds"
            )
        return "; ".join(parts) if parts else None

    def result(self, i: int) -> ForceClosure:
        """The analysis of system ``i``."""
        decision = RankDecision(
            int(self.ranks[i]), self.tol, float(self.smallest_kept[i]), float(self.largest_dropped[i]), 1.0
        )
        vec = np.array(self.null_vectors[i])
        vec.setflags(write=False)
        full, positive = int(self.ranks[i]) == self.n_joints, float(self.margins[i]) > self.margin_tol
        fits = None if self.tension_bounds is None else bool(self.fits_bounds[i])
        return ForceClosure(
            force_closed=self.enough_cables and full and positive and fits is not False,
            n_joints=self.n_joints,
            n_cables=self.n_cables,
            enough_cables=self.enough_cables,
            rank_decision=decision,
            full_rank=full,
            null_vector=vec,
            margin=float(self.margins[i]),
            positive=positive,
            margin_tol=self.margin_tol,
            tension_bounds=self.tension_bounds,
            fits_bounds=fits,
            reason=self.reason(i),
        )



def _null_vectors(null: FloatArray, ranks: IntArray, method: ClosureMethod) -> FloatArray:
    """Per system the null vector ``(N, m)`` (of the bases ``null (N, m, m)``, columns ``rank..`` valid) with
    the largest min/max entry ratio, not yet normalized."""
    n_sys, m = null.shape[0], null.shape[1]
    dims = m - ranks
    vec = np.zeros((n_sys, m))
    present = sorted(set(dims.tolist()))
    for d in present:
        if d == 0:
            continue
        group: slice | IntArray = slice(None) if len(present) == 1 else np.flatnonzero(dims == d)
        basis = null[group, :, m - d:]
        if method == "auto" and d <= 2:
            coef = positive_null_direction(basis)
        else:  # the reference linear program
            coef = positive_null_lp(basis, np.ones((basis.shape[0], d), dtype=bool))
        vec[group] = (basis @ coef[:, :, None])[:, :, 0]
    return vec


def batch_force_closure(
    structure: npt.ArrayLike,
    tol: float = DEFAULT_RTOL,
    tension_bounds: Sequence[float] | None = None,
    margin_tol: float = CLOSURE_MARGIN_TOL,
    method: ClosureMethod = "auto",
) -> BatchForceClosure:
    """Force closure of N structure matrices ``(N, n, m)`` with one SVD batch (no loop over N) and the
    positive null vectors of ``method`` (:data:`ClosureMethod`).

    See :func:`force_closure` for the checks and the parameters.
    """
    a = structure_arrays(structure, "A")
    if a.ndim != 3:
        raise ValueError(f"A: expected shape (N, n, m), got {a.shape}")
    return _batch_force_closure(a, tol, tension_bounds, margin_tol, method)


def _batch_force_closure(a: FloatArray, tol: float, tension_bounds: Sequence[float] | None, margin_tol: float,
                         method: ClosureMethod) -> BatchForceClosure:
    """:func:`batch_force_closure` of checked structure matrices ``a (N, n, m)``."""
    if method not in ("auto", "lp"):
        raise ValueError(f"method: must be 'auto' or 'lp', got {method!r}")
    t = check_tolerance(tol)
    mt = check_tolerance(margin_tol, "margin_tol")
    bounds = _check_bounds(tension_bounds)
    n_sys, n, m = a.shape
    unit, _, zero_rows = unit_rows(a, t)
    _, sv, vh = np.linalg.svd(unit, full_matrices=True)  # sv (N, min(n, m)), vh (N, m, m)
    rel = sv / np.maximum(sv[:, :1], np.finfo(float).tiny)  # descending, 0 for a zero matrix
    ranks = np.sum(rel > t, axis=1).astype(np.int64)
    rows = np.arange(n_sys)
    padded = np.concatenate([np.full((n_sys, 1), np.inf), rel, np.zeros((n_sys, 1))], axis=1)
    kept, dropped = padded[rows, ranks], padded[rows, ranks + 1]  # the last kept, the first dropped
    vec = _null_vectors(np.swapaxes(vh, 1, 2), ranks, method)  # rows rank.. of vh span the null space
    top = vec.max(axis=1)
    positive = top > 0.0
    vec = vec / np.where(positive, top, 1.0)[:, None]
    if not positive.all():
        vec[~positive] = 0.0
    vec[np.abs(vec) < 4 * np.finfo(float).eps] = 0.0
    margins = np.where(positive, vec.min(axis=1), 0.0)
    fits = np.ones(n_sys, dtype=bool) if bounds is None else margins > bounds[0] / bounds[1] + mt
    vec.setflags(write=False)
    return BatchForceClosure(
        n_joints=n,
        n_cables=m,
        ranks=ranks,
        smallest_kept=kept,
        largest_dropped=dropped,
        null_vectors=vec,
        margins=margins,
        tol=t,
        margin_tol=mt,
        tension_bounds=bounds,
        fits_bounds=fits,
        zero_rows=zero_rows,
    )


def force_closure(
    structure: npt.ArrayLike,
    tol: float = DEFAULT_RTOL,
    tension_bounds: Sequence[float] | None = None,
    margin_tol: float = CLOSURE_MARGIN_TOL,
    method: ClosureMethod = "auto",
) -> ForceClosure:
    """Force closure of a cable-driven chain from its structure matrix ``A (n, m)`` (Mustafa & Agrawal 2012).

    The chain is force-closed — the cables can balance any joint torque with positive tensions —
    exactly when (i) ``m ≥ n + 1``, (ii) ``rank A = n`` and (iii) ``A`` has a strictly positive null
    vector (tensions that load no joint). The rank is decided on ``A`` with unit rows (unit-free),
    keeping singular values above ``tol · σ_max`` (as :class:`RankDecision`). For (iii) the null vector
    ``t = N c`` with the largest smallest tension, the largest at most 1 (a linear program; in closed
    form for null spaces of dimension 1 and 2, ``method``); the margin is ``min t / max t`` of that
    vector and must exceed ``margin_tol``. With ``tension_bounds=(t_min, t_max)``, a null vector must
    also fit the bounds, i.e. ``margin > t_min / t_max``, so that zero torque can be held with tensions
    inside them (per-cable bounds: :func:`storm_core.cables.tensions_for_torque` with ``tau = 0``).
    """
    a = structure_arrays(structure, "A")
    if a.ndim != 2:
        raise ValueError(f"A: expected shape (n, m), got {a.shape}; use batch_force_closure for a batch")
    if method == "auto" and a.shape[1] <= 6 and kernel_available():
        one = _one_compiled(a, tol, tension_bounds, margin_tol)
        if one is not None:
            return one
    return _batch_force_closure(a[None], tol, tension_bounds, margin_tol, method).result(0)


def _one_compiled(a: FloatArray, tol: float, tension_bounds: Sequence[float] | None, margin_tol: float
                  ) -> ForceClosure | None:
    """:func:`force_closure` of one checked structure matrix by the compiled kernel (the numbers of
    :func:`_batch_force_closure` with method "auto" in one C call: unit rows, rank, null space, the
    closed-form positive null vector); None when its null space has more than two dimensions."""
    t = check_tolerance(tol)
    mt = check_tolerance(margin_tol, "margin_tol")
    bounds = _check_bounds(tension_bounds)
    out = force_closure_compiled(a, t, VERTEX_TOL)
    if out is None:
        return None
    vec, rank, kept, dropped, zero_rows = out
    top = float(vec.max())
    if top > 0.0:
        vec /= top
        vec[np.abs(vec) < 4 * np.finfo(float).eps] = 0.0
        margin = float(vec.min())
    else:
        vec[:] = 0.0
        margin = 0.0
    fits = np.array([bounds is None or margin > bounds[0] / bounds[1] + mt])
    vec.setflags(write=False)
    n, m = a.shape
    one = BatchForceClosure(n, m, np.array([rank]), np.array([kept]), np.array([dropped]), vec[None],
                            np.array([margin]), t, mt, bounds, fits, zero_rows[None])
    return one.result(0)


__all__ = ["CLOSURE_MARGIN_TOL", "BatchForceClosure", "ClosureMethod", "ForceClosure", "batch_force_closure",
           "force_closure"]
