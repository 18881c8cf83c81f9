"""The checks of a :class:`~storm_core.mechanism._joint.Joint`'s fields, each done once, when it is made.

A joint is a handful of 3-vectors: the common case (a finite array or sequence of three numbers) is checked
on plain floats, where a numpy call costs more than the arithmetic; anything else takes the general path
(:func:`~storm_core._validate.as_float_array`), which names the problem. The arrays returned are read-only
(a joint is a frozen value) and the default limits are one shared read-only array per number of freedoms.
"""

from __future__ import annotations

import math

import numpy as np

from storm_core._validate import (
    MAX_COORDINATE,
    FloatArray,
    as_float_array,
    check_coordinates,
    check_pitch,
    unit_vector,
)

#: Joint kinds and their elementary freedoms, in order.
FREEDOMS: dict[str, tuple[str, ...]] = {
    "R": ("R",),
    "P": ("P",),
    "H": ("H",),
    "C": ("R", "P"),
    "U": ("R", "R"),
    "S": ("R", "R", "R"),
    "E": ("P", "P", "R"),
}
KINDS: tuple[str, ...] = tuple(FREEDOMS)
N_AXES = {"R": 1, "P": 1, "H": 1, "C": 1, "U": 2, "S": 3, "E": 3}

#: Two axes count as parallel when the sine of their angle is below this.
PARALLEL_SINE = 1e-9


def read_only(arr: FloatArray) -> FloatArray:
    arr.setflags(write=False)
    return arr


#: The limits of a joint given none: ``(-inf, inf)`` per freedom (shared, read-only).
FREE_LIMITS: dict[int, FloatArray] = {
    dof: read_only(np.tile([-np.inf, np.inf], (dof, 1))) for dof in (1, 2, 3)
}


def label(name: str, kind: str) -> str:
    """``"joint 'name' (kind)"``, for messages."""
    return f"joint {name!r} ({kind})" if name else f"joint ({kind})"


def floats3(value: object) -> list[float] | None:
    """The three entries of a finite 3-vector (a float array of shape (3,), or a list/tuple of three
    numbers) as floats; ``None`` for anything else (the general path then checks it and says why)."""
    if isinstance(value, np.ndarray):
        if value.shape != (3,) or value.dtype.kind not in "fiu":
            return None
        a, b, c = value.tolist()
    elif isinstance(value, (list, tuple)) and len(value) == 3:
        a, b, c = value
        if type(a) not in (float, int) or type(b) not in (float, int) or type(c) not in (float, int):
            return None
    else:
        return None
    x, y, z = float(a), float(b), float(c)
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        return None
    return [x, y, z]


def checked_point(value: object, name: str, kind: str) -> FloatArray:
    """A joint's point: a finite 3-vector within ``±MAX_COORDINATE`` (a read-only copy)."""
    xs = floats3(value)
    if xs is not None and max(abs(xs[0]), abs(xs[1]), abs(xs[2])) <= MAX_COORDINATE:
        return read_only(np.array(xs))
    try:
        point = check_coordinates(as_float_array(value, "point", last_dim=3), "point")
    except ValueError as exc:
        raise ValueError(f"{label(name, kind)}: {exc}") from None
    if point.shape != (3,):
        raise ValueError(f"{label(name, kind)}: point: expected a 3-vector, got shape {point.shape}")
    return read_only(np.array(point))


def unit_axis(value: object, what: str, where: str) -> FloatArray:
    """``value`` (a nonzero finite 3-vector) divided by its length; ``where``: the joint, for messages."""
    try:
        arr = as_float_array(value, what, last_dim=3)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None
    if arr.shape != (3,):
        raise ValueError(f"{where}: {what}: expected a 3-vector, got shape {arr.shape}")
    out, n = unit_vector(arr)
    if n == 0.0:
        raise ValueError(f"{where}: {what}: zero-length direction")
    return out


def _unit_rows(raw: FloatArray, name: str, kind: str) -> FloatArray:
    """Each row of ``raw (k, 3)`` divided by its length, on plain floats (``x / sqrt(x·x)``, the roundings
    of ``row / np.linalg.norm(row)``); rows outside the range of safe squares, or not finite, take
    :func:`~storm_core._validate.unit_vector` and its checks."""
    out = []
    for i, (x, y, z) in enumerate(raw.tolist()):
        big = max(abs(x), abs(y), abs(z))
        if not (math.isfinite(x + y + z) and 1e-150 < big < 1e150):
            return np.stack([unit_axis(a, f"axes[{i}]", label(name, kind)) for i, a in enumerate(raw)])
        n = math.sqrt(x * x + y * y + z * z)
        out.append([x / n, y / n, z / n])
    return np.array(out)


def checked_axes(value: object, name: str, kind: str) -> FloatArray:
    """A joint's unit axes ``(k, 3)`` (read-only), with the checks of its kind: U's two axes not parallel,
    S's three independent, E's rows orthonormal."""
    raw = np.asarray(value, dtype=float) if not isinstance(value, np.ndarray) else value
    raw = np.atleast_2d(raw)
    if raw.shape != (N_AXES[kind], 3):
        raise ValueError(f"{label(name, kind)}: axes: expected shape ({N_AXES[kind]}, 3), got {raw.shape}")
    axes = _unit_rows(raw, name, kind)
    if kind in ("U", "S", "E"):
        a = axes.tolist()
        check_axes_of_kind(a, name, kind)
    return read_only(axes)


def check_axes_of_kind(a: list[list[float]], name: str, kind: str) -> None:
    (x0, y0, z0), (x1, y1, z1) = a[0], a[1]
    cx, cy, cz = y0 * z1 - z0 * y1, z0 * x1 - x0 * z1, x0 * y1 - y0 * x1  # axis1 × axis2
    if kind == "U" and math.sqrt(cx * cx + cy * cy + cz * cz) < PARALLEL_SINE:
        raise ValueError(
            f"{label(name, kind)}: axis1 and axis2 are parallel (a universal joint needs two distinct axes)"
        )
    if kind == "S" and abs(cx * a[2][0] + cy * a[2][1] + cz * a[2][2]) < PARALLEL_SINE:  # the determinant
        raise ValueError(f"{label(name, kind)}: the three axes of a spherical joint are not independent")
    if kind == "E":
        for i in range(3):
            for j in range(3):
                g = a[i][0] * a[j][0] + a[i][1] * a[j][1] + a[i][2] * a[j][2]
                # as np.allclose(axes @ axes.T, np.eye(3), atol=1e-9): |g - I| <= atol + rtol |I|
                if not abs(g - (i == j)) <= 1e-9 + 1e-5 * (i == j):
                    raise ValueError(
                        f"{label(name, kind)}: axes of a planar joint must be orthonormal rows u, v, normal"
                    )


def checked_pitch(value: float, name: str, kind: str) -> float:
    """A joint's pitch: finite and within ``±MAX_COORDINATE`` for H, zero for every other kind."""
    if type(value) is float or type(value) is int:  # the common case: no message made
        h = float(value)
        if (h == 0.0 and kind != "H") or (kind == "H" and abs(h) <= MAX_COORDINATE):
            return h
    where = label(name, kind)
    pitch = check_pitch(value, f"{where}: pitch")
    if kind == "H" and not math.isfinite(pitch):
        raise ValueError(f"{where}: pitch: a helical joint needs a finite pitch (use a prismatic joint)")
    if abs(pitch) > MAX_COORDINATE:
        raise ValueError(f"{where}: pitch: {pitch:.3g} is outside the meaningful range "
                         f"|h| <= {MAX_COORDINATE:.0e} (model length units per radian)")
    if kind != "H" and pitch != 0.0:
        raise ValueError(f"{where}: pitch: only a helical joint has a pitch")
    return pitch


def checked_limits(value: object, dof: int, name: str, kind: str) -> FloatArray:
    """A joint's limits ``(dof, 2)`` (read-only): (lower, upper) per freedom, lower <= upper, no NaN; none
    given (an empty array): the shared ``(-inf, inf)`` rows."""
    if value is FREE_LIMITS.get(dof):
        return FREE_LIMITS[dof]
    lim = np.asarray(value, dtype=float)
    if lim.size == 0:
        return FREE_LIMITS[dof]
    if lim.shape != (dof, 2):
        raise ValueError(f"{label(name, kind)}: limits: expected shape ({dof}, 2), got {lim.shape}")
    rows = lim.tolist()
    if any(math.isnan(lo) or math.isnan(hi) or lo > hi for lo, hi in rows):
        raise ValueError(
            f"{label(name, kind)}: limits: each range must be (lower, upper) with lower <= upper"
        )
    return read_only(np.array(lim))
