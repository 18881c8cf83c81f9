"""Cable-driven open chains: cable wrenches, the structure matrix, force closure, tension distribution.

After STORM section III-D (multi-link cable-driven robots) and Mustafa & Agrawal, "On the
force-closure analysis of n-DOF cable-driven open chains based on reciprocal screw theory",
IEEE T-RO 28(1), 2012. Pure functions on arrays and screws; the mechanism classes call them.

Conventions (screws as in :mod:`storm_core.screws._convention`):

* A serial chain of ``n`` joints numbered from the base: joint ``j`` joins link ``j - 1`` (link
  ``-1`` is the base) to link ``j``, so link ``L`` is moved by joints ``0..L``. ``joint_twists``
  ``(n, 6)`` are the unit joint twists in the world frame at the current configuration.
* Cable ``i`` runs from its anchor (on the base, or on link ``k < L``) to its attachment point on
  link ``L``. Under unit tension it pulls link ``L`` with the zero-pitch unit wrench along the
  cable, from the attachment point toward the anchor, through the attachment point
  (:func:`cable_wrench`); the anchor link feels the opposite wrench.
* Joint torques are generalized forces: the torque a wrench ``w`` on link ``L`` applies about joint
  ``j ≤ L`` is the power of ``w`` on the unit joint twist, ``$_j ∘ w`` (eq. 3); for a revolute
  joint this is ``((p − c_j) × f) · z_j`` for a force ``f`` through ``p``; for a prismatic joint
  it is the force along the slide. Joints beyond ``L`` feel nothing.
* The structure matrix ``A (n, m)`` maps cable tensions ``t (m,)`` to the joint torques the
  cables apply, ``τ = A t``. Static equilibrium under an external wrench needs ``A t = τ_req``
  with ``τ_req`` from :func:`torques_for_wrench`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from storm_core._tolerances import DEFAULT_RTOL, NEAR_SINGULAR_FACTOR
from storm_core._validate import BoolArray, FloatArray, IntArray, as_float_array, as_vector3, check_tolerance
from storm_core.screws._convention import reciprocal_product_array
from storm_core.screws._rank import RankDecision
from storm_core.screws._screw import Screw, Wrench

# scipy.sparse and scipy.optimize are imported where the LPs are built: they take about half a second
# to import, which `import storm_core` should not pay for.
if TYPE_CHECKING:
    from scipy import sparse

#: A positive null vector counts only when its min/max tension ratio exceeds this (see :func:`force_closure`).
CLOSURE_MARGIN_TOL = 1e-9

#: Torque residual allowed by :func:`tensions_for_torque`, relative to ``t_max`` times each row of ``A``.
TENSION_FEAS_TOL = 1e-8

#: A cable shorter than this times the size of its end points counts as zero length.
_ZERO_LENGTH = 1e-12


# ---- cable wrenches and the structure matrix ---------------------------------------------------
def cable_wrench(anchor: npt.ArrayLike, attachment: npt.ArrayLike) -> Wrench:
    """Unit wrench of a cable under unit tension on the link it pulls (zero pitch).

    ``[u; p × u]`` with ``p`` the attachment point and ``u = (anchor − p)/|anchor − p|``: a pure
    force along the cable toward the anchor, through the attachment point (eq. 1 with ``h = 0``).
    Shapes ``anchor (..., 3)``, ``attachment (..., 3)`` (broadcasting) → ``Wrench (..., 6)``.
    """
    a = as_vector3(anchor, "anchor")
    p = as_vector3(attachment, "attachment")
    a, p = np.broadcast_arrays(a, p)
    d = a - p
    length = np.linalg.norm(d, axis=-1)
    size = np.maximum(1.0, np.maximum(np.linalg.norm(a, axis=-1), np.linalg.norm(p, axis=-1)))
    short = length <= _ZERO_LENGTH * size
    if np.any(short):
        where = "" if short.ndim == 0 else f" at index {tuple(int(i) for i in np.argwhere(short)[0])}"
        raise ValueError(f"anchor: zero-length cable{where} (the anchor coincides with the attachment point)")
    u = d / length[..., None]
    return Wrench(np.concatenate([u, np.cross(p, u)], axis=-1))


def _screw_rows(value: Screw | npt.ArrayLike, name: str) -> FloatArray:
    if isinstance(value, Screw):
        return value.coords
    return as_float_array(value, name, last_dim=6)


def _link_indices(value: npt.ArrayLike, name: str, m: int, low: int, high: int) -> IntArray:
    """Integer indices ``(m,)`` in ``[low, high]``."""
    arr = np.asarray(value)
    if arr.ndim == 0:
        arr = np.full(m, arr)
    if arr.shape != (m,):
        raise ValueError(f"{name}: expected one link index per cable, shape ({m},), got {arr.shape}")
    if arr.size and not (np.issubdtype(arr.dtype, np.integer) or np.all(np.mod(arr, 1) == 0)):
        raise ValueError(f"{name}: link indices must be integers, got {arr.tolist()}")
    out = arr.astype(np.int64)
    bad = (out < low) | (out > high)
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{name}: cable {i} has link index {int(out[i])}, outside [{low}, {high}]")
    return out


def structure_matrix(
    joint_twists: Screw | npt.ArrayLike,
    cable_wrenches: Screw | npt.ArrayLike,
    links: npt.ArrayLike,
    anchor_links: npt.ArrayLike | None = None,
) -> FloatArray:
    """Structure matrix ``A (..., n, m)`` of a cable-driven serial chain: ``τ = A t``.

    ``A[j, i] = $_j ∘ w_i`` (eq. 3) when cable ``i`` acts across joint ``j``, that is
    ``anchor_links[i] < j ≤ links[i]``, else 0. ``τ`` is the torque the cables apply about each
    joint (the generalized force on the joint's unit twist) under tensions ``t ≥ 0``.

    ``joint_twists (..., n, 6)``: unit joint twists from the base, world frame; ``cable_wrenches
    (..., m, 6)``: unit cable wrenches on the links they pull (:func:`cable_wrench`; a single joint
    or cable may be given as ``(6,)``); ``links (m,)``:
    index of the link each cable is attached to (``0..n-1``); ``anchor_links (m,)``: link holding
    each cable's anchor, ``-1`` (the base, the default) up to ``links[i] - 1`` — a cable between two
    links pulls the anchor link back with ``−w_i``, which cancels its action on joints up to the
    anchor link (Mustafa & Agrawal 2012). Batch shapes of the twists and wrenches broadcast.
    """
    tw = _screw_rows(joint_twists, "joint_twists")
    wr = _screw_rows(cable_wrenches, "cable_wrenches")
    tw, wr = (x[None] if x.ndim == 1 else x for x in (tw, wr))  # one joint / one cable
    if tw.ndim < 2 or tw.shape[-2] == 0:
        raise ValueError(f"joint_twists: expected shape (..., n, 6) with n >= 1, got {tw.shape}")
    if wr.ndim < 2 or wr.shape[-2] == 0:
        raise ValueError(f"cable_wrenches: expected shape (..., m, 6) with m >= 1, got {wr.shape}")
    n, m = tw.shape[-2], wr.shape[-2]
    try:
        np.broadcast_shapes(tw.shape[:-2], wr.shape[:-2])
    except ValueError:
        raise ValueError(
            f"cable_wrenches: batch shape {wr.shape[:-2]} does not broadcast with "
            f"joint_twists {tw.shape[:-2]}"
        ) from None
    last = _link_indices(links, "links", m, 0, n - 1)
    first = _link_indices(-1 if anchor_links is None else anchor_links, "anchor_links", m, -1, n - 2)
    same = first >= last
    if np.any(same):
        i = int(np.flatnonzero(same)[0])
        raise ValueError(
            f"anchor_links: cable {i} is anchored on link {int(first[i])}, not before its attachment link "
            f"{int(last[i])}"
        )
    joints = np.arange(n)[:, None]
    acts = (joints > first[None, :]) & (joints <= last[None, :])  # (n, m)
    prod = reciprocal_product_array(tw[..., :, None, :], wr[..., None, :, :])  # (..., n, m)
    out: FloatArray = np.where(acts, prod, 0.0)
    return out


def torques_for_wrench(
    joint_twists: Screw | npt.ArrayLike, wrench: Screw | npt.ArrayLike, link_index: npt.ArrayLike
) -> FloatArray:
    """Joint torques ``(..., n)`` holding an external ``wrench`` on link ``link_index`` in static equilibrium.

    ``τ_j = −($_j ∘ w)`` for ``j ≤ link_index``, 0 beyond: the torque the actuators or cables must
    supply to balance ``w``, the wrench the environment applies to the link. For a force ``F`` at a
    point this is ``τ = −Jᵀ F`` with ``J`` the point's (linear-velocity) Jacobian.
    ``joint_twists (..., n, 6)``, ``wrench (..., 6)``, ``link_index`` an int or ``(...)`` ints in ``0..n-1``.
    """
    tw = _screw_rows(joint_twists, "joint_twists")
    w = _screw_rows(wrench, "wrench")
    if tw.ndim < 2 or tw.shape[-2] == 0:
        raise ValueError(f"joint_twists: expected shape (..., n, 6) with n >= 1, got {tw.shape}")
    n = tw.shape[-2]
    idx = np.asarray(link_index)
    if idx.size and not (np.issubdtype(idx.dtype, np.integer) or np.all(np.mod(idx, 1) == 0)):
        raise ValueError(f"link_index: must be an integer link index, got {link_index!r}")
    idx = idx.astype(np.int64)
    if np.any((idx < 0) | (idx > n - 1)):
        raise ValueError(f"link_index: {idx.tolist()} outside [0, {n - 1}]")
    try:
        prod = reciprocal_product_array(tw, w[..., None, :])  # (..., n)
        mask = np.arange(n) <= idx[..., None]
        out: FloatArray = np.where(mask, -prod, 0.0)
    except ValueError:
        raise ValueError(
            f"wrench: batch shape {w.shape[:-1]} does not broadcast with joint_twists {tw.shape[:-2]} "
            f"and link_index {idx.shape}"
        ) from None
    return out


# ---- force closure -----------------------------------------------------------------------------
def _structure_arrays(a: npt.ArrayLike, name: str = "A") -> FloatArray:
    arr = as_float_array(a, name)
    if arr.ndim < 2 or arr.shape[-2] == 0 or arr.shape[-1] == 0:
        raise ValueError(f"{name}: expected a structure matrix (..., n, m) with n, m >= 1, got {arr.shape}")
    return arr


def _unit_rows(a: FloatArray, tol: float) -> tuple[FloatArray, FloatArray, BoolArray]:
    """Rows of ``a (..., n, m)`` scaled to unit norm, row norms ``(..., n)`` and zero rows ``(..., n)``.

    Scaling a joint's row changes neither the null space nor the rank, and removes the units
    (metres for a revolute joint's row, none for a prismatic joint's). A row whose norm is at most
    ``tol`` times the largest row norm of its matrix is rounding noise (a cable through the joint
    axis) and is set to zero rather than blown up to unit norm.
    """
    big = np.max(np.abs(a), axis=-1, keepdims=True)
    norms = big[..., 0] * np.linalg.norm(a / np.where(big > 0.0, big, 1.0), axis=-1)  # no underflow
    top = norms.max(axis=-1, keepdims=True)
    zero = norms <= tol * top
    safe = np.where(zero, 1.0, norms)
    out: FloatArray = np.where(zero[..., None], 0.0, a / safe[..., None])
    return out, norms, zero


def _block_diagonal(blocks: FloatArray) -> sparse.csr_matrix:
    """Sparse block-diagonal matrix ``(N r, N v)`` of ``blocks (N, r, v)``, built without a loop over N."""
    from scipy import sparse

    n_sys, r, v = blocks.shape
    rows = np.broadcast_to(np.arange(r)[None, :, None] + r * np.arange(n_sys)[:, None, None], blocks.shape)
    cols = np.broadcast_to(np.arange(v)[None, None, :] + v * np.arange(n_sys)[:, None, None], blocks.shape)
    keep = blocks != 0.0
    return sparse.csr_matrix((blocks[keep], (rows[keep], cols[keep])), shape=(r * n_sys, v * n_sys))


def _positive_null_lp(null: FloatArray, valid: BoolArray) -> FloatArray:
    """Coefficients ``c (N, m)`` maximizing ``min(N c)`` subject to ``N c ≤ 1`` for every system at once.

    ``null (N, m, m)``: null-space basis in the columns (``valid (N, m)`` marks the real ones). One
    block-diagonal LP: blocks are independent and the objective is their sum, so each block is at
    its own optimum. Variables per block ``[c (m); s]``: maximize ``s`` with ``s ≤ (N c)_r ≤ 1``.
    ``c = 0, s = 0`` is always feasible and ``s ≤ 1``, so the LP is feasible and bounded.
    """
    from scipy.optimize import linprog

    n_sys, m = null.shape[0], null.shape[1]
    nv = m + 1
    block = np.zeros((n_sys, 2 * m, nv))
    block[:, :m, :m] = -null
    block[:, :m, m] = 1.0
    block[:, m:, :m] = null
    a_ub = _block_diagonal(block)
    b_ub = np.tile(np.concatenate([np.zeros(m), np.ones(m)]), n_sys)
    cost = np.tile(np.concatenate([np.zeros(m), [-1.0]]), n_sys)
    lo = np.where(valid, -np.inf, 0.0)
    hi = np.where(valid, np.inf, 0.0)
    bounds = np.stack(
        [np.concatenate([lo, np.full((n_sys, 1), -np.inf)], 1).ravel(),
         np.concatenate([hi, np.ones((n_sys, 1))], 1).ravel()],
        axis=1,
    )
    res = linprog(cost, A_ub=a_ub, b_ub=b_ub, bounds=bounds, method="highs")
    if res.status != 0 or res.x is None:  # pragma: no cover - the LP is feasible and bounded by construction
        raise RuntimeError(f"force closure LP failed: {res.message}")
    x: FloatArray = np.asarray(res.x, dtype=float).reshape(n_sys, nv)
    out: FloatArray = x[:, :m]
    return out


def _check_bounds(tension_bounds: Sequence[float] | None) -> tuple[float, float] | None:
    if tension_bounds is None:
        return None
    try:
        lo, hi = (float(v) for v in tension_bounds)
    except (TypeError, ValueError):
        raise ValueError(f"tension_bounds: expected (t_min, t_max), got {tension_bounds!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo < 0.0 or hi <= lo:
        raise ValueError(f"tension_bounds: need finite 0 <= t_min < t_max, got ({lo!r}, {hi!r})")
    return lo, hi


@dataclass(frozen=True)
class ForceClosure:
    """Force-closure analysis of one cable-driven chain (see :func:`force_closure`).

    ``null_vector (m,)``: the null vector of ``A`` with the largest min/max tension ratio, scaled to
    largest entry 1 (zeros when ``A`` has no null space); ``margin``: that ratio, ``min t / max t``
    (positive exactly when the tensions can all be positive, 1 when they can all be equal, 0 up to
    rounding otherwise); ``reason``: why the chain is not force-closed, ``None`` when it is.
    """

    force_closed: bool
    n_joints: int
    n_cables: int
    enough_cables: bool
    rank_decision: RankDecision
    full_rank: bool
    null_vector: FloatArray
    margin: float
    positive: bool
    margin_tol: float
    tension_bounds: tuple[float, float] | None
    fits_bounds: bool | None
    reason: str | None

    @property
    def rank(self) -> int:
        """Rank of the structure matrix (row-normalized, decided with ``rank_decision.tol``)."""
        return self.rank_decision.rank

    @property
    def near_boundary(self) -> bool:
        """True when the rank decision is near-singular or the margin is within 1000× ``margin_tol``."""
        return self.rank_decision.near_singular or abs(self.margin) < NEAR_SINGULAR_FACTOR * self.margin_tol

    def __str__(self) -> str:
        head = "force-closed" if self.force_closed else f"not force-closed: {self.reason}"
        return (
            f"{head} ({self.n_cables} cables, {self.n_joints} joints, {self.rank_decision}, "
            f"tension margin {self.margin:.4g})"
        )


@dataclass(frozen=True)
class BatchForceClosure:
    """Force-closure analysis of N chains with the same ``n`` and ``m``; :meth:`result` gives one.

    Arrays: ``force_closed``, ``full_rank``, ``positive`` ``(N,)`` bool; ``ranks (N,)``;
    ``smallest_kept``, ``largest_dropped`` ``(N,)`` relative singular values of the row-normalized
    ``A``; ``null_vectors (N, m)``; ``margins (N,)``; ``fits_bounds (N,)`` (all True without bounds).
    """

    n_joints: int
    n_cables: int
    ranks: IntArray
    smallest_kept: FloatArray
    largest_dropped: FloatArray
    null_vectors: FloatArray
    margins: FloatArray
    tol: float
    margin_tol: float
    tension_bounds: tuple[float, float] | None
    fits_bounds: BoolArray
    zero_rows: BoolArray

    @property
    def enough_cables(self) -> bool:
        """``m ≥ n + 1``: fewer cables than that can never be force-closed (tensions are one-sided)."""
        return self.n_cables >= self.n_joints + 1

    @property
    def full_rank(self) -> BoolArray:
        out: BoolArray = self.ranks == self.n_joints
        return out

    @property
    def positive(self) -> BoolArray:
        out: BoolArray = self.margins > self.margin_tol
        return out

    @property
    def force_closed(self) -> BoolArray:
        out: BoolArray = self.enough_cables & self.full_rank & self.positive & self.fits_bounds
        return out

    def __len__(self) -> int:
        return int(self.ranks.shape[0])

    def reason(self, i: int) -> str | None:
        """Why system ``i`` is not force-closed (failed checks joined by ``"; "``), or ``None``."""
        n, m = self.n_joints, self.n_cables
        parts: list[str] = []
        if not self.enough_cables:
            parts.append(f"only {m} cables for {n} DOF: need at least {n + 1}")
        if not self.full_rank[i]:
            missing = np.flatnonzero(self.zero_rows[i])
            joints = ", ".join(str(int(j)) for j in missing)
            extra = f" (no cable has a moment about joint {joints})" if missing.size else ""
            parts.append(
                f"rank {int(self.ranks[i])} < {n}: the cables cannot produce every joint torque{extra}"
            )
        if not self.positive[i]:
            parts.append(
                "no strictly positive null vector: tensions cannot all be positive "
                f"(best min/max tension ratio {float(self.margins[i]):.3g})"
            )
        elif not self.fits_bounds[i] and self.tension_bounds is not None:
            lo, hi = self.tension_bounds
            parts.append(
                f"tension margin {float(self.margins[i]):.3g} does not exceed t_min/t_max = {lo / hi:.3g}: "
                "no internal tension state fits the bounds"
            )
        return "; ".join(parts) if parts else None

    def result(self, i: int) -> ForceClosure:
        """The analysis of system ``i``."""
        decision = RankDecision(
            int(self.ranks[i]), self.tol, float(self.smallest_kept[i]), float(self.largest_dropped[i]), 1.0
        )
        vec = np.array(self.null_vectors[i])
        vec.setflags(write=False)
        return ForceClosure(
            force_closed=bool(self.force_closed[i]),
            n_joints=self.n_joints,
            n_cables=self.n_cables,
            enough_cables=self.enough_cables,
            rank_decision=decision,
            full_rank=bool(self.full_rank[i]),
            null_vector=vec,
            margin=float(self.margins[i]),
            positive=bool(self.positive[i]),
            margin_tol=self.margin_tol,
            tension_bounds=self.tension_bounds,
            fits_bounds=None if self.tension_bounds is None else bool(self.fits_bounds[i]),
            reason=self.reason(i),
        )


def batch_force_closure(
    structure: npt.ArrayLike,
    tol: float = DEFAULT_RTOL,
    tension_bounds: Sequence[float] | None = None,
    margin_tol: float = CLOSURE_MARGIN_TOL,
) -> BatchForceClosure:
    """Force closure of N structure matrices ``(N, n, m)`` with one SVD batch and one LP (no loop over N).

    See :func:`force_closure` for the checks and the parameters.
    """
    a = _structure_arrays(structure, "A")
    if a.ndim != 3:
        raise ValueError(f"A: expected shape (N, n, m), got {a.shape}")
    t = check_tolerance(tol)
    mt = check_tolerance(margin_tol, "margin_tol")
    bounds = _check_bounds(tension_bounds)
    n_sys, n, m = a.shape
    unit, _, zero_rows = _unit_rows(a, t)
    _, sv, vh = np.linalg.svd(unit, full_matrices=True)  # sv (N, min(n, m)), vh (N, m, m)
    smax = sv[:, :1]
    rel = np.where(smax > 0.0, sv / np.where(smax > 0.0, smax, 1.0), 0.0)
    ranks = np.sum(rel > t, axis=1).astype(np.int64)
    cols = np.arange(sv.shape[1])[None, :]
    kept = np.where(cols < ranks[:, None], rel, np.inf).min(axis=1)
    dropped = np.where(cols >= ranks[:, None], rel, 0.0).max(axis=1)
    valid = np.arange(m)[None, :] >= ranks[:, None]  # rows rank.. of vh span the null space
    null = np.where(valid[:, None, :], np.swapaxes(vh, 1, 2), 0.0)  # basis in the columns
    coef = _positive_null_lp(null, valid)
    vec = np.einsum("nij,nj->ni", null, coef)
    top = vec.max(axis=1)
    scale = np.where(top > 0.0, top, 1.0)
    vec = np.where(top[:, None] > 0.0, vec / scale[:, None], 0.0)
    vec = np.where(np.abs(vec) < 4 * np.finfo(float).eps, 0.0, vec)
    margins = np.where(top > 0.0, vec.min(axis=1), 0.0)
    fits = np.ones(n_sys, dtype=bool) if bounds is None else margins > bounds[0] / bounds[1] + mt
    vec.setflags(write=False)
    return BatchForceClosure(
        n_joints=n,
        n_cables=m,
        ranks=ranks,
        smallest_kept=kept,
        largest_dropped=dropped,
        null_vectors=vec,
        margins=margins,
        tol=t,
        margin_tol=mt,
        tension_bounds=bounds,
        fits_bounds=fits,
        zero_rows=zero_rows,
    )


def force_closure(
    structure: npt.ArrayLike,
    tol: float = DEFAULT_RTOL,
    tension_bounds: Sequence[float] | None = None,
    margin_tol: float = CLOSURE_MARGIN_TOL,
) -> ForceClosure:
    """Force closure of a cable-driven chain from its structure matrix ``A (n, m)`` (Mustafa & Agrawal 2012).

    The chain is force-closed — the cables can balance any joint torque with positive tensions —
    exactly when (i) ``m ≥ n + 1``, (ii) ``rank A = n`` and (iii) ``A`` has a strictly positive null
    vector (tensions that load no joint). The rank is decided on ``A`` with unit rows (unit-free),
    keeping singular values above ``tol · σ_max`` (as :class:`RankDecision`). For (iii) a linear
    program over the null space ``t = N c`` maximizes the smallest tension with the largest at most
    1 (``scipy.optimize.linprog``, HiGHS); the margin is ``min t / max t`` of the optimal vector,
    recomputed from it, and must exceed ``margin_tol``. With ``tension_bounds=(t_min, t_max)``, a
    null vector must also fit the bounds, i.e. ``margin > t_min / t_max``, so that zero torque can be
    held with tensions inside them (per-cable bounds: :func:`tensions_for_torque` with ``tau = 0``).
    """
    a = _structure_arrays(structure, "A")
    if a.ndim != 2:
        raise ValueError(f"A: expected shape (n, m), got {a.shape}; use batch_force_closure for a batch")
    return batch_force_closure(a[None], tol, tension_bounds, margin_tol).result(0)


# ---- tension distribution ----------------------------------------------------------------------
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
    arr = as_float_array(value, name)
    if arr.ndim > 1 or (arr.ndim == 1 and arr.shape[0] not in (1, m)):
        raise ValueError(f"{name}: expected a number or one bound per cable, shape ({m},), got {arr.shape}")
    out: FloatArray = np.broadcast_to(arr, (m,)).astype(float)
    return out


def _block_lp(
    a_blocks: FloatArray, b_eq: FloatArray, cost: FloatArray, lo: FloatArray, hi: FloatArray
) -> FloatArray:
    """Solve N independent LPs ``min cost·x, a x = b, lo ≤ x ≤ hi`` as one block-diagonal LP.

    Shapes: ``a_blocks (N, r, v)``, ``b_eq (N, r)``, ``cost``/``lo``/``hi`` ``(N, v)``. Returns ``x (N, v)``.
    """
    from scipy.optimize import linprog

    n_sys, _, v = a_blocks.shape
    bounds = np.stack([lo.ravel(), hi.ravel()], 1)
    a_eq = _block_diagonal(a_blocks)
    res = linprog(cost.ravel(), A_eq=a_eq, b_eq=b_eq.ravel(), bounds=bounds, method="highs")
    if res.status != 0 or res.x is None:  # pragma: no cover - both phases are feasible and bounded
        raise RuntimeError(f"tension LP failed: {res.message}")
    out: FloatArray = np.asarray(res.x, dtype=float).reshape(n_sys, v)
    return out


def tensions_for_torque(
    structure: npt.ArrayLike,
    tau: npt.ArrayLike,
    t_min: npt.ArrayLike,
    t_max: npt.ArrayLike,
    tol: float = TENSION_FEAS_TOL,
) -> TensionDistribution:
    """Tensions ``t_min ≤ t ≤ t_max`` with ``A t = τ`` and the smallest total tension ``Σ t`` (an LP).

    ``structure (..., n, m)`` (:func:`structure_matrix`), ``tau (..., n)`` (batch shapes broadcast),
    ``t_min``, ``t_max``: numbers or ``(m,)`` per cable, finite, ``0 ≤ t_min < t_max``. The
    objective is the 1-norm of the tensions (a linear program, no QP); with ``τ = 0`` and
    ``t_min > 0`` it gives the smallest pretension inside the bounds. Two batched phases (HiGHS):
    phase 1 finds the smallest torque shortfall within the bounds (always feasible; a torque is
    *feasible* when its shortfall is at most ``tol · t_max``); phase 2 minimizes ``Σ t`` allowing each
    joint no more shortfall than phase 1 found. Rows of ``A`` are scaled to unit norm and tensions
    by ``max t_max`` first, so ``tol`` is unit-free; a row below ``DEFAULT_RTOL`` times the largest
    counts as zero (no cable acts on that joint: only ``τ_j = 0`` is reachable). Infeasible torques
    get NaN tensions and a :attr:`TensionDistribution.reason`; :meth:`TensionDistribution.require`
    raises instead.
    """
    a = _structure_arrays(structure, "A")
    m = a.shape[-1]
    n = a.shape[-2]
    tq = as_float_array(tau, "tau")
    if tq.ndim == 0 or tq.shape[-1] != n:
        raise ValueError(f"tau: expected shape (..., {n}) for a structure matrix of {n} rows, got {tq.shape}")
    lo = _bound_array(t_min, "t_min", m)
    hi = _bound_array(t_max, "t_max", m)
    if np.any(lo < 0.0):
        raise ValueError(f"t_min: cable tensions cannot be negative, got {_fmt(lo)}")
    if np.any(hi <= lo):
        raise ValueError(f"t_max: must exceed t_min for every cable, got t_min {_fmt(lo)}, t_max {_fmt(hi)}")
    ftol = check_tolerance(tol)
    try:
        batch = np.broadcast_shapes(a.shape[:-2], tq.shape[:-1])
    except ValueError:
        msg = f"tau: batch shape {tq.shape[:-1]} does not broadcast with A's {a.shape[:-2]}"
        raise ValueError(msg) from None
    a_b = np.broadcast_to(a, (*batch, n, m)).reshape(-1, n, m)
    tq_b = np.broadcast_to(tq, (*batch, n)).reshape(-1, n)
    n_sys = a_b.shape[0]
    scale = float(hi.max())
    unit, norms, zero = _unit_rows(a_b, DEFAULT_RTOL)
    safe = np.where(zero, 1.0, norms)
    rhs = tq_b / safe / scale  # zero rows keep their torque: reachable only if it is zero
    eye = np.broadcast_to(np.eye(n), (n_sys, n, n))
    blocks = np.concatenate([unit, eye, -eye], axis=2)  # x = [t/scale; s+; s-]
    lo_x = np.concatenate([np.broadcast_to(lo / scale, (n_sys, m)), np.zeros((n_sys, 2 * n))], 1)
    hi_x = np.concatenate([np.broadcast_to(hi / scale, (n_sys, m)), np.full((n_sys, 2 * n), np.inf)], 1)
    # phase 1: smallest shortfall
    cost1 = np.broadcast_to(np.concatenate([np.zeros(m), np.ones(2 * n)]), (n_sys, m + 2 * n))
    x1 = _block_lp(blocks, rhs, cost1, lo_x, hi_x)
    slack = np.maximum(x1[:, m:], 0.0)
    short = slack.sum(axis=1)
    feasible = short <= ftol
    tensions = np.full((n_sys, m), np.nan)
    residual = np.full(n_sys, np.nan)
    idx = np.flatnonzero(feasible)
    if idx.size:
        # phase 2: least total tension with no more shortfall per joint than phase 1 needed
        cost2 = np.broadcast_to(np.concatenate([np.ones(m), np.zeros(2 * n)]), (idx.size, m + 2 * n))
        hi2 = np.concatenate([hi_x[idx, :m], slack[idx]], 1)
        x2 = _block_lp(blocks[idx], rhs[idx], cost2, lo_x[idx], hi2)
        t = np.clip(x2[:, :m] * scale, lo, hi)
        tensions[idx] = t
        residual[idx] = np.abs(np.einsum("kij,kj->ki", a_b[idx], t) - tq_b[idx]).max(axis=1)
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
    link_index: npt.ArrayLike,
    t_min: npt.ArrayLike,
    t_max: npt.ArrayLike,
    tol: float = TENSION_FEAS_TOL,
) -> TensionDistribution:
    """Tensions that hold the external ``wrench`` on link ``link_index`` in static equilibrium.

    Solves ``A t = τ_req`` with ``τ_req = torques_for_wrench(joint_twists, wrench, link_index)`` by
    :func:`tensions_for_torque` (least total tension within ``[t_min, t_max]``). ``joint_twists
    (..., n, 6)`` must be the twists ``structure (..., n, m)`` was built from.
    """
    a = _structure_arrays(structure, "A")
    tw = _screw_rows(joint_twists, "joint_twists")
    if tw.ndim < 2 or tw.shape[-2] != a.shape[-2]:
        raise ValueError(
            f"joint_twists: {tw.shape[-2] if tw.ndim >= 2 else 0} joints, but A has {a.shape[-2]} rows"
        )
    tau = torques_for_wrench(tw, wrench, link_index)
    return tensions_for_torque(a, tau, t_min, t_max, tol)
