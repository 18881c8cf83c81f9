"""Motion/force transmission indices of parallel mechanisms (Wang, Liu, Wang & Chen 2010, "Performance
evaluation of parallel manipulators: motion/force transmissibility and its index", Mech. Mach. Theory
45(10): the input, output and local transmission indices), batched over configurations.

Convention: twists ``[ω; v]``, wrenches ``[f; m]``, the reciprocal product (virtual power)
``$_T ∘ $_X = f · v + m · ω`` (STORM eq. 3). For a leg ``i`` with one actuated joint (unit screw ``$_Ai``):

- the *transmission wrench* ``$_Ti`` is the wrench reciprocal to the leg's passive joints and not to
  the actuated one; it is unique up to the leg's constraint wrenches (reciprocal to the whole leg), and
  chosen Euclidean-orthogonal to them in coordinates centred at the leg's platform joint ``c_i``
  (for an RPS leg: the force along the leg through the S joint). The indices below do not depend on
  this choice except through ``$_Ti``'s pitch and axis, which it fixes.
- the *output twist* ``$_Oi`` is the platform twist with every actuator but ``i`` locked: reciprocal to
  every leg's constraint wrenches and to ``$_Tj`` for ``j ≠ i``.
- the index of a twist ``$_X`` (pitch ``h_X``) and a unit wrench ``$_T`` (pitch ``h_T``) applied at a
  point ``P`` is ``|$_T ∘ $_X| / sqrt((h_X + h_T)² + d_P²)`` with ``d_P`` the distance from ``P`` to the
  twist axis (Wang et al.'s ``|$_T ∘ $_X|_max`` with the largest distance taken at ``P``); for a pure
  translation ``|f̂ · v̂|``, for a couple ``|m̂ · ω̂|``. For a force and a rotation it is the cosine of the
  pressure angle, the angle between the force and the velocity of ``P``. It lies in ``[0, 1]``.
- input index ``λ_i`` = index(``$_Ai``, ``$_Ti``, ``P`` = the joint after the actuated one);
  output index ``η_i`` = index(``$_Oi``, ``$_Ti``, ``P = c_i``); local transmission index
  ``LTI = min_i min(λ_i, η_i)``, 0 at a singularity, 1 at the best transmission.

They apply to parallel mechanisms whose legs have one actuated one-freedom joint each, no sub-loops, as
many legs as the platform has freedoms (the constraint wrenches of all legs span ``6 − L``) and one
transmission wrench per leg, checked at the reference configuration (:func:`transmission_plan`); elsewhere
the indices are NaN.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from storm_core._validate import FloatArray, IntArray
from storm_core.mechanism import Joint, Mechanism

#: Singular values below this (relative to the largest) count as zero in the ranks of
#: :func:`transmission_plan`.
NULL_RTOL = 1e-9



@dataclass(frozen=True)
class TransmissionPlan:
    """Which steps of the compiled program make each leg: ``passive (L, k−1)`` and ``actuated (L,)`` step
    indices, ``input_point (L,)`` and ``platform_point (L,)`` joint indices into ``joint_steps`` /
    ``joint_points``, and the dimensions decided at the reference configuration: ``wrench_dims (L,)``
    (wrenches reciprocal to the passive joints) and ``constraint_dims (L,)``."""

    passive: IntArray
    actuated: IntArray
    points: FloatArray  # (2 L, 3): per leg the input point and the platform point (program frame, q = 0)
    point_steps: IntArray  # (2 L,) the step carrying each point (n_steps: the base)
    wrench_dims: IntArray
    constraint_dims: IntArray


def _leg_steps(mech: Mechanism, leg_joints: tuple[Joint, ...]) -> list[int]:
    step_of = {int(c): k for k, c in enumerate(mech.program.coord)}
    return [step_of[mech.index(j.name, f)] for j in leg_joints for f in range(j.dof)]


def transmission_plan(mech: Mechanism) -> TransmissionPlan | None:
    """The plan of :func:`transmission_indices` for ``mech``, or None where the indices do not apply."""
    if mech.topology != "parallel" or len(mech.legs) < 2 or any(not leg.joints for leg in mech.legs):
        return None
    prog = mech.program
    passive, actuated, points, point_steps = [], [], [], []
    n_steps = prog.n_steps
    for leg in mech.legs:
        if any(not isinstance(e, Joint) for e in leg.elements):
            return None
        joints = leg.joints
        acts = [(j, f) for j in joints for f in range(j.dof) if j.actuated[f]]
        if len(acts) != 1 or acts[0][0].dof != 1:
            return None
        steps = _leg_steps(mech, joints)
        a = steps[[j.name for j in joints for _ in range(j.dof)].index(acts[0][0].name)]
        passive.append([s for s in steps if s != a])
        actuated.append(a)
        after = joints[[j.name for j in joints].index(acts[0][0].name) + 1:] or joints[-1:]
        for joint in (after[0], joints[-1]):  # the point after the actuator, the platform joint
            first = steps[[j.name for j in joints for _ in range(j.dof)].index(joint.name)]
            parent = int(prog.parent[first])
            points.append(joint.point - prog.origin)
            point_steps.append(n_steps if parent < 0 else parent)
    if len({len(p) for p in passive}) != 1:
        return None
    plan = TransmissionPlan(np.array(passive, np.int64), np.array(actuated, np.int64), np.array(points),
                            np.array(point_steps, np.int64), np.zeros(0, np.int64), np.zeros(0, np.int64))
    s = prog.screws_at(prog.poses(np.zeros((1, mech.nq))))[0]
    wd, cd, every = [], [], []
    for i in range(len(mech.legs)):
        whole = s[np.append(plan.passive[i], plan.actuated[i])]
        wd.append(6 - _rank(s[plan.passive[i]]))
        cd.append(6 - _rank(whole))
        every.append(_null(whole[None], cd[-1])[0])
    # one transmission wrench per leg, and the platform's freedoms one per leg (the constraints span 6 − L)
    if any(w - c != 1 for w, c in zip(wd, cd, strict=True)) or _rank(np.concatenate(every)) != 6 - len(wd):
        return None
    return TransmissionPlan(plan.passive, plan.actuated, plan.points, plan.point_steps,
                            np.array(wd, np.int64), np.array(cd, np.int64))


def _rank(rows: FloatArray) -> int:
    sv = np.linalg.svd(rows, compute_uv=False)
    return int(np.sum(sv > NULL_RTOL * max(float(sv[0]), 1.0))) if sv.size else 0


def _swap(x: FloatArray) -> FloatArray:
    """``[a; b] -> [b; a]``: ``x ∘ y = x · swap(y)``."""
    return np.concatenate([x[..., 3:], x[..., :3]], axis=-1)


def _shift(x: FloatArray, c: FloatArray) -> FloatArray:
    """Screws ``x (N, k, 6)`` with their moments taken about ``c (N, 3)``: ``[s; s0 − c × s]``."""
    return np.concatenate([x[..., :3], x[..., 3:] - np.cross(c[:, None, :], x[..., :3])], axis=-1)


def _null(rows: FloatArray, dim: int) -> FloatArray:
    """``(N, dim, 6)``: a basis of the vectors ``y`` with ``rows · swap(y) = 0`` (reciprocal screws)."""
    _, _, vh = np.linalg.svd(rows, full_matrices=True)
    return _swap(vh[:, 6 - dim:, :])


def pair_index(twist: FloatArray, wrench: FloatArray, point: FloatArray) -> FloatArray:
    """The transmission index ``(N,)`` of twists ``(N, 6)`` and wrenches ``(N, 6)`` applied at points
    ``(N, 3)`` (module docstring; all in one frame)."""
    w, v = twist[:, :3], twist[:, 3:]
    f, m = wrench[:, :3], wrench[:, 3:]
    nw, nv = np.linalg.norm(w, axis=1), np.linalg.norm(v, axis=1)
    nf, nm = np.linalg.norm(f, axis=1), np.linalg.norm(m, axis=1)
    tiny = 1e-12
    rotation = nw > tiny * np.maximum(nv, 1.0)
    force = nf > tiny * np.maximum(nm, 1.0)
    power = np.abs(np.einsum("ni,ni->n", f, v) + np.einsum("ni,ni->n", m, w))
    safe_w, safe_f = np.where(rotation, nw, 1.0), np.where(force, nf, 1.0)
    h_x = np.einsum("ni,ni->n", w, v) / safe_w**2
    h_t = np.einsum("ni,ni->n", f, m) / safe_f**2
    axis_point = np.cross(w, v) / safe_w[:, None] ** 2
    d_p = np.linalg.norm(np.cross(point - axis_point, w / safe_w[:, None]), axis=1)
    bound = np.sqrt((h_x + h_t) ** 2 + d_p**2)
    general = power / (safe_w * safe_f * np.where(bound > tiny, bound, 1.0))
    general = np.where(bound > tiny, general, 0.0)
    translation = np.abs(np.einsum("ni,ni->n", f, v)) / (safe_f * np.where(nv > tiny, nv, 1.0))
    couple = np.abs(np.einsum("ni,ni->n", m, w)) / (np.where(nm > tiny, nm, 1.0) * safe_w)
    out = np.where(rotation, np.where(force, general, couple), np.where(force, translation, 0.0))
    clipped: FloatArray = np.clip(out, 0.0, 1.0)
    return clipped


def transmission_indices(mech: Mechanism, qs: FloatArray, plan: TransmissionPlan | None = None
                         ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(input (N, L), output (N, L), local (N,))`` transmission indices at the configurations
    ``qs (N, nq)`` (closed; module docstring); NaN where they do not apply.

    One QR factorisation per leg: in coordinates centred at ``c_i``, the swapped screws
    ``swap([P; A])`` (passive first, the actuated one last) have orthonormal columns ``Q``; column ``k`` of
    ``Q`` (after the ``k`` passive ones) is ``swap(A)``'s part orthogonal to the passive screws, which is
    ``$_Ti`` (reciprocal to ``P``, Euclidean-orthogonal to the constraints), and the remaining columns are the
    constraint wrenches ``C_i``. With the constraints and the ``T_j`` stacked as the rows of ``B`` (6 x 6 when
    the legs' constraints are independent), ``swap($_Oi)`` is column ``6 − L + i`` of ``B⁻¹``: reciprocal to
    every constraint and to ``T_j``, ``j ≠ i``. With redundant constraints, the platform twists ``X`` (the
    null space of ``Σ CᵀC``, one ``eigh``) and ``$_Oi = X c`` with ``c`` column ``i`` of
    ``[T_j ∘ X_k]⁻¹``."""
    plan = plan if plan is not None else transmission_plan(mech)
    n, n_legs = qs.shape[0], len(mech.legs)
    if plan is None or n == 0:
        nan = np.full((n, n_legs), np.nan)
        return nan, nan.copy(), np.full(n, np.nan)
    prog = mech.program
    g = prog.poses(qs)
    s = prog.screws_at(g)  # (N, K, 6), program frame
    rot = np.concatenate([g.rot, np.broadcast_to(np.eye(3), (n, 1, 3, 3))], axis=1)
    pos = np.concatenate([g.pos, np.zeros((n, 1, 3))], axis=1)
    pts = np.einsum("nkij,kj->nki", rot[:, plan.point_steps], plan.points) + pos[:, plan.point_steps]
    wrenches, constraints = [], []
    for i in range(n_legs):
        c = pts[:, 2 * i + 1]
        steps = np.append(plan.passive[i], plan.actuated[i])
        q, _ = np.linalg.qr(np.swapaxes(_swap(_shift(s[:, steps], c)), 1, 2), mode="complete")  # (N, 6, 6)
        k = plan.passive.shape[1]
        rows = np.swapaxes(q[:, :, k : k + 1 + int(plan.constraint_dims[i])], 1, 2)  # T, then C (centred)
        back = _shift(rows, -c)  # moments about the program origin again
        wrenches.append(back[:, 0])
        constraints.append(back[:, 1:])
    every = np.concatenate(constraints, axis=1)
    tws = np.stack(wrenches, axis=1)
    if every.shape[1] == 6 - n_legs:  # independent constraints: the dual basis of [C; T]
        basis = np.concatenate([every, tws], axis=1)
        try:
            dual = np.linalg.inv(basis)
        except np.linalg.LinAlgError:  # exactly singular somewhere in the batch
            dual = np.linalg.pinv(basis)
        outs = _swap(np.swapaxes(dual[:, :, 6 - n_legs :], 1, 2))  # (N, L, 6)
    else:
        _, vec = np.linalg.eigh(np.swapaxes(every, 1, 2) @ every)
        twists = _swap(np.swapaxes(vec[:, :, :n_legs], 1, 2))  # reciprocal to every constraint
        m = tws @ np.swapaxes(_swap(twists), 1, 2)  # T_j ∘ X_k
        coef = np.linalg.pinv(m)
        outs = np.swapaxes(coef, 1, 2) @ twists  # row i: O_i
    iti = np.empty((n, n_legs))
    oti = np.empty((n, n_legs))
    for i in range(n_legs):
        iti[:, i] = pair_index(s[:, plan.actuated[i]], wrenches[i], pts[:, 2 * i])
        oti[:, i] = pair_index(outs[:, i], wrenches[i], pts[:, 2 * i + 1])
    lti: FloatArray = np.minimum(iti.min(axis=1), oti.min(axis=1))
    return iti, oti, lti


__all__ = ["NULL_RTOL", "TransmissionPlan", "pair_index", "transmission_indices",
           "transmission_plan"]
