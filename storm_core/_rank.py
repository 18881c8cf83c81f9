"""Scale-aware rank decisions for screw systems.

Plücker coordinates mix units: the direction part is dimensionless, the moment part is a
length. Every rank decision is therefore taken on *normalized* coordinates:

1. translate to the centroid ``c`` of the axes' points nearest the origin (eq. 2), so the
   decision does not depend on where the world origin is;
2. divide the moment parts by a characteristic length ``L``, the RMS of ``|s0|/|s|`` over
   the screws of finite pitch (``L = 1`` if there are none or all are zero), so that the
   decision does not depend on the length unit;
3. scale each screw to unit norm (a screw's amplitude carries no geometry).

The map ``x ↦ x̂`` is linear, invertible, and preserves reciprocity up to the factor ``L``
(``x̂ ∘ ŷ = (x ∘ y) / L``), so reciprocal systems can be computed on ``x̂`` and mapped back.
A singular value ``σ`` of the normalized matrix is *kept* when ``σ > tol · σ_max``;
``DEFAULT_RTOL`` is the default ``tol``. Every decision reports its margin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._validate import FloatArray

#: Default relative tolerance of rank decisions on normalized coordinates (see module doc).
DEFAULT_RTOL = 1e-9

#: A decision is flagged near-singular when a kept or dropped value is within this factor of ``tol``.
NEAR_SINGULAR_FACTOR = 1e3


@dataclass(frozen=True)
class RankDecision:
    """The outcome of one rank decision, with its margin.

    ``smallest_kept`` and ``largest_dropped`` are relative singular values (or, for the
    cofactor method, relative distances of a screw from the span of the screws kept before
    it); ``math.inf`` / ``0.0`` when nothing was kept / dropped.
    """

    rank: int
    tol: float
    smallest_kept: float
    largest_dropped: float
    length_scale: float
    method: str = "svd"

    @property
    def near_singular(self) -> bool:
        """True when the decision is within ``NEAR_SINGULAR_FACTOR`` of ``tol`` on either side."""
        lo = self.smallest_kept < NEAR_SINGULAR_FACTOR * self.tol
        hi = self.largest_dropped * NEAR_SINGULAR_FACTOR > self.tol
        return bool(lo or hi)

    def __str__(self) -> str:
        flag = ", NEAR-SINGULAR" if self.near_singular else ""
        return (
            f"rank {self.rank} ({self.method}, tol {self.tol:.1e}: smallest kept {self.smallest_kept:.3e}, "
            f"largest dropped {self.largest_dropped:.3e}{flag})"
        )


def normalization(rows: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Centre ``(N, 3)`` and length scale ``(N,)`` of each system ``rows (N, k, 6)``."""
    s, s0 = rows[..., :3], rows[..., 3:]
    ss = np.einsum("...i,...i->...", s, s)
    s0s0 = np.einsum("...i,...i->...", s0, s0)
    finite = ss > (1e-24 * s0s0)  # direction part not negligible against the moment part
    finite &= ss > 0.0
    w = finite.astype(float)
    count = w.sum(axis=-1)
    safe = np.where(finite, ss, 1.0)
    points = np.cross(s, s0) / safe[..., None]
    centre = (points * w[..., None]).sum(axis=-2) / np.maximum(count, 1.0)[..., None]
    shifted = s0 - np.cross(centre[..., None, :], s)
    ratio2 = np.where(finite, np.einsum("...i,...i->...", shifted, shifted) / safe, 0.0)
    length = np.sqrt(ratio2.sum(axis=-1) / np.maximum(count, 1.0))
    length = np.where(length > 0.0, length, 1.0)
    return centre, length


def to_normalized(rows: FloatArray, centre: FloatArray, length: FloatArray) -> FloatArray:
    """``x̂`` of each row, *before* the unit-norm scaling (a linear map per system)."""
    s, s0 = rows[..., :3], rows[..., 3:]
    m = (s0 - np.cross(centre[..., None, :], s)) / length[..., None, None]
    out: FloatArray = np.concatenate([s, m], axis=-1)
    return out


def from_normalized(hat: FloatArray, centre: FloatArray, length: FloatArray) -> FloatArray:
    """Inverse of :func:`to_normalized`: ``[ŝ; L ŝ0 + c × ŝ]``."""
    s, m = hat[..., :3], hat[..., 3:]
    out: FloatArray = np.concatenate(
        [s, m * length[..., None, None] + np.cross(centre[..., None, :], s)], axis=-1
    )
    return out


def unit_rows(rows: FloatArray) -> FloatArray:
    """Rows scaled to unit Euclidean norm (zero rows stay zero)."""
    n = np.linalg.norm(rows, axis=-1, keepdims=True)
    out: FloatArray = rows / np.where(n > 0.0, n, 1.0)
    return out


def unit_screws(rows: FloatArray) -> FloatArray:
    """Screws scaled to unit direction, or unit moment when the direction part vanishes.

    Used for presenting computed bases; entries below ``4 eps`` of the row's largest entry
    are set to zero so that exact zeros print as zeros.
    """
    big = np.max(np.abs(rows), axis=-1, keepdims=True)
    clean = np.where(np.abs(rows) <= 4 * np.finfo(float).eps * big, 0.0, rows)
    s = np.linalg.norm(clean[..., :3], axis=-1, keepdims=True)
    s0 = np.linalg.norm(clean[..., 3:], axis=-1, keepdims=True)
    scale = np.where(s > 0.0, s, np.where(s0 > 0.0, s0, 1.0))
    out: FloatArray = clean / scale
    return out


#: Entries of a unit normalized basis screw below this are noise and are set to zero.
HAT_ZERO = 1e-12


def clean_normalized(hat: FloatArray) -> FloatArray:
    """Zero the entries of unit-norm normalized screws below ``HAT_ZERO`` (rounding noise)."""
    out: FloatArray = np.where(np.abs(hat) < HAT_ZERO, 0.0, hat)
    return out


def margin_values(kept: FloatArray, dropped: FloatArray) -> tuple[float, float]:
    """Smallest kept and largest dropped value (``inf`` / ``0.0`` when empty)."""
    lo = float(kept.min()) if kept.size else math.inf
    hi = float(dropped.max()) if dropped.size else 0.0
    return lo, hi
