"""Mechanisms of hundreds of legs (issue 10): the kinematics and the analysis grow with the number of legs,
not with its square (1000 legs asked for 536 GiB through a dense (2, closures, steps, coordinates) map).

The answers are derived by hand: n UPS legs (U 2 + P 1 + S 3 = 6 freedoms, a 6-system of twists each,
no constraint) leave the platform 6 DOF (3T3R), no redundant constraint, mobility 6, CGK
6 (2n + 2 - 1 - 3n) + 6n = 6; n Delta legs (a 4-system of twists each: its two couples normal to its
hip axis) leave 3T, with 2n - 3 redundant constraints.
"""

from __future__ import annotations

import math
import time
import tracemalloc

import numpy as np
import pytest

import storm_core as sc
from storm_core.analysis._single import kernel_available
from storm_core.mechanism import _closure

Z = np.array([0.0, 0.0, 1.0])


def n_ups(n: int) -> sc.Mechanism:
    """n UPS legs: U at radius 1 on the base (axes: the tangent, then z), P along the leg (actuated), S at
    radius 0.5 on the platform 1 above, turned 0.3 rad from the base point."""
    legs = []
    for k in range(n):
        t = 2 * math.pi * k / n
        b = np.array([math.cos(t), math.sin(t), 0.0])
        p = 0.5 * np.array([math.cos(t + 0.3), math.sin(t + 0.3), 0.0]) + Z
        legs.append([sc.Joint.universal(b, [-math.sin(t), math.cos(t), 0.0], Z),
                     sc.Joint.prismatic(b, p - b, actuated=True), sc.Joint.spherical(p)])
    return sc.Mechanism.parallel(legs, name=f"{n}-UPS")


def n_delta(n: int) -> sc.Mechanism:
    """Clavel's Delta with n legs (the library geometry: base radius 0.2, platform 0.05, arms 0.25 at 30°
    below the horizontal, forearm parallelograms 0.5 long, rods 0.06 apart), hips at angles 2π k / n."""
    rb, rp, la, lb, c, alpha = 0.2, 0.05, 0.25, 0.5, 0.06, math.pi / 6
    reach = rb - rp + la * math.cos(alpha)
    h = la * math.sin(alpha) + math.sqrt(lb * lb - reach * reach)
    legs = []
    for k in range(n):
        t = 2 * math.pi * k / n
        r, u = np.array([math.cos(t), math.sin(t), 0.0]), np.array([-math.sin(t), math.cos(t), 0.0])
        a = rb * r
        e = a + la * (math.cos(alpha) * r - math.sin(alpha) * Z)
        f = rp * r - h * Z
        w = (f - e) / np.linalg.norm(f - e)
        nrm = np.cross(u, w) / np.linalg.norm(np.cross(u, w))
        pa = sc.SubLoop.of([sc.Joint.revolute(e - 0.5 * c * u, nrm), sc.Joint.revolute(f - 0.5 * c * u, nrm)],
                           [sc.Joint.revolute(e + 0.5 * c * u, nrm), sc.Joint.revolute(f + 0.5 * c * u, nrm)])
        legs.append([sc.Joint.revolute(a, u, actuated=True), sc.Joint.revolute(e, u), pa,
                     sc.Joint.revolute(f, u)])
    return sc.Mechanism.parallel(legs, name=f"{n}-delta")


def _program_bytes(m: sc.Mechanism) -> int:
    prog = m.program
    return sum(v.nbytes for v in vars(prog).values() if isinstance(v, np.ndarray))


def test_200_ups_legs_compile_to_arrays_that_grow_with_the_legs() -> None:
    small, big = n_ups(20), n_ups(200)
    # each closure (leg i against leg 1) has its 6 + 6 steps on the two paths, nothing else
    assert big.program.closures.shape == (199, 2)
    assert big.program.closure_terms.shape == (12 * 199, 3)
    # ten times the legs: about ten times the memory (a dense map would be a hundred times)
    assert _program_bytes(big) < 12 * _program_bytes(small)
    assert _program_bytes(big) < 2_000_000


def test_200_ups_legs_analyse_to_the_hand_derived_answer() -> None:
    m = n_ups(200)
    start = time.perf_counter()
    a = sc.analyze(m)
    elapsed = time.perf_counter() - start
    assert (a.dof, a.motion_type, a.redundant_constraints, a.mobility, a.cgk) == (6, "3T3R", 0, 6, 6)
    assert all(leg.decision.rank == 6 for leg in a.legs)
    assert elapsed < 5.0  # generous (about 0.03 s): minutes before
    b = sc.analyze_batch(m, np.zeros((3, m.nq)))
    assert b.dof.tolist() == [6, 6, 6] and b.motion_types == ["3T3R"] * 3
    assert sc.analyze_batch(m, np.zeros((2, m.nq)), method="svd").dof.tolist() == [6, 6]


def test_200_ups_legs_close_by_the_sparse_steps() -> None:
    m = n_ups(200)
    assert m.nq - m.actuated_indices.size > _closure.DENSE_CLOSURE  # the sparse route
    rng = np.random.default_rng(4)
    q0 = 1e-3 * rng.standard_normal((2, m.nq))
    q0[:, m.actuated_indices] = 0.0
    res = m.close(q0, tol=1e-10, max_iter=30)  # 200 legs, lengths held: over-determined, solved back
    assert res.converged.all() and res.iterations <= 10
    np.testing.assert_array_equal(res.q[:, m.actuated_indices], 0.0)  # the actuated ones held
    assert sc.analyze_batch(m, res.q).dof.tolist() == [6, 6]


def test_sparse_and_dense_closure_steps_agree(monkeypatch: pytest.MonkeyPatch) -> None:
    m = n_ups(24)  # 120 free coordinates: sparse by default
    rng = np.random.default_rng(5)
    q0 = 1e-2 * rng.standard_normal((3, m.nq))
    sparse = m.close(q0, fixed=[], tol=1e-13, max_iter=40)
    monkeypatch.setattr(_closure, "DENSE_CLOSURE", 10_000)
    dense = m.close(q0, fixed=[], tol=1e-13, max_iter=40)
    assert sparse.converged.all() and dense.converged.all()
    assert sparse.iterations == dense.iterations
    np.testing.assert_allclose(sparse.q, dense.q, rtol=0, atol=1e-9)


def test_the_dense_jacobian_is_the_sum_of_its_terms() -> None:
    m = n_ups(5)
    prog = m.program
    q = 0.05 * np.random.default_rng(6).standard_normal((2, m.nq))
    g = prog.poses(q)
    r, jac = prog.linearize(g)
    # finite differences of the residual, coordinate by coordinate
    h = 1e-6
    for j in (0, 7, m.nq - 1):
        dq = np.zeros(m.nq)
        dq[j] = h
        num = (prog.residual(prog.poses(q + dq)) - prog.residual(prog.poses(q - dq))) / (2 * h)
        np.testing.assert_allclose(jac[..., j], num, rtol=0, atol=1e-7)


@pytest.mark.parametrize("n", [3, 40])
def test_a_delta_of_n_legs_is_3t_with_2n_minus_3_redundant_constraints(n: int) -> None:
    m = n_delta(n)  # 40 legs: more than the compiled kernel's 32, the reference path with its sub-loops
    for method in ("svd", "cofactor"):
        a = sc.analyze(m, method=method)  # type: ignore[arg-type]
        assert (a.dof, a.motion_type, a.redundant_constraints) == (3, "3T", 2 * n - 3)
        assert all(leg.decision.rank == 4 for leg in a.legs)
    assert sc.analyze_batch(m, np.zeros((2, m.nq))).dof.tolist() == [3, 3]
    if n == 3:
        assert kernel_available() and sc.analyze(m).dof == sc.analyze(sc.library.LIBRARY.build("delta")).dof


@pytest.mark.mujoco
@pytest.mark.parametrize(("make", "n", "band"), [(n_ups, 3, "length"), (n_ups, 12, "length"),
                                                 (n_delta, 3, "angle"), (n_delta, 6, "angle")])
def test_servo_ranges_of_n_legs(make: object, n: int, band: str) -> None:
    """n UPS legs move the 6-DOF platform: with 3 legs, one leg's P moves with the other two held (3 DOF
    left), over the full band ±SERVO_BAND_LENGTH·size; with 12 (redundantly actuated) 11 held legs fix the
    platform, so no P can move and each servo gets the narrowest band, 1/64 of it. The Delta alike (3T):
    3 hips move over ±SERVO_BAND_ANGLE, 6 hips are redundant (1/64)."""
    from storm_sim import build_sim
    from storm_sim.model._mjcf import SERVO_BAND_ANGLE, SERVO_BAND_LENGTH

    sim = build_sim(make(n))  # type: ignore[operator]
    model = sim.model
    half = SERVO_BAND_LENGTH * float(model.stat.extent) if band == "length" else SERVO_BAND_ANGLE
    if n > 3:
        half /= 64
    assert model.nu == n
    width = np.diff(model.actuator_ctrlrange, axis=1).ravel()
    np.testing.assert_allclose(width, 2 * half, rtol=1e-5)  # the extent is written with 6 digits
    np.testing.assert_allclose(model.actuator_ctrlrange.mean(axis=1), sim.q0[sim.mechanism.actuated_indices],
                               atol=1e-12)


@pytest.mark.mujoco
def test_a_delta_of_300_legs_builds_and_analyses_in_memory_linear_in_the_legs() -> None:
    """``build_sim`` eliminates leg by leg: no array grows with the square of the legs. At 300 legs a dense
    closure Jacobian (12 n rows x 7 n coordinates, ~60 MB), the dense joint-space inertia ((7 n)², ~35 MB)
    or a square factor of the stacked legs' rows would each pass the bound of 100 kB per leg (the Python
    side of the build takes about 45 kB per leg; MuJoCo's own memory is not traced). By hand: every hip is
    redundant (2n - 3 redundant constraints), so each servo gets the narrowest band, and the closed loops
    leave the platform's 3 translations."""
    from storm_sim import build_sim
    from storm_sim.model._gains import _loop_motions
    from storm_sim.model._mjcf import SERVO_BAND_ANGLE

    n = 300
    m = n_delta(n)
    a = sc.analyze(m)
    assert (a.dof, a.motion_type, a.redundant_constraints) == (3, "3T", 2 * n - 3)
    tracemalloc.start()
    try:
        sim = build_sim(m)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 100_000 * n, f"build_sim of {n} legs peaked at {peak / 1e6:.1f} MB of Python memory"
    model = sim.model
    assert model.nu == n
    np.testing.assert_allclose(np.diff(model.actuator_ctrlrange, axis=1).ravel(), 2 * SERVO_BAND_ANGLE / 64,
                               rtol=1e-9)
    loops, _ = _loop_motions(model, sim.make_data())
    assert loops.shape == (model.nv, 3)
