"""Edits of a mechanism XML text (``docs/mechanism-xml.md``): a joint's type, point, axis, pitch and
actuation; a joint added after another or removed; a leg added (a copy of another, renamed) or removed.
Each edit returns new XML text, which the page opens like a file, so the reader checks it (a bad edit is
the reader's one-line error and the mechanism on the page stays). Plain ElementTree; no browser."""

from __future__ import annotations

import copy
import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass

#: The joint types a user can pick (STORM Table II: R, P, H, C, U, S; E the planar joint).
JOINT_TYPES = ("R", "P", "H", "C", "U", "S", "E")
#: Attributes that only some types take.
_AXIS_TYPES = {"R", "P", "H", "C", "U"}


@dataclass(frozen=True)
class JointEntry:
    """One ``<joint>`` of the text: ``name``, its ``leg``, ``type``, ``point``, ``axis`` (``None`` for S and
    E), ``pitch`` and ``actuated`` (as written: "true", "false" or per-freedom flags)."""

    name: str
    leg: str
    type: str
    point: tuple[float, float, float]
    axis: tuple[float, float, float] | None
    pitch: float
    actuated: str


def _vector(text: str | None) -> tuple[float, float, float] | None:
    if text is None:
        return None
    try:
        x = [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        return None
    return (x[0], x[1], x[2]) if len(x) == 3 else None


def _parse(xml: str) -> tuple[ET.Element, dict[ET.Element, ET.Element]]:
    root = ET.fromstring(xml)
    return root, {child: parent for parent in root.iter() for child in parent}


def _leg_of(el: ET.Element, parents: dict[ET.Element, ET.Element]) -> ET.Element | None:
    p = parents.get(el)
    while p is not None and p.tag != "leg":
        p = parents.get(p)
    return p


def joints_of(xml: str) -> list[JointEntry]:
    """The joints of a mechanism XML text in document order."""
    root, parents = _parse(xml)
    out = []
    for el in root.iter("joint"):
        leg = _leg_of(el, parents)
        pitch = el.get("pitch")
        out.append(JointEntry(el.get("name", ""), "" if leg is None else leg.get("name", ""),
                              el.get("type", "R").upper(), _vector(el.get("point")) or (0.0, 0.0, 0.0),
                              _vector(el.get("axis")), float(pitch) if pitch else 0.0,
                              el.get("actuated", "false")))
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


def _perpendicular(axis: Sequence[float]) -> tuple[float, float, float]:
    """A unit vector perpendicular to ``axis``: ``e × axis`` normalized (``e``: least aligned world axis)."""
    a = [float(v) for v in axis]
    k = min(range(3), key=lambda i: abs(a[i]))
    e = [1.0 if i == k else 0.0 for i in range(3)]
    c = (e[1] * a[2] - e[2] * a[1], e[2] * a[0] - e[0] * a[2], e[0] * a[1] - e[1] * a[0])
    n = math.sqrt(sum(v * v for v in c)) or 1.0
    return (c[0] / n, c[1] / n, c[2] / n)


def edit_joint(xml: str, name: str, *, type: str, point: Sequence[float], axis: Sequence[float],
               pitch: float, actuated: bool) -> str:
    """The text with joint ``name`` given these parameters (the attributes its new type needs are added, the
    ones it does not take removed)."""
    kind = str(type).upper()
    if kind not in JOINT_TYPES:
        raise ValueError(f"joint {name!r}: type: expected one of {', '.join(JOINT_TYPES)}, got {type!r}")
    root, _ = _parse(xml)
    el = _find(root, name)
    for attr in ("axis", "axis2", "axes", "normal", "u", "pitch"):
        el.attrib.pop(attr, None)
    el.set("type", kind)
    el.set("point", " ".join(_num(v) for v in point))
    if kind in _AXIS_TYPES:
        el.set("axis", " ".join(_num(v) for v in axis))
    if kind == "H":
        el.set("pitch", _num(pitch))
    if kind == "U":
        el.set("axis2", " ".join(_num(v) for v in _perpendicular(axis)))
    if kind == "E":
        el.set("normal", " ".join(_num(v) for v in axis))
    if actuated:
        el.set("actuated", "true")
    else:
        el.attrib.pop("actuated", None)
    return _text(root)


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
