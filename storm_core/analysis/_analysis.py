"""Mobility and constraint analysis of one configuration (:func:`analyze`, STORM Sec. II-E, III).

Which implementation computes it (the compiled kernel or the reference path) is decided in one place,
:func:`storm_core.analysis._engine.choose`. Legs, descriptions, the locked systems and a hybrid's end
effector are computed on first access (:mod:`storm_core.analysis._results`).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from storm_core._once import once
from storm_core._tolerances import CLOSE_SOLVE_TOL, DEFAULT_RTOL
from storm_core._validate import FloatArray
from storm_core.analysis._batch import BatchAnalysis, BatchBases, analyze_batch
from storm_core.analysis._common import (
    CLOSURE_TOL,
    Method,
    Space,
    _cgk_cached,
    _check,
    _decision,
    _named_failures,
    _q_batch,
    _refuse,
    cgk_count,
    motion_type,
    rotation_count,
)
from storm_core.analysis._engine import Path, compute
from storm_core.analysis._reading import Reading, describe_one
from storm_core.analysis._results import (
    ActuationAnalysis,
    LegAnalysis,
    _Locked,
    _Parts,
    _system_of,
    results_equal,
)
from storm_core.analysis._run import _end_effector, _Raw
from storm_core.mechanism._mechanism import Mechanism
from storm_core.screws._describe import ScrewDescription
from storm_core.screws._rank import RankDecision
from storm_core.screws._system import ScrewSystem

#: Nearby poses analysed, and the size of the random step (radians, metres) to each.
NEARBY_SAMPLES = 6
NEARBY_STEP = 1e-2
NEARBY_SEED = 0


@dataclass(frozen=True, repr=False)
class Analysis:
    """Mobility and constraint analysis of a mechanism at one configuration (see :func:`analyze`)."""

    mechanism: Mechanism
    q: FloatArray
    method: str
    tol: float
    space: str
    dof: int
    rotations: int
    translations: int
    motion_type: str
    redundant_constraints: int
    mobility: int
    cgk: int
    cgk_disagrees: bool
    platform_decision: RankDecision
    locked: _Locked
    closure_error: float
    plat_rows: FloatArray  # (dof, 6) platform twists (unit screws)
    plat_con_rows: FloatArray  # (C, 6) the leg constraint wrenches, stacked
    parts: _Parts  # per-leg arrays and joint points, made into objects on first access

    __eq__ = results_equal  # value equality: every field but the lazily made locked and parts, arrays exactly
    __hash__ = None  # type: ignore[assignment]

    @once
    def legs(self) -> tuple[LegAnalysis, ...]:
        """Each leg's systems (built on first access)."""
        return self.parts.legs(self.mechanism, self.method, self.tol, self.locked, self.points,
                               self.plat_con_rows, self._reading)

    @once
    def _reading(self) -> Reading:
        """Every leg's constraints and the platform's constraints and freedoms, described in one pass on the
        first read of any of them (about each leg's centroid of joint points, and :attr:`ref`)."""
        return Reading(self.plat_rows, self.plat_con_rows, self.parts.constraint_counts(), self._located[1],
                       self.tol)

    @once
    def _located(self) -> tuple[FloatArray, FloatArray]:
        """The joint points at ``q`` (world coordinates) and the centroids of each leg's and of all
        (:func:`storm_core.analysis._reading.centroid_weights`), computed together."""
        return self.parts.world_points_and_refs(self.mechanism)

    @once
    def points(self) -> FloatArray:
        """``(J, 3)``: the joint points at ``q``."""
        return self._located[0]

    @once
    def _end_effector(self) -> tuple[FloatArray, int, int]:
        if not self.mechanism.carried:
            return self.plat_rows, self.dof, self.rotations
        screws, plat = self.parts.screws[None], self.parts.plat_twists[None]
        rows, order, rot = _end_effector(self.mechanism, screws, plat, self.method, self.tol)
        return self.mechanism.program.world_screws(rows[0]), int(order[0]), int(rot[0])

    @property
    def ee_rows(self) -> FloatArray:
        """End-effector twist generators ``(k, 6)`` (hybrid: platform twists and carried screws)."""
        return self._end_effector[0]

    @property
    def end_effector_dof(self) -> int:
        """Order of the end-effector twist system (the platform's unless hybrid)."""
        return self._end_effector[1]

    @property
    def end_effector_motion_type(self) -> str:
        """Motion type of the end effector ("3T3R", ...)."""
        dof = self._end_effector[1]
        rot = int(rotation_count(dof, self._end_effector[2]))
        return motion_type(dof - rot, rot)

    @property
    def idle_dof(self) -> int:
        """Joint-space freedoms that do not move the end effector (mobility − end-effector DOF)."""
        return self.mobility - self.end_effector_dof

    @property
    def ref(self) -> FloatArray:
        """Reference point of the platform descriptions: the centroid of all joint points at q (``(3,)``)."""
        out: FloatArray = self.points.mean(axis=0)
        return out

    def __repr__(self) -> str:
        return (
            f"Analysis({self.mechanism.name or self.mechanism.topology!r}: DOF {self.dof} "
            f"({self.motion_type}), cgk {self.cgk}, method {self.method!r})"
        )

    def __str__(self) -> str:
        return self.report()

    @once
    def actuation(self) -> ActuationAnalysis:
        """The mechanism with its actuated joints locked (computed on first access)."""
        return self.locked.actuation()

    @once
    def platform_twists(self) -> ScrewSystem:
        """The platform freedom system (reciprocal of the platform constraints), spanned by :attr:`plat_rows`
        (unit screws; translations as translations). The readable basis is
        :attr:`platform_twist_descriptions`."""
        return ScrewSystem.from_rows(self.plat_rows, "twist", self.tol, self.dof)

    @once
    def platform_constraints(self) -> ScrewSystem:
        """Span of the leg constraint systems: the leg constraint wrenches stacked (:attr:`plat_con_rows`,
        dependent when constraints are redundant). The readable basis is
        :attr:`platform_constraint_descriptions`."""
        return ScrewSystem.from_rows(self.plat_con_rows, "wrench", self.tol, 6 - self.dof)

    @once
    def platform_twist_descriptions(self) -> tuple[ScrewDescription, ...]:
        """The platform freedoms in words and numbers."""
        return self._reading.platform_twists

    @once
    def platform_constraint_descriptions(self) -> tuple[ScrewDescription, ...]:
        """The platform constraint wrenches in words and numbers."""
        return self._reading.platform_constraints

    @once
    def end_effector_twists(self) -> ScrewSystem:
        """Hybrid: platform twists spanned with the carried chain's twists; else the platform twists."""
        if not self.mechanism.carried:
            return self.platform_twists
        return _system_of(describe_one(self.ee_rows, "twist", self.ref), "twist", self.tol)

    @property
    def near_singular(self) -> bool:
        """True when the platform or a leg order decision is within ``NEAR_SINGULAR_FACTOR`` of ``tol``."""
        return self.platform_decision.near_singular or any(leg.decision.near_singular for leg in self.legs)

    @once
    def nearby(self) -> tuple[Analysis, ...]:
        """Analyses at a few nearby closed configurations: seeded random perturbations of ``q``, closed
        again (:func:`nearby_analyses`, the one sampler of every generic-DOF
        answer)."""
        return nearby_analyses(self)

    @once
    def generic_dof(self) -> int:
        """DOF at nearby closed configurations (:attr:`nearby`): the value most of them give (ties: the
        larger); this DOF when none closes."""
        return most_common(tuple(a.dof for a in self.nearby), self.dof)

    @property
    def constraint_singular(self) -> bool:
        """A constraint singularity: the DOF here differs from the DOF at nearby configurations."""
        return self.dof != self.generic_dof

    def report(self) -> str:
        """A readable text report (per leg constraints, platform freedoms, counts, actuation)."""
        m = self.mechanism
        lines = [
            f"{m.topology} mechanism {m.name!r}: DOF {self.dof} ({self.motion_type}), "
            f"mobility {self.mobility}, idle {self.idle_dof}, "
            f"redundant constraints {self.redundant_constraints}",
            f"CGK ({self.space}) {self.cgk}"
            + (" — disagrees with the screw analysis" if self.cgk_disagrees else " — agrees"),
            f"platform constraints: {self.platform_decision}",
        ]
        for leg in self.legs:
            lines.append(
                f"leg {leg.name}: {leg.twists.order}-system of twists, "
                f"{len(leg.constraint_descriptions)}-system of constraint wrenches"
            )
            if leg.decision.near_singular:  # the margin of its order is close to tol: say so, with tol
                lines.append(f"  NEAR-SINGULAR leg twist system: {leg.decision}")
            lines.extend(f"  constraint: {d.text}" for d in leg.constraint_descriptions)
            lines.extend(f"  actuation:  {d.text}" for d in leg.actuation_descriptions)
        lines.append(f"platform constraints ({len(self.platform_constraint_descriptions)}):")
        lines.extend(f"  {d.text}" for d in self.platform_constraint_descriptions)
        lines.append(f"platform freedoms ({self.dof}):")
        lines.extend(f"  {d.text}" for d in self.platform_twist_descriptions)
        if m.carried:
            lines.append(f"end effector: DOF {self.end_effector_dof} ({self.end_effector_motion_type})")
        a = self.actuation
        state = "rigid" if a.rigid else f"{a.locked_dof} DOF left"
        passive = [j.name for j in m.joints if not any(j.actuated)]
        if not a.rigid and m.topology == "serial" and passive:
            # a chain moves by its unactuated joints with the actuators locked (a floating base: the free
            # joint of a mobile robot, say): that is its design, not an actuation singularity
            state += f", by its unactuated joints ({', '.join(passive)}): not an actuation singularity"
        elif a.singular:
            state += " (ACTUATION SINGULARITY)"
        lines.append(f"actuators locked ({a.n_actuated} actuated): {state}")
        return "\n".join(lines)



def analyze(
    mechanism: Mechanism,
    q: npt.ArrayLike | None = None,
    *,
    method: Method = "svd",
    tol: float = DEFAULT_RTOL,
    space: Space = "spatial",
) -> Analysis:
    """Mobility, constraints and actuation of ``mechanism`` at configuration ``q (nq,)`` (default: reference).

    ``method``: how reciprocal systems are computed ("svd", "cofactor" — Algorithm 1 — or "exact", sympy on
    the rationals the coordinates stand for); ``tol``: relative tolerance of every rank decision; ``space``:
    the CGK variant (λ = 6 spatial, 3 planar or spherical). ``q`` must close the loops (see
    :meth:`Mechanism.close`). The result does not depend on ``method``. Legs, descriptions, the locked
    systems and a hybrid's end effector are computed on first access.
    """
    t = _check(mechanism, method, tol, space, ("svd", "cofactor", "exact"))
    qq = _q_batch(mechanism, q, "q")
    if qq.shape[0] != 1:
        raise ValueError(
            f"q: expected one configuration ({mechanism.nq},), got {qq.shape}; use analyze_batch"
        )
    with _named_failures(mechanism):
        return _analyze_one(mechanism, qq, method, t, space)



def _analyze_one(mechanism: Mechanism, qq: FloatArray, method: str, t: float, space: str,
                 path: Path = "auto") -> Analysis:
    """:func:`analyze` of the checked arguments by ``path`` (:func:`storm_core.analysis._engine.compute`:
    the compiled kernel for method "svd" when it is installed, else the reference path; the tests force
    each)."""
    one = compute(mechanism, qq, method, t, want="analysis", path=path)
    assert one.parts is not None
    return _analysis_of_raw(mechanism, qq, method, t, space, one.raw, one.parts, one.world)


def _assembled(mechanism: Mechanism, qq: FloatArray, method: str, t: float, space: str, dof: int,
               rotations: int, redundant: int, mobility: int, cgk: int, decision: RankDecision,
               closure: float, twists: FloatArray, constraints: FloatArray, parts: _Parts) -> Analysis:
    """The :class:`Analysis` of one configuration from its numbers (both paths of :func:`analyze`; the
    systems in world coordinates)."""
    rotations = min(max(rotations, dof - 3, 0), dof, 3)  # rotation_count of one configuration
    return Analysis(
        mechanism, qq[0], method, t, space, dof, rotations, dof - rotations,
        motion_type(dof - rotations, rotations), redundant, mobility, cgk, cgk != mobility, decision,
        _Locked(mechanism, qq, method, t), closure, twists, constraints, parts,
    )


def _analysis_of_raw(mechanism: Mechanism, qq: FloatArray, method: str, t: float, space: str, raw: _Raw,
                     parts: _Parts, world: FloatArray | None = None) -> Analysis:
    """The :class:`Analysis` of the raw result of one configuration (either path; ``world``: the kernel's
    platform twists and, from row 6, stacked constraints in world coordinates, else mapped here)."""
    err = float(raw.closure[0])
    if not err <= CLOSURE_TOL:  # NaN too
        _refuse(mechanism, qq[0], err)
    p = int(raw.plat_con_order[0])
    dof = 6 - p
    orders = raw.leg_order[0].tolist()  # a few numbers: Python arithmetic
    mobility = dof + sum(raw.leg_idle[0].tolist()) + sum(j.dof for j in mechanism.carried)
    n_con = sum(6 - o for o in orders)
    if world is not None:
        twists, con = world[:dof], world[6 : 6 + n_con]
    else:  # computed about the program's origin, reported in world coordinates
        w = mechanism.program.world_screws
        twists = w(raw.plat_twists[0, :dof])
        con = w(np.concatenate([raw.leg_con[0, i, : 6 - o] for i, o in enumerate(orders)]))
    return _assembled(mechanism, qq, method, t, space, dof, int(raw.rotations[0]), n_con - p, mobility,
                      _cgk_cached(mechanism, space),
                      _decision(p, t, raw.plat_kept[0], raw.plat_dropped[0], method), err, twists, con, parts)


def nearby_analyses(analysis: Analysis, samples: int = NEARBY_SAMPLES, step: float = NEARBY_STEP,
                    seed: int = NEARBY_SEED) -> tuple[Analysis, ...]:
    """Analyses at ``samples`` nearby poses ``q + step · N(0, 1)`` (seeded), closed again when the
    mechanism has loops (those that do not close are left out)."""
    mech, q = analysis.mechanism, analysis.q
    rng = np.random.default_rng(seed)
    qs: FloatArray = q[None] + step * rng.standard_normal((samples, q.size))
    if mech.topology != "serial":
        closed = mech.close(qs, fixed=[], tol=CLOSE_SOLVE_TOL, max_iter=60)
        qs = closed.q[np.asarray(closed.converged, bool)]
    return tuple(analyze(mech, qq, method="svd", tol=analysis.tol, space=analysis.space)  # type: ignore[arg-type]
                 for qq in qs)


def most_common(values: tuple[int, ...], default: int) -> int:
    """The value most often in ``values`` (ties: the larger); ``default`` when there is none."""
    if not values:
        return default
    counts = Counter(values)
    best = max(counts.values())
    return max(v for v, c in counts.items() if c == best)


__all__ = [
    "CLOSURE_TOL", "NEARBY_SAMPLES", "NEARBY_SEED", "NEARBY_STEP", "ActuationAnalysis", "Analysis",
    "BatchAnalysis", "BatchBases", "LegAnalysis", "Method", "Space", "analyze", "analyze_batch", "cgk_count",
    "most_common", "motion_type", "nearby_analyses", "rotation_count",
]
