"""Screws, twists and wrenches: frozen values around one ``(..., 6)`` array of Plücker coordinates.

The convention is stated once, in :mod:`storm_core.screws._convention`: ``[s; r × s + h s]`` (eq. 1),
twists ``[ω; v]``, wrenches ``[f; m]``, infinite pitch ``[0; s]``.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from storm_core._validate import FloatArray, as_float_array, as_vector3, check_pitch, check_tolerance
from storm_core.screws._convention import reciprocal_product_array

#: Default relative tolerance of single-screw decisions (infinite pitch, reciprocity).
SCREW_RTOL = 1e-9

#: Relative accuracy of computed coordinates (64 eps): the floor of reciprocity decisions.
ROUNDING_FLOOR = 64 * float(np.finfo(float).eps)

S = TypeVar("S", bound="Screw")


class ScrewKind(enum.Enum):
    """Pitch class of a screw (STORM Table I): zero, finite (non-zero) or infinite."""

    ZERO = "zero pitch"
    FINITE = "finite pitch"
    INFINITE = "infinite pitch"


def _unit(v: FloatArray) -> FloatArray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    out: FloatArray = v / n
    return out


def skew(v: npt.ArrayLike) -> FloatArray:
    """The matrix ``[v]×`` with ``[v]× w = v × w``; ``v`` of shape ``(..., 3)``."""
    a = np.asarray(v, dtype=float)
    z = np.zeros(a.shape[:-1])
    out: FloatArray = np.stack(
        [
            np.stack([z, -a[..., 2], a[..., 1]], -1),
            np.stack([a[..., 2], z, -a[..., 0]], -1),
            np.stack([-a[..., 1], a[..., 0], z], -1),
        ],
        -2,
    )
    return out


def _rotation(rotation: npt.ArrayLike) -> FloatArray:
    """``rotation`` as a float array ``(..., 3, 3)`` of proper rotation matrices (else ValueError)."""
    rot = as_float_array(rotation, "rotation")
    if rot.shape[-2:] != (3, 3):
        raise ValueError(f"rotation: expected shape (..., 3, 3), got {rot.shape}")
    if not np.allclose(rot @ np.swapaxes(rot, -1, -2), np.eye(3), atol=1e-9) or np.any(
        np.linalg.det(rot) < 0
    ):
        raise ValueError("rotation: not a proper rotation matrix (R Rᵀ = I, det R = 1)")
    return rot


def adjoint(rotation: npt.ArrayLike, translation: npt.ArrayLike) -> FloatArray:
    """The 6x6 adjoint ``[[R, 0], [[p]× R, R]]`` of the rigid displacement ``(R, p)``.

    It maps Plücker coordinates ``[s; s0]`` of a screw to those of the displaced screw
    (rotate by ``R``, then translate by ``p``): ``s' = R s``, ``s0' = R s0 + p × R s``.
    Shapes: ``rotation (..., 3, 3)``, ``translation (..., 3)``.
    """
    rot = _rotation(rotation)
    p = as_vector3(translation, "translation")
    shape = np.broadcast_shapes(rot.shape[:-2], p.shape[:-1])
    out = np.zeros((*shape, 6, 6))
    out[..., :3, :3] = rot
    out[..., 3:, 3:] = rot
    out[..., 3:, :3] = skew(p) @ rot
    return out


@dataclass(frozen=True, eq=False)
class Screw:
    """A screw, or a batch of screws, in Plücker coordinates.

    ``coords`` has shape ``(..., 6)``: ``[s; s0]`` with ``s0 = r × s + h s`` (eq. 1), or
    ``[0; s]`` for infinite pitch. The amplitude is part of the value (a twist's rate, a
    wrench's intensity); :meth:`normalized` removes it. Subclasses :class:`Twist` and
    :class:`Wrench` tag the physical meaning so that only a wrench and a twist give power.

    A value: ``==`` is exact equality of the class (a twist is no wrench) and of the coordinates
    (shape and every number; ``-0.0 == 0.0``), and equal screws hash alike (usable in sets and as
    keys); :meth:`isclose` compares within a tolerance.
    """

    coords: FloatArray

    def __post_init__(self) -> None:
        arr = as_float_array(self.coords, "coords", last_dim=6)
        arr = np.array(arr, dtype=float)  # own copy: values are immutable
        arr.setflags(write=False)
        object.__setattr__(self, "coords", arr)

    # ---- constructors -------------------------------------------------------------------
    @classmethod
    def from_plucker(cls: type[S], coords: npt.ArrayLike) -> S:
        """From Plücker coordinates ``[s; s0]`` (shape ``(..., 6)``), taken as given."""
        return cls(as_float_array(coords, "coords", last_dim=6))

    @classmethod
    def from_axis(
        cls: type[S], point: npt.ArrayLike, direction: npt.ArrayLike, pitch: float = 0.0
    ) -> S:
        """Unit screw on the axis through ``point`` along ``direction`` with ``pitch``.

        ``[u; r × u + h u]`` with ``u`` the unit direction (eq. 1); ``pitch=math.inf`` gives
        ``[0; u]`` and ignores ``point``. ``pitch`` is a number (the same for every screw).
        """
        u = _unit(as_vector3(direction, "direction", nonzero=True))
        h = check_pitch(pitch)
        if math.isinf(h):
            u, _ = np.broadcast_arrays(u, as_vector3(point, "point"))
            return cls(np.concatenate([np.zeros_like(u), math.copysign(1.0, h) * u], axis=-1))
        r = as_vector3(point, "point")
        r, u = np.broadcast_arrays(r, u)
        return cls(np.concatenate([u, np.cross(r, u) + h * u], axis=-1))

    @classmethod
    def revolute(cls, point: npt.ArrayLike, axis: npt.ArrayLike) -> Twist:
        """Unit twist of a revolute joint: zero pitch about the line through ``point`` along ``axis``."""
        return Twist.from_axis(point, axis, 0.0)

    @classmethod
    def prismatic(cls, direction: npt.ArrayLike) -> Twist:
        """Unit twist of a prismatic joint: the translation ``[0; u]`` (infinite pitch)."""
        u = _unit(as_vector3(direction, "direction", nonzero=True))
        return Twist(np.concatenate([np.zeros_like(u), u], axis=-1))

    @classmethod
    def helical(cls, point: npt.ArrayLike, axis: npt.ArrayLike, pitch: float) -> Twist:
        """Unit twist of a helical joint of finite ``pitch`` (metres per radian)."""
        h = check_pitch(pitch)
        if math.isinf(h):
            raise ValueError("pitch: a helical joint needs a finite pitch (use prismatic)")
        return Twist.from_axis(point, axis, h)

    @classmethod
    def force(cls, point: npt.ArrayLike, direction: npt.ArrayLike) -> Wrench:
        """Unit pure force (zero-pitch wrench) along the line through ``point`` along ``direction``."""
        return Wrench.from_axis(point, direction, 0.0)

    @classmethod
    def couple(cls, direction: npt.ArrayLike) -> Wrench:
        """Unit pure couple (infinite-pitch wrench) ``[0; u]`` about ``direction``."""
        u = _unit(as_vector3(direction, "direction", nonzero=True))
        return Wrench(np.concatenate([np.zeros_like(u), u], axis=-1))

    # ---- accessors ----------------------------------------------------------------------
    def as_array(self) -> FloatArray:
        """A writable copy of the coordinates, shape ``(..., 6)``."""
        return np.array(self.coords)

    @property
    def shape(self) -> tuple[int, ...]:
        """Batch shape (``()`` for one screw)."""
        return tuple(self.coords.shape[:-1])

    def _is_infinite(self, tol: float = SCREW_RTOL) -> npt.NDArray[np.bool_]:
        s = np.linalg.norm(self.coords[..., :3], axis=-1)
        s0 = np.linalg.norm(self.coords[..., 3:], axis=-1)
        out: npt.NDArray[np.bool_] = s <= tol * s0
        return out

    def is_zero(self) -> npt.NDArray[np.bool_] | bool:
        """True where all six coordinates are zero (not a screw)."""
        z = ~np.any(self.coords != 0.0, axis=-1)
        return bool(z) if z.ndim == 0 else z

    @property
    def pitch(self) -> Any:
        """Pitch ``h = s · s0 / s · s`` (``math.inf`` for ``[0; s]``); float or array ``(...)``.

        A screw whose direction part is below ``SCREW_RTOL`` times its moment part counts as
        infinite pitch (in the length unit of the coordinates).
        """
        s, s0 = self.coords[..., :3], self.coords[..., 3:]
        ss = np.einsum("...i,...i->...", s, s)
        inf = self._is_infinite()
        with np.errstate(divide="ignore", invalid="ignore"):
            h = np.where(inf, np.inf, np.einsum("...i,...i->...", s, s0) / np.where(inf, 1.0, ss))
        return float(h) if h.ndim == 0 else h

    @property
    def direction(self) -> FloatArray:
        """Unit direction of the axis: ``s/|s|``, or ``s0/|s0|`` for infinite pitch. ``(..., 3)``."""
        inf = self._is_infinite()[..., None]
        v = np.where(inf, self.coords[..., 3:], self.coords[..., :3])
        n = np.linalg.norm(v, axis=-1, keepdims=True)
        if np.any(n == 0.0):
            raise ValueError("coords: the zero 6-vector has no direction")
        out: FloatArray = v / n
        return out

    @property
    def point(self) -> FloatArray:
        """Point of the axis nearest the origin, ``s × s0 / s · s`` (eq. 2); NaN for infinite pitch."""
        s, s0 = self.coords[..., :3], self.coords[..., 3:]
        inf = self._is_infinite()[..., None]
        ss = np.einsum("...i,...i->...", s, s)[..., None]
        with np.errstate(divide="ignore", invalid="ignore"):
            p = np.cross(s, s0) / np.where(inf, 1.0, ss)
        out: FloatArray = np.where(inf, np.nan, p)
        return out

    @property
    def magnitude(self) -> Any:
        """Amplitude: ``|s|``, or ``|s0|`` for infinite pitch; float or array ``(...)``."""
        inf = self._is_infinite()
        m = np.where(
            inf, np.linalg.norm(self.coords[..., 3:], axis=-1), np.linalg.norm(self.coords[..., :3], axis=-1)
        )
        return float(m) if m.ndim == 0 else m

    @property
    def kind(self) -> Any:
        """:class:`ScrewKind` of the screw (an object array of them for a batch).

        Zero pitch when ``|h|`` is below ``SCREW_RTOL`` times the axis distance from the
        origin plus one length unit (pitch has units of length).
        """
        h = np.asarray(self.pitch, dtype=float)
        scale = 1.0 + np.linalg.norm(np.nan_to_num(self.point), axis=-1)
        table = np.array([ScrewKind.ZERO, ScrewKind.FINITE, ScrewKind.INFINITE], dtype=object)
        code = np.where(np.isinf(h), 2, np.where(np.abs(h) <= SCREW_RTOL * scale, 0, 1))
        if code.ndim == 0:
            return table[int(code)]
        return table[code]

    def normalized(self: S) -> S:
        """The unit screw on the same axis: ``|s| = 1``, or ``|s0| = 1`` for infinite pitch."""
        m = np.asarray(self.magnitude, dtype=float)
        if np.any(m == 0.0):
            raise ValueError("coords: the zero 6-vector cannot be normalized")
        return type(self)(self.coords / m[..., None])

    def scaled(self: S, amplitude: npt.ArrayLike) -> S:
        """The same axis and pitch with the coordinates multiplied by ``amplitude`` (shape ``(...)``)."""
        a = as_float_array(amplitude, "amplitude")
        return type(self)(self.coords * a[..., None])

    def __getitem__(self: S, index: Any) -> S:
        if self.coords.ndim == 1:
            raise TypeError("a single screw cannot be indexed")
        return type(self)(self.coords[index])

    def __len__(self) -> int:
        if self.coords.ndim == 1:
            raise TypeError("a single screw has no length")
        return int(self.coords.shape[0])

    # ---- comparison ---------------------------------------------------------------------
    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Screw):
            return NotImplemented
        return type(self) is type(other) and bool(np.array_equal(self.coords, other.coords))

    def __hash__(self) -> int:
        return hash((type(self).__name__, self.coords.shape, (self.coords + 0.0).tobytes()))  # + 0.0: -0.0

    def isclose(self, other: Screw, rtol: float = SCREW_RTOL, atol: float = 0.0) -> Any:
        """Whether the coordinates agree within ``atol + rtol · max(|self|, |other|)`` (6-vector norms)
        screw by screw; the same amplitude counts (compare :meth:`normalized` screws for the same axis and
        pitch). A bool, or a bool array over the broadcast batch shapes."""
        if not isinstance(other, Screw):
            raise ValueError(f"other: expected a Screw, got {type(other).__name__}")
        rt, at = check_tolerance(rtol, "rtol"), check_tolerance(atol, "atol")
        a, b = np.broadcast_arrays(self.coords, other.coords)
        size = np.maximum(np.linalg.norm(a, axis=-1), np.linalg.norm(b, axis=-1))
        out = np.linalg.norm(a - b, axis=-1) <= at + rt * size
        return bool(out) if out.ndim == 0 else out

    # ---- operations ---------------------------------------------------------------------
    def reciprocal_product(self, other: Screw) -> Any:
        """``self ∘ other = s·s0' + s0·s'`` (eq. 3); float or array over the batch shapes."""
        v = reciprocal_product_array(self.coords, other.coords)
        return float(v) if v.ndim == 0 else v

    def is_reciprocal(self, other: Screw, tol: float = SCREW_RTOL) -> Any:
        """Whether ``self ∘ other`` vanishes, relative to the size of its two terms.

        ``|a ∘ b| <= tol (|a_s||b_s0| + |a_s0||b_s|)`` after normalizing both screws, so the
        decision does not depend on amplitudes or on the length unit.
        """
        return is_reciprocal(self, other, tol)

    def displaced(self: S, rotation: npt.ArrayLike, translation: npt.ArrayLike) -> S:
        """The screw moved by the rigid displacement ``(R, p)`` (see :func:`adjoint`)."""
        ad = adjoint(rotation, translation)
        return type(self)(np.einsum("...ij,...j->...i", ad, self.coords))

    def in_frame(self: S, rotation: npt.ArrayLike, origin: npt.ArrayLike) -> S:
        """Coordinates in the frame with axes ``rotation`` (columns, in world) and ``origin``.

        ``s' = Rᵀ s``, ``s0' = Rᵀ (s0 − o × s)``: the inverse of :meth:`displaced`.
        """
        rot = _rotation(rotation)
        o = as_vector3(origin, "origin")
        rt = np.swapaxes(rot, -1, -2)
        shifted = np.concatenate(
            [self.coords[..., :3], self.coords[..., 3:] - np.cross(o, self.coords[..., :3])], axis=-1
        )
        moved = np.concatenate([rt @ shifted[..., :3, None], rt @ shifted[..., 3:, None]], -2)
        return type(self)(moved[..., 0])

    def __str__(self) -> str:
        if self.coords.ndim > 1:
            return f"{type(self).__name__}(batch of {self.shape})"
        c = ", ".join(f"{x:.6g}" for x in self.coords)
        return f"{type(self).__name__}([{c}])"


@dataclass(frozen=True, eq=False)
class Twist(Screw):
    """An instantaneous motion ``[ω; v]``: angular velocity, velocity of the point at the origin."""

    def power(self, wrench: Wrench) -> Any:
        """Power ``f · v + m · ω`` of ``wrench`` on this twist (eq. 3)."""
        if not isinstance(wrench, Wrench):
            raise TypeError(f"power: a twist gives power with a Wrench, not {type(wrench).__name__}")
        return self.reciprocal_product(wrench)


@dataclass(frozen=True, eq=False)
class Wrench(Screw):
    """A system of forces ``[f; m]``: resultant force, moment about the origin."""

    def power(self, twist: Twist) -> Any:
        """Power ``f · v + m · ω`` of this wrench on ``twist`` (eq. 3)."""
        if not isinstance(twist, Twist):
            raise TypeError(f"power: a wrench gives power on a Twist, not {type(twist).__name__}")
        return self.reciprocal_product(twist)


def _coords(x: Screw | npt.ArrayLike, name: str) -> FloatArray:
    if isinstance(x, Screw):
        return x.coords
    return as_float_array(x, name, last_dim=6)


def reciprocal_product(a: Screw | npt.ArrayLike, b: Screw | npt.ArrayLike) -> Any:
    """``a ∘ b = a[:3]·b[3:] + a[3:]·b[:3]`` (eq. 3); screws or ``(..., 6)`` arrays, broadcasting."""
    v = reciprocal_product_array(_coords(a, "a"), _coords(b, "b"))
    return float(v) if v.ndim == 0 else v


def is_reciprocal(a: Screw | npt.ArrayLike, b: Screw | npt.ArrayLike, tol: float = SCREW_RTOL) -> Any:
    """Whether ``a ∘ b = 0`` relative to the size of its terms (amplitude- and unit-free).

    ``|a ∘ b| <= tol · (|a_s||b_s0| + |a_s0||b_s|) + ROUNDING_FLOOR |a||b|`` — the last term is
    the accuracy of coordinates that came out of a factorization (an SVD, a frame change), which
    matters when the axes pass near the origin and the terms themselves are small;
    two screws of infinite pitch (``|s| <= SCREW_RTOL |s0|``, as :attr:`Screw.pitch` decides)
    are always reciprocal (Table II).
    """
    t = check_tolerance(tol)
    ca, cb = _coords(a, "a"), _coords(b, "b")
    v = np.abs(reciprocal_product_array(ca, cb))
    sa, s0a = np.linalg.norm(ca[..., :3], axis=-1), np.linalg.norm(ca[..., 3:], axis=-1)
    sb, s0b = np.linalg.norm(cb[..., :3], axis=-1), np.linalg.norm(cb[..., 3:], axis=-1)
    rounding = ROUNDING_FLOOR * np.hypot(sa, s0a) * np.hypot(sb, s0b)
    both_infinite = (sa <= SCREW_RTOL * s0a) & (sb <= SCREW_RTOL * s0b)
    out = (v <= t * (sa * s0b + s0a * sb) + rounding) | both_infinite
    return bool(out) if np.ndim(out) == 0 else out
