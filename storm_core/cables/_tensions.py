"""Tension distribution of cable-driven chains: tensions within bounds that produce given joint torques
(or hold an external wrench) with the least total tension (STORM Sec. III-D).

The least-tension program is solved exactly by enumerating its vertices for small chains
(:func:`storm_core.cables._vertex.least_tension_vertex`), and by the reference linear programs
(:func:`storm_core.cables._lp.block_lp`, two phases) for the rest, for the torques no tensions within the
bounds reach (their shortfall), and everywhere with ``method="lp"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from storm_core._tolerances import DEFAULT_RTOL, TENSION_FEAS_TOL
from storm_core._validate import BoolArray, FloatArray, as_float_array, check_tolerance
from storm_core.analysis._single import kernel_available, tensions_compiled
from storm_core.cables._closure import structure_arrays, unit_rows
from storm_core.cables._lp import block_lp
from storm_core.cables._statics import screw_rows, torques_for_wrench
from storm_core.cables._vertex import MAX_VERTICES, least_tension_vertex, tension_vertex_count
from storm_core.screws._screw import Screw

#: How the tensions are found: "auto" (vertex enumeration for small chains, the linear programs for the
#: rest and for unreachable torques) or "lp" (the linear programs everywhere, the reference).
TensionMethod = Literal["auto", "lp"]


@dataclass(frozen=True)
class TensionDistribution:
    """Cable tensions that produce given joint torques (see :func:`tensions_for_torque`).

    ``tensions (..., m)``: the tensions, NaN where infeasible; ``feasible (...)``; ``shortfall (...)``:
    the smallest ``Σ_j |(A t − τ)_j| / ‖A_j‖`` over tensions within the bounds, in units of tension
    (0 where feasible); ``residual (...)``: ``max_j |(A t − τ)_j|`` of the returned tensions (NaN
    where infeasible), in the units of ``τ``.
    """

    tensions: FloatArray
    feasible: BoolArray
    shortfall: FloatArray
    residual: FloatArray
    t_min: FloatArray
    t_max: FloatArray

    @property
    def all_feasible(self) -> bool:
        return bool(np.all(self.feasible))

    @property
    def reason(self) -> str | None:
        """``None`` when every torque is reachable, else why not."""
        if self.all_feasible:
            return None
        bounds = f"[{_fmt(self.t_min)}, {_fmt(self.t_max)}]"
        if self.feasible.ndim == 0:
            return (
                f"tau: not reachable with tensions in {bounds} "
                f"(shortfall {float(self.shortfall):.3g} in units of tension)"
            )
        bad = int(np.sum(~self.feasible))
        first = tuple(int(i) for i in np.argwhere(~self.feasible)[0])
        return (
            f"tau: {bad} of {self.feasible.size} torques not reachable with tensions in {bounds} "
            f"(first at {first})"
        )

    def require(self) -> FloatArray:
        """The tensions; ``ValueError`` with :attr:`reason` if any torque is not reachable."""
        why = self.reason
        if why is not None:
            raise ValueError(why)
        return self.tensions


def _fmt(v: FloatArray) -> str:
    return f"{float(v.flat[0]):g}" if np.all(v == v.flat[0]) else np.array2string(v, precision=3)


def _bound_array(value: npt.ArrayLike, name: str, m: int) -> FloatArray:
    if isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value):
        return np.full(m, float(value))  # the common case, without the array checks
    arr = as_float_array(value, name)
    if arr.ndim > 1 or (arr.ndim == 1 and arr.shape[0] not in (1, m)):
        raise ValueError(f"{name}: expected a number or one bound per cable, shape ({m},), got {arr.shape}")
    out: FloatArray = np.broadcast_to(arr, (m,)).astype(float)
    return out


def _lp_tensions(unit: FloatArray, rhs: FloatArray, lo: FloatArray, hi: FloatArray, ftol: float
                 ) -> tuple[FloatArray, BoolArray, FloatArray]:
    """The two-phase reference programs on scaled systems (``unit (N, n, m)``, ``rhs (N, n)``, bounds
    ``(m,)``): tensions ``(N, m)`` (NaN where infeasible), feasibility and shortfall ``(N,)``."""
    n_sys, n, m = unit.shape
    eye = np.broadcast_to(np.eye(n), (n_sys, n, n))
    blocks = np.concatenate([unit, eye, -eye], axis=2)  # x = [t/scale; s+; s-]
    lo_x = np.concatenate([np.broadcast_to(lo, (n_sys, m)), np.zeros((n_sys, 2 * n))], 1)
    hi_x = np.concatenate([np.broadcast_to(hi, (n_sys, m)), np.full((n_sys, 2 * n), np.inf)], 1)
    # phase 1: smallest shortfall
    cost1 = np.broadcast_to(np.concatenate([np.zeros(m), np.ones(2 * n)]), (n_sys, m + 2 * n))
    x1 = block_lp(blocks, rhs, cost1, lo_x, hi_x)
    slack = np.maximum(x1[:, m:], 0.0)
    short = slack.sum(axis=1)
    feasible = short <= ftol
    tensions = np.full((n_sys, m), np.nan)
    idx = np.flatnonzero(feasible)
    if idx.size:
        # phase 2: least total tension with no more shortfall per joint than phase 1 needed
        cost2 = np.broadcast_to(np.concatenate([np.ones(m), np.zeros(2 * n)]), (idx.size, m + 2 * n))
        hi2 = np.concatenate([hi_x[idx, :m], slack[idx]], 1)
        tensions[idx] = block_lp(blocks[idx], rhs[idx], cost2, lo_x[idx], hi2)[:, :m]
    return tensions, feasible, short


def checked_bounds(t_min: npt.ArrayLike, t_max: npt.ArrayLike, m: int) -> tuple[FloatArray, FloatArray]:
    lo = _bound_array(t_min, "t_min", m)
    hi = _bound_array(t_max, "t_max", m)
    if np.any(lo < 0.0):
        raise ValueError(f"t_min: cable tensions cannot be negative, got {_fmt(lo)}")
    if np.any(hi <= lo):
        raise ValueError(f"t_max: must exceed t_min for every cable, got t_min {_fmt(lo)}, t_max {_fmt(hi)}")
    return lo, hi


def tensions_for_torque(
    structure: npt.ArrayLike,
    tau: npt.ArrayLike,
    t_min: npt.ArrayLike,
    t_max: npt.ArrayLike,
    tol: float = TENSION_FEAS_TOL,
    method: TensionMethod = "auto",
) -> TensionDistribution:
    """Tensions ``t_min ≤ t ≤ t_max`` with ``A t = τ`` and the smallest total tension ``Σ t`` (an LP).

    ``structure (..., n, m)`` (:func:`storm_core.cables.structure_matrix`), ``tau (..., n)`` (batch
    shapes broadcast), ``t_min``, ``t_max``: numbers or ``(m,)`` per cable, finite, ``0 ≤ t_min <
    t_max``. The objective is the 1-norm of the tensions (a linear program, no QP); with ``τ = 0`` and
    ``t_min > 0`` it gives the smallest pretension inside the bounds. Rows of ``A`` are scaled to unit
    norm and tensions by ``max t_max`` first, so ``tol`` is unit-free; a row below ``DEFAULT_RTOL``
    times the largest counts as zero (no cable acts on that joint: only ``τ_j = 0`` is reachable).
    Small chains: the optimal vertex, exactly (``method``, module docstring). Otherwise two batched
    phases (HiGHS): phase 1 finds the smallest torque shortfall within the bounds (a torque is
    *feasible* when its shortfall is at most ``tol · t_max``); phase 2 minimizes ``Σ t`` allowing each
    joint no more shortfall than phase 1 found. Infeasible torques get NaN tensions and a
    :attr:`TensionDistribution.reason`; :meth:`TensionDistribution.require` raises instead.
    """
    a = structure_arrays(structure, "A")
    tq = as_float_array(tau, "tau")
    lo, hi = checked_bounds(t_min, t_max, a.shape[-1])
    return distribute(a, tq, lo, hi, check_tolerance(tol), method)


def distribute(a: FloatArray, tau: FloatArray, lo: FloatArray, hi: FloatArray, ftol: float,
               method: TensionMethod) -> TensionDistribution:
    """:func:`tensions_for_torque` of checked arrays: ``a (..., n, m)``, ``tau (..., n)``, bounds ``(m,)``."""
    n, m = a.shape[-2], a.shape[-1]
    if tau.ndim == 0 or tau.shape[-1] != n:
        raise ValueError(f"tau: expected shape (..., {n}) for a structure matrix of {n} rows, "
                         f"got {tau.shape}")
    if method not in ("auto", "lp"):
        raise ValueError(f"method: must be 'auto' or 'lp', got {method!r}")
    if a.ndim == 2 and tau.ndim == 1:  # one system
        if method == "auto" and m <= 6 and 0 < tension_vertex_count(m, n) and kernel_available():
            one = tensions_compiled(a, tau, lo, hi)  # the exact vertex search in one C call
            if one is not None and one[1]:
                return TensionDistribution(one[0], np.array(True), np.array(0.0), np.array(one[2]), lo, hi)
        batch: tuple[int, ...] = ()
        a_b, tq_b = a[None], tau[None]
    else:
        try:
            batch = np.broadcast_shapes(a.shape[:-2], tau.shape[:-1])
        except ValueError:
            msg = f"tau: batch shape {tau.shape[:-1]} does not broadcast with A's {a.shape[:-2]}"
            raise ValueError(msg) from None
        a_b = np.broadcast_to(a, (*batch, n, m)).reshape(-1, n, m)
        tq_b = np.broadcast_to(tau, (*batch, n)).reshape(-1, n)
    n_sys = a_b.shape[0]
    scale = float(hi.max())
    unit, norms, zero = unit_rows(a_b, DEFAULT_RTOL)
    rhs = tq_b / np.where(zero, 1.0, norms) / scale  # zero rows keep their torque: reachable only if zero
    short = np.zeros(n_sys)
    if method == "auto" and 0 < tension_vertex_count(m, n) <= MAX_VERTICES:
        tensions, feasible = least_tension_vertex(unit, rhs, lo / scale, hi / scale)
    else:
        tensions, feasible = np.full((n_sys, m), np.nan), np.zeros(n_sys, dtype=bool)
    if not feasible.all():  # the rest, and the shortfall of the unreachable torques: the programs
        idx = np.flatnonzero(~feasible)
        lp = _lp_tensions(unit[idx], rhs[idx], lo / scale, hi / scale, ftol)
        tensions[idx], feasible[idx], short[idx] = lp
    tensions = np.clip(tensions * scale, lo, hi)  # NaN stays NaN
    residual = np.abs((a_b @ tensions[:, :, None])[:, :, 0] - tq_b).max(axis=1)
    return TensionDistribution(
        tensions=tensions.reshape(*batch, m),
        feasible=feasible.reshape(batch),
        shortfall=(np.where(feasible, 0.0, short) * scale).reshape(batch),
        residual=residual.reshape(batch),
        t_min=lo,
        t_max=hi,
    )


def tensions_for_wrench(
    joint_twists: Screw | npt.ArrayLike,
    structure: npt.ArrayLike,
    wrench: Screw | npt.ArrayLike,
    link: npt.ArrayLike,
    t_min: npt.ArrayLike,
    t_max: npt.ArrayLike,
    tol: float = TENSION_FEAS_TOL,
    method: TensionMethod = "auto",
) -> TensionDistribution:
    """Tensions that hold the external ``wrench`` on link ``link`` (``1..n``) in static equilibrium.

    Solves ``A t = τ_req`` with ``τ_req = torques_for_wrench(joint_twists, wrench, link)`` by
    :func:`tensions_for_torque` (least total tension within ``[t_min, t_max]``). ``joint_twists
    (..., n, 6)`` must be the twists ``structure (..., n, m)`` was built from.
    """
    a = structure_arrays(structure, "A")
    tw = screw_rows(joint_twists, "joint_twists")
    if tw.ndim < 2 or tw.shape[-2] != a.shape[-2]:
        raise ValueError(
            f"joint_twists: {tw.shape[-2] if tw.ndim >= 2 else 0} joints, but A has {a.shape[-2]} rows"
        )
    tau = torques_for_wrench(tw, wrench, link)
    return tensions_for_torque(a, tau, t_min, t_max, tol, method)


__all__ = ["TENSION_FEAS_TOL", "TensionDistribution", "TensionMethod", "tensions_for_torque",
           "tensions_for_wrench"]
