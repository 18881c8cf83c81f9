"""A mechanism compiled for the analysis: its kinematic :class:`Program` (the product of exponentials,
STORM eq. 4, step by step), the link names, and per leg the step indices of its joints and sub-loops
(:class:`LegPlan`), the gathers that stack its screw systems (:class:`GatherPlan`) and the rows of its
joint-rate couplings (:class:`LegMix`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from storm_core._validate import FloatArray, IntArray
from storm_core.mechanism._joint import Joint
from storm_core.mechanism._kinematics import Program
from storm_core.mechanism._parts import Coordinate, Coupling, Leg, SubLoop
from storm_core.mechanism._poses import reference_point


@dataclass(frozen=True)
class LegPlan:
    """Step indices of one leg for the analysis: ``joints`` (steps of the joints directly in the
    leg), ``subloops`` (per sub-loop, per branch, the branch's steps); actuated flags alike."""

    joints: tuple[int, ...]
    joints_actuated: tuple[bool, ...]
    subloops: tuple[tuple[tuple[int, ...], ...], ...]
    subloops_actuated: tuple[tuple[tuple[bool, ...], ...], ...]
    end: int
    joint_ids: tuple[int, ...] = ()


@dataclass(frozen=True)
class GatherPlan:
    """Index arrays that stack the analysis' screw systems in one gather each (see ``_analysis._run``).

    With ``K`` steps, ``ext0 = [screws (K) | zero row]``: ``branches (2 nb, kb)`` picks the free then
    the locked (unactuated) screws of every sub-loop branch; ``subs (2 S, 6 mb)`` picks, from the
    branch reciprocals ``(2 nb · 6 rows | zero row)``, those of each sub-loop (free, locked, ...);
    with ``ext1 = [screws | zero row | sub-loop twists (2 S · 6 rows)]``, ``legs (2 L, kl)`` picks the
    free then the locked generators of every leg. ``branch_len (nb,)``, ``branch_leg (nb, L)``,
    ``sub_leg (S, L)``, ``leg_joints (L,)`` count freedoms for the idle motions.
    """

    branches: IntArray
    subs: IntArray
    legs: IntArray
    branch_len: IntArray
    branch_leg: IntArray
    sub_leg: IntArray
    leg_joints: IntArray
    mix: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))


@dataclass(frozen=True)
class LegMix:
    """The couplings of one leg: ``steps`` (the coupled steps, replaced in the leg's twist system by
    the rows ``free @ screws``; with the actuators locked ``locked @ screws``: bases of the coupled
    rates allowed, ``(a, K)`` and ``(b, K)``) and ``rank`` (freedoms removed)."""

    steps: tuple[int, ...]
    free: FloatArray
    locked: FloatArray
    rank: int


def _null_rows(a: FloatArray) -> FloatArray:
    """An orthonormal basis ``(k, n)`` (rows) of the null space of ``a (m, n)`` (exact coefficients:
    relative tolerance 1e-12)."""
    if a.shape[0] == 0:
        return np.eye(a.shape[1])
    _, sv, vt = np.linalg.svd(a)
    rank = int(np.sum(sv > 1e-12 * max(float(sv[0]), 1e-300)))
    out: FloatArray = vt[rank:]
    return out


def build_leg_mixes(coordinates: Sequence[Coordinate], couplings: Sequence[Coupling],
                    plans: tuple[LegPlan, ...], program: Program) -> tuple[LegMix, ...]:
    """Per leg, the :class:`LegMix` of the ``couplings`` on its joints (none: empty)."""
    k = program.n_steps
    step_of = {int(c): s for s, c in enumerate(program.coord)}
    index = {c.name: i for i, c in enumerate(coordinates)}
    out = []
    for plan in plans:
        mine = set(plan.joints)
        rows = [c for c in couplings if step_of[index[c.terms[0][0]]] in mine]
        steps = sorted({step_of[index[n]] for c in rows for n, _ in c.terms})
        if not rows:
            out.append(LegMix((), np.zeros((0, k)), np.zeros((0, k)), 0))
            continue
        col = {s: i for i, s in enumerate(steps)}
        a = np.zeros((len(rows), len(steps)))
        for r, c in enumerate(rows):
            for n, v in c.terms:
                a[r, col[step_of[index[n]]]] = v
        act = dict(zip(plan.joints, plan.joints_actuated, strict=True))
        lock = np.eye(len(steps))[[i for i, s in enumerate(steps) if act[s]]]
        free, locked = _null_rows(a), _null_rows(np.concatenate([a, lock]))
        wide = [np.zeros((x.shape[0], k)) for x in (free, locked)]
        for w, x in zip(wide, (free, locked), strict=True):
            w[:, steps] = x
        out.append(LegMix(tuple(steps), wide[0], wide[1], len(steps) - free.shape[0]))
    return tuple(out)


def build_gather_plan(plans: tuple[LegPlan, ...], n_steps: int, mixes: tuple[LegMix, ...] = ()) -> GatherPlan:
    zero = n_steps
    free_b: list[list[int]] = []
    locked_b: list[list[int]] = []
    b_leg: list[int] = []
    s_leg: list[int] = []
    s_branches: list[list[int]] = []
    for li, plan in enumerate(plans):
        for branches, acts in zip(plan.subloops, plan.subloops_actuated, strict=True):
            s_leg.append(li)
            s_branches.append([])
            for steps, act in zip(branches, acts, strict=True):
                s_branches[-1].append(len(free_b))
                free_b.append(list(steps))
                locked_b.append([st for st, a in zip(steps, act, strict=True) if not a])
                b_leg.append(li)
    nb, ns, nl = len(free_b), len(s_leg), len(plans)

    def pad(rows: list[list[int]], fill: int) -> IntArray:
        width = max([len(r) for r in rows] + [1])
        return np.array([r + [fill] * (width - len(r)) for r in rows], np.int64).reshape(len(rows), width)

    branch_index = pad(free_b + locked_b, zero)
    bzero = 2 * nb * 6
    subs = pad(
        [[6 * b + j for b in br for j in range(6)] for br in s_branches]
        + [[6 * (nb + b) + j for b in br for j in range(6)] for br in s_branches],
        bzero,
    )
    # interleave: free and locked stack of sub-loop s at rows 2 s and 2 s + 1
    if ns:
        subs = subs[np.array([i for s in range(ns) for i in (s, ns + s)], np.int64)]
    first_sub = n_steps + 1
    first_mix = first_sub + 12 * ns
    free_l: list[list[int]] = []
    locked_l: list[list[int]] = []
    mix_rows: list[FloatArray] = []
    s_i = 0
    for li, plan in enumerate(plans):
        mx = mixes[li] if mixes else None
        coupled = set(mx.steps) if mx else set()
        fr = [st for st in plan.joints if st not in coupled]
        lo = [st for st, a in zip(plan.joints, plan.joints_actuated, strict=True)
              if not (a or st in coupled)]
        if mx is not None and mx.steps:  # the coupled steps: the allowed combinations of their screws
            e = first_mix + sum(x.shape[0] for x in mix_rows)
            fr.extend(range(e, e + mx.free.shape[0]))
            lo.extend(range(e + mx.free.shape[0], e + mx.free.shape[0] + mx.locked.shape[0]))
            mix_rows.extend([mx.free, mx.locked])
        for _ in plan.subloops:
            fr.extend(first_sub + 12 * s_i + j for j in range(6))
            lo.extend(first_sub + 12 * s_i + 6 + j for j in range(6))
            s_i += 1
        free_l.append(fr)
        locked_l.append(lo)
    legs = pad(free_l + locked_l, zero)
    branch_leg = np.zeros((nb, nl), np.int64)
    branch_leg[np.arange(nb), np.array(b_leg, np.int64)] = 1
    sub_leg = np.zeros((ns, nl), np.int64)
    sub_leg[np.arange(ns), np.array(s_leg, np.int64)] = 1
    return GatherPlan(
        branch_index,
        subs,
        legs,
        np.array([len(b) for b in free_b], np.int64),
        branch_leg,
        sub_leg,
        np.array([len(p.joints) - (mixes[i].rank if mixes else 0) for i, p in enumerate(plans)], np.int64),
        np.concatenate(mix_rows) if mix_rows else np.zeros((0, n_steps)),
    )


class Compiled(NamedTuple):
    """What :func:`compile_legs` returns: the ``program``, one :class:`LegPlan` per leg, the link names
    (base first), per link the step whose displacement moves it (``-1``: the base), and the step that
    moves the end effector (the platform, or the end of the carried chain)."""

    program: Program
    leg_plans: tuple[LegPlan, ...]
    link_names: tuple[str, ...]
    link_steps: tuple[int, ...]
    end_step: int


class _Compiler:
    """The steps of a mechanism in topological order (parents before children), in the frame of
    ``origin``: one elementary screw per joint freedom, its coordinate and parent step, one point per
    joint; the closures (step pairs ending on one body) and the links with the step that moves each."""

    def __init__(self, offsets: dict[str, int], origin: FloatArray, topology: str, loop_size: int) -> None:
        self.offsets, self.origin, self.topology, self.loop_size = offsets, origin, topology, loop_size
        self.at_origin = not origin.any()  # the world frame: every joint's screws as cached by the joint
        self.screws: list[FloatArray] = []  # per joint, its steps' screws (dof, 6)
        self.coord: list[int] = []
        self.parent: list[int] = []
        self.points: list[FloatArray] = []
        self.point_parent: list[int] = []
        self.closures: list[tuple[int, int]] = []
        self.link_names: list[str] = ["base"]
        self.link_steps: list[int] = [-1]

    def add(self, joint: Joint, par: int) -> tuple[int, list[int], list[bool]]:
        """Append the steps of ``joint`` after step ``par``: the last step, the steps, their actuation."""
        self.points.append(joint.point)  # in the frame of origin: all at once in compile_legs
        self.point_parent.append(par)
        idx, rows = joint.elementary() if self.at_origin else joint.elementary(self.origin)
        first = len(self.coord)
        steps = list(range(first, first + len(idx)))
        offset = self.offsets[joint.name]
        self.screws.append(rows)
        act = joint.actuated
        if len(idx) == 1:  # most joints: one step
            self.coord.append(offset)
            self.parent.append(par)
            return first, steps, [act[0]]
        self.coord.extend([offset + f for f in idx])
        self.parent.append(par)  # each step's parent is the step before it
        self.parent.extend(steps[:-1])
        return steps[-1], steps, [act[f] for f in idx]

    def link(self, name: str, step: int) -> None:
        self.link_names.append(name)
        self.link_steps.append(step)

    def subloop(self, leg: Leg, loop: SubLoop, start: int) -> tuple[int, tuple[tuple[int, ...], ...],
                                                                    tuple[tuple[bool, ...], ...]]:
        """The branches of ``loop`` from step ``start``: the end of the first branch (the link after the
        sub-loop), per branch its steps and their actuation; the other branches' ends close on it."""
        ends: list[int] = []
        steps: list[tuple[int, ...]] = []
        acts: list[tuple[bool, ...]] = []
        for bi, branch in enumerate(loop.branches):
            p = start
            st: list[int] = []
            ac: list[bool] = []
            for m, j in enumerate(branch):
                p, s, a = self.add(j, p)
                st.extend(s)
                ac.extend(a)
                if m < len(branch) - 1:
                    self.link(f"{leg.name}.{loop.name}.b{bi + 1}.link{m + 1}", p)
            ends.append(p)
            steps.append(tuple(st))
            acts.append(tuple(ac))
        self.closures.extend((b, ends[0]) for b in ends[1:])
        return ends[0], tuple(steps), tuple(acts)

    def leg(self, li: int, leg: Leg) -> LegPlan:
        """The steps of leg ``li`` from the base and the links between its elements."""
        par = -1
        first_joint = len(self.points)
        js: list[int] = []
        ja: list[bool] = []
        subs: list[tuple[tuple[int, ...], ...]] = []
        suba: list[tuple[tuple[bool, ...], ...]] = []
        n_el = len(leg.elements)
        for ei, e in enumerate(leg.elements):
            if isinstance(e, Joint):
                par, steps, acts = self.add(e, par)
                js.extend(steps)
                ja.extend(acts)
            else:
                par, branch_steps, branch_acts = self.subloop(leg, e, par)
                subs.append(branch_steps)
                suba.append(branch_acts)
            if ei < n_el - 1:
                if self.topology == "loop":
                    # leg1 passes links 1..k-1; leg2 (inverted) passes links n-1 down to k+1
                    self.link(f"link{ei + 1 if li == 0 else self.loop_size - 1 - ei}", par)
                else:
                    prefix = f"{leg.name}." if self.topology != "serial" else ""
                    self.link(f"{prefix}link{ei + 1}", par)
        return LegPlan(tuple(js), tuple(ja), tuple(subs), tuple(suba), par,
                       tuple(range(first_joint, len(self.points))))


def compile_legs(legs: Sequence[Leg], carried: Sequence[Joint], topology: str, loop_size: int,
                 offsets: dict[str, int], nq: int) -> Compiled:
    """Compile the ``legs`` (and the chain ``carried`` on the platform) of a mechanism of ``topology``:
    ``offsets`` maps each joint name to the index in ``q`` of its first coordinate, ``nq`` coordinates.
    The frame of the computation is the world translated to a point near the mechanism
    (:func:`~storm_core.mechanism._kinematics.reference_point`)."""
    joints = [j for leg in legs for j in leg.joints] + list(carried)
    origin = reference_point(np.array([j.point for j in joints]))
    c = _Compiler(offsets, origin, topology, loop_size)
    plans = tuple(c.leg(li, leg) for li, leg in enumerate(legs))
    ends = [plan.end for plan in plans]
    platform = f"link{len(legs[0].elements)}" if topology in ("serial", "loop") else "platform"
    c.link(platform, ends[0])
    if topology != "serial":
        c.closures.extend((e, ends[0]) for e in ends[1:])
    par = ends[0]
    for m, j in enumerate(carried):
        par, _, _ = c.add(j, par)
        c.link(f"carried.link{m + 1}", par)
    names, steps = c.link_names, c.link_steps
    if topology == "loop":  # reorder link names 0..n-1
        order = sorted(range(len(names)), key=lambda i: int(names[i][4:]) if i else -1)
        names, steps = [names[i] for i in order], [steps[i] for i in order]
    screws = np.concatenate(c.screws) if c.screws else np.zeros((0, 6))
    points = np.array(c.points).reshape(-1, 3) - origin
    program = Program.build(screws, c.coord, c.parent, c.closures, nq, points,
                            c.point_parent, origin)
    return Compiled(program, plans, tuple(names), tuple(steps), par)
