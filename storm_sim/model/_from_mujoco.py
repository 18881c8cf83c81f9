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

from storm_core import Cable, Coupling, GraphEdge, Joint, JointGraph, LoopGap, Mechanism, SubLoop
from storm_core.mechanism._graph import GAP_TOL
from storm_sim.readouts._readouts import joint_screws

#: Two axes count as the same line direction when the sine of their angle is below this.
PARALLEL_SINE = 1e-9
#: Most simple world-platform paths enumerated before giving up (a guard against graphs that are
#: not series-parallel).
MAX_PATHS = 20000

_HINGE = int(mujoco.mjtJoint.mjJNT_HINGE)
_SLIDE = int(mujoco.mjtJoint.mjJNT_SLIDE)
_BALL = int(mujoco.mjtJoint.mjJNT_BALL)
_FREE = int(mujoco.mjtJoint.mjJNT_FREE)


def _name(model: mujoco.MjModel, obj: mujoco.mjtObj, i: int, prefix: str) -> str:
    return mujoco.mj_id2name(model, obj, i) or f"{prefix}{i}"


def model_name(model: mujoco.MjModel) -> str:
    """The ``<mujoco model="...">`` name (the first entry of ``model.names``)."""
    raw = bytes(model.names)
    return raw.split(b"\0", 1)[0].decode("utf-8", "replace")


@dataclass
class _Edge:
    """Joints between two links: ``a`` (the MuJoCo parent side) to ``b`` (the child side)."""

    a: int
    b: int
    joints: list[Joint]
    what: str
    body: int = -1  # the MuJoCo body the joints are in (-1: a connect)


class _Links:
    """Union-find over bodies: the rigid links."""

    def __init__(self, n: int) -> None:
        self.parent = list(range(n))

    def find(self, i: int) -> int:
        while self.parent[i] != i:
            self.parent[i] = self.parent[self.parent[i]]
            i = self.parent[i]
        return i

    def union(self, i: int, j: int) -> None:
        ri, rj = self.find(i), self.find(j)
        if ri != rj:
            # keep the world (body 0) and lower ids as representatives
            lo, hi = min(ri, rj), max(ri, rj)
            self.parent[hi] = lo


def _body_joints(model: mujoco.MjModel, data: mujoco.MjData, body: int, helical: dict[int, tuple[int, float]],
                 locked: set[int], actuated: set[int]) -> list[Joint]:
    """The storm joints of one body at the current state, in MuJoCo's joint order."""
    out: list[Joint] = []
    start, count = int(model.body_jntadr[body]), int(model.body_jntnum[body])
    partner_of = {s: h for h, (s, _) in helical.items()}
    for jid in range(start, start + count):
        if jid in locked or jid in partner_of:
            continue
        name = _name(model, mujoco.mjtObj.mjOBJ_JOINT, jid, "joint")
        jtype = int(model.jnt_type[jid])
        anchor = np.array(data.xanchor[jid])
        act = jid in actuated
        limits = None
        if bool(model.jnt_limited[jid]) and jtype in (_HINGE, _SLIDE):  # relative to the state's value
            at = float(data.qpos[int(model.jnt_qposadr[jid])])
            limits = tuple(float(x) - at for x in model.jnt_range[jid])
        screw = joint_screws(model, data, jid).twists
        if jtype == _HINGE:
            axis = screw[0, :3]
            if jid in helical:
                _, pitch = helical[jid]
                out.append(Joint.helical(anchor, axis, pitch, name=name, actuated=act, limits=limits))
            else:
                out.append(Joint.revolute(anchor, axis, name=name, actuated=act, limits=limits))
        elif jtype == _SLIDE:
            out.append(Joint.prismatic(screw[0, 3:], point=anchor, name=name, actuated=act, limits=limits))
        elif jtype == _BALL:
            out.append(Joint.spherical(anchor, name=name))
        else:  # free: translations along the world axes, then the rotations about the body origin
            origin = np.array(data.xpos[body])
            out.extend(Joint.prismatic(np.eye(3)[k], point=origin, name=f"{name}.{axis}")
                       for k, axis in enumerate("xyz"))
            out.append(Joint.spherical(origin, name=f"{name}.S"))
    return out


_Connect = tuple[int, int, np.ndarray, str]


def _equalities(model: mujoco.MjModel, data: mujoco.MjData, links: _Links, where: str
                ) -> tuple[dict[int, tuple[int, float]], set[int], list[_Connect], list[Coupling]]:
    """Read the active equalities: helical couplings (hinge -> (slide, pitch)), locked joints, connects
    (body1, body2, world anchor, name), joint-rate couplings (other joint equalities, fixed-tendon
    equalities); welds are merged into ``links``."""
    helical: dict[int, tuple[int, float]] = {}
    locked: set[int] = set()
    connects: list[_Connect] = []
    coupled: list[tuple[dict[int, float], str]] = []
    active = np.asarray(data.eq_active, bool)
    for i in range(model.neq):
        if not active[i]:
            continue
        etype = int(model.eq_type[i])
        ename = _name(model, mujoco.mjtObj.mjOBJ_EQUALITY, i, "equality")
        label = f"{where}: equality {ename!r}"
        o1, o2 = int(model.eq_obj1id[i]), int(model.eq_obj2id[i])
        sites = int(model.eq_objtype[i]) == int(mujoco.mjtObj.mjOBJ_SITE)
        if etype == int(mujoco.mjtEq.mjEQ_WELD):
            b1 = int(model.site_bodyid[o1]) if sites else o1
            b2 = int(model.site_bodyid[o2]) if sites else o2
            links.union(b1, b2)
        elif etype == int(mujoco.mjtEq.mjEQ_CONNECT):
            if sites:
                b1, b2 = int(model.site_bodyid[o1]), int(model.site_bodyid[o2])
                anchor = np.array(data.site_xpos[o1])
            else:
                b1, b2 = o1, o2
                anchor = data.xpos[b1] + data.xmat[b1].reshape(3, 3) @ model.eq_data[i, 0:3]
            connects.append((b1, b2, np.array(anchor), ename))
        elif etype == int(mujoco.mjtEq.mjEQ_JOINT):
            coef = np.array(model.eq_data[i, 0:5])
            if o2 < 0:
                locked.add(o1)
                continue
            if _helical(model, data, o1, o2, coef, helical):
                continue
            x = float(data.qpos[model.jnt_qposadr[o2]] - model.qpos0[model.jnt_qposadr[o2]])
            coupled.append(({o1: 1.0, o2: -_slope(coef, x)}, f"{label} (<joint>, polycoef)"))
        elif etype == int(mujoco.mjtEq.mjEQ_TENDON):
            coef = np.array(model.eq_data[i, 0:5])
            row = _fixed_tendon(model, o1, label)
            if o2 >= 0:
                other = _fixed_tendon(model, o2, label)
                x = sum(c * float(data.qpos[model.jnt_qposadr[j]]) for j, c in other.items())
                slope = _slope(coef, x - float(model.tendon_length0[o2]))
                for j, c in other.items():
                    row[j] = row.get(j, 0.0) - slope * c
            coupled.append((row, f"{label} (<tendon>)"))
        else:
            kind = mujoco.mjtEq(etype).name.removeprefix("mjEQ_").lower()
            raise ValueError(f"{label}: a {kind} equality is not supported (connect, weld, joint and "
                             "fixed-tendon equalities are)")
    couplings = []
    partners = {slide for slide, _ in helical.values()}
    for row, at in coupled:
        terms = tuple((_name(model, mujoco.mjtObj.mjOBJ_JOINT, j, "joint"), c) for j, c in row.items()
                      if j not in locked and c != 0.0)
        if partners & set(row):
            raise ValueError(f"{at}: couples the slide of a helical joint (not supported)")
        if terms:
            couplings.append(Coupling(terms, name=at.split("'")[1] if "'" in at else "", where=at))
    return helical, locked, connects, couplings


def loop_gaps(model: mujoco.MjModel, data: mujoco.MjData) -> list[LoopGap]:
    """The gap of every active connect and weld equality (the loop closures of the model) at the state of
    ``data``: distance (m) and, for a weld, angle (rad) between the two sides (MuJoCo's constraint
    violation; zero at ``qpos0``, where the compiler takes the closures as assembled)."""
    mujoco.mj_fwdPosition(model, data)
    n = int(data.nefc)
    kinds = {int(mujoco.mjtEq.mjEQ_CONNECT): "connect", int(mujoco.mjtEq.mjEQ_WELD): "weld"}
    rows: dict[int, list[int]] = {}
    for r in range(n):
        if int(data.efc_type[r]) == int(mujoco.mjtConstraint.mjCNSTR_EQUALITY):
            rows.setdefault(int(data.efc_id[r]), []).append(r)
    out = []
    for i, rs in rows.items():
        if int(model.eq_type[i]) not in kinds:
            continue
        pos = np.array(data.efc_pos[rs])
        name = _name(model, mujoco.mjtObj.mjOBJ_EQUALITY, i, "equality")
        at = f"equality {name!r} ({kinds[int(model.eq_type[i])]})"
        out.append(LoopGap(name, at, float(np.linalg.norm(pos[:3])), float(np.linalg.norm(pos[3:6]))))
    return out


def close_loops(model: mujoco.MjModel, data: mujoco.MjData, tol: float = 1e-12, max_iter: int = 50) -> float:
    """Move ``data.qpos`` to the nearest state where every active equality holds (Gauss-Newton on
    MuJoCo's equality rows: ``Δq = −J⁺ r``); returns the largest residual left."""
    err = 0.0
    for _ in range(max_iter):
        mujoco.mj_fwdPosition(model, data)
        rows = [r for r in range(int(data.nefc))
                if int(data.efc_type[r]) == int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)]
        if not rows:
            return 0.0
        jac = np.zeros((int(data.nefc), model.nv))
        if mujoco.mj_isSparse(model):
            mujoco.mju_sparse2dense(jac, data.efc_J, data.efc_J_rownnz, data.efc_J_rowadr, data.efc_J_colind)
        else:
            jac[:] = np.asarray(data.efc_J[: int(data.nefc) * model.nv]).reshape(-1, model.nv)
        r = np.array(data.efc_pos[rows])
        err = float(np.max(np.abs(r)))
        if err <= tol:
            break
        dq = -np.linalg.lstsq(jac[rows], r, rcond=None)[0]
        mujoco.mj_integratePos(model, data.qpos, dq, 1.0)
    mujoco.mj_kinematics(model, data)
    return err


def _assembled(model: mujoco.MjModel, data: mujoco.MjData, where: str, close: bool) -> None:
    """Refuse a state whose loop closures are open (naming the first and its gap), or close them."""
    open_ = [g for g in loop_gaps(model, data) if max(g.distance, g.angle) > GAP_TOL]
    if not open_:
        return
    if not close:
        raise ValueError(f"{where}: {open_[0]} (not assembled at this state; close it first: close=True, "
                         "storm analyze --close)")
    err = close_loops(model, data)
    if err > GAP_TOL:
        raise ValueError(f"{where}: {open_[0]}: the loops cannot be closed from this state (residual "
                         f"{err:.3e} after closing)")


def _slope(coef: np.ndarray, x: float) -> float:
    """``p'(x)`` of ``p(x) = a0 + a1 x + a2 x² + a3 x³ + a4 x⁴`` (MuJoCo's ``polycoef``)."""
    return float(coef[1] + 2 * coef[2] * x + 3 * coef[3] * x**2 + 4 * coef[4] * x**3)


def _helical(model: mujoco.MjModel, data: mujoco.MjData, o1: int, o2: int, coef: np.ndarray,
             helical: dict[int, tuple[int, float]]) -> bool:
    """A hinge and a slide of one body on one axis, linearly coupled: one helical joint (recorded)."""
    t1, t2 = int(model.jnt_type[o1]), int(model.jnt_type[o2])
    same_body = int(model.jnt_bodyid[o1]) == int(model.jnt_bodyid[o2])
    a1, a2 = np.array(data.xaxis[o1]), np.array(data.xaxis[o2])
    parallel = float(np.linalg.norm(np.cross(a1, a2))) < PARALLEL_SINE
    linear = bool(np.all(coef[2:] == 0.0)) and coef[1] != 0.0
    if not (same_body and parallel and linear and {t1, t2} == {_HINGE, _SLIDE}):
        return False
    sign = float(np.sign(a1 @ a2))
    if t1 == _SLIDE:  # slide = c · hinge
        hinge, slide, pitch = o2, o1, float(coef[1]) * sign
    else:  # hinge = c · slide  ->  slide = hinge / c
        hinge, slide, pitch = o1, o2, sign / float(coef[1])
    helical[hinge] = (slide, pitch)
    return True


def _fixed_tendon(model: mujoco.MjModel, t: int, label: str) -> dict[int, float]:
    """Joint -> coefficient of a fixed tendon (its length is ``Σ c_j q_j``)."""
    adr, num = int(model.tendon_adr[t]), int(model.tendon_num[t])
    out: dict[int, float] = {}
    for k in range(adr, adr + num):
        if int(model.wrap_type[k]) != int(mujoco.mjtWrap.mjWRAP_JOINT):
            tname = _name(model, mujoco.mjtObj.mjOBJ_TENDON, t, "tendon")
            raise ValueError(f"{label}: tendon {tname!r} is spatial; a tendon equality couples joints only "
                             "through fixed tendons")
        j = int(model.wrap_objid[k])
        out[j] = out.get(j, 0.0) + float(model.wrap_prm[k])
    return out


def _build_graph(model: mujoco.MjModel, data: mujoco.MjData, where: str
                 ) -> tuple[_Links, list[_Edge], list[Coupling]]:
    links = _Links(model.nbody)
    for b in range(1, model.nbody):
        if int(model.body_jntnum[b]) == 0:
            links.union(b, int(model.body_parentid[b]))
    helical, locked, connects, couplings = _equalities(model, data, links, where)
    actuated = {int(model.actuator_trnid[k, 0]) for k in range(model.nu)
                if int(model.actuator_trntype[k]) == int(mujoco.mjtTrn.mjTRN_JOINT)}
    edges: list[_Edge] = []
    for b in range(1, model.nbody):
        if int(model.body_jntnum[b]) == 0:
            continue
        a, c = links.find(int(model.body_parentid[b])), links.find(b)
        joints = _body_joints(model, data, b, helical, locked, actuated)
        if a == c or not joints:
            continue  # joints locked by a weld (or by joint equalities) do not move anything
        edges.append(_Edge(a, c, joints, f"body {_name(model, mujoco.mjtObj.mjOBJ_BODY, b, 'body')!r}", b))
    used = {j.name for e in edges for j in e.joints}
    for b1, b2, anchor, ename in connects:
        a, c = links.find(b1), links.find(b2)
        if a == c:
            continue
        name = ename if ename not in used else f"{ename}:S"
        used.add(name)
        edges.append(_Edge(a, c, [Joint.spherical(anchor, name=name)], f"connect {ename!r}"))
    return links, edges, couplings


def _depths(edges: list[_Edge], base: int) -> dict[int, int]:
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


def _choose_platform(model: mujoco.MjModel, data: mujoco.MjData, links: _Links, edges: list[_Edge],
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
                raise ValueError(f"{where}: more than {MAX_PATHS} paths from the world to the platform; the "
                                 "model is not a mechanism of legs and sub-loops")
            continue
        for e, fwd, nxt in adj.get(node, []):
            if nxt not in seen:
                stack.append((nxt, [*path, (e, fwd, nxt)], seen | {nxt}))
    out.sort(key=lambda p: [x[0] for x in p])
    return out


def _edge_joints(edges: list[_Edge], e: int, forward: bool) -> list[Joint]:
    js = edges[e].joints
    return list(js) if forward else [j.inverse() for j in reversed(js)]


def _leg(edges: list[_Edge], paths: list[list[tuple[int, bool, int]]], base: int, where: str
         ) -> list[Joint | SubLoop]:
    """One leg from its paths: joints where the paths agree, sub-loops where they differ."""
    nodes = [[base] + [x[2] for x in p] for p in paths]
    common = set.intersection(*(set(n) for n in nodes))
    order = [n for n in nodes[0] if n in common]
    for ns in nodes[1:]:
        if [n for n in ns if n in common] != order:
            raise ValueError(f"{where}: the paths of a leg pass its shared links in different orders")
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
                    raise ValueError(f"{where}: nested sub-loops (branches sharing links) are not supported")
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


def _cables(model: mujoco.MjModel, data: mujoco.MjData, links: _Links,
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
                         name=_name(model, mujoco.mjtObj.mjOBJ_TENDON, t, "tendon"), anchor_link=low))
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


def _graph_at(model: mujoco.MjModel, data: mujoco.MjData | None, close: bool
              ) -> tuple[str, mujoco.MjData, _Links, list[_Edge], list[Coupling]]:
    """The model's name for messages, the state (default ``qpos0``; kinematics run, loops checked or
    closed) and the graph of links, edges and couplings at it (shared by :func:`import_mujoco` and
    :func:`graph_from_mujoco`)."""
    where = f"model {model_name(model) or '(unnamed)'}"
    if data is None:
        data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    _assembled(model, data, where, close)
    links, edges, couplings = _build_graph(model, data, where)
    return where, data, links, edges, couplings


def import_mujoco(model: mujoco.MjModel, data: mujoco.MjData | None = None, *, platform: str | None = None,
                  end_body: str | None = None, name: str | None = None, close: bool = False,
                  base_body: str | None = None) -> Imported:
    """:func:`mechanism_from_mujoco` with the body -> mechanism link map and the tip body."""
    where, data, links, edges, couplings = _graph_at(model, data, close)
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
    groups = _Links(len(paths))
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


def _named_body(model: mujoco.MjModel, links: _Links, link: int, given: str | None) -> int:
    """The body that names ``link``: the given body name, else the link's last body (a leaf, say)."""
    if given is not None:
        return _body_id(model, given, "end_body")
    return max(b for b in range(model.nbody) if links.find(b) == link)


def _only_leaf(model: mujoco.MjModel, links: _Links, adj: dict[int, list[tuple[int, bool, int]]], start: int,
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
    names = [_name(model, mujoco.mjtObj.mjOBJ_BODY, _named_body(model, links, n, None), "body")
             for n in leaves]
    raise ValueError(f"{where}: the tree has {len(leaves)} tips; pick one with end_body= (--tip/--end-body): "
                     f"{', '.join(names)}")


def _coupled(mech: Mechanism, couplings: list[Coupling]) -> Mechanism:
    """``mech`` with the couplings of its joints (one with a joint off the mechanism constrains nothing
    of it: that joint's rate takes the coupling up)."""
    names = {c.name for c in mech.coordinates}
    mine = [c for c in couplings if all(n in names for n, _ in c.terms)]
    return mech.with_couplings(mine) if mine else mech


def graph_from_mujoco(model: mujoco.MjModel, data: mujoco.MjData | None = None, *,
                      close: bool = False) -> JointGraph:
    """The whole MuJoCo model at the state of ``data`` (default: ``qpos0``) as a
    :class:`storm_core.JointGraph`: links (rule 1; the world first), the joints of each body in order
    (a body with several joints gets intermediate bodies ``"<body>#<i>"``), connects as S joints, the
    joint-rate couplings of rule 2. For :func:`storm_core.analyze_graph`: the whole-body mobility, any
    body relative to any other, loops of any shape. Open loops: as :func:`mechanism_from_mujoco`."""
    where, data, links, edges, couplings = _graph_at(model, data, close)
    base = links.find(0)

    def body(i: int) -> str:
        return "world" if i == base else _name(model, mujoco.mjtObj.mjOBJ_BODY, i, "body")

    bodies = ["world"]
    out: list[GraphEdge] = []
    for e in edges:
        for n in (body(e.a), body(e.b)):
            if n not in bodies:
                bodies.append(n)
        chain = [body(e.a)] + [f"{body(e.b)}#{k + 1}" for k in range(len(e.joints) - 1)] + [body(e.b)]
        bodies.extend(chain[1:-1])
        out.extend(GraphEdge(j, chain[k], chain[k + 1], f"{where}: {e.what}") for k, j in enumerate(e.joints))
    return JointGraph(tuple(bodies), tuple(out), tuple(couplings), model_name(model))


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
        raise ValueError(element_line(p, str(exc))) from None


def element_line(path: str, message: str) -> str:
    """``message`` (naming ``equality 'NAME'``) led by ``path:line`` of that element of the MJCF file, when
    the file itself (not an include) holds it; else ``message`` unchanged."""
    import re

    from storm_core.io._xml import parse_xml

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
