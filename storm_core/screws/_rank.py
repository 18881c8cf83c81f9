"""Scale-aware rank decisions for screw systems.

Plücker coordinates mix units: the direction part is dimensionless, the moment part is a
length. Every rank decision is therefore taken on *normalized* coordinates:

1. translate to the centroid ``c`` of the axes' points nearest the origin (eq. 2), so the
   decision does not depend on where the world origin is;
2. divide the moment parts by a characteristic length ``L``, the RMS of ``|s0|/|s|`` over
   the screws of finite pitch, so that the decision does not depend on the length unit; an
   ``L`` at rounding level (see :func:`length_scale`) is replaced by the coordinates' own length;
3. scale each screw to unit norm (a screw's amplitude carries no geometry).

The map ``x ↦ x̂`` is linear, invertible, and preserves reciprocity up to the factor ``L``
(``x̂ ∘ ŷ = (x ∘ y) / L``), so reciprocal systems can be computed on ``x̂`` and mapped back.
A singular value ``σ`` of the normalized matrix is *kept* when ``σ > tol · σ_max``;
``DEFAULT_RTOL`` is the default ``tol``. Every decision reports its margin.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from storm_core._tolerances import (
    ABSOLUTE_LENGTH_NOISE,
    ANALYSIS_RTOL_RANGE,
    FINITE_PITCH_RATIO,
    LENGTH_NOISE,
    MIN_EXTENT,
    NEAR_SINGULAR_FACTOR,
    RESOLUTION_OF_TOL,
    hat_zero,
)
from storm_core._tolerances import DEFAULT_RTOL as DEFAULT_RTOL
from storm_core._validate import FloatArray, IntArray
from storm_core.screws._convention import cross as _cross_rows


def length_scale(length2: FloatArray, own2: FloatArray) -> FloatArray:
    """The characteristic length ``L`` from its square ``length2`` (RMS of ``|s0 − c × s|/|s|``).

    ``own2`` is the square of the coordinates' own length (largest ``|s0|/|s|`` or ``|c|``). When
    ``L`` is at rounding level of those (``LENGTH_NOISE``) or below ``ABSOLUTE_LENGTH_NOISE``, it is
    noise: dividing by it would blow the noise up to order one, so ``L`` becomes the coordinates'
    own length (at least 1), against which the noise is negligible.
    """
    own = np.maximum(np.sqrt(own2), 1.0)
    real = (length2 > own2 * LENGTH_NOISE**2) & (length2 > ABSOLUTE_LENGTH_NOISE**2)
    out: FloatArray = np.where(real, np.sqrt(length2), own)
    return out

#: Numbers with at least this many significant digits count as rounded (see :func:`written_precision`).
ROUNDED_DIGITS = 4


def written_precision(texts: Iterable[str]) -> float:
    """The coarsest relative precision of the decimal numbers ``texts`` as written in a file.

    Rule: a number with ``d >= ROUNDED_DIGITS`` significant digits (1.5708, 0.7071, 3.14159) is a
    rounded value, known to half a unit of its last digit: ``0.5 · 10^(1 − d)`` relative (1.5708: 5e-5).
    Shorter numbers (0, 1, 0.5, -0.25, 90) and numbers of more than 12 digits (floats printed by a
    program) are taken as exact. The analysis of an imported file uses the
    largest of these as the floor of its rank tolerance (0.0 when no number is rounded), so that an
    axis rotated by a rounded π/2 counts as the axis the file means.
    """
    worst = 0.0
    for text in texts:
        mantissa = text.strip().lower().lstrip("+-").split("e")[0]
        digits = mantissa.replace(".", "").lstrip("0")
        if not digits.isdigit() or "." not in mantissa:
            continue
        d = len(digits)
        if ROUNDED_DIGITS <= d <= 12:  # more digits: a float printed by a program, exact
            worst = max(worst, 0.5 * 10.0 ** (1 - d))
    return worst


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


# The column helpers below accumulate in place (``t += u``) rather than writing ``a * b + c * d``:
# numpy's check for reusable temporaries costs more than the arithmetic on arrays of this size.


def cross_columns(a: Sequence[FloatArray] | FloatArray, b: Sequence[FloatArray] | FloatArray
                  ) -> list[FloatArray]:
    """``a × b`` of 3-vectors stored by coordinates (three arrays, broadcasting): the column-layout twin of
    :func:`storm_core.screws._convention.cross` for the batched kernels."""
    out = []
    for i, j in ((1, 2), (2, 0), (0, 1)):
        t = a[i] * b[j]
        t -= a[j] * b[i]
        out.append(t)
    return out


def _dot(a: Sequence[FloatArray] | FloatArray, b: Sequence[FloatArray] | FloatArray) -> FloatArray:
    """``Σ_j a_j b_j`` over coordinate arrays."""
    t = a[0] * b[0]
    for j in range(1, len(a)):
        t += a[j] * b[j]
    return t


def normalized_columns(x: FloatArray, swap: bool = False) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Normalization of systems stored by columns: ``x (k, 6, n)`` is ``n`` systems of ``k`` screws.

    Returns the centre ``(3, n)``, the length scale ``(n,)`` and ``x̂ (k, 6, n)`` with unit rows
    (zero rows stay zero), its halves swapped (``x̂ Δ``, eq. 6) when ``swap``. Every operation is
    on contiguous ``(k, n)`` blocks, so a batch costs a few dozen vector operations.
    """
    k, n = x.shape[0], x.shape[2]
    s = [x[:, 0], x[:, 1], x[:, 2]]
    s0 = [x[:, 3], x[:, 4], x[:, 5]]
    ss = _dot(s, s)
    s0s0 = _dot(s0, s0)
    finite = ss > FINITE_PITCH_RATIO * s0s0  # direction part not negligible against the moment (so ss > 0)
    everywhere = bool(finite.all())
    if everywhere:
        inv = 1.0 / ss
        denom = np.full(n, 1.0 / max(k, 1))
    else:
        inv = np.where(finite, 1.0 / np.where(finite, ss, 1.0), 0.0)
        denom = 1.0 / np.maximum(finite.sum(axis=0), 1.0)
    centre = np.empty((3, n))
    for j, p in enumerate(cross_columns(s, s0)):  # points nearest the origin (eq. 2), times |s|²
        p *= inv
        np.multiply(p.sum(axis=0), denom, out=centre[j])
    shifted = cross_columns(centre, s)
    for j in range(3):
        np.subtract(s0[j], shifted[j], out=shifted[j])
    mm = _dot(shifted, shifted)
    length2 = (mm * inv).sum(axis=0)
    length2 *= denom
    # A length at rounding level of the coordinates is noise (say, concurrent axes far from the
    # origin): it counts as zero, else dividing by it would blow the noise up to order one.
    s0s0 *= inv
    noise2 = s0s0.max(axis=0, initial=0.0)
    np.maximum(noise2, _dot(centre, centre), out=noise2)
    length = length_scale(length2, noise2)
    scale = 1.0 / length
    # |x̂|² = |s|² + |s0 - c × s|² / L²
    mm *= scale * scale
    mm += ss
    if everywhere or bool((mm > 0.0).all()):  # |x̂|² ≥ |s|² > 0
        unit = np.sqrt(mm)
        np.divide(1.0, unit, out=unit)
    else:
        unit = np.where(mm > 0.0, 1.0 / np.sqrt(np.where(mm > 0.0, mm, 1.0)), 1.0)
    hat = np.empty((k, 6, n))
    first, second = (3, 0) if swap else (0, 3)
    for j in range(3):
        np.multiply(s[j], unit, out=hat[:, first + j])
    unit *= scale
    for j in range(3):
        np.multiply(shifted[j], unit, out=hat[:, second + j])
    return centre, length, hat


def canonical_null(null: FloatArray, counts: IntArray) -> FloatArray:
    """SVD null-space bases ``null (M, 6, 6)`` (first ``counts[i]`` rows valid, normalized coordinates)
    turned, within each null space, so that the first halves of the rows are orthogonal and decreasing.

    An SVD returns any orthonormal basis of a null space. One that holds couples (or translations) may
    mix them with forces (rotations), by a rounding-level coefficient at worst: a wrench of pitch ~1e10 L
    that spoils every later length scale built from it. After the turn by the left singular vectors
    ``U`` of the first halves (``Uᵀ null``, still orthonormal), the rows' first halves are orthogonal
    with decreasing norms ``σ_i``, and the null space's couples are the rows with ``σ_i`` at rounding
    level, which :func:`restored_rows` / :func:`restored_columns` clear to exact couples: a basis shows
    as many couples as its null space holds. Works in place and returns ``null``. Applied wherever an
    SVD null space becomes a reciprocal basis (rank decisions alone do not need it).
    """
    # A handful of sizes, not a loop over systems (a set, not np.unique: that imports numpy.ma, ~10 ms
    # of every `storm analyze`).
    for k in sorted(set(np.asarray(counts).ravel().tolist())):
        if k < 2:
            continue
        idx = np.flatnonzero(counts == k)
        sub = null[idx, :k] if idx.size < null.shape[0] else null[:, :k]
        u, _, _ = np.linalg.svd(sub[..., :3], full_matrices=True)
        turned = np.swapaxes(u, -1, -2) @ sub
        if idx.size < null.shape[0]:
            null[idx, :k] = turned
        else:
            null[:, :k] = turned
    return null


def canonical_rows(rows: FloatArray, centre: FloatArray, length: FloatArray, *, tol: float) -> FloatArray:
    """An independent basis ``rows (k, 6)`` of a reciprocal system re-expressed as the canonical basis
    of its span that the SVD methods give: in the normalized coordinates of the system it is reciprocal
    to (``centre (1, 3)``, ``length (1,)`` from :func:`normalization` of that system), orthonormal, turned
    by :func:`canonical_null`, mapped back as unit screws: couples and translations come out exact."""
    k = rows.shape[0]
    if k == 0:
        return rows
    hat = to_normalized(rows[None], centre, length)[0]
    q, _ = np.linalg.qr(hat.T)  # (6, k): an orthonormal basis of the span, normalized coordinates
    null = np.zeros((1, 6, 6))
    null[0, :k] = q.T
    canonical_null(null, np.array([k], np.int64))
    out: FloatArray = restored_rows(null[:, :k], centre, length, tol=tol)[0]
    return out


def restored_columns(
    null: FloatArray, centre: FloatArray, length: FloatArray, out: FloatArray | None = None, *, tol: float
) -> FloatArray:
    """The inverse of :func:`to_normalized`, as unit screws, for screws stored by columns; entries of
    ``null`` below :func:`storm_core._tolerances.hat_zero` of ``tol`` cleared first (noise at that tol).

    ``null (c, 6, n)`` holds ``c`` normalized screws of each of ``n`` systems, ``centre (3, n)``
    and ``length (n,)`` come from :func:`normalized_columns`; zero screws stay zero. The result
    is written into ``out`` (any ``(c, 6, n)`` view, say of an ``(n, c, 6)`` array) when given.
    """
    res = np.abs(null)
    hat = np.where(res < hat_zero(tol), 0.0, null)
    s = [hat[:, 0], hat[:, 1], hat[:, 2]]
    eps = np.finfo(float).eps
    # rounding of the map back: 8 eps (|c||ŝ| + L|m̂|), as in restored_rows
    c = [centre[0], centre[1], centre[2]]
    m_hat = [hat[:, 3], hat[:, 4], hat[:, 5]]
    rounding = np.sqrt(_dot(s, s)) * np.sqrt(_dot(c, c))
    rounding += np.sqrt(_dot(m_hat, m_hat)) * length
    rounding *= 8 * eps
    for j, m in enumerate(cross_columns(centre, s)):
        hat[:, 3 + j] *= length
        hat[:, 3 + j] += m
    np.abs(hat, out=res)
    big = np.maximum(res[:, 0], res[:, 1])
    for j in range(2, 6):
        np.maximum(big, res[:, j], out=big)
    big *= 4 * eps
    np.maximum(big, rounding, out=big)
    np.copyto(hat, 0.0, where=res <= big[:, None])
    sn = _dot(s, s)
    mn = _dot([hat[:, 3], hat[:, 4], hat[:, 5]], [hat[:, 3], hat[:, 4], hat[:, 5]])
    scale = np.where(sn > 0.0, sn, np.where(mn > 0.0, mn, 1.0))
    np.sqrt(scale, out=scale)
    np.divide(1.0, scale, out=scale)
    if out is None:
        out = np.empty_like(hat)
    np.multiply(hat, scale[:, None], out=out)
    return out


def restored_rows(null: FloatArray, centre: FloatArray, length: FloatArray, *, tol: float) -> FloatArray:
    """Normalized screws ``null (..., c, 6)`` mapped back to world coordinates as unit screws (entries below
    :func:`storm_core._tolerances.hat_zero` of ``tol`` cleared first).

    ``[ŝ; L m̂ + c × ŝ]`` (inverse of :func:`to_normalized`) with ``centre (..., 3)`` and
    ``length (...,)``; entries at the rounding level of that map (``8 eps (|c||ŝ| + L|m̂|)``, or
    ``4 eps`` of the row's largest entry) are set to zero, then :func:`unit_screws` scaling (inline:
    this runs on every small stack of the analysis).
    """
    eps = np.finfo(float).eps
    hat = np.where(np.abs(null) < hat_zero(tol), 0.0, null)
    s, m_hat = hat[..., :3], hat[..., 3:]
    moment = m_hat * length[..., None, None] + _cross_rows(centre[..., None, :], s)
    real = np.concatenate([s, moment], axis=-1)
    csize = np.sqrt(np.einsum("...i,...i->...", centre, centre))
    rounding = 8 * eps * (
        csize[..., None] * np.sqrt(np.einsum("...i,...i->...", s, s))
        + length[..., None] * np.sqrt(np.einsum("...i,...i->...", m_hat, m_hat))
    )
    mag = np.abs(real)
    limit = np.maximum(4 * eps * mag.max(axis=-1), rounding)
    real[mag <= limit[..., None]] = 0.0
    # unit_screws: entries below 4 eps of the row's largest set to zero, unit direction (or moment)
    np.abs(real, out=mag)
    real[mag <= 4 * eps * mag.max(axis=-1, keepdims=True)] = 0.0
    sn = np.einsum("...i,...i->...", real[..., :3], real[..., :3])
    mn = np.einsum("...i,...i->...", real[..., 3:], real[..., 3:])
    real /= np.sqrt(np.where(sn > 0.0, sn, np.where(mn > 0.0, mn, 1.0)))[..., None]
    return real


def normalization(rows: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Centre ``(..., 3)`` and length scale ``(...,)`` of each system ``rows (..., k, 6)``."""
    lead, k = rows.shape[:-2], rows.shape[-2]
    flat = rows.reshape(math.prod(lead), k, 6)
    centre, length, _ = normalized_columns(np.ascontiguousarray(flat.transpose(1, 2, 0)))
    return centre.T.reshape(*lead, 3), length.reshape(lead)


def to_normalized(rows: FloatArray, centre: FloatArray, length: FloatArray) -> FloatArray:
    """``x̂`` of each row, *before* the unit-norm scaling (a linear map per system)."""
    s, s0 = rows[..., :3], rows[..., 3:]
    m = (s0 - _cross_rows(centre[..., None, :], s)) / length[..., None, None]
    out: FloatArray = np.concatenate([s, m], axis=-1)
    return out


def from_normalized(hat: FloatArray, centre: FloatArray, length: FloatArray) -> FloatArray:
    """Inverse of :func:`to_normalized`: ``[ŝ; L ŝ0 + c × ŝ]``."""
    s, m = hat[..., :3], hat[..., 3:]
    out: FloatArray = np.concatenate(
        [s, m * length[..., None, None] + _cross_rows(centre[..., None, :], s)], axis=-1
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


def check_analysis_tolerance(tol: object) -> float:
    """``tol`` as a float within :data:`ANALYSIS_RTOL_RANGE`; else a one-line ``ValueError``."""
    lo, hi = ANALYSIS_RTOL_RANGE
    try:
        value = float(tol)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"tol: must be a number, got {tol!r}") from None
    if not lo * (1 - 1e-12) <= value <= hi:
        raise ValueError(
            f"tol: must be between {lo:.0e} and {hi:.0e} (relative singular value of a rank decision), "
            f"got {tol!r}"
        )
    return value


def check_geometry_scale(extent: float, distance: float, tol: float, label: str) -> None:
    """Refuse, with one line naming ``label``, a mechanism of ``extent`` at ``distance`` from the world
    origin that is too small for the rank rule (:data:`MIN_EXTENT`) or too far for its size at ``tol``
    (:data:`RESOLUTION_OF_TOL`). A mechanism of one point (extent 0) has no length to resolve."""
    if extent <= 0.0:
        return
    if extent < MIN_EXTENT:
        raise ValueError(
            f"{label}: it is {extent:.3g} across, below {MIN_EXTENT:.0e}: lengths below "
            f"{ABSOLUTE_LENGTH_NOISE:.0e} count as rounding noise in the rank decisions; give its lengths in "
            "a smaller unit"
        )
    resolution = float(np.finfo(float).eps) * (distance + extent) / extent
    if resolution > RESOLUTION_OF_TOL * tol:
        raise ValueError(
            f"{label}: {distance:.3g} from the origin and {extent:.3g} across, its coordinates resolve its "
            f"geometry only to {resolution:.1e} of its size, above {RESOLUTION_OF_TOL:g} tol = "
            f"{RESOLUTION_OF_TOL * tol:.1e}: move it nearer the origin (or raise tol)"
        )


def margin_values(kept: FloatArray, dropped: FloatArray) -> tuple[float, float]:
    """Smallest kept and largest dropped value (``inf`` / ``0.0`` when empty)."""
    lo = float(kept.min()) if kept.size else math.inf
    hi = float(dropped.max()) if dropped.size else 0.0
    return lo, hi
