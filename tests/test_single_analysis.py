"""The compiled single-configuration path of ``analyze`` (storm_core.analysis._single) against the reference.

The reference is the batched ``_run`` of storm_core.analysis._run on the one configuration, with method
"svd" (``_analyze_one`` forced onto ``path="reference"``: the same normalization and kernel, so the same
decisions and, to rounding,
the same margins) and with method "cofactor" (Algorithm 1: the same orders and systems, margins of its
own kind). Every library model is checked at its reference configuration and at random closed
configurations (``Mechanism.close`` of small random actuated coordinates), every registered singular
geometry at its configuration. Results must agree in meaning: orders, DOF, motion type, idle and
redundant counts, the systems (same subspaces: a basis may differ by a change of basis), the
descriptions and the report text (the margins printed there compared as numbers).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import mechanism_models as models
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from storm_core import Analysis, Joint, Mechanism, ScrewSystem, analyze, library_names
from storm_core.analysis import _single
from storm_core.analysis._analysis import _analyze_one
from storm_core.analysis._results import _SingleParts
from storm_core.analysis._run import _Raw, _run
from storm_core.analysis._single import kernel_available, plan_of, single_compiled
from storm_core.library import LIBRARY, load_mechanism

pytestmark = pytest.mark.numerics

TOL = 1e-9
SINGULAR_IDS = [f"{name}/{case.name}" for name in library_names() for case in LIBRARY.get(name).singular]
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|inf")


def _configurations(m: Mechanism, n: int, seed: int) -> np.ndarray:
    """The reference configuration, then up to ``n`` closed ones from actuated values 0.05 N(0, 1)."""
    rng = np.random.default_rng(seed)
    q0 = np.zeros((n, m.nq))
    q0[:, m.actuated_indices] = 0.05 * rng.standard_normal((n, m.actuated_indices.size))
    closed = m.close(q0)
    return np.concatenate([np.zeros((1, m.nq)), closed.q[closed.converged]])


def _close_margin(a: float, b: float, what: str) -> None:
    """Margins of the same decision: equal to rounding (relative values of singular values of unit rows,
    so an absolute 1e-12 is far above their rounding and far below any decision's scale)."""
    if np.isinf(a) or np.isinf(b):
        assert a == b, what
    else:
        assert abs(a - b) <= 1e-12 + 1e-9 * abs(b), f"{what}: {a} vs {b}"


def _margins_masked(text: str) -> tuple[str, list[float]]:
    """The report with the method and the margins of its rank-decision lines replaced by '#', and those
    margins."""
    lines, numbers = [], []
    for line in text.splitlines():
        if "smallest kept" in line:
            numbers.extend(float(x) for x in _NUMBER.findall(line.split("smallest kept")[1]))
            line = re.sub(r"\((svd|cofactor), ", "(#, ", line.split("smallest kept")[0]) + "#"
        lines.append(line)
    return "\n".join(lines), numbers


def _well_scaled(rows: np.ndarray) -> bool:
    """Unit screws with moments below 1e6 (m): no couple or translation spoilt by a rounding-level direction
    part (a screw of pitch ~1e10). Such bases occur on both paths alike (at one 3-UPU configuration below,
    a leg's single constraint couple keeps an s part ~1e-11, above the cleaning level); subspaces built
    from them are compared by their orders only."""
    return bool(np.abs(rows).max(initial=0.0) < 1e6)


def _assert_same(
    one: Analysis, ref: Analysis, margins: bool = True, plat_margins: bool = True, texts: bool = True
) -> None:
    """``one`` (lean path) and ``ref`` (reference path) say the same about the configuration."""
    counts = ("dof", "rotations", "translations", "motion_type", "redundant_constraints", "mobility", "cgk",
              "idle_dof", "end_effector_dof", "end_effector_motion_type")
    assert [getattr(one, c) for c in counts] == [getattr(ref, c) for c in counts]
    assert one.platform_decision.rank == ref.platform_decision.rank
    assert abs(one.closure_error - ref.closure_error) <= 1e-13
    np.testing.assert_allclose(one.points, ref.points, atol=1e-13)
    assert one.platform_twists.order == ref.platform_twists.order == one.dof
    scaled = _well_scaled(ref.plat_con_rows) and _well_scaled(ref.plat_rows)
    if scaled:
        assert one.platform_twists.same_as(ref.platform_twists)
        assert one.platform_constraints.same_as(ref.platform_constraints)
    if scaled and texts:
        assert [d.text for d in one.platform_twist_descriptions] == [
            d.text for d in ref.platform_twist_descriptions
        ]
        assert [d.text for d in one.platform_constraint_descriptions] == [
            d.text for d in ref.platform_constraint_descriptions
        ]
    plat_margins = plat_margins and _well_scaled(ref.plat_con_rows)
    if margins and plat_margins:
        d1, d2 = one.platform_decision, ref.platform_decision
        _close_margin(d1.smallest_kept, d2.smallest_kept, "platform kept")
        _close_margin(d1.largest_dropped, d2.largest_dropped, "platform dropped")
    assert len(one.legs) == len(ref.legs)
    for a, b in zip(one.legs, ref.legs, strict=True):
        assert (a.name, a.freedoms, a.idle, a.decision.rank) == (b.name, b.freedoms, b.idle, b.decision.rank)
        assert a.twists.same_as(b.twists)
        if _well_scaled(b.constraint_rows):
            assert a.constraints.same_as(b.constraints)
        if _well_scaled(b.constraint_rows) and texts:
            assert [d.text for d in a.constraint_descriptions] == [d.text for d in b.constraint_descriptions]
        if margins:
            _close_margin(a.decision.smallest_kept, b.decision.smallest_kept, f"leg {a.name} kept")
            _close_margin(a.decision.largest_dropped, b.decision.largest_dropped, f"leg {a.name} dropped")
    assert one.actuation.locked_dof == ref.actuation.locked_dof
    assert one.actuation.rigid == ref.actuation.rigid and one.actuation.singular == ref.actuation.singular
    text_one, num_one = _margins_masked(one.report())
    text_ref, num_ref = _margins_masked(ref.report())
    if scaled and texts:
        assert text_one == text_ref
    if margins and plat_margins:
        for x, y in zip(num_one, num_ref, strict=True):
            _close_margin(x, y, "report margin")


@pytest.fixture(params=["compiled", "reference"])
def backend(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    """The implementation ``analyze`` runs on: the compiled kernel, or the reference path (an install
    without a C compiler)."""
    if request.param == "reference":
        monkeypatch.setattr(_single, "_HAVE_KERNEL", False)
    elif not kernel_available():  # test_the_compiled_kernel_is_installed fails
        pytest.skip("storm_core.analysis._kernel is not installed")
    return str(request.param)


def test_the_compiled_kernel_is_installed() -> None:
    # setup.py builds it with the install when a C compiler and Python's headers are there (scripts/run.sh
    # installs them on Debian); without it analyze is correct but about four times slower (bench/)
    assert kernel_available(), (
        "storm_core.analysis._kernel missing: install gcc and python3-dev, then reinstall")
    assert _single._compiled.__file__ is not None and _single._compiled.__file__.endswith(".so")


def _reference(m: Mechanism, q: np.ndarray) -> Analysis:
    return _analyze_one(m, q[None], "svd", TOL, "spatial", path="reference")


def _non_unique_leg_bases(ref: Analysis) -> bool:
    """A leg constraint basis turned by canonical_null is unique (to signs) when the singular values of
    its first halves differ; when two coincide the basis is any rotation within them, and the platform
    margins (singular values of the stacked rows, not of their span) depend on that choice."""
    for leg in ref.legs:
        rows = leg.constraint_rows
        if rows.shape[0] >= 2:
            sv = np.linalg.svd(rows[:, :3], compute_uv=False)
            if np.any(np.abs(np.diff(sv)) < 1e-6):
                return True
    return False


@pytest.mark.parametrize("name", library_names())
def test_lean_path_equals_the_reference_on_every_model(name: str, backend: str) -> None:
    m = load_mechanism(name)
    assert plan_of(m) is not None  # every library model has a lean plan
    # the kernel covers every model; without it the reference path runs
    lean = backend == "compiled"
    for q in _configurations(m, 5, 11):
        one = analyze(m, q)
        assert isinstance(one.parts, _SingleParts) == lean
        ref = _reference(m, q)
        unique = not _non_unique_leg_bases(ref)
        # a readable description of a system is read off its basis: where the canonical basis is not
        # unique, the kernel's SVD and LAPACK may describe the same system differently
        _assert_same(one, ref, plat_margins=unique, texts=unique or backend == "reference")
        # Algorithm 1: the same orders and subspaces (its descriptions may differ from the svd path's
        # where the two reference paths already differ, as on the first-order deployable four-bar)
        by_cofactor = analyze(m, q, method="cofactor")
        _assert_same(one, by_cofactor, margins=False, texts=False)


PLACED = (Rotation.random(random_state=7).as_matrix(), np.array([1800.0, -1440.0, 1920.0]))  # 3 km away


@pytest.mark.parametrize("name", library_names())
def test_lean_path_equals_the_reference_on_models_3_km_away(name: str, backend: str) -> None:
    # every path computes about the program's origin near the mechanism (storm_core.mechanism._kinematics
    # .reference_point): far from the world origin they still agree, in world coordinates
    m = models.moved(load_mechanism(name), *PLACED)
    assert np.linalg.norm(m.program.origin) > 2000.0
    for q in _configurations(m, 1, 5):
        one = analyze(m, q)
        ref = _reference(m, q)
        unique = not _non_unique_leg_bases(ref)
        _assert_same(one, ref, plat_margins=unique, texts=unique or backend == "reference")
        _assert_same(one, analyze(m, q, method="cofactor"), margins=False, texts=False)


def test_lean_path_is_taken_for_the_benchmark_models() -> None:
    if not kernel_available():  # test_the_compiled_kernel_is_installed fails
        pytest.skip("storm_core.analysis._kernel is not installed")
    for name in ("exechon", "3-rps"):
        m = load_mechanism(name)
        q = _configurations(m, 1, 2)[-1]
        a = analyze(m, q)
        assert isinstance(a.parts, _SingleParts)
        # reading the bench's figures builds no description and no leg object
        _ = a.dof, a.motion_type, a.platform_constraints, a.platform_twists
        assert not {"legs", "platform_twist_descriptions", "platform_constraint_descriptions"} & set(vars(a))


@pytest.mark.parametrize("name_case", SINGULAR_IDS, ids=SINGULAR_IDS)
def test_lean_path_at_the_singular_geometries(name_case: str, backend: str) -> None:
    name, case_name = name_case.split("/")
    entry = LIBRARY.get(name)
    case = entry.singular_case(case_name)
    m = entry.build(**case.params)
    q = np.zeros(m.nq)
    one = analyze(m, q)
    assert (one.dof, one.motion_type, one.redundant_constraints) == (
        case.dof, case.motion_type, case.redundant_constraints
    )
    ref = _reference(m, q)
    _assert_same(one, ref, plat_margins=not _non_unique_leg_bases(ref))


def test_near_singular_3upu_keeps_the_small_margin(backend: str) -> None:
    # 1e-7 off equal radii: DOF 3 with a platform margin ~1e-7 (flagged near-singular) on both paths
    m = LIBRARY.get("3-upu").build(base_radius=0.30, platform_radius=0.30 + 1e-7)
    q = np.zeros(m.nq)
    one, ref = analyze(m, q), _reference(m, q)
    assert isinstance(one.parts, _SingleParts) == (backend == "compiled")
    assert one.dof == ref.dof == 3
    assert one.near_singular and ref.near_singular
    _assert_same(one, ref)


def test_lean_path_refuses_open_loops_like_the_reference(backend: str) -> None:
    m = load_mechanism("3-rps")
    q = np.zeros(m.nq)
    q[m.actuated_indices[0]] = 0.1  # actuated value changed, loops not closed again
    with pytest.raises(ValueError, match=r"q: the loops do not close \(error .*\); solve them first"):
        analyze(m, q)
    with pytest.raises(ValueError, match=r"q: the loops do not close \(error .*\); solve them first"):
        _reference(m, q)


def _same_span(a: np.ndarray, b: np.ndarray) -> bool:
    """Rows ``a`` and ``b`` (unit screws) span the same subspace (rank of the stack = rank of each)."""
    if a.shape != b.shape:
        return False
    if a.size == 0:
        return True
    r = np.linalg.matrix_rank
    return bool(r(a, 1e-9) == r(b, 1e-9) == r(np.concatenate([a, b]), 1e-9))


@dataclass(frozen=True)
class _Arrays:
    """The numbers of a raw result of one configuration (program frame), per leg."""

    screws: np.ndarray
    closure: float
    leg_order: tuple[int, ...]
    leg_kept: tuple[float, ...]
    leg_dropped: tuple[float, ...]
    leg_con: tuple[np.ndarray, ...]
    leg_idle: tuple[int, ...]
    plat_order: int
    plat_kept: float
    plat_dropped: float
    plat_twists: np.ndarray
    plat_con: np.ndarray
    rotations: int


def _arrays(raw: _Raw) -> _Arrays:
    orders = tuple(int(o) for o in raw.leg_order[0])
    cons = tuple(raw.leg_con[0, i, : 6 - o] for i, o in enumerate(orders))
    p = int(raw.plat_con_order[0])
    return _Arrays(raw.screws[0], float(raw.closure[0]), orders, tuple(float(x) for x in raw.leg_kept[0]),
                   tuple(float(x) for x in raw.leg_dropped[0]), cons, tuple(int(x) for x in raw.leg_idle[0]),
                   p, float(raw.plat_kept[0]), float(raw.plat_dropped[0]), raw.plat_twists[0, : 6 - p],
                   np.concatenate(cons), int(raw.rotations[0]))


def _reference_arrays(m: Mechanism, q: np.ndarray) -> _Arrays:
    """The reference path's arrays at ``q`` (program frame, as the kernel's)."""
    return _arrays(_run(m, q[None], "svd", TOL, locked=False, ee=False, world=False))


def _kernel_arrays(m: Mechanism, q: np.ndarray) -> _Arrays:
    """The compiled kernel's arrays at ``q``."""
    plan = plan_of(m)
    assert plan is not None
    out = single_compiled(m, plan, q, TOL)
    assert out is not None
    return _arrays(out[0])


def _assert_same_arrays(c: _Arrays, n: _Arrays) -> None:
    """The kernel's arrays ``c`` against the reference's ``n`` at one configuration."""
    assert (c.leg_order, c.plat_order, c.rotations) == (n.leg_order, n.plat_order, n.rotations)
    assert c.leg_idle == n.leg_idle
    np.testing.assert_allclose(c.screws, n.screws, rtol=0, atol=1e-12)
    assert abs(c.closure - n.closure) <= 1e-13
    for x, y in zip(c.leg_kept + c.leg_dropped, n.leg_kept + n.leg_dropped, strict=True):
        _close_margin(x, y, "leg margin")
    # the platform's margins are singular values of the stacked leg bases: the same when those are unique
    unique = all(
        x.shape[0] < 2 or np.all(np.abs(np.diff(np.linalg.svd(x[:, :3], compute_uv=False))) >= 1e-6)
        for x in n.leg_con
    )
    if unique:
        _close_margin(c.plat_kept, n.plat_kept, "platform kept")
        _close_margin(c.plat_dropped, n.plat_dropped, "platform dropped")
    for x, y in zip(c.leg_con, n.leg_con, strict=True):
        assert _same_span(x, y)
        # unit screws: |s| = 1, or s = 0 and |s0| = 1 (a couple)
        s_norm, m_norm = np.linalg.norm(x[:, :3], axis=1), np.linalg.norm(x[:, 3:], axis=1)
        np.testing.assert_allclose(np.where(s_norm > 0, s_norm, m_norm), 1.0, rtol=0, atol=1e-12)
    assert _same_span(c.plat_twists, n.plat_twists)
    assert _same_span(c.plat_con, n.plat_con)


# the models without sub-loops
LEAN_MODELS = [n for n in library_names() if not any(p.subloops for p in load_mechanism(n).leg_plans)]


_NEEDS_KERNEL = pytest.mark.skipif(not kernel_available(),
                                   reason="storm_core.analysis._kernel is not installed")


@_NEEDS_KERNEL
@pytest.mark.parametrize("name", LEAN_MODELS)
def test_kernel_computes_the_reference_arrays(name: str) -> None:
    m = load_mechanism(name)
    plan = plan_of(m)
    assert plan is not None
    for q in _configurations(m, 6, 3):
        _assert_same_arrays(_kernel_arrays(m, q), _reference_arrays(m, q))


@_NEEDS_KERNEL
@settings(max_examples=40, deadline=None)
@given(st.sampled_from(["exechon", "3-rps", "3-upu", "gough-stewart"]),
       st.lists(st.floats(-0.3, 0.3), min_size=8, max_size=8))
def test_kernel_and_reference_agree_at_random_closed_configurations(name: str, values: list[float]) -> None:
    m = load_mechanism(name)
    plan = plan_of(m)
    assert plan is not None
    q0 = np.zeros((1, m.nq))
    q0[0, m.actuated_indices] = values[: m.actuated_indices.size]
    closed = m.close(q0)
    if not closed.converged[0]:
        return
    q = closed.q[0]
    _assert_same_arrays(_kernel_arrays(m, q), _reference_arrays(m, q))
    # and an open configuration: both report the same closure error (the analysis refuses it)
    q_open = q.copy()
    q_open[m.actuated_indices[0]] += 0.05
    c, n = _kernel_arrays(m, q_open), _reference_arrays(m, q_open)
    assert c.closure > 1e-4 and abs(c.closure - n.closure) <= 1e-12


def test_a_leg_at_the_length_noise_edge() -> None:
    # a spherical leg at the origin: every axis through the origin, so the leg's moment length is 0 and the
    # noise rule of length_scale decides (the kernel applies the rule itself). Hand values: the S leg
    # leaves the three forces through the origin, the PPP leg the three couples: DOF 0, 3 + 3
    # constraints, none redundant
    m = Mechanism.parallel(legs=[[Joint.spherical((0.0, 0.0, 0.0))],
                                 [Joint.prismatic((0.0, 0.0, 0.0), axis) for axis in np.eye(3)]])
    plan = plan_of(m)
    assert plan is not None
    q = np.zeros(m.nq)  # rigid: the only closed configuration
    a = analyze(m, q)
    assert isinstance(a.parts, _SingleParts) == kernel_available()
    assert (a.dof, a.motion_type, a.redundant_constraints) == (0, "0", 0)
    assert [len(leg.constraint_rows) for leg in a.legs] == [3, 3]
    _assert_same(a, _reference(m, q))


@pytest.mark.parametrize("name", [n for n in library_names() if n not in LEAN_MODELS])
def test_sub_loops_by_the_kernel(name: str) -> None:
    # the Delta's parallelograms, the deployable four-bar's crank units: each sub-loop's twist system is
    # the intersection of its branches' (a 1-system of translations for a parallelogram: hand value)
    if not kernel_available():
        pytest.skip("storm_core.analysis._kernel is not installed")
    m = load_mechanism(name)
    plan = plan_of(m)
    assert plan is not None and plan.subloops
    for q in _configurations(m, 3, 5):
        out = single_compiled(m, plan, q, TOL)
        assert out is not None
        raw = out[0]
        assert raw.sub_order.shape == (1, sum(len(p.subloops) for p in m.leg_plans))
        for s, order in enumerate(raw.sub_order[0]):
            rows = raw.sub_rows[0, s, :order]
            # parallelograms (all the library's sub-loops): one translation, [0; v] with |v| = 1
            assert order == 1
            np.testing.assert_allclose(rows[0, :3], 0.0, atol=1e-12)
            assert abs(np.linalg.norm(rows[0, 3:]) - 1.0) <= 1e-12


# ---- random mechanisms: the kernel against the reference path -------------------------------------

@settings(max_examples=200, deadline=None)
@given(models.random_parallel(), st.sampled_from(["compiled", "reference"]))
def test_random_mechanisms_agree_with_the_reference(m: Mechanism, backend: str) -> None:
    if backend == "compiled" and not kernel_available():
        return
    q = np.zeros(m.nq)  # the reference configuration: closed by construction
    kernel = _single._HAVE_KERNEL
    if backend == "reference":
        _single._HAVE_KERNEL = False
    try:
        one = analyze(m, q)
    finally:
        _single._HAVE_KERNEL = kernel
    ref = _reference(m, q)
    unique = not _non_unique_leg_bases(ref)
    _assert_same(one, ref, plat_margins=unique, texts=True)
    # and Algorithm 1 (cofactor): the same orders, counts and systems ("exact" is left out: the leg
    # constraints it stacks for the platform are orthogonalized floats, irrational in general, where it
    # refuses rather than answers, as documented)
    _assert_same(one, analyze(m, q, method="cofactor"), margins=False, texts=False)
    # every readable basis is a basis of its system: as many independent screws as its order, same span
    # (found by this test: a point solved by a relative least-squares cutoff from rounding noise put a
    # force 1e17 m away, where it read as a second couple about an axis already listed)
    systems = [(one.platform_twists, one.platform_twist_descriptions),
               (one.platform_constraints, one.platform_constraint_descriptions)]
    systems += [(leg.constraints, leg.constraint_descriptions) for leg in one.legs]
    for system, descriptions in systems:
        rows = np.array([d.coords for d in descriptions]).reshape(-1, 6)
        assert rows.shape[0] == system.order
        assert ScrewSystem(rows, system.role, TOL).same_as(system)
