"""The compiled kinematic program of a mechanism: product of exponentials, batched over configurations.

A mechanism is compiled into a *program*: its elementary 1-DOF screws (at the reference
configuration) in topological order, each with the coordinate that drives it and its parent
step (the step before it on the way from the base). The displacement of step ``k`` is

    G_k(q) = G_parent(k)(q) · exp(ξ_k q_coord(k)),          ξ_k(q) = Ad(G_parent(k)(q)) ξ_k,

the product of exponentials (Brockett; Lynch & Park, Modern Robotics, eqs. 4.14 and 5.11).
Closed loops add *closures*: pairs of steps that end on the same body, whose displacements
must agree (their residual; :mod:`storm_core.mechanism._closure` solves it). Every function takes ``q``
of shape ``(..., nq)`` and loops only over the steps (grouped by depth), never over configurations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from storm_core._tolerances import ROTATION_SINE
from storm_core._validate import FloatArray, IntArray
from storm_core.mechanism._poses import (
    Poses,
    displace_screws,
    exp_poses,
    matmul3,
    matvec3,
    rotation_log,
)
from storm_core.screws._convention import CROSS9
from storm_core.screws._convention import cross as _cross
from storm_core.screws._screw import skew

#: ξ̂ (4 × 4, row-major) from a unit twist ``[ω; v]``: entry ``_HAT_AT[i]`` is ``_HAT_SIGN[i]`` times
#: coordinate ``_HAT_FROM[i]`` (``[ω]×`` above the diagonal and below it, then ``v`` in the last column).
_HAT_AT = np.array([1, 2, 4, 6, 8, 9, 3, 7, 11], np.int64)
_HAT_FROM = np.array([2, 1, 2, 0, 1, 0, 3, 4, 5], np.int64)
_HAT_SIGN = np.array([-1.0, 1.0, 1.0, -1.0, -1.0, 1.0, 1.0, 1.0, 1.0])
_EYE4 = np.eye(4)
for _table in (_HAT_AT, _HAT_FROM, _HAT_SIGN, _EYE4):
    _table.setflags(write=False)


@dataclass(frozen=True)
class Program:
    """A mechanism compiled for batched kinematics, in the frame of ``origin`` (see below).

    ``screws (K, 6)``: reference unit twists of the elementary steps, in topological order;
    ``coord (K,)``: the coordinate driving each step; ``parent (K,)``: the previous step on the
    way from the base (``-1`` = the base); ``levels``: step indices grouped by depth;
    ``closures (P, 2)``: step pairs ending on one body (``-1`` = the base);
    ``closure_terms (E, 3)``: rows ``(closure p, step k, side)`` for every step ``k`` on the first
    (side 0) or second (side 1) path of closure ``p`` from their common ancestor (steps shared by both
    paths cancel): the path's twist Jacobian is ``Σ ξ_k(q)`` into column ``coord[k]``, a list that grows
    with the mechanism (a dense ``(2, P, K, nq)`` map would grow with the square of its legs);
    ``centre (3,)``: the point whose displacement the closure residual measures;
    ``points (J, 3)`` and ``point_parent (J,)``: a point of each joint and the step whose
    displacement carries it (``-1``: the base).

    Every array and every result of the methods is in the frame translated to ``origin (3,)``, the
    :func:`reference_point` of the mechanism (world ``x`` is ``x − origin`` here; moments are about
    ``origin``); :meth:`world_screws`, :meth:`world_points` and :meth:`world_poses` map results back to
    world coordinates. Displacements relative to the reference configuration, joint angles and the
    closure residual are the same in both frames.
    """

    screws: FloatArray
    coord: IntArray
    parent: IntArray
    levels: tuple[IntArray, ...]
    closures: IntArray
    closure_terms: IntArray
    centre: FloatArray
    nq: int
    points: FloatArray
    point_parent: IntArray
    origin: FloatArray

    @classmethod
    def build(
        cls,
        screws: FloatArray,
        coord: list[int],
        parent: list[int],
        closures: list[tuple[int, int]],
        nq: int,
        points: FloatArray,
        point_parent: list[int],
        origin: FloatArray | None = None,
    ) -> Program:
        """From the steps in topological order (parents before children), in the frame of ``origin``
        (default: the world's)."""
        k = len(coord)
        plist = [int(x) for x in parent]  # a few dozen steps: plain lists, then one array each
        if len(plist) != k:
            raise ValueError(f"parent: expected {k} entries (one per step), got {len(plist)}")
        depth = [0] * k
        for i, pi in enumerate(plist):
            depth[i] = 0 if pi < 0 else depth[pi] + 1
        by_depth: list[list[int]] = [[] for _ in range(max(depth) + 1 if k else 0)]
        for i, d in enumerate(depth):  # each level in step order (a stable sort by depth)
            by_depth[d].append(i)
        levels = tuple(np.array(lvl, np.int64) for lvl in by_depth)
        pairs = np.array(closures, np.int64).reshape(-1, 2)

        def path(step: int) -> list[int]:
            out = []
            while step >= 0:
                out.append(step)
                step = plist[step]
            return out

        terms: list[tuple[int, int, int]] = []
        for p, (a, b) in enumerate(pairs.tolist()):
            pa, pb = path(a), path(b)
            shared = set(pa) & set(pb)  # steps on both paths cancel exactly
            terms.extend((p, step, 0) for step in pa if step not in shared)
            terms.extend((p, step, 1) for step in pb if step not in shared)
        pts = np.asarray(points, float).reshape(-1, 3)
        centre = pts.mean(axis=0) if pts.size else np.zeros(3)
        return cls(
            np.array(screws, float).reshape(k, 6),
            np.array(coord, np.int64).reshape(k),
            np.array(plist, np.int64),
            levels,
            pairs,
            np.array(terms, np.int64).reshape(-1, 3),
            centre,
            nq,
            pts,
            np.array(point_parent, np.int64).reshape(-1),
            np.zeros(3) if origin is None else np.array(origin, float).reshape(3),
        )

    @cached_property
    def size(self) -> tuple[float, float]:
        """``(extent, distance)``: the largest distance of a joint point from their centroid, and of a joint
        point from the world origin (world units)."""
        if not self.points.size:
            return 0.0, 0.0
        d = self.points - self.centre  # the centroid, as build computed it
        far = self.points + self.origin if self.origin.any() else self.points
        return (float(np.sqrt(np.max(np.einsum("ij,ij->i", d, d)))),
                float(np.sqrt(np.max(np.einsum("ij,ij->i", far, far)))))

    def world_screws(self, x: FloatArray) -> FloatArray:
        """Screws ``x (..., 6)`` of this frame in world coordinates: ``[s; s0 + origin × s]``.

        Moment entries at the rounding of that shift (``8 eps (|origin| |s| + |s0|)``) are set to zero,
        as :func:`storm_core.screws._rank.restored_rows` does, so exact zeros stay zeros; the direction
        part and
        the moment of a couple are unchanged (unit screws stay unit). Identity when ``origin`` is zero.
        """
        o = self.origin
        if not o.any() or x.size == 0:
            return x
        s = x[..., :3]
        moment = x[..., 3:] + _cross(np.broadcast_to(o, s.shape), s)
        eps = np.finfo(float).eps
        size = np.sqrt(np.einsum("...i,...i->...", s, s)) * float(np.sqrt(o @ o))
        size += np.sqrt(np.einsum("...i,...i->...", x[..., 3:], x[..., 3:]))
        moment[np.abs(moment) <= 8 * eps * size[..., None]] = 0.0
        out: FloatArray = np.concatenate([s, moment], axis=-1)
        return out

    def world_points(self, p: FloatArray) -> FloatArray:
        """Points ``p (..., 3)`` of this frame in world coordinates (identity when ``origin`` is zero)."""
        if not self.origin.any():
            return p
        out: FloatArray = p + self.origin
        return out

    def world_poses(self, g: Poses) -> Poses:
        """Displacements ``g`` of this frame as world displacements: ``T g T⁻¹`` with ``T`` the translation
        to ``origin`` (the rotation is the same; the translation ``p + origin − R origin``)."""
        if not self.origin.any():
            return g
        return Poses(g.rot, g.pos + self.origin - matvec3(g.rot, self.origin))

    @cached_property
    def memo(self) -> dict[str, object]:
        """Tables derived from the program by other modules (say
        :func:`storm_core.analysis._single.plan_of`)."""
        return {}

    @property
    def n_steps(self) -> int:
        """Number of elementary steps K."""
        return int(self.coord.shape[0])

    def poses(self, q: FloatArray) -> Poses:
        """``G_k(q)`` of every step, ``(..., K + 1)`` poses; the last entry is the base (identity). One
        configuration (``q (nq,)`` or ``(1, nq)``) goes through :meth:`lean`'s few numpy calls."""
        lead = q.shape[:-1]
        k = self.n_steps
        if q.size == self.nq > 0 and q.ndim <= 2 and self._unit_twists:
            g = self._lean_poses(q.reshape(self.nq))
            return Poses(g[:, :3, :3].reshape(*lead, k + 1, 3, 3), g[:, :3, 3].reshape(*lead, k + 1, 3))
        e = exp_poses(self.screws, q[..., self.coord])
        rot = np.empty((*lead, k + 1, 3, 3))
        pos = np.empty((*lead, k + 1, 3))
        rot[..., k, :, :] = np.eye(3)
        pos[..., k, :] = 0.0
        par = self._par
        for lvl in self.levels:
            pr, pp = rot[..., par[lvl], :, :], pos[..., par[lvl], :]
            rot[..., lvl, :, :] = matmul3(pr, e.rot[..., lvl, :, :])
            pos[..., lvl, :] = matvec3(pr, e.pos[..., lvl, :]) + pp
        return Poses(rot, pos)

    @property
    def _depth_order(self) -> tuple[IntArray, IntArray, list[tuple[int, int]]]:
        """Steps in depth order, their parents' indices in that order (base: K), level bounds."""
        k = self.n_steps
        order = np.concatenate(self.levels) if self.levels else np.zeros(0, np.int64)
        where = np.empty(k + 1, np.int64)
        where[order] = np.arange(k)
        where[k] = k
        new_parent = where[self._par[order]]
        sizes = np.cumsum([0] + [lvl.size for lvl in self.levels])
        return order, new_parent, [(int(a), int(b)) for a, b in zip(sizes[:-1], sizes[1:], strict=True)]

    @cached_property
    def _par(self) -> IntArray:
        """The parent of each step, the base as row K (read-only: computed once, shared)."""
        out: IntArray = np.where(self.parent < 0, self.n_steps, self.parent)
        out.setflags(write=False)
        return out

    def poses_by_columns(self, q: FloatArray) -> Poses:
        """:meth:`poses` for ``q (N, nq)`` stored by columns: ``rot (3, 3, K + 1, N)``, ``pos (3, K + 1, N)``.

        Every operation is on contiguous blocks of N numbers (several times faster for large N).
        """
        k, n = self.n_steps, q.shape[0]
        th = np.ascontiguousarray(q[:, self.coord].T)  # (K, N)
        sn, c1 = np.sin(th), 1.0 - np.cos(th)
        w, v = self.screws[:, :3], self.screws[:, 3:]
        kk = np.moveaxis(skew(w), 0, -1)  # (3, 3, K)
        k2 = np.einsum("ijk,jlk->ilk", kk, kk)
        erot = kk[..., None] * sn + k2[..., None] * c1
        erot[0, 0] += 1.0
        erot[1, 1] += 1.0
        erot[2, 2] += 1.0
        kv = np.einsum("ijk,kj->ik", kk, v)  # (3, K)
        k2v = np.einsum("ijk,kj->ik", k2, v)
        epos = v.T[..., None] * th + kv[..., None] * c1 + k2v[..., None] * (th - sn)
        # work in depth order, where every level is a contiguous block, and the base last
        order, new_parent, bounds = self._depth_order
        erot, epos = erot[:, :, order], epos[:, order]
        rot = np.empty((3, 3, k + 1, n))
        pos = np.empty((3, k + 1, n))
        rot[:, :, k] = np.eye(3)[:, :, None]
        pos[:, k] = 0.0
        for lo, hi in bounds:
            sl = slice(lo, hi)
            rp, pp = rot[:, :, new_parent[lo:hi]], pos[:, new_parent[lo:hi]]
            er, ep = erot[:, :, sl], epos[:, sl]
            for i in range(3):
                for j in range(3):
                    out = rot[i, j, sl]
                    np.multiply(rp[i, 0], er[0, j], out=out)
                    out += rp[i, 1] * er[1, j]
                    out += rp[i, 2] * er[2, j]
                out = pos[i, sl]
                np.multiply(rp[i, 0], ep[0], out=out)
                out += rp[i, 1] * ep[1]
                out += rp[i, 2] * ep[2]
                out += pp[i]
        back = np.append(np.argsort(order), k)  # original step -> depth-order index; the base stays last
        rot, pos = rot[:, :, back], pos[:, back]
        return Poses(rot, pos)

    def screws_by_columns(self, g: Poses) -> FloatArray:
        """``(N, K, 6)``: :meth:`screws_at` from the column poses of :meth:`poses_by_columns`."""
        par = self._par
        rp, pp = g.rot[:, :, par], g.pos[:, par]  # (3, 3, K, N), (3, K, N)
        w = (rp * self.screws[:, :3].T[None, :, :, None]).sum(axis=1)
        v = (rp * self.screws[:, 3:].T[None, :, :, None]).sum(axis=1)
        v[0] += pp[1] * w[2] - pp[2] * w[1]
        v[1] += pp[2] * w[0] - pp[0] * w[2]
        v[2] += pp[0] * w[1] - pp[1] * w[0]
        out: FloatArray = np.concatenate([w, v]).transpose(2, 1, 0)
        return out

    def residual_by_columns(self, g: Poses) -> FloatArray:
        """``(N, P, 6)``: :meth:`residual` from the column poses of :meth:`poses_by_columns`."""
        k = self.n_steps
        ends = np.unique(np.where(self.closures < 0, k, self.closures))
        rows = Poses(np.zeros((g.pos.shape[-1], k + 1, 3, 3)), np.zeros((g.pos.shape[-1], k + 1, 3)))
        rows.rot[:, ends] = g.rot[:, :, ends].transpose(3, 2, 0, 1)
        rows.pos[:, ends] = g.pos[:, ends].transpose(2, 1, 0)
        return self.residual(rows)

    @cached_property
    def _lean_plan(self) -> tuple[FloatArray, IntArray, tuple[IntArray, ...], FloatArray, IntArray, IntArray]:
        """Tables of :meth:`lean`: ``Q (K + 1, 4, 16)`` with ``exp(ξ̂ θ) = [θ, cos θ, sin θ, 1] Q`` (row K:
        the base, identity), the coordinate of each row, the ancestor tables of the doubling scan,
        ``[ω v] (K, 4, 2)`` (zero last row), and the parents of the steps and of the points (base: K)."""
        k = self.n_steps
        flat = np.zeros((k, 16))  # ξ̂ = [[ω]× v; 0 0] row-major, in one gather (a sign is a product by ±1)
        flat[:, _HAT_AT] = self.screws[:, _HAT_FROM] * _HAT_SIGN
        hat = flat.reshape(k, 4, 4)
        h2 = hat @ hat
        h3 = h2 @ hat
        # I + θ ξ̂ + (1 − cos θ) ξ̂² + (θ − sin θ) ξ̂³ = θ (ξ̂ + ξ̂³) − cos θ ξ̂² − sin θ ξ̂³ + (I + ξ̂²)
        q = np.zeros((k + 1, 4, 16))
        q[:k, 0] = (hat + h3).reshape(k, 16)
        np.negative(h2.reshape(k, 16), out=q[:k, 1])
        np.negative(h3.reshape(k, 16), out=q[:k, 2])
        q[:k, 3] = (_EYE4 + h2).reshape(k, 16)
        q[k, 3] = _EYE4.reshape(16)
        coord = np.append(self.coord, 0) if k else np.zeros(1, np.int64)
        par = self._par
        anc = np.append(par, k)  # the base (row K) is its own parent
        tables = []
        reach = 1
        while reach < max(len(self.levels), 1):
            tables.append(anc.copy())
            anc = anc[anc]
            reach *= 2
        wv = np.zeros((k, 4, 2))
        wv[:, :3, :] = self.screws.reshape(k, 2, 3).transpose(0, 2, 1)
        pp = np.where(self.point_parent < 0, k, self.point_parent)
        return q, coord, tuple(tables), wv, par, pp

    def lean(self, q: FloatArray) -> tuple[FloatArray, FloatArray, float]:
        """One configuration ``q (nq,)`` with few numpy calls: the screws ``(K + 1, 6)`` (last row zero, a
        padding row for gathers), the poses ``(K + 1, 4, 4)`` (last: the base) and the largest closure
        residual entry (as :meth:`screws_at`, :meth:`poses`, :func:`closure_error`, to rounding).

        ``exp(ξ̂ θ) = I + θ ξ̂ + (1 − cos θ) ξ̂² + (θ − sin θ) ξ̂³`` for ``|ω| = 1`` or ``ω = 0`` (the minimal
        polynomial of ξ̂, Modern Robotics eq. 3.88) for all steps in one product, then the products along
        the tree by pointer doubling (``log₂`` depth batched products), ``ξ_k = Ad(G_parent(k)) ξ_k``.
        """
        _, _, _, wv, par, _ = self._lean_plan
        k = self.n_steps
        g = self._lean_poses(q)
        gp = g[par]
        rw = gp[:, :3, :] @ wv  # (K, 3, 2): R ω, R v
        w = rw[:, :, 0]
        screws = np.empty((k + 1, 6))
        screws[:k, :3] = w
        screws[k] = 0.0
        np.add(rw[:, :, 1], (gp[:, :3, 3, None] * w[:, None, :]).reshape(k, 9) @ CROSS9, out=screws[:k, 3:])
        return screws, g, self._closure_error(g)

    def _lean_poses(self, q: FloatArray) -> FloatArray:
        """The poses ``(K + 1, 4, 4)`` of :meth:`lean` at one configuration ``q (nq,)``."""
        table, coord, tables, _, _, _ = self._lean_plan
        k = self.n_steps
        th = q[coord]
        z = np.empty((4, k + 1))
        z[0] = th
        np.cos(th, out=z[1])
        np.sin(th, out=z[2])
        z[3] = 1.0
        g: FloatArray = (z.T[:, None, :] @ table).reshape(k + 1, 4, 4)
        for anc in tables:  # G_k = G_{a(k)} G_k over ancestors 1, 2, 4, ... steps up
            g = g[anc] @ g
        return g

    @cached_property
    def _unit_twists(self) -> bool:
        """Every step screw has ``|ω| = 1`` or ``ω = 0`` (the condition of :meth:`lean`'s exponential)."""
        w = np.linalg.norm(self.screws[:, :3], axis=1)
        return bool(np.all((np.abs(w - 1.0) < 1e-12) | (w == 0.0)))

    def _closure_error(self, g: FloatArray) -> float:
        """Largest closure residual entry of the poses ``g (K + 1, 4, 4)`` (as :meth:`residual`; scalar
        arithmetic: a handful of closures)."""
        if not self.closures.shape[0]:
            return 0.0
        err = 0.0
        cx, cy, cz = self.centre.tolist()
        for (a0, a1, a2, _), (b0, b1, b2, _) in g[self._closure_ends].tolist():
            a00, a01, a02, a03 = a0
            a10, a11, a12, a13 = a1
            a20, a21, a22, a23 = a2
            b00, b01, b02, b03 = b0
            b10, b11, b12, b13 = b1
            b20, b21, b22, b23 = b2
            # D = G_a G_b⁻¹: R_D = R_a R_bᵀ, D c − c = R_D (c − p_b) + p_a − c
            d00 = a00 * b00 + a01 * b01 + a02 * b02
            d01 = a00 * b10 + a01 * b11 + a02 * b12
            d02 = a00 * b20 + a01 * b21 + a02 * b22
            d10 = a10 * b00 + a11 * b01 + a12 * b02
            d11 = a10 * b10 + a11 * b11 + a12 * b12
            d12 = a10 * b20 + a11 * b21 + a12 * b22
            d20 = a20 * b00 + a21 * b01 + a22 * b02
            d21 = a20 * b10 + a21 * b11 + a22 * b12
            d22 = a20 * b20 + a21 * b21 + a22 * b22
            ux, uy, uz = cx - b03, cy - b13, cz - b23
            mx = d00 * ux + d01 * uy + d02 * uz + a03 - cx
            my = d10 * ux + d11 * uy + d12 * uz + a13 - cy
            mz = d20 * ux + d21 * uy + d22 * uz + a23 - cz
            # the rotation vector of R_D, as rotation_log (beyond a quarter turn: rotation_log itself)
            cosine = 0.5 * (d00 + d11 + d22 - 1.0)
            if cosine < 0.0:
                d = np.array([[d00, d01, d02], [d10, d11, d12], [d20, d21, d22]])
                turn = float(np.max(np.abs(rotation_log(d))))
            else:
                vx, vy, vz = 0.5 * (d21 - d12), 0.5 * (d02 - d20), 0.5 * (d10 - d01)
                sn = math.sqrt(vx * vx + vy * vy + vz * vz)
                factor = math.atan2(sn, cosine) / sn if sn > ROTATION_SINE else 1.0
                turn = max(abs(vx), abs(vy), abs(vz)) * factor
            err = max(err, abs(mx), abs(my), abs(mz), turn)
        return err

    @cached_property
    def _closure_ends(self) -> IntArray:
        """``(P, 2)`` step pairs of the closures, the base as row K."""
        out: IntArray = np.where(self.closures < 0, self.n_steps, self.closures)
        return out

    def lean_points(self, g: FloatArray) -> FloatArray:
        """``(J, 3)``: the joints' points moved by the poses ``g (K + 1, 4, 4)`` of :meth:`lean`."""
        gq = g[self._lean_plan[5]]
        out: FloatArray = (gq[:, :3, :3] @ self.points[:, :, None])[:, :, 0] + gq[:, :3, 3]
        return out

    def single(self, q: FloatArray) -> tuple[FloatArray, FloatArray, float]:
        """One configuration ``q (nq,)``: the screws ``(K, 6)``, the joint points ``(J, 3)`` and the largest
        closure residual entry (as :meth:`screws_at`, :meth:`joint_points`, :func:`closure_error`); see
        :meth:`lean`."""
        screws, g, err = self.lean(q)
        return screws[: self.n_steps], self.lean_points(g), err

    def displacements(self, q: FloatArray) -> FloatArray:
        """``(..., K + 1, 4, 4)``: ``G_k(q)`` of every step; the last entry is the base (identity)."""
        return self.poses(q).matrices()

    def screws_at(self, g: Poses) -> FloatArray:
        """``(..., K, 6)``: ``ξ_k(q) = Ad(G_parent(k)) ξ_k`` from the poses ``g`` of :meth:`poses`."""
        par = self._par
        return displace_screws(Poses(g.rot[..., par, :, :], g.pos[..., par, :]), self.screws)

    def joint_points(self, g: Poses) -> FloatArray:
        """``(..., J, 3)``: the joints' points moved by the poses ``g`` of :meth:`poses`."""
        par = np.where(self.point_parent < 0, self.n_steps, self.point_parent)
        out: FloatArray = matvec3(g.rot[..., par, :, :], self.points) + g.pos[..., par, :]
        return out

    def _relative(self, g: Poses) -> Poses:
        k = self.n_steps
        a = np.where(self.closures[:, 0] < 0, k, self.closures[:, 0])
        b = np.where(self.closures[:, 1] < 0, k, self.closures[:, 1])
        ra, pa = g.rot[..., a, :, :], g.pos[..., a, :]
        rbt = np.swapaxes(g.rot[..., b, :, :], -1, -2)
        rot = matmul3(ra, rbt)
        return Poses(rot, pa - matvec3(rot, g.pos[..., b, :]))

    def residual(self, g: Poses) -> FloatArray:
        """``(..., P, 6)``: for each closure ``D = G_a G_b⁻¹``, ``[log R_D; D c − c]`` (zero when closed)."""
        return self._residual_of(self._relative(g))

    def _residual_of(self, d: Poses) -> FloatArray:
        c = self.centre
        moved = matvec3(d.rot, c) + d.pos - c
        out: FloatArray = np.concatenate([rotation_log(d.rot), moved], axis=-1)
        return out

    def linearize(self, g: Poses) -> tuple[FloatArray, FloatArray]:
        """Residual ``(..., P, 6)`` and its Jacobian ``(..., P, 6, nq)`` at the poses ``g`` (dense: see
        :meth:`linearize_terms` for its nonzero columns only)."""
        r, vals = self.linearize_terms(g)
        p, k, _ = self.closure_terms.T
        lead = r.shape[:-2]
        m = math.prod(lead)
        flat = np.zeros((m, self.closures.shape[0] * self.nq, 6))
        where = (p * self.nq + self.coord[k])[None, :]
        np.add.at(flat, (np.arange(m)[:, None], where), vals.reshape(m, -1, 6))
        jac: FloatArray = np.swapaxes(flat.reshape(*lead, -1, self.nq, 6), -1, -2)
        return r, jac

    def linearize_terms(self, g: Poses) -> tuple[FloatArray, FloatArray]:
        """Residual ``(..., P, 6)`` and the Jacobian's terms ``(..., E, 6)``: term ``e`` of
        :attr:`closure_terms` (closure ``p``, step ``k``) is column ``coord[k]`` of closure ``p``'s
        rows (the Jacobian holds nothing else; a coordinate on no path of a closure is no column of it).

        With ``V_a = J_a q̇`` and ``V_b = J_b q̇`` the spatial twists of the two paths, the spatial
        twist of ``D = G_a G_b⁻¹`` is ``V_D = V_a − Ad(D) V_b``; then ``d(D c) = v_D + ω_D × D c`` and
        ``d log R_D = J_l⁻¹(φ) ω_D`` (left Jacobian of SO(3); Modern Robotics / Barfoot, eq. 7.77a).
        """
        screws_q = self.screws_at(g)
        d = self._relative(g)
        r = self._residual_of(d)
        p, k, side = self.closure_terms.T
        xi = screws_q[..., k, :]  # (..., E, 6)
        second = side == 1
        if second.any():
            pb = p[second]
            xi[..., second, :] = -displace_screws(Poses(d.rot[..., pb, :, :], d.pos[..., pb, :]),
                                                  xi[..., second, :])
        w, v = xi[..., :3], xi[..., 3:]
        dc = (r[..., 3:] + self.centre)[..., p, :]  # D c
        dmoved = v + _cross(w, dc)
        phi = r[..., :3]
        theta = np.linalg.norm(phi, axis=-1)
        small = theta < 1e-6
        th = np.where(small, 1.0, theta)
        coef = np.where(
            small,
            1.0 / 12.0,
            (1.0 / th**2) - (1.0 + np.cos(th)) / (2.0 * th * np.sin(np.where(small, 1.0, th)) + 1e-300),
        )
        kphi = skew(phi)
        jinv = np.eye(3) - 0.5 * kphi + coef[..., None, None] * (kphi @ kphi)
        dphi = matvec3(jinv[..., p, :, :], w)
        vals: FloatArray = np.concatenate([dphi, dmoved], axis=-1)
        return r, vals


def closure_error(residual: FloatArray) -> FloatArray:
    """Largest closure error per configuration, ``(...)`` from a residual ``(..., P, 6)``."""
    if residual.shape[-2] == 0:
        return np.zeros(residual.shape[:-2])
    out: FloatArray = np.max(np.abs(residual), axis=(-2, -1))
    return out
