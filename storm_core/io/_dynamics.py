"""Mass properties and joint damping of an imported robot (URDF and SDF ``<inertial>``, damping).

The kinematic analysis needs none of this; the simulation does (:func:`storm_sim.build_sim`): an arm
validated with the masses and the damping of its file moves as the robot would. :func:`urdf_dynamics`
reads a URDF's ``<link><inertial>`` (``<origin xyz rpy>``, ``<mass value>``, ``<inertia ixx ixy ixz iyy
iyz izz>`` about the centre of mass, in the inertial frame) and ``<joint><dynamics damping>``, and gives
each link's :class:`LinkInertia` in world coordinates at the reference configuration (all joint values
0), merged per mechanism link when links are merged (fixed joints: masses add, inertias by the parallel
axis theorem).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from storm_core._validate import FloatArray
from storm_core.io._reader import Where, finite_number, parse_xml, read_bytes
from storm_core.io._urdf import _numbers, _origin

Element = Any


@dataclass(frozen=True)
class LinkInertia:
    """Mass ``mass`` (kg), centre of mass ``com (3,)`` and inertia tensor ``inertia (3, 3)`` about the
    centre of mass (kg m²), both in world coordinates at the reference configuration."""

    mass: float
    com: FloatArray
    inertia: FloatArray

    @classmethod
    def combine(cls, parts: list[LinkInertia]) -> LinkInertia:
        """One rigid body of ``parts``: masses add, inertias move to the common centre (parallel axes)."""
        mass = sum(p.mass for p in parts)
        if mass <= 0.0:
            return cls(0.0, np.zeros(3), np.zeros((3, 3)))
        com = sum((p.mass * p.com for p in parts), np.zeros(3)) / mass
        total = np.zeros((3, 3))
        for p in parts:
            d = p.com - com
            total += p.inertia + p.mass * (float(d @ d) * np.eye(3) - np.outer(d, d))
        return cls(float(mass), com, 0.5 * (total + total.T))


@dataclass(frozen=True)
class Dynamics:
    """What a simulation takes from the file: ``inertias`` per link name (mechanism link names once
    :meth:`per_link` has mapped them), viscous joint ``damping`` per joint name (N m s/rad, N s/m) and the
    rotor inertia ``armature`` per joint name (kg m², kg; MJCF)."""

    inertias: dict[str, LinkInertia] = field(default_factory=dict)
    damping: dict[str, float] = field(default_factory=dict)
    armature: dict[str, float] = field(default_factory=dict)

    def per_link(self, links: Mapping[str, str]) -> Dynamics:
        """The inertias merged per mechanism link, ``links`` mapping each file link to its mechanism link
        (:attr:`storm_core.ImportedModel.links`); file links off the mechanism are left out."""
        groups: dict[str, list[LinkInertia]] = {}
        for name, inertia in self.inertias.items():
            if name in links:
                groups.setdefault(links[name], []).append(inertia)
        merged = {k: LinkInertia.combine(v) for k, v in groups.items()}
        return Dynamics({k: v for k, v in merged.items() if v.mass > 0.0}, dict(self.damping),
                        dict(self.armature))


def _inertial(el: Element, at: str) -> tuple[float, FloatArray, FloatArray] | None:
    """Mass, pose (4, 4) in the link frame and inertia tensor of a link's ``<inertial>`` (or ``None``)."""
    inertial = el.find("inertial")
    if inertial is None:
        return None
    at = f"{at}: <inertial>"
    mass_el = inertial.find("mass")
    mass = 0.0 if mass_el is None else float(_numbers(mass_el, "value", 1, f"{at}: <mass>")[0])
    if mass < 0.0:
        raise ValueError(f"{at}: <mass>: value must be >= 0, got {mass:g}")
    pose = _origin(inertial, at)
    tensor = np.zeros((3, 3))
    i_el = inertial.find("inertia")
    if i_el is not None:
        iat = f"{at}: <inertia>"
        tensor = _tensor({k: float(_numbers(i_el, k, 1, iat, "0")[0]) for k in _INERTIA}, iat)
    return mass, pose, tensor


#: The six entries of an inertia tensor as URDF and SDF name them.
_INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
#: Most negative eigenvalue of an inertia tensor accepted as rounding, relative to its largest entry
#: (at least 1 kg m²).
PSD_TOL = 1e-9


def _tensor(v: Mapping[str, float], at: str) -> FloatArray:
    """The symmetric tensor of the six entries ``v``; one that is not positive semi-definite (beyond
    :data:`PSD_TOL`) is a ``ValueError`` at ``at``."""
    tensor = np.array([[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]],
                       [v["ixz"], v["iyz"], v["izz"]]])
    if float(np.linalg.eigvalsh(tensor)[0]) < -PSD_TOL * max(1.0, float(np.abs(tensor).max())):
        raise ValueError(f"{at}: the tensor is not positive semi-definite")
    out: FloatArray = tensor
    return out


def urdf_dynamics(path: str | os.PathLike[str], links: Mapping[str, str] | None = None) -> Dynamics:
    """The link inertias (world coordinates at the reference) and the joint damping of a URDF file.

    ``links``: file link -> mechanism link (:attr:`storm_core.ImportedModel.links`); when given, the
    inertias are merged per mechanism link (:meth:`Dynamics.per_link`). Links without an ``<inertial>``
    (or with mass 0) are left out; joints without ``<dynamics damping>`` too. Each link's world pose is
    the importer's (:func:`storm_core.io._urdf.urdf_graph`)."""
    from storm_core.io._urdf import urdf_graph

    data, fname = read_bytes(path, "URDF")
    root = parse_xml(data, fname)
    where = Where(fname)
    local: dict[str, tuple[float, FloatArray, FloatArray]] = {}
    damping: dict[str, float] = {}
    for el in root:
        if not isinstance(el.tag, str):
            continue
        at = where.at(el, where.number(el))
        if el.tag == "link" and el.get("name"):
            found = _inertial(el, at)
            if found is not None:
                local[str(el.get("name"))] = found
        elif el.tag == "joint" and el.get("name"):
            dyn = el.find("dynamics")
            if dyn is not None and dyn.get("damping") is not None:
                d = float(_numbers(dyn, "damping", 1, f"{at}: <dynamics>")[0])
                if d < 0.0:
                    raise ValueError(f"{at}: <dynamics>: damping must be >= 0, got {d:g}")
                damping[str(el.get("name"))] = d
    poses = {name: link.pose for name, link in urdf_graph(path, check_meshes=False).links.items()}
    inertias: dict[str, LinkInertia] = {}
    for name, (mass, frame, tensor) in local.items():
        if mass <= 0.0 or not math.isfinite(mass):
            continue
        g = poses[name] @ frame
        rot = g[:3, :3]
        inertias[name] = LinkInertia(mass, g[:3, 3].copy(), rot @ tensor @ rot.T)
    out = Dynamics(inertias, damping)
    return out.per_link(links) if links is not None else out


def _sdf_number(el: Element, tag: str, at: str, default: float) -> float:
    child = el.find(tag)
    if child is None or not (child.text or "").strip():
        return default
    return finite_number(str(child.text).strip(), f"<{tag}>", at)


def _sdf_inertia(link: Element, at: str) -> tuple[float, FloatArray, FloatArray] | None:
    """Mass, pose in the link frame and tensor of an SDF link's ``<inertial>`` (or ``None``)."""
    from storm_core.io._sdf import parse_pose

    inertial = link.find("inertial")
    if inertial is None:
        return None
    at = f"{at}: <inertial>"
    mass = _sdf_number(inertial, "mass", at, 1.0)  # SDFormat's default mass
    if mass < 0.0:
        raise ValueError(f"{at}: <mass>: must be >= 0, got {mass:g}")
    pose, rel = parse_pose(inertial.find("pose"), at)
    if rel not in (None, link.get("name")):
        raise ValueError(f"{at}: <pose relative_to={rel!r}>: only the link's own frame is supported")
    i_el = inertial.find("inertia")
    tensor = np.diag([1.0, 1.0, 1.0])  # SDFormat's defaults: ixx = iyy = izz = 1, products 0
    if i_el is not None:
        iat = f"{at}: <inertia>"
        tensor = _tensor({k: _sdf_number(i_el, k, iat, 1.0 if k in ("ixx", "iyy", "izz") else 0.0)
                          for k in _INERTIA}, iat)
    return mass, pose, tensor


def sdf_dynamics(path: str | os.PathLike[str], links: Mapping[str, str] | None = None, *,
                 model: str | None = None) -> Dynamics:
    """:func:`urdf_dynamics` for an SDF file: each link's ``<inertial>`` (``<pose>`` in the link frame,
    ``<mass>``, ``<inertia><ixx>…``; SDFormat's defaults where absent) placed by the link's world pose
    (:func:`storm_core.io._sdf.sdf_graph`), and each joint's ``<axis><dynamics><damping>``; ``model``: the
    model of a file with several (default: the one that holds every link of ``links``)."""
    from storm_core.io._sdf import sdf_graph

    data, fname = read_bytes(path, "SDF")
    root = parse_xml(data, fname)
    where = Where(fname)
    models = list(root.findall("model")) + [m for w in root.findall("world") for m in w.findall("model")]
    if model is None and len(models) > 1 and links:
        # the model whose links the mechanism was built from
        model = next((str(m.get("name")) for m in models
                      if set(links) <= {str(ln.get("name")) for ln in m.findall("link")}), None)
    graph = sdf_graph(path, model=model, check_meshes=False)
    m_el = next((m for m in models if model is None or m.get("name") == model), None)
    inertias: dict[str, LinkInertia] = {}
    damping: dict[str, float] = {}
    for el in m_el if m_el is not None else ():
        if not isinstance(el.tag, str) or el.tag not in ("link", "joint") or not el.get("name"):
            continue
        name = str(el.get("name"))
        at = where.at(el, where.number(el))
        if el.tag == "link":
            found = _sdf_inertia(el, at)
            if found is not None and found[0] > 0.0 and name in graph.links:
                mass, frame, tensor = found
                g = graph.links[name].pose @ frame
                rot = g[:3, :3]
                inertias[name] = LinkInertia(mass, g[:3, 3].copy(), rot @ tensor @ rot.T)
            continue
        dyn = el.find("axis/dynamics")
        if dyn is not None and dyn.find("damping") is not None:
            d = _sdf_number(dyn, "damping", f"{at}: <axis><dynamics>", 0.0)
            if d < 0.0:
                raise ValueError(f"{at}: <axis><dynamics><damping>: must be >= 0, got {d:g}")
            damping[name] = d
    out = Dynamics(inertias, damping)
    return out.per_link(links) if links is not None else out


__all__ = ["Dynamics", "LinkInertia", "sdf_dynamics", "urdf_dynamics"]
