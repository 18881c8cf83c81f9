"""Screw systems classified into named types with their geometric data (STORM Sec. II-D, Table III;
Hunt, *Kinematic Geometry of Mechanisms*, ch. 12; Gibson and Hunt 1990; Dai, *Screw Algebra and Kinematic
Approaches*, for the special systems).

A system of order ``n`` with ``d`` independent directions holds ``k = n − d`` independent infinite-pitch
screws (couples / translations). The type follows from ``(d, k)``, from how the couples lie against the
directions, and from the principal pitches (:mod:`storm_core.screws._principal`). 4- and 5-systems are
named through their reciprocal (a 2- or 1-system), the 0- and 6-systems are the empty and the whole space.

Every decision is a relative value compared with ``tol`` in the normalized coordinates of
:mod:`storm_core.screws._rank` (the rule of the rank decisions): a direction part's singular value, the
cosine or sine between a couple and a direction, the difference of two normalized pitches ``ĥ = h / L``
(relative to ``max(1, |ĥ|)``). A value ``<= tol`` makes the system special; :class:`TypeMargin` reports the
largest such value (the slack of the special type) and the smallest value above ``tol`` (how close the
system is to the next special type, and which).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from storm_core._tolerances import DEFAULT_RTOL, NEAR_SINGULAR_FACTOR
from storm_core._validate import FloatArray
from storm_core.screws._classify_text import json_vector, reciprocal_text, type_text
from storm_core.screws._convention import cross
from storm_core.screws._principal import (
    Decision,
    NormalizedSystem,
    PrincipalScrews,
    as_system,
    normalized_system,
    principal_of,
    principal_screws,
)
from storm_core.screws._system import ScrewSystem

#: The general type of each order; every other type is special (``SystemType.special``).
GENERAL_KINDS: dict[int, str] = {1: "screw", 2: "cylindroid", 3: "general_3_system"}

#: Every type of order 0..3 (4- and 5-systems are ``"reciprocal_of_" + `` the type of their reciprocal).
KINDS: tuple[str, ...] = (
    "empty", "everything",
    "line", "screw", "infinite_pitch",
    "cylindroid", "planar_pencil_concurrent", "planar_pencil_parallel", "coaxial_all_pitches",
    "parallel_varying_pitch", "planar_pencil_infinite",
    "general_3_system", "3_system_two_equal_pitches", "bundle", "planar_field", "3_system_normal_couple",
    "3_system_one_couple", "parallel_lines_all", "parallel_plane_axial_couple", "3_system_two_couples",
    "all_infinite_pitch",
)

_NAN3 = np.full(3, np.nan)


@dataclass(frozen=True)
class TypeMargin:
    """How firmly the type was decided at ``tol``. ``slack``: the largest value decided special (``<= tol``,
    0.0 when none: the type is as general as its order allows); ``nearest``: the smallest value decided
    general (``> tol``; ``inf`` when none), the distance to the next special type ``nearest_type``
    (the condition, e.g. ``"equal principal pitches"``)."""

    tol: float
    slack: float
    nearest: float
    nearest_type: str

    @property
    def near_special(self) -> bool:
        """True when :attr:`nearest` is within ``NEAR_SINGULAR_FACTOR`` of ``tol`` (as the ranks)."""
        return bool(self.nearest < NEAR_SINGULAR_FACTOR * self.tol)

    def __str__(self) -> str:
        if not math.isfinite(self.nearest):
            return f"tol {self.tol:.1e}: no more special type"
        return (f"tol {self.tol:.1e}: {self.nearest:.2e} from {self.nearest_type}"
                + (" (NEAR)" if self.near_special else ""))

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-ready data (``nearest`` null when infinite)."""
        return {"tol": self.tol, "slack": self.slack,
                "nearest": self.nearest if math.isfinite(self.nearest) else None,
                "nearest_type": self.nearest_type or None, "near_special": self.near_special}


@dataclass
class _Checks:
    """The decisions of one classification, collected for its :class:`TypeMargin`."""

    tol: float
    special: list[float] = field(default_factory=list)
    general: list[tuple[float, str]] = field(default_factory=list)

    def small(self, value: float, condition: str) -> bool:
        """Whether ``value`` is at most ``tol`` (the condition holds), recorded either way."""
        if value <= self.tol:
            self.special.append(value)
            return True
        self.general.append((value, condition))
        return False

    def decision(self, d: Decision, condition: str) -> None:
        """Record a rank decision: its dropped values held the condition, its kept ones did not."""
        if d.rank and math.isfinite(d.smallest_kept):
            self.general.append((d.smallest_kept, condition))
        if d.largest_dropped > 0.0:
            self.special.append(d.largest_dropped)

    def margin(self) -> TypeMargin:
        near = min(self.general, default=(math.inf, ""))
        return TypeMargin(self.tol, max(self.special, default=0.0), near[0], near[1])


@dataclass(frozen=True)
class SystemType:
    """A screw system's named type and its geometric data (world coordinates, the system's length unit).

    ``kind``: one of :data:`KINDS`, or ``"reciprocal_of_<kind>"`` for a 4- or 5-system. ``point (3,)``:
    the centre, the common point or a point of the axis or plane (NaN when the type has none);
    ``normal (3,)``: the unit normal of the type's plane or its nodal axis (NaN when none);
    ``directions (j, 3)``: the type's unit directions (principal axes, the pencil's line direction, the
    couples of an infinite-pitch system); ``pitches (j,)``: the pitch along each direction (``inf`` for a
    couple, NaN where the pitch varies); ``principal``: the principal screws; ``margin``: how firmly the
    type was decided; ``reciprocal``: the reciprocal's type for a 4- or 5-system, else None; ``text``:
    the sentence (words by ``role``: forces and couples, rotations and translations, lines)."""

    kind: str
    order: int
    role: str
    text: str
    point: FloatArray
    normal: FloatArray
    directions: FloatArray
    pitches: FloatArray
    principal: PrincipalScrews
    margin: TypeMargin
    reciprocal: SystemType | None = None

    @property
    def special(self) -> bool:
        """False for the general type of its order (and for the reciprocal of one)."""
        kind = self.reciprocal.kind if self.reciprocal is not None else self.kind
        order = self.reciprocal.order if self.reciprocal is not None else self.order
        return kind != GENERAL_KINDS.get(order, "")

    def __str__(self) -> str:
        return self.text

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-ready data: NaN and infinity as null."""
        return {
            "kind": self.kind, "order": self.order, "role": self.role, "text": self.text,
            "special": self.special, "point": json_vector(self.point), "normal": json_vector(self.normal),
            "directions": [json_vector(d) for d in self.directions],
            "pitches": [float(h) if math.isfinite(h) else None for h in self.pitches],
            "principal_pitches": [float(h) for h in self.principal.pitches],
            "centre": json_vector(self.principal.centre), "margin": self.margin.to_dict(),
            "reciprocal": self.reciprocal.to_dict() if self.reciprocal is not None else None,
        }


@dataclass(frozen=True)
class _Found:
    kind: str
    point: FloatArray
    normal: FloatArray
    directions: FloatArray
    pitches: FloatArray


def _oriented(rows: FloatArray) -> FloatArray:
    """Direction rows with their largest entry positive (a direction of an axis or a normal has no sign)."""
    if rows.shape[0] == 0 or not np.all(np.isfinite(rows)):
        return rows
    lead = np.abs(rows).argmax(axis=1)
    sign = np.where(rows[np.arange(rows.shape[0]), lead] < 0.0, -1.0, 1.0)
    out: FloatArray = rows * sign[:, None]
    return out


def _unit(v: FloatArray) -> FloatArray:
    n = float(np.linalg.norm(v))
    out: FloatArray = v / n if n > 0.0 else np.full(3, np.nan)
    return out


def _axis_point(ns: NormalizedSystem, row: FloatArray) -> FloatArray:
    """World point of the axis of the normalized finite screw ``row`` nearest the centroid."""
    s = row[:3]
    return ns.world_point(cross(s, row[3:]) / float(s @ s))


def _pitch_hat(h: FloatArray, ns: NormalizedSystem) -> FloatArray:
    out: FloatArray = np.asarray(h, float) / ns.length
    return out


def _zeroed(h: FloatArray, ns: NormalizedSystem, checks: _Checks, named: bool = True) -> FloatArray:
    """Finite pitches ``h`` with those decided zero (``|ĥ| / max(1, |ĥ|) <= tol``) set to exactly 0;
    ``named``: the type's name depends on it (forces, not wrenches), so it counts in the margin."""
    out: FloatArray = np.array(h, float)
    if not named:
        checks = _Checks(checks.tol)
    for i, x in enumerate(out):
        if math.isfinite(x) and checks.small(abs(x / ns.length) / max(1.0, abs(x / ns.length)), "zero pitch"):
            out[i] = 0.0
    return out


def _equal(a: float, b: float, checks: _Checks, condition: str) -> bool:
    return checks.small(abs(a - b) / max(1.0, abs(a), abs(b)), condition)


def _order1(ns: NormalizedSystem, pr: PrincipalScrews, checks: _Checks) -> _Found:
    if ns.couples.shape[0]:
        return _Found("infinite_pitch", _NAN3, _NAN3, pr.couples, np.array([math.inf]))
    h = _zeroed(pr.pitches, ns, checks)
    return _Found("line" if h[0] == 0.0 else "screw", pr.centre, _NAN3, pr.directions, h)


def _order2(ns: NormalizedSystem, pr: PrincipalScrews, checks: _Checks) -> _Found:
    d = ns.finite.shape[0]
    if d == 0:
        normal = _unit(cross(ns.couples[0], ns.couples[1]))
        return _Found("planar_pencil_infinite", _NAN3, normal, pr.couples, np.full(2, math.inf))
    if d == 2:
        ha, hb = _pitch_hat(pr.pitches, ns)
        if _equal(ha, hb, checks, "equal principal pitches"):
            h = 0.5 * float(pr.pitches.sum())
            return _Found("planar_pencil_concurrent", pr.centre, pr.nodal_axis, pr.directions,
                          _zeroed(np.array([h, h]), ns, checks))
        pitches = _zeroed(pr.pitches, ns, checks, named=False)
        return _Found("cylindroid", pr.centre, pr.nodal_axis, pr.directions, pitches)
    s, c = ns.directions[0], ns.couples[0]
    finite = ns.finite[0]
    if pr.screws.shape[0]:  # the couple is normal to the direction: a plane of parallel screws
        pitch = _zeroed(pr.pitches, ns, checks)
        return _Found("planar_pencil_parallel", pr.centre, c.copy(), pr.directions, pitch)
    sine = float(np.linalg.norm(cross(s, c)))
    if checks.small(sine, "a couple along the screws"):
        return _Found("coaxial_all_pitches", _axis_point(ns, finite), _NAN3, s[None].copy(),
                      np.array([math.nan]))
    normal = _unit(c - float(c @ s) * s)
    return _Found("parallel_varying_pitch", _axis_point(ns, finite), normal, s[None].copy(),
                  np.array([math.nan]))


def _order3_finite(ns: NormalizedSystem, pr: PrincipalScrews, checks: _Checks) -> _Found:
    h = _pitch_hat(pr.pitches, ns)
    low = _equal(h[0], h[1], checks, "two equal principal pitches")
    high = _equal(h[1], h[2], checks, "two equal principal pitches")
    if low and high and _equal(h[0], h[2], checks, "three equal principal pitches"):
        mean = float(pr.pitches.mean())
        return _Found("bundle", pr.centre, _NAN3, pr.directions, _zeroed(np.full(3, mean), ns, checks))
    kind = "3_system_two_equal_pitches" if low or high else "general_3_system"
    return _Found(kind, pr.centre, _NAN3, pr.directions, _zeroed(pr.pitches, ns, checks, named=False))


def _order3_one_couple(ns: NormalizedSystem, pr: PrincipalScrews, checks: _Checks) -> _Found:
    c = ns.couples[0]
    plane = _unit(cross(ns.directions[0], ns.directions[1]))
    if pr.screws.shape[0] == 2:  # the couple is normal to the plane of the directions
        ha, hb = _pitch_hat(pr.pitches, ns)
        if _equal(ha, hb, checks, "equal principal pitches"):
            h = 0.5 * float(pr.pitches.sum())
            both = _zeroed(np.array([h, h]), ns, checks)
            return _Found("planar_field", pr.centre, plane, pr.directions, both)
        pitches = _zeroed(pr.pitches, ns, checks, named=False)
        return _Found("3_system_normal_couple", pr.centre, plane, pr.directions, pitches)
    directions = np.concatenate([pr.directions, c[None]])
    return _Found("3_system_one_couple", pr.centre, plane, directions,
                  np.append(pr.pitches, math.inf))


def _order3_two_couples(ns: NormalizedSystem, pr: PrincipalScrews, checks: _Checks) -> _Found:
    s = ns.directions[0]
    normal = _unit(cross(ns.couples[0], ns.couples[1]))
    if pr.screws.shape[0]:  # the couples are normal to the direction: every parallel screw
        return _Found("parallel_lines_all", _NAN3, _NAN3, pr.directions, _zeroed(pr.pitches, ns, checks))
    out_of_plane = abs(float(s @ normal))
    if checks.small(out_of_plane, "the couples' plane holding the direction"):
        across = _unit(cross(normal, s))  # the couple normal to the lines: the plane's normal
        return _Found("parallel_plane_axial_couple", _axis_point(ns, ns.finite[0]), across, s[None].copy(),
                      np.array([math.nan]))
    return _Found("3_system_two_couples", _axis_point(ns, ns.finite[0]), normal, s[None].copy(),
                  np.array([math.nan]))


def _found(ns: NormalizedSystem, pr: PrincipalScrews, checks: _Checks, order: int) -> _Found:
    if order == 1:
        return _order1(ns, pr, checks)
    if order == 2:
        return _order2(ns, pr, checks)
    d = ns.finite.shape[0]
    if d == 3:
        return _order3_finite(ns, pr, checks)
    if d == 2:
        return _order3_one_couple(ns, pr, checks)
    if d == 1:
        return _order3_two_couples(ns, pr, checks)
    return _Found("all_infinite_pitch", _NAN3, _NAN3, pr.couples, np.full(3, math.inf))


def classify_system(screws: object, role: str | None = None, tol: float = DEFAULT_RTOL) -> SystemType:
    """The named type of the system spanned by ``screws`` (a :class:`ScrewSystem`, a ``(k, 6)`` array or
    screws) with its data; ``role`` ("twist", "wrench", "screw") names the words, default the system's."""
    system = as_system(screws, tol)
    role = role or system.role
    n, t = system.order, system.tol
    if n in (0, 6) or n >= 4:
        return _whole_or_reciprocal(system, role)
    ns = normalized_system(system.coords, n, t)
    pr = principal_of(ns, n, t)
    checks = _Checks(t)
    checks.decision(ns.direction_decision, "an infinite-pitch screw")
    checks.decision(pr.decisions[1], "a couple normal to the directions")
    f = _found(ns, pr, checks, n)
    f = _Found(f.kind, f.point, _oriented(f.normal[None])[0], _oriented(f.directions), f.pitches)
    margin = checks.margin()
    text = type_text(f.kind, role, f.point, f.normal, f.directions, f.pitches)
    return SystemType(f.kind, n, role, text, f.point, f.normal, f.directions, f.pitches, pr, margin)


def _whole_or_reciprocal(system: ScrewSystem, role: str) -> SystemType:
    n, t = system.order, system.tol
    pr = principal_screws(system)
    if n in (0, 6):
        kind = "empty" if n == 0 else "everything"
        text = type_text(kind, role, _NAN3, _NAN3, np.zeros((0, 3)), np.zeros(0))
        return SystemType(kind, n, role, text, _NAN3, _NAN3, np.zeros((0, 3)), np.zeros(0), pr,
                          TypeMargin(t, 0.0, math.inf, ""))
    dual = {"twist": "wrench", "wrench": "twist"}.get(role, "screw")
    recip = classify_system(system.reciprocal(), dual, t)
    pitches = -recip.pitches  # coaxial screws of opposite pitch (Hunt 12.4); a couple stays infinite
    pitches[np.isinf(recip.pitches)] = math.inf
    text = reciprocal_text(recip.kind, recip.text, role, recip.point, recip.normal, recip.directions,
                           recip.pitches)
    return SystemType("reciprocal_of_" + recip.kind, n, role, text, recip.point, recip.normal,
                      recip.directions, pitches, pr, recip.margin, recip)


def classify_batch(screws: object, role: str = "screw", tol: float = DEFAULT_RTOL) -> tuple[SystemType, ...]:
    """:func:`classify_system` of each system of an ``(N, k, 6)`` array (zero rows are padding)."""
    arr = np.asarray(screws, dtype=float)
    if arr.ndim != 3 or arr.shape[2] != 6:
        raise ValueError(f"screws: expected shape (N, k, 6), got {arr.shape}")
    return tuple(classify_system(ScrewSystem(rows, role, tol)) for rows in arr)  # type: ignore[arg-type]
