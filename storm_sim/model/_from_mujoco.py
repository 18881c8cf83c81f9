"""Mechanisms read from MuJoCo models this project did not build (an MJCF file, or a URDF MuJoCo compiles).

(:func:`storm_sim.load` imports at ``qpos0``, so the mechanism's ``q`` is ``qpos - qpos0`` and one import
serves every pose; the functions here build at any state.) The model's *current state* becomes the
mechanism's reference configuration ``q = 0``: every joint
is rebuilt from its screw read from the simulated state (``xanchor``, ``xaxis``, as
:func:`storm_sim.joint_screws` reads them), so :func:`storm_core.analyze` works on the result at
that state (STORM Sec. II: joint screws from the geometry; here the geometry is the simulation's).

Rules:

1. Links: a body without joints moves with its parent (one link); a ``weld`` equality joins its two
   bodies into one link. Inactive equalities are ignored.
2. Joints, in the body's joint order (MuJoCo applies them one after the other, the product of
   exponentials): hinge -> R, slide -> P, ball -> S (about the world axes through the anchor), free
   -> P(x) P(y) P(z) then S at the body origin; a hinge and a slide of one body on one axis coupled by
   a linear joint equality (``slide = c · hinge``, as :func:`storm_sim.build_sim` writes a helical
   joint) -> one H. A joint equality holding a single joint at a value locks it (left out). Other
   joint equalities ``q1 − q1₀ = p(q2 − q2₀)`` (``polycoef``) and fixed-tendon equalities
   ``L1 − L1₀ = p(L2 − L2₀)`` (``L = Σ c_j q_j``) are joint-rate couplings at the state
   (:class:`storm_core.Coupling`: ``q̇1 = p'(x) q̇2``, one freedom less). Spatial-tendon, flex and
   distance equalities raise ``ValueError``.
3. A ``connect`` equality joins its two links by an S at its anchor.
4. Without loops the tree must be a chain from the world (``end_body`` picks the chain to a body
   when it branches): :meth:`Mechanism.serial`, with the two-site spatial tendons from a world site to a
   chain site as cables.
5. With loops: the platform is ``platform`` (a body name) or, by default, the link named in most loop
   closures (ties: the deepest in the kinematic tree, then the second body of the first closure).
   The legs are the simple paths from the world to the platform, grouped by the links they share;
   inside a leg, a stretch where its paths differ is a :class:`SubLoop` whose branches are the
   distinct stretches. Links hanging from the platform as one chain are carried (hybrid); other
   bodies off every world-platform path do not move the platform and are left out.

Joints traversed from child to parent are inverted (:meth:`Joint.inverse`), so every coordinate
keeps its MuJoCo meaning (the child body relative to its parent). Actuated joints (a joint
transmission) are flagged actuated; hinge and slide ranges become limits.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from storm_core import Cable, Coupling, Joint, Mechanism, SubLoop
from storm_core.io import NotAMechanismError, coupled_mechanism, parse_xml
from storm_sim.model._mujoco_graph import (
    Edge,
    Links,
    close_loops,
    graph_at,
    graph_from_mujoco,
    loop_gaps,
    model_name,
    object_name,
)

#: Most simple world-platform paths enumerated before giving up (a guard against graphs that are
#: not series-parallel).
MAX_PATHS = 20000

def _depths(edges: list[Edge], base: int) -> dict[int, int]:
    """Joint count from the base along tree edges (connects excluded)."""
    depth = {base: 0}
    changed = True
    while changed:
        changed = False
        for e in edges:
            if e.body >= 0 and e.a in depth and e.b not in depth:
                depth[e.b] = depth[e.a] + len(e.joints)
                changed = True
    return depth


def _choose_platform(model: mujoco.MjModel, data: mujoco.MjData, links: Links, edges: list[Edge],
                     base: int) -> int:
    count: dict[int, int] = {}
    order: list[int] = []
    for e in edges:
        if e.body < 0:
            for n in (e.a, e.b):
                if n != base:
                    count[n] = count.get(n, 0) + 1
            order.append(e.b)
    for i in range(model.neq):  # welds: links made of bodies from different branches
        if int(model.eq_type[i]) != int(mujoco.mjtEq.mjEQ_WELD) or not bool(data.eq_active[i]):
            continue
        b1 = int(model.eq_obj1id[i])
        if int(model.eq_objtype[i]) == int(mujoco.mjtObj.mjOBJ_SITE):
            b1 = int(model.site_bodyid[b1])
        n = links.find(b1)
        if n != base:
            count[n] = count.get(n, 0) + 1
            order.append(n)
    if not count:
        return order[0] if order else base
    depth = _depths(edges, base)
    best = max(count.values())
    tied = [n for n in count if count[n] == best]
    deepest = max(depth.get(n, 0) for n in tied)
    tied = [n for n in tied if depth.get(n, 0) == deepest]
    for n in order:
        if n in tied:
            return n
    return tied[0]


def _paths(adj: dict[int, list[tuple[int, bool, int]]], base: int, platform: int, where: str
           ) -> list[list[tuple[int, bool, int]]]:
    """Every simple path from ``base`` to ``platform``: lists of (edge, forward, next link)."""
    out: list[list[tuple[int, bool, int]]] = []
    stack: list[tuple[int, list[tuple[int, bool, int]], frozenset[int]]] = [(base, [], frozenset([base]))]
    while stack:
        node, path, seen = stack.pop()
        if node == platform:
            out.append(path)
            if len(out) > MAX_PATHS:
                raise NotAMechanismError(f"{where}: more than {MAX_PATHS} paths from the world to the "
                                         "platform; the model is not a mechanism of legs and sub-loops")
            continue
        for e, fwd, nxt in adj.get(node, []):
            if nxt not in seen:
                stack.append((nxt, [*path, (e, fwd, nxt)], seen | {nxt}))
    out.sort(key=lambda p: [x[0] for x in p])
    return out


def _edge_joints(edges: list[Edge], e: int, forward: bool) -> list[Joint]:
    js = edges[e].joints
    return list(js) if forward else [j.inverse() for j in reversed(js)]


def _leg(edges: list[Edge], paths: list[list[tuple[int, bool, int]]], base: int, where: str
         ) -> list[Joint | SubLoop]:
    """One leg from its paths: joints where the paths agree, sub-loops where they differ."""
    nodes = [[base] + [x[2] for x in p] for p in paths]
    common = set.intersection(*(set(n) for n in nodes))
    order = [n for n in nodes[0] if n in common]
    for ns in nodes[1:]:
        if [n for n in ns if n in common] != order:
            raise NotAMechanismError(f"{where}: the paths of a leg pass its shared links in different orders")
    out: list[Joint | SubLoop] = []
    for u, v in zip(order[:-1], order[1:], strict=True):
        segments: list[tuple[tuple[int, bool, int], ...]] = []
        for p, ns in zip(paths, nodes, strict=True):
            i, k = ns.index(u), ns.index(v)
            seg = tuple(p[i:k])
            if seg not in segments:
                segments.append(seg)
        if len(segments) == 1:
            for e, fwd, _ in segments[0]:
                out.extend(_edge_joints(edges, e, fwd))
            continue
        inner = [{x[2] for x in seg[:-1]} for seg in segments]
        for a in range(len(inner)):
            for b in range(a + 1, len(inner)):
                if inner[a] & inner[b]:
                    raise NotAMechanismError(f"{where}: nested sub-loops (branches sharing links) are not "
                                             "supported")
        branches = [[j for e, fwd, _ in seg for j in _edge_joints(edges, e, fwd)] for seg in segments]
        out.append(SubLoop.of(*branches))
    return out


def _chain_from(adj: dict[int, list[tuple[int, bool, int]]], start: int, blocked: set[int], end: int | None,
                where: str) -> list[tuple[int, bool, int]]:
    """The serial chain hanging from ``start`` avoiding ``blocked`` links (to ``end`` when given)."""
    if end is not None:
        prev: dict[int, tuple[int, tuple[int, bool, int]]] = {}
        queue, seen = [start], {start}
        while queue:
            n = queue.pop(0)
            for step in adj.get(n, []):
                nxt = step[2]
                if nxt not in seen and nxt not in blocked:
                    seen.add(nxt)
                    prev[nxt] = (n, step)
                    queue.append(nxt)
        if end not in seen:
            raise ValueError(f"{where}: end_body is not reachable from the platform outside the legs")
        out: list[tuple[int, bool, int]] = []
        n = end
        while n != start:
            n, step = prev[n][0], prev[n][1]
            out.append(step)
        return out[::-1]
    chain: list[tuple[int, bool, int]] = []
    n, seen = start, {start}
    while True:
        options = [s for s in adj.get(n, []) if s[2] not in seen and s[2] not in blocked]
        if not options:
            return chain
        if len(options) > 1:
            raise ValueError(f"{where}: the links hanging from link {n} branch (pass end_body= to pick one)")
        chain.append(options[0])
        seen.add(options[0][2])
        n = options[0][2]


def _cables(model: mujoco.MjModel, data: mujoco.MjData, links: Links,
            link_index: dict[int, int]) -> list[Cable]:
    """Two-site spatial tendons between two chain links (the base is link 0): anchored on the one nearer
    the base, attached to the other."""
    out = []
    for t in range(model.ntendon):
        adr, num = int(model.tendon_adr[t]), int(model.tendon_num[t])
        site = int(mujoco.mjtWrap.mjWRAP_SITE)
        if num != 2 or any(int(model.wrap_type[adr + k]) != site for k in range(2)):
            continue
        s1, s2 = int(model.wrap_objid[adr]), int(model.wrap_objid[adr + 1])
        k1 = link_index.get(links.find(int(model.site_bodyid[s1])))
        k2 = link_index.get(links.find(int(model.site_bodyid[s2])))
        if k1 is None or k2 is None or k1 == k2:
            continue
        (low, anchor), (high, attach) = sorted([(k1, s1), (k2, s2)])
        out.append(Cable(np.array(data.site_xpos[anchor]), np.array(data.site_xpos[attach]), high,
                         name=object_name(model, mujoco.mjtObj.mjOBJ_TENDON, t, "tendon"), anchor_link=low))
    return out


@dataclass(frozen=True)
class Imported:
    """What :func:`import_mujoco` found: the ``mechanism``, each body's mechanism link (``links``, bodies
    off the mechanism left out) and the ``tip`` body (the chain's end or the platform's)."""

    mechanism: Mechanism
    links: dict[int, str]
    tip: int


def mechanism_from_mujoco(model: mujoco.MjModel, data: mujoco.MjData | None = None, *,
                          platform: str | None = None, end_body: str | None = None,
                          name: str | None = None, close: bool = False,
                          base_body: str | None = None) -> Mechanism:
    """The mechanism of a MuJoCo model at the state of ``data`` (default: ``qpos0``), by the rules of the
    module docstring. ``platform`` / ``end_body`` / ``base_body``: body names (see the rules); ``name``:
    the mechanism's name (default: the model's). Runs ``mj_kinematics`` on ``data``. A connect or weld not
    assembled at the state raises ``ValueError`` with its gap, unless ``close``: then ``data.qpos`` is
    first moved to the nearest assembled state (:func:`close_loops`)."""
    return import_mujoco(model, data, platform=platform, end_body=end_body, name=name, close=close,
                         base_body=base_body).mechanism


def import_mujoco(model: mujoco.MjModel, data: mujoco.MjData | None = None, *, platform: str | None = None,
                  end_body: str | None = None, name: str | None = None, close: bool = False,
                  base_body: str | None = None) -> Imported:
    """:func:`mechanism_from_mujoco` with the body -> mechanism link map and the tip body."""
    where, data, links, edges, couplings = graph_at(model, data, close)
    base = links.find(0)

    def body_link(body: str, what: str) -> int:
        return links.find(_body_id(model, body, f"{where}: {what}"))

    adj: dict[int, list[tuple[int, bool, int]]] = {}
    for i, e in enumerate(edges):
        adj.setdefault(e.a, []).append((i, True, e.b))
        adj.setdefault(e.b, []).append((i, False, e.a))
    nodes = {e.a for e in edges} | {e.b for e in edges} | {base}
    n_cycles = len(edges) - len(nodes) + _components(adj, nodes)
    mname = model_name(model) if name is None else name
    end = body_link(end_body, "end_body") if end_body is not None else None
    if n_cycles == 0:
        if platform is not None:
            raise ValueError(f"{where}: platform: the model has no closed loop (a chain has no platform)")
        start = body_link(base_body, "base") if base_body is not None else base
        if end is None:
            end = _only_leaf(model, links, adj, start, where)
        if end == start:
            raise ValueError(f"{where}: end_body {end_body!r} is on the base; a chain needs at least one "
                             "joint")
        chain = _chain_from(adj, start, set(), end, where)
        joints: list[Joint] = []
        link_index = {start: 0}
        for ei, fwd, nxt in chain:
            joints.extend(_edge_joints(edges, ei, fwd))
            link_index[nxt] = len(joints)
        mech = _coupled(Mechanism.serial(joints, cables=_cables(model, data, links, link_index), name=mname),
                        couplings)
        names = mech.link_names
        bodies = {b: names[link_index[links.find(b)]] for b in range(model.nbody)
                  if links.find(b) in link_index}
        return Imported(mech, bodies, _named_body(model, links, end, end_body))
    if base_body is not None:
        raise ValueError(f"{where}: base: a model with closed loops is analysed from the world")
    if platform is not None:
        plat = body_link(platform, "platform")
    else:
        plat = _choose_platform(model, data, links, edges, base)
    if plat == base:
        raise ValueError(f"{where}: platform: the platform cannot be the world (or a body fixed to it)")
    paths = _paths(adj, base, plat, where)
    if not paths:
        raise ValueError(f"{where}: platform: no path of joints from the world to the platform")
    groups = Links(len(paths))
    owner: dict[int, int] = {}
    for i, p in enumerate(paths):
        for _, _, n in p[:-1]:
            if n in owner:
                groups.union(owner[n], i)
            else:
                owner[n] = i
    legs: dict[int, list[list[tuple[int, bool, int]]]] = {}
    for i, p in enumerate(paths):
        legs.setdefault(groups.find(i), []).append(p)
    built = [_leg(edges, ps, base, where) for _, ps in sorted(legs.items())]
    on_legs = {n for p in paths for _, _, n in p} | {base}
    blocked = on_legs - {plat}
    carried_steps = _chain_from(adj, plat, blocked, end, where) if end != plat else []
    carried = [j for e, fwd, _ in carried_steps for j in _edge_joints(edges, e, fwd)]
    mech = _coupled(Mechanism.parallel(built, carried=carried, name=mname), couplings)
    last = carried_steps[-1][2] if carried_steps else plat
    ends = {base: "base", plat: "platform"}
    if carried_steps:
        ends[last] = mech.link_names[-1]
    bodies = {b: ends[links.find(b)] for b in range(model.nbody) if links.find(b) in ends}
    return Imported(mech, bodies, _named_body(model, links, last, end_body if carried_steps else platform))


def _body_id(model: mujoco.MjModel, body: str, what: str) -> int:
    """The id of the body named ``body`` (an unnamed body by ``body<id>``, as messages name it)."""
    bid = int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body))
    if bid < 0 and body.startswith("body") and body[4:].isdigit():
        k = int(body[4:])
        if 0 < k < model.nbody and not mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, k):
            bid = k
    if bid < 0:
        raise ValueError(f"{what}: no body named {body!r}")
    return bid


def _named_body(model: mujoco.MjModel, links: Links, link: int, given: str | None) -> int:
    """The body that names ``link``: the given body name, else the link's last body (a leaf, say)."""
    if given is not None:
        return _body_id(model, given, "end_body")
    return max(b for b in range(model.nbody) if links.find(b) == link)


def _only_leaf(model: mujoco.MjModel, links: Links, adj: dict[int, list[tuple[int, bool, int]]], start: int,
               where: str) -> int:
    """The one link at the end of the tree seen from ``start``; several are a ``ValueError`` naming them."""
    order, seen, kids = [start], {start}, {start: 0}
    for n in order:
        for _, _, nxt in adj.get(n, []):
            if nxt not in seen:
                seen.add(nxt)
                kids[n] += 1
                kids[nxt] = 0
                order.append(nxt)
    leaves = [n for n in order if kids[n] == 0 and n != start]
    if len(leaves) == 1:
        return leaves[0]
    if not leaves:
        raise ValueError(f"{where}: the model has no moving joint")
    names = [object_name(model, mujoco.mjtObj.mjOBJ_BODY, _named_body(model, links, n, None), "body")
             for n in leaves]
    raise ValueError(f"{where}: the tree has {len(leaves)} tips; pick one with end_body= (--tip/--end-body): "
                     f"{', '.join(names)}")


def _coupled(mech: Mechanism, couplings: list[Coupling]) -> Mechanism:
    """``mech`` with the couplings of its joints (one with a joint off the mechanism constrains nothing
    of it: that joint's rate takes the coupling up; one across legs is a
    :class:`storm_core.io.NotAMechanismError`, :func:`storm_core.io.coupled_mechanism`)."""
    names = {c.name for c in mech.coordinates}
    return coupled_mechanism(mech, [c for c in couplings if all(n in names for n, _ in c.terms)])


def _components(adj: dict[int, list[tuple[int, bool, int]]], nodes: set[int]) -> int:
    seen: set[int] = set()
    count = 0
    for n in nodes:
        if n in seen:
            continue
        count += 1
        stack = [n]
        seen.add(n)
        while stack:
            k = stack.pop()
            for _, _, m in adj.get(k, []):
                if m not in seen:
                    seen.add(m)
                    stack.append(m)
    return count


def mechanism_from_file(path: str | os.PathLike[str], *, keyframe: int | str | None = None,
                        qpos: Sequence[float] | None = None, platform: str | None = None,
                        end_body: str | None = None, close: bool = False,
                        package_paths: Iterable[str | os.PathLike[str]] = (),
                        allow_outside: bool = False) -> Mechanism:
    """:func:`mechanism_from_mujoco` of an MJCF or URDF file, at ``qpos0``, a keyframe (index or name)
    or ``qpos`` (that state is ``q = 0``: a sweep of poses is better served by one :func:`storm_sim.load`
    and ``model.q(...)`` / ``model.keyframe(...)``). A file MuJoCo cannot compile raises ``ValueError``
    naming it; so does an MJCF file that names a file outside the model
    (:func:`storm_sim.model._mjcf_file.compile_mjcf`: ``package_paths``, ``allow_outside``)."""
    from storm_sim.model._mjcf_file import compile_mjcf

    p = os.fspath(path)
    model = compile_mjcf(p, package_paths=package_paths, allow_outside=allow_outside)
    data = mujoco.MjData(model)
    if keyframe is not None:
        if isinstance(keyframe, int):
            kid = keyframe
        else:
            kid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, keyframe)
        if not 0 <= kid < model.nkey:
            raise ValueError(f"{p}: keyframe: no keyframe {keyframe!r} (the model has {model.nkey})")
        mujoco.mj_resetDataKeyframe(model, data, kid)
    if qpos is not None:
        arr = np.asarray(qpos, dtype=float)
        if arr.shape != (model.nq,):
            raise ValueError(f"{p}: qpos: expected {model.nq} numbers, got shape {arr.shape}")
        data.qpos[:] = arr
    try:
        return mechanism_from_mujoco(model, data, platform=platform, end_body=end_body, close=close)
    except ValueError as exc:
        raise _same_kind(exc, element_line(p, str(exc))) from None


def _same_kind(exc: ValueError, message: str) -> ValueError:
    """A ``ValueError`` of ``exc``'s kind (a :class:`storm_core.io.NotAMechanismError` stays one)."""
    return NotAMechanismError(message) if isinstance(exc, NotAMechanismError) else ValueError(message)


def element_line(path: str, message: str) -> str:
    """``message`` (naming ``equality 'NAME'``) led by ``path:line`` of that element of the MJCF file, when
    the file itself (not an include) holds it; else ``message`` unchanged."""
    import re

    found = re.search(r"equality '([^']+)'", message)
    if not found:
        return message
    try:
        with open(path, "rb") as f:
            root = parse_xml(f.read(), path)
    except (OSError, ValueError):
        return message
    for el in root.iterfind("equality/*"):
        if el.get("name") == found.group(1):
            return f"{path}:{el.sourceline}: <{el.tag}>: {message}"
    return message


__all__ = ["Imported", "close_loops", "graph_from_mujoco", "import_mujoco", "loop_gaps",
           "mechanism_from_file", "mechanism_from_mujoco", "model_name"]
