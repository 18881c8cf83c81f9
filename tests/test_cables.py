"""Cable-driven open chains: cable wrenches, structure matrix, force closure, tension distribution.

Hand-checked planar chains after STORM section III-D / Fig. 9 and Mustafa & Agrawal, IEEE T-RO 28(1),
2012 (force closure of an n-DOF chain: m ≥ n + 1 cables, rank A = n, a strictly positive null vector
of A). Planar moment arms by hand: the torque about joint j (axis z through c_j) of a unit force u
through p is ((p − c_j) × u) · z = (p − c_j)_x u_y − (p − c_j)_y u_x.

Cable directions use 3-4-5 triangles so that every entry is a short decimal.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy.optimize import linprog

from storm_core import (
    Screw,
    ScrewSystem,
    Wrench,
    batch_force_closure,
    force_closure,
    structure_matrix,
    tensions_for_torque,
    tensions_for_wrench,
)
from storm_core.cables import cable_wrench, torques_for_wrench

pytestmark = pytest.mark.numerics

Z = (0.0, 0.0, 1.0)

# ---- the planar 2R chain of Fig. 9(c): joints at (0,0,0) and (1,0,0) about z, links of length 1 ----
JOINTS_2R = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
# links numbered from the base (link 0), link k moved by joint k (the storm_core.cables convention);
# τ1, τ2 the torques about joints 1 and 2 (rows 0 and 1 of A). cable: (attachment, anchor, link)
#  0: link 1 at (0.5, 0), anchor (0.2, 0.4):  d = (-0.3, 0.4), |d| = 0.5, u = (-0.6, 0.8)
#     τ1 = 0.5·0.8 = 0.4
#  1: link 1 at (0.8, 0), anchor (0.8, -1):   u = (0, -1);  τ1 = 0.8·(-1) = -0.8
#  2: link 2 at (2, 0),   anchor (1.4, 0.8):  d = (-0.6, 0.8), |d| = 1, u = (-0.6, 0.8)
#     τ1 = 2·0.8 = 1.6,  τ2 = 1·0.8 = 0.8
#  3: link 2 at (1.5, 0), anchor (1.8, -0.4): d = (0.3, -0.4), |d| = 0.5, u = (0.6, -0.8)
#     τ1 = 1.5·(-0.8) = -1.2,  τ2 = 0.5·(-0.8) = -0.4
ATTACH_2R = np.array([[0.5, 0, 0], [0.8, 0, 0], [2.0, 0, 0], [1.5, 0, 0]])
ANCHOR_2R = np.array([[0.2, 0.4, 0], [0.8, -1.0, 0], [1.4, 0.8, 0], [1.8, -0.4, 0]])
LINKS_2R = np.array([1, 1, 2, 2])
A_2R_HAND = np.array([[0.4, -0.8, 1.6, -1.2], [0.0, 0.0, 0.8, -0.4]])


def twists_2r() -> Screw:
    return Screw.revolute(JOINTS_2R, Z)


def a_2r(
    attach: np.ndarray = ATTACH_2R, anchor: np.ndarray = ANCHOR_2R, links: np.ndarray = LINKS_2R
) -> np.ndarray:
    return structure_matrix(twists_2r(), cable_wrench(anchor, attach), links)


# ---- cable wrench ----------------------------------------------------------------------------------
def test_cable_wrench_is_unit_force_toward_anchor_through_attachment() -> None:
    w = cable_wrench([0.2, 0.4, 0.0], [0.5, 0.0, 0.0])
    assert isinstance(w, Wrench)
    # u = (-0.6, 0.8, 0); moment about the origin p × u = (0.5, 0, 0) × (-0.6, 0.8, 0) = (0, 0, 0.4)
    np.testing.assert_allclose(w.coords, [-0.6, 0.8, 0.0, 0.0, 0.0, 0.4], atol=1e-15)
    assert w.pitch == pytest.approx(0.0, abs=1e-15)
    # the wrench's axis passes through both end points
    assert np.linalg.norm(np.cross([0.5, 0, 0], w.coords[:3]) - w.coords[3:]) < 1e-15
    assert np.linalg.norm(np.cross([0.2, 0.4, 0], w.coords[:3]) - w.coords[3:]) < 1e-15


def test_cable_wrench_batches_and_broadcasts() -> None:
    w = cable_wrench(ANCHOR_2R, ATTACH_2R)
    assert w.coords.shape == (4, 6)
    np.testing.assert_allclose(w.coords[:, :2], [[-0.6, 0.8], [0, -1], [-0.6, 0.8], [0.6, -0.8]], atol=1e-15)
    one_anchor = cable_wrench([0.0, 5.0, 0.0], ATTACH_2R)  # (3,) with (4, 3)
    assert one_anchor.coords.shape == (4, 6)


def test_zero_length_cable_is_rejected() -> None:
    with pytest.raises(ValueError, match=r"^anchor: zero-length cable at index \(1,\)"):
        cable_wrench([[0, 1, 0], [1, 0, 0]], [[0, 0, 0], [1, 0, 0]])
    with pytest.raises(ValueError, match="^anchor: zero-length"):
        cable_wrench([1, 2, 3], [1, 2, 3])


# ---- structure matrix ------------------------------------------------------------------------------
def test_structure_matrix_2r_hand_entries() -> None:
    a = a_2r()
    np.testing.assert_allclose(a, A_2R_HAND, atol=1e-15)
    # the same entries from the planar moment-arm formula, evaluated here independently
    u = (ANCHOR_2R - ATTACH_2R) / np.linalg.norm(ANCHOR_2R - ATTACH_2R, axis=1)[:, None]
    for j in range(2):
        r = ATTACH_2R - JOINTS_2R[j]
        arm = r[:, 0] * u[:, 1] - r[:, 1] * u[:, 0]
        np.testing.assert_allclose(a[j], np.where(LINKS_2R >= j + 1, arm, 0.0), atol=1e-15)  # joint j + 1


def test_structure_matrix_link_to_link_cable() -> None:
    # cable 2 re-anchored on link 1 (anchor point (1.4, 0.8) fixed to link 1): it pulls link 2 with w
    # and link 1 with -w, so only joint 2 feels it: column (0, 0.8).
    a = structure_matrix(
        twists_2r(), cable_wrench(ANCHOR_2R, ATTACH_2R), LINKS_2R, anchor_links=[0, 0, 1, 0]
    )
    np.testing.assert_allclose(a[:, 2], [0.0, 0.8], atol=1e-15)
    np.testing.assert_allclose(a[:, [0, 1, 3]], A_2R_HAND[:, [0, 1, 3]], atol=1e-15)


def test_structure_matrix_prismatic_joint_row_is_force_along_slide() -> None:
    # P joint along x, then R joint at (1, 0) about z; a cable on link 2 at (2, 0) pulling along
    # u = (0.6, 0.8)
    twists = np.stack([Screw.prismatic([1, 0, 0]).coords, Screw.revolute([1, 0, 0], Z).coords])
    a = structure_matrix(twists, cable_wrench([2.6, 0.8, 0.0], [2.0, 0.0, 0.0]), [2])
    # P row: u · x = 0.6; R row: ((2,0) − (1,0)) × (0.6, 0.8) = 0.8
    np.testing.assert_allclose(a[:, 0], [0.6, 0.8], atol=1e-15)


def test_cable_along_joint_axes_1_2_only_loads_joint_0_fig9b() -> None:
    """STORM III-D, Fig. 9(b): the reciprocal screw of joint 1 of a planar 3R passes through axes 2 and 3.

    A cable on the last link (link 3) whose line passes through the axes of joints 2 and 3 applies
    no torque about them, only about joint 1; its wrench lies in the system reciprocal to those twists.
    """
    q = np.radians([20.0, 50.0, -35.0])
    th = np.cumsum(q)
    c0 = np.zeros(3)
    c1 = c0 + [math.cos(th[0]), math.sin(th[0]), 0]
    c2 = c1 + [math.cos(th[1]), math.sin(th[1]), 0]
    twists = Screw.revolute(np.stack([c0, c1, c2]), Z)
    attach = c2 + 0.5 * (c2 - c1)  # a point of link 3's body on the line c1-c2
    anchor = c1 - 1.5 * (c2 - c1)  # a base point on the same line
    a = structure_matrix(twists, cable_wrench(anchor, attach), [3])
    assert abs(a[1, 0]) < 1e-14 and abs(a[2, 0]) < 1e-14
    # joint 1 torque by hand: unit force along (c1 - c2) through c1: (c1 × u) · z, u = -(cos th1, sin th1)
    u = -(c2 - c1)
    assert a[0, 0] == pytest.approx(c1[0] * u[1] - c1[1] * u[0], abs=1e-14)
    assert abs(a[0, 0]) > 0.1
    recip = ScrewSystem.from_screws(twists[1:]).reciprocal()
    assert recip.order == 4
    assert recip.contains(cable_wrench(anchor, attach).coords[None])


def test_structure_matrix_batches_over_configurations() -> None:
    # two configurations of the same cables: the 2R as given, and the 2R rotated by 90° about z
    rot = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    tw = np.stack([twists_2r().coords, Screw.revolute(JOINTS_2R @ rot.T, Z).coords])
    wr = np.stack(
        [cable_wrench(ANCHOR_2R, ATTACH_2R).coords, cable_wrench(ANCHOR_2R @ rot.T, ATTACH_2R @ rot.T).coords]
    )
    a = structure_matrix(tw, wr, LINKS_2R)
    assert a.shape == (2, 2, 4)
    np.testing.assert_allclose(a[0], A_2R_HAND, atol=1e-15)
    np.testing.assert_allclose(a[1], A_2R_HAND, atol=1e-14)  # a rigid rotation changes no moment arm


# ---- force closure ---------------------------------------------------------------------------------
def test_2r_four_cables_is_force_closed_fig9c() -> None:
    res = force_closure(a_2r())
    assert res.force_closed and res.reason is None
    assert res.enough_cables and res.full_rank and res.rank == 2 and res.positive
    assert (res.n_joints, res.n_cables) == (2, 4)
    # By hand: row 1 gives t3 = 2 t2; row 0 gives 0.4 t0 − 0.8 t1 + 1.6 t2 − 2.4 t2 = 0, t0 = 2 t1 + 2 t2.
    # Null vectors (2a + 2b, a, b, 2b): the largest entry is 2a + 2b, the smallest min(a, b), so
    # min/max = min(a, b) / (2(a + b)) ≤ 1/4, reached at a = b: t = (4, 1, 1, 2)/4.
    assert res.margin == pytest.approx(0.25, abs=1e-9)
    np.testing.assert_allclose(res.null_vector, [1.0, 0.25, 0.25, 0.5], atol=1e-9)
    np.testing.assert_allclose(A_2R_HAND @ res.null_vector, 0.0, atol=1e-12)
    assert "force-closed" in str(res)


def test_2r_all_cables_same_way_round_joint_1_is_not_force_closed() -> None:
    # cable 3 re-anchored at (1.8, 0.4): u = (0.6, 0.8), τ0 = 1.5·0.8 = 1.2, τ1 = 0.5·0.8 = 0.4,
    # so row 1 is (0, 0, 0.8, 0.4): both link-1 cables turn joint 1 the same way. y = (0, 1) has
    # yᵀA ≥ 0, ≠ 0, so no t > 0 has A t = 0 (Gordan's alternative).
    anchor = ANCHOR_2R.copy()
    anchor[3] = [1.8, 0.4, 0.0]
    a = a_2r(anchor=anchor)
    np.testing.assert_allclose(a, [[0.4, -0.8, 1.6, 1.2], [0, 0, 0.8, 0.4]], atol=1e-15)
    res = force_closure(a)
    assert not res.force_closed and not res.positive
    assert res.full_rank and res.enough_cables
    assert res.margin == pytest.approx(0.0, abs=1e-9)
    assert res.reason is not None and res.reason.startswith("no strictly positive null vector")
    assert "tensions cannot all be positive" in res.reason
    # the best null vectors only tension the link-0 cables: t2 = t3 = 0 (row 1), t0 = 2 t1 (row 0)
    np.testing.assert_allclose(res.null_vector[2:], 0.0, atol=1e-9)
    np.testing.assert_allclose(a @ res.null_vector, 0.0, atol=1e-12)


def test_only_n_cables_cannot_be_force_closed() -> None:
    a = a_2r()[:, [0, 2]]  # one cable per link: m = n = 2
    res = force_closure(a)
    assert not res.force_closed and not res.enough_cables
    assert res.full_rank  # [[0.4, 1.6], [0, 0.8]] is invertible
    assert res.reason is not None and "only 2 cables for 2 DOF: need at least 3" in res.reason
    # A invertible: the only null vector is 0
    np.testing.assert_allclose(res.null_vector, 0.0)
    assert "no strictly positive null vector" in res.reason


def test_three_cables_suffice_for_2r() -> None:
    # cables 0, 2, 3: row 1: 0.8 t2 − 0.4 t3 = 0, t3 = 2 t2; row 0: 0.4 t0 + 1.6 t2 − 2.4 t2 = 0, t0 = 2 t2:
    # t = (2, 1, 2), min/max = 1/2
    res = force_closure(a_2r()[:, [0, 2, 3]])
    assert res.force_closed
    assert res.margin == pytest.approx(0.5, abs=1e-9)
    np.testing.assert_allclose(res.null_vector, [1.0, 0.5, 1.0], atol=1e-9)


def test_rank_deficient_layout_names_the_unreached_joint() -> None:
    # cables 0, 1 plus a third on link 1 at (0.5, 0) anchored at (0.5, 1) (τ1 = 0.5): row 1 is zero
    attach = np.array([[0.5, 0, 0], [0.8, 0, 0], [0.5, 0, 0]])
    anchor = np.array([[0.2, 0.4, 0], [0.8, -1.0, 0], [0.5, 1.0, 0]])
    res = force_closure(a_2r(attach, anchor, np.array([1, 1, 1])))
    assert not res.force_closed and not res.full_rank and res.rank == 1
    assert res.reason is not None and res.reason.startswith("rank 1 < 2")
    assert "no cable has a moment about joint 2" in res.reason
    assert res.positive  # row 0 is (0.4, -0.8, 0.5): t = (1, 1, 0.8) > 0 is a null vector
    np.testing.assert_allclose(np.array([0.4, -0.8, 0.5]) @ [1.0, 1.0, 0.8], 0.0, atol=1e-15)


def test_cables_through_a_joint_axis_leave_only_rounding_noise_and_count_as_zero() -> None:
    # 2R at q = (0.7, 0.4) rad; both link-1 cables run along link 1's line, through joint 1's axis:
    # their moments about joint 1 are zero up to rounding. The noise row must not be blown up to a
    # unit row (which would fake full rank and a spurious tension constraint).
    th = np.cumsum([0.7, 0.4])
    c1 = np.array([math.cos(th[0]), math.sin(th[0]), 0.0])
    tip = c1 + [math.cos(th[1]), math.sin(th[1]), 0.0]
    normal = np.array([-math.sin(th[0]), math.cos(th[0]), 0.0])
    attach = np.stack([c1 + 0.3 * normal, c1 - 0.3 * normal, tip, tip])
    anchor = np.stack(
        [attach[0] + [0, 1, 0], attach[1] + [0, -1, 0], c1 - 1.3 * (tip - c1), c1 - 0.7 * (tip - c1)]
    )
    a = structure_matrix(
        Screw.revolute(np.stack([np.zeros(3), c1]), Z), cable_wrench(anchor, attach), [1, 1, 2, 2]
    )
    assert np.abs(a[1]).max() < 1e-15
    res = force_closure(a)
    assert not res.force_closed and res.rank == 1
    assert res.reason is not None and "no cable has a moment about joint 2" in res.reason
    # τ = (0.2, 0): row 0 only; its coefficients on t1, t2, t3 are negative, so the least total tension
    # puts t1 = t2 = t3 = 1 and t0 = (0.2 − a01 − a02 − a03) / a00.
    assert a[0, 0] > 0 and np.all(a[0, 1:] < 0)
    sol = tensions_for_torque(a, [0.2, 0.0], 1.0, 50.0)
    t0 = (0.2 - a[0, 1:].sum()) / a[0, 0]
    np.testing.assert_allclose(sol.require(), [t0, 1.0, 1.0, 1.0], atol=1e-7)


def test_tension_bounds_need_margin_above_bound_ratio() -> None:
    # margin 1/4: null vector (4, 1, 1, 2) fits [1, 5] (ratio 0.2) but no null vector fits [1, 3] (ratio 1/3)
    assert force_closure(a_2r(), tension_bounds=(1.0, 5.0)).force_closed
    res = force_closure(a_2r(), tension_bounds=(1.0, 3.0))
    assert not res.force_closed and res.fits_bounds is False and res.positive
    assert res.reason is not None and "does not exceed t_min/t_max = 0.333" in res.reason
    # the same conclusion from the tension LP with zero torque
    assert tensions_for_torque(a_2r(), [0.0, 0.0], 1.0, 5.0).all_feasible
    assert not tensions_for_torque(a_2r(), [0.0, 0.0], 1.0, 3.0).all_feasible


def test_3r_planar_chain_with_four_cables() -> None:
    # joints 1, 2, 3 at (0,0), (1,0), (2,0) about z; cables (attachment, anchor, link):
    #  0: (0.5,0) → (0.5,-1), link 1: u = (0,-1): τ = (-0.5, 0, 0)
    #  1: (1.5,0) → (1.5, 1), link 2: u = (0, 1): τ = (1.5, 0.5, 0)
    #  2: (3,0)   → (3, 1),   link 3: u = (0, 1): τ = (3, 2, 1)
    #  3: (2.5,0) → (2.5,-1), link 3: u = (0,-1): τ = (-2.5, -1.5, -0.5)
    # row 2: t2 = t3/2; row 1: 0.5 t1 + t3 − 1.5 t3 = 0, t1 = t3;
    # row 0: −0.5 t0 + 1.5 t3 + 1.5 t3 − 2.5 t3 = 0, t0 = t3: t = (2, 2, 1, 2), the only null direction,
    # min/max = 1/2.
    joints = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]])
    attach = np.array([[0.5, 0, 0], [1.5, 0, 0], [3, 0, 0], [2.5, 0, 0]])
    anchor = np.array([[0.5, -1, 0], [1.5, 1, 0], [3, 1, 0], [2.5, -1, 0]])
    a = structure_matrix(Screw.revolute(joints, Z), cable_wrench(anchor, attach), [1, 2, 3, 3])
    np.testing.assert_allclose(a, [[-0.5, 1.5, 3, -2.5], [0, 0.5, 2, -1.5], [0, 0, 1, -0.5]], atol=1e-15)
    res = force_closure(a)
    assert res.force_closed and res.rank == 3
    assert res.margin == pytest.approx(0.5, abs=1e-9)
    np.testing.assert_allclose(res.null_vector, [1.0, 1.0, 0.5, 1.0], atol=1e-9)
    # flipping cable 0 (anchor (0.5, 1)) makes row 0 force t0 = −t3 < 0
    anchor[0] = [0.5, 1, 0]
    flipped = force_closure(
        structure_matrix(Screw.revolute(joints, Z), cable_wrench(anchor, attach), [1, 2, 3, 3])
    )
    assert not flipped.force_closed and flipped.reason is not None
    assert flipped.reason.startswith("no strictly positive null vector")


def test_batch_force_closure_matches_single() -> None:
    anchor = ANCHOR_2R.copy()
    anchor[3] = [1.8, 0.4, 0.0]
    stack = np.stack([a_2r(), a_2r(anchor=anchor), a_2r()])
    batch = batch_force_closure(stack)
    assert len(batch) == 3
    np.testing.assert_array_equal(batch.force_closed, [True, False, True])
    np.testing.assert_allclose(batch.margins, [0.25, 0.0, 0.25], atol=1e-9)
    for i in range(3):
        one = force_closure(stack[i])
        assert batch.result(i).force_closed == one.force_closed
        assert batch.result(i).reason == one.reason
        np.testing.assert_allclose(batch.result(i).null_vector, one.null_vector, atol=1e-9)


# ---- torques for an external wrench ----------------------------------------------------------------
def test_torques_for_wrench_is_minus_jacobian_transpose_2r() -> None:
    # 2R, l1 = l2 = 1, q = (90°, -90°): c1 = (0, 1), tip (1, 1). Point Jacobian of the tip:
    # J = [[-s1 - s12, -s12], [c1 + c12, c12]] = [[-1, 0], [1, 1]]. F = (3, 4): Jᵀ F = (-3 + 4, 4) = (1, 4).
    tw = Screw.revolute([[0, 0, 0], [0, 1, 0]], Z)
    force = Screw.force([1, 1, 0], [3, 4, 0]).scaled(5.0)
    tau = torques_for_wrench(tw, force, 2)
    np.testing.assert_allclose(tau, [-1.0, -4.0], atol=1e-14)
    # the same force on link 1 (at the same world point) loads joint 1 only
    np.testing.assert_allclose(torques_for_wrench(tw, force, 1), [-1.0, 0.0], atol=1e-14)
    # batched link indices
    np.testing.assert_allclose(
        torques_for_wrench(tw, force, np.array([1, 2])), [[-1, 0], [-1, -4]], atol=1e-14
    )
    # a pure couple of 2 N m about z is needed back at every joint it reaches: τ = (-2, -2)
    np.testing.assert_allclose(torques_for_wrench(tw, Screw.couple(Z).scaled(2.0), 2), [-2, -2], atol=1e-15)


def test_tensions_balance_a_tip_load() -> None:
    # 10 N downward at the tip (2, 0): τ_req = −((p − c_j) × F)·z = (20, 10) (= −Jᵀ F, J = [[0, 0], [2, 1]]).
    # A t = (20, 10): row 1: t2 = 12.5 + t3/2;
    # row 0: 0.4 t0 − 0.8 t1 + 1.6 (12.5 + t3/2) − 1.2 t3 = 20, so t0 = 2 t1 + t3.
    # Σ t = 3 t1 + 2.5 t3 + 12.5, least at t1 = t3 = 1 (the lower bound): t = (3, 1, 13, 1), Σ t = 18.
    load = Screw.force([2, 0, 0], [0, -1, 0]).scaled(10.0)
    tau = torques_for_wrench(twists_2r(), load, 2)
    np.testing.assert_allclose(tau, [20.0, 10.0], atol=1e-14)
    sol = tensions_for_wrench(twists_2r(), a_2r(), load, 2, t_min=1.0, t_max=100.0)
    assert sol.all_feasible and sol.reason is None
    np.testing.assert_allclose(sol.tensions, [3.0, 1.0, 13.0, 1.0], atol=1e-7)
    np.testing.assert_allclose(A_2R_HAND @ sol.tensions, [20.0, 10.0], atol=1e-7)
    assert np.all(sol.tensions >= 1.0 - 1e-12) and np.all(sol.tensions <= 100.0)
    assert float(sol.residual) < 1e-7
    np.testing.assert_allclose(sol.require(), sol.tensions)


def test_tip_load_infeasible_when_tensions_capped() -> None:
    # t2 = 12.5 + t3/2 ≥ 13 > 10: no tensions in [1, 10]
    sol = tensions_for_torque(a_2r(), [20.0, 10.0], 1.0, 10.0)
    assert not sol.all_feasible
    assert np.all(np.isnan(sol.tensions))
    assert float(sol.shortfall) > 0.1
    assert sol.reason is not None and sol.reason.startswith("tau: not reachable with tensions in [1, 10]")
    with pytest.raises(ValueError, match="^tau: not reachable"):
        sol.require()


def test_least_pretension_within_bounds() -> None:
    # τ = 0, t ≥ 1: null vectors (2a + 2b, a, b, 2b), Σ t = 3a + 5b, least at a = b = 1: (4, 1, 1, 2)
    sol = tensions_for_torque(a_2r(), [0.0, 0.0], 1.0, 50.0)
    np.testing.assert_allclose(sol.tensions, [4.0, 1.0, 1.0, 2.0], atol=1e-7)


def test_tensions_batch_with_an_infeasible_member_and_per_cable_bounds() -> None:
    taus = np.array([[20.0, 10.0], [0.0, 0.0], [20.0, 10.0]])
    hi = np.array([100.0, 100.0, 10.0, 100.0])  # cable 2 capped: the tip load needs t2 ≥ 13
    sol = tensions_for_torque(a_2r(), taus, 1.0, [100.0, 100.0, 100.0, 100.0])
    assert sol.tensions.shape == (3, 4) and sol.all_feasible
    np.testing.assert_allclose(sol.tensions[1], [4.0, 1.0, 1.0, 2.0], atol=1e-7)
    capped = tensions_for_torque(a_2r(), taus, 1.0, hi)
    np.testing.assert_array_equal(capped.feasible, [False, True, False])
    np.testing.assert_allclose(capped.tensions[1], [4.0, 1.0, 1.0, 2.0], atol=1e-7)
    assert capped.reason is not None and capped.reason.startswith("tau: 2 of 3 torques not reachable")


# ---- bad input ---------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("call", "match"),
    [
        (
            lambda: structure_matrix(np.zeros((2, 5)), cable_wrench(ANCHOR_2R, ATTACH_2R), LINKS_2R),
            "^joint_twists",
        ),
        (lambda: structure_matrix(twists_2r(), np.zeros((4, 6, 1)), LINKS_2R), "^cable_wrenches"),
        (
            lambda: structure_matrix(twists_2r(), cable_wrench(ANCHOR_2R, ATTACH_2R), [1, 2, 2]),
            "^links: expected",
        ),
        (
            lambda: structure_matrix(twists_2r(), cable_wrench(ANCHOR_2R, ATTACH_2R), [1, 1, 2, 3]),
            "^links: cable 3",
        ),
        (
            lambda: structure_matrix(twists_2r(), cable_wrench(ANCHOR_2R, ATTACH_2R), [1, 1, 2, 1.5]),
            "^links: link",
        ),
        (
            lambda: structure_matrix(
                twists_2r(), cable_wrench(ANCHOR_2R, ATTACH_2R), LINKS_2R, [0, 1, 0, 0]
            ),
            "^anchor_links: cable 1 is anchored on link 1, not before its attachment link 1",
        ),
        (
            lambda: structure_matrix(np.full((2, 6), np.nan), cable_wrench(ANCHOR_2R, ATTACH_2R), LINKS_2R),
            "^joint_twists: contains NaN",
        ),
        (lambda: cable_wrench([0, np.nan, 0], [1, 0, 0]), "^anchor: contains NaN"),
        (lambda: force_closure(np.array([[1.0, np.nan, 2.0]])), "^A: contains NaN"),
        (lambda: force_closure(np.ones(3)), "^A: expected"),
        (lambda: force_closure(np.ones((2, 2, 3))), "^A: expected shape \\(n, m\\)"),
        (lambda: force_closure(A_2R_HAND, tol=-1.0), "^tol"),
        (lambda: force_closure(A_2R_HAND, tension_bounds=(-1.0, 2.0)), "^tension_bounds"),
        (lambda: force_closure(A_2R_HAND, tension_bounds=(2.0, 1.0)), "^tension_bounds"),
        (lambda: tensions_for_torque(A_2R_HAND, [1.0, 2.0, 3.0], 1.0, 10.0), "^tau: expected"),
        (
            lambda: tensions_for_torque(A_2R_HAND, [1.0, 2.0], -1.0, 10.0),
            "^t_min: cable tensions cannot be negative",
        ),
        (lambda: tensions_for_torque(A_2R_HAND, [1.0, 2.0], 5.0, 5.0), "^t_max: must exceed t_min"),
        (lambda: tensions_for_torque(A_2R_HAND, [1.0, 2.0], 1.0, [5.0, 5.0]), "^t_max: expected"),
        (lambda: tensions_for_torque(A_2R_HAND, [1.0, np.inf], 1.0, 5.0), "^tau: contains infinite"),
        (lambda: torques_for_wrench(twists_2r(), Screw.couple(Z), 3), "^link: 3 outside \\[1, 2\\]"),
        (lambda: torques_for_wrench(twists_2r(), Screw.couple(Z), 0), "^link"),
        (lambda: torques_for_wrench(twists_2r(), np.zeros(5), 1), "^wrench"),
        (
            lambda: tensions_for_wrench(np.zeros((3, 6)), A_2R_HAND, Screw.couple(Z), 1, 1.0, 5.0),
            "^joint_twists",
        ),
    ],
)
def test_bad_input_names_the_argument(call: object, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        call()  # type: ignore[operator]


# ---- properties --------------------------------------------------------------------------------------
@st.composite
def closed_by_construction(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    """A random structure matrix with a known positive null vector t0: A = B (I − t0 t0ᵀ / |t0|²)."""
    n = draw(st.integers(1, 4))
    m = n + draw(st.integers(1, 4))
    b = draw(hnp.arrays(float, (n, m), elements=st.floats(-2.0, 2.0)))
    t0 = draw(hnp.arrays(float, (m,), elements=st.floats(0.1, 1.0)))
    a = b - np.outer(b @ t0, t0) / (t0 @ t0)
    return a, t0


def _well_ranked(a: np.ndarray) -> bool:
    unit = a / np.maximum(np.linalg.norm(a, axis=1, keepdims=True), 1e-300)
    sv = np.linalg.svd(unit, compute_uv=False)
    return bool(np.all(np.linalg.norm(a, axis=1) > 1e-6) and sv[-1] > 1e-4 * sv[0])


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(closed_by_construction())
def test_constructed_layouts_are_closed_with_margin_at_least_the_known_vector(
    case: tuple[np.ndarray, np.ndarray],
) -> None:
    a, t0 = case
    assume(_well_ranked(a))
    res = force_closure(a)
    assert res.force_closed, res.reason
    v = res.null_vector
    assert np.all(v > 0.0) and v.max() == pytest.approx(1.0)
    assert np.linalg.norm(a @ v) <= 1e-9 * max(1.0, np.linalg.norm(a))
    # the LP maximizes min/max, so it does at least as well as the vector we built A around
    assert res.margin >= t0.min() / t0.max() - 1e-7
    assert res.margin <= 1.0 + 1e-12
    # positive row scaling (changing a joint's torque unit) changes nothing
    scaled = force_closure(a * np.linspace(0.01, 100.0, a.shape[0])[:, None])
    assert scaled.force_closed and scaled.margin == pytest.approx(res.margin, abs=1e-6)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(closed_by_construction(), st.data())
def test_tensions_reproduce_reachable_torques(
    case: tuple[np.ndarray, np.ndarray], data: st.DataObject
) -> None:
    a, t0 = case
    assume(_well_ranked(a))
    m = a.shape[1]
    lo, hi = 0.5, 20.0
    t_star = data.draw(hnp.arrays(float, (m,), elements=st.floats(lo, hi)))
    tau = a @ t_star
    sol = tensions_for_torque(a, tau, lo, hi)
    assert sol.all_feasible, sol.reason
    t = sol.tensions
    assert np.all(t >= lo) and np.all(t <= hi)
    assert np.abs(a @ t - tau).max() <= 1e-6 * max(1.0, np.abs(a).max() * hi)
    assert t.sum() <= t_star.sum() + 1e-6 * hi  # least total tension


def _planar_chain(q: np.ndarray) -> np.ndarray:
    th = np.cumsum(q)
    steps = np.stack([np.cos(th), np.sin(th), np.zeros_like(th)], axis=1)
    return np.vstack([np.zeros(3), np.cumsum(steps, axis=0)])  # joint centres c_0..c_{n-1}, then the tip


@st.composite
def planar_layouts(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    n = draw(st.integers(2, 3))
    m = n + draw(st.integers(1, 3))
    # joint angles on a 0.01 rad grid (no vanishingly small angles such as 1e-163 rad)
    q = draw(hnp.arrays(np.int64, (n,), elements=st.integers(-250, 250))) / 100.0
    pts = _planar_chain(q)
    links = draw(hnp.arrays(np.int64, (m,), elements=st.integers(1, n)))  # link k: from c_(k−1) to c_k
    frac = draw(hnp.arrays(float, (m,), elements=st.floats(0.2, 1.0)))
    attach = pts[links - 1] + frac[:, None] * (pts[links] - pts[links - 1])
    # anchors on a 1 cm grid
    grid = draw(hnp.arrays(np.int64, (m, 2), elements=st.integers(-300, 300)))
    anchor = np.concatenate([grid / 100.0, np.zeros((m, 1))], axis=1)
    assume(np.all(np.linalg.norm(anchor - attach, axis=1) > 0.05))
    return pts[:n], attach, anchor, links


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(planar_layouts(), hnp.arrays(float, (3,), elements=st.floats(-1.0, 1.0)), st.floats(-math.pi, math.pi))
def test_random_planar_layouts(
    layout: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray], shift: np.ndarray, angle: float
) -> None:
    joints, attach, anchor, links = layout
    n = joints.shape[0]
    a = structure_matrix(Screw.revolute(joints, Z), cable_wrench(anchor, attach), links)
    # planar moment arms, independently
    u = (anchor - attach) / np.linalg.norm(anchor - attach, axis=1)[:, None]
    r = attach[None, :, :] - joints[:, None, :]
    arms = r[..., 0] * u[None, :, 1] - r[..., 1] * u[None, :, 0]
    np.testing.assert_allclose(a, np.where(np.arange(1, n + 1)[:, None] <= links[None, :], arms, 0.0),
                               atol=1e-12)
    # a rigid motion of the whole layout (a 3D rotation about a tilted axis, and a shift) changes nothing
    k = np.array([1.0, 2.0, 3.0]) / math.sqrt(14.0)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    rot = np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx
    moved = structure_matrix(
        Screw.revolute(joints @ rot.T + shift, rot @ np.array(Z)),
        cable_wrench(anchor @ rot.T + shift, attach @ rot.T + shift),
        links,
    )
    np.testing.assert_allclose(moved, a, atol=1e-12)
    res = force_closure(a)
    v = res.null_vector
    np.testing.assert_allclose(a @ v, 0.0, atol=1e-9)
    if res.force_closed:
        assert np.all(v > 0.0) and res.margin > 0.0
    else:
        assert res.reason is not None
    # the LP in its plain form on A itself: maximize s with A t = 0, s ≤ t ≤ 1
    norms = np.linalg.norm(a, axis=1)
    unit = np.where(norms[:, None] > 1e-9 * norms.max(), a / np.maximum(norms, 1e-300)[:, None], 0.0)
    m = a.shape[1]
    plain = linprog(
        np.r_[np.zeros(m), -1.0],
        A_ub=np.hstack([-np.eye(m), np.ones((m, 1))]),
        b_ub=np.zeros(m),
        A_eq=np.hstack([unit, np.zeros((n, 1))]),
        b_eq=np.zeros(n),
        bounds=[(None, 1.0)] * m + [(None, None)],
        method="highs",
    )
    assert plain.status == 0
    best = -plain.fun
    assert max(res.margin, 0.0) == pytest.approx(max(best, 0.0), abs=1e-6)
    if best > 1e-6 and np.linalg.matrix_rank(unit, tol=1e-6) == n:
        assert res.force_closed


# ---- the closed-form and vertex solutions against the linear programs (the reference) ----------------
@st.composite
def structure_matrices(draw: st.DrawFn) -> np.ndarray:
    """Random structure matrices, force-closed by construction or not, with 1 to 4 joints and 1 to 3 more
    cables (null spaces of dimension 1 to 3); some with a zero row (a joint no cable reaches)."""
    n = draw(st.integers(1, 4))
    m = n + draw(st.integers(1, 3))
    # entries on a 0.01 grid (no vanishingly small moment arms such as 1e-142)
    b = draw(hnp.arrays(np.int64, (n, m), elements=st.integers(-200, 200))) / 100.0
    if draw(st.booleans()):
        t0 = draw(hnp.arrays(np.int64, (m,), elements=st.integers(10, 100))) / 100.0
        b = b - np.outer(b @ t0, t0) / (t0 @ t0)
    if n > 1 and draw(st.integers(0, 5)) == 0:
        b[draw(st.integers(0, n - 1))] = 0.0
    return b


@settings(max_examples=150, deadline=None)
@given(structure_matrices())
def test_closed_form_force_closure_matches_the_linear_program(a: np.ndarray) -> None:
    fast, ref = force_closure(a), force_closure(a, method="lp")
    assert fast.rank == ref.rank
    assert fast.margin == pytest.approx(ref.margin, abs=1e-7)
    if abs(ref.margin - ref.margin_tol) > 1e-7:  # not on the boundary of the decision
        assert fast.force_closed == ref.force_closed
    v = fast.null_vector
    assert np.abs(a @ v).max() <= 1e-9 * max(1.0, float(np.abs(a).max()))
    if fast.margin > 0:
        assert v.max() == pytest.approx(1.0) and v.min() == pytest.approx(fast.margin, abs=1e-12)
    stack = np.stack([a, 2.0 * a, a[:, ::-1]])
    batch, batch_ref = batch_force_closure(stack), batch_force_closure(stack, method="lp")
    np.testing.assert_allclose(batch.margins, batch_ref.margins, atol=1e-7)


@settings(max_examples=150, deadline=None)
@given(structure_matrices(), st.data())
def test_vertex_tensions_match_the_linear_program(a: np.ndarray, data: st.DataObject) -> None:
    """Reachable torques (``A t*`` with ``t*`` in the bounds) and arbitrary ones: the same feasibility, the
    same least total tension, every tension within its bounds and ``A t = τ``."""
    n, m = a.shape
    lo = data.draw(st.floats(0.0, 2.0))
    hi = lo + data.draw(st.floats(1.0, 30.0))
    t_star = data.draw(hnp.arrays(float, (m,), elements=st.floats(lo, hi)))
    taus = np.stack([a @ t_star, data.draw(hnp.arrays(float, (n,), elements=st.floats(-20.0, 20.0)))])
    fast = tensions_for_torque(a, taus, lo, hi)
    ref = tensions_for_torque(a, taus, lo, hi, method="lp")
    assert fast.feasible[0] and ref.feasible[0]
    np.testing.assert_array_equal(fast.feasible, ref.feasible)
    ok = np.asarray(fast.feasible)
    t = fast.tensions[ok]
    assert np.all(t >= lo) and np.all(t <= hi)
    scale = max(1.0, float(np.abs(a).max()) * hi)
    assert np.abs(t @ a.T - taus[ok]).max() <= 1e-6 * scale
    np.testing.assert_allclose(t.sum(axis=1), ref.tensions[ok].sum(axis=1), atol=1e-6 * hi)
    np.testing.assert_allclose(fast.shortfall, ref.shortfall, atol=1e-9)


def test_unknown_method_is_refused() -> None:
    with pytest.raises(ValueError, match="^method: must be 'auto' or 'lp', got 'simplex'"):
        force_closure(A_2R_HAND, method="simplex")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="^method: must be 'auto' or 'lp', got 'simplex'"):
        tensions_for_torque(A_2R_HAND, [0.0, 0.0], 1.0, 5.0, method="simplex")  # type: ignore[arg-type]
