"""The per-leg and actuation results of one analysed configuration, built on first access from the arrays
of one run (:class:`_Parts`): the leg systems, their descriptions, the locked systems."""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from storm_core._once import once
from storm_core._validate import FloatArray
from storm_core.analysis._common import _decision, _named_failures
from storm_core.analysis._reading import Reading, centroid_weights, describe_one, joint_points, leg_generators
from storm_core.analysis._run import _Raw, _run
from storm_core.mechanism._mechanism import Mechanism
from storm_core.screws._describe import ScrewDescription
from storm_core.screws._rank import RankDecision
from storm_core.screws._system import Role, ScrewSystem


def _system_of(descriptions: tuple[ScrewDescription, ...], role: Role, tol: float,
               order: int | None = None) -> ScrewSystem:
    """The system spanned by described screws (their readable basis, as given); ``order``: as decided."""
    rows = np.array([d.coords for d in descriptions], dtype=float).reshape(-1, 6)
    return ScrewSystem.from_rows(rows, role, tol, order)



def _equal_values(a: object, b: object) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and a.shape == b.shape
                and bool(np.array_equal(a, b)))
    return bool(a == b)


def results_equal(a: object, b: object) -> bool:
    """Value equality of two results of one class (:class:`LegAnalysis`, :class:`ActuationAnalysis`, the
    ``Analysis``): every field equal, arrays exactly (shape and every number, as ``Screw ==``), floats by
    ``==``; the lazily made parts (the locked systems, the per-leg arrays of the run) are not compared, being
    computed from the compared fields (the mechanism, the configuration, the method and the tolerance)."""
    if type(a) is not type(b):
        return NotImplemented  # type: ignore[no-any-return]
    return all(
        _equal_values(getattr(a, f.name), getattr(b, f.name))
        for f in fields(a)  # type: ignore[arg-type]
        if f.name not in _DERIVED
    )


#: Fields of the results computed from the others on first use (not compared by :func:`results_equal`).
_DERIVED = frozenset({"locked", "parts", "reading"})


# ---- results -----------------------------------------------------------------------------------
class _Locked:
    """The systems with the actuated joints locked, for one configuration, computed on first use."""

    def __init__(self, mech: Mechanism, q: FloatArray, method: str, tol: float) -> None:
        self.mech, self.q, self.method, self.tol = mech, q, method, tol

    @once
    def raw(self) -> _Raw:
        with _named_failures(self.mech):  # world coordinates: only reported, nothing is built on them
            return _run(self.mech, self.q, self.method, self.tol, points=False, locked=True)

    def leg_rows(self, i: int) -> FloatArray:
        """Leg ``i``'s wrenches reciprocal to its unactuated screws (world coordinates)."""
        out: FloatArray = self.raw.leg_act[0, i, : 6 - int(self.raw.leg_locked_order[0, i])]
        return out

    def actuation(self) -> ActuationAnalysis:
        raw, mech, t = self.raw, self.mech, self.tol
        n_act = int(mech.actuated_indices.size)
        locked = int(raw.locked_order[0])
        wrench_rows = np.concatenate([self.leg_rows(i) for i in range(len(mech.legs))])
        rank = locked if mech.carried else 6 - locked
        decision = _decision(rank, t, raw.locked_kept[0], raw.locked_dropped[0], self.method)
        return ActuationAnalysis(
            n_act,
            locked,
            locked == 0,
            locked > 0 and n_act >= int(raw.ee_order[0]),
            decision,
            raw.locked_twists[0, :locked],
            wrench_rows,
            t,
        )


@dataclass(frozen=True, repr=False)
class LegAnalysis:
    """One leg at one configuration: its twist system, constraint wrench system and actuation wrenches.

    ``freedoms``: joint-space coordinates of the leg; ``idle``: leg motions not seen by the platform.
    Systems are built on first access; descriptions use the readable basis of
    :mod:`storm_core.screws._describe` (the constraints' made with every other leg's and the platform's in
    one pass, ``reading``).
    """

    index: int
    name: str
    freedoms: int
    idle: int
    twist_rows: FloatArray  # (k, 6) generators
    constraint_rows: FloatArray  # (6 - order, 6)
    decision: RankDecision
    tol: float
    points: FloatArray  # (n_joints_of_leg, 3) at q
    locked: _Locked
    reading: Reading  # the analysis' descriptions, made on first read

    __eq__ = results_equal
    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (
            f"LegAnalysis({self.name!r}: {self.twist_rows.shape[0]} generators, "
            f"{self.constraint_rows.shape[0]}-system of constraints)"
        )

    @property
    def actuation_rows(self) -> FloatArray:
        """``(6 − locked order, 6)``: wrenches reciprocal to the unactuated screws (computed on demand)."""
        return self.locked.leg_rows(self.index)

    @property
    def ref(self) -> FloatArray:
        """Reference point of the descriptions: the centroid of the leg's joint points at q (``(3,)``)."""
        out: FloatArray = self.points.mean(axis=0)
        return out

    @once
    def twists(self) -> ScrewSystem:
        """The leg twist system (span of its joint screws; sub-loops by intersection)."""
        rows = self.twist_rows[np.any(self.twist_rows != 0, axis=1)]
        return ScrewSystem.from_rows(rows, "twist", self.tol, self.decision.rank)

    @once
    def constraints(self) -> ScrewSystem:
        """The leg constraint wrench system (reciprocal of :attr:`twists`), in the readable basis."""
        return self.reading.leg_system(self.index, 6 - self.decision.rank)

    @once
    def constraint_descriptions(self) -> tuple[ScrewDescription, ...]:
        """Each constraint wrench in words and numbers ("force through … along …", "couple about …")."""
        return self.reading.leg(self.index)

    @once
    def twist_descriptions(self) -> tuple[ScrewDescription, ...]:
        """A readable basis of the leg twist system, described."""
        return describe_one(self.twist_rows, "twist", self.ref)

    @once
    def actuation_descriptions(self) -> tuple[ScrewDescription, ...]:
        """Actuation wrenches (Fig. 8): reciprocal to the leg's unactuated screws, not to the actuated ones
        (a readable basis of that system modulo the constraint system)."""
        return describe_one(self.actuation_rows, "wrench", self.ref, self.constraint_rows)

    @once
    def actuation_wrenches(self) -> ScrewSystem:
        """The actuation wrenches as a system (empty when the leg has no actuated joint)."""
        return _system_of(self.actuation_descriptions, "wrench", self.tol)




@dataclass(frozen=True)
class ActuationAnalysis:
    """The mechanism with its actuated joints locked.

    ``locked_dof``: order of the platform (end-effector) twist system left; ``rigid``: it is 0;
    ``singular``: an actuation singularity — at least as many actuated freedoms as the DOF, yet not
    rigid; ``n_actuated``: actuated coordinates; ``decision``: the rank decision with its margin.
    """

    n_actuated: int
    locked_dof: int
    rigid: bool
    singular: bool
    decision: RankDecision
    locked_rows: FloatArray
    wrench_rows: FloatArray
    tol: float

    __eq__ = results_equal
    __hash__ = None  # type: ignore[assignment]

    @once
    def locked_twists(self) -> ScrewSystem:
        """Platform (end-effector) twists left with the actuators locked."""
        return ScrewSystem.from_rows(self.locked_rows, "twist", self.tol)

    @once
    def wrenches(self) -> ScrewSystem:
        """All legs' actuation wrenches together."""
        return ScrewSystem.from_rows(self.wrench_rows, "wrench", self.tol)



class _Parts:
    """Per-leg arrays and joint points of one analysed configuration, made into objects on request.

    ``screws (K, 6)`` and ``plat_twists (6, 6)`` (first dof rows valid) feed the end-effector systems; they,
    the legs' generators and :meth:`points` are in the frame of the mechanism's program (:meth:`legs` and
    :meth:`world_points` map them to world coordinates).
    """

    screws: FloatArray
    plat_twists: FloatArray

    def points(self) -> FloatArray:
        """``(J, 3)``: the joint points (program frame)."""
        raise NotImplementedError

    def world_points(self, mech: Mechanism) -> FloatArray:
        """``(J, 3)``: the joint points in world coordinates."""
        return mech.program.world_points(self.points())

    def world_points_and_refs(self, mech: Mechanism) -> tuple[FloatArray, FloatArray]:
        """:meth:`world_points` and the centroids ``(L + 1, 3)`` of each leg's and of all of them
        (:func:`storm_core.analysis._reading.centroid_weights`)."""
        points = self.world_points(mech)
        refs: FloatArray = centroid_weights(mech) @ points
        return points, refs

    def constraint_counts(self) -> list[int]:
        """Each leg's number of constraint wrenches (``6 − order``)."""
        raise NotImplementedError

    def legs(self, mech: Mechanism, method: str, tol: float, locked: _Locked, points: FloatArray,
             constraints: FloatArray, reading: Reading) -> tuple[LegAnalysis, ...]:
        """The :class:`LegAnalysis` of every leg (``constraints``: every leg's constraint wrenches stacked;
        ``points``: the joint points; world coordinates)."""
        raise NotImplementedError


class _RunParts(_Parts):
    """The parts of a reference run (:func:`_run` on one configuration)."""

    def __init__(self, raw: _Raw) -> None:
        self.raw = raw
        self.screws = raw.screws[0]
        self.plat_twists = raw.plat_twists[0]

    def points(self) -> FloatArray:
        out: FloatArray = self.raw.points[0]
        return out

    @once
    def _leg_table(self) -> tuple[list[int], list[float], list[float], list[int]]:
        """Every leg's order, margins and idle freedoms, read at once."""
        raw = self.raw
        return (raw.leg_order[0].tolist(), raw.leg_kept[0].tolist(), raw.leg_dropped[0].tolist(),
                raw.leg_idle[0].tolist())

    def constraint_counts(self) -> list[int]:
        return [6 - o for o in self._leg_table[0]]

    def legs(self, mech: Mechanism, method: str, tol: float, locked: _Locked, points: FloatArray,
             constraints: FloatArray, reading: Reading) -> tuple[LegAnalysis, ...]:
        orders, kept, dropped, idle = self._leg_table
        generators = leg_generators(self.raw.leg_rows[0], mech.program)
        out = []
        at = 0
        new = object.__new__
        for i, (name, freedoms, ids) in enumerate(mech.leg_layout):
            n = 6 - orders[i]
            # the frozen values' fields set at once (not one frozen __setattr__ at a time; every field:
            # tests/test_reading.py), as _decision(...) and LegAnalysis(...) would
            decision = new(RankDecision)
            decision.__dict__.update(rank=orders[i], tol=tol, smallest_kept=kept[i],
                                     largest_dropped=dropped[i], length_scale=1.0, method=method)
            leg = new(LegAnalysis)
            leg.__dict__.update(index=i, name=name, freedoms=freedoms, idle=idle[i], twist_rows=generators[i],
                                constraint_rows=constraints[at : at + n], decision=decision, tol=tol,
                                points=points[ids], locked=locked, reading=reading)
            out.append(leg)
            at += n
        return tuple(out)


class _SingleParts(_RunParts):
    """The parts of a run of the compiled kernel (:func:`storm_core.analysis._single.single`): the joint
    points computed from its poses on first use."""

    def __init__(self, mech: Mechanism, raw: _Raw, poses: FloatArray | None) -> None:
        super().__init__(raw)
        self.mech, self.poses = mech, poses

    def points(self) -> FloatArray:
        prog = self.mech.program
        if self.poses is None:  # the reference configuration
            out: FloatArray = prog.points
            return out
        return prog.lean_points(self.poses)

    def world_points_and_refs(self, mech: Mechanism) -> tuple[FloatArray, FloatArray]:
        if self.poses is None:
            return super().world_points_and_refs(mech)
        return joint_points(self.poses, mech)
