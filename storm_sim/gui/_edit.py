"""Edits of a mechanism XML text (``docs/mechanism-xml.md``): a joint's type, point, every direction its
type carries (:data:`AXIS_LABELS`), pitch and actuation; a joint added after another or removed; a leg
added (a copy of another, renamed) or removed. A joint's parameters are checked before the edit (a
``ValueError`` naming the joint and the problem); each edit returns new XML text, which the page opens like
a file, so the reader checks it too (a bad edit is a one-line error and the mechanism on the page stays).
Plain ElementTree; no browser."""

from __future__ import annotations

import copy
import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass

#: The joint types a user can pick (STORM Table II: R, P, H, C, U, S; E the planar joint).
JOINT_TYPES = ("R", "P", "H", "C", "U", "S", "E")
#: The directions each type carries, as the editor shows them (storm_core.Joint's constructors): the first
#: is the type's main axis (R, P, H, C: its axis; U, S: the first turn; E: the normal, its turn axis); E's
#: second in-plane direction is ``v = normal × u``.
AXIS_LABELS: dict[str, tuple[str, ...]] = {
    "R": ("axis",), "P": ("axis",), "H": ("axis",), "C": ("axis",),
    "U": ("axis 1", "axis 2"), "S": ("axis 1", "axis 2", "axis 3"), "E": ("normal", "in-plane u"),
}

Vector = tuple[float, float, float]


@dataclass(frozen=True)
class JointEntry:
    """One ``<joint>`` of the text: ``name``, its ``leg``, ``type``, ``point``, ``axes`` (one per label of
    :data:`AXIS_LABELS` for the type), ``pitch`` and ``actuated`` (as written: "true", "false" or
    per-freedom flags)."""

    name: str
    leg: str
    type: str
    point: Vector
    axes: tuple[Vector, ...]
    pitch: float
    actuated: str

    @property
    def axis(self) -> Vector:
        """The type's main axis (the first of :attr:`axes`)."""
        return self.axes[0]


def _vector(text: str | None) -> Vector | None:
    if text is None:
        return None
    try:
        x = [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        return None
    return (x[0], x[1], x[2]) if len(x) == 3 else None


def _rows_of(text: str | None) -> list[Vector] | None:
    """The rows of a ``"a b c; d e f; ..."`` attribute (``None`` if absent or not rows of three)."""
    if text is None:
        return None
    rows = [_vector(part) for part in text.split(";")]
    return [r for r in rows if r is not None] if all(r is not None for r in rows) else None


def _parse(xml: str) -> tuple[ET.Element, dict[ET.Element, ET.Element]]:
    root = ET.fromstring(xml)
    return root, {child: parent for parent in root.iter() for child in parent}


def _leg_of(el: ET.Element, parents: dict[ET.Element, ET.Element]) -> ET.Element | None:
    p = parents.get(el)
    while p is not None and p.tag != "leg":
        p = parents.get(p)
    return p


def _axes_of(el: ET.Element, kind: str) -> tuple[Vector, ...]:
    """The editor's axes of a ``<joint>`` (the attributes docs/mechanism-xml.md gives each type)."""
    axis = _vector(el.get("axis"))
    rows = _rows_of(el.get("axes"))
    if kind == "S":
        return tuple(rows) if rows and len(rows) == 3 else ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    if kind == "E":
        if rows and len(rows) == 3:  # u; v; normal
            return (rows[2], rows[0])
        normal = _vector(el.get("normal")) or (0.0, 0.0, 1.0)
        return (normal, _vector(el.get("u")) or _perpendicular(normal))
    first = axis or (0.0, 0.0, 1.0)
    if kind == "U":
        return (first, _vector(el.get("axis2")) or _perpendicular(first))
    return (first,)


def joints_of(xml: str) -> list[JointEntry]:
    """The joints of a mechanism XML text in document order."""
    root, parents = _parse(xml)
    out = []
    for el in root.iter("joint"):
        leg = _leg_of(el, parents)
        pitch = el.get("pitch")
        kind = el.get("type", "R").upper()
        out.append(JointEntry(el.get("name", ""), "" if leg is None else leg.get("name", ""), kind,
                              _vector(el.get("point")) or (0.0, 0.0, 0.0),
                              _axes_of(el, kind if kind in AXIS_LABELS else "R"),
                              float(pitch) if pitch else 0.0, el.get("actuated", "false")))
    return out


def _find(root: ET.Element, name: str) -> ET.Element:
    for el in root.iter("joint"):
        if el.get("name") == name:
            return el
    raise ValueError(f"joint: no joint named {name!r}")


def _text(root: ET.Element) -> str:
    return ET.tostring(root, encoding="unicode")


def _num(x: float) -> str:
    return repr(float(x))


def _vec(v: Sequence[float]) -> str:
    return " ".join(_num(x) for x in v)


def _unit(v: Sequence[float]) -> Vector | None:
    n = math.sqrt(sum(float(x) * float(x) for x in v))
    return (float(v[0]) / n, float(v[1]) / n, float(v[2]) / n) if n > 0.0 and math.isfinite(n) else None


def _cross(a: Sequence[float], b: Sequence[float]) -> Vector:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _perpendicular(axis: Sequence[float]) -> Vector:
    """A unit vector perpendicular to ``axis``: ``e × axis`` normalized (``e``: least aligned world axis)."""
    a = [float(v) for v in axis]
    k = min(range(3), key=lambda i: abs(a[i]))
    return _unit(_cross([1.0 if i == k else 0.0 for i in range(3)], a)) or (1.0, 0.0, 0.0)


def retyped_axes(axes: Sequence[Sequence[float]], kind: str) -> tuple[Vector, ...]:
    """The editor's axes for a joint switched to type ``kind``, keeping the user's: the main axis stays the
    main axis, a further axis the user had stays (E's ``u`` with its normal part removed), and a missing one
    is proposed: a second perpendicular to the first, a third ``axis 1 × axis 2`` (an orthonormal frame
    when the first two are perpendicular)."""
    if kind not in AXIS_LABELS:
        raise ValueError(f"type: expected one of {', '.join(JOINT_TYPES)}, got {kind!r}")
    rows: list[Vector] = [(float(a[0]), float(a[1]), float(a[2])) for a in axes][:len(AXIS_LABELS[kind])]
    first = _unit(rows[0]) if rows else None
    if not rows:
        rows.append((0.0, 0.0, 1.0))
    while len(rows) < len(AXIS_LABELS[kind]):
        if first is None:
            rows.append(_perpendicular(rows[-1]))
        elif len(rows) == 1:
            rows.append(_perpendicular(first))
        else:
            rows.append(_unit(_cross(first, rows[1])) or _perpendicular(first))
    if kind == "E" and first is not None:
        u = rows[1]
        d = sum(x * n for x, n in zip(u, first, strict=True))
        rows[1] = _unit([x - d * n for x, n in zip(u, first, strict=True)]) or _perpendicular(first)
    return tuple(rows)


def checked_joint(name: str, kind: str, point: Sequence[float], axes: Sequence[Sequence[float]],
                  pitch: float) -> None:
    """A ``ValueError`` naming joint ``name`` and the problem when these parameters make no joint of type
    ``kind``: a missing, non-finite or zero direction (named by its editor label), a U's parallel axes,
    an S's three axes in one plane, an E's ``u`` along its normal (storm_core.Joint's own checks)."""
    from storm_core import Joint

    where = f"joint {name!r} ({kind})"
    labels = AXIS_LABELS[kind]
    if len(axes) < len(labels):
        raise ValueError(f"{where}: needs {len(labels)} direction(s) ({', '.join(labels)}), got {len(axes)}")
    for label, a in zip(labels, axes, strict=False):
        if len(a) != 3 or not all(math.isfinite(float(x)) for x in a):
            raise ValueError(f"{where}: {label}: expected three finite numbers, got {list(a)}")
        if _unit(a) is None:
            raise ValueError(f"{where}: {label}: a zero vector (a direction needs a length)")
    if not all(math.isfinite(float(x)) for x in point):
        raise ValueError(f"{where}: point: expected three finite numbers, got {list(point)}")
    rows = [list(map(float, a)) for a in axes[:len(labels)]]
    if kind == "S":
        Joint.spherical(point, rows, name=name)
    elif kind == "E":
        Joint.planar(point, rows[0], rows[1], name=name)
    else:
        Joint.from_spec(kind, point=point, axis=rows[0], axis2=rows[1] if kind == "U" else None,
                        pitch=float(pitch), name=name)


def edit_joint(xml: str, name: str, *, type: str, point: Sequence[float], axes: Sequence[Sequence[float]],
               pitch: float, actuated: bool) -> str:
    """The text with joint ``name`` given these parameters: ``axes`` as :data:`AXIS_LABELS` gives them for
    the type (checked by :func:`checked_joint`; a ``ValueError`` naming the joint and the problem, the
    text unchanged); the attributes the new type needs are written, the ones it does not take removed."""
    kind = str(type).upper()
    if kind not in JOINT_TYPES:
        raise ValueError(f"joint {name!r}: type: expected one of {', '.join(JOINT_TYPES)}, got {type!r}")
    root, _ = _parse(xml)
    el = _find(root, name)
    checked_joint(name, kind, point, axes, pitch)
    old_dof = _DOF.get(el.get("type", "R").upper(), 1)
    for attr in ("axis", "axis2", "axes", "normal", "u", "pitch"):
        el.attrib.pop(attr, None)
    limits = el.get("limits")
    if old_dof != _DOF[kind] and limits is not None and len(limits.split(";")) > 1:
        el.attrib.pop("limits", None)  # one row per freedom of the old type: not the new one's
    el.set("type", kind)
    el.set("point", _vec(point))
    if kind == "S":
        el.set("axes", "; ".join(_vec(a) for a in axes[:3]))
    elif kind == "E":
        el.set("normal", _vec(axes[0]))
        el.set("u", _vec(axes[1]))
    else:
        el.set("axis", _vec(axes[0]))
    if kind == "U":
        el.set("axis2", _vec(axes[1]))
    if kind == "H":
        el.set("pitch", _num(pitch))
    if actuated:
        el.set("actuated", "true")
    else:
        el.attrib.pop("actuated", None)
    return _text(root)


#: Freedoms per type (an edit drops per-freedom limits written for another count).
_DOF = {"R": 1, "P": 1, "H": 1, "C": 2, "U": 2, "S": 3, "E": 3}


def _unique(root: ET.Element, base: str, tag: str) -> str:
    """A name for a new ``tag`` element: ``base`` with its trailing number (or 1) counted up until free."""
    taken = {el.get("name") for el in root.iter(tag)}
    m = re.fullmatch(r"(.*?)(\d*)", base)
    stem, number = (m.group(1), m.group(2)) if m else (base, "")
    k = int(number) + 1 if number else 2
    while f"{stem}{k}" in taken:
        k += 1
    return f"{stem}{k}"


def add_joint(xml: str, after: str) -> str:
    """The text with a copy of joint ``after`` (renamed, not actuated) right after it."""
    root, parents = _parse(xml)
    el = _find(root, after)
    parent = parents[el]
    new = copy.deepcopy(el)
    new.set("name", _unique(root, after, "joint"))
    new.attrib.pop("actuated", None)
    parent.insert(list(parent).index(el) + 1, new)
    return _text(root)


def remove_joint(xml: str, name: str) -> str:
    """The text without joint ``name``."""
    root, parents = _parse(xml)
    el = _find(root, name)
    parents[el].remove(el)
    return _text(root)


def add_leg(xml: str, like: str) -> str:
    """The text with a copy of the leg holding joint ``like`` after it, the leg and its joints renamed."""
    root, parents = _parse(xml)
    leg = _leg_of(_find(root, like), parents)
    if leg is None:
        raise ValueError(f"joint {like!r}: not in a leg")
    new = copy.deepcopy(leg)
    old_name = leg.get("name", "leg")
    name = _unique(root, old_name, "leg")
    new.set("name", name)
    for j in new.iter("joint"):
        n = j.get("name", "")
        j.set("name", name + n[len(old_name):] if n.startswith(old_name) else f"{name}.{n}")
    parent = parents[leg]
    parent.insert(list(parent).index(leg) + 1, new)
    return _text(root)


def remove_leg(xml: str, holding: str) -> str:
    """The text without the leg holding joint ``holding``."""
    root, parents = _parse(xml)
    leg = _leg_of(_find(root, holding), parents)
    if leg is None:
        raise ValueError(f"joint {holding!r}: not in a leg")
    parents[leg].remove(leg)
    return _text(root)
