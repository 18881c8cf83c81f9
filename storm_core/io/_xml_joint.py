"""The numbers and the ``<joint>`` elements of a mechanism XML file (``docs/mechanism-xml.md``).

Attributes are read on plain floats (``float`` of each piece of the text, once): a joint is a handful of
3-vectors, where a numpy call costs more than the arithmetic. Bad input is one ``ValueError`` line naming
the file, the line, the element and the problem (the ``where`` the caller gives).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from storm_core._validate import FloatArray, shown
from storm_core.io._reader import Label
from storm_core.mechanism._joint import FREEDOMS, KINDS, Joint, plain_joint
from storm_core.mechanism._joint_checks import FREE_LIMITS

Element = Any  # an lxml element (lxml ships no type stubs)

#: The attributes a ``<joint>`` may have.
JOINT_ATTRS = {"type", "name", "point", "axis", "axis2", "axes", "normal", "u", "pitch", "actuated",
               "limits", "inverted"}

_IDENTITY = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]


def numbers(text: str, what: str) -> list[float]:
    """The numbers of ``text`` (separated by spaces or commas)."""
    try:
        return [float(t) for t in text.replace(",", " ").split()]
    except ValueError:
        raise ValueError(f"{what}: cannot read {shown(text)} as numbers") from None


def opt_xyz(el: Element, attr: str, where: str | Label, *, unit: bool = False) -> list[float] | None:
    """An optional ``x y z`` attribute (finite; ``unit``: non-zero, an axis); ``None`` when absent."""
    text = el.get(attr)
    if text is None:
        return None
    v = numbers(text, f"{where}: {attr}")
    if len(v) != 3:
        raise ValueError(f"{where}: {attr}: expected 3 numbers 'x y z', got {shown(text)}")
    x, y, z = v
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        raise ValueError(f"{where}: {attr}: contains a non-finite number ({shown(text)})")
    if unit and math.sqrt(x * x + y * y + z * z) == 0.0:
        raise ValueError(f"{where}: {attr}: zero-length axis ({shown(text)})")
    return v


def xyz(el: Element, attr: str, where: str | Label, *, unit: bool = False) -> list[float]:
    """A required ``x y z`` attribute (see :func:`opt_xyz`)."""
    v = opt_xyz(el, attr, where, unit=unit)
    if v is None:
        raise ValueError(f"{where}: missing attribute {attr!r}")
    return v


def vector(el: Element, attr: str, where: str | Label, *, unit: bool = False) -> FloatArray:
    """:func:`xyz` as an array."""
    return np.array(xyz(el, attr, where, unit=unit))


def opt_vector(el: Element, attr: str, where: str | Label, *, unit: bool = False) -> FloatArray | None:
    """:func:`opt_xyz` as an array."""
    v = opt_xyz(el, attr, where, unit=unit)
    return None if v is None else np.array(v)


def rows_of(el: Element, attr: str, where: str | Label, cols: int,
            rows: int | None = None) -> list[list[float]] | None:
    """An optional attribute of rows of ``cols`` numbers separated by ';' (``rows`` of them if given)."""
    text = el.get(attr)
    if text is None:
        return None
    out = [numbers(p, f"{where}: {attr}") for p in text.split(";")]
    if any(len(r) != cols for r in out) or (rows is not None and len(out) != rows):
        shape = f"{rows} rows of {cols}" if rows is not None else f"rows of {cols}"
        raise ValueError(f"{where}: {attr}: expected {shape} numbers separated by ';', got {shown(text)}")
    return out


def matrix(el: Element, attr: str, where: str | Label, cols: int,
           rows: int | None = None) -> FloatArray | None:
    """:func:`rows_of` as an array."""
    out = rows_of(el, attr, where, cols, rows)
    return None if out is None else np.array(out, dtype=float)


def boolean(text: str, what: str) -> bool:
    """``true``/``1`` or ``false``/``0``."""
    t = text.strip().lower()
    if t in ("true", "1"):
        return True
    if t in ("false", "0"):
        return False
    raise ValueError(f"{what}: expected 'true' or 'false', got {shown(text)}")


def _axes(el: Element, kind: str, name: str, point: list[float], where: str | Label) -> list[list[float]]:
    """The axes of a joint of ``kind`` as written (R P H C: ``axis``; U: ``axis``, ``axis2``; S: ``axes`` or
    x, y, z; E: ``axes`` or ``normal`` and ``u``)."""
    if kind in ("R", "P", "H", "C"):
        axes = [xyz(el, "axis", where, unit=True)]
    elif kind == "U":
        axes = [xyz(el, "axis", where, unit=True), xyz(el, "axis2", where, unit=True)]
    elif kind == "S":
        m = rows_of(el, "axes", where, 3, 3)
        axes = [list(r) for r in _IDENTITY] if m is None else m
    else:  # E: axes (u; v; normal) or normal [+ u]
        m = rows_of(el, "axes", where, 3, 3)
        if m is None:
            normal = np.array(xyz(el, "normal", where, unit=True))
            u = opt_xyz(el, "u", where, unit=True)
            try:
                axes = Joint.planar(np.array(point), normal, None if u is None else np.array(u),
                                    name=name or "").axes.tolist()
            except ValueError as exc:
                raise ValueError(f"{where}: {strip_label(str(exc))}") from None
        else:
            axes = m
    for i, (x, y, z) in enumerate(axes):
        if math.sqrt(x * x + y * y + z * z) == 0.0:
            raise ValueError(f"{where}: axes: row {i + 1} is a zero-length axis")
    return axes


def parse_joint(el: Element, where: str | Label) -> Joint:
    """The joint of a ``<joint>`` element; ``where`` names it in messages (made when one is shown)."""
    unknown = sorted(set(el.keys()) - JOINT_ATTRS)
    if unknown:
        raise ValueError(f"{where}: unknown attribute {shown(unknown[0])}")
    kind = el.get("type")
    if kind is None:
        raise ValueError(f"{where}: missing attribute 'type' (one of {', '.join(KINDS)})")
    if kind not in FREEDOMS:
        raise ValueError(f"{where}: unknown joint type {shown(kind)} (expected one of {', '.join(KINDS)})")
    dof = len(FREEDOMS[kind])
    name = el.get("name", "")
    point = xyz(el, "point", where) if kind != "P" else opt_xyz(el, "point", where)
    if point is None:
        point = [0.0, 0.0, 0.0]
    axes = _axes(el, kind, name, point, where)
    pitch_text = el.get("pitch")
    if kind == "H" and pitch_text is None:
        raise ValueError(f"{where}: missing attribute 'pitch' (required for a helical joint)")
    pitch = 0.0
    if pitch_text is not None:
        p = numbers(pitch_text, f"{where}: pitch")
        if len(p) != 1:
            raise ValueError(f"{where}: pitch: expected one number, got {shown(pitch_text)}")
        pitch = p[0]
    act_text = el.get("actuated")
    actuated: tuple[bool, ...] = (False,) * dof
    if act_text is not None:
        flags = [boolean(t, f"{where}: actuated") for t in act_text.split()]
        if len(flags) == 1:
            flags = flags * dof
        if len(flags) != dof:
            raise ValueError(f"{where}: actuated: expected 1 or {dof} flags, got {len(flags)} "
                             f"({shown(act_text)})")
        actuated = tuple(flags)
    lim_rows = rows_of(el, "limits", where, 2)
    if lim_rows is None:
        lim = FREE_LIMITS[dof]
    else:
        lim = np.array(lim_rows * dof if len(lim_rows) == 1 and dof > 1 else lim_rows, dtype=float)
    inv_text = el.get("inverted")
    inverted = boolean(inv_text, f"{where}: inverted") if inv_text is not None else False
    try:
        joint = plain_joint(kind, point, axes, pitch, name, actuated, lim, inverted, file_axes=True)
        if joint is not None:  # the common case, on plain floats
            return joint
        exact = np.array(axes, dtype=float)
        joint = Joint(kind, np.array(point), exact, pitch, name, actuated, lim, inverted)
    except ValueError as exc:
        raise ValueError(f"{where}: {strip_label(str(exc))}") from None
    return _with_exact_axes(joint, exact)


def strip_label(message: str) -> str:
    """Drop the leading ``joint 'x' (R): `` of a Joint error (the location already names the joint)."""
    if message.startswith("joint"):
        head, sep, rest = message.partition("): ")
        if sep and "(" in head:
            return rest
    return message


def _with_exact_axes(joint: Joint, axes: FloatArray) -> Joint:
    """Keep the file's axes bit for bit when they are already unit (Joint re-normalizes, which can
    move the last bit of an already unit vector; the file stores the joint's own unit axes)."""
    if joint.axes.shape == axes.shape and np.array_equal(joint.axes, axes):
        return joint
    norms = np.linalg.norm(axes, axis=1)
    if np.all(np.abs(norms - 1.0) <= 4 * np.finfo(float).eps) and np.allclose(joint.axes, axes, rtol=0,
                                                                               atol=8 * np.finfo(float).eps):
        exact = np.array(axes, dtype=float)
        exact.setflags(write=False)
        object.__setattr__(joint, "axes", exact)
    return joint


__all__ = ["JOINT_ATTRS", "boolean", "matrix", "numbers", "opt_vector", "opt_xyz", "parse_joint", "rows_of",
           "strip_label", "vector", "xyz"]
