"""Product of exponentials and loop closure, against hand formulas and closed-form solutions.

- 2R planar arm: end point (l1 cos q1 + l2 cos(q1+q2), l1 sin q1 + l2 sin(q1+q2)) (any robotics text).
- Four-bar: Freudenstein's equation (Freudenstein 1955; closed form as in Norton, Design of Machinery §4.5).
- Bennett linkage: its joint-angle relation (Bennett 1903; Baker 1979) holds along the motion.
"""

from __future__ import annotations

import math

import mechanism_models as models
import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from storm_core import Joint, Mechanism, analyze, analyze_batch, library_names
from storm_core.library import load_mechanism
from storm_core.mechanism._poses import exp_twists, rotation_log

pytestmark = pytest.mark.numerics

Z = np.array([0.0, 0.0, 1.0])


def _hat(xi: np.ndarray) -> np.ndarray:
    w, v = xi[:3], xi[3:]
    out = np.zeros((4, 4))
    out[:3, :3] = [[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]
    out[:3, 3] = v
    return out


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(["R", "P", "H"]), st.floats(-4, 4), st.lists(st.floats(-2, 2), min_size=6, max_size=6))
def test_exp_twists_equals_matrix_exponential(kind: str, theta: float, raw: list[float]) -> None:
    point, axis = np.array(raw[:3]), np.array(raw[3:]) + [0.0, 0.0, 3.0]  # non-zero axis
    joint = Joint.from_spec(kind, point=point, axis=axis, pitch=0.3 if kind == "H" else 0.0)
    xi = joint.screws()[0]
    expected = scipy.linalg.expm(_hat(xi) * theta)
    np.testing.assert_allclose(exp_twists(xi[None], np.array([theta]))[0], expected, atol=1e-10)


def test_planar_2r_end_point_matches_hand_formula() -> None:
    l1, l2 = 1.0, 0.8
    m = models.planar_2r(l1, l2)
    q = np.array([[0.3, -1.1], [1.2, 0.4], [-2.0, 2.5]])
    g = m.end_displacement(q)
    tip = np.einsum("nij,j->ni", g[:, :3, :3], [l1 + l2, 0, 0]) + g[:, :3, 3]
    expected = np.stack(
        [
            l1 * np.cos(q[:, 0]) + l2 * np.cos(q.sum(1)),
            l1 * np.sin(q[:, 0]) + l2 * np.sin(q.sum(1)),
            np.zeros(3),
        ],
        axis=1,
    )
    np.testing.assert_allclose(tip, expected, atol=1e-12)


def test_joint_screws_follow_the_product_of_exponentials() -> None:
    # 2R: the elbow axis is carried by the shoulder: ξ2(q) passes through (l1 cos q1, l1 sin q1, 0)
    m = models.planar_2r(1.0, 0.8)
    s = m.joint_screws([0.7, 0.2])
    np.testing.assert_allclose(s[0], [0, 0, 1, 0, 0, 0])
    p = np.array([math.cos(0.7), math.sin(0.7), 0.0])
    np.testing.assert_allclose(s[1], np.concatenate([Z, np.cross(p, Z)]), atol=1e-12)


def test_batched_kinematics_equals_one_at_a_time() -> None:
    m = models.arm_6r()
    rng = np.random.default_rng(3)
    q = rng.uniform(-2, 2, (7, 6))
    batch = m.link_displacements(q)
    assert batch.shape == (7, 7, 4, 4)
    for i in range(7):
        np.testing.assert_allclose(batch[i], m.link_displacements(q[i]), atol=1e-14)
    q3 = q.reshape(7, 1, 6)
    assert m.end_displacement(q3).shape == (7, 1, 4, 4)


def test_reference_configuration_is_closed_and_q_shape_is_checked() -> None:
    for m in (models.four_bar(), models.three_rps(), models.delta(), models.exechon()):
        assert m.closure_error() == 0.0
    with pytest.raises(ValueError, match=r"q: expected shape \(\.\.\., 4\)"):
        models.four_bar().closure_residual([0.0, 0.0])


def _freudenstein(a: float, b: float, c: float, d: float, theta2: float, branch: int) -> tuple[float, float]:
    """Rocker angle θ4 and coupler angle θ3 of a four-bar with ground d along x (Norton eqs. 4.10, 4.13)."""
    k1, k2, k3 = d / a, d / c, (a * a - b * b + c * c + d * d) / (2 * a * c)
    k4, k5 = d / b, (c * c - d * d - a * a - b * b) / (2 * a * b)
    aa = math.cos(theta2) - k1 - k2 * math.cos(theta2) + k3
    bb = -2 * math.sin(theta2)
    cc = k1 - (k2 + 1) * math.cos(theta2) + k3
    dd = math.cos(theta2) - k1 + k4 * math.cos(theta2) + k5
    ee = -2 * math.sin(theta2)
    ff = k1 + (k4 - 1) * math.cos(theta2) + k5
    t4 = 2 * math.atan2(-bb + branch * math.sqrt(bb * bb - 4 * aa * cc), 2 * aa)
    t3 = 2 * math.atan2(-ee + branch * math.sqrt(ee * ee - 4 * dd * ff), 2 * dd)
    return t4, t3


def _wrap(x: float) -> float:
    return (x + math.pi) % (2 * math.pi) - math.pi


def test_four_bar_loop_closes_and_coupler_matches_freudenstein() -> None:
    # O2 = (0,0), A = (1,2), B = (4,2.5), O4 = (3.5,0): a = √5, b = √9.25, c = √6.5, d = 3.5
    m = models.four_bar()
    a, b, c, d = math.sqrt(5), math.sqrt(9.25), math.sqrt(6.5), 3.5
    theta2_0 = math.atan2(2, 1)
    coupler_0 = math.atan2(0.5, 3.0)
    rocker_0 = math.atan2(2.5, 0.5)
    # the assembly branch of the reference configuration
    branch = next(
        s for s in (1, -1) if abs(_wrap(_freudenstein(a, b, c, d, theta2_0, s)[0] - rocker_0)) < 1e-9
    )
    assert abs(_wrap(_freudenstein(a, b, c, d, theta2_0, branch)[1] - coupler_0)) < 1e-9
    q = m.configuration()
    for crank in np.linspace(0.05, 0.6, 6):
        q = q.copy()
        q[m.index("crank")] = crank
        res = m.close(q)
        assert bool(res.converged)
        q = res.q
        assert crank == q[m.index("crank")]  # the actuated coordinate is held
        g = m.step_displacements(q)
        ends = [g[plan.end] for plan in m.leg_plans]
        np.testing.assert_allclose(ends[0], ends[1], atol=1e-9)  # leg end poses agree
        rocker, coupler = _freudenstein(a, b, c, d, theta2_0 + crank, branch)
        link2 = m.link_displacements(q)[m.link_names.index("link2")]
        assert abs(_wrap(math.atan2(link2[1, 0], link2[0, 0]) - (coupler - coupler_0))) < 1e-9
        link3 = m.link_displacements(q)[m.link_names.index("link3")]
        assert abs(_wrap(math.atan2(link3[1, 0], link3[0, 0]) - (rocker - rocker_0))) < 1e-9
        # relative rotations of a planar loop add up to zero
        assert abs(_wrap(float(q.sum()))) < 1e-9


def test_batched_closure_equals_one_at_a_time() -> None:
    m = models.three_rps()
    rng = np.random.default_rng(7)
    q0 = np.zeros((6, m.nq))
    q0[:, m.actuated_indices] = 0.05 * rng.standard_normal((6, 3))
    batch = m.close(q0)
    assert batch.converged.all() and batch.q.shape == (6, m.nq)
    assert np.all(m.closure_error(batch.q) <= 1e-12)
    for i in range(6):
        one = m.close(q0[i])
        np.testing.assert_allclose(one.q, batch.q[i], atol=1e-9)
    np.testing.assert_array_equal(batch.q[:, m.actuated_indices], q0[:, m.actuated_indices])


def test_bennett_stays_closed_and_mobile_along_its_motion() -> None:
    alpha, beta, a = math.radians(40), math.radians(70), 1.0
    m, _ = models.bennett(alpha, beta, a, math.radians(50))
    path = np.linspace(0.0, 0.5, 11)[1:, None]
    qs = m.follow(path)
    assert np.all(m.closure_error(qs) <= 1e-12)
    for q in qs:
        t1, t2, t3, t4 = models.bennett_angles(alpha, beta, math.radians(50) + q[0])
        base = models.bennett_angles(alpha, beta, math.radians(50))
        # J4 joins link 3 to the base: its coordinate is the base relative to link 3, as J1..J3
        np.testing.assert_allclose(
            [_wrap(v) for v in q],
            [_wrap(x - y) for x, y in zip((t1, t2, t3, t4), base, strict=True)],
            atol=1e-9,
        )
        assert analyze(m, q).dof == 1


def test_follow_rejects_unreachable_inputs() -> None:
    m = models.four_bar()
    # a crank turn of 2 rad puts A at √5 (cos 3.107, sin 3.107): |A − O4|² = 17.25 − 7√5 cos 3.107 ≈ 32.9
    # > (b + c)² = (√9.25 + √6.5)² ≈ 31.25 (non-Grashof linkage), so there is no assembly
    with pytest.raises(ValueError, match="loop closure failed at step 1"):
        m.follow(np.array([[0.1], [2.0]]))


def test_cable_attachments_move_with_their_links() -> None:
    m = models.planar_2r(1.0, 0.8, cables=True)
    q = np.array([0.4, -0.9])
    pts = m.attachment_points(q)
    c1, s1 = math.cos(0.4), math.sin(0.4)
    c12, s12 = math.cos(-0.5), math.sin(-0.5)
    np.testing.assert_allclose(pts[0], [0.5 * c1, 0.5 * s1, 0], atol=1e-12)
    np.testing.assert_allclose(pts[2], [c1 + 0.8 * c12, s1 + 0.8 * s12, 0], atol=1e-12)
    assert m.attachment_points(np.zeros((5, 2))).shape == (5, 4, 3)


def test_closure_jacobian_matches_finite_differences() -> None:
    m = models.three_rps()
    q = 0.3 * np.random.default_rng(1).standard_normal(m.nq)
    prog = m.program
    _, jac = prog.linearize(prog.poses(q))
    eps = 1e-6
    num = np.zeros_like(jac)
    for j in range(m.nq):
        dq = np.zeros(m.nq)
        dq[j] = eps
        num[..., j] = (prog.residual(prog.poses(q + dq)) - prog.residual(prog.poses(q - dq))) / (2 * eps)
    np.testing.assert_allclose(jac, num, atol=1e-8)


def test_close_with_nothing_fixed_projects_onto_the_loop() -> None:
    m = models.four_bar()
    q = np.array([0.1, 0.05, -0.2, 0.02])
    res = m.close(q, fixed=[])
    assert bool(res.converged)
    assert m.closure_error(res.q) <= 1e-12
    with pytest.raises(ValueError, match="fixed: coordinate indices must be in 0..3"):
        m.close(q, fixed=[7])


def test_serial_chain_has_nothing_to_close() -> None:
    m = Mechanism.serial([Joint.revolute([0, 0, 0], Z)])
    res = m.close(np.array([0.3]))
    assert bool(res.converged) and res.iterations == 0


@pytest.mark.parametrize("build", [models.three_rps, models.delta, models.exechon, models.bennett])
def test_column_layout_kinematics_equals_row_layout(build: object) -> None:
    built = build()  # type: ignore[operator]
    m = built[0] if isinstance(built, tuple) else built
    prog = m.program
    q = 0.4 * np.random.default_rng(2).standard_normal((9, m.nq))
    rows, cols = prog.poses(q), prog.poses_by_columns(q)
    np.testing.assert_allclose(cols.rot.transpose(3, 2, 0, 1), rows.rot, atol=1e-13)
    np.testing.assert_allclose(cols.pos.transpose(2, 1, 0), rows.pos, atol=1e-13)
    np.testing.assert_allclose(prog.screws_by_columns(cols), prog.screws_at(rows), atol=1e-13)
    np.testing.assert_allclose(prog.residual_by_columns(cols), prog.residual(rows), atol=1e-13)


@pytest.mark.parametrize(
    "build", [models.three_rps, models.delta, models.exechon, models.bennett, models.four_bar, models.arm_6r]
)
def test_lean_paths_equal_the_row_layout(build: object) -> None:
    # Program.single (one configuration) against poses / screws_at / joint_points / residual, at random
    # (not closed) configurations
    built = build()  # type: ignore[operator]
    m = built[0] if isinstance(built, tuple) else built
    prog = m.program
    q = 0.4 * np.random.default_rng(7).standard_normal((6, m.nq))
    rows = prog.poses(q)
    screws, err = prog.screws_at(rows), np.max(np.abs(prog.residual(rows)), axis=(1, 2), initial=0.0)
    for i in range(q.shape[0]):
        one, points, e = prog.single(q[i])
        np.testing.assert_allclose(one, screws[i], atol=1e-13)
        np.testing.assert_allclose(points, prog.joint_points(rows)[i], atol=1e-13)
        assert e == pytest.approx(err[i], abs=1e-13)
    if prog.closures.shape[0]:
        assert err.min() > 1e-3  # random values do not close the loops: the residual is really compared


@pytest.mark.parametrize("name", library_names())
def test_poses_of_one_configuration_equal_the_batched_path(name: str) -> None:
    # one configuration takes the lean product of exponentials (Program.lean); a batch of two the level
    # by level one: the same poses to rounding, whatever the shape of q
    m = load_mechanism(name)
    prog = m.program
    rng = np.random.default_rng(4)
    q = 0.3 * rng.standard_normal(m.nq)
    batch = prog.poses(np.stack([q, -q]))
    for one in (prog.poses(q), prog.poses(q[None])):
        assert one.rot.shape[-3:] == (prog.n_steps + 1, 3, 3)
        np.testing.assert_allclose(one.rot.reshape(-1, 3, 3), batch.rot[0], rtol=0, atol=1e-12)
        np.testing.assert_allclose(one.pos.reshape(-1, 3), batch.pos[0], rtol=0, atol=1e-12)
    assert prog.poses(q).rot.shape == batch.rot.shape[1:]
    assert prog.poses(q[None]).rot.shape == (1, *batch.rot.shape[1:])


def test_joint_reference_screws_are_copies() -> None:
    j = Joint.revolute([1.0, 0.0, 0.0], [0.0, 0.0, 1.0])
    s = j.reference_screws()
    s[:] = 0.0  # the caller's copy; the joint keeps its screws (computed once)
    np.testing.assert_allclose(j.reference_screws(), [[0, 0, 1, 0, -1, 0]])


def _turn(axis: list[float], angle: float) -> np.ndarray:
    """Rodrigues: the rotation by ``angle`` about the unit ``axis``."""
    u = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def test_rotation_log_of_half_turns_is_pi_about_the_axis() -> None:
    # diag(1, -1, -1) is the half turn about x; diag(-1, -1, 1) about z; [[0,1,0],[1,0,0],[0,0,-1]] about
    # (1, 1, 0)/√2 (R = 2 u uᵀ − I). The sign of a half turn's axis is free (u and −u: the same rotation).
    for rot, axis in ((np.diag([1.0, -1.0, -1.0]), [1, 0, 0]), (np.diag([-1.0, -1.0, 1.0]), [0, 0, 1]),
                      (np.array([[0.0, 1, 0], [1, 0, 0], [0, 0, -1]]), [1, 1, 0])):
        log = rotation_log(rot)
        u = np.asarray(axis, float) / np.linalg.norm(axis)
        assert np.linalg.norm(log) == pytest.approx(math.pi, abs=1e-12)
        assert abs(log @ u) == pytest.approx(math.pi, abs=1e-12)


@pytest.mark.parametrize("angle", [math.pi - 1e-7, math.pi - 1e-3, 3.0, 2.0, 1.0, 0.5, 1e-5])
def test_rotation_log_near_a_half_turn_and_below(angle: float) -> None:
    axis = [2.0, 3.0, 6.0]  # |(2, 3, 6)| = 7
    want = angle * np.array(axis) / 7.0
    np.testing.assert_allclose(rotation_log(_turn(axis, angle)), want, rtol=0, atol=1e-9)
    # batched, mixed with a half turn and the identity
    batch = np.stack([_turn(axis, angle), np.diag([1.0, -1.0, -1.0]), np.eye(3)])
    out = rotation_log(batch)
    np.testing.assert_allclose(out[0], want, rtol=0, atol=1e-9)
    assert abs(out[1, 0]) == pytest.approx(math.pi, abs=1e-12)
    np.testing.assert_array_equal(out[2], np.zeros(3))


def test_a_loop_opened_by_a_half_turn_is_not_closed() -> None:
    # The four-bar with its crank turned by π and the other joints held: the two sides of the loop differ
    # by a half turn about z at the coupler, so the closure residual's rotation part is [0, 0, ±π] and the
    # largest residual entry at least π, on every path (one configuration, lean; many, by columns).
    m = load_mechanism("four-bar")
    for angle in (math.pi, math.pi - 1e-6):
        q = np.zeros(m.nq)
        q[m.index("crank")] = angle
        turn = m.closure_residual(q)[:3]
        np.testing.assert_allclose(np.abs(turn), [0.0, 0.0, angle], rtol=0, atol=1e-9)
        err = float(m.closure_error(q))
        assert err >= angle - 1e-9
        prog = m.program
        assert prog.lean(q)[2] == pytest.approx(err, abs=1e-9)
        assert float(analyze_batch(m, q[None]).closure_error[0]) == pytest.approx(err, abs=1e-9)  # in C
        assert not m.is_closed(q)
