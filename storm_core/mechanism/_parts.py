"""The parts of a mechanism (STORM Sec. II-A): legs of joints and closed sub-loops, cables, joint-rate
couplings; and the values its methods return (coordinates, loop gaps, loop-closure results).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from storm_core._validate import FloatArray, as_float_array, check_coordinates
from storm_core.mechanism._joint import Joint


@dataclass(frozen=True)
class SubLoop:
    """A closed sub-chain inside a leg: ``branches`` (>= 2 serial chains of joints) join the link
    before it to the link after it. Its twist system is the intersection of the branches' twist
    systems (e.g. a parallelogram of four R joints: two R-R branches, a 1-system of translations).
    """

    branches: tuple[tuple[Joint, ...], ...]
    name: str = ""

    def __post_init__(self) -> None:
        label = f"sub-loop {self.name!r}" if self.name else "sub-loop"
        try:
            branches = tuple(tuple(b) for b in self.branches)
        except TypeError:
            raise ValueError(f"{label}: branches: expected a sequence of joint sequences") from None
        if len(branches) < 2:
            raise ValueError(f"{label}: needs at least two branches, got {len(branches)}")
        for i, b in enumerate(branches):
            if not b:
                raise ValueError(f"{label}: branches[{i}]: a branch needs at least one joint")
            for j, x in enumerate(b):
                if not isinstance(x, Joint):
                    raise ValueError(f"{label}: branches[{i}][{j}]: expected a Joint, got {type(x).__name__}")
        object.__setattr__(self, "branches", branches)

    @classmethod
    def of(cls, *branches: Sequence[Joint], name: str = "") -> SubLoop:
        """``SubLoop.of([j1, j2], [j3, j4], name="Pa")``."""
        return cls(tuple(tuple(b) for b in branches), name)

    @property
    def joints(self) -> tuple[Joint, ...]:
        """All joints, branch by branch."""
        return tuple(j for b in self.branches for j in b)


Element = Joint | SubLoop


@dataclass(frozen=True)
class Leg:
    """A serial chain of elements (joints or sub-loops) from the base to the platform."""

    elements: tuple[Element, ...]
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "elements", tuple(self.elements))

    @property
    def joints(self) -> tuple[Joint, ...]:
        """All joints of the leg (sub-loop joints branch by branch), in order."""
        out: list[Joint] = []
        for e in self.elements:
            out.extend([e] if isinstance(e, Joint) else e.joints)
        return tuple(out)


@dataclass(frozen=True)
class Cable:
    """A cable from ``anchor (3,)`` on link ``anchor_link`` (default 0, the base) to ``attachment (3,)`` on
    link ``link`` (``> anchor_link``).

    Both points are given in world coordinates at the reference configuration and move with their links.
    Links are numbered as in :mod:`storm_core.cables`: link 0 is the base, link ``k`` the body moved by
    joint ``k`` of :meth:`Mechanism.serial` (``Mechanism.link_names[k]``).
    """

    anchor: FloatArray
    attachment: FloatArray
    link: int
    name: str = ""
    anchor_link: int = 0

    def __post_init__(self) -> None:
        label = f"cable {self.name!r}" if self.name else "cable"
        for what in ("anchor", "attachment"):
            try:
                arr = np.array(check_coordinates(as_float_array(getattr(self, what), what, last_dim=3), what))
            except ValueError as exc:
                raise ValueError(f"{label}: {exc}") from None
            if arr.shape != (3,):
                raise ValueError(f"{label}: {what}: expected a 3-vector, got shape {arr.shape}")
            arr.setflags(write=False)
            object.__setattr__(self, what, arr)
        for what in ("link", "anchor_link"):
            value = getattr(self, what)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise ValueError(f"{label}: {what}: expected a link index, got {value!r}")
            object.__setattr__(self, what, int(value))
        if not 0 <= self.anchor_link < self.link:
            raise ValueError(f"{label}: anchor_link: must be in 0..{self.link - 1} (a link before the "
                             f"attachment link {self.link}), got {self.anchor_link}")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Cable):
            return NotImplemented
        return (
            self.link == other.link
            and self.anchor_link == other.anchor_link
            and self.name == other.name
            and np.array_equal(self.anchor, other.anchor)
            and np.array_equal(self.attachment, other.attachment)
        )

    __hash__ = None  # type: ignore[assignment]


@dataclass(frozen=True)
class Coordinate:
    """One joint freedom: its ``name`` (joint name, plus ``[i]`` for multi-DOF joints), elementary
    ``kind`` ("R", "P" or "H"), whether it is actuated, and its range ``(lower, upper)``."""

    name: str
    joint: str
    freedom: int
    kind: str
    actuated: bool
    lower: float
    upper: float

    @classmethod
    def _of(cls, name: str, joint: str, freedom: int, kind: str, actuated: bool, lower: float, upper: float
            ) -> Coordinate:
        """The same as the constructor, for values a :class:`Mechanism` has checked already (its joints'):
        the fields set at once, not one frozen ``__setattr__`` at a time."""
        out = object.__new__(cls)
        out.__dict__.update(name=name, joint=joint, freedom=freedom, kind=kind, actuated=actuated,
                            lower=lower, upper=upper)
        return out


@dataclass(frozen=True)
class Coupling:
    """A linear relation between joint coordinates: ``Σ c_i q_i = value`` over ``terms ((name, c_i), ...)``
    (coordinate names, as in :attr:`Mechanism.coordinates`). At the velocity level it is the row
    ``Σ c_i q̇_i = 0``, which removes one freedom: a URDF mimic joint ``q_j = m q_k + offset`` is
    ``Coupling.mimic(j, k, m, offset)``, a fixed tendon held at a length the row of its coefficients.
    ``where`` names the file element it comes from (for error messages).
    """

    terms: tuple[tuple[str, float], ...]
    value: float = 0.0
    name: str = ""
    where: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        label = self.where or (f"coupling {self.name!r}" if self.name else "coupling")
        try:
            terms = tuple((str(n), float(c)) for n, c in self.terms)
        except (TypeError, ValueError):
            raise ValueError(f"{label}: terms: expected (coordinate name, coefficient) pairs") from None
        if not terms or not any(c != 0.0 for _, c in terms):
            raise ValueError(f"{label}: a coupling needs at least one nonzero coefficient")
        if not all(np.isfinite(c) for _, c in terms) or not np.isfinite(float(self.value)):
            raise ValueError(f"{label}: coefficients and value must be finite")
        names = [n for n, _ in terms]
        if len(set(names)) != len(names):
            raise ValueError(f"{label}: a coordinate appears twice in {names}")
        object.__setattr__(self, "terms", terms)
        object.__setattr__(self, "value", float(self.value))

    @classmethod
    def mimic(cls, follower: str, leader: str, multiplier: float = 1.0, offset: float = 0.0, *,
              name: str = "", where: str = "") -> Coupling:
        """``q_follower = multiplier · q_leader + offset`` (URDF ``<mimic>``)."""
        return cls(((follower, 1.0), (leader, -float(multiplier))), float(offset), name or follower, where)


@dataclass(frozen=True)
class LoopGap:
    """How far the loop closed by joint ``joint`` is from assembled: ``distance`` (m) and ``angle``
    (rad) between the two sides of the joint."""

    joint: str
    where: str
    distance: float
    angle: float

    def __str__(self) -> str:
        return (f"{self.where or self.joint}: loop gap {self.distance:.3g} m, "
                f"{math.degrees(self.angle):.3g} deg")


@dataclass(frozen=True)
class Closure:
    """Result of :meth:`Mechanism.close`: ``q (..., nq)``, largest residual ``error (...)`` (radians /
    metres), ``converged (...)`` and the number of Gauss-Newton ``iterations``."""

    q: FloatArray
    error: FloatArray
    converged: npt.NDArray[np.bool_]
    iterations: int
