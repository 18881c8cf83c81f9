"""Argument checks shared by the public functions: one-line ``ValueError`` naming the argument."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]


def as_float_array(value: object, name: str, last_dim: int | None = None) -> FloatArray:
    """``value`` as a float array; checks the last dimension and that every entry is finite."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: cannot be read as an array of numbers ({exc})") from None
    if last_dim is not None and (arr.ndim == 0 or arr.shape[-1] != last_dim):
        raise ValueError(f"{name}: expected shape (..., {last_dim}), got {arr.shape}")
    if not np.isfinite(arr).all():
        bad = "NaN" if np.any(np.isnan(arr)) else "infinite"
        raise ValueError(f"{name}: contains {bad} coordinates")
    return arr


#: Largest magnitude of a point coordinate of a mechanism (joint points, cable anchors and attachments),
#: in the model's length unit. The analysis works about a reference point near the mechanism (see
#: :class:`storm_core.mechanism._kinematics.Program`), so where the mechanism sits does not change its
#: answers;
#: but a coordinate ``x`` is only resolved to ``eps |x|`` (2e-7 at 1e9), and beyond about 1e154 the
#: squares of moments overflow. Larger coordinates are refused, not rounded into a wrong answer.
MAX_COORDINATE = 1e9


def check_coordinates(arr: FloatArray, name: str) -> FloatArray:
    """``arr`` (finite) with every entry within ``±MAX_COORDINATE``; else a one-line ``ValueError``."""
    big = float(np.max(np.abs(arr))) if arr.size else 0.0
    if big > MAX_COORDINATE:
        raise ValueError(
            f"{name}: coordinate {big:.3g} is outside the meaningful range |x| <= {MAX_COORDINATE:.0e} "
            "(model length units)"
        )
    return arr


#: Screw coordinates (of a system, or given to :func:`storm_core.batch_reciprocal`) are refused beyond this
#: magnitude, and nonzero rows whose every entry is below its inverse: their squares would overflow or
#: underflow in the normalization (``1e300`` gave "SVD did not converge"). A screw's amplitude carries no
#: geometry: scale such a row.
MAX_SCREW_ENTRY = 1e150


def check_screw_magnitudes(rows: FloatArray, name: str) -> FloatArray:
    """``rows (..., 6)`` (finite) with entries within the range of :data:`MAX_SCREW_ENTRY`."""
    if rows.size == 0:
        return rows
    big = np.max(np.abs(rows), axis=-1)
    bad = (big > MAX_SCREW_ENTRY) | ((big > 0.0) & (big < 1.0 / MAX_SCREW_ENTRY))
    if bad.any():
        at = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"{name}: row {at[0] if len(at) == 1 else at} has entries of magnitude {float(big[at]):.3g}, "
            f"outside {1.0 / MAX_SCREW_ENTRY:.0e}..{MAX_SCREW_ENTRY:.0e} where their squares are finite: "
            "scale the row (a screw's amplitude carries no geometry)"
        )
    return rows


def unit_vector(arr: FloatArray) -> tuple[FloatArray, float]:
    """``arr / |arr|`` for a finite 3-vector, and ``|arr|`` (0.0: the zero vector, returned as is).

    Components beyond the range where squares are safe (``1e200 1e200 0``, ``1e-200 0 0``) are scaled
    by the largest first, so the direction neither overflows to zero nor underflows to "zero length";
    other vectors are divided by their norm as computed directly (the same bits as before).
    """
    big = float(np.max(np.abs(arr)))
    if 1e-150 < big < 1e150:
        n = float(np.linalg.norm(arr))
        out: FloatArray = arr / n
        return out, n
    if big == 0.0:
        return arr, 0.0
    scaled = arr / big
    m = float(np.linalg.norm(scaled))
    out = scaled / m
    return out, big * m


def as_vector3(value: object, name: str, nonzero: bool = False) -> FloatArray:
    """A finite 3-vector (or a batch ``(..., 3)``); ``nonzero`` rejects zero-length vectors."""
    arr = as_float_array(value, name, last_dim=3)
    if nonzero and np.any(np.linalg.norm(arr, axis=-1) == 0.0):
        raise ValueError(f"{name}: zero-length direction")
    return arr


def check_tolerance(tol: float, name: str = "tol") -> float:
    """A tolerance must be a finite, non-negative number."""
    try:
        value = float(tol)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number, got {tol!r}") from None
    if math.isnan(value) or math.isinf(value) or value < 0.0:
        raise ValueError(f"{name}: must be finite and non-negative, got {tol!r}")
    return value


def check_pitch(pitch: float, name: str = "pitch") -> float:
    """A pitch is a real number or ``math.inf`` (either sign); NaN is rejected."""
    try:
        value = float(pitch)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number or math.inf, got {pitch!r}") from None
    if math.isnan(value):
        raise ValueError(f"{name}: is NaN")
    return value


#: Longest echo of a value in a message (:func:`shown`), in characters.
ECHO_CHARS = 60


def shown(value: object, limit: int = ECHO_CHARS) -> str:
    """``repr`` of a string (``str`` of anything else) for a message, cut to ``limit`` characters with an
    ellipsis and the full length (a 6 MB attribute is not echoed whole into a one-line error)."""
    text = value if isinstance(value, str) else str(value)
    if len(text) <= limit:
        return repr(text) if isinstance(value, str) else text
    head = text[:limit] + "..."
    return (repr(head) if isinstance(value, str) else head) + f" ({len(text)} characters)"
