"""General graphs of bodies and joints: mobility and relative twist systems (Davies' method).

A :class:`JointGraph` holds bodies (``bodies[0]`` is the ground) and joints, each from a parent body
to a child body, in world coordinates at the reference configuration ``q = 0``, and joint-rate
:class:`~storm_core.Coupling` rows. It need not be a chain, a loop through the ground or legs to one
platform: four-bar knees inside the legs of a walking robot, loops between two links of a tree,
a gripper whose fingers mimic each other are all graphs.

The analysis (Davies' method over independent loops; Davies, "Kirchhoff's circulation law applied
to multi-loop kinematic chains", Mech. Mach. Theory 16, 1981):

1. a spanning tree of the joints by breadth-first search from the ground (a tree joint met from its
   child is inverted, :meth:`Joint.inverse`, so every coordinate keeps its meaning); every other
   joint closes one fundamental cycle (together: a cycle basis of the graph);
2. for each closing joint ``c`` from body ``a`` to body ``b``, the twists around its cycle sum to
   zero: ``Σ_{path a} ξ_i q̇_i + ξ_c q̇_c − Σ_{path b} ξ_i q̇_i = 0`` (6 rows; the steps the two tree
   paths share cancel); with the coupling rows these form the loop constraint matrix ``A (6 P + r,
   nq)``;
3. the joint rates allowed are the null space ``N`` of ``A``: the mobility is its dimension;
4. the twist of body ``B`` relative to body ``A`` is ``(J_B − J_A) N``, ``J_X`` holding the screws of
   the tree path to ``X``; its order is the relative DOF.

Rank decisions are taken on the normalized coordinates of :mod:`storm_core.screws._rank` (one centre and
length scale for the whole graph); each reports its margin. A loop that is not assembled at ``q`` is
refused with its gap (distance and angle), or closed first with ``close=True`` (Gauss-Newton on the
loop residual, :func:`storm_core.mechanism._closure.solve_closure`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import numpy.typing as npt

from storm_core._tolerances import CLOSE_SOLVE_TOL, CLOSURE_TOL
from storm_core._validate import FloatArray, as_float_array, check_tolerance
from storm_core.mechanism._closure import solve_closure
from storm_core.mechanism._joint import Joint
from storm_core.mechanism._kinematics import Program
from storm_core.mechanism._parts import Coupling, LoopGap
from storm_core.screws._describe import ScrewDescription, describe_system
from storm_core.screws._rank import (
    DEFAULT_RTOL,
    RankDecision,
    from_normalized,
    margin_values,
    normalization,
    to_normalized,
)

#: Largest loop gap (metres / radians) counted as assembled.
GAP_TOL = CLOSURE_TOL


@dataclass(frozen=True)
class GraphEdge:
    """A joint of a :class:`JointGraph` from body ``parent`` to body ``child``; ``where`` names its file
    element (for messages)."""

    joint: Joint
    parent: str
    child: str
    where: str = ""


@dataclass(frozen=True)
class JointGraph:
    """Bodies and joints (any graph), with joint-rate couplings; ``precision``: the relative precision of
    the data (the floor of the rank tolerance, as :attr:`Mechanism.precision`). Build with :meth:`of`."""

    bodies: tuple[str, ...]
    edges: tuple[GraphEdge, ...]
    couplings: tuple[Coupling, ...] = ()
    name: str = ""
    precision: float = 0.0

    @classmethod
    def of(cls, bodies: Sequence[str], edges: Sequence[GraphEdge | tuple[Joint, str, str]],
           couplings: Sequence[Coupling] = (), name: str = "", precision: float = 0.0) -> JointGraph:
        """``JointGraph.of(["ground", "a", ...], [(joint, "ground", "a"), ...])`` (ground first)."""
        es = tuple(e if isinstance(e, GraphEdge) else GraphEdge(*e) for e in edges)
        return cls(tuple(bodies), es, tuple(couplings), name, precision)

    def __post_init__(self) -> None:
        label = f"graph {self.name!r}" if self.name else "graph"
        if not self.bodies:
            raise ValueError(f"{label}: a graph needs at least the ground body")
        if len(set(self.bodies)) != len(self.bodies):
            raise ValueError(f"{label}: body names must be unique")
        known = set(self.bodies)
        names: set[str] = set()
        for e in self.edges:
            at = e.where or f"{label}: joint {e.joint.name!r}"
            if not e.joint.name or e.joint.name in names:
                raise ValueError(f"{at}: every joint needs a unique name")
            names.add(e.joint.name)
            for end in (e.parent, e.child):
                if end not in known:
                    raise ValueError(f"{at}: names body {end!r}, which is not a body of the graph")
            if e.parent == e.child:
                raise ValueError(f"{at}: the joint joins body {e.parent!r} to itself")
        coords = {c for c, _ in self._coordinates}
        for c in self.couplings:
            for n, _ in c.terms:
                if n not in coords:
                    raise ValueError(f"{c.where or label}: no coordinate named {n!r}")
        if self._unreached:
            raise ValueError(f"{label}: body {self._unreached[0]!r} is not connected to the ground "
                             f"{self.bodies[0]!r} by joints")

    # ---- structure -------------------------------------------------------------------------------
    @cached_property
    def _coordinates(self) -> tuple[tuple[str, int], ...]:
        """(name, edge index) of every coordinate, joint by joint in edge order."""
        out: list[tuple[str, int]] = []
        for i, e in enumerate(self.edges):
            j = e.joint
            out.extend((j.name if j.dof == 1 else f"{j.name}[{f}]", i) for f in range(j.dof))
        return tuple(out)

    @property
    def coordinates(self) -> tuple[str, ...]:
        """Coordinate names (joint name, plus ``[i]`` for multi-DOF joints), in edge order."""
        return tuple(n for n, _ in self._coordinates)

    @property
    def nq(self) -> int:
        """Number of coordinates."""
        return len(self._coordinates)

    @cached_property
    def _tree(self) -> tuple[list[tuple[int, bool]], list[int], dict[str, int]]:
        """Spanning tree by BFS from the ground: tree edges in order (edge, forward), closing edges, and
        the depth order of the bodies reached."""
        ground = self.bodies[0]
        adj: dict[str, list[tuple[int, bool, str]]] = {b: [] for b in self.bodies}
        for i, e in enumerate(self.edges):
            adj[e.parent].append((i, True, e.child))
            adj[e.child].append((i, False, e.parent))
        reached = {ground: 0}
        tree: list[tuple[int, bool]] = []
        used: set[int] = set()
        queue = [ground]
        while queue:
            b = queue.pop(0)
            for i, fwd, nxt in adj[b]:
                if nxt not in reached:
                    reached[nxt] = len(reached)
                    tree.append((i, fwd))
                    used.add(i)
                    queue.append(nxt)
        closing = [i for i in range(len(self.edges)) if i not in used]
        return tree, closing, reached

    @property
    def _unreached(self) -> list[str]:
        return [b for b in self.bodies if b not in self._tree[2]]

    @property
    def n_loops(self) -> int:
        """Independent loops (the cycle basis: joints off the spanning tree)."""
        return len(self._tree[1])

    @cached_property
    def _compiled(self) -> tuple[Program, dict[str, int], list[int]]:
        """The kinematic program (tree steps, then each closing joint's steps with its closure), the
        step of each body (-1: ground) and the steps of the closing joints' ends."""
        offset = {}
        k = 0
        for i, e in enumerate(self.edges):
            offset[i] = k
            k += e.joint.dof
        screws: list[FloatArray] = []
        coord: list[int] = []
        parent: list[int] = []
        points: list[FloatArray] = []
        point_parent: list[int] = []
        body_step = {self.bodies[0]: -1}

        def add(i: int, forward: bool, par: int) -> int:
            e = self.edges[i]
            joint = e.joint if forward else e.joint.inverse()
            points.append(joint.point)
            point_parent.append(par)
            idx, rows = joint.elementary()
            for f, row in zip(idx, rows, strict=True):
                screws.append(row)
                coord.append(offset[i] + f)
                parent.append(par)
                par = len(coord) - 1
            return par

        tree, closing, _ = self._tree
        for i, fwd in tree:
            e = self.edges[i]
            start, end = (e.parent, e.child) if fwd else (e.child, e.parent)
            body_step[end] = add(i, fwd, body_step[start])
        closures: list[tuple[int, int]] = []
        for i in closing:
            e = self.edges[i]
            closures.append((add(i, True, body_step[e.parent]), body_step[e.child]))
        prog = Program.build(np.array(screws).reshape(-1, 6), coord, parent, closures, self.nq,
                             np.array(points).reshape(-1, 3), point_parent)
        return prog, body_step, closing

    @property
    def program(self) -> Program:
        """The compiled kinematic program (see :mod:`storm_core.mechanism._kinematics`)."""
        return self._compiled[0]

    def configuration(self, values: dict[str, float] | None = None) -> FloatArray:
        """``(nq,)``: zeros, with ``values`` set by coordinate name."""
        q = np.zeros(self.nq)
        index = {n: i for i, n in enumerate(self.coordinates)}
        for n, v in (values or {}).items():
            if n not in index:
                raise ValueError(f"q: no coordinate named {n!r} (coordinates: {', '.join(index)})")
            q[index[n]] = float(v)
        return q

    def gaps(self, q: npt.ArrayLike | None = None) -> tuple[LoopGap, ...]:
        """Per closing joint, the gap between the two sides of its loop at ``q``."""
        prog, _, closing = self._compiled
        g = prog.poses(self._q(q))
        k = prog.n_steps
        angles = np.linalg.norm(prog.residual(g)[:, :3], axis=1) if closing else np.zeros(0)
        out = []
        for p, (a, b) in enumerate(prog.closures):
            e = self.edges[closing[p]]
            point = e.joint.point  # the joint's point as carried by either side of the loop
            ia, ib = (k if a < 0 else int(a)), (k if b < 0 else int(b))
            pa, pb = g.rot[ia] @ point + g.pos[ia], g.rot[ib] @ point + g.pos[ib]
            out.append(LoopGap(e.joint.name, e.where, float(np.linalg.norm(pa - pb)), float(angles[p])))
        return tuple(out)

    def _q(self, q: npt.ArrayLike | None) -> FloatArray:
        if q is None:
            return np.zeros(self.nq)
        arr = as_float_array(q, "q")
        if arr.shape != (self.nq,):
            raise ValueError(f"q: expected {self.nq} coordinates ({', '.join(self.coordinates)}), "
                             f"got shape {arr.shape}")
        return arr

    def body_jacobians(self, q: FloatArray) -> tuple[FloatArray, dict[str, FloatArray]]:
        """The loop constraint matrix ``(6 P + r, nq)`` at ``q`` and, per body, ``J (6, nq)`` (the screws of
        its tree path: its twist is ``J q̇``)."""
        prog, body_step, _ = self._compiled
        s = prog.screws_at(prog.poses(q))
        k = prog.n_steps
        anc = np.zeros((k + 1, k))
        par = prog.parent
        for i in range(k):
            if par[i] >= 0:
                anc[i] = anc[par[i]]
            anc[i, i] = 1.0
        onehot = np.zeros((k, self.nq))
        onehot[np.arange(k), prog.coord] = 1.0

        def jac(step: int) -> FloatArray:
            out: FloatArray = np.einsum("k,kd,kq->dq", anc[k if step < 0 else step], s, onehot)
            return out

        rows = [jac(int(a)) - jac(int(b)) for a, b in prog.closures]
        index = {n: i for i, n in enumerate(self.coordinates)}
        for c in self.couplings:
            r = np.zeros((1, self.nq))
            for n, v in c.terms:
                r[0, index[n]] = v
            rows.append(r)
        a_mat = np.concatenate(rows) if rows else np.zeros((0, self.nq))
        return a_mat, {b: jac(st) for b, st in body_step.items()}


@dataclass(frozen=True)
class GraphAnalysis:
    """The analysis of a :class:`JointGraph` at ``q`` (see :func:`analyze_graph`).

    ``mobility``: dimension of the joint rates the loops and couplings allow; ``dof``, ``rotations``,
    ``motion_type``: of the twist system of ``body`` relative to ``relative_to``; ``twist_rows
    (dof, 6)``: a basis of it; ``mobility_decision`` / ``decision``: the two rank decisions with their
    margins; ``gaps``: each loop's gap at the pose given (before closing, when ``closed``).
    """

    graph: JointGraph
    q: FloatArray
    tol: float
    nq: int
    n_loops: int
    loop_constraints: int
    mobility: int
    mobility_decision: RankDecision
    body: str
    relative_to: str
    dof: int
    rotations: int
    motion_type: str
    decision: RankDecision
    twist_rows: FloatArray
    rates: FloatArray
    gaps: tuple[LoopGap, ...]
    closed: bool

    @cached_property
    def twist_descriptions(self) -> tuple[ScrewDescription, ...]:
        """The relative twists in words and numbers."""
        pts = self.graph.program.points
        ref = pts.mean(axis=0) if pts.size else np.zeros(3)
        return describe_system(self.twist_rows, "twist", ref)

    def to_dict(self) -> dict[str, object]:
        """The results as plain JSON-ready values."""
        def decision(d: RankDecision) -> dict[str, object]:
            return {"rank": d.rank, "tol": d.tol, "smallest_kept": _finite(d.smallest_kept),
                    "largest_dropped": d.largest_dropped}

        return {
            "name": self.graph.name, "bodies": len(self.graph.bodies), "joints": len(self.graph.edges),
            "coordinates": self.nq, "loops": self.n_loops, "couplings": len(self.graph.couplings),
            "mobility": self.mobility, "mobility_decision": decision(self.mobility_decision),
            "body": self.body, "relative_to": self.relative_to, "dof": self.dof,
            "motion_type": self.motion_type, "decision": decision(self.decision),
            "twists": [d.text for d in self.twist_descriptions],
            "gaps": [{"joint": gp.joint, "distance": gp.distance, "angle": gp.angle} for gp in self.gaps],
            "closed": self.closed, "q": [float(x) for x in self.q],
        }

    def report(self) -> str:
        """A readable text report."""
        g = self.graph
        lines = [
            f"graph {g.name!r}: {len(g.bodies)} bodies, {len(g.edges)} joints, {self.nq} coordinates, "
            f"{self.n_loops} independent loop(s), {len(g.couplings)} coupling(s)",
            f"mobility {self.mobility} (rank of the loop constraints {self.loop_constraints}; "
            f"{self.mobility_decision})",
            f"{self.body} relative to {self.relative_to}: DOF {self.dof} ({self.motion_type}); "
            f"{self.decision}",
        ]
        lines.extend(f"  {d.text}" for d in self.twist_descriptions)
        for gap in self.gaps:
            lines.append(("closed from " if self.closed else "") + str(gap))
        return "\n".join(lines)


def _rank(m: FloatArray, tol: float, floor: float = 0.0) -> tuple[int, float, float, FloatArray]:
    """Rank of ``m``: singular values above ``tol · max(σ_max, floor)`` (``floor``: the scale of a
    non-degenerate ``m``, so that an all-noise ``m`` has rank 0), the margins and ``vt`` of its SVD."""
    if m.size == 0:
        return 0, math.inf, 0.0, np.eye(m.shape[1])
    _, sv, vt = np.linalg.svd(m)
    top = max(float(sv[0]) if sv.size else 0.0, floor)
    rel = sv / top if top > 0.0 else np.zeros_like(sv)
    r = int(np.sum(rel > tol))
    kept, dropped = margin_values(rel[:r], rel[r:])
    return r, kept, dropped, vt


def analyze_graph(
    graph: JointGraph,
    q: npt.ArrayLike | None = None,
    *,
    body: str | None = None,
    relative_to: str | None = None,
    tol: float = DEFAULT_RTOL,
    close: bool = False,
) -> GraphAnalysis:
    """Mobility of ``graph`` at ``q`` (default: the reference) and the twist system of ``body`` (default:
    the last body) relative to ``relative_to`` (default: the ground), by the module's method. The rank
    tolerance is ``max(tol, graph.precision)``.

    A loop not assembled at ``q`` (gap above ``GAP_TOL``) raises a ``ValueError`` naming the joint and its
    gap, unless ``close``: then the loops are closed first (all coordinates free, nearest solution).
    """
    from storm_core.analysis._analysis import motion_type  # the analysis package builds on this one

    t = max(check_tolerance(tol), graph.precision)
    if graph.nq == 0:
        raise ValueError(f"graph {graph.name!r}: the model has no moving joint")
    qq = graph._q(q)
    for b, what in ((body, "body"), (relative_to, "relative_to")):
        if b is not None and b not in graph.bodies:
            raise ValueError(f"{what}: no body named {b!r} (bodies: {', '.join(graph.bodies)})")
    gaps = graph.gaps(qq)
    open_ = [gp for gp in gaps if max(gp.distance, gp.angle) > GAP_TOL]
    if open_ and not close:
        raise ValueError(f"{open_[0]} (not assembled at the given pose; close it first: close=True, "
                         "storm analyze --close)")
    if open_:  # hold the actuated coordinates (as Mechanism.close), unless that holds them all
        held = {f"{e.joint.name}[{f}]" if e.joint.dof > 1 else e.joint.name
                for e in graph.edges for f in range(e.joint.dof) if e.joint.actuated[f]}
        free = np.array([i for i, n in enumerate(graph.coordinates) if n not in held], np.int64)
        free = free if free.size else np.arange(graph.nq)
        res = solve_closure(graph.program, qq[None], free, CLOSE_SOLVE_TOL, 100)
        qq = res[0][0]
        if not bool(res[2][0]):
            raise ValueError(f"{open_[0]}: the loops cannot be closed from the given pose (error "
                             f"{float(res[1][0]):.3e} after closing)")
    a_mat, jac = graph.body_jacobians(qq)
    # normalized coordinates: one centre and length for the graph's screws (storm_core.screws._rank); each
    # coordinate scaled so that its normalized screw has unit norm (q̇ = y / w)
    prog = graph.program
    screws = prog.screws_at(prog.poses(qq))
    centre, length = normalization(screws) if screws.size else (np.zeros(3), np.ones(()))
    n_loop_rows = 6 * graph.n_loops

    def hat(m: FloatArray) -> FloatArray:  # (6 blocks, nq) -> normalized blocks
        blocks = m.reshape(-1, 6, m.shape[-1]).transpose(0, 2, 1)
        out: FloatArray = to_normalized(blocks, centre, length).transpose(0, 2, 1).reshape(m.shape)
        return out

    w = np.ones(graph.nq)
    if screws.size:
        w[prog.coord] = np.linalg.norm(to_normalized(screws, centre, length), axis=1)
    w = np.where(w > 0.0, w, 1.0)
    a_hat = np.concatenate([hat(a_mat[:n_loop_rows]) / w, _unit(a_mat[n_loop_rows:] / w)])
    r, kept, dropped, vt = _rank(a_hat, t)
    y = vt[r:].T  # (nq, mobility), orthonormal
    rates: FloatArray = y / w[:, None]
    mobility = graph.nq - r
    b = body if body is not None else graph.bodies[-1]
    a0 = relative_to if relative_to is not None else graph.bodies[0]
    rel_hat = (hat(jac[b] - jac[a0]) / w) @ y  # (6, mobility): each column at most sqrt(nq) long
    dof, k2, d2, vt2 = _rank(rel_hat.T, t, floor=1.0)
    # a basis of the twist system: the top right singular directions, mapped back to world
    basis = from_normalized(vt2[:dof], centre, np.asarray(length)) if dof else np.zeros((0, 6))
    trans_rank = _rank(np.concatenate([vt2[:dof], np.eye(6)[3:]]), t)[0] if dof else 3
    translations = dof + 3 - trans_rank
    return GraphAnalysis(
        graph, qq, t, graph.nq, graph.n_loops, r, mobility,
        RankDecision(r, t, kept, dropped, float(np.asarray(length)), "svd"),
        b, a0, dof, dof - translations, motion_type(translations, dof - translations),
        RankDecision(dof, t, k2, d2, float(np.asarray(length)), "svd"), basis, rates, gaps, bool(open_),
    )


def _finite(x: float) -> float | None:
    return x if math.isfinite(x) else None


def _unit(rows: FloatArray) -> FloatArray:
    n = np.linalg.norm(rows, axis=1, keepdims=True)
    out: FloatArray = rows / np.where(n > 0.0, n, 1.0)
    return out


__all__ = ["GAP_TOL", "GraphAnalysis", "GraphEdge", "JointGraph", "LoopGap", "analyze_graph"]
