"""Writing the mechanism XML format, version 1 (read by :mod:`storm_core.io._xml`; see
``docs/mechanism-xml.md``). Floats are written with ``repr`` (shortest string that reads back to the same
double), so ``load(save(m))`` reproduces every array bit for bit."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from storm_core._validate import FloatArray
from storm_core.io._visuals import LinkVisuals
from storm_core.mechanism._joint import Joint
from storm_core.mechanism._mechanism import Mechanism

#: The format version this module writes.
FORMAT_VERSION = "1"

PathLike = str | os.PathLike[str]


# ---- writing ------------------------------------------------------------------------------

def _num(x: float) -> str:
    """A float as the shortest string that reads back to the same double (``repr``)."""
    return repr(float(x))


def _vec(v: FloatArray) -> str:
    return " ".join(_num(x) for x in np.asarray(v, dtype=float).reshape(-1))


def _rows(a: FloatArray) -> str:
    return "; ".join(_vec(r) for r in np.asarray(a, dtype=float))


def _joint_attributes(j: Joint) -> dict[str, str]:
    attrs = {"type": j.kind, "name": j.name, "point": _vec(j.point)}
    if j.kind in ("R", "P", "H", "C"):
        attrs["axis"] = _vec(j.axes[0])
    elif j.kind == "U":
        attrs["axis"] = _vec(j.axes[0])
        attrs["axis2"] = _vec(j.axes[1])
    else:  # S, E
        attrs["axes"] = _rows(j.axes)
    if j.kind == "H":
        attrs["pitch"] = _num(j.pitch)
    if any(j.actuated):
        flags = " ".join("true" if a else "false" for a in j.actuated)
        attrs["actuated"] = "true" if all(j.actuated) else flags
    if not (np.all(j.limits[:, 0] == -np.inf) and np.all(j.limits[:, 1] == np.inf)):
        attrs["limits"] = _rows(j.limits)
    if j.inverted:
        attrs["inverted"] = "true"
    return attrs


def _escape(text: str) -> str:
    return (text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
            .replace('"', "&quot;").replace("\n", "&#10;").replace("\r", "&#13;").replace("\t", "&#9;"))


def _tag(name: str, attrs: Mapping[str, str], close: bool = True) -> str:
    body = "".join(f' {k}="{_escape(v)}"' for k, v in attrs.items())
    return f"<{name}{body}{'/' if close else ''}>"


def mechanism_to_xml(mechanism: Mechanism, *, description: str = "", source: str = "",
                     visuals: LinkVisuals | None = None) -> str:
    """The mechanism as a version-1 XML document (a string; floats by ``repr``, exact round trip).

    ``description`` and ``source`` are stored as documentation elements; ``visuals`` (meshes per
    link, e.g. from :func:`load_urdf`) as ``<visual>`` elements. Neither changes the mechanism.
    """
    if not isinstance(mechanism, Mechanism):
        raise ValueError(f"mechanism: expected a Mechanism, got {type(mechanism).__name__}")
    out = ['<?xml version="1.0" encoding="utf-8"?>']
    root: dict[str, str] = {"version": FORMAT_VERSION, "name": mechanism.name, "topology": mechanism.topology}
    if mechanism.loop_size:
        root["loop_size"] = str(mechanism.loop_size)
    if mechanism.precision:
        root["precision"] = _num(mechanism.precision)
    out.append(_tag("mechanism", root, close=False))
    if description:
        out.append(f"  <description>{_escape(description)}</description>")
    if source:
        out.append(f"  <source>{_escape(source)}</source>")
    for leg in mechanism.legs:
        out.append("  " + _tag("leg", {"name": leg.name}, close=False))
        for e in leg.elements:
            if isinstance(e, Joint):
                out.append("    " + _tag("joint", _joint_attributes(e)))
            else:
                out.append("    " + _tag("subloop", {"name": e.name}, close=False))
                for br in e.branches:
                    out.append("      <branch>")
                    out.extend("        " + _tag("joint", _joint_attributes(j)) for j in br)
                    out.append("      </branch>")
                out.append("    </subloop>")
        out.append("  </leg>")
    if mechanism.carried:
        out.append("  <carried>")
        out.extend("    " + _tag("joint", _joint_attributes(j)) for j in mechanism.carried)
        out.append("  </carried>")
    for c in mechanism.cables:
        attrs = {"name": c.name, "link": str(c.link), "anchor": _vec(c.anchor),
                 "attachment": _vec(c.attachment)}
        if c.anchor_link:
            attrs["anchor_link"] = str(c.anchor_link)
        out.append("  " + _tag("cable", attrs))
    if mechanism.joint_order:
        out.append("  <joint_order>")
        out.extend("    " + _tag("item", {"joint": n}) for n in mechanism.joint_order)
        out.append("  </joint_order>")
    for cp in mechanism.couplings:
        out.append("  " + _tag("coupling", {"name": cp.name, "value": _num(cp.value)}, close=False))
        out.extend("    " + _tag("term", {"coordinate": n, "coefficient": _num(v)}) for n, v in cp.terms)
        out.append("  </coupling>")
    if visuals is not None:
        for link, items in visuals.items():
            for vis in items:
                attrs = {"link": link, "mesh": vis.mesh, "scale": _vec(vis.scale),
                         "pose": _rows(vis.pose[:3])}
                if vis.source_link:
                    attrs["source_link"] = vis.source_link
                out.append("  " + _tag("visual", attrs))
    out.append("</mechanism>")
    return "\n".join(out) + "\n"


def save_mechanism(mechanism: Mechanism, path: PathLike, *, description: str = "", source: str = "",
                   visuals: LinkVisuals | None = None) -> Path:
    """Write :func:`mechanism_to_xml` to ``path`` (UTF-8; parent folders must exist); returns the path."""
    text = mechanism_to_xml(mechanism, description=description, source=source, visuals=visuals)
    p = Path(path)
    p.write_text(text, encoding="utf-8")
    return p


__all__ = ["FORMAT_VERSION", "mechanism_to_xml", "save_mechanism"]
