"""SDF import (STORM Sec. II: "Simulation Description Format (SDF) ... file formats to the toolbox").

Reads one ``<model>`` (of ``<sdf>`` or of ``<sdf><world>``) with lxml: links, joints, frames and
their ``<pose relative_to="...">`` chain (SDFormat 1.7 rules: a link's pose defaults to the model
frame, a joint's to its child link, a ``<frame>``'s to the frame it is attached to; ``__model__``
and ``world`` name the model and world frames; the legacy ``frame`` attribute is read as
``relative_to``). Every pose is resolved to the world at the reference configuration.

Joint types: revolute and continuous -> R, prismatic -> P, ball -> S (about the world axes),
universal -> U (``<axis>``, ``<axis2>``), fixed merges two links; others are rejected. An
``<axis><mimic joint="k">`` (SDFormat 1.11) couples the joint to joint ``k`` (a
:class:`~storm_core.Coupling`). An
``<axis><xyz>`` is in the joint frame (or ``expressed_in`` a named frame; in the model frame for
``<use_parent_model_frame>`` or SDF < 1.5). ``<axis><limit><lower>/<upper>`` give the range
(|value| >= 1e16 means none).

The base: the pseudo-link ``world`` when a joint has ``world`` as its parent, else the one link
that is no joint's child. SDF may contain closed loops: joints are taken in document order,
sweeping outwards from the base; a joint whose child is already reached closes a loop
(a loop closure, see :mod:`storm_core.io._linkgraph`). Extension elements in the namespace
``urn:storm-sim:1`` inside ``<model>``: ``<storm:platform link="..."/>``,
``<storm:actuated joint="..."/>``. Mesh visuals (``<visual><geometry><mesh><uri>``, ``<scale>``)
become :class:`~storm_core.io.Visual` items.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from storm_core._validate import FloatArray
from storm_core.io._linkgraph import (
    GraphJoint,
    GraphLink,
    ImportedModel,
    LinkGraph,
    build_mechanism,
    pose_matrix,
    rpy_matrix,
)
from storm_core.io._reader import STORM_NS, Where, parse_xml, read_bytes, shown, tag_name
from storm_core.io._visuals import MeshSearch, Visual, mesh_scale, mesh_visual
from storm_core.mechanism._parts import Coupling
from storm_core.screws._rank import written_precision

Element = Any

#: SDF joint types and the storm_core joint letters they become ("fixed" merges links).
SDF_TYPES: dict[str, str] = {"revolute": "R", "continuous": "R", "prismatic": "P", "ball": "S",
                             "universal": "U", "fixed": "fixed"}
#: Limits at or beyond this magnitude mean "no limit" (SDF's default is ±1e16).
NO_LIMIT = 1e16


def _quat_matrix(q: FloatArray) -> FloatArray:
    x, y, z, w = q / np.linalg.norm(q)
    out: FloatArray = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])
    return out


def parse_pose(el: Element | None, at: str) -> tuple[FloatArray, str | None]:
    """``(4x4 pose, relative_to)`` of a ``<pose>`` element (identity and ``None`` when absent)."""
    if el is None:
        return np.eye(4), None
    text = (el.text or "").strip()
    rel = el.get("relative_to", el.get("frame"))
    rel = rel or None
    try:
        v = np.array([float(t) for t in text.split()], dtype=float) if text else np.zeros(6)
    except ValueError:
        raise ValueError(f"{at}: <pose>: cannot read {shown(text)} as numbers") from None
    fmt = el.get("rotation_format", "euler_rpy")
    if fmt == "quat_xyzw":
        if v.shape != (7,) or not np.all(np.isfinite(v)) or float(np.linalg.norm(v[3:])) == 0.0:
            raise ValueError(f"{at}: <pose>: expected 'x y z qx qy qz qw' (a non-zero quaternion), "
                             f"got {shown(text)}")
        return pose_matrix(v[:3], _quat_matrix(v[3:])), rel
    if fmt != "euler_rpy":
        raise ValueError(f"{at}: <pose>: unknown rotation_format {fmt!r} (expected euler_rpy or quat_xyzw)")
    if v.shape != (6,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{at}: <pose>: expected 6 numbers 'x y z roll pitch yaw', got {shown(text)}")
    ang = v[3:]
    if el.get("degrees", "false").strip().lower() in ("true", "1"):
        ang = np.radians(ang)
    return pose_matrix(v[:3], rpy_matrix(ang)), rel


def _text(el: Element, tag: str, at: str) -> str:
    child = el.find(tag)
    if child is None or not (child.text or "").strip():
        raise ValueError(f"{at}: missing <{tag}>")
    return str(child.text).strip()


def _vec3(el: Element, at: str, what: str) -> FloatArray:
    text = (el.text or "").strip()
    try:
        v = np.array([float(t) for t in text.split()], dtype=float)
    except ValueError:
        raise ValueError(f"{at}: {what}: cannot read {shown(text)} as numbers") from None
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{at}: {what}: expected 3 finite numbers, got {shown(text)}")
    return v


def _version(text: str | None) -> tuple[int, int]:
    try:
        major, minor = (text or "1.7").split(".")[:2]
        return int(major), int(minor)
    except ValueError:
        return (1, 7)


class _Frames:
    """World poses of the model's named frames by their ``relative_to`` chains."""

    def __init__(self, model_pose: FloatArray, where: str) -> None:
        self.model_pose = model_pose
        self.where = where
        self.local: dict[str, tuple[FloatArray, str, str]] = {}  # name -> (pose, relative_to, at)
        self.done: dict[str, FloatArray] = {"__model__": model_pose, "world": np.eye(4)}

    def add(self, name: str, pose: FloatArray, rel: str, at: str) -> None:
        if name in self.local or name in ("__model__", "world"):
            raise ValueError(f"{at}: the frame name {name!r} is used twice")
        self.local[name] = (pose, rel, at)

    def world(self, name: str, at: str, stack: tuple[str, ...] = ()) -> FloatArray:
        if name in self.done:
            return self.done[name]
        if name not in self.local:
            raise ValueError(f"{at}: relative_to names {name!r}, which is not a link, joint or frame of "
                             "the model")
        if name in stack:
            raise ValueError(f"{self.local[name][2]}: the poses form a cycle ({' -> '.join((*stack, name))})")
        pose, rel, here = self.local[name]
        out = self.world(rel, here, (*stack, name)) @ pose
        self.done[name] = out
        return out


def _choose_model(root: Element, where: Where, fname: str, model: str | None) -> Element:
    """The ``<model>`` element (of ``<sdf>`` or ``<sdf><world>``) named ``model``, or the only one."""
    if root.tag != "sdf":
        raise ValueError(f"{where.at(root)}: the root element must be <sdf>, got <{tag_name(root.tag)}>")
    models = list(root.findall("model")) + [m for w in root.findall("world") for m in w.findall("model")]
    if not models:
        raise ValueError(f"{where.at(root)}: no <model> (in <sdf> or <sdf><world>)")
    names = ", ".join(repr(m.get("name")) for m in models)
    if model is None:
        if len(models) > 1:
            raise ValueError(f"{fname}: {len(models)} models ({names}); pass model= to choose one")
        return models[0]
    chosen = [m for m in models if m.get("name") == model]
    if not chosen:
        raise ValueError(f"{fname}: no model named {model!r} (models: {names})")
    return chosen[0]


@dataclass
class _Model:
    """The elements of one ``<model>``: links (element, location), joints, the declared platform and the
    actuated joints; their poses go into ``frames``."""

    frames: _Frames
    links: dict[str, tuple[Element, str]] = field(default_factory=dict)
    joints: list[tuple[Element, str]] = field(default_factory=list)
    platform: tuple[str, str] | None = None
    actuated: dict[str, str] = field(default_factory=dict)

    def add(self, el: Element, at: str) -> None:
        tag = el.tag
        if tag in ("link", "joint", "frame"):
            name = el.get("name")
            if not name:
                raise ValueError(f"{at}: missing attribute 'name'")
            pose, rel = parse_pose(el.find("pose"), at)
            if tag == "link":
                if name in self.links:
                    raise ValueError(f"{at}: link name {name!r} is used twice")
                self.links[name] = (el, at)
                self.frames.add(name, pose, rel or "__model__", at)
            elif tag == "frame":
                self.frames.add(name, pose, rel or el.get("attached_to") or "__model__", at)
            else:
                self.joints.append((el, at))
        elif tag == f"{{{STORM_NS}}}platform":
            if self.platform is not None:
                raise ValueError(f"{at}: a second <storm:platform> (declare one platform link)")
            if not el.get("link"):
                raise ValueError(f"{at}: missing attribute 'link'")
            self.platform = (str(el.get("link")), at)
        elif tag == f"{{{STORM_NS}}}actuated":
            if not el.get("joint"):
                raise ValueError(f"{at}: missing attribute 'joint'")
            self.actuated[str(el.get("joint"))] = at
        else:
            raise ValueError(f"{at}: unknown storm extension element (expected <storm:platform> or "
                             "<storm:actuated>)")


def _read_model(m_el: Element, where: Where, frames: _Frames, m_at: str) -> _Model:
    found = _Model(frames)
    for el in m_el:
        if not isinstance(el.tag, str):
            continue
        tag = el.tag
        if tag not in ("link", "joint", "frame") and not tag.startswith(f"{{{STORM_NS}}}"):
            if tag in ("model", "include"):
                n = where.number(el)
                raise ValueError(f"{where.at(el, n)}: nested models and <include> are not supported")
            continue
        found.add(el, where.at(el, where.number(el)))
    if not found.links:
        raise ValueError(f"{m_at}: the model has no <link>")
    return found


_Info = tuple[Element, str, str, str, str, str]  # el, at, name, kind, parent, child


def _joint_info(found: _Model) -> list[_Info]:
    """Each joint's names, type and ends (checked); its frame defaults to the child link."""
    info: list[_Info] = []
    for el, at in found.joints:
        name = str(el.get("name"))
        jtype = el.get("type")
        if jtype is None:
            raise ValueError(f"{at}: missing attribute 'type'")
        if jtype not in SDF_TYPES:
            raise ValueError(f"{at}: unknown joint type {jtype!r} (supported: {', '.join(SDF_TYPES)})")
        parent, child = _text(el, "parent", at), _text(el, "child", at)
        for end, what in ((parent, "parent"), (child, "child")):
            if end != "world" and end not in found.links:
                raise ValueError(f"{at}: <{what}> names link {end!r}, which is not defined")
        if child == "world":
            raise ValueError(f"{at}: <child> cannot be 'world'")
        pose, rel = parse_pose(el.find("pose"), at)
        found.frames.add(name, pose, rel or child, at)
        info.append((el, at, name, SDF_TYPES[jtype], parent, child))
    for j_name, at in found.actuated.items():
        if j_name not in {i[2] for i in info}:
            raise ValueError(f"{at}: names joint {j_name!r}, which is not defined")
    return info


def _sweep(info: list[_Info], links: dict[str, tuple[Element, str]], m_at: str) -> tuple[str, list[int],
                                                                                         list[int]]:
    """The base, the tree joints (document order, sweeping outwards from the base) and the loop closures
    (joints whose child is already reached)."""
    if any(i[4] == "world" for i in info):
        base = "world"
    else:
        children = {i[5] for i in info}
        roots = [n for n in links if n not in children]
        if len(roots) != 1:
            listed = ", ".join(repr(r) for r in roots) if roots else "none"
            raise ValueError(f"{m_at}: cannot tell the base: links that are no joint's child: {listed} "
                             "(connect the base to 'world' with a fixed joint)")
        base = roots[0]
    reached = {base}
    tree_idx: list[int] = []
    changed = True
    while changed:
        changed = False
        for k, (_, _, _, _, parent, child) in enumerate(info):
            if k not in tree_idx and parent in reached and child not in reached:
                tree_idx.append(k)
                reached.add(child)
                changed = True
    unreached = [n for n in links if n not in reached]
    if unreached:
        n0 = unreached[0]
        raise ValueError(f"{links[n0][1]}: link {n0!r} is not connected to the base {base!r} by joints "
                         "from parent to child")
    return base, tree_idx, [k for k in range(len(info)) if k not in tree_idx]


class _Joints:
    """The joints of a model in world coordinates (axes by the SDFormat version's rules, limits)."""

    def __init__(self, frames: _Frames, model_pose: FloatArray, version: tuple[int, int],
                 actuated: dict[str, str]) -> None:
        self.frames, self.model_rot, self.legacy_axes = frames, model_pose[:3, :3], version < (1, 5)
        self.actuated = actuated

    def axis(self, el: Element, tag: str, at: str, jframe: FloatArray) -> FloatArray:
        ax = el.find(tag)
        if ax is None or ax.find("xyz") is None:
            raise ValueError(f"{at}: missing <{tag}><xyz>")
        xyz_el = ax.find("xyz")
        v = _vec3(xyz_el, at, f"<{tag}><xyz>")
        if float(np.linalg.norm(v)) == 0.0:
            raise ValueError(f"{at}: <{tag}><xyz>: zero-length axis ({(xyz_el.text or '').strip()!r})")
        upm = ax.find("use_parent_model_frame")
        in_model = self.legacy_axes or (upm is not None and (upm.text or "").strip().lower() in ("true", "1"))
        expressed = xyz_el.get("expressed_in")
        if expressed:
            rot = self.frames.world(expressed, at)[:3, :3]
        elif in_model:
            rot = self.model_rot
        else:
            rot = jframe[:3, :3]
        out: FloatArray = rot @ v
        return out

    @staticmethod
    def limits(el: Element, kind: str, at: str) -> list[tuple[float, float]] | None:
        if kind not in ("R", "P") or el.get("type") == "continuous":
            return None
        lim = el.find("axis/limit")
        if lim is None:
            return None
        bounds = []
        for tag, default in (("lower", -math.inf), ("upper", math.inf)):
            t = lim.find(tag)
            if t is None or not (t.text or "").strip():
                bounds.append(default)
                continue
            try:
                x = float(str(t.text).strip())
            except ValueError:
                raise ValueError(f"{at}: <limit><{tag}>: cannot read {t.text!r} as a number") from None
            bounds.append(default if abs(x) >= NO_LIMIT else x)
        if bounds[0] > bounds[1]:
            raise ValueError(f"{at}: <limit>: lower {bounds[0]} > upper {bounds[1]}")
        return [(bounds[0], bounds[1])]

    def joint(self, info: _Info) -> GraphJoint:
        el, at, name, kind, parent, child = info
        jframe = self.frames.world(name, at)
        if kind == "fixed":
            axes = np.eye(3)[:1]
        elif kind == "S":
            axes = np.eye(3)
        else:
            rows = [self.axis(el, "axis", at, jframe)]
            if kind == "U":
                rows.append(self.axis(el, "axis2", at, jframe))
            axes = np.array(rows)
        return GraphJoint(name, kind, parent, child, jframe[:3, 3].copy(), axes, at,
                          limits=self.limits(el, kind, at), actuated=name in self.actuated)


def _link_visuals(el: Element, at: str, name: str, frames: _Frames, search: MeshSearch, check: bool,
                  require: bool) -> list[Visual]:
    """The mesh visuals of a ``<link>``, placed in the world."""
    lpose = frames.world(name, at)
    visuals: list[Visual] = []
    for v_i, vis in enumerate(el.findall("visual")):
        mesh = vis.find("geometry/mesh")
        if mesh is None:
            continue
        vat = f"{at}: <visual> #{v_i + 1}" + (f" {vis.get('name')!r}" if vis.get("name") else "")
        uri = _text(mesh, "uri", vat)
        scale_el = mesh.find("scale")
        scale = mesh_scale(scale_el.text if scale_el is not None else None, f"{vat}: <mesh>")
        vpose, rel = parse_pose(vis.find("pose"), vat)
        vworld = (frames.world(rel, vat) if rel else lpose) @ vpose
        visuals.append(mesh_visual(uri, scale, vworld, name, vat, search, check=check, require=require))
    return visuals


def sdf_graph(path: str | os.PathLike[str], *, model: str | None = None, check_meshes: bool = True,
              package_paths: Iterable[str | os.PathLike[str]] = (), allow_outside: bool = False,
              require_meshes: bool = False) -> LinkGraph:
    """The link graph of one model of an SDF file (world poses at the reference, joints, loops, meshes).

    Meshes (``model://``, ``package://``, paths) as in :func:`storm_core.io._urdf.urdf_graph`."""
    data, fname = read_bytes(path, "SDF")
    root = parse_xml(data, fname)
    where = Where(fname)
    m_el = _choose_model(root, where, fname, model)
    m_at = where.at(m_el)
    model_pose, model_rel = parse_pose(m_el.find("pose"), m_at)
    if model_rel not in (None, "world"):
        raise ValueError(f"{m_at}: <pose>: a model pose relative to {model_rel!r} is not supported")
    frames = _Frames(model_pose, m_at)
    found = _read_model(m_el, where, frames, m_at)
    info = _joint_info(found)
    base, tree_idx, closure_idx = _sweep(info, found.links, m_at)
    reader = _Joints(frames, model_pose, _version(root.get("version")), found.actuated)
    couplings = _mimics(info)
    tree = [reader.joint(info[k]) for k in tree_idx]
    closures = [reader.joint(info[k]) for k in closure_idx]
    search = MeshSearch.for_file(fname, package_paths, allow_outside)
    graph_links: dict[str, GraphLink] = {}
    if base == "world":
        graph_links["world"] = GraphLink("world", np.eye(4), m_at)
    for name, (el, at) in found.links.items():
        visuals = _link_visuals(el, at, name, frames, search, check_meshes, require_meshes)
        graph_links[name] = GraphLink(name, frames.world(name, at), at, visuals)
    placing = [m_el.find("pose")] + [el.find("pose") for el in m_el if el.tag in ("link", "joint", "frame")]
    placing += [x for el, _ in found.joints for x in (el.find("axis/xyz"), el.find("axis2/xyz"))]
    texts = [t for x in placing if x is not None for t in (x.text or "").split()]
    platform = found.platform
    return LinkGraph(fname, str(m_el.get("name", "")), base, graph_links, tree, closures,
                     platform[0] if platform else None, platform[1] if platform else "",
                     couplings=couplings, precision=written_precision(texts))


def _mimics(info: list[_Info]) -> list[Coupling]:
    """``<axis><mimic joint="k"><multiplier>m</multiplier><offset>o</offset></mimic>`` (SDFormat 1.11):
    ``q = m · q_k + o``."""
    kinds = {name: kind for _, _, name, kind, _, _ in info}
    out: list[Coupling] = []
    for el, at, name, kind, _, _ in info:
        mimic = el.find("axis/mimic")
        if mimic is None:
            continue
        mat = f"{at}: <axis><mimic>"
        leader = mimic.get("joint")
        if not leader:
            raise ValueError(f"{mat}: missing attribute 'joint'")
        if kind not in ("R", "P") or kinds.get(leader) not in ("R", "P") or leader == name:
            what = "not defined" if leader not in kinds else f"of type {kinds[leader]!r}"
            raise ValueError(f"{mat}: a revolute or prismatic joint mimics another one (joint {leader!r} is "
                             f"{what}, this one {kind!r})")
        values = []
        for tag, default in (("multiplier", 1.0), ("offset", 0.0)):
            t = mimic.find(tag)
            try:
                values.append(float(str(t.text).strip()) if t is not None else default)
            except ValueError:
                raise ValueError(f"{mat}: <{tag}>: cannot read {t.text!r} as a number") from None
        out.append(Coupling.mimic(name, leader, values[0], values[1], name=f"mimic:{name}", where=mat))
    return out


def load_sdf(path: str | os.PathLike[str], *, model: str | None = None, tip: str | None = None,
             check_meshes: bool = True, package_paths: Iterable[str | os.PathLike[str]] = (),
             allow_outside: bool = False, require_meshes: bool = False) -> ImportedModel:
    """Import one model of an SDF file: the mechanism, its link visuals, the file-link -> mechanism-link map.

    ``model`` picks a model when the file has several; ``tip`` picks a serial chain of a tree.
    """
    graph = sdf_graph(path, model=model, check_meshes=check_meshes, package_paths=package_paths,
                      allow_outside=allow_outside, require_meshes=require_meshes)
    return build_mechanism(graph, tip=tip)


__all__ = ["NO_LIMIT", "SDF_TYPES", "load_sdf", "parse_pose", "sdf_graph"]
