"""Readable bases of screw systems and their descriptions in words and numbers (Figs. 4, 8, 9).

A screw system has many bases; the one shown is chosen to read like the paper's figures:

1. the *pure* part first — couples of a wrench system, translations of a twist system: the
   intersection with ``{s = 0}``, its directions in reduced row-echelon form (so world axes
   show up as world axes);
2. then one screw per remaining direction (echelon form again), with its moment reduced
   modulo the pure part, placed through a *common point* when one exists (a pencil of forces
   through a spherical joint's centre, rotations about concurrent axes), the point nearest a
   reference point (the centroid of the joint axes);
3. otherwise each screw on its own axis, nearest the reference point, with its pitch.

:func:`describe_quotient` does the same for a system ``A`` modulo a subsystem ``C ⊂ A`` (the
actuation wrenches of a leg: reciprocal to its passive joints, modulo its constraints),
taking directions orthogonal to those of ``C``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from storm_core._tolerances import COMMON_POINT_TOL, DIRECTION_TOL, PRINT_ZERO, ZERO_PITCH_TOL
from storm_core._validate import FloatArray
from storm_core.screws._convention import cross


@dataclass(frozen=True)
class ScrewDescription:
    """One basis screw: ``kind`` ("force", "couple", "wrench" for wrenches; "rotation",
    "translation", "twist" for twists; "screw" otherwise), ``point (3,)`` on its axis (NaN for
    couples and translations), unit ``direction (3,)``, ``pitch`` (0, finite or ``math.inf``),
    ``coords (6,)`` and the sentence ``text``."""

    kind: str
    point: FloatArray
    direction: FloatArray
    pitch: float
    coords: FloatArray
    text: str

    def __str__(self) -> str:
        return self.text


def _num(x: float) -> str:
    """``x`` to 4 significant digits, by way of 12: a value at a rounding boundary (0.39375, -1.0625)
    then prints the same whichever side of it the rounding of the computation put it."""
    s = f"{float(f'{x:.12g}'):.4g}"
    return "0" if s in ("-0", "0", "-0.0") else s


def _fmt(v: FloatArray) -> str:
    return "(" + ", ".join(_num(float(x)) for x in v) + ")"


def _clean(v: FloatArray, scale: float = 1.0) -> FloatArray:
    out: FloatArray = np.where(np.abs(v) < PRINT_ZERO * max(scale, 1.0), 0.0, v)
    return out


def describe_screw(coords: FloatArray, role: str, point: FloatArray | None = None) -> ScrewDescription:
    """Describe one screw ``[s; s0]`` (``role``: "wrench", "twist" or "screw").

    ``point`` is a point of the axis to report (default: the point nearest the origin, eq. 2).
    """
    c = np.asarray(coords, dtype=float)
    s, s0 = c[:3], c[3:]
    ns = math.sqrt(float(s @ s))  # as np.linalg.norm of a vector, without its overhead
    n0 = math.sqrt(float(s0 @ s0))
    words = {"wrench": ("force", "couple", "wrench"), "twist": ("rotation", "translation", "twist")}.get(
        role, ("zero-pitch screw", "infinite-pitch screw", "screw")
    )
    if ns <= DIRECTION_TOL * max(n0, 1e-300) or ns == 0.0:
        d = _clean(s0 / n0) if n0 > 0 else np.zeros(3)
        verb = "about" if role == "wrench" else "along"
        return ScrewDescription(
            words[1],
            np.full(3, np.nan),
            d,
            math.inf,
            _clean(c / max(n0, 1e-300)),
            f"{words[1]} {verb} {_fmt(d)}",
        )
    u = s / ns
    h = float(u @ s0) / ns
    p = cross(s, s0) / ns**2 if point is None else np.asarray(point, float)
    scale = 1.0 + math.sqrt(float(p @ p))
    unit = _clean(c / ns, scale)
    u = _clean(u)
    p = _clean(p, scale)
    if abs(h) <= ZERO_PITCH_TOL * scale:
        if role == "wrench":
            text = f"force through {_fmt(p)} along {_fmt(u)}"
        elif role == "twist":
            text = f"rotation about the axis through {_fmt(p)} along {_fmt(u)}"
        else:
            text = f"zero-pitch screw on the axis through {_fmt(p)} along {_fmt(u)}"
        return ScrewDescription(words[0], p, u, 0.0, unit, text)
    text = f"{words[2]} of pitch {_num(h)} on the axis through {_fmt(p)} along {_fmt(u)}"
    return ScrewDescription(words[2], p, u, h, unit, text)


def _rref(rows: FloatArray, tol: float = DIRECTION_TOL) -> FloatArray:
    """Reduced row-echelon form of full-row-rank ``rows (r, 3)``, each row then scaled to unit length (in
    plain floats: a few 3-vectors, where a numpy call costs more than the arithmetic)."""
    a = [[float(x) for x in row] for row in np.asarray(rows, dtype=float)]
    r = len(a)
    lead = 0
    for col in range(3):
        if lead >= r:
            break
        column = [abs(a[i][col]) for i in range(lead, r)]
        piv = lead + column.index(max(column))  # the first largest, as np.argmax
        if abs(a[piv][col]) <= tol:
            continue
        a[lead], a[piv] = a[piv], a[lead]
        d = a[lead][col]
        a[lead] = [x / d for x in a[lead]]
        for i in range(r):
            if i != lead:
                f = a[i][col]
                a[i] = [x - f * y for x, y in zip(a[i], a[lead], strict=True)]
        lead += 1
    unit = []
    for row in a[:lead]:
        n = math.sqrt(row[0] * row[0] + row[1] * row[1] + row[2] * row[2])
        unit.append([x / n for x in row] if n > 0 else row)
    out: FloatArray = _clean(np.array(unit, dtype=float).reshape(-1, 3))
    return out


def _orth(rows: FloatArray, tol: float = DIRECTION_TOL) -> FloatArray:
    """Orthonormal basis ``(r, 3)`` of the span of ``rows (k, 3)``."""
    if rows.shape[0] == 0:
        return np.zeros((0, 3))
    _, sv, vh = np.linalg.svd(rows, full_matrices=False)
    r = int(np.sum(sv > tol * max(1.0, float(sv[0]) if sv.size else 1.0)))
    out: FloatArray = vh[:r]
    return out


def _complement(big: FloatArray, small: FloatArray) -> FloatArray:
    """Orthonormal basis of the part of span(big) orthogonal to span(small) (both orthonormal rows)."""
    if big.shape[0] == 0:
        return np.zeros((0, 3))
    if small.shape[0] == 0:  # nothing to remove: big is such a basis already
        return big
    proj = big - (big @ small.T) @ small
    want = big.shape[0] - small.shape[0]
    if want <= 0:
        return np.zeros((0, 3))
    _, sv, vh = np.linalg.svd(proj, full_matrices=False)
    out: FloatArray = vh[:want]
    return out


def _least_squares(a: FloatArray, b: FloatArray) -> FloatArray:
    """Minimum-norm least-squares solution of ``a x = b`` for ``a`` built from unit directions and a
    projector (entries of order 1): singular values below ``DIRECTION_TOL`` count as zero, absolutely.
    (A relative cutoff would invert a matrix of rounding noise, ~1e-17 when a direction is parallel to
    the pure part, into a point 1e17 away.)"""
    u, sv, vh = np.linalg.svd(a, full_matrices=False)
    keep = sv > DIRECTION_TOL
    out: FloatArray = vh[keep].T @ ((u[:, keep].T @ b) / sv[keep])
    return out


def _split(rows: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(pure (p, 3), directions (r, 3), line_rows (r, 6))`` of a basis ``rows (k, 6)``.

    ``pure``: orthonormal directions of the screws of the span with ``s = 0``; ``directions``:
    orthonormal basis of the ``s`` parts; ``line_rows``: screws of the span whose ``s`` parts
    are those directions.
    """
    if rows.shape[0] == 0:
        return np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 6))
    s = rows[:, :3]
    u, sv, vh = np.linalg.svd(s, full_matrices=True)
    r = int(np.sum(sv > DIRECTION_TOL * max(1.0, float(sv[0]) if sv.size else 1.0)))
    line = (u[:, :r] / sv[:r]).T @ rows
    pure_rows = u[:, r:].T @ rows
    pure = _orth(pure_rows[:, 3:])
    return pure, vh[:r], line


def describe_quotient(
    a_rows: FloatArray,
    c_rows: FloatArray,
    role: str,
    ref: FloatArray,
) -> tuple[ScrewDescription, ...]:
    """Readable screws of ``span(a_rows)`` that, with ``span(c_rows)`` (a subsystem), span it.

    With ``c_rows`` empty this is a readable basis of ``span(a_rows)`` (see the module doc).
    ``ref (3,)``: the reference point (axes are placed nearest to it).
    """
    a = np.asarray(a_rows, float).reshape(-1, 6)
    c = np.asarray(c_rows, float).reshape(-1, 6)
    pure_a, dirs_a, line_a = _split(a)
    pure_c, dirs_c, _ = _split(c)
    out: list[ScrewDescription] = []
    ext_pure = _rref(_complement(pure_a, pure_c))
    for e in ext_pure:
        out.append(describe_screw(np.concatenate([np.zeros(3), e]), role))
    ext_dirs = _rref(_complement(dirs_a, dirs_c))
    if ext_dirs.shape[0] == 0:
        return tuple(out)
    # screws of span(a) with these directions, moments reduced modulo the pure part of a
    coef = ext_dirs @ dirs_a.T
    moments = coef @ line_a[:, 3:]
    perp = np.eye(3) - pure_a.T @ pure_a
    moments = moments @ perp
    ref = np.asarray(ref, float)
    scale = 1.0 + float(np.linalg.norm(ref)) + float(np.max(np.abs(moments), initial=0.0))

    def solve(idx: list[int]) -> tuple[FloatArray, float]:
        # perp (m_j + f_j × p) = 0 for j in idx, least squares, minimum norm around ref
        mats = np.concatenate([perp @ _skew3(ext_dirs[j]) for j in idx])
        rhs = -np.concatenate([perp @ moments[j] for j in idx])
        p = ref + _least_squares(mats, rhs - mats @ ref)
        res = float(np.max(np.abs(mats @ p - rhs), initial=0.0))
        return p, res

    p, res = solve(list(range(ext_dirs.shape[0])))
    if res <= COMMON_POINT_TOL * scale:
        for f in ext_dirs:
            out.append(describe_screw(np.concatenate([f, cross(p, f)]), role, point=p))
        return tuple(out)
    for j, f in enumerate(ext_dirs):
        pj, _ = solve([j])
        m = moments[j]
        # the screw [f; m + couple] with the best point: pitch and axis from its own coordinates
        resid = perp @ (m - cross(pj, f))
        m_best = cross(pj, f) + resid
        row = np.concatenate([f, m_best])
        h = float(f @ m_best)
        axis_pt = cross(f, m_best - h * f)
        # the point of the axis nearest ref
        axis_pt = axis_pt + ((ref - axis_pt) @ f) * f
        out.append(describe_screw(row, role, point=axis_pt))
    return tuple(out)


def _skew3(v: FloatArray) -> FloatArray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def describe_system(rows: FloatArray, role: str, ref: FloatArray) -> tuple[ScrewDescription, ...]:
    """A readable basis of ``span(rows)`` (``rows (k, 6)`` independent or not), described."""
    return describe_quotient(rows, np.zeros((0, 6)), role, ref)
