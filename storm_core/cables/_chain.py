"""Cable statics, force closure and tensions of a cable-driven serial :class:`storm_core.Mechanism` at a
configuration, in one call each (the methods :meth:`Mechanism.cable_statics`, :meth:`Mechanism.force_closure`,
:meth:`Mechanism.force_closure_batch` and :meth:`Mechanism.tensions` delegate here).

The joint twists, the cables' end points (each moved with its link: the attachment with ``cable.link``, the
anchor with ``cable.anchor_link``) and the cable wrenches come from one forward-kinematics pass, and the
structure matrix from them (the link numbering of :mod:`storm_core.cables`). ``q`` may be one configuration
``(nq,)`` or a batch ``(..., nq)``; the arrays follow its leading shape.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from storm_core._tolerances import CABLE_ZERO_LENGTH
from storm_core._validate import FloatArray, IntArray, as_float_array, check_tolerance
from storm_core.analysis._single import cable_statics_compiled, kernel_available, plan_of
from storm_core.cables._closure import (
    BatchForceClosure,
    ClosureMethod,
    ForceClosure,
    batch_force_closure,
    force_closure,
)
from storm_core.cables._statics import screw_rows
from storm_core.cables._tensions import (
    TENSION_FEAS_TOL,
    TensionDistribution,
    TensionMethod,
    checked_bounds,
    distribute,
)

if TYPE_CHECKING:
    from storm_core.mechanism import Mechanism

_SWAP = np.array([3, 4, 5, 0, 1, 2])  # [f; m] -> [m; f]: a · swap(b) = a ∘ b


@dataclass(frozen=True)
class CableStatics:
    """The statics of a cable chain at ``q``: ``twists (..., n, 6)`` the unit joint twists (world, one row
    per coordinate, from the base), ``anchors`` / ``attachments (..., m, 3)`` the cables' end points,
    ``wrenches (..., m, 6)`` the unit cable wrenches on the links they pull, ``structure (..., n, m)`` the
    structure matrix ``A`` (``τ = A t``), ``links`` / ``anchor_links (m,)`` the links each cable pulls and
    is anchored on, and ``coordinate_links (n,)`` the link each coordinate's joint moves (``1..n`` for a
    chain of one-freedom joints)."""

    twists: FloatArray
    anchors: FloatArray
    attachments: FloatArray
    wrenches: FloatArray
    structure: FloatArray
    links: IntArray
    anchor_links: IntArray
    coordinate_links: IntArray

    def torques_for_wrench(self, wrench: npt.ArrayLike, link: npt.ArrayLike) -> FloatArray:
        """Joint torques ``(..., n)`` that hold the external ``wrench (..., 6)`` on link ``link`` (``1..n``):
        ``τ_j = −($_j ∘ w)`` for the coordinates whose joint moves that link, 0 for the others."""
        w = screw_rows(wrench, "wrench")
        idx = np.asarray(link)
        n_links = int(self.coordinate_links.max())
        if idx.dtype.kind not in "iu" or np.any((idx < 1) | (idx > n_links)):
            raise ValueError(f"link: expected link indices in 1..{n_links}, got {np.asarray(link).tolist()}")
        prod = (self.twists @ w[..., _SWAP, None])[..., 0]  # $_j ∘ w = $_j · [m; f] (eq. 3)
        out: FloatArray = np.where(self.coordinate_links <= idx[..., None], -prod, 0.0)
        return out


@dataclass(frozen=True)
class CableLayout:
    """The configuration-independent part of a cable chain's statics: ``links`` / ``anchor_links (m,)``,
    ``coordinate_links (n,)`` (the link each coordinate's joint moves), ``end_links (2 m,)`` and ``ends
    (2 m, 3)`` the links and reference positions of the anchors then the attachments, ``end_steps (2 m,)``
    the kinematic program's step whose pose moves each end's link (``n_steps``: the base), and ``acts (n,
    m)`` whether cable ``i`` acts across coordinate ``j``'s joint (``anchor_links[i] <
    coordinate_links[j] ≤ links[i]``)."""

    links: IntArray
    anchor_links: IntArray
    coordinate_links: IntArray
    end_links: IntArray
    ends: FloatArray
    end_steps: IntArray
    acts: npt.NDArray[np.bool_]


def _check_chain(mech: Mechanism) -> None:
    if mech.topology != "serial" or not mech.cables:
        raise ValueError(f"mechanism {mech.name!r}: expected a serial chain with cables, "
                         f"got a {mech.topology} mechanism with {len(mech.cables)} cables")


def cable_layout(mech: Mechanism, link_steps: Sequence[int]) -> CableLayout:
    """:class:`CableLayout` of the cable-driven serial chain ``mech``, whose link ``k`` is moved by the pose
    of program step ``link_steps[k]`` (−1: the base); :attr:`Mechanism.cable_layout` keeps it."""
    _check_chain(mech)
    coordinate_links = np.zeros(mech.nq, dtype=np.int64)
    for k, joint in enumerate(mech.legs[0].joints, start=1):  # joint k moves link k
        for f in range(joint.dof):
            coordinate_links[mech.index(joint.name, f)] = k
    links = np.array([c.link for c in mech.cables], dtype=np.int64)
    anchor_links = np.array([c.anchor_link for c in mech.cables], dtype=np.int64)
    ends = np.array([c.anchor for c in mech.cables] + [c.attachment for c in mech.cables], dtype=float)
    acts = (coordinate_links[:, None] > anchor_links[None, :]) & (coordinate_links[:, None] <= links[None, :])
    end_links = np.concatenate([anchor_links, links])
    steps = np.asarray(link_steps, dtype=np.int64)[end_links]
    end_steps = np.where(steps < 0, mech.program.n_steps, steps)
    out = CableLayout(links, anchor_links, coordinate_links, end_links, ends, end_steps, acts)
    for arr in (links, anchor_links, coordinate_links, end_links, ends, end_steps, acts):
        arr.setflags(write=False)
    return out


def cable_statics(mech: Mechanism, q: npt.ArrayLike | None = None) -> CableStatics:
    """:class:`CableStatics` of the cable-driven serial chain ``mech`` at ``q`` (default: the reference)."""
    layout = mech.cable_layout
    qq = np.zeros(mech.nq) if q is None else as_float_array(q, "q")
    if qq.ndim == 0 or qq.shape[-1] != mech.nq:
        raise ValueError(f"q: expected shape (..., {mech.nq}) (one entry per coordinate), got {qq.shape}")
    prog = mech.program
    if qq.ndim == 1:  # one configuration: the compiled kernel, when it takes the chain
        one = _statics_compiled(mech, layout, qq)
        if one is not None:
            return one
    poses = prog.poses(qq)  # one forward-kinematics pass for the twists and the cables' end points
    twists = prog.world_screws(prog.screws_at(poses))
    g = prog.world_poses(poses)
    rot, pos = g.rot[..., layout.end_steps, :, :], g.pos[..., layout.end_steps, :]  # (..., 2m, 3, 3), (2m, 3)
    ends = np.einsum("...cij,cj->...ci", rot, layout.ends) + pos
    m = layout.links.size
    anchors, attachments = ends[..., :m, :], ends[..., m:, :]
    d = anchors - attachments
    length = np.sqrt(np.sum(d * d, axis=-1))
    if float(length.min()) <= CABLE_ZERO_LENGTH * max(1.0, float(np.abs(attachments).max())):  # cheap first
        short = length <= CABLE_ZERO_LENGTH * np.maximum(1.0, np.abs(attachments).max(axis=-1))
        if short.any():
            i = int(np.argwhere(short)[0, -1])
            label = mech.cables[i].name or str(i + 1)
            raise ValueError(f"mechanism {mech.name!r}: cable {label!r} has zero length at q")
    u = d / length[..., None]
    p = attachments
    moment = np.stack([p[..., 1] * u[..., 2] - p[..., 2] * u[..., 1],
                       p[..., 2] * u[..., 0] - p[..., 0] * u[..., 2],
                       p[..., 0] * u[..., 1] - p[..., 1] * u[..., 0]], axis=-1)  # p × u
    # A[j, i] = $_j ∘ w_i = ω_j · m_i + v_j · f_i (eq. 3) where the cable acts across the joint
    prod = twists[..., :3] @ np.swapaxes(moment, -1, -2) + twists[..., 3:] @ np.swapaxes(u, -1, -2)
    structure: FloatArray = np.where(layout.acts, prod, 0.0)
    wrenches = np.concatenate([u, moment], axis=-1)
    return CableStatics(twists, anchors, attachments, wrenches, structure, layout.links, layout.anchor_links,
                        layout.coordinate_links)


def _statics_compiled(mech: Mechanism, layout: CableLayout, q: FloatArray) -> CableStatics | None:
    """:func:`cable_statics` at one configuration in one call of the compiled kernel (``cable_statics`` in
    ``storm_core/analysis/_kernel_kin.c``: the same formulas); None without the kernel or its tables."""
    tables = _kernel_tables(mech, layout)
    if tables is None:
        return None
    sizes, ints, reals, cable_ints, cable_reals = tables
    n, m = mech.program.n_steps, layout.links.size
    twists, ends = np.empty((n, 6)), np.empty((2 * m, 3))
    wrenches, structure = np.empty((m, 6)), np.empty((n, m))
    short = cable_statics_compiled(sizes, ints, reals, q, cable_ints, cable_reals, twists, ends, wrenches,
                                   structure)
    if short >= 0:
        label = mech.cables[short].name or str(short + 1)
        raise ValueError(f"mechanism {mech.name!r}: cable {label!r} has zero length at q")
    return CableStatics(twists, ends[:m], ends[m:], wrenches, structure, layout.links, layout.anchor_links,
                        layout.coordinate_links)


def _kernel_tables(mech: Mechanism, layout: CableLayout
                   ) -> tuple[IntArray, IntArray, FloatArray, IntArray, FloatArray] | None:
    """The kernel's kinematics tables of ``mech`` and its cable tables (remembered on the program), or None
    when the kernel is not installed or does not take the chain."""
    memo = mech.program.memo
    if "cables" not in memo:
        plan = plan_of(mech) if kernel_available() else None
        prog = mech.program
        memo["cables"] = None
        if plan is not None and prog.n_steps == mech.nq:
            m = layout.links.size
            cable_ints = np.concatenate([[m], layout.end_steps, layout.acts.ravel()]).astype(np.int64)
            cable_reals = np.concatenate([prog.origin, layout.ends.ravel(), [CABLE_ZERO_LENGTH]])
            memo["cables"] = (*plan.kernel_tables, cable_ints, cable_reals)
    out = memo["cables"]
    return out if isinstance(out, tuple) else None


def chain_force_closure(mech: Mechanism, q: npt.ArrayLike | None = None, *,
                        tension_bounds: Sequence[float] | None = None, method: ClosureMethod = "auto"
                        ) -> ForceClosure:
    """:func:`storm_core.cables.force_closure` of the structure matrix of ``mech`` at one configuration
    ``q``."""
    a = cable_statics(mech, q).structure
    if a.ndim != 2:
        raise ValueError(f"q: expected one configuration ({mech.nq},); use force_closure_batch for a batch")
    return force_closure(a, tension_bounds=tension_bounds, method=method)


def chain_force_closure_batch(mech: Mechanism, qs: npt.ArrayLike, *,
                              tension_bounds: Sequence[float] | None = None, method: ClosureMethod = "auto"
                              ) -> BatchForceClosure:
    """:func:`storm_core.cables.batch_force_closure` of ``mech`` at configurations ``qs (N, nq)``."""
    q = np.asarray(qs, dtype=float)
    if q.ndim != 2 or q.shape[1] != mech.nq:
        raise ValueError(f"qs: expected shape (N, {mech.nq}), got {q.shape}")
    return batch_force_closure(cable_statics(mech, q).structure, tension_bounds=tension_bounds, method=method)


def chain_tensions(mech: Mechanism, wrench: npt.ArrayLike, link: npt.ArrayLike,
                   q: npt.ArrayLike | None = None, *, t_min: npt.ArrayLike = 0.0, t_max: npt.ArrayLike,
                   tol: float = TENSION_FEAS_TOL, method: TensionMethod = "auto") -> TensionDistribution:
    """Tensions in ``[t_min, t_max]`` with the least total that hold the external ``wrench (..., 6)`` (world
    ``[f; m]``, moment about the origin) on link ``link`` (``1..n``) of ``mech`` at ``q`` (``(nq,)`` or
    ``(..., nq)``; batch shapes broadcast): :func:`storm_core.cables.tensions_for_torque` of
    ``A t = τ_req``."""
    lo, hi = checked_bounds(t_min, t_max, len(mech.cables))
    statics = cable_statics(mech, q)
    tau = statics.torques_for_wrench(wrench, link)
    return distribute(statics.structure, tau, lo, hi, check_tolerance(tol), method)


__all__ = ["CableLayout", "CableStatics", "cable_layout", "cable_statics", "chain_force_closure",
           "chain_force_closure_batch", "chain_tensions"]
