"""One configuration in one call of the compiled kernel: the fast path of :func:`storm_core.analyze`.

The compiled kernel ``storm_core/analysis/_kernel.c`` computes, for one configuration, the same systems,
normalization and decisions as the reference path (:func:`storm_core.analysis._run._run` with method "svd",
whose small stacks go through :func:`storm_core.analysis._recip._svd_small`), where the fixed cost of a
numpy call (a few µs) is what counts:

* the kinematics (all joint exponentials, the products along the tree, the closure residual);
* each leg twist system (joint screws and sub-loop twist systems) normalized (centre of the axes' points,
  length scale, unit rows, halves swapped), decomposed by its own SVD (one-sided Jacobi:
  :func:`kernel_svd`), the order decided, the null-space basis turned by
  :func:`storm_core.screws._rank.canonical_null`'s rule (couples stay couples) and mapped back;
* the platform systems — the span of the leg constraint wrenches and that span with the three couples
  (for the rotation count) — the same way;
* no per-system Python objects: the raw result holds arrays and numbers, the analysis builds legs,
  points and descriptions on first access.

An install without a C compiler (no kernel) and methods other than "svd" take the reference path, the one
Python implementation (the oracle the tests hold the kernel to). The kernel's bases may differ from the
reference's in the signs of their rows and, where a null space's canonical basis is not unique (two
equal singular values of its first halves: a pencil of couples, say), in the choice within it.
"""

from __future__ import annotations

import hashlib
import warnings
from dataclasses import dataclass
from functools import lru_cache
from itertools import accumulate
from pathlib import Path
from types import ModuleType

import numpy as np

from storm_core._tolerances import (
    DEFAULT_RTOL,
    ROTATION_SINE,
    SINGULAR_DET,
    SVD_ZERO_COLUMN,
    VERTEX_TOL,
    kernel_rules,
)
from storm_core._validate import BoolArray, FloatArray, IntArray
from storm_core.analysis._run import _Raw
from storm_core.mechanism._mechanism import Mechanism

try:  # the compiled kernel, built at install time when a C compiler is there (setup.py: optional)
    from storm_core.analysis import _kernel as _compiled  # typed by _kernel.pyi: mypy checks every call

    _HAVE_KERNEL = True
except ImportError:  # pragma: no cover - an install without a C compiler: numpy does it
    _HAVE_KERNEL = False


def kernel_source_hash(folder: Path) -> str:
    """SHA-256 (hex, first 16) of the kernel's C sources and header in ``folder`` by file name order, as
    setup.py computes it into the module's ``source_hash``."""
    digest = hashlib.sha256()
    for path in sorted([*folder.glob("_kernel*.c"), *folder.glob("_kernel*.h")], key=lambda p: p.name):
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def stale_kernel(module: ModuleType) -> str | None:
    """Why ``module`` (the compiled kernel) must not be used, or None: when its C sources sit beside it (a
    source tree with an in-place build) and it was built from other ones, its calls no longer match the
    Python that calls them. An installed package carries no sources: nothing to compare, None."""
    folder = Path(str(module.__file__)).parent
    if not (folder / "_kernel.c").exists():
        return None
    built, here = getattr(module, "source_hash", "unknown"), kernel_source_hash(folder)
    if built == here:
        return None
    return (f"storm_core: the compiled kernel {module.__file__} was built from other sources than those "
            f"beside it (hash {built}, sources {here}): not used, the Python reference computes instead "
            "(slower); rebuild it with `python setup.py build_ext --inplace` or delete it")


if _HAVE_KERNEL and (_why := stale_kernel(_compiled)) is not None:
    warnings.warn(_why, RuntimeWarning, stacklevel=1)
    _HAVE_KERNEL = False


def kernel_available() -> bool:
    """Whether the compiled kernel :mod:`storm_core.analysis._kernel` is installed (then :func:`single`
    uses it)."""
    return _HAVE_KERNEL


def _kernel() -> ModuleType:
    """The compiled kernel module (only when :func:`kernel_available`)."""
    assert _HAVE_KERNEL
    return _compiled


def kernel_svd(a: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The compiled kernel's SVD (one-sided Jacobi) of one matrix ``a (m, n)``, ``n ≤ 6``: the singular
    values ``(n,)`` (descending; the last ``n − m`` zero to rounding when ``m < n``) and ``Vᵀ (n, n)``, as
    ``np.linalg.svd(a)[1:]`` up to the choice of basis within repeated singular values and signs."""
    a = np.ascontiguousarray(a, dtype=float)
    m, n = a.shape
    s, vh = np.empty(n), np.empty((n, n))
    if _compiled.svd(a, m, n, SVD_ZERO_COLUMN, s, vh):
        raise np.linalg.LinAlgError("SVD did not converge")
    return s, vh


def kernel_null_stack(rows: FloatArray, tol: float, vh: FloatArray, order: IntArray, s: FloatArray) -> None:
    """The null spaces of a stack of systems ``rows (n, m, 6)`` (C-contiguous float64, ``6 <= m``), each row
    scaled to unit length (zero rows stay zero), in one call of the compiled kernel: the singular values
    into ``s (n, 6)``, the orders (singular values above ``tol`` times the largest) into ``order (n,)``
    (int64) and ``Vᵀ`` into ``vh (n, 6, 6)`` with the rows below the order zeroed (the reciprocal systems,
    eq. 3, of unit-row systems in scaled units). Only when :func:`kernel_available`."""
    n, m, _ = rows.shape
    if _compiled.null_stack(rows, n, m, tol, SVD_ZERO_COLUMN, vh, order, s):
        raise np.linalg.LinAlgError("SVD did not converge")


def kernel_line_screws(axis: FloatArray, anchor: FloatArray, table: tuple[IntArray, IntArray, IntArray,
                       FloatArray, FloatArray], centre: FloatArray, out: FloatArray) -> None:
    """Hinge, slide and helical screws (STORM eq. 1) from joint axes and anchors ``(N, 3)`` (C-contiguous
    float64: MuJoCo's ``xaxis``, ``xanchor``) in one call: ``table = (steps, joints, lin, rev, coef)``
    (int64, int64, int64, float64, float64, one entry per row); row ``steps[i]`` of ``out (K, 6)`` becomes
    ``[r a; r (p − c) × a + h b]`` with ``a``, ``p`` row ``joints[i]`` of the axes and anchors, ``b`` row
    ``lin[i]`` of the axes, ``r = rev[i]``, ``h = coef[i]``, ``c = centre (3,)``. Only when
    :func:`kernel_available`; indices out of range raise ValueError."""
    _compiled.line_screws(axis, anchor, *table, centre, out)


def kernel_rotation_log(rot: FloatArray) -> FloatArray:
    """The compiled kernel's rotation vector ``(3,)`` (axis times angle, angle in ``[0, π]``) of one rotation
    ``rot (3, 3)``: what its closure residual reads (a half turn included)."""
    out = np.empty(3)
    _compiled.rotation_log(np.ascontiguousarray(rot, dtype=float), ROTATION_SINE, out)
    return out


@dataclass(frozen=True)
class SinglePlan:
    """Per-mechanism tables of :func:`single` (cached on the mechanism's program).

    ``leg_index (L, k)``: rows of ``[screws | zero row]`` of each leg's joints (padded with the zero
    row, as the reference's gather; with the sub-loops' twist systems, the leg's twist system);
    ``leg_joints``: per leg; ``kernel_tables``: the tables of :mod:`storm_core.analysis._kernel` (sizes,
    integers, reals: see ``run`` in ``_kernel.c``); ``subloops``: the mechanism has sub-loops;
    ``leg_subs``: each leg's sub-loops (indices into the raw result's ``sub_rows``); ``unused``: the
    systems the kernel does not compute (the locked ones), as the raw result holds them (read-only,
    shared by every run).
    """

    leg_index: IntArray
    leg_joints: tuple[int, ...]
    kernel_tables: tuple[IntArray, IntArray, FloatArray]
    subloops: bool
    leg_subs: tuple[tuple[int, ...], ...]
    unused: tuple[IntArray, FloatArray, IntArray, FloatArray, FloatArray, FloatArray]


def plan_of(mech: Mechanism) -> SinglePlan | None:
    """The plan of ``mech``, or None when the lean path does not apply (a leg with neither joints nor
    sub-loops, a screw that is not a unit twist)."""
    prog = mech.program
    memo = prog.memo
    if "single" in memo:
        out = memo["single"]
        return out if isinstance(out, SinglePlan) else None
    plan: SinglePlan | None = None
    plans = mech.leg_plans
    if plans and prog._unit_twists and not mech.couplings and all(p.joints or p.subloops for p in plans):
        k = prog.n_steps
        width = max(max(len(p.joints) for p in plans), 1)
        index = np.array([list(p.joints) + [k] * (width - len(p.joints)) for p in plans], np.int64)
        leg_subs: list[tuple[int, ...]] = []
        count = 0
        for p in plans:
            leg_subs.append(tuple(range(count, count + len(p.subloops))))
            count += len(p.subloops)
        plan = SinglePlan(
            index,
            tuple(len(p.joints) for p in plans),
            _kernel_tables(mech, index, leg_subs),
            count > 0,
            tuple(leg_subs),
            _unused(len(plans)),
        )
    memo["single"] = plan
    return plan


_NO_POINTS = np.zeros((1, 0, 3))  # the joint points of a kernel run come from its poses (read-only)
_NO_POINTS.setflags(write=False)


def _unused(n_legs: int) -> tuple[IntArray, FloatArray, IntArray, FloatArray, FloatArray, FloatArray]:
    """The locked systems of a kernel run, not computed: leg orders 6, no wrenches, platform order 0, no
    twists, margins inf and 0 (read-only arrays)."""
    out = (np.full((1, n_legs), 6, np.int64), np.zeros((1, n_legs, 6, 6)), np.zeros(1, np.int64),
           np.zeros((1, 6, 6)), np.full(1, np.inf), np.zeros(1))
    for a in out:
        a.setflags(write=False)
    return out


def _kernel_tables(mech: Mechanism, index: IntArray, leg_subs: list[tuple[int, ...]]
                   ) -> tuple[IntArray, IntArray, FloatArray]:
    """The tables of ``_kernel.run`` (see ``run`` in ``_kernel.c``): sizes; integers: the coordinate of
    each exponential (base row last), the parents, the closure ends (base: K), the legs' joint rows, the
    sub-loop branches' steps, the sub-loops' branches and the legs' sub-loops (offsets, then values);
    reals: ``Q``, the reference screws, the closure centre, the program's origin. The tolerances go with
    each call (:func:`storm_core._tolerances.kernel_rules`)."""
    prog = mech.program
    table, coord, _, _, par, _ = prog._lean_plan
    ends = prog._closure_ends
    branches: list[tuple[int, ...]] = []
    sub_branches: list[tuple[int, ...]] = []
    for p in mech.leg_plans:  # sub-loops numbered leg by leg, as leg_subs
        for sub in p.subloops:
            sub_branches.append(tuple(range(len(branches), len(branches) + len(sub))))
            branches.extend(sub)
    # the integers on plain lists (a few hundred), then one array
    ints: list[int] = coord.tolist() + par.tolist() + ends.ravel().tolist() + index.ravel().tolist()
    values: list[int] = []
    for groups in (branches, sub_branches, leg_subs):  # each as offsets, then values
        ints.extend(accumulate((len(g) for g in groups), initial=0))
        flat = [x for g in groups for x in g]
        ints.extend(flat)
        values.append(len(flat))
    sizes = np.array([prog.n_steps, ends.shape[0], index.shape[0], index.shape[1], mech.nq, len(branches),
                      len(sub_branches), *values], np.int64)
    reals = np.concatenate([table.ravel(), prog.screws.ravel(), prog.centre, prog.origin])
    return sizes, np.array(ints, np.int64), np.ascontiguousarray(reals, dtype=float)


def single(mech: Mechanism, plan: SinglePlan, q: FloatArray, tol: float
           ) -> tuple[_Raw, FloatArray | None, FloatArray] | None:
    """The analysis arrays of ``mech`` at ``q (nq,)`` by the compiled kernel
    (:mod:`storm_core.analysis._kernel`), as the reference path's one raw type
    (:class:`storm_core.analysis._run._Raw`, one configuration, program frame; no locked systems, no hybrid
    end effector: those are computed on first access by the reference path; the joint points come from
    the poses), and the poses ``(K + 1, 4, 4)`` of the joint frames (None at the reference configuration:
    identities). None when the kernel is not installed or the mechanism exceeds its buffers (then the
    reference path, :func:`storm_core.analysis._run._run`, does it)."""
    if not _HAVE_KERNEL:
        return None
    return single_compiled(mech, plan, q, tol)


def single_compiled(mech: Mechanism, plan: SinglePlan, q: FloatArray, tol: float
                    ) -> tuple[_Raw, FloatArray | None, FloatArray] | None:
    """:func:`single` in one call of the compiled kernel: it writes every array of the raw result (orders
    and margins into two arrays whose slices the raw result holds) and, third, the platform twists then
    (from row 6) the stacked leg constraint wrenches in world coordinates ``(6 + 6 L, 6)``."""
    k1 = mech.program.n_steps + 1
    n_legs = plan.leg_index.shape[0]
    sizes, ints, reals = plan.kernel_tables
    n_subs = int(sizes[6])
    screws = np.empty((k1, 6))
    poses = np.empty((k1, 4, 4))
    con = np.empty((1, n_legs, 6, 6))
    twists = np.empty((1, 6, 6))
    subs = np.zeros((1, max(n_subs, 1), 6, 6))
    iout = np.empty(4 + 2 * n_legs + n_subs, np.int64)
    fout = np.empty(3 + 2 * n_legs)
    world = np.empty((6 + 6 * n_legs, 6))
    status = _compiled.run(sizes, ints, reals, np.ascontiguousarray(q, dtype=float), tol, _rules(tol), screws,
                           poses, con, twists, subs, iout, fout, world)
    if status:
        if status == 2:
            raise np.linalg.LinAlgError("SVD did not converge")
        return None  # more legs, rows or steps than the kernel's fixed buffers
    legs_i, legs_f = iout[4 : 4 + 2 * n_legs].reshape(2, 1, n_legs), fout[3:].reshape(2, 1, n_legs)
    sub_order = iout[None, 4 + 2 * n_legs :]
    leg_rows = screws[plan.leg_index][None]
    if plan.subloops:  # the joints, then each sub-loop's twist system
        rows = [np.concatenate([leg_rows[0, i], *(subs[0, j, : sub_order[0, j]] for j in plan.leg_subs[i])])
                for i in range(n_legs)]
        leg_rows = np.zeros((1, n_legs, max(r.shape[0] for r in rows), 6))
        for i, r in enumerate(rows):
            leg_rows[0, i, : r.shape[0]] = r
    world.setflags(write=False)  # the analysis' platform systems and leg constraints are views of it
    locked_legs, act, locked, locked_twists, locked_kept, locked_dropped = plan.unused
    raw = _Raw(
        screws[None, :-1], _NO_POINTS, fout[0:1], leg_rows, legs_i[0], con, legs_f[0], legs_f[1],
        locked_legs, act, legs_i[1], iout[0:1], twists, fout[1:2], fout[2:3], iout[1:2], locked,
        locked_twists, locked_kept, locked_dropped, twists, iout[2:3], iout[1:2], sub_order, subs[:, :n_subs],
    )
    return raw, None if iout[3] else poses, world


def cable_statics_compiled(sizes: IntArray, ints: IntArray, reals: FloatArray, q: FloatArray,
                           cable_ints: IntArray, cable_reals: FloatArray, twists: FloatArray,
                           ends: FloatArray, wrenches: FloatArray, structure: FloatArray) -> int:
    """The compiled kernel's cable statics at one configuration (``cable_statics`` in ``_kernel_kin.c``;
    the caller checks :func:`kernel_available`): fills the four outputs, returns -1 or the index of a cable
    of zero length."""
    return int(_compiled.cable_statics(sizes, ints, reals, np.ascontiguousarray(q, dtype=float),
                                       _rules(DEFAULT_RTOL), cable_ints, cable_reals, twists, ends,
                                       wrenches, structure))


def force_closure_compiled(a: FloatArray, tol: float, vertex_tol: float
                           ) -> tuple[FloatArray, int, float, float, BoolArray] | None:
    """The compiled kernel's numbers of the force closure of one structure matrix ``a (n, m)``, ``m <= 6``
    (``force_closure`` in ``_kernel_cables.c``; the caller checks :func:`kernel_available`): the positive
    null vector not yet normalized ``(m,)``, the rank, its margins and the zero rows ``(n,)``; None when
    the null space has more than two dimensions (the linear program does it)."""
    n, m = a.shape
    vec, numbers, zero = np.empty(m), np.empty(3), np.empty(n, np.int64)
    status = _compiled.force_closure(np.ascontiguousarray(a, dtype=float), n, m, tol, vertex_tol,
                                     SVD_ZERO_COLUMN, vec, numbers, zero)
    if status == 2:
        raise np.linalg.LinAlgError("SVD did not converge")
    if status:
        return None
    return vec, int(numbers[0]), float(numbers[1]), float(numbers[2]), zero.astype(bool)


def tensions_compiled(a: FloatArray, tau: FloatArray, lo: FloatArray, hi: FloatArray
                      ) -> tuple[FloatArray, bool, float] | None:
    """The compiled kernel's least tensions of one small system ``a (n, m) t = tau``, ``lo <= t <= hi``
    (``tensions`` in ``_kernel_cables.c``, the exact vertex search; the caller checks
    :func:`kernel_available` and the size): tensions ``(m,)``, whether a vertex was found, the residual;
    None for rows whose squares may underflow."""
    n, m = a.shape
    t, numbers = np.empty(m), np.empty(2)
    if _compiled.tensions(np.ascontiguousarray(a, dtype=float), n, m, np.ascontiguousarray(tau, dtype=float),
                          np.ascontiguousarray(lo, dtype=float), np.ascontiguousarray(hi, dtype=float),
                          DEFAULT_RTOL, VERTEX_TOL, SINGULAR_DET, t, numbers):
        return None
    return t, bool(numbers[0]), float(numbers[1])


@lru_cache(maxsize=16)
def _rules(tol: float) -> FloatArray:
    """The kernel's tolerances at ``tol`` (:func:`storm_core._tolerances.kernel_rules`), read-only."""
    out = np.array(kernel_rules(tol))
    out.setflags(write=False)
    return out
