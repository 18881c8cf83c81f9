"""Geometric reciprocity (STORM eqs. 4-5, Table II): pitches, common normal, twist angle.

For two screws of finite pitch ``h``, ``h'`` on axes with unit directions ``u``, ``u'``, let
``λ`` be the angle from ``u`` to ``u'`` (in ``[0, π]``) and ``r`` the signed length of the
common normal, measured along ``u × u' / |u × u'|`` from the first axis to the second. Then
for unit screws ``ζ ∘ ξ = (h + h') cos λ − r sin λ`` (eq. 4), and they are reciprocal when
it vanishes (eq. 5). A screw of infinite pitch ``[0; u]`` has ``ζ ∘ ξ = cos λ`` with any
finite screw, and two of them are always reciprocal.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from storm_core._validate import check_tolerance
from storm_core.screws._screw import ROUNDING_FLOOR, SCREW_RTOL, Screw


class Reciprocity(enum.Enum):
    """Which reciprocity condition of Table II (or eq. 5 in general) two screws meet."""

    COPLANAR_ZERO_PITCH = "coplanar zero-pitch lines (intersecting or parallel)"
    ZERO_PERPENDICULAR_INFINITE = "zero pitch perpendicular to infinite pitch"
    FINITE_PERPENDICULAR_INFINITE = "finite pitch perpendicular to infinite pitch"
    BOTH_INFINITE = "two infinite pitches (always reciprocal)"
    PITCH_DISTANCE_ANGLE = "(h + h') cos λ − r sin λ = 0 (eq. 5)"
    NOT_RECIPROCAL = "not reciprocal"


@dataclass(frozen=True)
class ScrewPairGeometry:
    """Pitches, common-normal length ``distance`` (signed, see module doc) and angle ``angle`` (rad)."""

    pitch_a: float
    pitch_b: float
    distance: float
    angle: float

    @property
    def virtual_coefficient(self) -> float:
        """``(h + h') cos λ − r sin λ`` for finite pitches (eq. 4); ``cos λ`` with one infinite
        pitch; ``0`` for two infinite pitches. Equals ``ζ ∘ ξ`` of the unit screws."""
        inf_a, inf_b = math.isinf(self.pitch_a), math.isinf(self.pitch_b)
        if inf_a and inf_b:
            return 0.0
        if inf_a or inf_b:
            return math.cos(self.angle)
        return (self.pitch_a + self.pitch_b) * math.cos(self.angle) - self.distance * math.sin(self.angle)


def pair_geometry(a: Screw, b: Screw) -> ScrewPairGeometry:
    """The geometry of two single screws: pitches, common normal and twist angle."""
    if a.coords.ndim != 1 or b.coords.ndim != 1:
        raise ValueError("a, b: pair_geometry takes two single screws, not batches")
    ha, hb = float(a.pitch), float(b.pitch)
    ua, ub = a.direction, b.direction
    cross = np.cross(ua, ub)
    sin = float(np.linalg.norm(cross))
    cos = float(np.dot(ua, ub))
    angle = math.atan2(sin, cos)
    if math.isinf(ha) or math.isinf(hb):
        return ScrewPairGeometry(ha, hb, math.nan, angle)
    pa, pb = a.point, b.point
    if sin <= 1e-12:
        # parallel axes: the common normal is any perpendicular; its length is the axis distance
        d = pb - pa
        distance = float(np.linalg.norm(d - np.dot(d, ua) * ua))
        return ScrewPairGeometry(ha, hb, distance, 0.0 if cos > 0 else math.pi)
    return ScrewPairGeometry(ha, hb, float(np.dot(pb - pa, cross / sin)), angle)


def geometric_reciprocity(a: Screw, b: Screw, tol: float = SCREW_RTOL) -> Reciprocity:
    """Name the condition of Table II under which ``a`` and ``b`` are reciprocal (or say they are not).

    Decided from the geometry alone (eq. 4), relative to ``|h| + |h'| + |r|`` so that it does
    not depend on the length unit.
    """
    t = check_tolerance(tol)
    g = pair_geometry(a, b)
    inf_a, inf_b = math.isinf(g.pitch_a), math.isinf(g.pitch_b)
    if inf_a and inf_b:
        return Reciprocity.BOTH_INFINITE
    if inf_a or inf_b:
        if abs(math.cos(g.angle)) > t:
            return Reciprocity.NOT_RECIPROCAL
        finite = g.pitch_b if inf_a else g.pitch_a
        other = b if inf_a else a
        zero = abs(finite) <= t * (1.0 + float(np.linalg.norm(other.point)))
        return Reciprocity.ZERO_PERPENDICULAR_INFINITE if zero else Reciprocity.FINITE_PERPENDICULAR_INFINITE
    scale = abs(g.pitch_a) + abs(g.pitch_b) + abs(g.distance)
    scale += float(np.linalg.norm(a.point) + np.linalg.norm(b.point))  # rounding of the coordinates
    # accuracy of the unit screws' coordinates, as in is_reciprocal: ROUNDING_FLOOR |a||b|
    rounding = ROUNDING_FLOOR * math.hypot(1.0, scale)
    if abs(g.virtual_coefficient) > t * scale + rounding:
        return Reciprocity.NOT_RECIPROCAL
    if abs(g.pitch_a) <= t * scale and abs(g.pitch_b) <= t * scale:
        return Reciprocity.COPLANAR_ZERO_PITCH
    return Reciprocity.PITCH_DISTANCE_ANGLE
