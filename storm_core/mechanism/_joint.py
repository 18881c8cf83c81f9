"""Joints: frozen values that expand to elementary 1-DOF screws (STORM Sec. II-A, Table I).

A joint is given in world coordinates at the reference configuration. Its freedoms are
elementary screws taken in a fixed order (product of exponentials inside the joint):

- R, P, H: one screw (zero, infinite, finite pitch);
- C = R(axis) then P(axis); U = R(axis1) then R(axis2); S = three concurrent R (default about x, y, z);
- E (planar) = P(u) then P(v) then R(normal), with ``u, v`` an orthonormal pair in the plane.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
import numpy.typing as npt

from storm_core._validate import MAX_COORDINATE, FloatArray, as_float_array
from storm_core.mechanism._joint_checks import (
    FREE_LIMITS,
    FREEDOMS,
    KINDS,
    N_AXES,
    PARALLEL_SINE,
    check_axes_of_kind,
    checked_axes,
    checked_limits,
    checked_pitch,
    checked_point,
    floats3,
    label,
    read_only,
    unit_axis,
)
from storm_core.mechanism._poses import chain_screws

ActuatedSpec = bool | int | str | Sequence[int] | Sequence[bool]
LimitsSpec = Sequence[float] | Sequence[Sequence[float]] | npt.ArrayLike | None

__all__ = ["FREEDOMS", "KINDS", "PARALLEL_SINE", "ActuatedSpec", "Joint", "LimitsSpec", "plain_joint"]


def _label(name: str, kind: str) -> str:
    return label(name, kind)


def _unit(v: object, what: str, where: str) -> FloatArray:
    return unit_axis(v, what, where)


def _perpendicular(n: FloatArray) -> FloatArray:
    """A unit vector perpendicular to the unit vector ``n`` (deterministic choice)."""
    trial = np.eye(3)[int(np.argmin(np.abs(n)))]
    u = trial - (trial @ n) * n
    out: FloatArray = u / np.linalg.norm(u)
    return out


@dataclass(frozen=True)
class Joint:
    """A joint of ``dof`` freedoms, at the reference configuration, in world coordinates.

    ``point (3,)``: a point of the axis / the centre (U, S) / a point of the plane (E).
    ``axes (k, 3)``: unit axes — R, P, H, C: ``(1, 3)``; U: ``(2, 3)`` (axis1, axis2);
    S: ``(3, 3)`` three independent axes; E: ``(3, 3)`` rows ``u, v, normal`` (orthonormal).
    ``pitch``: H only (metres per radian). ``actuated``: one flag per freedom.
    ``limits (dof, 2)``: range (lower, upper) per freedom. ``inverted``: the joint is traversed
    from its distal to its proximal link (its elementary screws reversed in order and negated).
    """

    kind: str
    point: FloatArray
    axes: FloatArray
    pitch: float = 0.0
    name: str = ""
    actuated: tuple[bool, ...] = ()
    limits: FloatArray = field(default_factory=lambda: np.zeros((0, 2)))  # none: (-inf, inf) per freedom
    inverted: bool = False

    def __post_init__(self) -> None:
        kind = self.kind
        if not isinstance(kind, str) or kind not in FREEDOMS:
            raise ValueError(
                f"{_label(self.name, str(kind))}: unknown joint type {kind!r} "
                f"(expected one of {', '.join(KINDS)})"
            )
        point = checked_point(self.point, self.name, kind)
        axes = checked_axes(self.axes, self.name, kind)
        pitch = checked_pitch(self.pitch, self.name, kind)
        dof = len(FREEDOMS[kind])
        act = tuple(bool(a) for a in self.actuated) if self.actuated else (False,) * dof
        if len(act) != dof:
            raise ValueError(f"{_label(self.name, kind)}: actuated: expected {dof} flags, got {len(act)}")
        object.__setattr__(self, "point", point)
        object.__setattr__(self, "axes", axes)
        object.__setattr__(self, "pitch", pitch)
        object.__setattr__(self, "actuated", act)
        object.__setattr__(self, "limits", checked_limits(self.limits, dof, self.name, kind))
        object.__setattr__(self, "inverted", bool(self.inverted))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Joint):
            return NotImplemented
        return (
            self.kind == other.kind
            and self.name == other.name
            and self.pitch == other.pitch
            and self.actuated == other.actuated
            and self.inverted == other.inverted
            and np.array_equal(self.point, other.point)
            and np.array_equal(self.axes, other.axes)
            and np.array_equal(self.limits, other.limits)
        )

    __hash__ = None  # type: ignore[assignment]

    # ---- constructors -------------------------------------------------------------------
    @classmethod
    def _make(
        cls,
        kind: str,
        point: npt.ArrayLike,
        axes: object,
        pitch: float,
        name: str,
        actuated: ActuatedSpec,
        limits: LimitsSpec,
    ) -> Joint:
        dof = len(FREEDOMS[kind])
        label = _label(name, kind)
        flags = _actuated_flags(actuated, kind, label)
        lim = _limits_array(limits, dof, label)
        if cls is Joint:
            out = plain_joint(kind, point, axes, pitch, name, flags, lim)
            if out is not None:  # the common case, checked on plain floats
                return out
        return cls(
            kind,
            point,  # type: ignore[arg-type]  # checked and made an array by __post_init__
            axes,  # type: ignore[arg-type]
            pitch,
            name,
            flags,
            lim,
        )

    @classmethod
    def revolute(
        cls,
        point: npt.ArrayLike,
        axis: npt.ArrayLike,
        *,
        name: str = "",
        actuated: ActuatedSpec = False,
        limits: LimitsSpec = None,
    ) -> Joint:
        """R: rotation about the line through ``point`` along ``axis`` (a zero-pitch twist)."""
        return cls._make("R", _pt(point, name, "R"), [axis], 0.0, name, actuated, limits)

    @classmethod
    def prismatic(
        cls,
        point: npt.ArrayLike,
        axis: npt.ArrayLike,
        *,
        name: str = "",
        actuated: ActuatedSpec = False,
        limits: LimitsSpec = None,
    ) -> Joint:
        """P: translation along ``axis`` (infinite pitch, ``[0; u]``); ``point`` only locates it (where the
        joint is drawn and the mechanism's extent is measured). ``(point, axis)`` as every joint."""
        return cls._make("P", _pt(point, name, "P"), [axis], 0.0, name, actuated, limits)

    @classmethod
    def helical(
        cls,
        point: npt.ArrayLike,
        axis: npt.ArrayLike,
        pitch: float,
        *,
        name: str = "",
        actuated: ActuatedSpec = False,
        limits: LimitsSpec = None,
    ) -> Joint:
        """H: screw motion of finite ``pitch`` (metres per radian) about the line through ``point``."""
        return cls._make("H", _pt(point, name, "H"), [axis], pitch, name, actuated, limits)

    @classmethod
    def cylindrical(
        cls,
        point: npt.ArrayLike,
        axis: npt.ArrayLike,
        *,
        name: str = "",
        actuated: ActuatedSpec = False,
        limits: LimitsSpec = None,
    ) -> Joint:
        """C = R + P on one axis (freedoms ``("R", "P")``; ``actuated="P"`` drives the slide)."""
        return cls._make("C", _pt(point, name, "C"), [axis], 0.0, name, actuated, limits)

    @classmethod
    def universal(
        cls,
        point: npt.ArrayLike,
        axis1: npt.ArrayLike,
        axis2: npt.ArrayLike,
        *,
        name: str = "",
        actuated: ActuatedSpec = False,
        limits: LimitsSpec = None,
    ) -> Joint:
        """U = R(axis1) then R(axis2), both through ``point``; axis2 turns with axis1."""
        return cls._make("U", _pt(point, name, "U"), [axis1, axis2], 0.0, name, actuated, limits)

    @classmethod
    def spherical(
        cls,
        point: npt.ArrayLike,
        axes: npt.ArrayLike | None = None,
        *,
        name: str = "",
        actuated: ActuatedSpec = False,
        limits: LimitsSpec = None,
    ) -> Joint:
        """S = three concurrent R through ``point`` (about ``axes``, default world x, y, z)."""
        return cls._make(
            "S", _pt(point, name, "S"), _WORLD_AXES if axes is None else axes, 0.0, name, actuated, limits
        )

    @classmethod
    def planar(
        cls,
        point: npt.ArrayLike,
        normal: npt.ArrayLike,
        u: npt.ArrayLike | None = None,
        *,
        name: str = "",
        actuated: ActuatedSpec = False,
        limits: LimitsSpec = None,
    ) -> Joint:
        """E = P(u), P(v) in the plane through ``point`` with ``normal``, then R(normal) about ``point``.

        ``u`` is an in-plane direction (its normal component is removed; default: chosen), ``v = n × u``.
        """
        label = _label(name, "E")
        n = _unit(normal, "normal", label)
        if u is None:
            uu = _perpendicular(n)
        else:
            uu = _unit(u, "u", label)
            uu = uu - (uu @ n) * n
            if np.linalg.norm(uu) < PARALLEL_SINE:
                raise ValueError(f"{label}: u: is parallel to the normal")
            uu = uu / np.linalg.norm(uu)
        return cls._make("E", _pt(point, name, "E"), [uu, np.cross(n, uu), n], 0.0, name, actuated, limits)

    @classmethod
    def from_spec(
        cls,
        kind: str,
        *,
        point: npt.ArrayLike | None = None,
        axis: npt.ArrayLike | None = None,
        axis2: npt.ArrayLike | None = None,
        axes: npt.ArrayLike | None = None,
        normal: npt.ArrayLike | None = None,
        pitch: float = 0.0,
        name: str = "",
        actuated: ActuatedSpec = False,
        limits: LimitsSpec = None,
    ) -> Joint:
        """Any joint by its type letter (for loaders): ``kind`` in R P H C U S E.

        R, H, C need ``point`` and ``axis``; P needs ``axis``; U needs ``point``, ``axis``, ``axis2``;
        S needs ``point`` (``axes`` optional); E needs ``point`` and ``normal`` (``axis`` = in-plane u).
        """
        k = str(kind).upper() if isinstance(kind, str) else kind
        label = _label(name, str(kind))
        if k not in FREEDOMS:
            raise ValueError(f"{label}: unknown joint type {kind!r} (expected one of {', '.join(KINDS)})")

        def need(value: Any, what: str) -> Any:
            if value is None:
                raise ValueError(f"{_label(name, k)}: {what}: required for a {k} joint")
            return value

        kw: dict[str, Any] = {"name": name, "actuated": actuated, "limits": limits}
        if k == "R":
            return cls.revolute(need(point, "point"), need(axis, "axis"), **kw)
        if k == "P":
            return cls.prismatic(np.zeros(3) if point is None else point, need(axis, "axis"), **kw)
        if k == "H":
            return cls.helical(need(point, "point"), need(axis, "axis"), pitch, **kw)
        if k == "C":
            return cls.cylindrical(need(point, "point"), need(axis, "axis"), **kw)
        if k == "U":
            return cls.universal(need(point, "point"), need(axis, "axis"), need(axis2, "axis2"), **kw)
        if k == "S":
            return cls.spherical(need(point, "point"), axes, **kw)
        return cls.planar(need(point, "point"), need(normal, "normal"), axis, **kw)

    # ---- accessors ----------------------------------------------------------------------
    @property
    def dof(self) -> int:
        """Number of freedoms."""
        return len(FREEDOMS[self.kind])

    @property
    def freedoms(self) -> tuple[str, ...]:
        """Elementary kind of each freedom, in order (``C -> ("R", "P")``)."""
        return FREEDOMS[self.kind]

    @property
    def label(self) -> str:
        """``"joint 'name' (kind)"``, for messages."""
        return _label(self.name, self.kind)

    def reference_screws(self) -> FloatArray:
        """``(dof, 6)`` unit twists of the freedoms at the reference configuration (joint order)."""
        out: FloatArray = self._reference_screws.copy()
        return out

    @cached_property
    def _reference_screws(self) -> FloatArray:
        """:meth:`reference_screws`, computed once (a joint is immutable; callers get copies)."""
        out = self._screws_through(self.point)
        out.flags.writeable = False
        return out

    def _screws_through(self, p: FloatArray) -> FloatArray:
        """The freedoms' unit twists ``(dof, 6)`` with the joint's point at ``p`` (its axes as they are):
        ``[a; p × a + h a]`` for a rotation (``h`` the pitch of H), ``[0; a]`` for a translation. On plain
        floats: a few 3-vectors, where a numpy call costs more than the arithmetic (the same roundings)."""
        return np.array(_rows_through(self.kind, p.tolist(), self.axes.tolist(), self.pitch))

    def elementary(self, origin: FloatArray | None = None) -> tuple[tuple[int, ...], FloatArray]:
        """Elementary steps in traversal order: ``(freedom index per step, screws (dof, 6))``.

        For an inverted joint the order is reversed and the screws negated (the inverse of
        ``exp(ξ1 q1) … exp(ξk qk)`` is ``exp(−ξk qk) … exp(−ξ1 q1)``). With ``origin (3,)`` the screws
        are in the frame translated to it: moments about ``origin``, from ``point − origin`` (exact
        where the world moments would round at ``eps |point|``).
        """
        if origin is None or not (origin[0] or origin[1] or origin[2]):
            got: tuple[tuple[int, ...], FloatArray] | None = self.__dict__.get("_elementary")
            if got is None:  # about the world origin: computed once per joint, read-only, shared
                got = self._traversed(self._reference_screws)
                got[1].flags.writeable = False
                self.__dict__["_elementary"] = got  # a cache beside the fields, as a cached_property's
            return got
        return self._traversed(self._screws_through(self.point - origin))

    def _traversed(self, s: FloatArray) -> tuple[tuple[int, ...], FloatArray]:
        idx = _STEPS[len(s)]
        if self.inverted:
            out: FloatArray = -s[::-1]
            return idx[::-1], out
        return idx, s

    def screws(self, q: npt.ArrayLike | None = None) -> FloatArray:
        """``(..., dof, 6)`` unit twists of the freedoms with the joint at its coordinates ``q (..., dof)``.

        Product of exponentials inside the joint: freedom ``i`` is displaced by the motions of
        freedoms ``0 … i−1`` (the second U axis turns with the first). Proximal link at reference.
        """
        s = self.reference_screws()
        if q is None:
            return s
        qq = as_float_array(q, f"{self.label}: q")
        if qq.ndim == 0 or qq.shape[-1] != self.dof:
            raise ValueError(f"{self.label}: q: expected shape (..., {self.dof}), got {qq.shape}")
        out: FloatArray = chain_screws(s, qq)
        return out

    def inverse(self) -> Joint:
        """The same joint traversed from its distal to its proximal link."""
        return self._with(inverted=not self.inverted)

    def renamed(self, name: str) -> Joint:
        """A copy with another name."""
        if not isinstance(name, str):
            raise ValueError(f"{self.label}: name: expected a string, got {type(name).__name__}")
        return self._with(name=name)

    def _with(self, **changes: object) -> Joint:
        """A copy with ``changes`` to fields that no check depends on (the name, the direction of
        traversal): the checked arrays (read-only) and the cached screws are shared, not checked again."""
        out = object.__new__(Joint)
        out.__dict__.update(self.__dict__)
        out.__dict__.update(changes)
        if "inverted" in changes:
            out.__dict__.pop("_elementary", None)  # in traversal order: not the same once inverted
        return out

    def __str__(self) -> str:
        p = ", ".join(f"{x:.4g}" for x in self.point)
        ax = "; ".join("(" + ", ".join(f"{x:.4g}" for x in a) + ")" for a in self.axes)
        extra = f", pitch {self.pitch:.4g}" if self.kind == "H" else ""
        act = [f for f, a in zip(self.freedoms, self.actuated, strict=True) if a]
        acts = f", actuated {'+'.join(act)}" if act else ""
        return f"{self.kind} {self.name!r} at ({p}) axes {ax}{extra}{acts}"


_STEPS = {n: tuple(range(n)) for n in (1, 2, 3)}
_WORLD_AXES = read_only(np.eye(3))  # a spherical joint's default axes x, y, z (read, never written)


def _rows_through(kind: str, pt: list[float], axes: list[list[float]], pitch: float) -> list[list[float]]:
    """The rows of :meth:`Joint._screws_through` on plain floats: the point ``pt``, the unit ``axes``."""
    if kind in ("R", "H"):
        return [_turn(pt, axes[0], pitch)]
    if kind == "P":
        return [[0.0, 0.0, 0.0, *axes[0]]]
    if kind == "C":
        return [_turn(pt, axes[0]), [0.0, 0.0, 0.0, *axes[0]]]
    if kind in ("U", "S"):
        return [_turn(pt, a) for a in axes]
    # E: slides along u and v, then the turn about the normal
    return [[0.0, 0.0, 0.0, *axes[0]], [0.0, 0.0, 0.0, *axes[1]], _turn(pt, axes[2])]


def _turn(p: list[float], a: list[float], h: float | None = None) -> list[float]:
    """The twist ``[a; p × a (+ h a)]`` on plain floats."""
    px, py, pz = p
    x, y, z = a
    m = [py * z - pz * y, pz * x - px * z, px * y - py * x]
    return [x, y, z, *(m if h is None else [m[0] + h * x, m[1] + h * y, m[2] + h * z])]


def plain_joint(kind: str, point: object, axes: object, pitch: float, name: str, actuated: tuple[bool, ...],
                limits: FloatArray, inverted: bool = False, *, file_axes: bool = False) -> Joint | None:
    """A new joint (with its reference screws) when its point and axes are finite 3-vectors of numbers in
    the range of safe squares and its pitch a plain number: the checks of :meth:`Joint.__post_init__`
    (:func:`~storm_core.mechanism._joint_checks.checked_point`, ``checked_axes``, ``checked_pitch``,
    ``checked_limits``, the same messages) on plain floats, where a numpy call costs more than the arithmetic
    (the same roundings); None for anything else (``Joint(...)`` then checks it and says why). ``kind`` is a
    known type and ``actuated`` holds one flag per freedom. ``file_axes``: axes already unit (within 4 eps
    of length 1, within 8 eps of the unit rows) are kept bit for bit, as a file stores a joint's own axes."""
    pt = floats3(point)
    if pt is None or max(abs(pt[0]), abs(pt[1]), abs(pt[2])) > MAX_COORDINATE:
        return None
    if not isinstance(axes, (list, np.ndarray)) or len(axes) != N_AXES[kind]:
        return None
    if type(pitch) not in (float, int):
        return None
    raw, units = [], []
    for a in axes:
        xyz = floats3(a)
        if xyz is None:
            return None
        x, y, z = xyz
        if not 1e-150 < max(abs(x), abs(y), abs(z)) < 1e150:
            return None
        n = math.sqrt(x * x + y * y + z * z)  # the roundings of row / np.linalg.norm(row)
        raw.append(xyz)
        units.append([x / n, y / n, z / n])
    if kind in ("U", "S", "E"):
        check_axes_of_kind(units, name, kind)
    h = checked_pitch(pitch, name, kind)
    lim = checked_limits(limits, len(actuated), name, kind)
    if file_axes and raw != units and _unit_within(raw, units):
        units = raw
    rows = _rows_through(kind, pt, units, h)
    screws = read_only(np.array(rows))  # about the world origin, as the joint would cache them on first use
    out = object.__new__(Joint)
    out.__dict__.update(kind=kind, point=read_only(np.array(pt)), axes=read_only(np.array(units)), pitch=h,
                        name=name, actuated=actuated, limits=lim, inverted=bool(inverted),
                        _reference_screws=screws)
    if not inverted:  # in traversal order: an inverted joint's on first use
        out.__dict__["_elementary"] = (_STEPS[len(rows)], screws)
    return out


_EPS = float(np.finfo(float).eps)


def _unit_within(raw: list[list[float]], units: list[list[float]]) -> bool:
    """Every row of ``raw`` within 4 eps of unit length and within 8 eps of its unit row (``units``)."""
    for (x, y, z), u in zip(raw, units, strict=True):
        if not abs(math.sqrt(x * x + y * y + z * z) - 1.0) <= 4 * _EPS:
            return False
        if not (abs(u[0] - x) <= 8 * _EPS and abs(u[1] - y) <= 8 * _EPS and abs(u[2] - z) <= 8 * _EPS):
            return False
    return True


def _pt(point: npt.ArrayLike | None, name: str, kind: str) -> npt.ArrayLike:
    """The point given, or the origin (the joint checks it, once)."""
    return np.zeros(3) if point is None else point


def _actuated_flags(spec: ActuatedSpec, kind: str, label: str) -> tuple[bool, ...]:
    freedoms = FREEDOMS[kind]
    dof = len(freedoms)
    if isinstance(spec, (bool, np.bool_)):
        return (bool(spec),) * dof
    if isinstance(spec, str):
        hits = [i for i, f in enumerate(freedoms) if f == spec.upper()]
        if len(hits) != 1:
            raise ValueError(
                f"{label}: actuated: {spec!r} does not name exactly one freedom of {'+'.join(freedoms)}"
            )
        return tuple(i == hits[0] for i in range(dof))
    if isinstance(spec, (int, np.integer)):
        items: list[Any] = [int(spec)]
    else:
        try:
            items = list(spec)
        except TypeError:
            raise ValueError(
                f"{label}: actuated: expected a bool, a freedom index or letter, got {spec!r}"
            ) from None
        if items and all(isinstance(x, (bool, np.bool_)) for x in items):
            if len(items) != dof:
                raise ValueError(f"{label}: actuated: expected {dof} flags, got {len(items)}")
            return tuple(bool(x) for x in items)
    flags = [False] * dof
    for i in items:
        if not isinstance(i, (int, np.integer)) or not 0 <= int(i) < dof:
            raise ValueError(f"{label}: actuated: freedom index {i!r} out of range 0..{dof - 1}")
        flags[int(i)] = True
    return tuple(flags)


def _limits_array(spec: LimitsSpec, dof: int, label: str) -> FloatArray:
    if spec is None:
        return FREE_LIMITS[dof]
    try:
        arr = np.asarray(spec, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{label}: limits: cannot be read as numbers ({spec!r})") from None
    if arr.shape == (2,):
        arr = np.tile(arr, (dof, 1))
    if arr.shape != (dof, 2):
        raise ValueError(
            f"{label}: limits: expected (lower, upper) or {dof} such pairs, got shape {arr.shape}"
        )
    return arr
