"""From a graph of links and joints (URDF, SDF) to a :class:`~storm_core.Mechanism`.

The importers (:mod:`storm_core.io._urdf`, :mod:`storm_core.io._sdf`) read a file into a
:class:`LinkGraph`: links with their world poses at the reference configuration, a spanning
tree of joints from the root link (the base), and *loop closures* (joints that close loops).
:func:`build_mechanism` turns it into a mechanism (rules in ``docs/mechanism-xml.md``):

0. the rounding of the file's numbers is taken out of the joints (:func:`snapped`; the precision is
   also the floor of the analysis' rank tolerance, :attr:`Mechanism.precision`);
1. fixed joints merge their child link into its parent (one rigid body);
2. no loop closure: the tree must be a chain (or ``tip=`` picks the chain from the root to a
   link) -> :meth:`Mechanism.serial`;
3. one loop closure and nothing off the loop: a single loop through the base ->
   :meth:`Mechanism.loop` (platform: the declared platform link, else the middle link);
4. otherwise a parallel mechanism: every loop closure joins a leg's last link to the platform
   (declared, or the one link all closures share); leg 1 is the tree path from the base to the
   platform, each closure adds a leg (tree path to its other link + the closure joint); the links
   below the platform must form a chain, carried by the platform (hybrid).

Joints traversed against their file direction are inverted (:meth:`Joint.inverse`), so every
coordinate keeps the meaning it has in the file (child relative to parent).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import numpy.typing as npt

from storm_core._validate import FloatArray
from storm_core.io._model import ImportedModel, file_joints
from storm_core.io._visuals import Visual
from storm_core.mechanism._graph import GraphEdge, JointGraph
from storm_core.mechanism._joint import FREEDOMS, Joint
from storm_core.mechanism._mechanism import Mechanism
from storm_core.mechanism._parts import Coupling


def rpy_matrix(rpy: npt.ArrayLike) -> FloatArray:
    """Rotation ``Rz(yaw) Ry(pitch) Rx(roll)`` of fixed-axis roll, pitch, yaw (URDF and SDF ``rpy``)."""
    r, p, y = (float(x) for x in np.asarray(rpy, dtype=float))
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    out: FloatArray = np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])
    return out


def pose_matrix(xyz: npt.ArrayLike, rotation: npt.ArrayLike) -> FloatArray:
    """4x4 pose from a translation ``(3,)`` and a rotation ``(3, 3)``."""
    g = np.eye(4)
    g[:3, :3] = np.asarray(rotation, dtype=float)
    g[:3, 3] = np.asarray(xyz, dtype=float)
    return g


@dataclass
class GraphJoint:
    """A joint of the graph, in world coordinates at the reference: ``kind`` (a Joint type letter or
    "fixed"), ``parent`` and ``child`` link names, ``point (3,)``, ``axes (k, 3)``, ``pitch``,
    ``limits`` (per freedom, or ``None``), ``actuated``, and ``where`` (file, line, element)."""

    name: str
    kind: str
    parent: str
    child: str
    point: FloatArray
    axes: FloatArray
    where: str
    pitch: float = 0.0
    limits: list[tuple[float, float]] | None = None
    actuated: bool = False

    def joint(self) -> Joint:
        """The storm_core joint (a ``ValueError`` names the file element)."""
        k = self.kind
        try:
            if k == "E":
                return Joint.planar(self.point, self.axes[0], name=self.name, actuated=self.actuated,
                                    limits=self.limits)
            if k == "S":
                return Joint.spherical(self.point, name=self.name, actuated=self.actuated, limits=self.limits)
            axis2 = self.axes[1] if k == "U" else None
            return Joint.from_spec(k, point=self.point, axis=self.axes[0], axis2=axis2, pitch=self.pitch,
                                   name=self.name, actuated=self.actuated, limits=self.limits)
        except ValueError as exc:
            raise ValueError(f"{self.where}: {exc}") from None


@dataclass
class GraphLink:
    """A link: ``pose (4, 4)`` in the world at the reference, its mesh ``visuals``, ``where``."""

    name: str
    pose: FloatArray
    where: str
    visuals: list[Visual] = field(default_factory=list)


@dataclass
class LinkGraph:
    """A file's kinematic graph: ``links`` by name, the spanning ``tree`` joints from ``root``,
    the loop ``closures``, an optional declared ``platform`` link, the ``name`` of the model and the
    joint ``couplings`` (URDF mimic joints: terms named by joint) and the ``precision`` of the numbers
    that place the joints (:func:`storm_core.screws._rank.written_precision`)."""

    filename: str
    name: str
    root: str
    links: dict[str, GraphLink]
    tree: list[GraphJoint]
    closures: list[GraphJoint]
    platform: str | None = None
    platform_where: str = ""
    couplings: list[Coupling] = field(default_factory=list)
    precision: float = 0.0


class _Tree:
    """Bodies (links merged over fixed joints) and the moving tree joints between them."""

    def __init__(self, g: LinkGraph) -> None:
        self.g = g
        self.parent_joint = {j.child: j for j in g.tree}
        self.movable = [j for j in g.tree if j.kind != "fixed"]
        self.bodies = [g.root] + [j.child for j in self.movable]
        self.children: dict[str, list[GraphJoint]] = {b: [] for b in self.bodies}
        for j in self.movable:
            self.children[self.body(j.parent)].append(j)

    def body(self, link: str) -> str:
        """The rigid body a link belongs to (fixed joints merged towards the root)."""
        while link in self.parent_joint and self.parent_joint[link].kind == "fixed":
            link = self.parent_joint[link].parent
        return link

    def path(self, b: str) -> list[GraphJoint]:
        """Moving tree joints from the root to body ``b``."""
        out: list[GraphJoint] = []
        while b in self.parent_joint:
            j = self.parent_joint[b]
            out.append(j)
            b = self.body(j.parent)
        return out[::-1]

    def link_body(self, name: str, what: str) -> str:
        """The body of a link named in the file (``what``: "tip", "platform")."""
        g = self.g
        if name not in g.links:
            raise ValueError(f"{g.platform_where or g.filename}: {what} {name!r} is not a link of the model "
                             f"(links: {', '.join(sorted(g.links))})")
        return self.body(name)


class NotAMechanismError(ValueError):
    """The file's graph is none of the mechanism shapes (a chain, one loop through the base, legs to one
    platform): it is analysed as a graph of bodies and joints instead,
    ``storm_core.analyze_graph(storm_core.io.load_graph(path))`` (``storm analyze`` does so by itself)."""


def _graph_only(message: str) -> NotAMechanismError:
    """The error for a graph of no mechanism shape, with the hint to analyse it as a graph."""
    return NotAMechanismError(message + "; analyse it as a graph: "
                              "storm_core.analyze_graph(storm_core.io.load_graph(path))")


def build_mechanism(graph: LinkGraph, tip: str | None = None, base: str | None = None) -> ImportedModel:
    """The mechanism of ``graph`` by the rules of the module doc; ``tip`` (and ``base``) pick a serial
    chain of a tree (see :func:`_serial`)."""
    g = snapped(graph)
    t = _Tree(g)
    for c in g.closures:
        if c.kind == "fixed":
            raise ValueError(f"{c.where}: a fixed loop closure is not supported (merge the links instead)")
        if t.body(c.parent) == t.body(c.child):
            raise ValueError(f"{c.where}: the loop closure joins link {c.parent!r} to its own rigid body")
    members = {name: t.body(name) for name in g.links}
    root = g.root
    if not g.closures:
        return _serial(g, t, tip, base, members)
    if base is not None:
        raise _graph_only(f"{g.filename}: base {base!r}: a model with loop closures is analysed from its "
                          f"root link {root!r}; base= picks the start of a chain of a tree")
    declared = t.link_body(g.platform, "platform") if g.platform is not None else None
    if declared is not None and declared == root:
        raise ValueError(f"{g.platform_where}: the platform cannot be the base link {root!r}")
    if len(g.closures) == 1:
        c = g.closures[0]
        pa, pb = t.path(t.body(c.parent)), t.path(t.body(c.child))
        shared = {id(j) for j in pa} & {id(j) for j in pb}
        on_cycle = {id(j) for j in pa} | {id(j) for j in pb}
        off = [j for j in t.movable if id(j) not in on_cycle]
        if not shared and not off:
            return _loop(g, t, c, pa, pb, declared, members)
        if shared and not off:
            j = next(j for j in pa if id(j) in shared)
            raise _graph_only(f"{c.where}: the loop does not pass through the base {root!r} (joint "
                              f"{j.name!r} is on both sides); a loop inside a chain is not supported")
    platform = declared
    if platform is None:
        common = set.intersection(*({t.body(c.parent), t.body(c.child)} for c in g.closures))
        common.discard(root)
        if len(common) != 1:
            raise _graph_only(f"{g.filename}: declare the platform link (<storm:platform link=\"...\"/>): "
                              "the loop closures do not share exactly one link")
        platform = common.pop()
    return _parallel(g, t, platform, members)


def _serial(g: LinkGraph, t: _Tree, tip: str | None, base: str | None,
            members: dict[str, str]) -> ImportedModel:
    """The chain from ``base`` (default: the root) to ``tip``: default, the one leaf of the tree seen from
    the base; a tree with several leaves needs ``tip`` (the error lists the candidates). Joints between
    the base and the root are traversed against their file direction (inverted)."""
    start = t.link_body(base, "base") if base is not None else g.root
    parent: dict[str, tuple[str, GraphJoint]] = {}
    order, seen = [start], {start}
    for b in order:  # breadth first over the tree, undirected, from the start body
        for j in t.children[b] + ([t.parent_joint[b]] if b != g.root else []):
            nxt = j.child if t.body(j.parent) == b else t.body(j.parent)
            if nxt not in seen:
                seen.add(nxt)
                parent[nxt] = (b, j)
                order.append(nxt)
    if tip is not None:
        end = t.link_body(tip, "tip")
        if end == start:
            raise ValueError(f"{g.filename}: tip {tip!r} is on the base; a chain needs at least one joint")
    else:
        kids: dict[str, list[str]] = {b: [] for b in order}
        for b, (a, _) in parent.items():
            kids[a].append(b)
        leaves = [b for b in order if not kids[b] and b != start]
        if not leaves:
            raise ValueError(f"{g.filename}: the model has no moving joint")
        if len(leaves) > 1:
            fork = next(b for b in order if len(kids[b]) > 1)
            names = ", ".join(repr(parent[k][1].name) for k in kids[fork])
            raise ValueError(f"{g.links[fork].where}: link {fork!r} has {len(kids[fork])} moving child "
                             "joints "
                             f"({names}): a tree is not a serial chain; pass tip= (--tip) one of "
                             f"{', '.join(leaves)}, or declare loop closures and a platform")
        end = leaves[0]
    steps: list[tuple[GraphJoint, bool, str]] = []  # joint, traversed child to parent, the body after it
    b = end
    while b != start:
        a, j = parent[b]
        steps.append((j, t.body(j.parent) != a, b))
        b = a
    steps.reverse()
    mech = Mechanism.serial([j.joint().inverse() if inv else j.joint() for j, inv, _ in steps], name=g.name)
    link_of_body = {start: "base"}
    for i, (_, _, b) in enumerate(steps):
        link_of_body[b] = f"link{i + 1}"
    return _finish(g, mech, members, link_of_body, tip if tip is not None else end)


def _loop(g: LinkGraph, t: _Tree, c: GraphJoint, pa: list[GraphJoint], pb: list[GraphJoint],
          platform: str | None, members: dict[str, str]) -> ImportedModel:
    """One loop through the base: pa forward, the closure, pb backwards (inverted joints)."""
    joints = [j.joint() for j in pa] + [c.joint()] + [j.joint().inverse() for j in reversed(pb)]
    # the body after each joint of the loop; after the last joint the loop is back on the base
    after = [j.child for j in pa] + [t.body(c.child)] + [t.body(j.parent) for j in reversed(pb)]
    loop_links = after[:-1]
    n = len(joints)
    if n < 2:
        raise ValueError(f"{c.where}: a loop needs at least two joints")
    if platform is None:
        k = n // 2
    elif platform in loop_links:
        k = loop_links.index(platform) + 1
    else:
        raise ValueError(f"{g.platform_where}: the platform {platform!r} is not a link of the loop "
                         f"({', '.join(loop_links)})")
    mech = Mechanism.loop(joints, platform_link=k, name=g.name)
    link_of_body = {g.root: "base"}
    for i, b in enumerate(loop_links):
        link_of_body[b] = f"link{i + 1}"
    return _finish(g, mech, members, link_of_body, loop_links[k - 1])


def _parallel(g: LinkGraph, t: _Tree, platform: str, members: dict[str, str]) -> ImportedModel:
    leg0 = t.path(platform)
    if not leg0:
        raise ValueError(f"{g.platform_where or g.filename}: the platform {platform!r} is on the base")
    legs_graph: list[list[tuple[GraphJoint, bool]]] = [[(j, False) for j in leg0]]
    for c in g.closures:
        a, b = t.body(c.parent), t.body(c.child)
        if b == platform:
            legs_graph.append([(j, False) for j in t.path(a)] + [(c, False)])
        elif a == platform:
            legs_graph.append([(j, False) for j in t.path(b)] + [(c, True)])
        else:
            raise _graph_only(f"{c.where}: the loop closure joins {c.parent!r} and {c.child!r}, neither of "
                              f"them the platform {platform!r} (each closure must end a leg on the platform)")
    owner: dict[int, int] = {}
    for li, leg in enumerate(legs_graph):
        for j, _ in leg:
            if id(j) in owner:
                raise _graph_only(f"{j.where}: joint {j.name!r} is on legs {owner[id(j)] + 1} and "
                                  f"{li + 1}; legs that share joints are not supported")
            owner[id(j)] = li
    carried: list[GraphJoint] = []
    b = platform
    while t.children.get(b):
        kids = t.children[b]
        if len(kids) > 1:
            names = ", ".join(repr(j.name) for j in kids)
            raise ValueError(f"{g.links[b].where}: link {b!r} carried by the platform has {len(kids)} moving "
                             f"child joints ({names}); the carried chain must be serial")
        carried.append(kids[0])
        b = kids[0].child
    used = set(owner) | {id(j) for j in carried}
    for j in t.movable:
        if id(j) not in used:
            raise _graph_only(f"{j.where}: joint {j.name!r} (to link {j.child!r}) is not on a leg to the "
                              f"platform {platform!r} nor carried by it")
    legs = [[j.joint().inverse() if rev else j.joint() for j, rev in leg] for leg in legs_graph]
    mech = Mechanism.parallel(legs, carried=[j.joint() for j in carried], name=g.name)
    link_of_body = {g.root: "base", platform: "platform"}
    for li, leg in enumerate(legs_graph):
        lname = mech.legs[li].name
        for e, (j, _) in enumerate(leg[:-1]):
            link_of_body[j.child] = f"{lname}.link{e + 1}"
    for m, j in enumerate(carried):
        link_of_body[j.child] = f"carried.link{m + 1}"
    return _finish(g, mech, members, link_of_body, carried[-1].child if carried else platform)


def _finish(g: LinkGraph, mech: Mechanism, members: dict[str, str], link_of_body: dict[str, str],
            tip: str | None = None) -> ImportedModel:
    coords = {c.name for c in mech.coordinates}
    # a coupling with a joint off the mechanism leaves the mechanism free (that joint's rate absorbs it)
    mine = [c for c in g.couplings if all(n in coords for n, _ in c.terms)]
    mech = coupled_mechanism(mech, mine)
    if g.precision:
        mech = replace(mech, precision=g.precision)
    names = set(mech.link_names)
    missing = sorted(set(link_of_body.values()) - names)
    if missing:  # the naming rules of Mechanism changed
        raise RuntimeError(f"internal: mechanism links {missing} not in {sorted(names)}")
    links = {ln: link_of_body[b] for ln, b in members.items() if b in link_of_body}
    visuals: dict[str, list[Visual]] = {}
    for ln, mlink in links.items():
        visuals.setdefault(mlink, []).extend(g.links[ln].visuals)
    kinds = {j.name: (j.kind, _freedoms(j)) for j in [*g.tree, *g.closures] if j.kind != "fixed"}
    frames = {name: np.array(link.pose, dtype=float) for name, link in g.links.items()}
    # a coupling off the mechanism removes a freedom of the whole body, not of the mechanism
    return ImportedModel(mech, {k: tuple(v) for k, v in visuals.items() if v}, links, source=g.filename,
                         joints=file_joints(mech, kinds), frames=frames, tip=tip,
                         locked=len(g.couplings) - len(mine))


def coupled_mechanism(mech: Mechanism, couplings: Sequence[Coupling]) -> Mechanism:
    """``mech`` with the joint-rate ``couplings`` of its joints. The analysis of a mechanism takes a
    coupling leg by leg; one that joins joints of two legs (or of a sub-loop, or of the carried chain) is a
    :class:`NotAMechanismError` naming it and why, so that the file is analysed as a graph, which takes any
    coupling."""
    if not couplings:
        return mech
    try:
        return mech.with_couplings(couplings)
    except ValueError:
        pass
    for c in couplings:
        try:
            mech.with_couplings([c])
        except ValueError:
            joints = ", ".join(repr(n) for n, _ in c.terms)
            raise _graph_only(f"{c.where or c.name}: the coupling {c.name!r} joins the joints {joints} of "
                              "different legs (or of a sub-loop or the carried chain), which the "
                              "leg-by-leg analysis of a mechanism cannot hold") from None
    return mech.with_couplings(couplings)  # each alone is valid: raise what the set gives


def _freedoms(j: GraphJoint) -> int:
    return len(FREEDOMS[j.kind])


def snapped(g: LinkGraph) -> LinkGraph:
    """``g`` with the rounding of its numbers taken out of the joints (``g.precision > 0``): an axis
    component within ``2 · precision`` of zero (a unit axis turned by a rounded π/2 has one of 3.7e-6)
    and a point coordinate within ``2 · precision`` times the model's size of zero are set to zero."""
    if g.precision <= 0.0:
        return g
    joints = g.tree + g.closures
    pts = np.array([j.point for j in joints]).reshape(-1, 3)
    size = float(np.abs(pts).max(initial=0.0))
    cut = 2.0 * g.precision

    def clean(j: GraphJoint) -> GraphJoint:
        axes = j.axes / np.linalg.norm(j.axes, axis=1, keepdims=True)
        axes = np.where(np.abs(axes) <= cut, 0.0, axes)
        point = np.where(np.abs(j.point) <= cut * size, 0.0, j.point)
        return replace(j, axes=axes, point=point)

    return replace(g, tree=[clean(j) for j in g.tree], closures=[clean(j) for j in g.closures])


def joint_graph(g: LinkGraph) -> JointGraph:
    """The whole file as a :class:`~storm_core.JointGraph`: bodies (links merged over fixed joints,
    the root first), the moving tree joints and the loop closures, the couplings (rounding snapped as
    :func:`snapped`)."""
    g = snapped(g)
    t = _Tree(g)
    for c in g.closures:
        if c.kind == "fixed":
            raise ValueError(f"{c.where}: a fixed loop closure is not supported (merge the links instead)")
    edges = [GraphEdge(j.joint(), t.body(j.parent), t.body(j.child), j.where) for j in t.movable]
    edges += [GraphEdge(c.joint(), t.body(c.parent), t.body(c.child), c.where) for c in g.closures]
    return JointGraph(tuple(t.bodies), tuple(edges), tuple(g.couplings), g.name, g.precision)


__all__ = ["GraphJoint", "GraphLink", "ImportedModel", "LinkGraph", "NotAMechanismError", "build_mechanism",
           "coupled_mechanism", "joint_graph", "pose_matrix", "rpy_matrix"]
