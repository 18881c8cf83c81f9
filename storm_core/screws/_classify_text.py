"""The sentences naming classified screw systems (:mod:`storm_core.screws._classify`), in the words of
the system's role: forces and couples (wrenches), rotations and translations (twists), lines (screws)."""

from __future__ import annotations

import math

import numpy as np

from storm_core._tolerances import PRINT_ZERO
from storm_core._validate import FloatArray

#: (zero pitch one, zero pitch many, infinite pitch one, infinite pitch many, finite one, finite many).
WORDS: dict[str, tuple[str, str, str, str, str, str]] = {
    "wrench": ("force", "forces", "couple", "couples", "wrench", "wrenches"),
    "twist": ("rotation", "rotations", "translation", "translations", "twist", "twists"),
    "screw": ("line", "lines", "infinite-pitch screw", "infinite-pitch screws", "screw", "screws"),
}


def num(x: float) -> str:
    """``x`` to 4 significant digits (by way of 12, so a rounding boundary prints one way)."""
    if not math.isfinite(x):
        return "inf" if x > 0 else ("-inf" if x < 0 else "nan")
    s = f"{float(f'{x:.12g}'):.4g}"
    return "0" if s in ("-0", "0", "-0.0") else s


def vec(v: FloatArray) -> str:
    """A 3-vector as ``(x, y, z)``, entries below PRINT_ZERO of its size printed as 0."""
    a = np.asarray(v, float)
    big = max(float(np.max(np.abs(a))), 1.0)
    return "(" + ", ".join(num(0.0 if abs(x) < PRINT_ZERO * big else float(x)) for x in a) + ")"


def json_vector(v: FloatArray) -> list[float] | None:
    """A vector as a list of floats, or None when it holds NaN (no such datum) or infinity."""
    a = np.asarray(v, float)
    return [float(x) for x in a] if np.all(np.isfinite(a)) else None


def _of_pitch(h: float, w: tuple[str, ...], many: bool = True) -> str:
    """``forces`` at zero pitch, ``wrenches of pitch h`` otherwise."""
    if h == 0.0:
        return w[1] if many else w[0]
    return f"{w[5] if many else w[4]} of pitch {num(h)}"


def _principal(directions: FloatArray, pitches: FloatArray) -> str:
    pairs = zip(directions, pitches, strict=True)
    return ", ".join(f"pitch {num(float(h))} along {vec(d)}" for d, h in pairs)


def type_text(kind: str, role: str, point: FloatArray, normal: FloatArray, directions: FloatArray,
              pitches: FloatArray) -> str:
    """The sentence of a type of order 0..3 (see :data:`storm_core.screws._classify.KINDS`)."""
    w = WORDS.get(role, WORDS["screw"])
    p, n = vec(point), vec(normal)
    d0 = vec(directions[0]) if directions.shape[0] else ""
    h0 = float(pitches[0]) if pitches.size else 0.0
    pr = _principal(directions, pitches) if directions.shape[0] == pitches.size else ""
    texts = {
        "empty": lambda: f"no {w[5]} (0-system)",
        "everything": lambda: f"every {w[4]} (6-system)",
        "line": lambda: f"a {w[0]} along {d0} through {p}",
        "screw": lambda: f"a {w[4]} of pitch {num(h0)} along {d0} through {p}",
        "infinite_pitch": lambda: f"a {w[2]} along {d0}",
        "cylindroid": lambda: f"cylindroid: principal {w[5]} of {pr}, centre {p}, nodal axis {n}",
        "planar_pencil_concurrent": lambda: f"planar pencil of {_of_pitch(h0, w)} through {p} in the plane "
                                            f"normal to {n}",
        "planar_pencil_parallel": lambda: f"planar pencil of parallel {_of_pitch(h0, w)} along {d0} in the "
                                          f"plane through {p} normal to {n}",
        "coaxial_all_pitches": lambda: f"a {w[0]} along {d0} through {p} with a {w[2]} along it ({w[5]} of "
                                       "every pitch on that axis)",
        "parallel_varying_pitch": lambda: f"parallel {w[5]} along {d0} in the plane through {p} normal to "
                                          f"{n}, the pitch varying linearly across the plane",
        "planar_pencil_infinite": lambda: f"planar pencil of {w[3]}: every {w[2]} normal to {n}",
        "general_3_system": lambda: f"general 3-system: principal {w[5]} of {pr}, meeting at {p}",
        "3_system_two_equal_pitches": lambda: f"3-system with two equal principal pitches: principal {w[5]} "
                                              f"of {pr}, meeting at {p}",
        "bundle": lambda: f"bundle of {_of_pitch(h0, w)} through {p}",
        "planar_field": lambda: f"planar field of {_of_pitch(h0, w)}: every one in the plane through {p} "
                                f"normal to {n}",
        "3_system_normal_couple": lambda: f"3-system of {w[5]} in the plane through {p} normal to {n} with "
                                          f"the {w[2]} along the normal: principal {w[5]} of "
                                          f"{_principal(directions[:2], pitches[:2])}",
        "3_system_one_couple": lambda: f"3-system with a {w[2]} along {vec(directions[-1])} and directions "
                                       f"normal to {n}",
        "parallel_lines_all": lambda: f"every {_of_pitch(h0, w, many=False)} along {d0} (a plane of parallel "
                                      f"{w[1]} with a {w[2]} normal to them)",
        "parallel_plane_axial_couple": lambda: f"plane of parallel {w[1]} along {d0} through {p} normal to "
                                               f"{n} with a {w[2]} along them",
        "3_system_two_couples": lambda: f"3-system of {w[5]} along {d0} with the {w[3]} normal to {n}",
        "all_infinite_pitch": lambda: f"all {w[3]} (every infinite-pitch {w[4]})",
    }
    return texts[kind]()


def reciprocal_text(kind: str, text: str, role: str, point: FloatArray, normal: FloatArray,
                    directions: FloatArray, pitches: FloatArray) -> str:
    """The sentence of a 4- or 5-system named through its reciprocal (a 2- or 1-system of type ``kind``,
    sentence ``text`` and data ``point``, ``normal``, ``directions``, ``pitches``)."""
    w = WORDS.get(role, WORDS["screw"])
    n = 5 if kind in ("line", "screw", "infinite_pitch") else 4
    base = f"{n}-system of every {w[4]} reciprocal to the {text.removeprefix('a ')}"
    if kind == "line":
        return base + f": its {w[1]} are every line meeting that axis"
    if kind == "infinite_pitch":
        return base + f": its {w[1]} are every line normal to {vec(directions[0])}"
    if kind == "planar_pencil_infinite" and role == "twist":
        return base + f" (every translation and the rotations about axes along {vec(normal)})"
    if kind == "planar_pencil_concurrent" and float(pitches[0]) == 0.0:
        return base + f": its {w[1]} are every line through {vec(point)} and every line in that plane"
    return base
