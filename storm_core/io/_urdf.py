"""URDF import through yourdfpy (STORM Sec. II: "providing ... URDF ... file formats to the toolbox").

A URDF describes a tree of links joined by joints; each joint's ``<origin>`` places the child
link's frame in the parent's at the reference configuration (all joint values 0) and its
``<axis>`` is given in that frame. The importer computes every link's world pose along the
tree, turns each joint into a :class:`~storm_core.Joint` in world coordinates (revolute and
continuous -> R, prismatic -> P, planar -> E, pybullet's spherical -> S about the world axes, fixed
merges two links, floating is rejected) and builds the mechanism by the rules of
:mod:`storm_core.io._linkgraph`. A ``<mimic joint="k" multiplier="m" offset="o"/>`` in joint ``j``
couples the two, ``q_j = m q_k + o`` (a :class:`~storm_core.Coupling`: one freedom less).

URDF has no closed loops, so loops are declared in the storm extension namespace
``urn:storm-sim:1`` (``xmlns:storm="urn:storm-sim:1"`` on ``<robot>``); yourdfpy ignores them::

    <storm:loop_closure name="J4" type="revolute">      <!-- also spherical, universal, ... -->
      <parent link="rocker"/> <child link="base"/>
      <origin xyz="3.5 0 0" rpy="0 0 0"/>               <!-- joint frame, in the parent link's frame -->
      <axis xyz="0 0 1"/>                                <!-- in the joint frame -->
    </storm:loop_closure>
    <storm:platform link="coupler"/>
    <storm:actuated joint="J1"/>                         <!-- or a standard <transmission> -->

Mesh visuals (``<visual><geometry><mesh filename scale>``) are kept as :class:`~storm_core.io.Visual`
items per mechanism link, placed in the world; files are resolved inside the URDF's package or folder
and the package paths (``package://``, see :class:`storm_core.io._visuals.MeshSearch`) and, with
``check_meshes=True``, read with trimesh; a mesh that cannot be used is a warning, not an error.
"""

from __future__ import annotations

import importlib
import io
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
from storm_core.io._visuals import MeshSearch, check_mesh, mesh_scale, mesh_visual
from storm_core.mechanism._parts import Coupling
from storm_core.screws._rank import written_precision

Element = Any

#: URDF joint types and the storm_core joint letters they become ("fixed" merges links).
URDF_TYPES: dict[str, str] = {"revolute": "R", "continuous": "R", "prismatic": "P", "planar": "E",
                              "fixed": "fixed", "spherical": "S"}
#: Types allowed on a ``<storm:loop_closure>`` (URDF's and the joints URDF lacks).
CLOSURE_TYPES: dict[str, str] = {
    "revolute": "R", "continuous": "R", "prismatic": "P", "planar": "E", "cylindrical": "C",
    "universal": "U", "spherical": "S", "ball": "S", "helical": "H",
}


def _q(local: str) -> str:
    return f"{{{STORM_NS}}}{local}"


def _numbers(el: Element, attr: str, n: int, at: str, default: str | None = None) -> FloatArray:
    text = el.get(attr, default)
    if text is None:
        raise ValueError(f"{at}: missing attribute {attr!r}")
    try:
        v = np.array([float(t) for t in text.split()], dtype=float)
    except ValueError:
        raise ValueError(f"{at}: {attr}: cannot read {shown(text)} as numbers") from None
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        plural = "s" if n > 1 else ""
        raise ValueError(f"{at}: {attr}: expected {n} finite number{plural}, got {shown(text)}")
    return v


def _origin(el: Element, at: str) -> FloatArray:
    """The 4x4 pose of an element's ``<origin xyz rpy>`` (identity when absent)."""
    o = el.find("origin")
    if o is None:
        return np.eye(4)
    return pose_matrix(_numbers(o, "xyz", 3, f"{at}: <origin>", "0 0 0"),
                       rpy_matrix(_numbers(o, "rpy", 3, f"{at}: <origin>", "0 0 0")))


def _axis(el: Element, tag: str, at: str, required: bool = False) -> FloatArray:
    a = el.find(tag)
    if a is None:
        if required:
            raise ValueError(f"{at}: missing <{tag} xyz=\"...\"/>")
        return np.array([1.0, 0.0, 0.0])  # the URDF default
    v = _numbers(a, "xyz", 3, f"{at}: <{tag}>", "1 0 0")
    if float(np.linalg.norm(v)) == 0.0:
        raise ValueError(f"{at}: <{tag}>: zero-length axis (xyz=\"{a.get('xyz')}\")")
    return v


def _limits(el: Element, kind: str, at: str) -> list[tuple[float, float]] | None:
    lim = el.find("limit")
    if lim is None or kind not in ("R", "P"):
        return None
    lo_text, hi_text = lim.get("lower"), lim.get("upper")
    try:
        lo = float(lo_text) if lo_text is not None else -np.inf
        hi = float(hi_text) if hi_text is not None else np.inf
    except ValueError:
        raise ValueError(f"{at}: <limit>: cannot read lower={lo_text!r} upper={hi_text!r} as numbers"
                         ) from None
    if lo > hi:
        raise ValueError(f"{at}: <limit>: lower {lo} > upper {hi}")
    return [(lo, hi)]


def _link_ref(el: Element, tag: str, at: str, links: dict[str, Element]) -> str:
    ref = el.find(tag)
    if ref is None or ref.get("link") is None:
        raise ValueError(f"{at}: missing <{tag} link=\"...\"/>")
    name = str(ref.get("link"))
    if name not in links:
        raise ValueError(f"{at}: <{tag}> names link {name!r}, which is not defined")
    return name


def _named_joint_type(el: Element, at: str, names: set[str]) -> str:
    """The ``type`` of a ``<joint>`` (or loop closure) whose ``name`` is present and new in ``names``."""
    name = el.get("name")
    if not name:
        raise ValueError(f"{at}: missing attribute 'name'")
    if name in names:
        raise ValueError(f"{at}: joint name {name!r} is used twice")
    names.add(name)
    jtype = el.get("type")
    if jtype is None:
        raise ValueError(f"{at}: missing attribute 'type'")
    return str(jtype)


def _skeleton(root: Element, links: dict[str, Element], joints: list[tuple[Element, str]]) -> bytes:
    """The URDF reduced to what the kinematics reads: the robot (named "robot" when the file gives no
    name, as MuJoCo accepts), its links by name, and each joint's name, type, parent, child, origin and
    (for a moving joint) axis."""
    etree = importlib.import_module("lxml.etree")
    out = etree.Element("robot", name=str(root.get("name") or "robot"))
    for name in links:
        etree.SubElement(out, "link", name=name)
    for el, _ in joints:
        joint = etree.SubElement(out, "joint", name=str(el.get("name")), type=str(el.get("type")))
        for tag in ("parent", "child", "origin") + (("axis",) if el.get("type") != "fixed" else ()):
            child = el.find(tag)
            if child is not None:
                etree.SubElement(joint, tag, {k: str(v) for k, v in child.attrib.items()})
    data: bytes = etree.tostring(out)
    return data


def _link_meshes(link: Element, at: str) -> list[tuple[str, str, FloatArray, FloatArray]]:
    """``(where, filename, scale, pose in the link frame)`` of the mesh visuals of a ``<link>``."""
    out = []
    for v_i, vis in enumerate(link.findall("visual")):
        vat = f"{at}: <visual> #{v_i + 1}"
        origin = _origin(vis, vat)
        mesh = vis.find("geometry/mesh")
        if mesh is None:
            continue
        if not mesh.get("filename"):
            raise ValueError(f"{vat}: <mesh>: missing attribute 'filename'")
        out.append((vat, str(mesh.get("filename")), mesh_scale(mesh.get("scale"), f"{vat}: <mesh>"), origin))
    return out


@dataclass
class _Elements:
    """The top-level elements of a ``<robot>``: links (with their locations and mesh visuals), joints,
    storm loop closures, the declared platform and the actuated joints (name -> location)."""

    links: dict[str, Element] = field(default_factory=dict)
    link_at: dict[str, str] = field(default_factory=dict)
    meshes: dict[str, list[tuple[str, str, FloatArray, FloatArray]]] = field(default_factory=dict)
    joints: list[tuple[Element, str]] = field(default_factory=list)
    closures: list[tuple[Element, str]] = field(default_factory=list)
    platform: tuple[str, str] | None = None
    actuated: dict[str, str] = field(default_factory=dict)

    def add(self, el: Element, at: str) -> None:
        if el.tag == "link":
            name = el.get("name")
            if not name:
                raise ValueError(f"{at}: missing attribute 'name'")
            if name in self.links:
                raise ValueError(f"{at}: link name {name!r} is used twice")
            self.links[name] = el
            self.link_at[name] = at
            self.meshes[name] = _link_meshes(el, at)
        elif el.tag == "joint":
            self.joints.append((el, at))
        elif el.tag == "transmission":
            for tj in el.findall("joint"):
                if tj.get("name"):
                    self.actuated[str(tj.get("name"))] = at
        elif el.tag == _q("loop_closure"):
            self.closures.append((el, at))
        elif el.tag == _q("platform"):
            if self.platform is not None:
                raise ValueError(f"{at}: a second <storm:platform> (declare one platform link)")
            if not el.get("link"):
                raise ValueError(f"{at}: missing attribute 'link'")
            self.platform = (str(el.get("link")), at)
        elif el.tag == _q("actuated"):
            if not el.get("joint"):
                raise ValueError(f"{at}: missing attribute 'joint'")
            self.actuated[str(el.get("joint"))] = at
        elif str(el.tag).startswith(f"{{{STORM_NS}}}"):
            raise ValueError(f"{at}: unknown storm extension element (expected <storm:loop_closure>, "
                             "<storm:platform> or <storm:actuated>)")


def _elements(root: Element, where: Where) -> _Elements:
    if root.tag != "robot":
        raise ValueError(f"{where.at(root)}: the root element must be <robot>, got <{tag_name(root.tag)}>")
    found = _Elements()
    for el in root:
        if isinstance(el.tag, str):
            found.add(el, where.at(el, where.number(el)))
    if not found.links:
        raise ValueError(f"{where.at(root)}: the robot has no <link>")
    return found


def _check_tree(found: _Elements, fname: str) -> tuple[dict[str, tuple[str, Element, str]], set[str], str]:
    """The tree of joints, checked here so that errors name the element: each child link's ``(parent,
    joint element, location)``, the joint names and the root link."""
    parent_of: dict[str, tuple[str, Element, str]] = {}
    names: set[str] = set()
    for el, at in found.joints:
        jtype = _named_joint_type(el, at, names)
        if jtype == "floating":
            raise ValueError(f"{at}: a floating joint is not supported (a free body is not part of a "
                             "mechanism)")
        if jtype not in URDF_TYPES:
            raise ValueError(f"{at}: unknown joint type {jtype!r} (expected one of {', '.join(URDF_TYPES)})")
        parent = _link_ref(el, "parent", at, found.links)
        child = _link_ref(el, "child", at, found.links)
        _origin(el, at)  # the numbers are checked here, so that errors name the element
        if jtype not in ("fixed", "spherical"):
            _axis(el, "axis", at)
        _limits(el, URDF_TYPES[jtype], at)
        if child in parent_of:
            first = parent_of[child][1].get("name")
            raise ValueError(f"{at}: link {child!r} already has the parent joint {first!r} "
                             "(declare a second connection as a <storm:loop_closure>)")
        parent_of[child] = (parent, el, at)
    roots = [n for n in found.links if n not in parent_of]
    if len(roots) != 1:
        listed = ", ".join(repr(r) for r in roots) if roots else "none (the joints form a cycle)"
        raise ValueError(f"{fname}: a URDF needs exactly one root link (a link that is no joint's child); "
                         f"found {listed}")
    closure_names = {c.get("name") for c, _ in found.closures}
    for j_name, j_at in found.actuated.items():
        if j_name not in names and j_name not in closure_names:
            raise ValueError(f"{j_at}: names joint {j_name!r}, which is not defined")
    return parent_of, names, roots[0]


def _tree_joints(root: Element, found: _Elements, parent_of: dict[str, tuple[str, Element, str]], base: str,
                 fname: str) -> tuple[dict[str, FloatArray], list[GraphJoint]]:
    """Every link's world pose at the reference and the tree joints in world coordinates, breadth first
    from the base. The joints' origins and axes come from yourdfpy, on the kinematic skeleton of the file
    (checked above): what the analysis does not use (visual and collision geometry, materials, inertials,
    calibration) cannot stop it there."""
    yourdfpy = importlib.import_module("yourdfpy")
    try:
        model = yourdfpy.URDF.load(io.BytesIO(_skeleton(root, found.links, found.joints)),
                                   build_scene_graph=False, load_meshes=False,
                                   build_collision_scene_graph=False, load_collision_meshes=False)
    except Exception as exc:  # yourdfpy raises whatever its parsing hits
        raise ValueError(f"{fname}: yourdfpy cannot read the URDF ({type(exc).__name__}: {shown(str(exc))})"
                         ) from None
    yjoints = {j.name: j for j in model.robot.joints}
    kids: dict[str, list[str]] = {}
    for child, (parent, _, _) in parent_of.items():
        kids.setdefault(parent, []).append(child)
    order: list[str] = []
    pending = [base]
    while pending:
        b = pending.pop(0)
        order.extend(kids.get(b, []))
        pending.extend(kids.get(b, []))
    pose: dict[str, FloatArray] = {base: np.eye(4)}
    tree: list[GraphJoint] = []
    for child in order:
        parent, el, at = parent_of[child]
        kind = URDF_TYPES[str(el.get("type"))]
        yj = yjoints[el.get("name")]
        origin = np.eye(4) if yj.origin is None else np.asarray(yj.origin, dtype=float)
        pose[child] = pose[parent] @ origin
        axis = pose[child][:3, :3] @ np.asarray(yj.axis if yj.axis is not None else [1.0, 0.0, 0.0],
                                                dtype=float)
        axes = np.eye(3) if kind == "S" else axis[None, :]  # a ball: about the world axes
        limits = _limits(el, kind, at) if el.get("type") != "continuous" else None
        tree.append(GraphJoint(str(el.get("name")), kind, parent, child, pose[child][:3, 3].copy(), axes, at,
                               limits=limits, actuated=str(el.get("name")) in found.actuated))
    return pose, tree


def _closure_joint(el: Element, at: str, names: set[str], found: _Elements,
                   pose: dict[str, FloatArray]) -> GraphJoint:
    """A ``<storm:loop_closure>`` in world coordinates (its frame placed in its parent link's)."""
    ctype = _named_joint_type(el, at, names)
    name = str(el.get("name"))
    if ctype == "fixed":
        raise ValueError(f"{at}: a fixed loop closure is not supported (merge the links instead)")
    if ctype not in CLOSURE_TYPES:
        raise ValueError(f"{at}: unknown joint type {ctype!r} (expected one of {', '.join(CLOSURE_TYPES)})")
    kind = CLOSURE_TYPES[ctype]
    parent = _link_ref(el, "parent", at, found.links)
    child = _link_ref(el, "child", at, found.links)
    frame = pose[parent] @ _origin(el, at)
    rot = frame[:3, :3]
    # a ball: about the world axes (a URDF ball has no axes)
    axes = list(np.eye(3)) if kind == "S" else [rot @ _axis(el, "axis", at, required=True)]
    if kind == "U":
        axes.append(rot @ _axis(el, "axis2", at, required=True))
    pitch = float(_numbers(el, "pitch", 1, at)[0]) if kind == "H" else 0.0
    return GraphJoint(name, kind, parent, child, frame[:3, 3].copy(), np.array(axes), at, pitch=pitch,
                      limits=_limits(el, kind, at), actuated=name in found.actuated)


def urdf_graph(path: str | os.PathLike[str], *, check_meshes: bool = True,
               package_paths: Iterable[str | os.PathLike[str]] = (), allow_outside: bool = False,
               require_meshes: bool = False) -> LinkGraph:
    """The link graph of a URDF file (world poses at the reference, joints, loop closures, meshes).

    Meshes are resolved as :class:`~storm_core.io._visuals.MeshSearch` says (``package_paths``,
    ``allow_outside``) and read with trimesh when ``check_meshes``; one that cannot be used is a
    :class:`~storm_core.io._visuals.MeshWarning` (an error when ``require_meshes``)."""
    data, fname = read_bytes(path, "URDF")
    root = parse_xml(data, fname)
    found = _elements(root, Where(fname))
    parent_of, names, base = _check_tree(found, fname)
    couplings = _mimics(found.joints, {str(el.get("name")): URDF_TYPES[str(el.get("type"))]
                                       for el, _ in found.joints})
    pose, tree = _tree_joints(root, found, parent_of, base, fname)
    closures = [_closure_joint(el, at, names, found, pose) for el, at in found.closures]
    search = MeshSearch.for_file(fname, package_paths, allow_outside)
    graph_links: dict[str, GraphLink] = {}
    for name in found.links:
        visuals = [mesh_visual(filename, scale, pose[name] @ origin, name, vat, search, check=check_meshes,
                               require=require_meshes)
                   for vat, filename, scale, origin in found.meshes[name]]
        graph_links[name] = GraphLink(name, pose[name], found.link_at[name], visuals)
    platform = found.platform
    return LinkGraph(fname, str(root.get("name", "")), base, graph_links, tree, closures,
                     platform[0] if platform else None, platform[1] if platform else "", couplings,
                     written_precision(_placing_numbers([el for el, _ in found.joints + found.closures])))


def _placing_numbers(joints: list[Element]) -> list[str]:
    """The numbers of the joints' origins, axes and mimic multipliers (they place the screws)."""
    out: list[str] = []
    for el in joints:
        for tag, attrs in (("origin", ("xyz", "rpy")), ("axis", ("xyz",)), ("axis2", ("xyz",)),
                           ("mimic", ("multiplier",))):
            sub = el.find(tag)
            if sub is not None:
                out.extend(t for a in attrs for t in str(sub.get(a, "")).split())
    return out


def _mimics(joints: list[tuple[Element, str]], kinds: dict[str, str]) -> list[Coupling]:
    """The ``<mimic joint= multiplier= offset=>`` of the joints: ``q = multiplier · q_joint + offset``."""
    out: list[Coupling] = []
    for el, at in joints:
        mimic = el.find("mimic")
        if mimic is None:
            continue
        mat = f"{at}: <mimic>"
        name = str(el.get("name"))
        leader = mimic.get("joint")
        if not leader:
            raise ValueError(f"{mat}: missing attribute 'joint'")
        if kinds.get(name) not in ("R", "P"):
            raise ValueError(f"{mat}: only a revolute, continuous or prismatic joint can mimic (this one is "
                             f"{el.get('type')!r})")
        if leader == name:
            raise ValueError(f"{mat}: a joint cannot mimic itself")
        if kinds.get(leader) not in ("R", "P"):
            what = "not defined" if leader not in kinds else f"a {kinds[leader]!r} joint"
            raise ValueError(f"{mat}: joint {leader!r} is {what} (a mimic follows a revolute, continuous "
                             "or prismatic joint)")
        mult = float(_numbers(mimic, "multiplier", 1, mat, "1")[0])
        offset = float(_numbers(mimic, "offset", 1, mat, "0")[0])
        out.append(Coupling.mimic(name, leader, mult, offset, name=f"mimic:{name}", where=mat))
    return out


def load_urdf(path: str | os.PathLike[str], *, tip: str | None = None, check_meshes: bool = True,
              package_paths: Iterable[str | os.PathLike[str]] = (), allow_outside: bool = False,
              require_meshes: bool = False) -> ImportedModel:
    """Import a URDF file: the mechanism, its link visuals and the file-link -> mechanism-link map.

    A chain becomes :meth:`Mechanism.serial`; ``tip`` picks the chain from the root to that link of a
    tree; declared loop closures give a loop or a parallel mechanism (see :mod:`storm_core.io._linkgraph`).
    """
    return build_mechanism(urdf_graph(path, check_meshes=check_meshes, package_paths=package_paths,
                                      allow_outside=allow_outside, require_meshes=require_meshes), tip=tip)


__all__ = ["CLOSURE_TYPES", "URDF_TYPES", "check_mesh", "load_urdf", "urdf_graph"]
