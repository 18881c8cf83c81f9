"""Design parameters: the named dimensions of a parametric model (a registered builder's keywords, or the
``<parameter>`` elements of a mechanism XML file), each with a default and the range it may be swept over.

A :class:`DesignParameter` is a frozen value: ``name``, ``default``, ``low <= default <= high``, ``unit``
("m" or "rad") and a short ``description``. A :class:`ParametricModel` is anything that lists its
parameters and builds a :class:`~storm_core.mechanism.Mechanism` for given values: a registered model
(a :class:`~storm_core.library.MechanismEntry`) or a parametric XML file
(:func:`storm_core.io.read_parametric`); the sweeps (:mod:`storm_core.sweep`) take either.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from storm_core._validate import shown
from storm_core.mechanism._mechanism import Mechanism

_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
UNITS: tuple[str, ...] = ("m", "rad", "")


@dataclass(frozen=True)
class DesignParameter:
    """A named design parameter: ``default`` within ``[low, high]`` (finite), in ``unit`` ("m", "rad" or
    "" for a pure number)."""

    name: str
    default: float
    low: float
    high: float
    unit: str = "m"
    description: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not _IDENT.match(self.name):
            raise ValueError(f"parameter name: expected an identifier (letters, digits, '_'), got "
                             f"{shown(self.name)}")
        for what in ("default", "low", "high"):
            value = getattr(self, what)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"parameter {self.name!r}: {what}: expected a finite number, got "
                                 f"{shown(value)}")
            object.__setattr__(self, what, float(value))
        if not self.low <= self.default <= self.high:
            raise ValueError(f"parameter {self.name!r}: default {self.default:g} is outside its range "
                             f"[{self.low:g}, {self.high:g}]")
        if self.unit not in UNITS:
            raise ValueError(f"parameter {self.name!r}: unit: expected one of 'm', 'rad', '', got "
                             f"{shown(self.unit)}")

    def check(self, value: object) -> float:
        """``value`` as a float if finite and within ``[low, high]``; else a one-line ``ValueError``."""
        try:
            x = float(value)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            raise ValueError(f"parameter {self.name!r}: expected a number, got {shown(value)}") from None
        if not math.isfinite(x):
            raise ValueError(f"parameter {self.name!r}: expected a finite number, got {shown(value)}")
        if not self.low <= x <= self.high:
            raise ValueError(f"parameter {self.name!r}: value {x:g} is outside its range "
                             f"[{self.low:g}, {self.high:g}]")
        return x


def check_values(parameters: Sequence[DesignParameter], values: Mapping[str, Any],
                 owner: str) -> dict[str, float]:
    """``values`` checked against ``parameters`` (unknown names and out-of-range values: one-line
    ``ValueError`` starting with ``owner``)."""
    by_name = {p.name: p for p in parameters}
    unknown = sorted(set(values) - set(by_name))
    if unknown:
        known = ", ".join(by_name) or "none"
        raise ValueError(f"{owner}: unknown design parameter(s) {', '.join(unknown)} (parameters: {known})")
    out = {}
    for name, value in values.items():
        try:
            out[name] = by_name[name].check(value)
        except ValueError as exc:
            raise ValueError(f"{owner}: {exc}") from None
    return out


@runtime_checkable
class ParametricModel(Protocol):
    """A model with named design parameters: ``name``, ``design_parameters`` and ``build_design(**values)``
    (values over the defaults, checked against the ranges)."""

    @property
    def name(self) -> str: ...

    @property
    def design_parameters(self) -> tuple[DesignParameter, ...]: ...

    def build_design(self, **values: Any) -> Mechanism: ...


def declared(builder_defaults: Mapping[str, Any], ranges: Mapping[str, tuple[Any, ...]],
             owner: str) -> tuple[DesignParameter, ...]:
    """The design parameters of a builder: ``ranges`` maps a keyword to ``(low, high)`` or ``(low, high,
    unit)``; the default is the builder's own (so the two cannot disagree)."""
    out = []
    for name, spec in ranges.items():
        if name not in builder_defaults:
            raise ValueError(f"{owner}: design parameter {name!r} is not a keyword of the builder "
                             f"(keywords: {', '.join(builder_defaults) or 'none'})")
        low, high, *rest = spec
        out.append(DesignParameter(name, builder_defaults[name], low, high, rest[0] if rest else "m"))
    return tuple(out)


__all__ = ["UNITS", "DesignParameter", "ParametricModel", "check_values", "declared"]
