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

    @classmethod
    def _of(cls, kind: str, point: FloatArray, direction: FloatArray, pitch: float, coords: FloatArray,
            text: str) -> ScrewDescription:
        """The same as the constructor, the fields set at once (not one frozen ``__setattr__`` at a time)."""
        out = object.__new__(cls)
        out.__dict__.update(kind=kind, point=point, direction=direction, pitch=pitch, coords=coords,
                            text=text)
        return out


def _num(x: float) -> str:
    """``x`` to 4 significant digits, by way of 12: a value at a rounding boundary (0.39375, -1.0625)
    then prints the same whichever side of it the rounding of the computation put it."""
    s = f"{float(f'{x:.12g}'):.4g}"
    return "0" if s in ("-0", "0", "-0.0") else s


def _clean(v: FloatArray, scale: float = 1.0) -> FloatArray:
    out: FloatArray = np.where(np.abs(v) < PRINT_ZERO * max(scale, 1.0), 0.0, v)
    return out


def _cleaned(v: list[float], scale: float = 1.0) -> list[float]:
    """:func:`_clean` on plain floats."""
    t = PRINT_ZERO * max(scale, 1.0)
    return [0.0 if abs(x) < t else x for x in v]


def _fmt3(v: list[float]) -> str:
    return f"({_num(v[0])}, {_num(v[1])}, {_num(v[2])})"


_WORDS = {"wrench": ("force", "couple", "wrench"), "twist": ("rotation", "translation", "twist")}
_SCREW_WORDS = ("zero-pitch screw", "infinite-pitch screw", "screw")


def describe_screw(coords: FloatArray, role: str, point: FloatArray | None = None) -> ScrewDescription:
    """Describe one screw ``[s; s0]`` (``role``: "wrench", "twist" or "screw"): its kind, unit direction,
    pitch ``h = s·s0 / s·s`` and a point of its axis (default: the point nearest the origin,
    ``s × s0 / s·s``, eq. 2). On plain floats (six numbers, where a numpy call costs more than the
    arithmetic)."""
    x: list[float] = np.asarray(coords, dtype=float).reshape(6).tolist()
    sx, sy, sz, mx, my, mz = x
    ns = math.sqrt(sx * sx + sy * sy + sz * sz)
    n0 = math.sqrt(mx * mx + my * my + mz * mz)
    words = _WORDS.get(role, _SCREW_WORDS)
    if ns <= DIRECTION_TOL * max(n0, 1e-300) or ns == 0.0:
        d = _cleaned([mx / n0, my / n0, mz / n0]) if n0 > 0 else [0.0, 0.0, 0.0]
        n = max(n0, 1e-300)
        verb = "about" if role == "wrench" else "along"
        return ScrewDescription._of(
            words[1],
            np.full(3, np.nan),
            np.array(d),
            math.inf,
            np.array(_cleaned([v / n for v in x])),
            f"{words[1]} {verb} {_fmt3(d)}",
        )
    u = [sx / ns, sy / ns, sz / ns]
    h = (u[0] * mx + u[1] * my + u[2] * mz) / ns
    if point is None:
        n2 = ns * ns
        p = [(sy * mz - sz * my) / n2, (sz * mx - sx * mz) / n2, (sx * my - sy * mx) / n2]
    else:
        p = [float(v) for v in point]
    scale = 1.0 + math.sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2])
    unit = np.array(_cleaned([v / ns for v in x], scale))
    u = _cleaned(u)
    p = _cleaned(p, scale)
    where = f"through {_fmt3(p)} along {_fmt3(u)}"
    if abs(h) <= ZERO_PITCH_TOL * scale:
        if role == "wrench":
            text = f"force {where}"
        elif role == "twist":
            text = f"rotation about the axis {where}"
        else:
            text = f"zero-pitch screw on the axis {where}"
        return ScrewDescription._of(words[0], np.array(p), np.array(u), 0.0, unit, text)
    text = f"{words[2]} of pitch {_num(h)} on the axis {where}"
    return ScrewDescription._of(words[2], np.array(p), np.array(u), h, unit, text)


def _rref(rows: FloatArray, tol: float = DIRECTION_TOL) -> FloatArray:
    """Reduced row-echelon form of full-row-rank ``rows (r, 3)``, each row then scaled to unit length (in
    plain floats: a few 3-vectors, where a numpy call costs more than the arithmetic)."""
    a: list[list[float]] = np.asarray(rows, dtype=float).tolist()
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
        unit.append(_cleaned([x / n for x in row] if n > 0 else row))
    return np.array(unit, dtype=float).reshape(-1, 3)


def _orth(rows: FloatArray, tol: float = DIRECTION_TOL) -> FloatArray:
    """Orthonormal basis ``(r, 3)`` of the span of ``rows (k, 3)``."""
    if rows.shape[0] == 0:
        return np.zeros((0, 3))
    if rows.shape[0] == 1:  # one row: itself, unit (the SVD's vh[0] up to its sign), unless below tol
        x, y, z = rows[0].tolist()
        n = math.sqrt(x * x + y * y + z * z)
        return rows / n if n > tol * max(1.0, n) else np.zeros((0, 3))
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
    if rows.shape[0] == 1:  # one screw: its direction, or (s = 0) its moment's
        x = rows[0].tolist()
        ns = math.sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
        if ns > DIRECTION_TOL * max(1.0, ns):
            return np.zeros((0, 3)), rows[:, :3] / ns, rows / ns
        n0 = math.sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5])
        pure1 = rows[:, 3:] / n0 if n0 > DIRECTION_TOL * max(1.0, n0) else np.zeros((0, 3))
        return pure1, np.zeros((0, 3)), np.zeros((0, 6))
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
    ref = np.asarray(ref, float)
    if pure_a.shape[0] == 0:  # perp = I: closed forms, no least squares
        out.extend(_lines_described(ext_dirs, moments, role, ref))
        return tuple(out)
    perp = np.eye(3) - pure_a.T @ pure_a
    moments = moments @ perp
    scale = 1.0 + float(np.linalg.norm(ref)) + float(np.max(np.abs(moments), initial=0.0))
    # perp (m_j + f_j × p) = 0 for every j, least squares, minimum norm around ref
    mats = perp @ _skew3s(ext_dirs)  # (r, 3, 3)
    rhs = -(moments @ perp.T)  # (r, 3)
    p = ref + _least_squares(mats.reshape(-1, 3), (rhs - mats @ ref).reshape(-1))
    res = float(np.max(np.abs(mats @ p - rhs), initial=0.0))
    if res <= COMMON_POINT_TOL * scale:
        out.extend(describe_screw(np.concatenate([f, cross(p, f)]), role, point=p) for f in ext_dirs)
        return tuple(out)
    # each on its own: its best point p_j (the r small solves at once), the screw [f; m + couple] with it,
    # pitch and axis from its own coordinates, the point of the axis nearest ref
    pj = ref + _least_squares_each(mats, rhs - mats @ ref)
    turn = cross(pj, ext_dirs)
    m_best = turn + (moments - turn) @ perp.T
    for f, m in zip(ext_dirs.tolist(), m_best.tolist(), strict=True):
        out.append(describe_screw(np.array(f + m), role, point=_axis_point(f, m, ref)))
    return tuple(out)


def _lines_described(dirs: FloatArray, moments: FloatArray, role: str, ref: FloatArray
                     ) -> list[ScrewDescription]:
    """The screws ``[f_j; m_j]`` (unit directions ``f_j``, no pure part to reduce the moments by): through a
    common point when there is one, else each on its own axis through the point nearest ``ref``."""
    r = dirs.shape[0]
    rx, ry, rz = ref.tolist()
    big = max((abs(v) for row in moments.tolist() for v in row), default=0.0)
    scale = 1.0 + math.sqrt(rx * rx + ry * ry + rz * rz) + big
    if r == 1:  # the least-squares point of f × p = -m nearest ref: the axis point nearest ref
        f, m = dirs[0].tolist(), moments[0].tolist()
        p = _axis_point(f, m, ref)
        h = f[0] * m[0] + f[1] * m[1] + f[2] * m[2]
        res = abs(h) * max(abs(f[0]), abs(f[1]), abs(f[2]))  # the residual h f of that point
    else:
        mats = _skew3s(dirs)
        rhs = -moments
        p = ref + _least_squares(mats.reshape(-1, 3), (rhs - mats @ ref).reshape(-1))
        res = float(np.max(np.abs(mats @ p - rhs), initial=0.0))
    if res <= COMMON_POINT_TOL * scale:
        return [describe_screw(np.concatenate([f, cross(p, f)]), role, point=p) for f in dirs]
    return [describe_screw(np.array(f + m), role, point=_axis_point(f, m, ref))
            for f, m in zip(dirs.tolist(), moments.tolist(), strict=True)]


def _least_squares_each(a: FloatArray, b: FloatArray) -> FloatArray:
    """:func:`_least_squares` of each ``a[j] (3, 3)``, ``b[j] (3,)``, in one call."""
    u, sv, vh = np.linalg.svd(a)
    inv = np.divide(1.0, sv, out=np.zeros_like(sv), where=sv > DIRECTION_TOL)
    out: FloatArray = np.einsum("jki,jk->ji", vh, inv * np.einsum("jki,jk->ji", u, b))
    return out


def _axis_point(f: list[float], m: list[float], ref: FloatArray) -> FloatArray:
    """The point nearest ``ref`` of the axis of the screw ``[f; m]`` (``f`` a unit direction): the axis
    passes through ``f × (m − h f)``, ``h = f·m``."""
    fx, fy, fz = f
    h = fx * m[0] + fy * m[1] + fz * m[2]
    mx, my, mz = m[0] - h * fx, m[1] - h * fy, m[2] - h * fz
    ax, ay, az = fy * mz - fz * my, fz * mx - fx * mz, fx * my - fy * mx
    rx, ry, rz = (float(v) for v in ref)
    t = (rx - ax) * fx + (ry - ay) * fy + (rz - az) * fz
    return np.array([ax + t * fx, ay + t * fy, az + t * fz])


def _skew3s(v: FloatArray) -> FloatArray:
    """``(r, 3, 3)``: the matrices of ``x -> v_j × x`` for the rows ``v (r, 3)``."""
    out = np.zeros((v.shape[0], 3, 3))
    out[:, 0, 1], out[:, 0, 2], out[:, 1, 2] = -v[:, 2], v[:, 1], -v[:, 0]
    out[:, 1, 0], out[:, 2, 0], out[:, 2, 1] = v[:, 2], -v[:, 1], v[:, 0]
    return out


def describe_system(rows: FloatArray, role: str, ref: FloatArray) -> tuple[ScrewDescription, ...]:
    """A readable basis of ``span(rows)`` (``rows (k, 6)`` independent or not), described."""
    a = np.asarray(rows, float).reshape(-1, 6)
    if a.shape[0] == 1:  # one screw (a leg's one constraint): its direction, or its moment's, in echelon form
        pure, dirs, line = _split(a)
        if dirs.shape[0]:
            f = _rref(dirs)
            return tuple(_lines_described(f, (f @ dirs.T) @ line[:, 3:], role, np.asarray(ref, float)))
        return tuple(describe_screw(np.concatenate([np.zeros(3), e]), role) for e in _rref(pure))
    return describe_quotient(a, _NO_ROWS, role, ref)


_NO_ROWS = np.zeros((0, 6))
_NO_ROWS.setflags(write=False)
