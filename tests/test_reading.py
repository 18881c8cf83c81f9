"""The readable bases of many systems in one pass (storm_core.analysis._reading): the compiled kernel's
``describe`` against the Python reference (storm_core.screws._describe), on the library's analyses and on
random degenerate systems, its numbers as the reference prints them, and an analysis read without the
kernel the same as with it."""

from __future__ import annotations

import pickle
from dataclasses import fields

import numpy as np
import pytest

from storm_core import LegAnalysis, analyze, library_names
from storm_core.analysis import _single
from storm_core.analysis._reading import describe_blocks, describe_many
from storm_core.library import load_mechanism
from storm_core.screws import ScrewSystem
from storm_core.screws._describe import ScrewDescription, _num
from storm_core.screws._rank import RankDecision

pytestmark = pytest.mark.numerics

needs_kernel = pytest.mark.skipif(not _single.kernel_available(), reason="no compiled kernel installed")


def _same(kernel: tuple[ScrewDescription, ...], reference: tuple[ScrewDescription, ...]) -> None:
    assert [d.text for d in kernel] == [d.text for d in reference]
    assert [d.kind for d in kernel] == [d.kind for d in reference]
    for k, r in zip(kernel, reference, strict=True):
        np.testing.assert_allclose(k.coords, r.coords, atol=1e-9)
        np.testing.assert_allclose(k.direction, r.direction, atol=1e-9)
        np.testing.assert_allclose(k.point, r.point, atol=1e-7)  # NaN (couples) in both
        assert k.pitch == r.pitch or abs(k.pitch - r.pitch) <= 1e-9 * (1 + abs(r.pitch))


def _systems_of(name: str) -> list[tuple[np.ndarray, np.ndarray | None, str, np.ndarray]]:
    a = analyze(load_mechanism(name))
    out: list[tuple[np.ndarray, np.ndarray | None, str, np.ndarray]] = []
    for leg in a.legs:
        out += [(leg.constraint_rows, None, "wrench", leg.ref), (leg.twist_rows, None, "twist", leg.ref),
                (leg.actuation_rows, leg.constraint_rows, "wrench", leg.ref)]
    return out + [(a.plat_con_rows, None, "wrench", a.ref), (a.plat_rows, None, "twist", a.ref),
                  (a.plat_rows, None, "screw", a.ref)]


@needs_kernel
@pytest.mark.parametrize("name", library_names())
def test_the_kernel_describes_every_library_system_as_the_reference(name: str) -> None:
    systems = _systems_of(name)
    for k, r in zip(describe_many(systems, "kernel"), describe_many(systems, "reference"), strict=True):
        _same(k, r)


def _degenerate(rng: np.random.Generator) -> np.ndarray:
    """1-6 screws: generic, or lines through one point, couples, lines of one pencil, axis-aligned, one row
    a combination of two others, scaled."""
    k = int(rng.integers(1, 7))
    if rng.integers(0, 5) == 0:
        return rng.standard_normal((k, 6))
    p = rng.standard_normal(3)
    aligned = bool(rng.integers(0, 2))
    rows = []
    for _ in range(k):
        d = rng.standard_normal(3)
        if aligned:
            d = np.eye(3)[int(rng.integers(0, 3))] * rng.choice([-1.0, 1.0])
        d /= np.linalg.norm(d)
        kind = int(rng.integers(0, 4))
        if kind == 0:  # through p
            rows.append(np.r_[d, np.cross(p, d)])
        elif kind == 1:  # a couple
            rows.append(np.r_[0.0, 0.0, 0.0, d])
        elif kind == 2:  # a screw of pitch 0.3 anywhere
            rows.append(np.r_[d, np.cross(rng.standard_normal(3), d) + 0.3 * d])
        else:  # a line through a point of the line p + t d
            rows.append(np.r_[d, np.cross(p + rng.standard_normal() * d, d)])
    out = np.array(rows)
    if k > 2 and rng.integers(0, 2):
        out[-1] = 2.0 * out[0] - 0.5 * out[1]
    return out * rng.choice([1.0, 3.7, 0.01])


@needs_kernel
@pytest.mark.parametrize("seed", range(4))
def test_random_degenerate_systems_kernel_against_the_reference(seed: int) -> None:
    rng = np.random.default_rng(seed)
    systems: list[tuple[np.ndarray, np.ndarray | None, str, np.ndarray]] = []
    for i in range(150):
        a = _degenerate(rng)
        c = a[: int(rng.integers(1, a.shape[0]))] if a.shape[0] > 1 and i % 3 == 0 else None
        systems.append((a, c, ("wrench", "twist", "screw")[i % 3], rng.standard_normal(3)))
    for k, r in zip(describe_many(systems, "kernel"), describe_many(systems, "reference"), strict=True):
        _same(k, r)


@needs_kernel
def test_the_kernel_prints_numbers_as_the_reference() -> None:
    rng = np.random.default_rng(3)
    values = [0.39375, -1.0625, 2.5e-5 * 1.00005, 1.0, -0.0, 0.0, 0.70710678, 9999.5, 9.9995, 0.99995,
              99995.0, 1e-4, 1.5e-5, 1e-5, 123456.7, 1e10, 1e-12, 5e-300, 1e300, np.inf, -np.inf, 2 / 3]
    for e in range(-13, 13):
        scale = 10.0**e
        values += list(rng.standard_normal(40) * scale)
        values += list(np.round(rng.standard_normal(40) * 1e4) / 1e4 * scale)  # short decimals
        values += list((np.round(rng.standard_normal(40) * 1e3) + 0.5) * scale * 1e-3)  # 4-digit ties
    x = np.array(values)
    for v in (x, x * (1 + 4e-16), x * (1 - 4e-16)):
        assert _single._kernel().format_numbers(v) == [_num(float(y)) for y in v]


@needs_kernel
def test_the_kernel_descriptions_are_read_only_values() -> None:
    a = analyze(load_mechanism("3-rps"))
    d = a.legs[0].constraint_descriptions[0]
    assert type(d) is ScrewDescription and str(d) == d.text
    assert d.text.startswith("force through") and d.kind == "force" and d.pitch == 0.0
    for v in (d.point, d.direction, d.coords):
        with pytest.raises(ValueError):
            v[0] = 1.0
    copy = pickle.loads(pickle.dumps(d))
    assert copy.text == d.text and np.array_equal(copy.coords, d.coords)
    assert np.array_equal(a.legs[0].constraints.coords, d.coords[None])


@needs_kernel
def test_a_system_beyond_the_kernels_buffers_takes_the_reference() -> None:
    # 100 wrenches (a platform of many legs): more rows than the kernel's SVD takes; the reference describes
    # it, and forcing the kernel says so
    rng = np.random.default_rng(7)
    p = np.array([0.1, -0.2, 0.3])
    d = rng.standard_normal((100, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    rows = np.concatenate([d, np.cross(p, d)], axis=1)  # forces through p: a 3-system
    (auto,) = describe_many([(rows, None, "wrench", np.zeros(3))])
    assert [x.text for x in auto] == ["force through (0.1, -0.2, 0.3) along (1, 0, 0)",
                                      "force through (0.1, -0.2, 0.3) along (0, 1, 0)",
                                      "force through (0.1, -0.2, 0.3) along (0, 0, 1)"]
    _same(auto, describe_many([(rows, None, "wrench", np.zeros(3))], "reference")[0])
    with pytest.raises(ValueError, match="exceeds the kernel's buffers"):
        describe_many([(rows, None, "wrench", np.zeros(3))], "kernel")


@needs_kernel
def test_bad_tables_are_a_clear_error() -> None:
    rows = np.zeros((2, 6))
    with pytest.raises(ValueError, match="system 0 out of range"):
        describe_blocks(rows, np.array([[0, 3, 0, 0, 0, 0]], np.int64), np.zeros((1, 3)), "kernel")
    with pytest.raises(ValueError, match="system 0 out of range"):
        describe_blocks(rows, np.array([[0, 1, 0, 0, 5, 0]], np.int64), np.zeros((1, 3)), "kernel")


def test_values_made_at_once_have_every_field() -> None:
    # the legs, their decisions and the systems of an analysis are made with their fields set at once (not
    # through the frozen constructors): every field is there, and the values equal those of the constructors
    a = analyze(load_mechanism("delta"))
    leg = a.legs[1]
    assert set(vars(leg)) >= {f.name for f in fields(LegAnalysis)}
    d = leg.decision
    assert set(vars(d)) >= {f.name for f in fields(RankDecision)}
    assert d == RankDecision(d.rank, d.tol, d.smallest_kept, d.largest_dropped, 1.0, d.method)
    system = leg.constraints
    assert system == ScrewSystem(system.coords, "wrench", a.tol) and system.order == 6 - d.rank
    assert leg == LegAnalysis(*(getattr(leg, f.name) for f in fields(LegAnalysis)))


def test_an_analysis_reads_the_same_without_the_kernel(monkeypatch: pytest.MonkeyPatch) -> None:
    # every description an analysis reads, and the legs' systems, from the kernel's one pass and from the
    # reference (the install without a C compiler)
    def read(name: str) -> tuple[list[object], list[object]]:
        m = load_mechanism(name)
        a = analyze(m, np.zeros(m.nq))
        out: list[object] = [a.dof, a.motion_type]
        bases: list[object] = []
        for leg in a.legs:
            out += [leg.constraints.order, leg.twist_rows.shape,
                    [d.text for d in leg.constraint_descriptions], [d.text for d in leg.twist_descriptions],
                    [d.text for d in leg.actuation_descriptions]]
            bases.append(leg.constraints.coords)
        out += [[d.text for d in a.platform_constraint_descriptions],
                [d.text for d in a.platform_twist_descriptions], a.platform_constraints.order]
        return out, bases

    names = ["3-rps", "delta", "exechon", "gough-stewart", "3-rrr-spherical"]
    fast = [read(n) for n in names]
    monkeypatch.setattr(_single, "_HAVE_KERNEL", False)
    for (numbers, bases), (numbers_ref, bases_ref) in zip(fast, [read(n) for n in names], strict=True):
        assert numbers == numbers_ref
        for x, y in zip(bases, bases_ref, strict=True):  # the readable bases: one per system
            np.testing.assert_allclose(x, y, atol=1e-9)
    with pytest.raises(ValueError, match="path 'kernel' does not apply"):
        describe_many([(np.eye(6)[:1], None, "wrench", np.zeros(3))], "kernel")
