"""The batch path (storm_core.analysis._fast: the compiled kernel's batch, Algorithm 1 in C one configuration
after another; the default of analyze_batch) against the reference path.

The reference is storm_core.analysis._run._run with method "cofactor" (every system computed, world rows
restored and re-normalized, one kernel call per system) and, for the orders, method "svd". The fast path
must take the same decisions (orders, rotations, idle freedoms, locked and end-effector orders) on random
closed configurations, at exact singularities (3-UPU with equal radii: DOF 5) and next to them (a radius
1e-7 off: DOF 3 with a margin ~1e-7 flagged near-singular), with the margins of the same kernel.
"""

from __future__ import annotations

import mechanism_models as models
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from storm_core import Mechanism, analyze_batch
from storm_core.analysis._fast import fast_batch
from storm_core.analysis._run import _run
from storm_core.library import load_mechanism
from storm_core.screws._kernels import cofactor_columns

pytestmark = pytest.mark.numerics

BUILDERS = {
    "3-RPS": models.three_rps,
    "Exechon": models.exechon,
    "Exechon without wrist": lambda: load_mechanism("exechon", wrist=False),
    "four-bar": models.four_bar,
    "6R": models.arm_6r,
    "3-UPU": models.three_upu,
    "3-UPU equal radii": lambda: models.three_upu(1.0, 1.0, 1.0),
    "3-UPU near equal radii": lambda: models.three_upu(1.0, 1.0 + 1e-7, 1.0),
    "3-RRR spherical": models.three_rrr_spherical,
    "2R": models.planar_2r,
    "Sarrus": models.sarrus,
    "Bennett": lambda: models.bennett()[0],
}


def _configurations(m: Mechanism, n: int, scale: float, seed: int) -> np.ndarray:
    """The reference configuration, then ``n`` random closed ones (actuated values ``scale`` N(0, 1))."""
    rng = np.random.default_rng(seed)
    q0 = np.zeros((n, m.nq))
    q0[:, m.actuated_indices] = scale * rng.standard_normal((n, m.actuated_indices.size))
    closed = m.close(q0)
    return np.concatenate([np.zeros((1, m.nq)), closed.q[closed.converged]])


def _assert_same(m: Mechanism, qs: np.ndarray, locked: bool = True, svd: bool = True) -> None:
    """Fast = reference cofactor path; and (``svd``: no decision near the tolerance) = the svd path."""
    ref = _run(m, qs, "cofactor", 1e-9, points=False, locked=locked, rows=False)
    by_svd = _run(m, qs, "svd", 1e-9, points=False, locked=locked, rows=False)
    fast = fast_batch(m, qs, 1e-9, locked)
    assert fast is not None
    for name in ("plat_con_order", "rotations", "leg_order", "leg_idle", "ee_order", "locked_order"):
        np.testing.assert_array_equal(getattr(fast, name), getattr(ref, name), err_msg=name)
        if svd:
            np.testing.assert_array_equal(getattr(fast, name), getattr(by_svd, name), err_msg=f"{name} (svd)")
    for name in ("plat_kept", "plat_dropped", "leg_kept", "leg_dropped"):
        a, b = getattr(fast, name), getattr(ref, name)
        np.testing.assert_allclose(a, b, rtol=1e-7, atol=1e-13, err_msg=name)
    np.testing.assert_allclose(fast.closure, ref.closure, atol=1e-14)


@pytest.mark.parametrize("name", list(BUILDERS))
def test_fast_batch_takes_the_reference_decisions(name: str) -> None:
    m = BUILDERS[name]()
    qs = _configurations(m, 40, 0.05, 3)
    # 1e-7 off the singularity the locked systems' margins are ~1e-7: the two methods' decisions on
    # the locked order may differ there (each is right by its own margin), the cofactor ones must not
    generic = name != "3-UPU near equal radii"
    _assert_same(m, qs, svd=generic)
    _assert_same(m, qs, locked=False, svd=generic)


@pytest.mark.parametrize("name", ["3-RPS", "Exechon", "four-bar", "3-UPU", "3-RRR spherical", "Sarrus"])
def test_fast_batch_takes_the_reference_decisions_3_km_away(name: str) -> None:
    # both compute about the program's origin near the mechanism, not the world origin
    m = models.moved(BUILDERS[name](), Rotation.random(random_state=3).as_matrix(), [2400.0, 1800.0, -600.0])
    _assert_same(m, _configurations(m, 10, 0.05, 4))


def test_fast_batch_at_and_next_to_the_3upu_singularity() -> None:
    # equal radii: at q = 0 the three couples are all along z (Zlatanov, Bonev & Gosselin 2002): DOF 5
    sing = models.three_upu(1.0, 1.0, 1.0)
    batch = analyze_batch(sing, np.zeros((3, sing.nq)))
    np.testing.assert_array_equal(batch.dof, [5, 5, 5])
    assert batch.largest_dropped.max() < 1e-12  # exactly dependent: nothing near the tolerance
    # 1e-7 off: the couples tilt by ~1e-7, order 3 kept by a margin of order 1e-7: flagged near-singular
    near = models.three_upu(1.0, 1.0 + 1e-7, 1.0)
    batch = analyze_batch(near, np.zeros((2, near.nq)))
    np.testing.assert_array_equal(batch.dof, [3, 3])
    assert batch.near_singular.all()
    assert 1e-9 < batch.smallest_kept.max() < 1e-6
    ref = _run(near, np.zeros((2, near.nq)), "cofactor", 1e-9, points=False, locked=True, rows=False)
    np.testing.assert_allclose(batch.smallest_kept, ref.plat_kept, rtol=1e-6)


def test_mixed_batches_split_by_structure() -> None:
    # singular and regular configurations in one block: the kernel splits the spans by grade
    m = models.three_upu(1.0, 1.0, 1.0)
    qs = np.concatenate([np.zeros((2, m.nq)), _configurations(m, 10, 1e-2, 11)[1:], np.zeros((1, m.nq))])
    _assert_same(m, qs)
    assert set(analyze_batch(m, qs).dof.tolist()) == {3, 5}


def test_batch_falls_back_for_sub_loops() -> None:
    m = models.delta()
    qs = _configurations(m, 5, 0.05, 2)
    assert fast_batch(m, qs, 1e-9, True) is None
    np.testing.assert_array_equal(analyze_batch(m, qs).dof, 3)


def test_batch_blocks_give_the_same_results(monkeypatch: pytest.MonkeyPatch) -> None:
    import storm_core.analysis._engine as engine

    m = models.exechon()
    qs = _configurations(m, 30, 0.05, 4)
    whole = analyze_batch(m, qs)
    monkeypatch.setattr(engine, "BATCH_CHUNK", 7)
    parts = analyze_batch(m, qs)
    np.testing.assert_array_equal(whole.dof, parts.dof)
    np.testing.assert_array_equal(whole.idle_dof, parts.idle_dof)
    np.testing.assert_array_equal(whole.locked_dof, parts.locked_dof)
    np.testing.assert_allclose(whole.smallest_kept, parts.smallest_kept, rtol=1e-12)


# ---- kernel pieces ----------------------------------------------------------------------------
def _random_systems(k: int, rank: int, n: int, seed: int) -> np.ndarray:
    """``(k, 6, n)`` unit rows spanning ``rank`` dimensions (by columns)."""
    rng = np.random.default_rng(seed)
    if rank:
        rows = rng.standard_normal((n, k, rank)) @ rng.standard_normal((n, rank, 6))
    else:
        rows = np.zeros((n, k, 6))
    norm = np.linalg.norm(rows, axis=2, keepdims=True)
    rows = rows / np.where(norm > 0, norm, 1.0)
    return np.ascontiguousarray(rows.transpose(1, 2, 0))


@pytest.mark.parametrize("grade", [1, 2, 3, 4])
def test_null_vectors_of_two_structures_are_reciprocal(grade: int) -> None:
    b = np.concatenate([_random_systems(grade, grade, 8, 1), _random_systems(grade, grade, 8, 2)], axis=2)
    groups = cofactor_columns(b, 1e-9)[0]
    (group,) = groups
    assert group.grade == grade
    # the null vectors are reciprocal: B y = 0 for every system
    for i in range(16):
        assert np.abs(b[:, :, i] @ group.null[:, :, i].T).max() < 1e-12
