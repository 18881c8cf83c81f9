"""The reference linear programs of force closure and tension distribution (``scipy.optimize.linprog``,
HiGHS), batched as one block-diagonal program per call.

These are the oracle the exact vertex solutions of :mod:`storm_core.cables._vertex` are tested against,
and the path for systems too large (or too degenerate) for those. scipy.sparse and scipy.optimize are
imported where the programs are built: they take about half a second to import, which ``import
storm_core`` should not pay for.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from storm_core._validate import BoolArray, FloatArray

if TYPE_CHECKING:
    from scipy import sparse


def _block_diagonal(blocks: FloatArray) -> sparse.csr_matrix:
    """Sparse block-diagonal matrix ``(N r, N v)`` of ``blocks (N, r, v)``, built without a loop over N."""
    from scipy import sparse

    n_sys, r, v = blocks.shape
    rows = np.broadcast_to(np.arange(r)[None, :, None] + r * np.arange(n_sys)[:, None, None], blocks.shape)
    cols = np.broadcast_to(np.arange(v)[None, None, :] + v * np.arange(n_sys)[:, None, None], blocks.shape)
    keep = blocks != 0.0
    return sparse.csr_matrix((blocks[keep], (rows[keep], cols[keep])), shape=(r * n_sys, v * n_sys))


def positive_null_lp(null: FloatArray, valid: BoolArray) -> FloatArray:
    """Coefficients ``c (N, k)`` maximizing ``min(N c)`` subject to ``N c ≤ 1`` for every system at once.

    ``null (N, m, k)``: null-space basis in the columns (``valid (N, k)`` marks the real ones; the others
    are held at 0). One block-diagonal LP: blocks are independent and the objective is their sum, so each
    block is at its own optimum. Variables per block ``[c (k); s]``: maximize ``s`` with ``s ≤ (N c)_r ≤
    1``. ``c = 0, s = 0`` is always feasible and ``s ≤ 1``, so the LP is feasible and bounded.
    """
    from scipy.optimize import linprog

    n_sys, m, k = null.shape
    nv = k + 1
    block = np.zeros((n_sys, 2 * m, nv))
    block[:, :m, :k] = -null
    block[:, :m, k] = 1.0
    block[:, m:, :k] = null
    a_ub = _block_diagonal(block)
    b_ub = np.tile(np.concatenate([np.zeros(m), np.ones(m)]), n_sys)
    cost = np.tile(np.concatenate([np.zeros(k), [-1.0]]), n_sys)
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
    out: FloatArray = x[:, :k]
    return out


def block_lp(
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


__all__ = ["block_lp", "positive_null_lp"]
