"""What a sweep varies and where: the model (a :class:`ModelSource` every worker can rebuild), the swept
variables (actuated coordinates and design parameters) and the samples, a grid or random."""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Literal

import numpy as np

from storm_core._validate import FloatArray, shown
from storm_core.library import LIBRARY, DesignParameter
from storm_core.mechanism import Mechanism

PathLike = str | os.PathLike[str]

#: Samples per chunk: the block of the batch path (``analyze_batch`` works in blocks of 4096
#: configurations that stay in cache); a chunk is what one worker evaluates at a time.
SWEEP_CHUNK = 4096
#: Most samples a sweep may have (a grid's product included): 10 million rows of results.
MAX_SAMPLES = 10_000_000

_AXIS = re.compile(r"^([A-Za-z_][A-Za-z0-9_.\[\]-]*)=([^:]+):([^:]+)(?::([^:]+))?$")


@dataclass(frozen=True)
class Axis:
    """One swept variable: ``name`` (an actuated coordinate such as ``leg1.P``, or a design parameter),
    from ``low`` to ``high``; ``n`` grid points (0: a random sweep's range)."""

    name: str
    low: float
    high: float
    n: int = 0

    @classmethod
    def parse(cls, text: str) -> Axis:
        """``"name=lo:hi:n"`` (grid) or ``"name=lo:hi"`` (random samples); one-line ``ValueError``."""
        m = _AXIS.match(text.strip()) if isinstance(text, str) else None
        if m is None:
            raise ValueError(f"--over {shown(text)}: expected NAME=LOW:HIGH:N (a grid) or NAME=LOW:HIGH "
                             "(random samples)")
        name, lo, hi, n = m.groups()
        try:
            low, high = float(lo), float(hi)
        except ValueError:
            raise ValueError(f"--over {shown(text)}: LOW and HIGH must be numbers") from None
        if not (math.isfinite(low) and math.isfinite(high)) or low > high:
            raise ValueError(f"--over {shown(text)}: expected finite LOW <= HIGH")
        count = 0
        if n is not None:
            try:
                count = int(n)
            except ValueError:
                raise ValueError(f"--over {shown(text)}: N must be a whole number of grid points") from None
            if count < 1:
                raise ValueError(f"--over {shown(text)}: N must be at least 1")
        return cls(name, low, high, count)


@dataclass(frozen=True)
class ModelSource:
    """A model every process can rebuild: a registered name, a mechanism XML file's bytes (parsed once
    per process), or a fixed mechanism (no design parameters)."""

    kind: Literal["library", "xml", "mechanism"]
    name: str
    data: bytes = field(default=b"", repr=False)
    mechanism: Mechanism | None = field(default=None, repr=False)

    @classmethod
    def of(cls, model: str | PathLike | Mechanism) -> ModelSource:
        """The source of a registered name, a file (mechanism XML with or without parameters, URDF, SDF)
        or a :class:`Mechanism`."""
        if isinstance(model, Mechanism):
            return cls("mechanism", model.name or "mechanism", mechanism=model)
        text = os.fspath(model)
        if isinstance(model, str) and text in LIBRARY:
            return cls("library", text)
        from storm_core.io import file_kind, read_bytes

        if not Path(text).exists():
            raise FileNotFoundError(f"{text}: no such file and no registered model of that name "
                                    f"(registered models: {', '.join(LIBRARY.names())})")
        if file_kind(text) == "xml":
            data, name = read_bytes(text, "mechanism XML")
            return cls("xml", name, data)
        from storm_core import load

        return cls("mechanism", text, mechanism=load(text))

    @property
    def design_parameters(self) -> tuple[DesignParameter, ...]:
        """The model's design parameters (none for a fixed mechanism)."""
        if self.kind == "library":
            return LIBRARY[self.name].design_parameters
        if self.kind == "xml":
            params: tuple[DesignParameter, ...] = _document(self.name, self.data).design_parameters
            return params
        return ()

    def build(self, values: tuple[tuple[str, float], ...] = ()) -> Mechanism:
        """The mechanism for design ``values`` (cached per process: a design is built once)."""
        if self.kind == "mechanism":
            assert self.mechanism is not None
            return self.mechanism
        return _build(self.kind, self.name, self.data, values)


@lru_cache(maxsize=8)
def _document(name: str, data: bytes) -> Any:
    from storm_core.io import parametric_from_xml

    return parametric_from_xml(data, filename=name)


@lru_cache(maxsize=256)
def _build(kind: str, name: str, data: bytes, values: tuple[tuple[str, float], ...]) -> Mechanism:
    if kind == "library":
        return LIBRARY[name].build_design(**dict(values))
    mech: Mechanism = _document(name, data).build_design(**dict(values))
    return mech


@dataclass(frozen=True)
class Variable:
    """A swept variable: ``kind`` "coordinate" (``index`` into ``q``) or "parameter" (``index`` -1)."""

    name: str
    kind: Literal["coordinate", "parameter"]
    index: int
    low: float
    high: float


def variables_of(source: ModelSource, reference: Mechanism, axes: tuple[Axis, ...]) -> tuple[Variable, ...]:
    """The axes as variables of the model, checked: names known, ranges within the declared ranges
    (design parameters) and joint limits (coordinates); one-line ``ValueError``."""
    params = {p.name: p for p in source.design_parameters}
    coords = {c.name: (i, c) for i, c in enumerate(reference.coordinates) if c.actuated}
    out, seen = [], set()
    for a in axes:
        if a.name in seen:
            raise ValueError(f"--over {a.name}: given twice")
        seen.add(a.name)
        if a.name in params:
            p = params[a.name]
            if a.low < p.low or a.high > p.high:
                raise ValueError(f"--over {a.name}={a.low:g}:{a.high:g}: outside the declared range "
                                 f"[{p.low:g}, {p.high:g}] of design parameter {a.name!r}")
            out.append(Variable(a.name, "parameter", -1, a.low, a.high))
        elif a.name in coords:
            i, c = coords[a.name]
            if a.low < c.lower or a.high > c.upper:
                raise ValueError(f"--over {a.name}={a.low:g}:{a.high:g}: outside the joint limits "
                                 f"[{c.lower:g}, {c.upper:g}] of {a.name!r}")
            out.append(Variable(a.name, "coordinate", i, a.low, a.high))
        else:
            raise ValueError(f"--over {a.name}: not an actuated coordinate or design parameter of "
                             f"{source.name!r} (actuated coordinates: {', '.join(coords) or 'none'}; design "
                             f"parameters: {', '.join(params) or 'none'})")
    return tuple(out)


def grid_samples(axes: tuple[Axis, ...]) -> FloatArray:
    """``(N, V)``: the grid of the axes (the first axis slowest), ``N = Π n``."""
    missing = [a.name for a in axes if a.n < 1]
    if missing:
        raise ValueError(f"--over {missing[0]}: a grid needs its number of points, NAME=LOW:HIGH:N (or give "
                         "--samples N for random samples)")
    total = math.prod(a.n for a in axes)
    if total > MAX_SAMPLES:
        raise ValueError(f"--over: the grid has {total} samples, more than {MAX_SAMPLES}")
    lines = [np.linspace(a.low, a.high, a.n) for a in axes]
    mesh = np.meshgrid(*lines, indexing="ij")
    return np.stack([m.reshape(-1) for m in mesh], axis=1) if axes else np.zeros((1, 0))


def random_samples(axes: tuple[Axis, ...], n: int, seed: int) -> FloatArray:
    """``(n, V)``: uniform random samples in the axes' ranges (numpy's PCG64 from ``seed``)."""
    if not 1 <= n <= MAX_SAMPLES:
        raise ValueError(f"--samples: expected 1..{MAX_SAMPLES}, got {n}")
    given = [a.name for a in axes if a.n]
    if given:
        raise ValueError(f"--over {given[0]}: random samples take NAME=LOW:HIGH (N is for a grid)")
    rng = np.random.default_rng(seed)
    lo = np.array([a.low for a in axes])
    hi = np.array([a.high for a in axes])
    out: FloatArray = lo + (hi - lo) * rng.random((n, len(axes)))
    return out


__all__ = ["MAX_SAMPLES", "SWEEP_CHUNK", "Axis", "ModelSource", "Variable", "grid_samples", "random_samples",
           "variables_of"]
