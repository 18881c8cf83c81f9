"""The screw convention, pinned with hand-computed numbers
(storm_core/screws/_convention.py; STORM eqs. 1-3, 6).

* a screw is ``[s; r × s + h s]`` (eq. 1); infinite pitch is ``[0; s]``;
* a twist is ``[ω; v]``: the velocity of the body point ``p`` is ``v + ω × p``;
* a wrench is ``[f; m]``: ``m`` is the moment about the origin, so a force ``f`` at ``p`` has ``m = p × f``;
* the reciprocal product is ``a ∘ b = a[:3]·b[3:] + a[3:]·b[:3]`` (eq. 3) ``= a Δ b`` (eq. 6);
* the power of a wrench on a twist is that product: for a force, ``f · (velocity of its point)``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis.extra.numpy import arrays
from strategies import reals

import storm_core as sc

pytestmark = pytest.mark.numerics


def velocity(twist: sc.Twist, p: np.ndarray) -> np.ndarray:
    """Velocity of the body point ``p`` under the twist ``[ω; v]``: ``v + ω × p``."""
    w, v = twist.coords[:3], twist.coords[3:]
    return v + np.cross(w, p)


def test_revolute_about_z_through_1_2_3_is_0_0_1_2_m1_0() -> None:
    # r × s = (1, 2, 3) × (0, 0, 1) = (2·1 − 3·0, 3·0 − 1·1, 1·0 − 2·0) = (2, −1, 0), h = 0.
    t = sc.Screw.revolute([1, 2, 3], [0, 0, 1])
    np.testing.assert_array_equal(t.coords, [0, 0, 1, 2, -1, 0])
    assert isinstance(t, sc.Twist)


def test_helical_adds_h_times_s_to_the_moment() -> None:
    # h = 0.25 about z through (1, 2, 3): [0, 0, 1; (2, −1, 0) + 0.25 (0, 0, 1)].
    t = sc.Screw.helical([1, 2, 3], [0, 0, 2], 0.25)
    np.testing.assert_allclose(t.coords, [0, 0, 1, 2, -1, 0.25], atol=1e-15)


def test_twist_points_on_a_revolute_axis_do_not_move() -> None:
    t = sc.Screw.revolute([1, 2, 3], [0, 0, 1])
    for z in (-5.0, 0.0, 3.0, 7.0):  # points (1, 2, z) of the axis
        np.testing.assert_allclose(velocity(t, np.array([1.0, 2.0, z])), 0.0, atol=1e-15)


def test_twist_velocity_off_the_axis_by_hand() -> None:
    # Unit rotation about the vertical line through (1, 2): the point (2, 2, 0) sits at (1, 0) from the
    # axis, so it moves with ω × (1, 0, 0) = (0, 1, 0).
    t = sc.Screw.revolute([1, 2, 3], [0, 0, 1])
    np.testing.assert_allclose(velocity(t, np.array([2.0, 2.0, 0.0])), [0, 1, 0], atol=1e-15)
    # A translation [0; v] moves every point with v.
    p = sc.Screw.prismatic([0, 3, 4])
    np.testing.assert_allclose(velocity(p, np.array([10.0, -7.0, 2.0])), [0, 0.6, 0.8], atol=1e-15)


def test_wrench_moment_is_about_the_origin() -> None:
    # A unit force along x through (0, 0, 2): m = p × f = (0, 0, 2) × (1, 0, 0) = (0, 2, 0).
    w = sc.Screw.force([0, 0, 2], [1, 0, 0])
    np.testing.assert_array_equal(w.coords, [1, 0, 0, 0, 2, 0])
    assert isinstance(w, sc.Wrench)
    # Any point of the line of action gives the same moment (p + λ f) × f = p × f.
    np.testing.assert_allclose(sc.Screw.force([5, 0, 2], [1, 0, 0]).coords, w.coords)


def test_infinite_pitch_is_zero_then_direction() -> None:
    np.testing.assert_array_equal(sc.Screw.prismatic([0, 0, 2]).coords, [0, 0, 0, 0, 0, 1])
    np.testing.assert_array_equal(sc.Screw.couple([3, 0, 4]).coords, [0, 0, 0, 0.6, 0, 0.8])
    # from_axis with pitch inf ignores the point.
    s = sc.Screw.from_axis([7, 8, 9], [0, 2, 0], math.inf)
    np.testing.assert_array_equal(s.coords, [0, 0, 0, 0, 1, 0])
    assert s.pitch == math.inf


def test_delta_swaps_halves() -> None:
    x = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    np.testing.assert_array_equal(sc.screws.DELTA @ x, [4, 5, 6, 1, 2, 3])
    np.testing.assert_array_equal(x[list(sc.screws.SWAP)], [4, 5, 6, 1, 2, 3])
    np.testing.assert_array_equal(sc.screws.DELTA @ sc.screws.DELTA, np.eye(6))
    assert not sc.screws.DELTA.flags.writeable


def test_reciprocal_product_by_hand() -> None:
    a = [1, 2, 3, 4, 5, 6]
    b = [7, 8, 9, 10, 11, 12]
    # a[:3]·b[3:] = 10 + 22 + 36 = 68, a[3:]·b[:3] = 28 + 40 + 54 = 122.
    assert sc.reciprocal_product(a, b) == 190.0
    assert sc.reciprocal_product(b, a) == 190.0
    assert np.asarray(a, float) @ sc.screws.DELTA @ np.asarray(b, float) == 190.0


@settings(max_examples=50, deadline=None)
@given(arrays(float, (2, 6), elements=reals(-100, 100)))
def test_reciprocal_product_formula(ab: np.ndarray) -> None:
    a, b = ab
    expected = sum(a[i] * b[i + 3] + a[i + 3] * b[i] for i in range(3))
    got = sc.reciprocal_product(a, b)
    assert got == pytest.approx(expected, rel=1e-12, abs=1e-9)
    assert got == pytest.approx(a @ sc.screws.DELTA @ b, rel=1e-12, abs=1e-9)
    assert sc.Screw.from_plucker(a).reciprocal_product(sc.Screw.from_plucker(b)) == pytest.approx(got)


def test_power_of_a_force_is_force_dot_velocity_of_its_point() -> None:
    # Twist: rate 2 about the vertical line through (1, 2, ·): [0, 0, 2; 4, −2, 0].
    twist = sc.Twist(2.0 * sc.Screw.revolute([1, 2, 3], [0, 0, 1]).coords)
    # Force f = (0, 3, 0) applied at p = (2, 2, 0): m = p × f = (0, 0, 6).
    p, f = np.array([2.0, 2.0, 0.0]), np.array([0.0, 3.0, 0.0])
    wrench = sc.Wrench(np.concatenate([f, np.cross(p, f)]))
    np.testing.assert_array_equal(wrench.coords, [0, 3, 0, 0, 0, 6])
    # Velocity of p: (4, −2, 0) + (0, 0, 2) × (2, 2, 0) = (4, −2, 0) + (−4, 4, 0) = (0, 2, 0); power 3·2 = 6.
    np.testing.assert_allclose(velocity(twist, p), [0, 2, 0])
    assert wrench.power(twist) == pytest.approx(6.0)
    assert twist.power(wrench) == pytest.approx(6.0)
    assert wrench.power(twist) == pytest.approx(f @ velocity(twist, p))


def test_power_of_a_couple_is_moment_dot_angular_velocity() -> None:
    twist = sc.Twist(np.array([0.5, -1.0, 2.0, 3.0, 4.0, 5.0]))
    couple = sc.Wrench(np.array([0.0, 0.0, 0.0, 1.0, 2.0, 3.0]))
    assert couple.power(twist) == pytest.approx(1 * 0.5 + 2 * -1.0 + 3 * 2.0)


@settings(max_examples=40, deadline=None)
@given(arrays(float, (4, 3), elements=reals(-10, 10)))
def test_power_of_a_force_on_any_twist(vals: np.ndarray) -> None:
    w, v, p, f = vals
    twist = sc.Twist(np.concatenate([w, v]))
    wrench = sc.Wrench(np.concatenate([f, np.cross(p, f)]))
    expected = f @ (v + np.cross(w, p))
    assert wrench.power(twist) == pytest.approx(expected, rel=1e-9, abs=1e-9)
