"""The screw analysis of a simulated state from MuJoCo's joint screws, in a few batched SVDs.

:class:`LiveAnalysis` is STORM's analysis (Sec. II-E, Algorithm 1) on the screws MuJoCo holds at a
state (:meth:`MechanismReader.step_screws`: ``xanchor``/``xaxis``), with no loop closure by Gauss-Newton:
the simulation keeps its loops closed to its equality constraints' gap, and the rank decisions are taken
at :data:`LIVE_RANK_TOL`, far above that gap and far below the margins of a regular configuration.

All in the scaled units of :class:`storm_sim.validation.Scale` (twists ``[L ω; v_c]``, wrenches
``[m_c / L; f]``, so that ``ŵ · t̂ = w ∘ t``, eq. 3): the constraint wrenches of a twist system ``S`` (rows,
each scaled to unit length) are the null space of ``S`` (the reciprocal system, one SVD: storm_core's
compiled kernel when installed, else numpy's), the twists of a
wrench system its null space alike. Level by level, batched over legs:

1. a sub-loop's twist system: the reciprocal of its branches' constraint wrenches stacked;
2. each leg's constraint system: the reciprocal of its joints' screws and its sub-loops' twists;
3. the platform freedoms: the reciprocal of all leg constraints stacked (DOF ``= 6 −`` its rank); the
   rotation count: the rank of the freedoms' rotation parts;
4. with the actuated joints locked, the same two levels: the platform is rigid when the locked
   constraints have rank 6, and ``σ₆ / σ₁`` of their stack is the distance to an actuation singularity
   (``singularity_margin``; for a serial chain, ``σ_n / σ₁`` of its twist system).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import mujoco
import numpy as np
import numpy.typing as npt

from storm_core.analysis import kernel_available, kernel_null_stack, motion_type
from storm_sim.model._mjcf import SimMechanism
from storm_sim.readouts._reader import FloatArray, IntArray, MechanismReader

#: Relative rank tolerance of the live analysis: singular values of unit-row systems below this are zero.
#: The simulated loops are closed to their constraints' gap (1e-8 .. 1e-4 of the model size in the
#: library's models under gravity and servo load); a regular configuration's margins are 1e-2 and more.
LIVE_RANK_TOL = 1e-3


@dataclass(frozen=True)
class LiveState:
    """The screw analysis of one simulated state (see :class:`LiveAnalysis`).

    ``dof``, ``rotations``, ``translations``, ``motion_type`` ("nTmR"); ``basis (dof, 6)``: orthonormal rows
    spanning the platform freedoms in scaled units; ``freedoms (dof, 6)``: the same freedoms as world unit
    twists ``[ω; v]``; ``constraint_margin``: the smallest kept singular value of the stacked platform
    constraints over the largest (1 when unconstrained); ``singularity_margin``: see the module.
    """

    dof: int
    rotations: int
    translations: int
    motion_type: str
    basis: FloatArray
    constraint_margin: float
    singularity_margin: float
    world_map: FloatArray = field(repr=False)  # (6, 6): scaled twist -> world twist (see world_map)
    length: float = field(repr=False)

    @cached_property
    def freedoms(self) -> FloatArray:
        """The freedoms as world unit twists ``[ω; v]`` (``|ω| = 1``, else ``|v| = 1``)."""
        return world_twists(self.basis, self.world_map, self.length)


def world_map(centre: FloatArray, length: float) -> FloatArray:
    """The ``(6, 6)`` map of a scaled twist ``[L ω; v_c]`` to the world twist ``[ω; v_O]``: ``ω = (L ω) / L``,
    ``v_O = v_c − ω × c = v_c + [c]× ω``."""
    m = np.eye(6)
    m[:3, :3] /= length
    m[3:, :3] = np.array([[0.0, -centre[2], centre[1]], [centre[2], 0.0, -centre[0]],
                          [-centre[1], centre[0], 0.0]]) / length
    return m


def world_twists(basis: FloatArray, to_world: FloatArray, length: float) -> FloatArray:
    """Scaled twist rows ``(k, 6)`` as world unit twists ``[ω; v]`` (``|ω| = 1``, else ``|v| = 1``)."""
    out: FloatArray = basis @ to_world.T
    scale = []  # |ω| of each row, or |v| when it has (nearly) no rotation; 1 for a zero row
    for w0, w1, w2, v0, v1, v2 in out.tolist():  # a few rows: float arithmetic beats numpy calls
        s = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
        if not s * length > LIVE_RANK_TOL:  # (nan too, as a comparison of arrays would)
            s = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
        scale.append(s if s != 0.0 else 1.0)
    out /= np.array(scale).reshape(-1, 1)
    return out


_SIX = np.arange(6)
#: ``motion_type(translations, rotations)`` of every count (names built once, not per step)
_MOTION_TYPES = [[motion_type(t, r) for r in range(4)] for t in range(4)]
_KERNEL = kernel_available()


def _null_into(rows: FloatArray, tol: float, vh: FloatArray, order: IntArray, s: FloatArray,
               kernel: bool) -> None:
    """Batched reciprocal of systems ``rows (n, k, 6)``, ``k >= 6`` (zero rows allowed), each row scaled to
    unit length, into the buffers: the null-space rows ``vh (n, 6, 6)`` (rows below the order zeroed), the
    orders ``order (n,)`` and the singular values ``s (n, 6)``. One call of storm_core's compiled kernel
    (one-sided Jacobi, a few µs per small system, no LAPACK setup) with ``kernel``, else numpy's SVD."""
    if kernel:
        kernel_null_stack(rows, tol, vh, order, s)
        return
    norms = np.sqrt(np.einsum("nki,nki->nk", rows, rows))
    norms[norms == 0.0] = 1.0  # zero rows (padding) stay zero
    _, s[...], vh[...] = np.linalg.svd(rows / norms[..., None], full_matrices=False)
    order[...] = np.count_nonzero(s > tol * s[:, :1], axis=1)
    vh *= (_SIX[None, :] >= order[:, None])[:, :, None]


@dataclass(frozen=True)
class _Stage:
    """One level of the analysis: gather ``index (n, w)`` rows of the pool into ``rows (n, w, 6)``, their
    reciprocals into ``vh (n, 6, 6)`` (a view of the pool's rows from ``start`` when a later level reads
    them), ``order (n,)``, ``s (n, 6)``."""

    index: IntArray
    rows: FloatArray
    vh: FloatArray
    order: IntArray
    s: FloatArray

    def run(self, pool: FloatArray, tol: float, kernel: bool) -> None:
        np.take(pool, self.index, axis=0, out=self.rows, mode="clip")  # the indices are in range
        _null_into(self.rows, tol, self.vh, self.order, self.s, kernel)


class LiveAnalysis:
    """STORM's platform analysis of a :class:`SimMechanism` state from MuJoCo's screws (see the module).

    ``centre``/``length``: the scale (:class:`storm_sim.validation.Scale`); ``tol``: the rank tolerance;
    ``locked``: also analyse the mechanism with its actuators locked (``singularity_margin``; else nan).
    :attr:`supported` is False for mechanisms with couplings (then use ``storm_core.analyze`` at a closed
    configuration). ``kernel``: the SVDs and the step screws by storm_core's compiled kernel (default: when
    installed, ``storm_core.analysis.kernel_available()``) or, with False, by numpy (the fallback of an
    installation without a compiler; True without the kernel is a ValueError).

    Every level is a gather of rows from one growing pool (the scaled step screws, a zero row, the three
    couples, then each level's reciprocal rows) and one batched SVD: the per-step work is a fixed list of
    numpy calls whatever the mechanism.
    """

    def __init__(self, sim: SimMechanism, centre: npt.ArrayLike, length: float,
                 tol: float = LIVE_RANK_TOL, reader: MechanismReader | None = None,
                 locked: bool = False, kernel: bool | None = None) -> None:
        if kernel and not _KERNEL:
            raise ValueError("kernel: storm_core's compiled kernel is not installed (kernel_available() is "
                             "False); use kernel=None or False")
        self.kernel = _KERNEL if kernel is None else bool(kernel)
        self.sim = sim
        self.reader = reader if reader is not None else MechanismReader(sim)
        self.centre = np.asarray(centre, dtype=float)
        self.length = float(length)
        self.tol = float(tol)
        self.locked = bool(locked)
        self._world_map = world_map(self.centre, self.length)
        mech = sim.mechanism
        plans = mech.leg_plans
        self.supported = not mech.couplings and bool(plans)
        self.serial = mech.topology == "serial"
        k = self.reader.n_steps
        zero, couples = k, [k + 1, k + 2, k + 3]  # pool rows after the step screws
        variants = [False, True] if self.locked else [False]

        def free(steps: tuple[int, ...], acts: tuple[bool, ...], lock: bool) -> list[int]:
            return [s for s, a in zip(steps, acts, strict=True) if not (lock and a)]

        # level 1: branches of sub-loops (variant-major), level 2: sub-loops, level 3: legs, level 4: platform
        branches: list[list[int]] = []
        subs: list[list[int]] = []  # per sub-loop: indices into the branch list
        legs: list[tuple[list[int], list[int]]] = []  # per leg: step rows, indices into the sub-loop list
        for lock in variants:
            for p in plans:
                mine = []
                for sub, acts in zip(p.subloops, p.subloops_actuated, strict=True):
                    first = len(branches)
                    branches.extend(free(b, a, lock) for b, a in zip(sub, acts, strict=True))
                    mine.append(len(subs))
                    subs.append(list(range(first, len(branches))))
                legs.append((free(p.joints, p.joints_actuated, lock), mine))
        self._levels: list[IntArray] = []
        pool = k + 4
        if branches:
            self._levels.append(self._padded(branches, zero))
            branch_rows = pool
            pool += 6 * len(branches)
            stacked = [[branch_rows + 6 * b + r for b in g for r in range(6)] for g in subs]
            self._levels.append(self._padded(stacked, zero))
            sub_rows = pool
            pool += 6 * len(subs)
        else:
            sub_rows = pool
        self._levels.append(self._padded([rows + [sub_rows + 6 * j + r for j in mine for r in range(6)]
                                          for rows, mine in legs], zero))
        leg_rows = pool
        n = len(plans)
        stacks = [[leg_rows + 6 * i + r for i in range(n) for r in range(6)]]
        stacks.append(stacks[0] + couples)  # whose reciprocal is the freedoms' pure translations
        if self.locked:
            stacks.append([leg_rows + 6 * (n + i) + r for i in range(n) for r in range(6)])
        self._levels.append(self._padded(stacks, zero))
        self._n_legs = n
        # a serial chain's singularity margin is σ_n / σ₁ of its n joint screws (n <= 6), which vanishes
        # when they lose rank; with sub-loops the chain's own order stands in for n
        self._chain_width = min(len(legs[0][0]), 6) if self.serial and legs and not legs[0][1] else 0
        self._base = np.zeros((k + 4, 6))
        self._base[k + 1:, :3] = np.eye(3)  # the couples [e; 0] as scaled wrenches
        self._build_stages()

    def _build_stages(self) -> None:
        """The pool ``(K + 4 + 6 · inner systems, 6)`` (step screws, zero row, couples, each inner level's
        reciprocal rows in turn) and one :class:`_Stage` per level, its buffers made once: a call writes
        the step screws and runs the stages, allocating nothing but the result."""
        k = self.reader.n_steps
        *inner, last = self._levels
        self._pool = np.zeros((k + 4 + 6 * sum(len(level) for level in inner), 6))
        self._pool[:k + 4] = self._base
        self._stages: list[_Stage] = []
        start = k + 4
        for level in inner:
            n = len(level)
            vh = self._pool[start:start + 6 * n].reshape(n, 6, 6)  # a view: the next levels gather it
            self._stages.append(_Stage(level, np.empty(level.shape + (6,)), vh, np.zeros(n, np.int64),
                                       np.zeros((n, 6))))
            start += 6 * n
        n = len(last)
        self._stages.append(_Stage(last, np.empty(last.shape + (6,)), np.empty((n, 6, 6)),
                                   np.zeros(n, np.int64), np.zeros((n, 6))))
        self._to_scaled = np.linalg.inv(self._world_map)  # world twist [ω; v_O] -> scaled [L ω; v_c]

    @staticmethod
    def _padded(groups: list[list[int]], zero: int) -> IntArray:
        """Row indices ``(len(groups), max(6, width))``, padded with the zero row (the full V of each)."""
        width = max([len(g) for g in groups] + [6])
        return np.array([g + [zero] * (width - len(g)) for g in groups], np.int64).reshape(len(groups), width)

    # ---- scaled screws ------------------------------------------------------------------------
    def _write_screws(self, data: mujoco.MjData) -> None:
        """The step screws in scaled units ``[L ω; v_c]`` into the pool's first ``K`` rows."""
        k = self.reader.n_steps
        screws = self._pool[:k]
        self.reader.step_screws(data, self.centre, out=screws, kernel=self.kernel)
        screws[:, :3] *= self.length

    def scaled_screws(self, data: mujoco.MjData) -> FloatArray:
        """``(K + 4, 6)``: the step screws in scaled units ``[L ω; v_c]``, a zero row, the three couples."""
        self._write_screws(data)
        out: FloatArray = self._pool[:self.reader.n_steps + 4].copy()
        return out

    def scaled_twist(self, twist: npt.ArrayLike) -> FloatArray:
        """A world twist ``[ω; v]`` (``v`` at the origin) in scaled units ``[L ω; v + ω × c]``."""
        out: FloatArray = self._to_scaled @ np.asarray(twist, dtype=float)
        return out

    # ---- the analysis -------------------------------------------------------------------------
    def __call__(self, data: mujoco.MjData) -> LiveState:
        """The analysis at the state of ``data`` (``mj_forward`` done)."""
        self._write_screws(data)
        pool, tol, kernel = self._pool, self.tol, self.kernel
        for stage in self._stages:
            stage.run(pool, tol, kernel)
        plat = self._stages[-1]
        p_order, s_plat = plat.order, plat.s
        constraints = int(p_order[0])
        dof = 6 - constraints
        rotations = min(max(dof - (6 - int(p_order[1])), dof - 3, 0), dof, 3)  # dof minus translations
        if not self.locked:
            margin = math.nan
        elif self.serial:  # the chain's own twist system
            legs = self._stages[-2]
            k = self._chain_width or int(legs.order[0])
            margin = float(legs.s[0, k - 1] / legs.s[0, 0]) if k and legs.s[0, 0] > 0 else 0.0
        else:
            margin = float(s_plat[2, 5] / s_plat[2, 0]) if s_plat[2, 0] > 0 else 0.0
        kept = float(s_plat[0, constraints - 1] / s_plat[0, 0]) if constraints else 1.0
        return LiveState(dof, rotations, dof - rotations, _MOTION_TYPES[dof - rotations][rotations],
                         plat.vh[0, constraints:].copy(), kept, margin, self._world_map, self.length)

    def residual(self, state: LiveState, twist: npt.ArrayLike, floor: float) -> float:
        """``|t̂ − P t̂| / max(|t̂|, floor)``: the part of the observed twist outside the freedoms."""
        t = self._to_scaled @ np.asarray(twist, dtype=float)
        b = state.basis
        outside = t - (b @ t) @ b
        return math.sqrt(float(outside @ outside)) / max(math.sqrt(float(t @ t)), floor)


__all__ = ["LIVE_RANK_TOL", "LiveAnalysis", "LiveState"]
