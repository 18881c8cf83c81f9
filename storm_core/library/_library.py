"""The library of mechanisms (STORM Sec. II, "library of mechanisms"; Sec. III case studies).

A :class:`Library` maps names to :class:`MechanismEntry` values: a builder (keyword parameters with
defaults, returning a :class:`Mechanism` whose reference configuration closes), a description, the
literature source, tags, and the literature values the screw analysis must reproduce
(:class:`Expected`: DOF, motion type, the CGK count and whether it is wrong, constraint orders, and
the :class:`SingularCase` geometries where the DOF changes). Like dm_control's ``TaggedTasks``, the
registry refuses a second entry under a name already taken, and :meth:`Library.get` names the known
models when asked for an unknown one. ``LIBRARY`` holds the registered models; the XML files in
``assets/mechanisms/<name>.xml`` are written from it.

Counting conventions (those of :func:`storm_core.analyze`): ``dof`` is the order of the platform
twist system (serial: of the chain's twist system), ``leg_constraints`` the orders of the leg
constraint wrench systems, ``platform_constraints`` the order of their span (``= 6 − dof``),
``redundant_constraints = Σ leg − platform``, ``mobility`` the joint-space DOF, and
``cgk = 6 (n_links − 1 − n_joints) + Σ f_i`` with ``n_links`` counting the base, the platform and
every link inside the legs and sub-loops; ``cgk_in_space`` is the count with λ = 3 for planar and
spherical mechanisms.
"""

from __future__ import annotations

import inspect
import re
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType
from typing import Any

from storm_core.library._parameters import DesignParameter, check_values, declared
from storm_core.mechanism._mechanism import Mechanism

Builder = Callable[..., Mechanism]

_NAME = re.compile(r"^[a-z0-9][a-z0-9-]*$")
_MOTION = re.compile(r"^(?:([1-6])T)?(?:([1-6])R)?$")
SPACES: tuple[str, ...] = ("spatial", "planar", "spherical")


def motion_counts(motion_type: str) -> tuple[int, int]:
    """``(translations, rotations)`` of a motion type ``"nTmR"`` (``"0"``: rigid)."""
    if motion_type == "0":
        return 0, 0
    m = _MOTION.match(motion_type) if isinstance(motion_type, str) else None
    if not motion_type or m is None:
        raise ValueError(f"motion_type: expected 'nTmR' ('3T', '1T2R', ...) or '0', got {motion_type!r}")
    return int(m.group(1) or 0), int(m.group(2) or 0)


def _frozen(params: Mapping[str, Any] | None) -> Mapping[str, Any]:
    return MappingProxyType(dict(params or {}))


#: Parameter sets per model whose mechanisms :meth:`MechanismEntry.build` keeps.
MEMO_SIZE = 16


def _memo_key(params: Mapping[str, Any]) -> tuple[tuple[str, str, str], ...] | None:
    """The key of builder ``params`` whose values are plain (None, bool, int, float, str): per name, the type
    and the ``repr`` (``1``, ``1.0`` and ``True`` differ, and ``-0.0`` from ``0.0``); None for any other value
    (an array, a list: built every time)."""
    if not params:
        return ()
    items = []
    for k, v in params.items():
        if v is not None and type(v) not in (bool, int, float, str):
            return None
        items.append((k, type(v).__name__, repr(v)))
    return tuple(sorted(items))


@dataclass(frozen=True)
class SingularCase:
    """A named geometry of a registered model where the DOF differs from the entry's.

    ``params``: builder parameters (over the defaults) giving the configuration; ``dof``,
    ``motion_type``, ``platform_constraints``, ``redundant_constraints``: its literature values;
    ``constraint_singular``: the DOF also differs from nearby closed configurations of the same
    mechanism (a constraint singularity, Zlatanov, Bonev & Gosselin 2002), rather than belonging to
    a different design.
    """

    name: str
    description: str
    params: Mapping[str, Any]
    dof: int
    motion_type: str
    platform_constraints: int
    redundant_constraints: int
    constraint_singular: bool

    def __post_init__(self) -> None:
        object.__setattr__(self, "params", _frozen(self.params))
        t, r = motion_counts(self.motion_type)
        if t + r != self.dof or self.dof != 6 - self.platform_constraints:
            raise ValueError(f"singular case {self.name!r}: motion type {self.motion_type!r}, dof {self.dof} "
                             f"and {self.platform_constraints} platform constraints do not agree")


@dataclass(frozen=True)
class Expected:
    """Literature values of a model at its default geometry (see the module docstring for the counts)."""

    dof: int
    motion_type: str
    cgk: int
    mobility: int
    leg_constraints: tuple[int, ...]
    platform_constraints: int
    redundant_constraints: int
    space: str = "spatial"
    cgk_in_space: int | None = None
    end_effector_dof: int | None = None
    end_effector_motion_type: str | None = None
    singular: tuple[SingularCase, ...] = ()

    def __post_init__(self) -> None:
        t, r = motion_counts(self.motion_type)
        if t + r != self.dof:
            raise ValueError(f"motion_type: {self.motion_type!r} has {t + r} freedoms, dof is {self.dof}")
        if self.dof != 6 - self.platform_constraints:
            raise ValueError(f"platform_constraints: {self.platform_constraints} leave "
                             f"{6 - self.platform_constraints} freedoms, dof is {self.dof}")
        legs = tuple(int(x) for x in self.leg_constraints)
        if sum(legs) - self.platform_constraints != self.redundant_constraints:
            raise ValueError(f"redundant_constraints: Σ leg constraints {sum(legs)} − platform "
                             f"{self.platform_constraints} != {self.redundant_constraints}")
        if self.space not in SPACES:
            raise ValueError(f"space: must be one of {', '.join(SPACES)}, got {self.space!r}")
        if (self.cgk_in_space is None) != (self.space == "spatial"):
            raise ValueError("cgk_in_space: give it exactly for planar and spherical mechanisms")
        object.__setattr__(self, "leg_constraints", legs)
        object.__setattr__(self, "singular", tuple(self.singular))
        if self.end_effector_dof is None:
            object.__setattr__(self, "end_effector_dof", self.dof)
        if self.end_effector_motion_type is None:
            object.__setattr__(self, "end_effector_motion_type", self.motion_type)
        motion_counts(str(self.end_effector_motion_type))

    @property
    def cgk_disagrees(self) -> bool:
        """The spatial CGK count is wrong: it differs from the joint-space mobility."""
        return self.cgk != self.mobility


@dataclass(frozen=True)
class MechanismEntry:
    """One registered model: ``name``, ``description``, literature ``source``, ``tags`` (e.g. "paper",
    "cable", "closed-loop", "hybrid"), its ``builder``, the ``expected`` literature values and its
    ``design_parameters`` (the builder keywords a sweep may vary, with their ranges)."""

    name: str
    description: str
    source: str
    tags: tuple[str, ...]
    builder: Builder = field(repr=False)
    expected: Expected
    design_parameters: tuple[DesignParameter, ...] = ()

    @property
    def singular(self) -> tuple[SingularCase, ...]:
        """The named geometries where the DOF changes (``expected.singular``)."""
        return self.expected.singular

    @cached_property
    def parameters(self) -> Mapping[str, Any]:
        """The builder's keyword parameters and their defaults (read once: the builder does not change)."""
        sig = inspect.signature(self.builder)
        empty = inspect.Parameter.empty
        return _frozen({k: p.default for k, p in sig.parameters.items() if p.default is not empty})

    @cached_property
    def _built(self) -> dict[tuple[tuple[str, str, str], ...], Mechanism]:
        """The mechanisms built so far, by the :func:`_memo_key` of their parameters (the last few)."""
        return {}

    def build(self, **params: Any) -> Mechanism:
        """The mechanism, with ``params`` replacing builder defaults (unknown names: ``ValueError``).

        A mechanism is a frozen value and the builder a function of its parameters: the same parameters
        (plain numbers, strings, booleans) give the same mechanism, built once (with the analysis plans it
        caches), as :func:`functools.lru_cache` would (the last :data:`MEMO_SIZE` parameter sets)."""
        key = _memo_key(params)
        built = self._built
        if key is not None:
            hit = built.get(key)
            if hit is not None:
                return hit
        unknown = sorted(set(params) - set(self.parameters))
        if unknown:
            known = ", ".join(self.parameters) or "none"
            raise ValueError(f"mechanism {self.name!r}: unknown parameter(s) {', '.join(unknown)} "
                             f"(parameters: {known})")
        out = self.builder(**params)
        if key is not None and isinstance(out, Mechanism):
            if len(built) >= MEMO_SIZE:
                built.pop(next(iter(built)), None)  # the oldest
            built[key] = out
        return out

    def build_design(self, **values: Any) -> Mechanism:
        """The mechanism for design-parameter ``values`` (over the defaults), each checked against its
        declared range (an unknown name or a value outside the range: one-line ``ValueError``)."""
        return self.builder(**check_values(self.design_parameters, values, f"mechanism {self.name!r}"))

    def singular_case(self, name: str) -> SingularCase:
        """The singular case called ``name``."""
        for case in self.singular:
            if case.name == name:
                return case
        known = ", ".join(c.name for c in self.singular) or "none"
        raise ValueError(f"mechanism {self.name!r}: no singular case {name!r} (cases: {known})")


class Library:
    """A registry of mechanisms; names are unique (lower case, digits and '-', filename-safe)."""

    def __init__(self) -> None:
        self._entries: dict[str, MechanismEntry] = {}

    def register(self, name: str, builder: Builder, *, description: str, source: str,
                 tags: tuple[str, ...] | list[str] = (), expected: Expected,
                 design: Mapping[str, tuple[Any, ...]] | None = None) -> MechanismEntry:
        """Add a model; a name already registered raises ``ValueError``. ``design``: its design parameters,
        builder keyword -> ``(low, high)`` or ``(low, high, unit)`` (defaults: the builder's)."""
        if not isinstance(name, str) or not _NAME.match(name):
            raise ValueError(f"name: expected lower-case letters, digits and '-', got {name!r}")
        if name in self._entries:
            raise ValueError(f"name: a mechanism {name!r} is already registered")
        if not callable(builder):
            raise ValueError(f"builder: mechanism {name!r}: expected a callable returning a Mechanism")
        for what, text in (("description", description), ("source", source)):
            if not isinstance(text, str) or not text.strip():
                raise ValueError(f"{what}: mechanism {name!r}: needs a non-empty text")
        tag_tuple = tuple(tags)
        for t in tag_tuple:
            if not isinstance(t, str) or not _NAME.match(t):
                raise ValueError(f"tags: mechanism {name!r}: bad tag {t!r} (lower case, digits, '-')")
        if not isinstance(expected, Expected):
            raise ValueError(f"expected: mechanism {name!r}: needs Expected, got {type(expected).__name__}")
        entry = MechanismEntry(name, description, source, tag_tuple, builder, expected)
        params = entry.parameters
        entry = MechanismEntry(name, description, source, tag_tuple, builder, expected,
                               declared(params, design or {}, f"mechanism {name!r}"))
        for case in expected.singular:
            bad = sorted(set(case.params) - set(params))
            if bad:
                raise ValueError(f"expected: mechanism {name!r}: singular case {case.name!r} sets unknown "
                                 f"parameter(s) {', '.join(bad)}")
        self._entries[name] = entry
        return entry

    def add(self, name: str, *, description: str, source: str, tags: tuple[str, ...] | list[str] = (),
            expected: Expected, design: Mapping[str, tuple[Any, ...]] | None = None
            ) -> Callable[[Builder], Builder]:
        """Decorator form of :meth:`register` (returns the builder unchanged)."""
        def deco(builder: Builder) -> Builder:
            self.register(name, builder, description=description, source=source, tags=tags, expected=expected,
                          design=design)
            return builder
        return deco

    def names(self, tag: str | None = None) -> tuple[str, ...]:
        """Registered names in registration order (only those with ``tag`` if given)."""
        return tuple(n for n, e in self._entries.items() if tag is None or tag in e.tags)

    def tags(self) -> tuple[str, ...]:
        """Every tag in use, sorted."""
        return tuple(sorted({t for e in self._entries.values() for t in e.tags}))

    def get(self, name: str) -> MechanismEntry:
        """The entry called ``name``; an unknown name raises ``ValueError`` listing the known ones."""
        try:
            return self._entries[name]
        except (KeyError, TypeError):
            known = ", ".join(self._entries)
            raise ValueError(f"name: unknown mechanism {name!r} (known: {known})") from None

    def build(self, name: str, **params: Any) -> Mechanism:
        """Build the model called ``name`` with ``params`` over its builder defaults."""
        return self.get(name).build(**params)

    def __getitem__(self, name: str) -> MechanismEntry:
        return self.get(name)

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[MechanismEntry]:
        return iter(tuple(self._entries.values()))

    def __len__(self) -> int:
        return len(self._entries)


#: The registered mechanisms: each registers beside its builder (``@LIBRARY.add``, in
#: :mod:`storm_core.library._models_paper` and :mod:`~storm_core.library._models_textbook`, which the
#: package's ``__init__`` imports, in this order).
LIBRARY = Library()


def library_names(tag: str | None = None) -> tuple[str, ...]:
    """Names of the registered mechanisms (those with ``tag`` if given)."""
    return LIBRARY.names(tag)


def load_mechanism(name: str, **params: Any) -> Mechanism:
    """Build the registered mechanism ``name`` (``params`` over the builder defaults)."""
    return LIBRARY.build(name, **params)
