"""Overlay settings (:class:`OverlayStyle`) and the checks of the values an overlay is given.

Colours are RGBA in [0, 1]; lengths in :class:`OverlayStyle` are fractions of a scene scale (by default
the model's ``stat.extent``), line widths pixels of a 480-row image; lengths given on an overlay are
metres. Every check raises a one-line ``ValueError`` naming the argument.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Literal, Protocol

import numpy as np

from storm_core import Screw, ScrewSystem, Twist, Wrench
from storm_sim.render._primitives import FloatArray

RGBA = tuple[float, float, float, float]
Role = Literal["twist", "wrench", "screw"]
ROLES: tuple[str, ...] = ("twist", "wrench", "screw")



# ---- settings -----------------------------------------------------------------------------------
_COUNTS = ("arc_segments", "helix_segments", "pencil_count", "bundle_count")
_UNIT_RANGE = ("finite_alpha", "emission", "specular")


@dataclass(frozen=True)
class OverlayStyle:
    """Colours and sizes of the overlays.

    Colours are RGBA in [0, 1]; ``finite_alpha`` multiplies the alpha of finite-pitch screws
    (Table I: transparent). Lengths are fractions of the scene scale: the axis segment
    ``axis_length``; the curved arrow, an arc of ``arc_segments`` lines of radius ``arc_radius``
    spanning ``arc_angle`` radians counter-clockwise about the screw direction (right-hand rule),
    centred on the axis at ``arc_position`` of the half-length towards ``+s``, ending in a flat
    double arrowhead (two crossed triangles) of ``head_length`` and ``head_width``; a finite-pitch
    screw has instead a helix of ``helix_turns`` turns in ``helix_segments`` lines, of the same radius,
    centred at the same place, whose lead per turn is ``2π·pitch`` clipped to ``helix_lead_min`` ..
    ``helix_lead_max`` (right-handed for a positive pitch), ending in the same arrowhead; the
    infinite-pitch pyramid ``pyramid_length`` by ``pyramid_width``; planes of half-side
    ``plane_size``. Line widths (``line_width``, ``arc_width``, ``pencil_width``) are pixels at an
    image height of 480 and scale with the image height.
    """

    twist_rgba: RGBA = (0.10, 0.10, 0.10, 1.0)
    wrench_rgba: RGBA = (0.86, 0.06, 0.06, 1.0)
    screw_rgba: RGBA = (0.10, 0.35, 0.85, 1.0)
    plane_rgba: RGBA = (0.55, 0.55, 0.62, 0.30)
    finite_alpha: float = 0.4
    axis_length: float = 0.7
    line_width: float = 3.0
    arc_width: float = 2.5
    pencil_width: float = 2.0
    arc_radius: float = 0.05
    arc_angle: float = 1.5 * math.pi
    arc_segments: int = 6
    arc_position: float = 0.6
    helix_turns: float = 2.5
    helix_segments: int = 20
    helix_lead_min: float = 0.025
    helix_lead_max: float = 0.08
    head_length: float = 0.04
    head_width: float = 0.035
    pyramid_length: float = 0.07
    pyramid_width: float = 0.05
    plane_size: float = 0.35
    pencil_count: int = 7
    bundle_count: int = 12
    emission: float = 0.3
    specular: float = 0.2

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name.endswith("_rgba"):
                object.__setattr__(self, f.name, _rgba(value, f"style.{f.name}"))
            elif f.name in _COUNTS:
                if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                    raise ValueError(f"style.{f.name}: must be a positive integer, got {value!r}")
            else:
                v = _number(value, f"style.{f.name}")
                ok = v >= 0.0 if f.name in (*_UNIT_RANGE, "arc_position") else v > 0.0
                if not ok or (f.name in _UNIT_RANGE and v > 1.0):
                    raise ValueError(f"style.{f.name}: out of range, got {value!r}")
        if self.helix_lead_min > self.helix_lead_max:
            raise ValueError(f"style.helix_lead_min: must not exceed helix_lead_max "
                             f"({self.helix_lead_max!r}), got {self.helix_lead_min!r}")

    def role_rgba(self, role: str) -> RGBA:
        """The colour of a role: red for wrenches, dark grey for twists, blue for plain screws."""
        return {"twist": self.twist_rgba, "wrench": self.wrench_rgba, "screw": self.screw_rgba}[role]


def _number(value: object, name: str) -> float:
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name}: must be finite, got {value!r}")
    return v


def _rgba(value: object, name: str) -> RGBA:
    if isinstance(value, tuple) and len(value) == 4 and all(  # the common case, without NumPy
            isinstance(v, (int, float)) and not isinstance(v, bool) and 0.0 <= v <= 1.0 for v in value):
        return (float(value[0]), float(value[1]), float(value[2]), float(value[3]))
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be 4 numbers (r, g, b, a), got {value!r}") from None
    if arr.shape != (4,) or not np.all(np.isfinite(arr)) or np.any(arr < 0.0) or np.any(arr > 1.0):
        raise ValueError(f"{name}: must be 4 numbers in [0, 1] (r, g, b, a), got {value!r}")
    return (float(arr[0]), float(arr[1]), float(arr[2]), float(arr[3]))


def _vec3(value: object, name: str) -> tuple[float, float, float]:
    """The 3-vector ``value`` as plain floats, checked finite (one pass, no NumPy for an array)."""
    if type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (3,):
        x, y, z = value.tolist()
    else:
        try:
            arr = np.array(value, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"{name}: must be 3 numbers, got {value!r}") from None
        if arr.shape != (3,):
            raise ValueError(f"{name}: must be 3 finite numbers, got {value!r}")
        x, y, z = arr.tolist()
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        raise ValueError(f"{name}: must be 3 finite numbers, got {value!r}")
    return x, y, z


def _unit3(v: tuple[float, float, float], name: str) -> tuple[float, float, float]:
    """``v`` divided by its length; ``name``: zero-length direction if it is zero."""
    x, y, z = v
    n = math.sqrt(x * x + y * y + z * z)
    if n == 0.0:
        raise ValueError(f"{name}: zero-length direction")
    return x / n, y / n, z / n


def _frozen(v: Sequence[float] | FloatArray) -> FloatArray:
    """A read-only array of the floats ``v``."""
    out = np.array(v)
    out.setflags(write=False)
    return out


def _point(value: object, name: str) -> FloatArray:
    """A read-only copy of the 3-vector ``value``, checked finite."""
    return _frozen(_vec3(value, name))


def _frame3(z: tuple[float, float, float]) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """The first two columns of :func:`frames` for one unit vector ``z``, in plain floats
    (a NumPy batch of one costs tens of microseconds)."""
    z0, z1, z2 = z
    a0, a1, a2 = abs(z0), abs(z1), abs(z2)
    if a0 <= a1 and a0 <= a2:  # np.argmin: the first of equal minima
        x = (0.0, -z2, z1)  # e_x × z
    elif a1 <= a2:
        x = (z2, 0.0, -z0)  # e_y × z
    else:
        x = (-z1, z0, 0.0)  # e_z × z
    n = math.sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
    x0, x1, x2 = x[0] / n, x[1] / n, x[2] / n
    return (x0, x1, x2), (z1 * x2 - z2 * x1, z2 * x0 - z0 * x2, z0 * x1 - z1 * x0)


def _cross3(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float]:
    """``a × b`` of two 3-vectors in plain floats (as :func:`_cross`)."""
    return a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]


def _positive(value: object, name: str) -> float:
    v = _number(value, name)
    if v <= 0.0:
        raise ValueError(f"{name}: must be positive, got {value!r}")
    return v


def _screw_rows(screws: object, role: str | None, name: str) -> tuple[FloatArray, Role]:
    """Rows ``(k, 6)`` and the role: ScrewSystem (its basis, its role), Screw batch, or an array."""
    implied: str = "screw"
    if isinstance(screws, ScrewSystem):
        rows, implied = screws.basis, screws.role
    elif isinstance(screws, Screw):
        rows = np.atleast_2d(screws.coords)
        if isinstance(screws, (Twist, Wrench)):
            implied = "twist" if isinstance(screws, Twist) else "wrench"
    else:
        try:
            rows = np.asarray(screws, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(
                f"{name}: must be a ScrewSystem, a Screw or a (k, 6) array, got {screws!r}"
            ) from None
        if rows.ndim == 1:
            rows = rows[None]
        if rows.ndim != 2 or rows.shape[1] != 6:
            raise ValueError(f"{name}: expected shape (k, 6), got {rows.shape}")
    if not np.isfinite(rows).all():
        raise ValueError(f"{name}: contains NaN or infinite coordinates")
    nonzero = (rows != 0.0).any(axis=1)
    if not nonzero.all():
        raise ValueError(f"{name}: row {int(np.flatnonzero(~nonzero)[0])} is the zero 6-vector (not a screw)")
    chosen = implied if role is None else role
    if chosen not in ROLES:
        raise ValueError(f"role: must be one of {', '.join(ROLES)}, got {role!r}")
    out = np.array(rows, dtype=float)
    out.setflags(write=False)
    return out, chosen  # type: ignore[return-value]




class _GlyphOptions(Protocol):
    """The optional settings shared by :class:`ScrewOverlay` and :class:`PencilOverlay`."""

    @property
    def anchor(self) -> FloatArray | None: ...

    @property
    def length(self) -> float | None: ...

    @property
    def rgba(self) -> RGBA | None: ...


def _check_glyph_options(overlay: _GlyphOptions) -> None:
    """Check and store the optional ``anchor`` (point), ``length`` (positive) and ``rgba`` of an overlay."""
    if overlay.anchor is not None:
        object.__setattr__(overlay, "anchor", _point(overlay.anchor, "anchor"))
    if overlay.length is not None:
        object.__setattr__(overlay, "length", _positive(overlay.length, "length"))
    if overlay.rgba is not None:
        object.__setattr__(overlay, "rgba", _rgba(overlay.rgba, "rgba"))


class _CheckedBasis:
    """Rows ``(k, 6)`` built by :meth:`ScrewOverlay.from_axes` or :class:`PencilOverlay`'s constructors:
    finite, nonzero (independent for a pencil) and read-only by construction, so ``__post_init__``
    takes them without checking them again."""

    __slots__ = ("orthonormal", "rows")

    def __init__(self, rows: FloatArray, orthonormal: bool = False) -> None:
        self.rows = rows
        self.orthonormal = orthonormal  # unit, orthogonal direction parts
