"""The batched analysis (:func:`analyze_batch`): N configurations of one mechanism, arrays with leading
axis N."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from storm_core._tolerances import DEFAULT_RTOL, NEAR_SINGULAR_FACTOR
from storm_core._validate import BoolArray, FloatArray, IntArray
from storm_core.analysis._common import Space, _check, _named_failures, _q_batch, motion_type, rotation_count
from storm_core.analysis._engine import Path, compute
from storm_core.analysis._run import _Raw
from storm_core.mechanism._mechanism import Mechanism


@dataclass(frozen=True)
class BatchBases:
    """The screw systems of a batch (world coordinates, unit screws; :func:`analyze_batch` with
    ``bases=True``): ``platform_twists (N, 6, 6)`` (the first ``dof`` rows valid, the rest zero),
    ``leg_constraints (N, L, 6, 6)`` (leg ``l``'s first ``6 − leg_orders[:, l]`` rows valid),
    ``end_effector_twists (N, k, 6)`` (generators: a hybrid's platform twists and carried screws, else the
    platform twists), ``leg_smallest_kept (N, L)`` (the margins of the leg decisions)."""

    platform_twists: FloatArray
    leg_constraints: FloatArray
    end_effector_twists: FloatArray
    leg_smallest_kept: FloatArray


@dataclass(frozen=True)
class BatchAnalysis:
    """:func:`analyze` over N configurations of one mechanism (arrays with leading axis N).

    ``dof``, ``rotations``, ``translations``, ``leg_orders (N, L)`` (leg twist orders),
    ``redundant_constraints``, ``mobility``, ``idle_dof``, ``locked_dof``, ``actuation_singular``,
    ``smallest_kept`` / ``largest_dropped`` (margin of the platform constraint order decision),
    ``near_singular`` (any leg or platform decision within ``NEAR_SINGULAR_FACTOR`` of ``tol``),
    ``closure_error``, ``end_effector_dof``; ``bases``: the screw systems (:class:`BatchBases`) when asked
    for, else None.
    """

    dof: IntArray
    rotations: IntArray
    translations: IntArray
    leg_orders: IntArray
    redundant_constraints: IntArray
    mobility: IntArray
    idle_dof: IntArray
    locked_dof: IntArray
    actuation_singular: BoolArray
    smallest_kept: FloatArray
    largest_dropped: FloatArray
    near_singular: BoolArray
    closure_error: FloatArray
    end_effector_dof: IntArray
    tol: float
    bases: BatchBases | None = None

    def __len__(self) -> int:
        return int(self.dof.shape[0])

    @property
    def motion_types(self) -> list[str]:
        """Motion type of each configuration ("1T2R", ...)."""
        return [motion_type(int(t), int(r)) for t, r in zip(self.translations, self.rotations, strict=True)]

    @property
    def motion_type_counts(self) -> dict[str, int]:
        """How many configurations have each motion type."""
        return dict(Counter(self.motion_types))

    @property
    def constraint_singular(self) -> BoolArray:
        """Configurations whose DOF differs from the most common DOF of the batch."""
        if self.dof.size == 0:
            return np.zeros(0, bool)
        values, counts = np.unique(self.dof, return_counts=True)
        out: BoolArray = self.dof != values[int(np.argmax(counts))]
        return out


def analyze_batch(
    mechanism: Mechanism,
    qs: npt.ArrayLike,
    *,
    method: Literal["svd", "cofactor"] = "cofactor",
    tol: float = DEFAULT_RTOL,
    space: Space = "spatial",
    actuation: bool = True,
    bases: bool = False,
) -> BatchAnalysis:
    """:func:`analyze` for N configurations ``qs (N, nq)`` at once (stacked ``(N, k, 6)`` screw matrices,
    no Python loop over N; the work runs in blocks of ``BATCH_CHUNK`` configurations that stay in cache).

    ``method`` defaults to "cofactor" (Algorithm 1), whose batched kernel is several times faster than
    batched SVDs; the results do not depend on it. ``actuation=False`` skips the locked systems
    (``locked_dof`` and ``actuation_singular`` are then zero / False). Configurations that do not close
    are analysed as given and reported in ``closure_error``. ``bases=True`` adds the screw systems
    (:attr:`BatchAnalysis.bases`; the reference path, every system computed)."""
    return _analyze_batch(mechanism, qs, method, tol, space, actuation, bases)


def _analyze_batch(mechanism: Mechanism, qs: npt.ArrayLike, method: str, tol: float, space: str,
                   actuation: bool, bases: bool, path: Path = "auto") -> BatchAnalysis:
    """:func:`analyze_batch` by ``path`` (:func:`storm_core.analysis._engine.compute`; tests force each)."""
    t = _check(mechanism, method, tol, space, ("svd", "cofactor"))
    qq = _q_batch(mechanism, qs, "qs")
    with _named_failures(mechanism):
        raw = compute(mechanism, qq, method, t, want="bases" if bases else "orders", locked=actuation,
                      path=path).raw
    found = BatchBases(raw.plat_twists, raw.leg_con, raw.ee_rows, raw.leg_kept) if bases else None
    return _batch_analysis(mechanism, raw, t, found)


def _batch_analysis(mechanism: Mechanism, raw: _Raw, t: float, bases: BatchBases | None) -> BatchAnalysis:
    """The :class:`BatchAnalysis` of the arrays of a batch run."""
    dof = 6 - raw.plat_con_order
    mobility = dof + raw.leg_idle.sum(axis=1) + sum(j.dof for j in mechanism.carried)
    f = NEAR_SINGULAR_FACTOR
    near = (raw.plat_kept < f * t) | (raw.plat_dropped * f > t)
    near |= np.any((raw.leg_kept < f * t) | (raw.leg_dropped * f > t), axis=1)
    n_act = int(mechanism.actuated_indices.size)
    rotations = rotation_count(dof, raw.rotations)
    return BatchAnalysis(
        dof,
        rotations,
        dof - rotations,
        raw.leg_order,
        (6 - raw.leg_order).sum(axis=1) - raw.plat_con_order,
        mobility,
        mobility - raw.ee_order,
        raw.locked_order,
        (raw.locked_order > 0) & (n_act >= raw.ee_order),
        raw.plat_kept,
        raw.plat_dropped,
        near,
        raw.closure,
        raw.ee_order,
        t,
        bases,
    )
