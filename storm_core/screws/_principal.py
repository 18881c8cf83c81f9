"""Principal screws and pitches of a screw system (STORM Sec. II-D; Hunt, *Kinematic Geometry of
Mechanisms*, ch. 12; Gibson and Hunt 1990).

Convention (eq. 1): a screw is ``[s; s0]`` with ``s0 = r × s + h s``; its pitch is
``h = (s · s0) / (s · s)`` (eq. 2). Over an n-system ``x = Bᵀλ`` (basis rows ``B (n, 6)``) the pitch is the
ratio of two quadratic forms: the reciprocal product's symmetric form ``λᵀAλ = ½ x ∘ x = s · s0``
(``A = ½ B Q Bᵀ``, ``Q = [[0, I], [I, 0]]``, eq. 3) over the direction form ``λᵀMλ = s · s``. The *principal
pitches* are its stationary values, the roots of the generalized symmetric eigenproblem ``Aλ = h Mλ``;
the eigenvectors are the *principal screws*. ``M`` is singular when the system holds infinite-pitch screws
``[0; c]`` (couples / translations): the pitch is stationary only on screws whose directions are
orthogonal to every such ``c`` (adding a couple ``c`` changes ``s · s0`` by ``s · c``), so the problem is
posed on that subsystem, modulo the couples; after choosing its directions orthonormal ``M = I`` and
the problem is an ordinary symmetric one.

Every decision (how many directions, which directions are orthogonal to the couples) is a relative
singular value compared with ``tol`` on the scale-normalized coordinates of
:mod:`storm_core.screws._rank` (centre ``c``, length ``L``): the same rule and tolerance as the order of
the system. Pitches scale with the length unit (``h = L ĥ``), points map back as ``c + L p̂``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from storm_core._tolerances import DEFAULT_RTOL
from storm_core._validate import FloatArray, as_float_array, check_screw_magnitudes, check_tolerance
from storm_core.screws._convention import cross
from storm_core.screws._rank import normalization, to_normalized, unit_rows
from storm_core.screws._system import ScrewSystem


@dataclass(frozen=True)
class Decision:
    """One relative-singular-value decision at ``tol``: ``kept`` values (``> tol``) and ``dropped``
    values (``<= tol``); ``smallest_kept`` is ``inf`` and ``largest_dropped`` ``0.0`` when empty."""

    name: str
    rank: int
    smallest_kept: float
    largest_dropped: float


def _decide(name: str, values: FloatArray, tol: float) -> Decision:
    kept = values[values > tol]
    dropped = values[values <= tol]
    return Decision(name, int(kept.size), float(kept.min()) if kept.size else math.inf,
                    float(dropped.max()) if dropped.size else 0.0)


@dataclass(frozen=True)
class NormalizedSystem:
    """An n-system in the normalized coordinates of :mod:`storm_core.screws._rank`: ``centre (3,)``,
    ``length`` ``L``, and ``rows (n, 6)`` an orthonormal basis of the system there (``x̂ = [s; (s0 −
    c × s) / L]``). Split into ``finite (d, 6)`` (directions ``directions (d, 3)`` orthonormal, moments
    reduced modulo the couples) and ``couples (k, 3)`` (orthonormal moment directions), ``n = d + k``."""

    centre: FloatArray
    length: float
    rows: FloatArray
    finite: FloatArray
    directions: FloatArray
    couples: FloatArray
    direction_decision: Decision

    def world(self, hat: FloatArray) -> FloatArray:
        """Normalized screws ``hat (m, 6)`` back in world coordinates ``[s; L m̂ + c × s]``."""
        s = hat[:, :3]
        out: FloatArray = np.concatenate([s, hat[:, 3:] * self.length + cross(self.centre[None], s)], axis=1)
        return out

    def world_point(self, p_hat: FloatArray) -> FloatArray:
        """A normalized point ``p̂`` in world coordinates ``c + L p̂``."""
        out: FloatArray = self.centre + self.length * np.asarray(p_hat, float)
        return out


def normalized_system(rows: FloatArray, order: int, tol: float) -> NormalizedSystem:
    """The system spanned by ``rows (k, 6)`` (of order ``order``, decided before at ``tol``) in normalized
    coordinates, split into its finite screws and its couples (the direction rank decided at ``tol``)."""
    centre, length = normalization(rows[None])
    c, L = centre[0], float(length[0])
    if order == 0:
        empty = np.zeros((0, 6))
        return NormalizedSystem(c, L, empty, empty, np.zeros((0, 3)), np.zeros((0, 3)),
                                Decision("directions", 0, math.inf, 0.0))
    hat = unit_rows(to_normalized(rows[None], centre, length))[0]
    _, _, vt = np.linalg.svd(hat, full_matrices=False)
    q = vt[:order]
    u, sig, vt3 = np.linalg.svd(q[:, :3], full_matrices=True)
    decision = _decide("directions", np.concatenate([sig, np.zeros(order - sig.size)])[:order], tol)
    d = decision.rank
    finite = u[:, :d].T @ q
    moments = (u[:, d:].T @ q)[:, 3:]
    couples = np.linalg.svd(moments, full_matrices=False)[2] if moments.shape[0] else np.zeros((0, 3))
    finite[:, 3:] -= (finite[:, 3:] @ couples.T) @ couples  # moments modulo the couples: canonical axes
    finite /= sig[:d, None]  # unit, orthonormal directions: the direction form M is the identity
    directions = vt3[:d]
    finite[:, :3] = directions
    return NormalizedSystem(c, L, q, finite, directions, couples, decision)


@dataclass(frozen=True)
class PrincipalScrews:
    """The principal screws of an n-system (stationary pitches of ``h = s · s0 / s · s``, see the module
    doc), in world coordinates (convention ``s0 = r × s + h s``, eq. 1).

    ``screws (m, 6)``: the principal screws, unit direction, ``pitches (m,)`` ascending; for a 2-system of
    two of them the cylindroid's, for a 3-system of three its principal screws, mutually perpendicular
    and meeting at ``centre (3,)``. ``couples (k, 3)``: unit directions spanning the system's
    infinite-pitch screws ``[0; c]``. ``centre (3,)``: the common point of the principal axes (``m ≥ 2``),
    else the point of the one principal axis nearest the system's centroid (``m = 1``), else NaN.
    ``nodal_axis (3,)``: for two principal screws, the direction of their common perpendicular through
    the centre (the cylindroid's nodal line), else NaN. ``free_directions``: the number of the system's
    directions not orthogonal to its couples (no stationary pitch along them). ``length_scale``: the
    ``L`` of the normalization; ``tol``: the tolerance of every decision.
    """

    order: int
    screws: FloatArray
    pitches: FloatArray
    couples: FloatArray
    centre: FloatArray
    nodal_axis: FloatArray
    free_directions: int
    length_scale: float
    tol: float
    decisions: tuple[Decision, ...]

    @property
    def directions(self) -> FloatArray:
        """``(m, 3)``: unit directions of the principal screws."""
        out: FloatArray = self.screws[:, :3]
        return out

    @property
    def points(self) -> FloatArray:
        """``(m, 3)``: the point of each principal axis nearest the :attr:`centre` (the centre itself
        when the axes meet there)."""
        s, s0 = self.screws[:, :3], self.screws[:, 3:]
        foot = cross(s, s0 - self.pitches[:, None] * s)  # r nearest the origin, |s| = 1
        if not np.all(np.isfinite(self.centre)):
            return foot
        out: FloatArray = foot + ((self.centre - foot) @ s.T).diagonal()[:, None] * s
        return out

    def pitch_quadric(self, pitch: float = 0.0) -> FloatArray:
        """``(4, 4)`` symmetric ``Q``: the axes of the screws of pitch ``pitch`` of a 3-system with three
        principal screws lie on the quadric ``[p; 1]ᵀ Q [p; 1] = 0`` (Hunt 12.3: in the principal frame,
        ``Σ (h_i − h) x_i² + Π (h_i − h) = 0``; a hyperboloid of one sheet when real)."""
        if self.order != 3 or self.screws.shape[0] != 3:
            raise ValueError(f"pitch_quadric: needs a 3-system with three principal screws, got an "
                             f"{self.order}-system with {self.screws.shape[0]}")
        d = self.pitches - float(pitch)
        r = self.directions  # rows: principal axes, an orthonormal frame
        local = np.diag(np.append(d, np.prod(d)))
        to_local = np.eye(4)
        to_local[:3, :3] = r
        to_local[:3, 3] = -r @ self.centre
        out: FloatArray = to_local.T @ local @ to_local
        return out


def _principal_hat(ns: NormalizedSystem, tol: float) -> tuple[FloatArray, FloatArray, Decision]:
    """Principal screws (normalized, ``(m, 6)``) and their normalized pitches ``ĥ (m,)``, ascending, of
    the finite part whose directions are orthogonal to the couples; with the decision on that part."""
    d = ns.finite.shape[0]
    if ns.couples.shape[0] and d:
        g = ns.couples @ ns.directions.T  # (k, d): cosines between couples and directions
        _, gs, gvt = np.linalg.svd(g, full_matrices=True)
        cos = np.concatenate([gs, np.zeros(max(0, min(d, g.shape[0]) - gs.size))])
        decision = _decide("couples against directions", cos, tol)
        part = gvt[decision.rank:] @ ns.finite
    else:
        decision = Decision("couples against directions", 0, math.inf, 0.0)
        part = ns.finite
    s, m = part[:, :3], part[:, 3:]
    a = 0.5 * (s @ m.T + m @ s.T)  # the pitch form; the direction form s sᵀ is the identity
    h, vec = np.linalg.eigh(a)
    screws = vec.T @ part
    return screws, h, decision


def _oriented(rows: FloatArray) -> FloatArray:
    """Each screw's sign chosen so that its direction's largest entry is positive (a screw is an axis)."""
    if rows.shape[0] == 0:
        return rows
    s = rows[:, :3]
    lead = np.abs(s).argmax(axis=1)
    sign = np.where(s[np.arange(s.shape[0]), lead] < 0.0, -1.0, 1.0)
    out: FloatArray = rows * sign[:, None]
    return out


def principal_of(ns: NormalizedSystem, order: int, tol: float) -> PrincipalScrews:
    """:class:`PrincipalScrews` of a :func:`normalized_system`."""
    hat, h_hat, decision = _principal_hat(ns, tol)
    hat = _oriented(hat)
    m = hat.shape[0]
    s, mom = hat[:, :3], hat[:, 3:]
    foot = cross(s, mom - h_hat[:, None] * s)  # points nearest the normalized origin (the centroid)
    if m >= 2:  # the principal axes meet (pairwise reciprocal and perpendicular): least-squares point
        proj = np.eye(3)[None] - s[:, :, None] * s[:, None, :]
        p_hat = np.linalg.lstsq(proj.sum(axis=0), np.einsum("kij,kj->i", proj, foot), rcond=None)[0]
        centre = ns.world_point(p_hat)
    elif m == 1:
        centre = ns.world_point(foot[0])
    else:
        centre = np.full(3, np.nan)
    nodal = cross(s[0], s[1]) if m == 2 else np.full(3, np.nan)
    if m == 2:
        nodal = _oriented(np.concatenate([nodal, np.zeros(3)])[None])[0, :3]
    world = ns.world(hat)
    world[:, 3:] = cross(centre[None], world[:, :3]) + (h_hat * ns.length)[:, None] * world[:, :3]
    couples = _oriented(np.concatenate([ns.couples, np.zeros_like(ns.couples)], axis=1))[:, :3]
    return PrincipalScrews(order, world, h_hat * ns.length, couples, centre, nodal,
                           ns.finite.shape[0] - m, ns.length, tol, (ns.direction_decision, decision))


def principal_screws(screws: object, tol: float = DEFAULT_RTOL) -> PrincipalScrews:
    """The principal screws and pitches of the system spanned by ``screws`` (a :class:`ScrewSystem`, a
    ``(k, 6)`` array or screws); its order decided as :attr:`ScrewSystem.order` at ``tol``.

    A 2-system gives its cylindroid (two principal screws, centre, nodal axis), a 3-system its three
    principal screws and centre (:meth:`PrincipalScrews.pitch_quadric`). A 4- or 5-system is given the
    principal screws of its reciprocal with the pitches negated (coaxial: Hunt 12.4, Gibson and Hunt
    1990); its ``couples`` are its own.
    """
    system = as_system(screws, tol)
    rows = check_screw_magnitudes(as_float_array(system.coords, "screws"), "screws")
    ns = normalized_system(rows, system.order, system.tol)
    if system.order < 4:
        return principal_of(ns, system.order, system.tol)
    recip = system.reciprocal()
    other = principal_of(normalized_system(recip.coords, recip.order, system.tol), recip.order, system.tol)
    screws_out = other.screws.copy()
    screws_out[:, 3:] -= 2.0 * other.pitches[:, None] * screws_out[:, :3]
    return PrincipalScrews(system.order, screws_out[::-1], -other.pitches[::-1], ns.couples.copy(),
                           other.centre, other.nodal_axis, other.free_directions, other.length_scale,
                           system.tol,
                           (ns.direction_decision, *other.decisions[1:]))


def as_system(screws: object, tol: float) -> ScrewSystem:
    """``screws`` (a :class:`ScrewSystem`, a ``(k, 6)`` array or screws) as a system at ``tol``."""
    if isinstance(screws, ScrewSystem):
        return screws if tol == screws.tol else ScrewSystem(screws.coords, screws.role, check_tolerance(tol))
    return ScrewSystem.from_screws(screws, tol=check_tolerance(tol))  # type: ignore[arg-type]
