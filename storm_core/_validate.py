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
