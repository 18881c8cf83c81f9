"""Hypothesis strategies shared by the storm_core tests (imported as ``strategies``, see ``conftest.py``).

Screws are built here from their geometry with eq. 1 of the STORM paper written out by hand,
``[u; p × u + h u]`` (``[0; u]`` for infinite pitch), and rigid motions with the displacement rule
``s' = R s, s0' = R s0 + t × R s`` written out by hand, so that the tests never check storm_core
against itself.

Screw systems come with their order known *by construction*:

* ``generic`` systems: n random screws (zero, finite and infinite pitch, random axes), kept only
  when they are clearly independent (smallest singular value of the unit rows > 1e-2 of the largest,
  decided in the canonical frame where every number is O(1));
* ``structured`` systems from the screw-system catalogue of Hunt (Kinematic Geometry of Mechanisms,
  ch. 12) and STORM Table III: planar and spatial pencils and bundles of lines, planar fields,
  parallel lines, couples, cylindric and Schoenflies systems, the six edges of a tetrahedron, ...,
  each with the order the literature gives it and with extra *members* (other screws of the same
  system, e.g. another line through the bundle's centre, the couple normal to a planar field).

Every system is then scaled to a length unit between 1e-3 and 1e3 m, moved by a random rigid motion
(up to 1e3 length units from the origin), given random amplitudes, padded with dependent rows
(repeats, scaled copies, linear combinations, members, zero rows) and shuffled. None of this changes
the subspace, so the order stays the one of the construction.

``exact=True`` draws systems whose coordinates are small integers times powers of two (signed
permutation rotations, pitches in {0, 1/2, 1, inf}), so that the floats are exact rationals.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt
import sympy
from hypothesis import assume
from hypothesis import strategies as st

Array = npt.NDArray[np.float64]

X, Y, Z = np.eye(3)
ORIGIN = np.zeros(3)


# ---- screws by hand (eq. 1) -------------------------------------------------------------------------
def line(point: npt.ArrayLike, direction: npt.ArrayLike, pitch: float = 0.0) -> Array:
    """``[u; p × u + h u]`` with ``u`` as given (eq. 1); ``[0; u]`` when ``pitch`` is infinite."""
    u = np.asarray(direction, dtype=float)
    p = np.asarray(point, dtype=float)
    if math.isinf(pitch):
        return np.concatenate([np.zeros(3), u])
    return np.concatenate([u, np.cross(p, u) + pitch * u])


def couple(direction: npt.ArrayLike) -> Array:
    """The infinite-pitch screw ``[0; u]``."""
    return np.concatenate([np.zeros(3), np.asarray(direction, dtype=float)])


def move(rows: Array, rotation: Array, translation: Array) -> Array:
    """Rigid displacement of Plücker rows ``(..., 6)``: ``s' = R s``, ``s0' = R s0 + t × (R s)``."""
    s = rows[..., :3] @ rotation.T
    s0 = rows[..., 3:] @ rotation.T
    return np.concatenate([s, s0 + np.cross(translation, s)], axis=-1)


def scale_moments(rows: Array, factor: float) -> Array:
    """Change of length unit: the moment parts are lengths, the direction parts are not."""
    out = np.array(rows, dtype=float)
    out[..., 3:] *= factor
    return out


def rodrigues(axis: Array, angle: float) -> Array:
    """Rotation by ``angle`` about the unit ``axis`` (Rodrigues' formula)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


# ---- elementary strategies --------------------------------------------------------------------------
def reals(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def directions(draw: st.DrawFn) -> Array:
    """Unit vectors: uniform on the sphere, or a (signed) coordinate axis."""
    if draw(st.booleans()):
        axis = draw(st.sampled_from(list(np.eye(3))))
        return np.asarray(axis * draw(st.sampled_from([1.0, -1.0])))
    zc = draw(reals(-1.0, 1.0))
    phi = draw(reals(0.0, 2.0 * math.pi))
    rho = math.sqrt(max(0.0, 1.0 - zc * zc))
    return np.array([rho * math.cos(phi), rho * math.sin(phi), zc])


def points(bound: float = 1.0) -> st.SearchStrategy[Array]:
    return st.tuples(*[reals(-bound, bound)] * 3).map(lambda t: np.array(t))


def pitches() -> st.SearchStrategy[float]:
    """Zero, infinite or finite pitch (in the unit of the canonical frame)."""
    return st.one_of(st.just(0.0), st.just(math.inf), reals(-1.5, 1.5))


@st.composite
def rotations(draw: st.DrawFn) -> Array:
    return rodrigues(draw(directions()), draw(reals(-math.pi, math.pi)))


def length_scales() -> st.SearchStrategy[float]:
    """Length units from 1 mm to 1 km."""
    return reals(-3.0, 3.0).map(lambda e: 10.0**e)


@st.composite
def rigid_motions(draw: st.DrawFn, size: float = 1.0) -> tuple[Array, Array]:
    """``(R, t)`` with ``|t|`` up to ``1000 size`` (far from the origin), or zero."""
    rot = draw(rotations())
    if draw(st.booleans()):
        return rot, np.zeros(3)
    dist = size * 10.0 ** draw(reals(-1.0, 3.0))
    return rot, dist * draw(directions())


@st.composite
def unit_screws(draw: st.DrawFn, bound: float = 1.0) -> tuple[Array, Array, float]:
    """``(point, unit direction, pitch)`` of a random screw."""
    return draw(points(bound)), draw(directions()), draw(pitches())


# ---- screw systems with a known order ---------------------------------------------------------------
@dataclass(frozen=True)
class SystemCase:
    """Rows ``(k, 6)`` spanning a system of known ``order`` (see the module doc)."""

    rows: Array = field(repr=False)
    order: int
    name: str
    scale: float

    def __repr__(self) -> str:
        body = np.array2string(self.rows, precision=17, separator=", ", max_line_width=200)
        head = f"SystemCase(name={self.name!r}, order={self.order}, scale={self.scale!r},"
        return f"{head}\n rows=np.array({body}))"

    def _repr_pretty_(self, printer: Any, cycle: bool) -> None:
        """Hypothesis prints falsifying examples with this: all 17 digits, ready to paste."""
        printer.text(repr(self))


Entry = tuple[int, list[Array], list[Array]]


def catalogue(a: float, b: float, c: float, h: float) -> dict[str, Entry]:
    """Named systems in a canonical frame: ``(order, generators, extra members)``.

    ``a, b, c`` are non-zero lengths and ``h`` a non-zero pitch. Orders after Hunt, Kinematic
    Geometry of Mechanisms, ch. 12, and STORM Table III; the members are other screws of the same
    system (derived in the comments).
    """
    o = ORIGIN
    return {
        # 1-systems: one line, one screw of pitch h, one couple.
        "line": (1, [line(o, Z)], [line(o, -2 * Z)]),
        "helical": (1, [line(o, Z, h)], []),
        "couple": (1, [couple(Z)], []),
        # 2-systems. Planar pencil: lines through O in the plane z = 0 (x, y and any mix).
        "planar pencil": (2, [line(o, X), line(o, Y)], [line(o, X + Y)]),
        # Planar parallel pencil: lines along z in the plane y = 0; [z; (a x) × z] = [z; -a y] so the
        # couple along y (normal to the plane of the lines) is in the system.
        "planar parallel pencil": (2, [line(o, Z), line(a * X, Z)], [couple(Y), line(b * X, Z)]),
        # Cylindric pair: the line z and the couple along it; every coaxial screw [z; h z] is a member.
        "cylindric": (2, [line(o, Z), couple(Z)], [line(o, Z, h)]),
        "couple pencil": (2, [couple(X), couple(Y)], [couple(X - Y)]),
        # Two skew lines (a generic 2-system of lines).
        "skew lines": (2, [line(o, X), line(a * Z, Y)], []),
        # 3-systems. Bundle: all lines through O (spatial concurrent pencil, Table III).
        "bundle": (3, [line(o, X), line(o, Y), line(o, Z)], [line(o, X + Y + Z), line(o, X - Z)]),
        # Planar field: all lines in z = 0; [x; (a y) × x] = [x; -a z] makes the couple along z a member.
        "planar field": (
            3,
            [line(o, X), line(o, Y), line(a * Y, X)],
            [couple(Z), line(a * X + b * Y, X + Y)],
        ),
        # Parallel lines along z anywhere: [z; p × z] spans [z; 0] and the couples along x and y.
        "parallel lines": (
            3,
            [line(o, Z), line(a * X, Z), line(b * Y, Z)],
            [couple(X), couple(Y), line(a * X + b * Y + c * Z, Z)],
        ),
        "three couples": (3, [couple(X), couple(Y), couple(Z)], [couple(X + Y - Z)]),
        # Screws of one pitch h through O: [u; h u] is linear in u.
        "pitch-h bundle": (3, [line(o, X, h), line(o, Y, h), line(o, Z, h)], [line(o, X + Y, h)]),
        # Planar motion (Fig. 9b twists): lines along z and the couples in the plane.
        "planar motion": (3, [line(o, Z), couple(X), couple(Y)], [line(a * X + b * Y, Z)]),
        # 4-systems. Schoenflies (3T1R): three couples and a line along z; every line along z is a member.
        "schoenflies": (
            4,
            [couple(X), couple(Y), couple(Z), line(o, Z)],
            [line(a * X + b * Y, Z), line(o, Z, h)],
        ),
        # Bundle plus the couple along x; the screw [x; h x] is a member.
        "bundle + couple": (4, [line(o, X), line(o, Y), line(o, Z), couple(X)], [line(o, X, h)]),
        # Wrenches of the planar 2R chain of Fig. 9a (joints along z at O and a x): force along x,
        # forces along z anywhere, couples along x and y.
        "2R wrenches": (
            4,
            [line(o, X), line(o, Z), couple(X), couple(Y)],
            [line(a * X + b * Z, Z), line(c * X, X + Z), line(a * X + b * Y, Z)],
        ),
        # 5-systems.
        "bundle + 2 couples": (5, [line(o, X), line(o, Y), line(o, Z), couple(X), couple(Y)], []),
        # Three couples and two lines: every line whose direction lies in the xz plane is a member.
        "3 couples + 2 lines": (
            5,
            [couple(X), couple(Y), couple(Z), line(o, Z), line(o, X)],
            [line(a * X + b * Y + c * Z, X + Z)],
        ),
        # 6-systems. The six edges of a tetrahedron are independent (Hunt, ch. 12).
        "tetrahedron edges": (
            6,
            [
                line(o, a * X),
                line(o, b * Y),
                line(o, c * Z),
                line(a * X, b * Y - a * X),
                line(b * Y, c * Z - b * Y),
                line(c * Z, a * X - c * Z),
            ],
            [],
        ),
        "bundle + 3 couples": (6, [line(o, X), line(o, Y), line(o, Z), couple(X), couple(Y), couple(Z)], []),
    }


CATALOGUE_NAMES: tuple[str, ...] = tuple(catalogue(1.0, 1.0, 1.0, 1.0))


def _well_conditioned(rows: Array, rank: int, ratio: float) -> bool:
    """Whether the unit rows have ``rank`` singular values above ``ratio`` times the largest."""
    if rank == 0:
        return True
    unit = rows / np.linalg.norm(rows, axis=1, keepdims=True)
    sv = np.linalg.svd(unit, compute_uv=False)
    return bool(sv[rank - 1] > ratio * sv[0])


@st.composite
def _generic_rows(draw: st.DrawFn, n: int) -> Array:
    rows = [line(*draw(unit_screws())) for _ in range(n)]
    arr = np.array(rows).reshape(n, 6)
    assume(_well_conditioned(arr, n, 1e-2))
    return arr


def _signed_lengths(exact: bool) -> st.SearchStrategy[float]:
    if exact:
        return st.sampled_from([1.0, 2.0, 3.0, -1.0, -2.0, 0.5])
    return st.tuples(reals(0.5, 2.0), st.sampled_from([1.0, -1.0])).map(lambda t: t[0] * t[1])


@st.composite
def _extras(
    draw: st.DrawFn, gens: list[Array], members: list[Array], exact: bool, zero_rows: bool
) -> list[Array]:
    """Dependent rows: repeats, scaled copies, linear combinations, members, zero rows."""
    kinds = ["repeat", "scaled", "combination"]
    kinds += (["member"] if members else []) + (["zero"] if zero_rows else [])
    out: list[Array] = []
    if not gens:
        return [np.zeros(6)] * draw(st.integers(0, 2)) if zero_rows else []
    # Coefficients are 0 or of order one: a coefficient of 1e-12 would make a screw *near* another
    # system, which is the subject of the near-singular tests, not of these.
    coeff = (
        st.sampled_from([-2.0, -1.0, 0.0, 1.0, 2.0, 0.5])
        if exact
        else st.one_of(st.just(0.0), _signed_lengths(False).map(lambda v: v / 2.0))
    )
    for _ in range(draw(st.integers(0, 3))):
        kind = draw(st.sampled_from(kinds))
        if kind == "repeat":
            out.append(draw(st.sampled_from(gens)).copy())
        elif kind == "scaled":
            out.append(draw(st.sampled_from(gens)) * draw(_signed_lengths(exact)))
        elif kind == "combination":
            cs = np.array([draw(coeff) for _ in gens])
            assume(np.max(np.abs(cs)) > 0.0)
            out.append(cs @ np.array(gens))
        elif kind == "member":
            out.append(draw(st.sampled_from(members)).copy())
        else:
            out.append(np.zeros(6))
    return out


@st.composite
def _signed_permutation(draw: st.DrawFn) -> Array:
    perm = draw(st.permutations([0, 1, 2]))
    signs = np.array([draw(st.sampled_from([1.0, -1.0])) for _ in range(3)])
    rot = np.eye(3)[list(perm)] * signs[:, None]
    if np.linalg.det(rot) < 0:
        rot[2] *= -1.0
    return rot


@st.composite
def systems(
    draw: st.DrawFn,
    orders: tuple[int, ...] = (0, 1, 2, 3, 4, 5, 6),
    structured: bool | None = None,
    zero_rows: bool = True,
    move_far: bool = True,
) -> SystemCase:
    """A system of known order (see the module doc), in a random frame and length unit.

    ``structured``: True for catalogue systems only, False for generic ones only, None for both.
    """
    order = draw(st.sampled_from(orders))
    names = [n for n, (o, _, _) in catalogue(1, 1, 1, 1).items() if o == order]
    use_catalogue = structured if structured is not None else draw(st.booleans())
    if order == 0:
        use_catalogue = False
    if use_catalogue and names:
        name = draw(st.sampled_from(names))
        a, b, c = (draw(_signed_lengths(False)) for _ in range(3))
        h = draw(_signed_lengths(False)) * draw(st.sampled_from([0.25, 1.0]))
        _, gens, members = catalogue(a, b, c, h)[name]
    else:
        name = f"generic {order}-system"
        gens = list(draw(_generic_rows(order)))
        members = []
    rows = np.array(gens + draw(_extras(gens, members, False, zero_rows))).reshape(-1, 6)
    scale = draw(length_scales())
    rows = scale_moments(rows, scale)
    rot, t = draw(rigid_motions(size=scale)) if move_far else (draw(rotations()), np.zeros(3))
    rows = move(rows, rot, t)
    amps = np.array([draw(reals(-1.0, 1.0)) for _ in range(rows.shape[0])])
    signs = np.array([draw(st.sampled_from([1.0, -1.0])) for _ in range(rows.shape[0])])
    rows = rows * (signs * 10.0**amps)[:, None]
    perm = draw(st.permutations(list(range(rows.shape[0]))))
    return SystemCase(rows[list(perm)].reshape(-1, 6), order, name, scale)


@st.composite
def exact_systems(draw: st.DrawFn, orders: tuple[int, ...] = (0, 1, 2, 3, 4, 5, 6)) -> SystemCase:
    """Systems with exactly representable coordinates (integers times powers of two).

    Catalogue systems with integer parameters, or generic integer screws (integer points and
    directions, pitch in {0, 1/2, 1, inf}) whose order is the exact rank (sympy) and which are
    clearly independent numerically (so that the float order is not in doubt).
    """
    order = draw(st.sampled_from(orders))
    names = [n for n, (o, _, _) in catalogue(1, 1, 1, 1).items() if o == order]
    if names and draw(st.booleans()):
        name = draw(st.sampled_from(names))
        a, b, c = (draw(_signed_lengths(True)) for _ in range(3))
        h = draw(st.sampled_from([0.5, 1.0]))
        _, gens, members = catalogue(a, b, c, h)[name]
    else:
        name = f"integer {order}-system"
        ints = st.integers(-2, 2)
        gens = []
        for _ in range(order):
            d = np.array([draw(st.integers(-1, 1)) for _ in range(3)], dtype=float)
            assume(np.any(d != 0))
            p = np.array([draw(ints) for _ in range(3)], dtype=float)
            gens.append(line(p, d, draw(st.sampled_from([0.0, 0.5, 1.0, math.inf]))))
        members = []
        if gens:
            mat = sympy.Matrix([[sympy.Rational(float(x)) for x in g] for g in gens])
            assume(mat.rank() == order)
            assume(_well_conditioned(np.array(gens), order, 1e-3))
    rows = np.array(gens + draw(_extras(gens, members, True, True))).reshape(-1, 6)
    scale = 2.0 ** draw(st.integers(-4, 4))
    rows = scale_moments(rows, scale)
    t = np.array([draw(st.integers(-3, 3)) for _ in range(3)], dtype=float) * scale * 2.0 ** draw(
        st.integers(0, 3)
    )
    rows = move(rows, draw(_signed_permutation()), t)
    amps = np.array([draw(st.sampled_from([1.0, -1.0, 2.0, -0.5, 3.0])) for _ in range(rows.shape[0])])
    rows = rows * amps[:, None]
    perm = draw(st.permutations(list(range(rows.shape[0]))))
    return SystemCase(rows[list(perm)].reshape(-1, 6), order, name, scale)
