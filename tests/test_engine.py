"""The one engine (storm_core.analysis._engine): which implementation computes an analysis, and that each of
them, forced, says what the reference path says.

The rule (``choose``): one configuration read as an ``Analysis`` with method "svd" runs on the compiled
kernel when it is installed and takes the mechanism; the orders and margins of a batch with method
"cofactor" on the batch path when it takes the mechanism (no sub-loops, no couplings); everything else on
the reference path, which is also what an install without a C compiler runs. Forcing a path that does not
apply is an error. The property tests hold the kernel and the batch path to the reference on random
mechanisms with degenerate legs (parallel axes, common points, rank-deficient and redundant systems).
"""

from __future__ import annotations

import mechanism_models as models
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from storm_core import BatchAnalysis, Coupling, Mechanism
from storm_core.analysis import _single
from storm_core.analysis._analysis import _analyze_one
from storm_core.analysis._batch import _analyze_batch
from storm_core.analysis._engine import choose, compute
from storm_core.analysis._single import kernel_available
from storm_core.library import load_mechanism

pytestmark = pytest.mark.numerics

TOL = 1e-9
COUNTS = ("dof", "rotations", "translations", "leg_orders", "redundant_constraints", "mobility", "idle_dof",
          "locked_dof", "actuation_singular", "end_effector_dof", "near_singular")


def test_the_rule(monkeypatch: pytest.MonkeyPatch) -> None:
    rps, delta = load_mechanism("3-rps"), load_mechanism("delta")
    coupled = models.arm_6r().with_couplings([Coupling.mimic("q4", "q2", -0.5)])
    kernel = "kernel" if kernel_available() else "reference"
    assert choose(rps, "svd", "analysis") == kernel
    assert choose(delta, "svd", "analysis") == kernel  # the kernel takes sub-loops
    assert choose(rps, "cofactor", "analysis") == "reference"
    assert choose(rps, "exact", "analysis") == "reference"
    assert choose(coupled, "svd", "analysis") == "reference"
    assert choose(rps, "cofactor", "orders") == "batch"
    assert choose(rps, "svd", "orders") == "reference"
    assert choose(rps, "cofactor", "bases") == "reference"
    assert choose(delta, "cofactor", "orders") == "reference"  # sub-loops: the batch path does not take them
    assert choose(coupled, "cofactor", "orders") == "reference"
    monkeypatch.setattr(_single, "_HAVE_KERNEL", False)  # no C compiler: the reference path
    assert choose(rps, "svd", "analysis") == "reference"
    assert choose(rps, "cofactor", "orders") == "reference"


def test_the_public_calls_run_the_chosen_path() -> None:
    rps = load_mechanism("3-rps")
    q = np.zeros((1, rps.nq))
    assert compute(rps, q, "svd", TOL, want="analysis").path == choose(rps, "svd", "analysis")
    assert compute(rps, np.zeros((3, rps.nq)), "cofactor", TOL, want="orders").path == "batch"
    assert compute(rps, np.zeros((3, rps.nq)), "cofactor", TOL, want="bases").path == "reference"


def test_forcing_a_path_that_does_not_apply_is_an_error() -> None:
    rps, delta = load_mechanism("3-rps"), load_mechanism("delta")
    q = np.zeros((1, rps.nq))
    with pytest.raises(ValueError, match="path 'batch'"):
        compute(rps, q, "svd", TOL, want="analysis", path="batch")
    with pytest.raises(ValueError, match="path 'kernel'"):
        compute(rps, np.zeros((4, rps.nq)), "cofactor", TOL, want="orders", path="kernel")
    with pytest.raises(ValueError, match="path 'batch' does not apply"):
        compute(delta, np.zeros((4, delta.nq)), "cofactor", TOL, want="orders", path="batch")
    with pytest.raises(ValueError, match="path 'batch' does not apply"):
        compute(rps, np.zeros((4, rps.nq)), "svd", TOL, want="orders", path="batch")
    with pytest.raises(ValueError, match="path: must be one of"):
        compute(rps, q, "svd", TOL, want="analysis", path="numpy")  # type: ignore[arg-type]
    if kernel_available():
        with pytest.raises(ValueError, match="path 'kernel' does not apply"):
            compute(rps, q, "cofactor", TOL, want="analysis", path="kernel")


def _same_batch(a: BatchAnalysis, b: BatchAnalysis) -> None:
    for name in COUNTS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    for name in ("smallest_kept", "largest_dropped"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=1e-7, atol=1e-13, err_msg=name)
    np.testing.assert_allclose(a.closure_error, b.closure_error, atol=1e-13)


@pytest.mark.parametrize("name", ["exechon", "3-rps", "3-upu", "gough-stewart", "cable-3r"])
def test_every_path_against_the_reference_on_library_models(name: str) -> None:
    m = load_mechanism(name)
    rng = np.random.default_rng(5)
    q0 = np.zeros((12, m.nq))
    q0[:, m.actuated_indices] = 0.05 * rng.standard_normal((12, m.actuated_indices.size))
    closed = m.close(q0) if m.topology != "serial" else None
    qs = np.concatenate([np.zeros((1, m.nq)), closed.q[closed.converged] if closed is not None else q0])
    _same_batch(_analyze_batch(m, qs, "cofactor", TOL, "spatial", True, False, path="batch"),
                _analyze_batch(m, qs, "cofactor", TOL, "spatial", True, False, path="reference"))
    if kernel_available():
        for q in qs[:4]:
            one = _analyze_one(m, q[None], "svd", TOL, "spatial", path="kernel")
            ref = _analyze_one(m, q[None], "svd", TOL, "spatial", path="reference")
            assert (one.dof, one.motion_type, one.mobility, one.redundant_constraints) == (
                ref.dof, ref.motion_type, ref.mobility, ref.redundant_constraints)
            assert [leg.decision.rank for leg in one.legs] == [leg.decision.rank for leg in ref.legs]
            assert one.platform_twists.same_as(ref.platform_twists)


@settings(max_examples=60, deadline=None)
@given(models.random_parallel(), st.integers(0, 2**31 - 1))
def test_random_mechanisms_every_path_against_the_reference(m: Mechanism, seed: int) -> None:
    # the batch path at the reference configuration and at small random ones (open loops are analysed as
    # given: the paths must still agree), the kernel at the reference configuration (closed)
    rng = np.random.default_rng(seed)
    qs = np.concatenate([np.zeros((1, m.nq)), 0.1 * rng.standard_normal((4, m.nq))])
    for locked in (True, False):
        _same_batch(_analyze_batch(m, qs, "cofactor", TOL, "spatial", locked, False, path="batch"),
                    _analyze_batch(m, qs, "cofactor", TOL, "spatial", locked, False, path="reference"))
    if kernel_available():
        q = np.zeros((1, m.nq))
        one = _analyze_one(m, q, "svd", TOL, "spatial", path="kernel")
        ref = _analyze_one(m, q, "svd", TOL, "spatial", path="reference")
        assert (one.dof, one.motion_type, one.mobility, one.idle_dof) == (
            ref.dof, ref.motion_type, ref.mobility, ref.idle_dof)
        assert [leg.decision.rank for leg in one.legs] == [leg.decision.rank for leg in ref.legs]
        assert one.actuation.locked_dof == ref.actuation.locked_dof
