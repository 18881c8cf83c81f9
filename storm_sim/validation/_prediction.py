"""The prediction a validation checks: the screw analysis at the observed closed configurations, batched.

:class:`Prediction` holds, per configuration, the platform freedom system (the reciprocal of the span of
the leg constraints, STORM Algorithm 1) and the leg constraint wrenches; :meth:`Prediction.dropping` and
:meth:`Prediction.adding` make deliberately wrong ones (the negative controls of the validation).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from storm_core import DEFAULT_RTOL, Mechanism, analyze_batch
from storm_core.analysis import motion_type
from storm_core.screws import batch_reciprocal

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]


def _rank_of_rotations(twists: FloatArray, dof: IntArray, tol: float) -> IntArray:
    """Rank of the rotation parts ``ω`` of the valid twist rows (relative singular values > ``tol``)."""
    w = twists[..., :3] * (np.arange(twists.shape[1])[None, :] < dof[:, None])[..., None]
    norms = np.linalg.norm(w, axis=2, keepdims=True)
    w = np.divide(w, norms, out=np.zeros_like(w), where=norms > 1e-12)
    sv = np.linalg.svd(w, compute_uv=False)
    top = sv[:, :1]
    out: IntArray = np.sum(sv > tol * np.where(top > 0, top, 1.0), axis=1).astype(np.int64) * (top[:, 0] > 0)
    return out


@dataclass(frozen=True)
class Prediction:
    """The analysis at ``K`` configurations ``q (K, nq)``.

    ``twists (K, 6, 6)``: the platform freedom system, rows ``< dof[k]`` valid (world Plücker
    coordinates, ``[ω; v]``); ``dof (K,)``, ``rotations (K,)``; ``wrenches (K, m, 6)``: the constraint
    wrenches whose work is checked, rows ``< n_wrenches[k]`` valid (the leg constraint systems, or the
    modified platform constraints of :meth:`dropping` / :meth:`adding`); ``ee_twists (K, 6, 6)``,
    ``ee_dof (K,)``: the end-effector freedoms of a hybrid (the platform's otherwise); ``margin (K,)``:
    the smallest kept relative singular value of the analysis' rank decisions (leg twist systems and
    platform constraints; small near a singularity); ``label``.
    """

    q: FloatArray
    twists: FloatArray
    dof: IntArray
    rotations: IntArray
    wrenches: FloatArray
    n_wrenches: IntArray
    ee_twists: FloatArray
    ee_dof: IntArray
    margin: FloatArray
    label: str = "storm_core analysis"
    tol: float = DEFAULT_RTOL

    @classmethod
    def of(cls, mechanism: Mechanism, q: npt.ArrayLike, *, tol: float = DEFAULT_RTOL) -> Prediction:
        """The screw analysis of ``mechanism`` at closed configurations ``q (K, nq)``, batched."""
        qq = np.asarray(q, dtype=float).reshape(-1, mechanism.nq)
        res = analyze_batch(mechanism, qq, method="svd", tol=tol, actuation=False, bases=True)
        assert res.bases is not None
        dof = res.dof
        rows = np.arange(6)[None, :]
        twists = res.bases.platform_twists * (rows < dof[:, None])[..., None]
        n_legs = res.leg_orders.shape[1]
        counts = 6 - res.leg_orders  # (K, L)
        valid = (rows[:, None, :] < counts[..., None]).reshape(qq.shape[0], 6 * n_legs)
        cons = res.bases.leg_constraints.reshape(qq.shape[0], 6 * n_legs, 6)
        order = np.argsort(~valid, axis=1, kind="stable")  # valid rows first
        wrenches = np.take_along_axis(cons, order[..., None], axis=1) * np.take_along_axis(
            valid, order, axis=1)[..., None]
        n_w = valid.sum(axis=1).astype(np.int64)
        if mechanism.carried:
            ee = _span_basis(res.bases.end_effector_twists, res.end_effector_dof)
            ee_dof = res.end_effector_dof
        else:
            ee, ee_dof = twists, dof
        kept = np.concatenate([res.bases.leg_smallest_kept, res.smallest_kept[:, None]], axis=1)
        margin = np.min(np.where(np.isfinite(kept), kept, 1.0), axis=1)
        rotations = res.rotations
        return cls(qq, twists, dof, rotations, wrenches, n_w, ee, ee_dof, margin, tol=tol)

    @property
    def motion_types(self) -> list[str]:
        """Motion type of each configuration ("1T2R", ...)."""
        return [motion_type(int(d - r), int(r)) for d, r in zip(self.dof, self.rotations, strict=True)]

    def platform_constraints(self) -> tuple[FloatArray, IntArray]:
        """An independent basis ``(K, 6, 6)`` of the platform constraint system (the reciprocal of the
        freedoms; rows ``< 6 − dof`` valid) and its order."""
        rec = batch_reciprocal(self.twists, tol=self.tol)
        order = (6 - rec.orders).astype(np.int64)
        rows = rec.coords * (np.arange(6)[None, :] < order[:, None])[..., None]
        return rows, order

    def _from_constraints(self, rows: FloatArray, label: str) -> Prediction:
        nonzero = np.any(rows != 0, axis=2)
        rows = np.take_along_axis(rows, np.argsort(~nonzero, axis=1, kind="stable")[..., None], axis=1)
        rec = batch_reciprocal(rows, tol=self.tol)
        dof = (6 - rec.orders).astype(np.int64)
        twists = rec.coords * (np.arange(6)[None, :] < dof[:, None])[..., None]
        n_w = np.sum(np.any(rows != 0, axis=2), axis=1).astype(np.int64)
        return Prediction(self.q, twists, dof, _rank_of_rotations(twists, dof, 1e-6), rows, n_w, twists, dof,
                          self.margin, label, self.tol)

    def dropping(self, index: int = 0) -> Prediction:
        """A deliberately wrong prediction: the platform constraints without their basis wrench ``index``
        (one freedom too many wherever the platform is constrained at all)."""
        rows, order = self.platform_constraints()
        keep = np.ones(6, bool)
        keep[index] = False
        cut = rows[:, keep]
        return self._from_constraints(cut, f"{self.label}, constraint {index} dropped")

    def adding(self, wrench: npt.ArrayLike | None = None) -> Prediction:
        """A deliberately wrong prediction: the platform constraints plus ``wrench (6,)`` or ``(K, 6)``
        (default: ``[v; ω]`` of the first predicted freedom, which does work on it), one freedom too few."""
        rows, _ = self.platform_constraints()
        if wrench is None:
            first = self.twists[:, 0]
            extra = np.concatenate([first[:, 3:], first[:, :3]], axis=1)
        else:
            extra = np.broadcast_to(np.asarray(wrench, dtype=float), (self.q.shape[0], 6))
        return self._from_constraints(np.concatenate([rows, extra[:, None]], axis=1),
                                      f"{self.label}, one constraint added")


def _span_basis(rows: FloatArray, order: IntArray) -> FloatArray:
    """Rows ``(K, 6, 6)``: an orthonormal basis (in world Plücker coordinates) of the span of ``rows
    (K, k, 6)``, first ``order`` rows valid."""
    _, _, vt = np.linalg.svd(rows, full_matrices=True)
    out: FloatArray = vt * (np.arange(6)[None, :] < order[:, None])[..., None]
    return out


__all__ = ["Prediction"]
