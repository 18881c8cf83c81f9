"""The analysis of one configuration with few numpy calls: the path of :func:`storm_core.analyze`.

The same systems, normalization, kernel and decisions as the reference path
(:func:`storm_core.analysis._run._run` with method "svd" on one configuration, whose small stacks go
through
``_svd_small``), computed for one configuration only, where the fixed cost of a numpy call (a few µs)
is what counts:

* the kinematics of :meth:`storm_core.mechanism._kinematics.Program.lean` (all joint exponentials in one
  product, pointer doubling along the tree, the closure residual in scalar arithmetic);
* the leg twist systems, normalized in one pass (each leg's screws are unit twists, ``|ω| = 1`` or
  ``ω = 0``, known from the program: the centre and the length scale are weighted means over a fixed
  set of rows) and decomposed in ONE batched SVD;
* the platform systems — the span of the leg constraint wrenches and that span with the three couples
  (for the rotation count; the couples change neither the centre nor the length scale, so both share
  one normalization) — normalized in scalar arithmetic (a few rows) and decomposed in one more SVD;
* every SVD null-space basis turned by :func:`storm_core.screws._rank.canonical_null`'s rule (couples stay
  couples), the null vectors mapped back as ``_restored_small`` does, in scalar arithmetic;
* no per-system Python objects: :class:`Single` holds arrays and numbers, the analysis builds legs,
  points and descriptions on first access.

Methods other than "svd" go through the reference path, and so do, in this numpy implementation,
mechanisms with sub-loops and a leg length scale at the edge of the noise rule of
:func:`storm_core.screws._rank.length_scale` (:func:`single_numpy` returns None).

Two implementations of these steps: :func:`single_numpy` (above) and the compiled kernel
``storm_core/analysis/_kernel.c`` (:func:`single_compiled`: the same steps in one C call, ~30 µs instead of
~400, with its own SVD, a one-sided Jacobi: :func:`kernel_svd`), built at install time when a C
compiler is there. :func:`single` takes the kernel when it is installed. Both give the same orders,
margins and systems; a basis may differ in the signs of its rows and, where a null space's canonical
basis is not unique (two equal singular values of its first halves: a pencil of couples, say), in the
choice within it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import ModuleType

import numpy as np

from storm_core._validate import FloatArray, IntArray
from storm_core.mechanism._mechanism import Mechanism
from storm_core.screws._convention import CROSS9
from storm_core.screws._rank import ABSOLUTE_LENGTH_NOISE, HAT_ZERO, LENGTH_NOISE


def _private_svd() -> np.ufunc | None:
    """The gufunc under ``numpy.linalg.svd`` (the same LAPACK call without the wrapper's ~13 µs), if this
    numpy has it and it answers as the public function does on a probe matrix; else None (the public
    function is used)."""
    try:
        from numpy.linalg import _umath_linalg

        svd_f: np.ufunc = _umath_linalg.svd_f
        probe = np.array([[3.0, 1.0, 0.5], [1.0, 2.0, 0.25]])
        u, sv, vh = svd_f(probe, signature="d->ddd")
        ur, svr, vhr = np.linalg.svd(probe, full_matrices=True)
        same = (u.shape, sv.shape, vh.shape) == (ur.shape, svr.shape, vhr.shape)
        if not (same and np.allclose(sv, svr, rtol=1e-14, atol=0.0)
                and np.allclose(np.abs(u), np.abs(ur), atol=1e-14)):
            return None
        return svd_f
    except Exception:  # pragma: no cover - a numpy without it, or with another signature
        return None


_SVD_F: np.ufunc | None = _private_svd()

_KERNEL: ModuleType | None
try:  # the compiled kernel, built at install time when a C compiler is there (setup.py: optional)
    from storm_core.analysis import _kernel as _KERNEL
except ImportError:  # pragma: no cover - an install without a C compiler: numpy does it
    _KERNEL = None


def kernel_available() -> bool:
    """Whether the compiled kernel :mod:`storm_core.analysis._kernel` is installed (then :func:`single`
    uses it)."""
    return _KERNEL is not None


def _kernel() -> ModuleType:
    assert _KERNEL is not None
    return _KERNEL


def kernel_svd(a: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The compiled kernel's SVD (one-sided Jacobi) of one matrix ``a (m, n)``, ``n ≤ 6``: the singular
    values ``(n,)`` (descending; the last ``n − m`` zero to rounding when ``m < n``) and ``Vᵀ (n, n)``, as
    ``np.linalg.svd(a)[1:]`` up to the choice of basis within repeated singular values and signs."""
    a = np.ascontiguousarray(a, dtype=float)
    m, n = a.shape
    s, vh = np.empty(n), np.empty((n, n))
    if _kernel().svd(a, m, n, s, vh):
        raise np.linalg.LinAlgError("SVD did not converge")
    return s, vh


_EPS = float(np.finfo(float).eps)
_EPS4, _EPS8 = 4 * _EPS, 8 * _EPS
_PAD3 = [[0.0] * 6] * 3
_UNIT_COUPLES = [[1.0, 0, 0, 0, 0, 0], [0, 1.0, 0, 0, 0, 0], [0, 0, 1.0, 0, 0, 0]]  # [0; e_i], swapped


def _svd(a: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Singular values and ``Vᵀ`` of ``np.linalg.svd(a, full_matrices=True)`` for a stack ``(M, k, n)`` of
    finite matrices (a LAPACK failure leaves NaN singular values: then the public function, which raises)."""
    if _SVD_F is None:  # pragma: no cover
        _, s, vh = np.linalg.svd(a, full_matrices=True)
        return s, vh
    _, s, vh = _SVD_F(a, signature="d->ddd")
    return s, vh


@dataclass(frozen=True)
class SinglePlan:
    """Per-mechanism tables of :func:`single` (cached on the mechanism's program).

    ``leg_index (L, k)``: rows of ``[screws | zero row]`` of each leg's joints (padded with the zero
    row, as the reference's gather; with the sub-loops' twist systems, the leg's twist system);
    ``finite (L, k)``: 1 for the screws of finite pitch (``|ω| = 1``), 0 for prismatic screws and
    padding; ``weight``: ``finite`` divided by the number of finite rows of the leg (the means of the
    normalization); ``n_finite``, ``leg_joints``: per leg; ``kernel_tables``: the tables of
    :mod:`storm_core.analysis._kernel` (sizes, integers, reals: see ``run`` in ``_kernel.c``);
    ``subloops``: the
    mechanism has sub-loops (only the kernel does those); ``leg_subs``: each leg's sub-loops (indices
    into ``Single.subs``).
    """

    leg_index: IntArray
    finite: FloatArray
    weight: FloatArray
    n_finite: tuple[int, ...]
    leg_joints: tuple[int, ...]
    carried_dof: int
    kernel_tables: tuple[IntArray, IntArray, FloatArray]
    subloops: bool
    leg_subs: tuple[tuple[int, ...], ...]


def plan_of(mech: Mechanism) -> SinglePlan | None:
    """The plan of ``mech``, or None when the lean path does not apply (a leg with neither joints nor
    sub-loops, a screw that is not a unit twist). Mechanisms with sub-loops get a plan for the compiled
    kernel only (``SinglePlan.subloops``)."""
    prog = mech.program
    memo = prog.memo
    if "single" in memo:
        out = memo["single"]
        return out if isinstance(out, SinglePlan) else None
    plan: SinglePlan | None = None
    plans = mech.leg_plans
    w = np.linalg.norm(prog.screws[:, :3], axis=1) if prog.n_steps else np.zeros(0)
    if plans and prog._unit_twists and not mech.couplings and all(p.joints or p.subloops for p in plans):
        k = prog.n_steps
        width = max(max(len(p.joints) for p in plans), 1)
        index = np.array([list(p.joints) + [k] * (width - len(p.joints)) for p in plans], np.int64)
        ext = np.append(w, 0.0)
        finite = (ext[index] > 0.0).astype(float)
        n_finite = finite.sum(axis=1)
        weight = finite / np.maximum(n_finite, 1.0)[:, None]
        leg_subs: list[tuple[int, ...]] = []
        count = 0
        for p in plans:
            leg_subs.append(tuple(range(count, count + len(p.subloops))))
            count += len(p.subloops)
        plan = SinglePlan(
            index,
            finite,
            weight,
            tuple(int(x) for x in n_finite),
            tuple(len(p.joints) for p in plans),
            sum(j.dof for j in mech.carried),
            _kernel_tables(mech, index, leg_subs),
            count > 0,
            tuple(leg_subs),
        )
    memo["single"] = plan
    return plan


def _kernel_tables(mech: Mechanism, index: IntArray, leg_subs: list[tuple[int, ...]]
                   ) -> tuple[IntArray, IntArray, FloatArray]:
    """The tables of ``_kernel.run`` (see ``run`` in ``_kernel.c``): sizes; integers: the coordinate of
    each exponential (base row last), the parents, the closure ends (base: K), the legs' joint rows, the
    sub-loop branches' steps, the sub-loops' branches and the legs' sub-loops (offsets, then values);
    reals: ``Q``, the reference screws, the closure centre and the cleaning rules (``HAT_ZERO``,
    ``LENGTH_NOISE``, ``ABSOLUTE_LENGTH_NOISE``: stated once, in storm_core.screws._rank)."""
    prog = mech.program
    table, coord, _, _, par, _ = prog._lean_plan
    ends = prog._closure_ends
    branches: list[tuple[int, ...]] = []
    sub_branches: list[tuple[int, ...]] = []
    for p in mech.leg_plans:  # sub-loops numbered leg by leg, as leg_subs
        for sub in p.subloops:
            sub_branches.append(tuple(range(len(branches), len(branches) + len(sub))))
            branches.extend(sub)

    def csr(groups: list[tuple[int, ...]]) -> tuple[IntArray, IntArray]:
        offsets = np.cumsum([0] + [len(g) for g in groups]).astype(np.int64)
        return offsets, np.array([x for g in groups for x in g], np.int64)

    parts = [csr(branches), csr(sub_branches), csr(leg_subs)]
    sizes = np.array([prog.n_steps, ends.shape[0], index.shape[0], index.shape[1], mech.nq, len(branches),
                      len(sub_branches), parts[0][1].size, parts[1][1].size, parts[2][1].size], np.int64)
    ints = np.concatenate([coord, par, ends.ravel(), index.ravel(), *(a for pair in parts for a in pair)])
    reals = np.concatenate([table.ravel(), prog.screws.ravel(), prog.centre,
                            [HAT_ZERO, LENGTH_NOISE, ABSOLUTE_LENGTH_NOISE]])
    return sizes, np.ascontiguousarray(ints, dtype=np.int64), np.ascontiguousarray(reals, dtype=float)


@dataclass(frozen=True)
class Single:
    """One configuration analysed (see :func:`single`).

    ``screws (K + 1, 6)`` (last row zero), ``poses (K + 1, 4, 4)`` (last: the base; None at the reference
    configuration: identities), ``closure``; per
    leg: ``leg_order``, ``leg_kept``, ``leg_dropped``, ``leg_con`` (its ``6 − order`` constraint wrenches,
    unit screws, ``(6 − order, 6)``); the platform: ``plat_order`` (order of the constraint span) with its
    margins, ``plat_twists (dof, 6)``, ``plat_con (C, 6)`` (the leg constraint wrenches stacked),
    ``rotations``; ``leg_idle`` (idle freedoms per leg); with sub-loops, ``subs (S, 6, 6)`` their twist
    systems (the first ``sub_order[s]`` rows of ``subs[s]``).
    """

    screws: FloatArray
    poses: FloatArray | None
    closure: float
    leg_order: tuple[int, ...]
    leg_kept: tuple[float, ...]
    leg_dropped: tuple[float, ...]
    leg_con: tuple[FloatArray, ...]
    plat_order: int
    plat_kept: float
    plat_dropped: float
    plat_twists: FloatArray
    plat_con: FloatArray
    rotations: int
    leg_idle: tuple[int, ...]
    subs: FloatArray | None = None
    sub_order: tuple[int, ...] = ()


def _decide(sv: list[float], tol: float) -> tuple[int, float, float]:
    """Order, smallest kept and largest dropped relative singular value of the singular values ``sv``
    (descending, as LAPACK returns them), as ``_svd_small`` decides them."""
    smax = sv[0] if sv else 0.0
    if not smax > 0.0:
        if smax != smax:  # NaN: LAPACK did not converge
            raise np.linalg.LinAlgError("SVD did not converge")
        return 0, math.inf, 0.0
    order = 0
    for x in sv:
        if not x / smax > tol:
            break
        order += 1
    return order, sv[order - 1] / smax, sv[order] / smax if order < len(sv) else 0.0


def _turned(null: FloatArray) -> FloatArray:
    """:func:`storm_core.screws._rank.canonical_null` of one null-space basis ``(c, 6)``: turned by the left
    singular vectors ``U`` of its first halves (``Uᵀ null``) when ``c ≥ 2``."""
    if null.shape[0] < 2:
        return null
    u = _svd_u(np.ascontiguousarray(null[:, :3]))
    out: FloatArray = u.T @ null
    return out


def _svd_u(a: FloatArray) -> FloatArray:
    """``U`` of ``np.linalg.svd(a, full_matrices=True)`` for one finite matrix ``a``."""
    if _SVD_F is None:  # pragma: no cover
        u: FloatArray = np.linalg.svd(a, full_matrices=True)[0]
        return u
    left, s, _ = _SVD_F(a, signature="d->ddd")
    if not np.isfinite(s).all():
        np.linalg.svd(a)  # raises LinAlgError
    found: FloatArray = left
    return found


def _restored(null: list[list[float]], c: list[float], length: float) -> list[list[float]]:
    """Normalized null vectors mapped back to world unit screws: ``_restored_small`` on one system
    (``[ŝ; L m̂ + c × ŝ]``, entries at the rounding of that map or below ``4 eps`` of the largest set to
    zero — after which ``unit_screws``' own cleaning changes nothing — then unit direction or moment)."""
    cx, cy, cz = c
    csize = math.sqrt(cx * cx + cy * cy + cz * cz)
    out = []
    for y in null:
        a, b, d, e, f, g = [v if v >= HAT_ZERO or v <= -HAT_ZERO else 0.0 for v in y]
        row = [a, b, d, e * length + (cy * d - cz * b), f * length + (cz * a - cx * d),
               g * length + (cx * b - cy * a)]
        mag = [abs(v) for v in row]
        rounding = csize * math.sqrt(a * a + b * b + d * d) + length * math.sqrt(e * e + f * f + g * g)
        limit = max(_EPS4 * max(mag), _EPS8 * rounding)
        r0, r1, r2, r3, r4, r5 = [v if m > limit else 0.0 for v, m in zip(row, mag, strict=True)]
        sn = r0 * r0 + r1 * r1 + r2 * r2
        mn = r3 * r3 + r4 * r4 + r5 * r5
        scale = 1.0 / math.sqrt(sn if sn > 0.0 else mn if mn > 0.0 else 1.0)
        out.append([r0 * scale, r1 * scale, r2 * scale, r3 * scale, r4 * scale, r5 * scale])
    return out


def _length(length2: float, own2: float) -> float:
    """:func:`storm_core.screws._rank.length_scale` of one system."""
    if length2 > own2 * LENGTH_NOISE**2 and length2 > ABSOLUTE_LENGTH_NOISE**2:
        return math.sqrt(length2)
    return max(math.sqrt(own2), 1.0)


def _platform_hat(rows: list[list[float]]) -> tuple[list[list[float]], tuple[float, float, float], float]:
    """Normalized rows (halves swapped, unit) of the system ``rows``, its centre and length scale, by the
    rules of ``_svd_small`` (the centre of the finite-pitch axes' points, the RMS moment length)."""
    info = []
    cnt = 0
    px = py = pz = 0.0
    for sx, sy, sz, mx, my, mz in rows:
        ss = sx * sx + sy * sy + sz * sz
        s0s0 = mx * mx + my * my + mz * mz
        inv = 1.0 / ss if ss > 1e-24 * s0s0 and ss > 0.0 else 0.0
        if inv:
            cnt += 1
            px += (sy * mz - sz * my) * inv
            py += (sz * mx - sx * mz) * inv
            pz += (sx * my - sy * mx) * inv
        info.append((inv, s0s0 * inv))
    denom = 1.0 / max(cnt, 1)
    cx, cy, cz = px * denom, py * denom, pz * denom
    shifted = []
    length2 = 0.0
    own2 = cx * cx + cy * cy + cz * cz
    for (sx, sy, sz, mx, my, mz), (inv, own) in zip(rows, info, strict=True):
        hx, hy, hz = mx - (cy * sz - cz * sy), my - (cz * sx - cx * sz), mz - (cx * sy - cy * sx)
        length2 += (hx * hx + hy * hy + hz * hz) * inv
        own2 = max(own2, own)
        shifted.append((hx, hy, hz, sx, sy, sz))
    length = _length(length2 * denom, own2)
    hat = []
    for hx, hy, hz, sx, sy, sz in shifted:
        hx, hy, hz = hx / length, hy / length, hz / length
        norm = math.sqrt(hx * hx + hy * hy + hz * hz + sx * sx + sy * sy + sz * sz)
        norm = norm if norm > 0.0 else 1.0
        hat.append([hx / norm, hy / norm, hz / norm, sx / norm, sy / norm, sz / norm])
    return hat, (cx, cy, cz), length


def single(mech: Mechanism, plan: SinglePlan, q: FloatArray, tol: float) -> Single | None:
    """The analysis arrays of ``mech`` at ``q (nq,)`` (see :func:`single_numpy`): by the compiled kernel
    (:mod:`storm_core.analysis._kernel`) when it is installed, else by numpy (None with sub-loops: the
    reference
    path does those)."""
    if _KERNEL is None:
        return None if plan.subloops else single_numpy(mech, plan, q, tol)
    return single_compiled(mech, plan, q, tol)


def single_compiled(mech: Mechanism, plan: SinglePlan, q: FloatArray, tol: float) -> Single | None:
    """:func:`single_numpy` in one call of the compiled kernel (the same steps, in C)."""
    kernel = _kernel()
    k1 = mech.program.n_steps + 1
    n_legs = plan.leg_index.shape[0]
    screws = np.empty((k1, 6))
    poses = np.empty((k1, 4, 4))
    con = np.empty((6 * n_legs, 6))
    twists = np.empty((6, 6))
    sizes, ints, reals = plan.kernel_tables
    subs = np.empty((max(int(sizes[6]), 1), 6, 6))
    qc = np.ascontiguousarray(q, dtype=float)
    out = kernel.run(sizes, ints, reals, qc, tol, screws, poses, con, twists, subs)
    status = out[0]
    if status:
        if status == 2:
            raise np.linalg.LinAlgError("SVD did not converge")
        # more legs, rows or steps than the kernel's fixed buffers
        return None if plan.subloops else single_numpy(mech, plan, q, tol)
    (_, reference, closure, leg_order, leg_kept, leg_dropped, leg_idle, sub_order, n_con, p_order, p_kept,
     p_dropped, rot) = out
    cons = []
    start = 0
    for order in leg_order:
        cons.append(con[start : start + 6 - order])
        start += 6 - order
    return Single(
        screws,
        None if reference else poses,
        closure,
        leg_order,
        leg_kept,
        leg_dropped,
        tuple(cons),
        p_order,
        p_kept,
        p_dropped,
        twists[: 6 - p_order],
        con[:n_con],
        rot,
        leg_idle,
        subs if plan.subloops else None,
        sub_order,
    )


def single_numpy(mech: Mechanism, plan: SinglePlan, q: FloatArray, tol: float) -> Single | None:
    """The analysis arrays of ``mech`` at ``q (nq,)`` (no locked systems, no end effector: those are
    computed on first access by the reference path), or None when a leg's length scale is at the edge
    of the noise rule or the mechanism has sub-loops (the reference path decides those)."""
    if plan.subloops:
        return None
    prog = mech.program
    poses: FloatArray | None
    if q.any():
        screws, poses, closure = prog.lean(q)
    else:  # the reference configuration: the screws as given, the loops closed by construction
        screws = np.append(prog.screws, np.zeros((1, 6)), axis=0)
        poses = None
        closure = 0.0

    # legs: one normalization for all (unit twists: |s|² is 1 or 0), one SVD
    x = screws[plan.leg_index]  # (L, k, 6)
    n_legs, k = x.shape[0], x.shape[1]
    s, s0 = x[..., :3], x[..., 3:]
    # centre: the mean of the points s × s0 nearest the origin of the finite-pitch axes (eq. 2)
    points = (s[..., :, None] * s0[..., None, :]).reshape(n_legs, k, 9)
    centre = ((plan.weight[:, None, :] @ points) @ CROSS9)[:, 0]
    shifted = s0 - (centre[:, None, :, None] * s[..., None, :]).reshape(n_legs, k, 9) @ CROSS9
    mm = np.einsum("lki,lki->lk", shifted, shifted)
    length2 = (plan.weight[:, None, :] @ mm[:, :, None])[:, 0, 0]
    lengths = []
    centres = centre.tolist()
    for i, (l2, c) in enumerate(zip(length2.tolist(), centres, strict=True)):
        # the largest |s0|² of a finite row is below (|shifted| + |c|)² ≤ (√(n l2) + |c|)²: above both
        # noise levels, the length is sqrt(l2) whatever the coordinates' own length (length_scale)
        bound = (math.sqrt(plan.n_finite[i] * l2) + math.sqrt(c[0] ** 2 + c[1] ** 2 + c[2] ** 2)) ** 2
        if not (l2 > bound * LENGTH_NOISE**2 and l2 > ABSOLUTE_LENGTH_NOISE**2) or bound > 1e20:
            return None
        lengths.append(math.sqrt(l2))
    inv_length = 1.0 / np.array(lengths)
    # |x̂|² = |s0 − c × s|² / L² + |s|² (|s|² = 1 or 0); zero (padding) rows stay zero
    norm2 = mm * (inv_length * inv_length)[:, None] + plan.finite
    scale = 1.0 / np.sqrt(np.maximum(norm2, 1e-300))
    hat = np.empty((n_legs, k, 6))
    np.multiply(shifted, (scale * inv_length[:, None])[..., None], out=hat[..., :3])
    np.multiply(s, scale[..., None], out=hat[..., 3:])
    sv, vh = _svd(hat)
    leg_order, leg_kept, leg_dropped = [], [], []
    cons = []
    con_rows: list[list[float]] = []
    for i, row in enumerate(sv.tolist()):
        order, kept, dropped = _decide(row, tol)
        leg_order.append(order)
        leg_kept.append(kept)
        leg_dropped.append(dropped)
        rows = _restored(_turned(vh[i, order:]).tolist(), centres[i], lengths[i])
        cons.append(rows)
        con_rows.extend(rows)

    # platform: the span of the leg constraints, then with the three couples (rotations)
    phat, pc, plength = _platform_hat(con_rows)
    psv, pvh = _svd(np.array([phat + _PAD3, phat + _UNIT_COUPLES]))
    first, second = psv.tolist()
    p_order, p_kept, p_dropped = _decide(first, tol)
    rotations = _decide(second, tol)[0] - p_order
    plat = _restored(_turned(pvh[0, p_order:]).tolist(), list(pc), plength)
    return Single(
        screws,
        poses,
        closure,
        tuple(leg_order),
        tuple(leg_kept),
        tuple(leg_dropped),
        tuple(np.array(r).reshape(-1, 6) for r in cons),
        p_order,
        p_kept,
        p_dropped,
        np.array(plat).reshape(-1, 6),
        np.array(con_rows).reshape(-1, 6),
        rotations,
        tuple(j - o for j, o in zip(plan.leg_joints, leg_order, strict=True)),
    )
