"""One chunk of a sweep: per sample, build the design (once per distinct design), close the loops with
the actuated values held, analyse the closed configurations in one batch and compute the transmission
indices. A chunk's columns depend only on its samples, so every engine gives the same table."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from storm_core._validate import FloatArray
from storm_core.analysis import analyze_batch
from storm_core.mechanism import Mechanism
from storm_core.sweep._spec import ModelSource, Variable
from storm_core.sweep._transmission import transmission_indices, transmission_plan

#: Closing iterations per sample (damped Gauss-Newton, :meth:`Mechanism.close`); a sample still open after
#: them does not assemble.
CLOSE_ITERATIONS = 30

#: The result columns after the swept variables, in order, with their meaning (documented in
#: :class:`storm_core.sweep.SweepResult`).
COLUMNS: tuple[str, ...] = (
    "assembled", "closure_error", "dof", "motion_type", "mobility", "constraint_singular",
    "actuation_singular", "actuation_rank", "smallest_kept", "largest_dropped", "near_singular",
    "input_index", "output_index", "local_index", "problem",
)


@dataclass(frozen=True)
class ChunkTask:
    """Samples ``values (n, V)`` of ``variables`` starting at sample ``start``; ``nominal_dof``: the DOF
    that is not a constraint singularity; ``transmission``: compute the transmission indices (else NaN)."""

    source: ModelSource
    variables: tuple[Variable, ...]
    start: int
    values: FloatArray
    nominal_dof: int
    transmission: bool = True

    def __len__(self) -> int:
        return int(self.values.shape[0])


def _empty(n: int) -> dict[str, np.ndarray]:
    return {
        "assembled": np.zeros(n, bool), "closure_error": np.full(n, np.nan), "dof": np.full(n, -1, np.int64),
        "motion_type": np.full(n, "", dtype=object), "mobility": np.full(n, -1, np.int64),
        "constraint_singular": np.zeros(n, bool), "actuation_singular": np.zeros(n, bool),
        "actuation_rank": np.full(n, -1, np.int64), "smallest_kept": np.full(n, np.nan),
        "largest_dropped": np.full(n, np.nan), "near_singular": np.zeros(n, bool),
        "input_index": np.full(n, np.nan), "output_index": np.full(n, np.nan),
        "local_index": np.full(n, np.nan), "problem": np.full(n, "", dtype=object),
    }


def _designs(task: ChunkTask) -> list[tuple[tuple[tuple[str, float], ...], np.ndarray]]:
    """``[(design values, sample rows)]``: the distinct designs of the chunk, in order of first use."""
    cols = [k for k, v in enumerate(task.variables) if v.kind == "parameter"]
    n = len(task)
    if not cols:
        return [((), np.arange(n))]
    d = task.values[:, cols]
    _, first, inverse = np.unique(d, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    order = np.argsort(first, kind="stable")
    names = [task.variables[k].name for k in cols]
    return [(tuple(zip(names, (float(x) for x in d[first[g]]), strict=True)), np.flatnonzero(inverse == g))
            for g in order]


def start_guess(mech: Mechanism, actuated: FloatArray) -> FloatArray:
    """``(n, nq)`` starting configurations for closing the loops with the actuated coordinates at
    ``actuated (n, n_act)``: the first-order prediction from the reference configuration (closed),
    ``Δq_free = −J_free⁺ J_act Δq_act`` with the closure Jacobian ``J`` at ``q = 0`` (about half the
    Gauss-Newton work of starting from the reference itself)."""
    act = mech.actuated_indices
    q0 = np.zeros((actuated.shape[0], mech.nq))
    q0[:, act] = actuated
    prog = mech.program
    if prog.closures.shape[0] == 0 or act.size == 0:
        return q0
    _, jac = prog.linearize(prog.poses(np.zeros((1, mech.nq))))
    jac = jac.reshape(-1, mech.nq)
    free = np.setdiff1d(np.arange(mech.nq), act)
    gain = -np.linalg.pinv(jac[:, free]) @ jac[:, act]
    q0[:, free] = actuated @ gain.T
    return q0


def _one_design(mech: Mechanism, task: ChunkTask, rows: np.ndarray, out: dict[str, np.ndarray]) -> None:
    actuated = np.zeros((rows.size, mech.actuated_indices.size))
    position = {int(i): k for k, i in enumerate(mech.actuated_indices)}
    for k, v in enumerate(task.variables):
        if v.kind == "coordinate":
            actuated[:, position[v.index]] = task.values[rows, k]
    closed = mech.close(start_guess(mech, actuated), max_iter=CLOSE_ITERATIONS)
    ok = np.asarray(closed.converged, bool).reshape(-1)
    out["closure_error"][rows] = closed.error
    bad = rows[~ok]
    out["problem"][bad] = [f"does not assemble (closure error {e:.2e})" for e in closed.error[~ok]]
    good = rows[ok]
    if good.size == 0:
        return
    qs = closed.q[ok]
    b = analyze_batch(mech, qs)
    out["assembled"][good] = True
    out["dof"][good] = b.dof
    out["motion_type"][good] = b.motion_types
    out["mobility"][good] = b.mobility
    out["constraint_singular"][good] = b.dof != task.nominal_dof
    out["actuation_singular"][good] = b.actuation_singular
    out["actuation_rank"][good] = b.dof - b.locked_dof
    out["smallest_kept"][good] = b.smallest_kept
    out["largest_dropped"][good] = b.largest_dropped
    out["near_singular"][good] = b.near_singular
    plan = transmission_plan(mech) if task.transmission else None
    if plan is not None:
        iti, oti, lti = transmission_indices(mech, qs, plan)
        out["input_index"][good] = iti.min(axis=1)
        out["output_index"][good] = oti.min(axis=1)
        out["local_index"][good] = lti


def evaluate_chunk(task: ChunkTask) -> dict[str, np.ndarray]:
    """The result columns of one chunk (swept variables first, then :data:`COLUMNS`)."""
    n = len(task)
    out = {v.name: task.values[:, k].copy() for k, v in enumerate(task.variables)}
    out.update(_empty(n))
    for values, rows in _designs(task):
        try:
            mech = task.source.build(values)
        except ValueError as exc:  # a design that cannot be built: reported per sample
            out["problem"][rows] = f"design cannot be built: {str(exc).splitlines()[0]}"
            continue
        try:
            _one_design(mech, task, rows, out)
        except ValueError as exc:  # numpy's LinAlgError included: reported per sample, the sweep goes on
            for k, blank in _empty(rows.size).items():  # this design's rows back to empty
                out[k][rows] = blank
            out["problem"][rows] = f"analysis failed: {str(exc).splitlines()[0]}"
    return out


__all__ = ["CLOSE_ITERATIONS", "COLUMNS", "ChunkTask", "evaluate_chunk", "start_guess"]
