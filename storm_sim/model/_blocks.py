"""Leg-by-leg elimination on the closure Jacobians of parallel mechanisms (issue 10: ``build_sim`` linear in
the legs).

Each leg's loop closure involves only the leg's own coordinates and those of the leg that carries the
platform (a sub-loop only its own leg's): grouped by leg, a closure Jacobian ``J`` is block diagonal with a
border of the platform leg's columns (an arrowhead). With ``A_k`` the own and ``B_k`` the border columns of
block ``k``'s rows, the SVD ``A_k = U_k S_k V_kᵀ`` (one small dense SVD per leg) splits the block's rows into
the range of ``A_k``, absorbed by the leg's own motion (``x_k = −A_k⁺ B_k x_b + N_k z_k``, ``N_k`` the null
space of ``A_k``), and its complement ``Q_k``. What is left is the border-sized system
``S = [Q_kᵀ B_k …; B_0]`` (``B_0``: the rows that touch border columns only). The null space of ``J`` and the
part of a column outside the span of the others then come from one SVD of ``S`` (tall and thin): work and
memory linear in the legs, where one dense decomposition of the whole Jacobian was cubic in time and
quadratic in memory.

Written here with numpy, not with scipy.sparse: scipy has no rank-revealing sparse factorization (its LU
neither decides a rank nor gives a null space), and both answers here are rank decisions.

The blocks are found from the matrix alone: each column has a *root* (its leg, or its body's root under the
world), the border is the root met by the most rows, and roots that share a row besides the border merge
into one block; so any structure gives the right answer (one without a border is one dense block).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from storm_sim.model._settings import FloatArray, IntArray

#: Power iterations of the spectral-norm estimate (the scale of the rank tolerances; a few per cent).
NORM_ITERATIONS = 30


@dataclass(frozen=True)
class Entries:
    """A sparse matrix ``(n_rows, n_cols)`` as entries ``(row, col, value)``; repeated positions add up."""

    row: IntArray
    col: IntArray
    value: FloatArray
    n_rows: int
    n_cols: int

    def spectral_norm(self) -> float:
        """``|A|₂`` estimated by power iteration on ``AᵀA`` from the all-ones vector (deterministic)."""
        if not self.value.size:
            return 0.0
        x = np.ones(self.n_cols)
        norm = 0.0
        for _ in range(NORM_ITERATIONS):
            y = np.asarray(np.bincount(self.row, self.value * x[self.col], minlength=self.n_rows), float)
            x = np.asarray(np.bincount(self.col, self.value * y[self.row], minlength=self.n_cols), float)
            size = float(np.linalg.norm(x))
            if size == 0.0:
                return float(np.linalg.norm(y))
            norm = float(np.sqrt(size))
            x /= size
        return norm


@dataclass(frozen=True)
class _Block:
    """One leg's rows: ``own (nr, nc)`` and ``border (nr, nb)`` columns; ``cols``: the own columns."""

    cols: IntArray
    own: FloatArray
    border: FloatArray


def _find(parent: list[int], root: int) -> int:
    while parent[root] != root:
        parent[root] = parent[parent[root]]
        root = parent[root]
    return root


@dataclass(frozen=True)
class Arrow:
    """A matrix split into blocks and a border (see the module docstring). ``border_cols``: the border's
    columns; ``border_rows (m0, nb)``: the rows that touch border columns only; ``blocks``: per block its
    own columns and its rows' dense parts."""

    border_cols: IntArray
    border_rows: FloatArray
    blocks: tuple[_Block, ...]
    n_cols: int

    @classmethod
    def of(cls, a: Entries, col_root: IntArray) -> Arrow:
        """The blocks of ``a`` with each column's root ``col_root (n_cols,)`` (small non-negative ints)."""
        n_roots = int(col_root.max()) + 1 if col_root.size else 1
        root = col_root[a.col]
        pairs = np.unique(a.row * n_roots + root)
        prow, proot = pairs // n_roots, pairs % n_roots
        border = int(np.argmax(np.bincount(proot, minlength=n_roots))) if pairs.size else 0
        parent = list(range(n_roots))
        inner = proot != border
        lead = np.full(a.n_rows, -1, np.int64)  # per row, its first non-border root
        rows_in, roots_in = prow[inner], proot[inner]
        first = np.ones(rows_in.size, bool)
        first[1:] = rows_in[1:] != rows_in[:-1]
        lead[rows_in[first]] = roots_in[first]
        for r, k in zip(rows_in[~first].tolist(), roots_in[~first].tolist(), strict=True):
            parent[_find(parent, k)] = _find(parent, int(lead[r]))  # one row, one block
        comp = np.array([_find(parent, k) for k in range(n_roots)], np.int64)
        row_block = np.where(lead >= 0, comp[np.maximum(lead, 0)], -1)
        col_block = np.where(col_root == border, -1, comp[col_root])
        labels = np.unique(np.concatenate([row_block[row_block >= 0], col_block[col_block >= 0]]))
        index = np.full(n_roots, -1, np.int64)
        index[labels] = np.arange(labels.size)
        row_block = np.where(row_block >= 0, index[np.maximum(row_block, 0)], -1)
        col_block = np.where(col_block >= 0, index[np.maximum(col_block, 0)], -1)
        return cls._dense(a, row_block, col_block, labels.size)

    @classmethod
    def _dense(cls, a: Entries, row_block: IntArray, col_block: IntArray, n_blocks: int) -> Arrow:
        """The dense parts of the blocks (``row_block``, ``col_block``: block per row and column, −1 the
        border)."""
        def local(block: IntArray) -> tuple[IntArray, IntArray]:
            order = np.argsort(block, kind="stable")
            counts = np.bincount(block + 1, minlength=n_blocks + 1)
            starts = np.concatenate([[0], np.cumsum(counts)])
            pos = np.empty(block.size, np.int64)
            pos[order] = np.arange(block.size) - starts[block[order] + 1]
            return pos, starts

        rpos, _ = local(row_block)
        cpos, cstarts = local(col_block)
        order_c = np.argsort(col_block, kind="stable")
        rcount = np.bincount(row_block + 1, minlength=n_blocks + 1)
        ccount = np.bincount(col_block + 1, minlength=n_blocks + 1)
        nb = int(ccount[0])
        eb = row_block[a.row]
        order = np.argsort(eb, kind="stable")
        bounds = np.searchsorted(eb[order], np.arange(-1, n_blocks + 1))
        blocks: list[_Block] = []
        border_rows = np.zeros((int(rcount[0]), nb))
        for b in range(-1, n_blocks):
            e = order[bounds[b + 1]:bounds[b + 2]]
            r, c, v = rpos[a.row[e]], a.col[e], a.value[e]
            on_border = col_block[c] < 0
            if b < 0:
                np.add.at(border_rows, (r, cpos[c]), v)
                continue
            own = np.zeros((int(rcount[b + 1]), int(ccount[b + 1])))
            bord = np.zeros((int(rcount[b + 1]), nb))
            np.add.at(own, (r[~on_border], cpos[c[~on_border]]), v[~on_border])
            np.add.at(bord, (r[on_border], cpos[c[on_border]]), v[on_border])
            cols = order_c[cstarts[b + 1]:cstarts[b + 2]]
            blocks.append(_Block(cols, own, bord))
        return cls(order_c[:nb], border_rows, tuple(blocks), a.n_cols)

    def eliminated(self, own_cols: list[IntArray], border_cols: IntArray,
                   tol: float) -> tuple[list[tuple[FloatArray, FloatArray, FloatArray, int]], FloatArray]:
        """Per block the full SVD ``(U, s, Vᵀ, rank)`` of its own columns ``own_cols[k]`` (positions in the
        block's own part), and the border system ``S = [Q_kᵀ B_k …; B_0]`` on the border columns
        ``border_cols`` (positions in the border)."""
        parts: list[tuple[FloatArray, FloatArray, FloatArray, int]] = []
        reduced: list[FloatArray] = []
        for blk, cols in zip(self.blocks, own_cols, strict=True):
            a = blk.own[:, cols]
            if a.size == 0:
                u, s, vt = np.eye(a.shape[0]), np.zeros(0), np.eye(a.shape[1])
            else:
                u, s, vt = np.linalg.svd(a)
            rank = int(np.sum(s > tol))
            parts.append((u, s, vt, rank))
            reduced.append(u[:, rank:].T @ blk.border[:, border_cols])
        reduced.append(self.border_rows[:, border_cols])
        return parts, np.concatenate(reduced, axis=0)

    def null_space(self, tol: float) -> FloatArray:
        """Orthonormal columns ``(n_cols, r)`` spanning the null space of the matrix (singular values up to
        ``tol`` count as zero, in each block and in the border system): the border motions ``x_b`` in the
        null space of ``S`` with the legs' own motions they need, then each leg's own null space."""
        every = [np.arange(b.cols.size) for b in self.blocks]
        parts, system = self.eliminated(every, np.arange(self.border_cols.size), tol)
        nb = self.border_cols.size
        if system.shape[0] and nb:
            # V whole, U thin (the system has rows from every leg: a square U would grow with their square)
            _, sv, vt = np.linalg.svd(system, full_matrices=system.shape[0] < nb)
            free = vt[int(np.sum(sv > tol)):].T  # (nb, r_b)
        else:
            free = np.eye(nb)
        carried = np.zeros((self.n_cols, free.shape[1]))
        carried[self.border_cols] = free
        own: list[tuple[IntArray, FloatArray]] = []
        for blk, (u, s, vt, rank) in zip(self.blocks, parts, strict=True):
            if rank:  # x_k = −A_k⁺ B_k x_b: in A_k's row space, so orthogonal to its null space
                carried[blk.cols] = -vt[:rank].T @ ((u[:, :rank].T @ (blk.border @ free)) / s[:rank, None])
            own.append((blk.cols, vt[rank:].T))
        out = np.zeros((self.n_cols, free.shape[1] + sum(n.shape[1] for _, n in own)))
        if free.shape[1]:
            out[:, : free.shape[1]] = np.linalg.qr(carried)[0]
        at = free.shape[1]
        for cols, n in own:
            out[cols, at:at + n.shape[1]] = n
            at += n.shape[1]
        return out

    def outside_span(self, targets: IntArray, tol: float) -> tuple[FloatArray, FloatArray]:
        """For each column in ``targets``: the norm of its part outside the span of the other columns
        (singular values up to ``tol`` count as zero), and its own norm.

        The least-squares residual ``min_x |J_P x + J_c|`` splits by block: the leg's own columns absorb the
        part in the range of ``A_k``, the rest ``Q_kᵀ (B_k x_b + c_k)`` is one least-squares problem in the
        border motions ``x_b`` (the span ``U`` of ``S``). A leg's target ``t`` (rows of block ``k`` only,
        ``y = U_kᵀ t``) leaves ``|t − U_k y|² + |y|² − |U_k y|²`` (the other blocks' rows of ``U y``); a
        border target meets every block and is projected whole.
        """
        is_target = np.zeros(self.n_cols, bool)
        is_target[targets] = True
        where = np.full(self.n_cols, -1, np.int64)
        where[targets] = np.arange(targets.size)
        own_cols = [np.flatnonzero(~is_target[b.cols]) for b in self.blocks]
        bt = is_target[self.border_cols]
        parts, system = self.eliminated(own_cols, np.flatnonzero(~bt), tol)
        if system.size:
            u_s, sv, _ = np.linalg.svd(system, full_matrices=False)
            span = u_s[:, : int(np.sum(sv > tol))]
        else:
            span = np.zeros((system.shape[0], 0))
        outside = np.zeros(targets.size)
        norms = np.zeros(targets.size)
        border_t: list[FloatArray] = []
        at = 0
        for blk, (u, _, _, rank) in zip(self.blocks, parts, strict=True):
            q = u[:, rank:]
            rows = span[at:at + q.shape[1]]
            at += q.shape[1]
            mine = np.flatnonzero(is_target[blk.cols])
            if mine.size:
                c = blk.own[:, mine]
                t = q.T @ c
                y = rows.T @ t
                uy = rows @ y
                rest = np.maximum(np.sum(y * y, axis=0) - np.sum(uy * uy, axis=0), 0.0)
                outside[where[blk.cols[mine]]] = np.sqrt(np.sum((t - uy) ** 2, axis=0) + rest)
                norms[where[blk.cols[mine]]] = np.linalg.norm(c, axis=0)
            d = blk.border[:, bt]
            border_t.append(q.T @ d)
            norms[where[self.border_cols[bt]]] += np.sum(d * d, axis=0)
        if bt.any():
            d = self.border_rows[:, bt]
            border_t.append(d)
            tb = np.concatenate(border_t, axis=0)
            idx = where[self.border_cols[bt]]
            norms[idx] = np.sqrt(norms[idx] + np.sum(d * d, axis=0))
            outside[idx] = np.linalg.norm(tb - span @ (span.T @ tb), axis=0)
        return outside, norms
