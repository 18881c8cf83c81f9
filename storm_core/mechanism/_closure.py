"""Loop closure (STORM Sec. II-E): damped Gauss-Newton on the closure residual of a compiled
:class:`~storm_core.mechanism._kinematics.Program`, batched over configurations.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from storm_core._validate import FloatArray, IntArray
from storm_core.mechanism._kinematics import Program

#: Up to this many free coordinates a closure step solves the normal equations dense (batched over the
#: configurations); above, as one sparse system (block-diagonal over the configurations, scipy.sparse):
#: the Jacobian of a parallel mechanism has a leg's columns in its closure's rows only (and the first
#: leg's in all), so the work grows with the number of legs, not with its cube.
DENSE_CLOSURE = 96


def _lm_step(
    program: Program, qa: FloatArray, free: IntArray, lam: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """The residual ``(M, 6 P)`` at ``qa (M, nq)`` and the damped Gauss-Newton steps ``(M, n_free)``:
    ``(JᵀJ + λ (1 + |J|²/n) I) Δ = −Jᵀ r`` per configuration (see :func:`solve_closure`)."""
    m, p = qa.shape[0], program.closures.shape[0]
    g = program.poses(qa)
    nf = free.size
    if nf <= DENSE_CLOSURE:
        ra, jac = program.linearize(g)
        ra = ra.reshape(m, 6 * p)
        jac = jac.reshape(m, 6 * p, program.nq)[:, :, free]
        jt = np.swapaxes(jac, 1, 2)
        jtj = jt @ jac
        damp = lam * (1.0 + np.trace(jtj, axis1=1, axis2=2) / nf)
        rhs = -np.einsum("nij,nj->ni", jt, ra)
        step: FloatArray = np.linalg.solve(jtj + damp[:, None, None] * np.eye(nf), rhs[..., None])[..., 0]
        return ra, step
    from scipy.sparse import csc_matrix, diags
    from scipy.sparse.linalg import splu

    r, vals = program.linearize_terms(g)
    ra = r.reshape(m, 6 * p)
    column = np.full(program.nq, -1, np.int64)
    column[free] = np.arange(nf)
    pt, kt, _ = program.closure_terms.T
    cols = column[program.coord[kt]]
    keep = cols >= 0  # terms of fixed coordinates are no columns
    data = vals[:, keep, :]  # (M, E, 6)
    at = np.arange(m)[:, None, None]
    rows = at * (6 * p) + 6 * pt[keep][None, :, None] + np.arange(6)[None, None, :]
    cc = np.broadcast_to(at * nf + cols[keep][None, :, None], rows.shape)
    jac = csc_matrix((data.ravel(), (rows.ravel(), cc.ravel())), shape=(m * 6 * p, m * nf))
    damp = lam * (1.0 + np.einsum("mei,mei->m", data, data) / nf)
    lhs = (jac.T @ jac + diags(np.repeat(damp, nf))).tocsc()
    # symmetric positive definite (λ > 0): a symmetric ordering and no pivoting keep the fill of the
    # arrow (the first leg's columns meet every closure) small; partial pivoting would spread it
    lu = splu(lhs, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    step = np.asarray(lu.solve(-(jac.T @ ra.reshape(-1))), float)
    return ra, step.reshape(m, nf)


def solve_closure(
    program: Program,
    q0: FloatArray,
    free: IntArray,
    tol: float,
    max_iter: int,
) -> tuple[FloatArray, FloatArray, npt.NDArray[np.bool_], int]:
    """Damped Gauss-Newton (Levenberg-Marquardt) on the closure residual over the ``free``
    coordinates, batched over ``q0 (N, nq)``.

    Each step solves ``(JᵀJ + λ I) Δq = −Jᵀ r`` with the exact twist Jacobian of
    :meth:`Program.linearize`; a step that lowers ``|r|`` is taken and ``λ`` shrinks, otherwise
    ``λ`` grows (per configuration). With ``λ → 0`` this is the minimum-norm Gauss-Newton step,
    so redundant or idle coordinates are handled. Converged configurations are not moved.
    Returns ``(q, error (N,), converged (N,), iterations)``; ``error`` is the largest residual entry.
    """
    q = np.array(q0, dtype=float)
    n = q.shape[0]
    p = program.closures.shape[0]
    r = program.residual(program.poses(q)).reshape(n, 6 * p)
    err = np.max(np.abs(r), axis=1, initial=0.0)
    if p == 0 or free.size == 0:
        return q, err, err <= tol, 0
    cost = np.einsum("ni,ni->n", r, r)
    lam = np.full(n, 1e-6)
    it = 0
    for it in range(1, max_iter + 1):
        active = np.flatnonzero((err > tol) & (lam < 1e8))  # λ that large: no progress possible
        if active.size == 0:
            return q, err, err <= tol, it - 1
        qa = q[active]
        _, step = _lm_step(program, qa, free, lam[active])
        trial = qa.copy()
        trial[:, free] += step
        rt = program.residual(program.poses(trial)).reshape(active.size, 6 * p)
        ct = np.einsum("ni,ni->n", rt, rt)
        better = ct < cost[active]
        take = active[better]
        q[take] = trial[better]
        cost[take] = ct[better]
        err[take] = np.max(np.abs(rt[better]), axis=1)
        lam[take] = np.maximum(lam[take] / 10.0, 1e-12)
        lam[active[~better]] *= 10.0
    return q, err, err <= tol, it
