"""The batch path of :func:`storm_core.analyze_batch`: the orders and margins of N configurations in one call
of the compiled kernel (``batch`` in ``storm_core/analysis/_kernel_batch.c``), Algorithm 1 (cofactor), one
configuration after another in C: no Python and no temporary array per configuration.

The same systems and decisions as :func:`storm_core.analysis._run._run` with ``method="cofactor"`` and
``rows=False``, with the formulas of the numpy kernels it runs, in the same order (the margins agree to
rounding): each leg's joint screws normalized and fed to the exterior-product recursion, the reciprocal
screws from the cofactors of the largest minor, the platform's the same on the stacked leg constraints,
the rotation count by continuing that recursion with the three couples, a hybrid's end effector, and the
locked systems (a leg whose actuated joints are all prismatic continues its free recursion from before
the first actuated screw: a screw of infinite pitch adds nothing to the centre or the length scale).

The kernel takes mechanisms without sub-loops and couplings within its fixed buffers; the others, and an
install without a C compiler, take the reference path (:func:`storm_core.analysis._engine.choose`).
"""

from __future__ import annotations

import numpy as np

from storm_core._tolerances import kernel_rules
from storm_core._validate import FloatArray, IntArray
from storm_core.analysis._run import _Raw
from storm_core.analysis._single import kernel_available, plan_of
from storm_core.mechanism._mechanism import Mechanism

try:  # the compiled kernel (typed by _kernel.pyi); kernel_available() says whether it may be used
    from storm_core.analysis import _kernel as _compiled
except ImportError:  # pragma: no cover - an install without a C compiler: the reference path
    pass

#: The kernel's buffers (``MAXL``, ``MAXR``, ``MAXK``, ``MAXP`` in ``_kernel.h``): legs (six rows each in the
#: platform stack), rows of one system, joint steps, closures.
MAX_LEGS = 16
MAX_ROWS = 96
MAX_STEPS = 512
MAX_CLOSURES = 64


def batch_tables(mech: Mechanism) -> IntArray | None:
    """The systems table of ``_kernel.batch`` (see ``batch_py`` in ``_kernel_batch.c``), remembered on the
    program: ``[L, n_car, hybrid]``, the legs' step offsets, which legs share their normalization with their
    locked system, the legs' steps and actuated flags, the carried chain's steps and actuated flags. None
    when the kernel does not take ``mech`` (sub-loops, couplings, no single-configuration plan, beyond its
    buffers)."""
    memo = mech.program.memo
    if "batch" not in memo:
        memo["batch"] = _build_tables(mech)
    out = memo["batch"]
    return out if isinstance(out, np.ndarray) else None


def _build_tables(mech: Mechanism) -> IntArray | None:
    plans = mech.leg_plans
    prog = mech.program
    if mech.couplings or any(p.subloops for p in plans) or plan_of(mech) is None:
        return None
    k = prog.n_steps
    n_car = sum(j.dof for j in mech.carried)
    closures = prog._closure_ends.shape[0]
    if (len(plans) > MAX_LEGS or n_car + 6 > MAX_ROWS or k > MAX_STEPS or closures > MAX_CLOSURES
            or any(len(p.joints) > MAX_ROWS for p in plans)):
        return None
    ref = prog.screws
    shared = []
    for p in plans:  # every actuated screw of infinite pitch (a prismatic joint), and at least one
        act = [s for s, a in zip(p.joints, p.joints_actuated, strict=True) if a]
        shared.append(int(bool(act) and bool(np.all(ref[act, :3] == 0.0))))
    tables = [
        [len(plans), n_car, int(bool(mech.carried))],
        np.cumsum([0] + [len(p.joints) for p in plans]),
        shared,
        [s for p in plans for s in p.joints],
        [int(a) for p in plans for a in p.joints_actuated],
        np.arange(k - n_car, k),
        [int(a) for j in mech.carried for a in j.actuated],
    ]
    out: IntArray = np.concatenate([np.asarray(t, np.int64) for t in tables])
    return out


def batch_available(mech: Mechanism) -> bool:
    """Whether the batch path takes ``mech``: the kernel is installed and :func:`batch_tables` has a table."""
    return kernel_available() and batch_tables(mech) is not None


def fast_batch(mech: Mechanism, q: FloatArray, tol: float, locked: bool) -> _Raw | None:
    """The orders and margins of ``q (N, nq)`` (cofactor method; ``locked``: the locked systems too), as
    :meth:`storm_core.analysis._run._Raw.summary`; None when the batch path does not take ``mech`` (see
    :func:`batch_available`)."""
    systems = batch_tables(mech) if kernel_available() else None
    plan = plan_of(mech)
    if systems is None or plan is None:
        return None
    n = q.shape[0]
    n_legs = int(systems[0])
    out_i = np.empty((n, 4 + n_legs), np.int64)
    out_f = np.empty((n, 3 + 2 * n_legs))
    sizes, ints, reals = plan.kernel_tables
    qc = np.ascontiguousarray(q, dtype=float)
    rules = np.array(kernel_rules(tol))
    if _compiled.batch(sizes, ints, reals, qc, n, tol, rules, systems, locked, out_i, out_f):
        return None  # beyond the kernel's buffers (batch_tables checks them first)
    leg_order = out_i[:, 4:]
    idle = mech.gather_plan.leg_joints - leg_order
    return _Raw.summary(
        out_i[:, 0], out_i[:, 1], leg_order, idle, out_i[:, 2], out_i[:, 3], out_f[:, 1], out_f[:, 2],
        out_f[:, 3 : 3 + n_legs], out_f[:, 3 + n_legs :], out_f[:, 0],
    )
