"""Screw systems (subspaces of screws) and their reciprocal systems, one or a batch at a time."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np
import numpy.typing as npt

from storm_core._tolerances import DEFAULT_RTOL, NEAR_SINGULAR_FACTOR
from storm_core._validate import (
    BoolArray,
    FloatArray,
    IntArray,
    as_float_array,
    check_screw_magnitudes,
    check_tolerance,
)
from storm_core.screws._convention import SWAP
from storm_core.screws._exact import exact_reciprocal
from storm_core.screws._kernels import CHUNK, cofactor_columns, cofactor_kernel, svd_kernel
from storm_core.screws._rank import (
    RankDecision,
    canonical_null,
    canonical_rows,
    normalization,
    normalized_columns,
    restored_columns,
    restored_rows,
    to_normalized,
    unit_rows,
)
from storm_core.screws._screw import Screw, Twist, Wrench

Role = Literal["screw", "twist", "wrench"]
Method = Literal["svd", "cofactor", "exact"]
ROLES: tuple[str, ...] = ("screw", "twist", "wrench")
METHODS: tuple[str, ...] = ("svd", "cofactor", "exact")
_DUAL: dict[str, Role] = {"screw": "screw", "twist": "wrench", "wrench": "twist"}

#: Plural of each role, for the text of a system ("2-system of wrenches").
_PLURAL = {"twist": "twists", "wrench": "wrenches", "screw": "screws"}


def _check_role(role: str) -> Role:
    if role not in ROLES:
        raise ValueError(f"role: must be one of {', '.join(ROLES)}, got {role!r}")
    return role  # type: ignore[return-value]


def _check_method(method: str, allowed: tuple[str, ...] = METHODS) -> str:
    if method not in allowed:
        raise ValueError(f"method: must be one of {', '.join(allowed)}, got {method!r}")
    return method


def _rows_of(screws: object, name: str) -> tuple[FloatArray, Role]:
    """Rows ``(k, 6)`` and the role implied by Twist/Wrench inputs."""
    if isinstance(screws, Screw):
        items: list[object] = [screws]
    elif isinstance(screws, (list, tuple)) and screws and all(isinstance(s, Screw) for s in screws):
        items = list(screws)
    else:
        arr = as_float_array(screws, name)
        if arr.size == 0:
            return np.zeros((0, 6)), "screw"
        if arr.ndim != 2 or arr.shape[1] != 6:
            raise ValueError(f"{name}: expected shape (k, 6), got {arr.shape}")
        return check_screw_magnitudes(arr, name), "screw"
    rows = check_screw_magnitudes(
        np.concatenate([np.atleast_2d(s.coords) for s in items if isinstance(s, Screw)], axis=0), name
    )
    role: Role = "screw"
    if all(isinstance(s, Twist) for s in items):
        role = "twist"
    elif all(isinstance(s, Wrench) for s in items):
        role = "wrench"
    return rows, role


@dataclass(frozen=True)
class ScrewSystem:
    """The subspace spanned by ``coords`` of shape ``(k, 6)`` (k ≥ 0; the rows may be dependent).

    ``role`` says whether the screws are twists (freedoms), wrenches (constraints) or
    plain screws; the reciprocal of a twist system is a wrench system and vice versa.
    ``tol`` is the relative tolerance of every rank decision (:mod:`storm_core.screws._rank`).
    """

    coords: FloatArray
    role: Role = "screw"
    tol: float = DEFAULT_RTOL

    def __post_init__(self) -> None:
        rows, _ = _rows_of(self.coords, "coords")
        rows = np.array(rows, dtype=float)
        rows.setflags(write=False)
        object.__setattr__(self, "coords", rows)
        object.__setattr__(self, "role", _check_role(self.role))
        object.__setattr__(self, "tol", check_tolerance(self.tol))

    def __eq__(self, other: object) -> bool:
        """Value equality, as :class:`Screw`'s: the same role, tolerance and rows, exactly (shape and every
        number; ``-0.0 == 0.0``). Two bases of one subspace are not equal: compare with :meth:`same_as`."""
        if not isinstance(other, ScrewSystem):
            return NotImplemented
        return (
            self.role == other.role
            and self.tol == other.tol
            and self.coords.shape == other.coords.shape
            and bool(np.array_equal(self.coords, other.coords))
        )

    def __hash__(self) -> int:
        return hash((self.role, self.tol, self.coords.shape, (self.coords + 0.0).tobytes()))  # + 0.0: -0.0

    # ---- constructors -------------------------------------------------------------------
    @classmethod
    def from_screws(
        cls,
        screws: Screw | Sequence[Screw] | npt.ArrayLike,
        role: Role | None = None,
        tol: float = DEFAULT_RTOL,
    ) -> ScrewSystem:
        """From screws (a batch or a sequence) or a ``(k, 6)`` array; ``role`` defaults to the
        screws' own type (Twist → "twist", Wrench → "wrench")."""
        rows, implied = _rows_of(screws, "screws")
        return cls(rows, role if role is not None else implied, tol)

    @classmethod
    def from_rows(cls, rows: FloatArray, role: Role, tol: float, order: int | None = None) -> ScrewSystem:
        """From rows ``(k, 6)`` already checked (finite float64, a known role, a checked ``tol``), without
        the checks and the copy of the constructor: for results built inside the package. ``order``: the
        order already decided (an analysis' decision at ``tol``), so that :attr:`order` needs no SVD."""
        out = cls.__new__(cls)
        if rows.flags.writeable:  # a read-only view (read-only rows are taken as they are)
            rows = rows.view()
            rows.setflags(write=False)
        fields = out.__dict__  # the frozen fields set at once, as object.__setattr__ would
        fields.update(coords=rows, role=role, tol=tol)
        if order is not None:
            fields["_order"] = int(order)
        return out

    @classmethod
    def empty(cls, role: Role = "screw", tol: float = DEFAULT_RTOL) -> ScrewSystem:
        """The 0-system."""
        return cls(np.zeros((0, 6)), role, tol)

    @classmethod
    def everything(cls, role: Role = "screw", tol: float = DEFAULT_RTOL) -> ScrewSystem:
        """The 6-system (all screws)."""
        return cls(np.eye(6), role, tol)

    # ---- rank ---------------------------------------------------------------------------
    @cached_property
    def _svd(self) -> tuple[FloatArray, RankDecision, FloatArray, FloatArray]:
        centre, length = normalization(self.coords[None])
        hat = unit_rows(to_normalized(self.coords[None], centre, length))
        null, order, kept, dropped = svd_kernel(hat[..., SWAP], self.tol)
        decision = RankDecision(int(order[0]), self.tol, float(kept[0]), float(dropped[0]), float(length[0]))
        return null[0, : 6 - decision.rank], decision, centre, length

    @property
    def rank_decision(self) -> RankDecision:
        """The order decision with its margin (smallest kept, largest dropped singular value)."""
        return self._svd[1]

    @property
    def order(self) -> int:
        """Dimension of the subspace (an n-system has order n)."""
        known: int | None = self.__dict__.get("_order")
        return known if known is not None else self._svd[1].rank

    @property
    def near_singular(self) -> bool:
        """True when the order decision is within ``NEAR_SINGULAR_FACTOR`` of the tolerance."""
        return self._svd[1].near_singular

    @cached_property
    def basis(self) -> FloatArray:
        """``(order, 6)``: the given screws that are independent, in the given order (Algorithm 1, line 4).

        A screw is kept when its normalized distance from the span of those kept before it
        exceeds ``tol``; should that keep fewer than ``order`` screws (a near-singular set),
        the ones farthest from the span are added.
        """
        if self.coords.shape[0] == 0:
            return np.zeros((0, 6))
        centre, length = self._svd[2], self._svd[3]
        hat = unit_rows(to_normalized(self.coords[None], centre, length))
        *_, mask = cofactor_kernel(hat, self.tol)
        chosen = [int(i) for i in np.flatnonzero(mask[0])]
        if len(chosen) > self.order:
            chosen = chosen[: self.order]
        while len(chosen) < self.order:
            q, _ = np.linalg.qr(hat[0, chosen].T) if chosen else (np.zeros((6, 0)), None)
            resid = hat[0] - (hat[0] @ q) @ q.T
            dist = np.linalg.norm(resid, axis=1)
            dist[chosen] = -1.0
            chosen.append(int(np.argmax(dist)))
        out: FloatArray = self.coords[sorted(chosen)]
        return out

    def screws(self) -> Screw:
        """The basis as a batch of :class:`Twist`, :class:`Wrench` or :class:`Screw` (by role)."""
        cls = {"twist": Twist, "wrench": Wrench}.get(self.role, Screw)
        return cls(self.basis)

    # ---- subspace relations -------------------------------------------------------------
    def _with(self, rows: FloatArray, role: Role | None = None) -> ScrewSystem:
        return ScrewSystem(rows, role if role is not None else self.role, self.tol)

    def span(self, other: ScrewSystem | Screw | npt.ArrayLike) -> ScrewSystem:
        """The smallest system containing both (the sum of the subspaces)."""
        rows, role = _other_rows(other)
        if role != "screw" and self.role != "screw" and role != self.role:
            raise ValueError(f"other: cannot span a {self.role} system with a {role} system")
        return self._with(np.concatenate([self.coords, rows], axis=0))

    def contains(self, screw: ScrewSystem | Screw | npt.ArrayLike) -> bool:
        """Whether the screw (or every screw of a system) lies in this system, to ``tol``."""
        rows, _ = _other_rows(screw)
        return self.span(rows).order == self.order

    def same_as(self, other: ScrewSystem) -> bool:
        """Whether the two systems are the same subspace, to ``tol``."""
        rows, _ = _other_rows(other)
        return ScrewSystem(rows, tol=self.tol).order == self.order == self.span(rows).order

    def intersection(self, other: ScrewSystem) -> ScrewSystem:
        """Screws common to both, as the reciprocal of the span of the two reciprocals."""
        rows, role = _other_rows(other)
        mine = self.reciprocal()
        theirs = ScrewSystem(rows, _DUAL[self.role], self.tol).reciprocal()
        both = ScrewSystem(np.concatenate([mine.coords, theirs.coords]), mine.role, self.tol)
        return both.reciprocal()

    # ---- reciprocal ---------------------------------------------------------------------
    def reciprocal(self, method: Method = "svd") -> ScrewSystem:
        """The reciprocal system (every screw ``x`` with ``a ∘ x = 0`` for all ``a`` here; eq. 6).

        ``method``: ``"svd"`` (null space by singular values, the default), ``"cofactor"``
        (Dai-Jones augmentation with partitioning, Algorithm 1) or ``"exact"`` (sympy, on the
        rationals the floats stand for; raises if exact and numeric orders disagree). The
        result has order ``6 - order``; its role is the dual one (twists ↔ wrenches).
        """
        _check_method(method)
        role = _DUAL[self.role]
        if method == "exact":
            exact = exact_reciprocal(self.coords)
            if exact.order != self.order:
                raise ValueError(
                    f"method: exact rank {exact.order} differs from the numeric order {self.order} "
                    f"({self.rank_decision}); pass rational or symbolic coordinates to exact_reciprocal"
                )
            _, _, centre, length = self._svd
            rows = canonical_rows(exact.as_float(orthogonal=True), centre, length, tol=self.tol)
            return self._with(rows, role)
        if method == "svd":
            null_hat, _, centre, length = self._svd
            null = np.zeros((1, 6, 6))
            null[0, : null_hat.shape[0]] = null_hat
            canonical_null(null, np.array([null_hat.shape[0]], np.int64))
            rows = restored_rows(null[:, : null_hat.shape[0]], centre, length, tol=self.tol)[0]
        else:
            batch = batch_reciprocal(self.coords[None], method="cofactor", tol=self.tol)
            rows = batch.coords[0, : batch.counts[0]]
        return self._with(rows, role)

    def __len__(self) -> int:
        return self.order

    def __str__(self) -> str:
        lines = [f"{self.order}-system of {_PLURAL.get(self.role, self.role + 's')} ({self.rank_decision})"]
        for row in self.basis:
            lines.append("  [" + ", ".join(f"{x:+.4f}" for x in row) + "]")
        return "\n".join(lines)


def _other_rows(other: object) -> tuple[FloatArray, Role]:
    if isinstance(other, ScrewSystem):
        return other.coords, other.role
    if isinstance(other, (list, tuple)) and not any(isinstance(s, Screw) for s in other):
        other = as_float_array(other, "screw")
    if isinstance(other, np.ndarray) and other.ndim == 1:
        other = other[None]
    return _rows_of(other, "screw")


@dataclass(frozen=True)
class BatchReciprocal:
    """Reciprocal systems of N screw systems.

    ``coords (N, 6, 6)``: for system ``i`` the first ``counts[i] = 6 - orders[i]`` rows span its
    reciprocal system; the remaining rows are zero. A batch whose orders differ is returned
    this way (padded); :meth:`uniform` gives a plain ``(N, 6 - n, 6)`` array and raises when the
    orders differ, :meth:`groups` splits the batch by order.
    """

    coords: FloatArray
    orders: IntArray
    smallest_kept: FloatArray
    largest_dropped: FloatArray
    tol: float
    method: str

    @property
    def counts(self) -> IntArray:
        """Order of each reciprocal system, ``6 - orders``."""
        out: IntArray = 6 - self.orders
        return out

    @property
    def near_singular(self) -> BoolArray:
        """``(N,)``: decisions within ``NEAR_SINGULAR_FACTOR`` of the tolerance."""
        out: BoolArray = (self.smallest_kept < NEAR_SINGULAR_FACTOR * self.tol) | (
            self.largest_dropped * NEAR_SINGULAR_FACTOR > self.tol
        )
        return out

    def __len__(self) -> int:
        return int(self.orders.shape[0])

    def uniform(self) -> FloatArray:
        """``(N, 6 - n, 6)`` when every system has the same order n; else a ``ValueError``."""
        values = np.unique(self.orders)
        if values.size > 1:
            counts = {int(v): int(np.sum(self.orders == v)) for v in values}
            first = int(np.flatnonzero(self.orders != self.orders[0])[0])
            raise ValueError(
                f"screws: the systems have different orders {counts} (system 0 has order "
                f"{int(self.orders[0])}, system {first} has {int(self.orders[first])}); use groups()"
            )
        c = 6 - int(values[0]) if values.size else 0
        out: FloatArray = self.coords[:, :c]
        return out

    def groups(self) -> Iterator[tuple[int, IntArray, FloatArray]]:
        """``(order, indices, reciprocal (len(indices), 6 - order, 6))`` for each order present."""
        for value in np.unique(self.orders):
            idx = np.flatnonzero(self.orders == value)
            yield int(value), idx, self.coords[idx, : 6 - int(value)]

    def system(self, i: int, role: Role = "screw") -> ScrewSystem:
        """The reciprocal of system ``i`` as a :class:`ScrewSystem`."""
        return ScrewSystem(self.coords[i, : int(self.counts[i])], role, self.tol)


def batch_reciprocal(
    screws: npt.ArrayLike, method: Literal["svd", "cofactor"] = "svd", tol: float = DEFAULT_RTOL
) -> BatchReciprocal:
    """Reciprocal systems of N systems given as an array ``(N, k, 6)``, with no Python loop over N.

    The same normalization and tolerance as :class:`ScrewSystem`. Rows of a system may be
    dependent or zero (padding); each system's order is decided on its own and reported in
    ``orders``; see :class:`BatchReciprocal` for batches whose orders differ.
    """
    _check_method(method, ("svd", "cofactor"))
    t = check_tolerance(tol)
    arr = as_float_array(screws, "screws")
    if arr.ndim != 3 or arr.shape[2] != 6:
        raise ValueError(f"screws: expected shape (N, k, 6), got {arr.shape}")
    check_screw_magnitudes(arr, "screws")
    n_sys = arr.shape[0]
    coords = np.zeros((n_sys, 6, 6))
    order = np.empty(n_sys, np.int64)
    kept = np.empty(n_sys)
    dropped = np.empty(n_sys)
    for a in range(0, n_sys, CHUNK):  # chunks that stay in cache; no loop over systems
        stop = min(a + CHUNK, n_sys)
        cols = np.ascontiguousarray(arr[a:stop].transpose(1, 2, 0))
        centre, length, hat = normalized_columns(cols, swap=True)
        if method == "svd":
            null, order[a:stop], kept[a:stop], dropped[a:stop] = svd_kernel(hat.transpose(2, 0, 1), t)
            canonical_null(null, 6 - order[a:stop])
            c = 6 - int(order[a:stop].min())
            view = coords[a:stop, :c].transpose(1, 2, 0)
            restored_columns(null[:, :c].transpose(1, 2, 0), centre, length, out=view, tol=t)
            continue
        groups, order[a:stop], kept[a:stop], dropped[a:stop], _ = cofactor_columns(hat, t)
        for group in groups:
            c = 6 - group.grade
            if group.index is None:
                restored_columns(group.null, centre, length, out=coords[a:stop, :c].transpose(1, 2, 0), tol=t)
            else:
                rows = restored_columns(group.null, centre[:, group.index], length[group.index], tol=t)
                coords[a + group.index, :c] = rows.transpose(2, 0, 1)
    return BatchReciprocal(coords, order, kept, dropped, t, method)
