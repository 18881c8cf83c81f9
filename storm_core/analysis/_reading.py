"""Readable bases of many screw systems at once: what an analysis' descriptions are made of (Figs. 4, 8, 9).

:func:`describe_blocks` describes S systems stacked in one array — each a system ``A`` modulo a subsystem
``C`` (none: a readable basis of ``A``), as :func:`storm_core.screws._describe.describe_quotient` — by the
compiled kernel's ``describe`` (``_kernel_describe.c``: one call for all of them, the screws' numbers
into shared read-only arrays and their sentences) when it is installed, else by that Python reference one
system at a time (the oracle, and the path of an install without a C compiler; tests/test_reading.py
holds the two together). :class:`Reading` is the one pass of an :class:`~storm_core.analysis.Analysis`:
every leg's constraint wrenches, the platform constraints and the platform freedoms, described together
on the first read of any of them.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import Literal

import numpy as np

from storm_core._once import once
from storm_core._tolerances import (
    COMMON_POINT_TOL,
    DIRECTION_TOL,
    PRINT_ZERO,
    SVD_ZERO_COLUMN,
    ZERO_PITCH_TOL,
)
from storm_core._validate import FloatArray, IntArray
from storm_core.analysis import _single

try:  # the compiled kernel (setup.py: optional); used only when _single.kernel_available()
    from storm_core.analysis import _kernel as _compiled
except ImportError:  # pragma: no cover - an install without a C compiler
    pass
from storm_core.mechanism._kinematics import Program
from storm_core.mechanism._mechanism import Mechanism
from storm_core.screws._describe import _SCREW_WORDS, _WORDS, ScrewDescription, describe_quotient
from storm_core.screws._system import ScrewSystem

#: Which implementation describes ("auto": the kernel when it is installed; the tests force each).
ReadPath = Literal["auto", "reference", "kernel"]

#: The role codes of the kernel's table, and the words of each role's kinds (``_describe``'s).
ROLE_CODE = {"wrench": 0, "twist": 1, "screw": 2}
_ROLES: tuple[str, ...] = ("wrench", "twist", "screw")
_KINDS = (_WORDS["wrench"], _WORDS["twist"], _SCREW_WORDS)
_WORD_TUPLE = tuple(w for words in _KINDS for w in words)

#: The kernel's tolerances (storm_core._tolerances; the order of ``Reading`` in ``_kernel_describe.c``).
_RULES = np.array([DIRECTION_TOL, ZERO_PITCH_TOL, COMMON_POINT_TOL, PRINT_ZERO, SVD_ZERO_COLUMN])
_RULES.setflags(write=False)

Described = tuple[ScrewDescription, ...]


def describe_blocks(rows: FloatArray, blocks: IntArray, refs: FloatArray, path: ReadPath = "auto"
                    ) -> tuple[list[Described], list[FloatArray]]:
    """The readable bases of the systems ``blocks (S, 6)`` (int64 rows: start and count of ``A``'s rows in
    ``rows (N, 6)``, start and count of ``C``'s, the role code :data:`ROLE_CODE`, the row of ``refs (R, 3)``
    its axes are placed nearest to), described, and each basis as rows ``(n, 6)`` (the screws' unit
    coordinates). The arrays are C-contiguous (float64, int64). ``path``: "kernel" fails when the compiled
    kernel is not installed."""
    if path == "kernel" and not _single.kernel_available():
        raise ValueError("path 'kernel' does not apply: the compiled kernel is not installed")
    if path != "reference" and _single.kernel_available():
        out = _kernel_blocks(rows, blocks, refs)
        if out is not None:
            return out
        if path == "kernel":
            raise ValueError("path 'kernel' does not apply: a system exceeds the kernel's buffers")
    described = [
        describe_quotient(rows[a : a + na], rows[c : c + nc], _ROLES[role], refs[ref])
        for a, na, c, nc, role, ref in blocks.tolist()
    ]
    bases = [np.array([d.coords for d in ds], dtype=float).reshape(-1, 6) for ds in described]
    return described, bases


def _kernel_blocks(rows: FloatArray, blocks: IntArray, refs: FloatArray
                   ) -> tuple[list[Described], list[FloatArray]] | None:
    """:func:`describe_blocks` in one call of the compiled kernel (it makes the descriptions, on read-only
    rows of two shared arrays); None when a system is beyond its buffers or an SVD did not converge (then the
    reference does it)."""
    cap = 6 * blocks.shape[0]
    numbers, coords = np.empty((cap, 6)), np.empty((cap, 6))  # point and direction; unit coordinates
    shown, basis = numbers.view(), coords.view()
    shown.setflags(write=False)
    basis.setflags(write=False)
    views = (shown[:, :3], shown[:, 3:], basis)
    return _compiled.describe(rows, blocks, refs, _RULES, numbers, coords, views, ScrewDescription,
                              _WORD_TUPLE)


def describe_many(systems: Sequence[tuple[FloatArray, FloatArray | None, str, FloatArray]],
                  path: ReadPath = "auto") -> list[Described]:
    """The readable bases of ``systems``, each ``(a_rows (k, 6), c_rows (k', 6) or None, role, ref (3,))``
    (see :func:`describe_blocks`)."""
    parts: list[FloatArray] = []
    table: list[tuple[int, ...]] = []
    at = 0
    for a, c, role, _ in systems:
        a = np.asarray(a, dtype=float).reshape(-1, 6)
        cc = np.zeros((0, 6)) if c is None else np.asarray(c, dtype=float).reshape(-1, 6)
        table.append((at, a.shape[0], at + a.shape[0], cc.shape[0], ROLE_CODE[role], len(table)))
        parts.extend((a, cc))
        at += a.shape[0] + cc.shape[0]
    rows = np.concatenate(parts) if parts else np.zeros((0, 6))
    refs = np.array([np.asarray(s[3], dtype=float).reshape(3) for s in systems]).reshape(-1, 3)
    return describe_blocks(rows, np.array(table, np.int64).reshape(-1, 6), refs, path)[0]


def describe_one(rows: FloatArray, role: str, ref: FloatArray, c_rows: FloatArray | None = None) -> Described:
    """A readable basis of ``span(rows)`` (modulo ``span(c_rows)``), described (one system of
    :func:`describe_many`)."""
    return describe_many([(rows, c_rows, role, ref)])[0]


def leg_generators(rows: FloatArray, program: Program) -> list[FloatArray]:
    """Each leg's twist generators in world coordinates from ``rows (L, k, 6)`` (program frame, zero rows
    padding): its rows that are not zero, ``program.world_screws`` of them; all legs in one call of the
    compiled kernel (``generators`` in ``_kernel_describe.c``) when it is installed, else numpy."""
    rows = np.ascontiguousarray(rows, dtype=float)
    if not _single.kernel_available():
        nonzero = np.any(rows != 0, axis=2)
        return [program.world_screws(rows[i][nonzero[i]]) for i in range(rows.shape[0])]
    out, counts = np.empty_like(rows), np.empty(rows.shape[0], np.int64)
    _compiled.generators(rows, rows.shape[0], rows.shape[1], program.origin, out, counts)
    return [out[i, :n] for i, n in enumerate(counts.tolist())]


def centroid_weights(mech: Mechanism) -> FloatArray:
    """``(L + 1, J)``: the weights of each leg's joint points in their centroid (the reference point of the
    leg's descriptions, :attr:`LegAnalysis.ref`), then of all joint points (:attr:`Analysis.ref`); cached
    on the mechanism's program."""
    memo = mech.program.memo
    weights = memo.get("centroids")
    if not isinstance(weights, np.ndarray):
        layout = mech.leg_layout
        n = mech.program.points.shape[0]
        weights = np.zeros((len(layout) + 1, n))
        for i, (_, _, ids) in enumerate(layout):
            chosen = np.arange(n)[ids]
            weights[i, chosen] = 1.0 / max(chosen.size, 1)
        weights[-1] = 1.0 / max(n, 1)
        memo["centroids"] = weights
    return weights


def joint_points(poses: FloatArray, mech: Mechanism) -> tuple[FloatArray, FloatArray]:
    """The joint points ``(J, 3)`` in world coordinates moved by the kernel's poses ``(K + 1, 4, 4)``
    (program frame; as ``Program.lean_points`` and ``world_points``) and their centroids
    (:func:`centroid_weights`), in one call of the compiled kernel (only after a kernel run)."""
    prog = mech.program
    memo = prog.memo
    tables = memo.get("joint_points")
    if not isinstance(tables, tuple):
        parent = np.asarray(prog.point_parent)
        index = np.ascontiguousarray(np.where(parent < 0, prog.n_steps, parent), dtype=np.int64)
        tables = (index, np.ascontiguousarray(prog.points, dtype=float),
                  np.ascontiguousarray(prog.origin, dtype=float), centroid_weights(mech))
        memo["joint_points"] = tables
    index, local, origin, weights = tables
    points, refs = np.empty((index.size, 3)), np.empty((weights.shape[0], 3))
    _compiled.joint_points(np.ascontiguousarray(poses, dtype=float), index.size, index, local, origin,
                           weights, weights.shape[0], points, refs)
    return points, refs


@lru_cache(maxsize=256)
def _table(counts: tuple[int, ...], n_twists: int) -> IntArray:
    """The systems of :class:`Reading` (as :func:`describe_blocks` reads them, read-only): each leg's
    ``counts[i]`` constraint wrenches, all of them, then the ``n_twists`` freedoms after them."""
    n_con, n_legs = sum(counts), len(counts)
    wrench = ROLE_CODE["wrench"]
    table = []
    at = 0
    for i, count in enumerate(counts):
        table.append((at, count, 0, 0, wrench, i))
        at += count
    table += [(0, n_con, 0, 0, wrench, n_legs), (n_con, n_twists, 0, 0, ROLE_CODE["twist"], n_legs)]
    out = np.array(table, np.int64)
    out.setflags(write=False)
    return out


class Reading:
    """The descriptions an analysis reads, made in one pass on first use: each leg's constraint wrenches
    (``counts``: how many of the stacked ``constraints (C, 6)`` are each leg's, about the leg's ``refs`` row),
    then the platform constraints (all of them) and freedoms ``twists (dof, 6)``, about the last row of
    ``refs (L + 1, 3)``."""

    def __init__(self, twists: FloatArray, constraints: FloatArray, counts: Sequence[int], refs: FloatArray,
                 tol: float) -> None:
        self.twists, self.constraints, self.counts = twists, constraints, counts
        self.refs, self.tol = refs, tol

    @once
    def _all(self) -> tuple[list[Described], list[FloatArray]]:
        rows = np.concatenate([self.constraints, self.twists])
        return describe_blocks(rows, _table(tuple(self.counts), self.twists.shape[0]), self.refs)

    def leg(self, i: int) -> Described:
        """Leg ``i``'s constraint wrenches, described."""
        return self._all[0][i]

    def leg_system(self, i: int, order: int) -> ScrewSystem:
        """Leg ``i``'s constraint wrench system in its readable basis (``order``: as decided)."""
        return ScrewSystem.from_rows(self._all[1][i], "wrench", self.tol, order)

    @property
    def platform_constraints(self) -> Described:
        return self._all[0][-2]

    @property
    def platform_twists(self) -> Described:
        return self._all[0][-1]

