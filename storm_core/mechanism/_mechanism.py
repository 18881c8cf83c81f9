"""Mechanisms: legs of joints from a base to a platform (STORM Sec. II-A, II-E, III).

Topologies: a serial chain (one leg; its last link is the end effector), a parallel mechanism
(legs from the base to one platform), a single closed loop analysed as two legs to a chosen
link (Sec. III-A), legs holding closed sub-loops (the Delta's parallelograms), a hybrid (a
parallel mechanism carrying a serial chain on its platform, Sec. III-C, Fig. 7), and cables
on a serial chain (Sec. III-D, data only). Everything is given in world coordinates at the
reference configuration ``q = 0``; a configuration holds one coordinate per joint freedom, in
the order of :attr:`Mechanism.coordinates`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import cast

import numpy as np
import numpy.typing as npt

from storm_core._tolerances import CLOSE_SOLVE_TOL, CLOSED_TOL
from storm_core._validate import FloatArray, IntArray, as_float_array
from storm_core.mechanism._cable_methods import CableMethods
from storm_core.mechanism._closure import solve_closure
from storm_core.mechanism._compile import (
    Compiled,
    GatherPlan,
    LegMix,
    LegPlan,
    build_gather_plan,
    build_leg_mixes,
    compile_legs,
)
from storm_core.mechanism._joint import Joint
from storm_core.mechanism._kinematics import Program, closure_error
from storm_core.mechanism._parts import Cable, Closure, Coordinate, Coupling, Element, Leg, LoopGap, SubLoop
from storm_core.mechanism._poses import Poses

TOPOLOGIES: tuple[str, ...] = ("serial", "parallel", "loop", "hybrid")


def _as_leg(value: object, i: int) -> Leg:
    if isinstance(value, Leg):
        leg = value
    elif isinstance(value, (Joint, SubLoop)):
        raise ValueError(f"legs[{i}]: expected a sequence of joints, got a single {type(value).__name__}")
    else:
        try:
            leg = Leg(tuple(cast(Iterable[Element], value)))
        except TypeError:
            raise ValueError(
                f"legs[{i}]: expected a sequence of joints, got {type(value).__name__}"
            ) from None
    if not leg.elements:
        raise ValueError(f"legs[{i}]: a leg needs at least one joint")
    for j, e in enumerate(leg.elements):
        if not isinstance(e, (Joint, SubLoop)):
            raise ValueError(f"legs[{i}][{j}]: expected a Joint or a SubLoop, got {type(e).__name__}")
    return leg


@dataclass(frozen=True)
class Mechanism(CableMethods):
    """A mechanism: ``legs`` from the base to the platform, an optional serial chain ``carried`` by
    the platform (hybrid), ``cables`` (data), a ``topology`` tag and a ``name``.

    ``joint_order`` fixes the coordinate order by joint name (default: leg by leg, element by
    element, sub-loop branch by branch, then the carried chain). Joints without a name are named
    ``"<leg>.<kind><i>"``; names must be unique. Build with :meth:`serial`, :meth:`parallel`,
    :meth:`hybrid` or :meth:`loop`. ``couplings``: joint-rate :class:`Coupling` rows (each on the
    joints of one leg; :meth:`with_couplings`); ``precision``: the relative precision of the data (an
    imported file's rounded numbers, :func:`storm_core.screws._rank.written_precision`), the floor of every
    rank tolerance of its analysis.
    """

    legs: tuple[Leg, ...]
    topology: str = "parallel"
    carried: tuple[Joint, ...] = ()
    cables: tuple[Cable, ...] = ()
    name: str = ""
    joint_order: tuple[str, ...] = ()
    loop_size: int = 0
    couplings: tuple[Coupling, ...] = ()
    precision: float = 0.0

    def __post_init__(self) -> None:
        label = f"mechanism {self.name!r}" if self.name else "mechanism"
        if self.topology not in TOPOLOGIES:
            raise ValueError(
                f"{label}: topology: must be one of {', '.join(TOPOLOGIES)}, got {self.topology!r}"
            )
        legs = tuple(_as_leg(x, i) for i, x in enumerate(self.legs))
        if not legs:
            raise ValueError(f"{label}: legs: a mechanism needs at least one leg")
        if self.topology == "serial" and len(legs) != 1:
            raise ValueError(f"{label}: a serial chain has exactly one leg, got {len(legs)}")
        named: list[Leg] = []
        serial = self.topology == "serial"
        for i, leg in enumerate(legs):
            lname = leg.name or ("chain" if serial else f"leg{i + 1}")
            prefix = "" if serial else f"{lname}."
            count = 0
            elements: list[Element] = []
            for e_i, e in enumerate(leg.elements):
                if isinstance(e, Joint):
                    count += 1
                    elements.append(e if e.name else e.renamed(f"{prefix}{e.kind}{count}"))
                else:
                    sname = e.name or f"loop{e_i + 1}"
                    branches = tuple(
                        tuple(
                            j if j.name else j.renamed(f"{prefix}{sname}.b{b + 1}.{j.kind}{m + 1}")
                            for m, j in enumerate(br)
                        )
                        for b, br in enumerate(e.branches)
                    )
                    elements.append(SubLoop(branches, sname))
            named.append(Leg(tuple(elements), lname))
        carried = tuple(
            j if j.name else j.renamed(f"carried.{j.kind}{m + 1}") for m, j in enumerate(self.carried)
        )
        for m, j in enumerate(carried):
            if not isinstance(j, Joint):
                raise ValueError(f"{label}: carried[{m}]: expected a Joint, got {type(j).__name__}")
        object.__setattr__(self, "legs", tuple(named))
        object.__setattr__(self, "carried", carried)
        if carried and self.topology == "parallel":
            object.__setattr__(self, "topology", "hybrid")
        seen: set[str] = set()
        for j in self._leg_order_joints():
            if j.name in seen:
                raise ValueError(f"{label}: joint name {j.name!r} is used twice (names must be unique)")
            seen.add(j.name)
        order = tuple(self.joint_order)
        if order:
            if sorted(order) != sorted(seen):
                missing = sorted(seen - set(order))
                extra = sorted(set(order) - seen)
                raise ValueError(
                    f"{label}: joint_order: must list every joint once (missing {missing}, unknown {extra})"
                )
        object.__setattr__(self, "joint_order", order)
        cables = tuple(self.cables)
        for c_i, c in enumerate(cables):
            if not isinstance(c, Cable):
                raise ValueError(f"{label}: cables[{c_i}]: expected a Cable, got {type(c).__name__}")
            n_links = self.n_links  # compiles the mechanism: only with cables
            if not 1 <= c.link < n_links:
                raise ValueError(f"{label}: cables[{c_i}]: link {c.link} out of range 1..{n_links - 1}")
        object.__setattr__(self, "cables", cables)
        self._check_couplings(label)
        p = float(self.precision)
        if not 0.0 <= p < 1.0:
            raise ValueError(f"{label}: precision: must be in [0, 1), got {self.precision!r}")
        object.__setattr__(self, "precision", p)

    def _check_couplings(self, label: str) -> None:
        """Couplings name coordinates of joints that lie directly on one leg (the leg analysis replaces
        their screws by the combinations the coupling allows; a graph analysis takes any coupling)."""
        couplings = tuple(self.couplings)
        if not couplings:
            object.__setattr__(self, "couplings", couplings)
            return
        home: dict[str, int] = {}
        for li, leg in enumerate(self.legs):
            for e in leg.elements:
                for j in [e] if isinstance(e, Joint) else e.joints:
                    for f in range(j.dof):
                        home[j.name if j.dof == 1 else f"{j.name}[{f}]"] = li if isinstance(e, Joint) else -1
        for j in self.carried:
            for f in range(j.dof):
                home[j.name if j.dof == 1 else f"{j.name}[{f}]"] = -2
        for i, c in enumerate(couplings):
            if not isinstance(c, Coupling):
                raise ValueError(f"{label}: couplings[{i}]: expected a Coupling, got {type(c).__name__}")
            at = c.where or f"{label}: coupling {c.name or i}"
            for n, _ in c.terms:
                if n not in home:
                    raise ValueError(f"{at}: no coordinate named {n!r} (coordinates: {', '.join(home)})")
            legs = {home[n] for n, _ in c.terms}
            if legs & {-1, -2} or len(legs) > 1:
                raise ValueError(f"{at}: the coupling joins joints of different legs, a sub-loop or a "
                                 "carried chain; analyse the mechanism as a graph (storm_core.analyze_graph)")
        object.__setattr__(self, "couplings", couplings)

    def with_couplings(self, couplings: Sequence[Coupling]) -> Mechanism:
        """The same mechanism with the joint-rate ``couplings`` (each removes one freedom)."""
        return replace(self, couplings=tuple(couplings))

    # ---- constructors -------------------------------------------------------------------
    @classmethod
    def serial(cls, joints: Sequence[Joint], *, cables: Sequence[Cable] = (), name: str = "") -> Mechanism:
        """An open chain from the base: joint ``i`` (1-based) moves link ``i``; the last link is the tool."""
        if isinstance(joints, Joint):
            raise ValueError("joints: expected a sequence of joints, got a single Joint")
        if not list(joints):
            raise ValueError("joints: a serial chain needs at least one joint")
        return cls((Leg(tuple(joints), "chain"),), "serial", (), tuple(cables), name)

    @classmethod
    def parallel(
        cls,
        legs: Sequence[Sequence[Element] | Leg],
        *,
        carried: Sequence[Joint] = (),
        name: str = "",
        leg_names: Sequence[str] | None = None,
    ) -> Mechanism:
        """Legs from the base to one platform; each a sequence of joints and sub-loops (or a :class:`Leg`).
        With ``carried`` (a serial chain on the platform) the topology is "hybrid"."""
        built = [_as_leg(x, i) for i, x in enumerate(legs)]
        if leg_names is not None:
            if len(leg_names) != len(built):
                raise ValueError(f"leg_names: expected {len(built)} names, got {len(leg_names)}")
            built = [replace(leg, name=n) for leg, n in zip(built, leg_names, strict=True)]
        return cls(tuple(built), "hybrid" if carried else "parallel", tuple(carried), (), name)

    @classmethod
    def hybrid(
        cls,
        legs: Sequence[Sequence[Element] | Leg],
        carried: Sequence[Joint],
        *,
        name: str = "",
        leg_names: Sequence[str] | None = None,
    ) -> Mechanism:
        """A parallel mechanism carrying the serial chain ``carried`` on its platform (Sec. III-C)."""
        if not list(carried):
            raise ValueError("carried: a hybrid mechanism needs a serial chain on its platform")
        return cls.parallel(legs, carried=carried, name=name, leg_names=leg_names)

    @classmethod
    def loop(cls, joints: Sequence[Joint], platform_link: int, *, name: str = "") -> Mechanism:
        """A single closed loop J1..Jn, analysed as two legs to link ``platform_link`` (Sec. III-A).

        J1 joins the base (link 0) to link 1, Ji joins link i−1 to link i, Jn joins link n−1 to
        the base. Leg 1 is J1..Jk, leg 2 is Jn..Jk+1 traversed backwards (inverted joints); the
        coordinates stay in loop order, each the motion of link i relative to link i−1.
        """
        js = list(joints)
        n = len(js)
        if n < 2:
            raise ValueError(f"joints: a loop needs at least two joints, got {n}")
        for i, j in enumerate(js):
            if not isinstance(j, Joint):
                raise ValueError(f"joints[{i}]: expected a Joint, got {type(j).__name__}")
        k = int(platform_link)
        if not 1 <= k <= n - 1:
            raise ValueError(
                f"platform_link: must be in 1..{n - 1} for a loop of {n} joints, got {platform_link!r}"
            )
        js = [j if j.name else j.renamed(f"{j.kind}{i + 1}") for i, j in enumerate(js)]
        leg1 = Leg(tuple(js[:k]), "leg1")
        leg2 = Leg(tuple(j.inverse() for j in reversed(js[k:])), "leg2")
        return cls((leg1, leg2), "loop", (), (), name, tuple(j.name for j in js), n)

    # ---- structure ----------------------------------------------------------------------
    def _leg_order_joints(self) -> list[Joint]:
        out = [j for leg in self.legs for j in leg.joints]
        out.extend(self.carried)
        return out

    @cached_property
    def joints(self) -> tuple[Joint, ...]:
        """All joints in coordinate order."""
        by_name = {j.name: j for j in self._leg_order_joints()}
        if self.joint_order:
            return tuple(by_name[n] for n in self.joint_order)
        return tuple(by_name.values())

    @cached_property
    def coordinates(self) -> tuple[Coordinate, ...]:
        """One :class:`Coordinate` per joint freedom: the layout of a configuration ``q``."""
        out = []
        for j in self.joints:
            freedoms, name = j.freedoms, j.name
            for f, ((lo, hi), act) in enumerate(zip(j.limits.tolist(), j.actuated, strict=True)):
                cname = name if len(freedoms) == 1 else f"{name}[{f}]"
                out.append(Coordinate._of(cname, name, f, "H" if j.kind == "H" else freedoms[f], act, lo, hi))
        return tuple(out)

    @cached_property
    def nq(self) -> int:
        """Number of coordinates (joint freedoms)."""
        return sum(j.dof for j in self.joints)

    @cached_property
    def _offsets(self) -> dict[str, int]:
        out: dict[str, int] = {}
        i = 0
        for j in self.joints:
            out[j.name] = i
            i += j.dof
        return out

    @cached_property
    def _dofs(self) -> dict[str, int]:
        return {j.name: j.dof for j in self.joints}

    def index(self, joint: str, freedom: int = 0) -> int:
        """Index in ``q`` of freedom ``freedom`` of the joint named ``joint``."""
        if joint not in self._offsets:
            raise ValueError(f"joint: no joint named {joint!r} in {self.name or 'the mechanism'}")
        dof = self._dofs[joint]
        if not 0 <= freedom < dof:
            raise ValueError(f"freedom: joint {joint!r} has freedoms 0..{dof - 1}, got {freedom}")
        return self._offsets[joint] + freedom

    @property
    def actuated_indices(self) -> IntArray:
        """Indices in ``q`` of the actuated coordinates."""
        return np.array([i for i, c in enumerate(self.coordinates) if c.actuated], np.int64)

    def configuration(self, values: Mapping[str, float] | None = None) -> FloatArray:
        """``(nq,)`` configuration: zeros, with ``values`` set by coordinate name."""
        q = np.zeros(self.nq)
        names = {c.name: i for i, c in enumerate(self.coordinates)}
        for k, v in (values or {}).items():
            if k not in names:
                raise ValueError(f"values: no coordinate named {k!r} (coordinates: {', '.join(names)})")
            q[names[k]] = float(v)
        return q

    @property
    def n_joints(self) -> int:
        """Number of joints (a multi-DOF joint counts once)."""
        return len(self.joints)

    @cached_property
    def _links(self) -> tuple[tuple[str, ...], tuple[int, ...]]:
        """Link names and, per link, the program step whose displacement moves it (−1: base)."""
        plan = self._compiled
        return plan.link_names, plan.link_steps

    @property
    def link_names(self) -> tuple[str, ...]:
        """Names of the links: the base first, then leg by leg, the platform, the carried chain."""
        return self._links[0]

    @property
    def n_links(self) -> int:
        """Number of rigid bodies, base and platform included."""
        return len(self._links[0])

    # ---- compilation --------------------------------------------------------------------
    @cached_property
    def _compiled(self) -> Compiled:
        return compile_legs(self.legs, self.carried, self.topology, self.loop_size, self._offsets, self.nq)

    @property
    def program(self) -> Program:
        """The compiled kinematic program (see :mod:`storm_core.mechanism._kinematics`)."""
        return self._compiled.program

    @property
    def leg_plans(self) -> tuple[LegPlan, ...]:
        """Per-leg step indices used by the analysis."""
        return self._compiled.leg_plans

    @cached_property
    def gather_plan(self) -> GatherPlan:
        """Index arrays for the batched analysis (see :class:`GatherPlan`)."""
        return build_gather_plan(self.leg_plans, self.program.n_steps, self.leg_mixes)

    @cached_property
    def leg_mixes(self) -> tuple[LegMix, ...]:
        """Per leg, its couplings as replacement rows of the twist system (empty without couplings)."""
        if not self.couplings:
            return ()
        return build_leg_mixes(self.coordinates, self.couplings, self.leg_plans, self.program)

    @cached_property
    def coupling_rank(self) -> int:
        """Freedoms the couplings remove (the rank of their rows)."""
        return sum(m.rank for m in self.leg_mixes)

    @cached_property
    def leg_layout(self) -> tuple[tuple[str, int, slice | list[int]], ...]:
        """Per leg: its name, its joint-space freedoms and the index of its joints' points in the program's
        (a slice when they are consecutive, as :func:`compile_legs` lays them out)."""
        out = []
        for leg, plan in zip(self.legs, self.leg_plans, strict=True):
            freedoms = len(plan.joints) + sum(len(b) for sub in plan.subloops for b in sub)
            ids = list(plan.joint_ids)
            consecutive = bool(ids) and ids == list(range(ids[0], ids[0] + len(ids)))
            out.append((leg.name, freedoms, slice(ids[0], ids[0] + len(ids)) if consecutive else ids))
        return tuple(out)

    @property
    def end_step(self) -> int:
        """Step whose displacement moves the end effector (platform, or end of the carried chain)."""
        return self._compiled.end_step

    # ---- kinematics ---------------------------------------------------------------------
    def _q(self, q: npt.ArrayLike | None, name: str = "q") -> FloatArray:
        if q is None:
            return np.zeros(self.nq)
        arr = as_float_array(q, name)
        if arr.ndim == 0 or arr.shape[-1] != self.nq:
            raise ValueError(
                f"{name}: expected shape (..., {self.nq}) (one entry per coordinate), got {arr.shape}"
            )
        return arr

    def step_displacements(self, q: npt.ArrayLike | None = None) -> FloatArray:
        """``(..., K + 1, 4, 4)``: displacement after each elementary step (last entry: base)."""
        return self.program.world_poses(self.program.poses(self._q(q))).matrices()

    def link_displacements(self, q: npt.ArrayLike | None = None) -> FloatArray:
        """``(..., n_links, 4, 4)``: displacement of each link from its reference pose (``link_names`` order).

        Links after a sub-loop or on the platform are placed by the first branch / first leg;
        they agree with the others when ``q`` closes the loops.
        """
        g = self.program.world_poses(self.program.poses(self._q(q)))
        steps = np.array(self._links[1], np.int64)
        idx = np.where(steps < 0, self.program.n_steps, steps)
        return Poses(g.rot[..., idx, :, :], g.pos[..., idx, :]).matrices()

    def end_displacement(self, q: npt.ArrayLike | None = None) -> FloatArray:
        """``(..., 4, 4)``: displacement of the platform (parallel, loop), end link (serial) or end of the
        carried chain (hybrid), by the product of exponentials along the first leg."""
        g = self.program.world_poses(self.program.poses(self._q(q)))
        return Poses(g.rot[..., self.end_step, :, :], g.pos[..., self.end_step, :]).matrices()

    def joint_screws(self, q: npt.ArrayLike | None = None) -> FloatArray:
        """``(..., K, 6)``: every elementary screw at ``q`` (program order), ``ξ_i(q) = Ad(G_{i−1}) ξ_i``."""
        prog = self.program
        return prog.world_screws(prog.screws_at(prog.poses(self._q(q))))

    def joint_points(self, q: npt.ArrayLike | None = None) -> FloatArray:
        """``(..., J, 3)``: a point of each joint (its ``point``: on the axis, the centre) at ``q``, moved
        with the link before it; at the reference configuration the joints' own points (program order)."""
        prog = self.program
        return prog.world_points(prog.joint_points(prog.poses(self._q(q))))

    def leg_screws(self, q: npt.ArrayLike | None = None) -> list[FloatArray]:
        """Per leg ``(..., k_L, 6)``: the screws at ``q`` of its joints (sub-loops: first branch)."""
        s = self.joint_screws(q)
        parent = self.program.parent
        out = []
        for plan in self.leg_plans:
            path = []
            k = plan.end
            while k >= 0:
                path.append(k)
                k = int(parent[k])
            out.append(s[..., path[::-1], :])
        return out

    def closure_residual(self, q: npt.ArrayLike | None = None) -> FloatArray:
        """``(..., 6 · P)``: per closure ``[log R; D c − c]`` of ``D = G_a G_b⁻¹`` (zero when closed)."""
        r = self.program.residual(self.program.poses(self._q(q)))
        out: FloatArray = r.reshape(*r.shape[:-2], -1)
        return out

    def closure_error(self, q: npt.ArrayLike | None = None) -> FloatArray | float:
        """Largest entry of :meth:`closure_residual` (radians / metres); ``(...)`` for a batch."""
        e = closure_error(self.program.residual(self.program.poses(self._q(q))))
        return float(e) if e.ndim == 0 else e

    @cached_property
    def _closure_labels(self) -> tuple[tuple[str, FloatArray], ...]:
        """Per closure of :attr:`program` (its order), a label and the world point of the joint closing it."""
        out: list[tuple[str, FloatArray]] = []
        for leg in self.legs:
            for e in leg.elements:
                if isinstance(e, SubLoop):
                    out.extend((f"{leg.name}.{e.name} branch {b + 2}", br[-1].point)
                               for b, br in enumerate(e.branches[1:]))
        if self.topology != "serial":
            for leg in self.legs[1:]:
                last = leg.elements[-1]
                point = last.point if isinstance(last, Joint) else last.branches[0][-1].point
                label = f"{leg.name} (to the platform)" if self.topology != "loop" else "the loop"
                out.append((label, point))
        return tuple(out)

    def loop_gaps(self, q: npt.ArrayLike | None = None) -> tuple[LoopGap, ...]:
        """Per closure, the gap at the configuration ``q (nq,)`` between the two sides of the loop: the
        distance between the closing joint's point as carried by each side, and the angle between them."""
        qq = self._q(q)
        if qq.ndim != 1:
            raise ValueError(f"q: expected one configuration ({self.nq},), got {qq.shape}")
        prog = self.program
        local = prog.poses(qq)
        g = prog.world_poses(local)  # the labels' points are world points
        k = prog.n_steps
        angles = np.linalg.norm(prog.residual(local)[:, :3], axis=1)
        out = []
        for (a, b), (label, p), angle in zip(prog.closures, self._closure_labels, angles, strict=True):
            ia, ib = (k if a < 0 else int(a)), (k if b < 0 else int(b))
            gap = (g.rot[ia] @ p + g.pos[ia]) - (g.rot[ib] @ p + g.pos[ib])
            out.append(LoopGap(label, label, float(np.linalg.norm(gap)), float(angle)))
        return tuple(out)

    def is_closed(
        self, q: npt.ArrayLike | None = None, tol: float = CLOSED_TOL
    ) -> bool | npt.NDArray[np.bool_]:
        """Whether every loop closes at ``q`` (largest residual <= ``tol``)."""
        e = np.asarray(self.closure_error(q))
        return bool(e <= tol) if e.ndim == 0 else e <= tol

    def close(
        self,
        q0: npt.ArrayLike | None = None,
        *,
        fixed: Sequence[int] | npt.ArrayLike | None = None,
        tol: float = CLOSE_SOLVE_TOL,
        max_iter: int = 50,
    ) -> Closure:
        """Solve the loop closure from ``q0 (..., nq)`` holding ``fixed`` coordinates (default: the actuated
        ones) at their values: Gauss-Newton on the leg end poses with the twist Jacobians, batched."""
        q = self._q(q0, "q0")
        lead = q.shape[:-1]
        flat = q.reshape(-1, self.nq)
        if fixed is None:
            fix = self.actuated_indices
        else:
            fix = np.asarray(fixed, np.int64).reshape(-1)
            if fix.size and (fix.min() < 0 or fix.max() >= self.nq):
                raise ValueError(f"fixed: coordinate indices must be in 0..{self.nq - 1}")
        free = np.setdiff1d(np.arange(self.nq), fix)
        qs, err, ok, it = solve_closure(self.program, flat, free, tol, max_iter)
        return Closure(qs.reshape(*lead, self.nq), err.reshape(lead), ok.reshape(lead), it)

    def follow(
        self,
        actuated_path: npt.ArrayLike,
        q0: npt.ArrayLike | None = None,
        *,
        tol: float = CLOSE_SOLVE_TOL,
        max_iter: int = 50,
    ) -> FloatArray:
        """Closed configurations ``(N, nq)`` along a path of actuated values ``(N, n_act)``.

        Continuation: each configuration is solved from the previous one (sequential over the
        path by nature). Raises if a step does not converge (a singularity or a bad path).
        """
        act = self.actuated_indices
        path = as_float_array(actuated_path, "actuated_path")
        if path.ndim != 2 or path.shape[1] != act.size:
            raise ValueError(f"actuated_path: expected shape (N, {act.size}), got {path.shape}")
        q = self._q(q0, "q0").copy()
        out = np.empty((path.shape[0], self.nq))
        for i in range(path.shape[0]):
            q[act] = path[i]
            res = self.close(q, tol=tol, max_iter=max_iter)
            if not bool(res.converged):
                raise ValueError(
                    f"actuated_path: loop closure failed at step {i} (error {float(res.error):.3e})"
                )
            q = res.q
            out[i] = q
        return out

    def attachment_points(self, q: npt.ArrayLike | None = None) -> FloatArray:
        """``(..., n_cables, 3)``: the cables' attachment points at ``q`` (moved with their links)."""
        g = self.link_displacements(q)
        if not self.cables:
            return np.zeros((*g.shape[:-3], 0, 3))
        links = np.array([c.link for c in self.cables], np.int64)
        pts = np.array([c.attachment for c in self.cables])
        gl = g[..., links, :, :]
        out: FloatArray = np.einsum("...cij,cj->...ci", gl[..., :3, :3], pts) + gl[..., :3, 3]
        return out

    def __str__(self) -> str:
        lines = [
            f"{self.topology} mechanism {self.name!r}: {len(self.legs)} leg(s), {self.n_joints} joints, "
            f"{self.n_links} links, {self.nq} coordinates"
        ]
        for leg in self.legs:
            lines.append(
                f"  {leg.name}: "
                + " - ".join(
                    e.name
                    if isinstance(e, Joint)
                    else f"[{e.name}: " + " | ".join("-".join(j.name for j in b) for b in e.branches) + "]"
                    for e in leg.elements
                )
            )
        if self.carried:
            lines.append("  carried: " + " - ".join(j.name for j in self.carried))
        return "\n".join(lines)
