"""Screw, Twist and Wrench values: constructors, accessors (eq. 2), batches, power, frames (adjoint).

Batch shapes ``()``, ``(1,)`` and ``(3, 2)`` are run for every accessor (as jaxlie does for its types).
Expected values are computed here from the geometry: the nearest axis point to the origin is
``p − (p·u) u``, the pitch is the ``h`` the screw was built with, and so on.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from strategies import directions, line, move, reals, rigid_motions, rotations, unit_screws

import storm_core as sc

pytestmark = pytest.mark.numerics

SHAPES = [(), (1,), (3, 2)]


@st.composite
def axes(draw: st.DrawFn, shape: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Points ``shape + (3,)`` in a 20 m box and unit directions of the same shape."""
    pts = draw(arrays(float, (*shape, 3), elements=reals(-10, 10)))
    dirs = draw(arrays(float, (*shape, 3), elements=reals(-1, 1)))
    n = np.linalg.norm(dirs, axis=-1, keepdims=True)
    dirs = np.where(n > 0.1, dirs / np.where(n > 0.1, n, 1.0), np.array([0.0, 0.0, 1.0]))
    return pts, dirs


def nearest_point(p: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Point of the line ``p + λ u`` (``|u| = 1``) nearest the origin: ``p − (p·u) u``."""
    return p - np.sum(p * u, axis=-1, keepdims=True) * u


# ---- constructors -----------------------------------------------------------------------------------
def test_constructors_return_the_tagged_type() -> None:
    z = [0, 0, 1]
    assert type(sc.Screw.revolute([0, 0, 0], z)) is sc.Twist
    assert type(sc.Screw.prismatic(z)) is sc.Twist
    assert type(sc.Screw.helical([0, 0, 0], z, 0.1)) is sc.Twist
    assert type(sc.Screw.force([0, 0, 0], z)) is sc.Wrench
    assert type(sc.Screw.couple(z)) is sc.Wrench
    assert type(sc.Screw.from_axis([0, 0, 0], z, 0.3)) is sc.Screw
    assert type(sc.Wrench.from_axis([0, 0, 0], z, 0.3)) is sc.Wrench
    assert type(sc.Twist.from_plucker([0, 0, 1, 0, 0, 0])) is sc.Twist


def test_constructors_normalize_the_direction() -> None:
    # Direction (0, 0, 5) through (1, 0, 0): [0, 0, 1; (1, 0, 0) × (0, 0, 1)] = [0, 0, 1; 0, −1, 0].
    np.testing.assert_allclose(sc.Screw.revolute([1, 0, 0], [0, 0, 5]).coords, [0, 0, 1, 0, -1, 0])
    np.testing.assert_allclose(sc.Screw.force([0, 1, 0], [3, 0, 4]).coords, [0.6, 0, 0.8, 0.8, 0, -0.6])
    np.testing.assert_allclose(sc.Screw.prismatic([0, 0, -2]).coords, [0, 0, 0, 0, 0, -1])


def test_from_plucker_takes_coordinates_as_given() -> None:
    c = [1.0, 2.0, 3.0, -4.0, 5.0, -6.0]
    np.testing.assert_array_equal(sc.Screw.from_plucker(c).coords, c)


def test_values_are_immutable_copies() -> None:
    c = np.array([0.0, 0.0, 2.0, 1.0, 0.0, 0.0])
    s = sc.Screw.from_plucker(c)
    c[0] = 99.0
    assert s.coords[0] == 0.0
    assert not s.coords.flags.writeable
    with pytest.raises(ValueError):
        s.coords[0] = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.coords = c  # type: ignore[misc]
    arr = s.as_array()
    arr[0] = 5.0  # a writable copy
    assert s.coords[0] == 0.0


# ---- accessors on single screws and batches --------------------------------------------------------
@pytest.mark.parametrize("shape", SHAPES)
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_zero_pitch_accessors(shape: tuple[int, ...], data: st.DataObject) -> None:
    p, u = data.draw(axes(shape))
    s = sc.Screw.revolute(p, u)
    assert s.shape == shape and s.coords.shape == (*shape, 6)
    np.testing.assert_allclose(s.coords[..., :3], u, atol=1e-12)
    np.testing.assert_allclose(s.coords[..., 3:], np.cross(p, u), atol=1e-12)
    np.testing.assert_allclose(s.pitch, np.zeros(shape), atol=1e-12)
    np.testing.assert_allclose(s.direction, u, atol=1e-12)
    np.testing.assert_allclose(s.point, nearest_point(p, u), atol=1e-9)
    np.testing.assert_allclose(s.magnitude, np.ones(shape))
    assert np.all(np.asarray(s.kind) == sc.ScrewKind.ZERO)
    if shape == ():
        assert isinstance(s.pitch, float) and s.kind is sc.ScrewKind.ZERO
    else:
        assert np.shape(s.pitch) == shape and np.shape(s.kind) == shape


@pytest.mark.parametrize("shape", SHAPES)
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_finite_pitch_accessors_recover_the_helix(shape: tuple[int, ...], data: st.DataObject) -> None:
    p, u = data.draw(axes(shape))
    h = data.draw(reals(0.01, 3.0)) * data.draw(st.sampled_from([1.0, -1.0]))
    s = sc.Screw.helical(p, u, h)
    np.testing.assert_allclose(s.pitch, np.full(shape, h), rtol=1e-10)
    np.testing.assert_allclose(s.direction, u, atol=1e-12)
    np.testing.assert_allclose(s.point, nearest_point(p, u), atol=1e-9)
    assert np.all(np.asarray(s.kind) == sc.ScrewKind.FINITE)
    # With an amplitude (rate 3.5, reversed): pitch, point and axis line unchanged; normalized undoes it.
    big = sc.Twist(-3.5 * s.coords)
    np.testing.assert_allclose(big.pitch, np.full(shape, h), rtol=1e-10)
    np.testing.assert_allclose(big.point, nearest_point(p, u), atol=1e-9)
    np.testing.assert_allclose(big.direction, -u, atol=1e-12)
    np.testing.assert_allclose(big.magnitude, np.full(shape, 3.5))
    np.testing.assert_allclose(big.normalized().coords, -s.coords, atol=1e-12)
    assert type(big.normalized()) is sc.Twist


@pytest.mark.parametrize("shape", SHAPES)
@settings(max_examples=20, deadline=None)
@given(data=st.data())
def test_infinite_pitch_accessors(shape: tuple[int, ...], data: st.DataObject) -> None:
    p, u = data.draw(axes(shape))
    s = sc.Screw.from_axis(p, u, math.inf)
    np.testing.assert_allclose(s.coords[..., :3], 0.0)
    np.testing.assert_allclose(s.coords[..., 3:], u, atol=1e-12)
    assert np.all(np.isinf(s.pitch))
    assert np.all(np.isnan(s.point))
    np.testing.assert_allclose(s.direction, u, atol=1e-12)
    assert np.all(np.asarray(s.kind) == sc.ScrewKind.INFINITE)
    np.testing.assert_allclose(sc.Wrench(7.0 * s.coords).normalized().coords, s.coords, atol=1e-12)
    np.testing.assert_allclose(sc.Wrench(7.0 * s.coords).magnitude, np.full(shape, 7.0))


@pytest.mark.parametrize("shape", SHAPES)
def test_per_element_pitches_in_one_batch(shape: tuple[int, ...]) -> None:
    rng = np.random.default_rng(7)
    n = int(np.prod(shape))
    h = np.array([0.0, 0.5, math.inf, -1.25, 2.0, 0.0])[:n].reshape(shape)
    p = rng.uniform(-2, 2, (*shape, 3))
    u = rng.normal(size=(*shape, 3))
    u /= np.linalg.norm(u, axis=-1, keepdims=True)
    triples = zip(p.reshape(-1, 3), u.reshape(-1, 3), h.ravel(), strict=True)
    rows = np.array([line(pi, ui, hi) for pi, ui, hi in triples])
    s = sc.Screw.from_plucker(rows.reshape(*shape, 6))
    np.testing.assert_allclose(s.pitch, h, rtol=1e-12, atol=1e-12)
    expected_kind = np.where(np.isinf(h), "infinite pitch", np.where(h == 0, "zero pitch", "finite pitch"))
    assert [k.value for k in np.ravel(s.kind)] == list(expected_kind.ravel())


def test_helical_examples_by_hand() -> None:
    # Pitch 0.1 about x through (0, 0.4, 0.2): [1, 0, 0; (0, 0.4, 0.2) × (1, 0, 0) + 0.1 (1, 0, 0)]
    # = [1, 0, 0; 0.1, 0.2, −0.4]; nearest point (0, 0.4, 0.2).
    s = sc.Screw.helical([5, 0.4, 0.2], [1, 0, 0], 0.1)
    np.testing.assert_allclose(s.coords, [1, 0, 0, 0.1, 0.2, -0.4], atol=1e-15)
    assert s.pitch == pytest.approx(0.1)
    np.testing.assert_allclose(s.point, [0, 0.4, 0.2], atol=1e-15)
    assert s.kind is sc.ScrewKind.FINITE


def test_from_axis_with_math_inf() -> None:
    s = sc.Screw.from_axis([1, 2, 3], [0, 0, 4], math.inf)
    np.testing.assert_array_equal(s.coords, [0, 0, 0, 0, 0, 1])
    assert s.pitch == math.inf and s.kind is sc.ScrewKind.INFINITE
    assert np.all(np.isnan(s.point))
    np.testing.assert_array_equal(s.direction, [0, 0, 1])
    batch = sc.Screw.from_axis(np.zeros((4, 3)), [1, 0, 0], math.inf)
    assert batch.shape == (4,)
    np.testing.assert_array_equal(batch.coords, np.tile([0, 0, 0, 1, 0, 0], (4, 1)))


def test_indexing_and_length_of_batches() -> None:
    b = sc.Screw.revolute(np.zeros((3, 2, 3)), [0, 0, 1])
    assert len(b) == 3 and b[1].shape == (2,) and b[1, 0].shape == ()
    assert type(b[0]) is sc.Twist
    with pytest.raises(TypeError):
        len(b[0, 0])
    with pytest.raises(TypeError):
        b[0, 0][0]


# ---- power: only a wrench and a twist -------------------------------------------------------------
def test_power_needs_a_twist_and_a_wrench() -> None:
    t = sc.Screw.revolute([0, 0, 0], [0, 0, 1])
    w = sc.Screw.force([1, 0, 0], [0, 1, 0])
    # Force along y through (1, 0, 0): m = (1, 0, 0) × (0, 1, 0) = (0, 0, 1); power on ω = z is 1.
    assert t.power(w) == pytest.approx(1.0) and w.power(t) == pytest.approx(1.0)
    with pytest.raises(TypeError, match="Wrench"):
        t.power(t)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="Twist"):
        w.power(w)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        t.power(sc.Screw.from_plucker(w.coords))  # type: ignore[arg-type]


def test_power_broadcasts_over_batches() -> None:
    t = sc.Screw.revolute(np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]]), [0, 0, 1])
    w = sc.Screw.force([0, 0, 0], [0, 1, 0])
    # Rotation about the vertical line through (a, 0, 0) moves the origin with ω × (0 − a x) = −a y.
    np.testing.assert_allclose(w.power(t), [0.0, -1.0, -2.0])


# ---- reciprocity on single screws -----------------------------------------------------------------
def test_is_reciprocal_ignores_amplitudes_and_length_unit() -> None:
    # a: pitch 1 about x through O, [1, 0, 0; 1, 0, 0]; b: line along y through (0, 0, d),
    # [0, 1, 0; −d, 0, 0]. a ∘ b = −d against the terms |a_s||b_s0| + |a_s0||b_s| = d + 1.
    d = 1e-10
    a = line([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 1.0)
    b = line([0.0, 0.0, d], [0.0, 1.0, 0.0])
    np.testing.assert_allclose(b, [0, 1, 0, -d, 0, 0])
    assert sc.reciprocal_product(a, b) == pytest.approx(-d)
    assert sc.is_reciprocal(a, b)  # 1e-10 relative, below the default 1e-9
    assert not sc.is_reciprocal(a, b, tol=1e-12)
    # Amplitudes play no role.
    assert sc.is_reciprocal(-3.0 * a, 1e6 * b) and not sc.is_reciprocal(a, 1e6 * b, tol=1e-12)
    # Nor does the length unit (moment parts times 1e-3 or 1e3).
    for unit in (1e-3, 1e3):
        a2, b2 = np.r_[a[:3], unit * a[3:]], np.r_[b[:3], unit * b[3:]]
        assert sc.is_reciprocal(a2, b2) and not sc.is_reciprocal(a2, b2, tol=1e-12)
    # Batches broadcast; the Screw method agrees with the function.
    far = line([0.0, 0.0, 0.5], [0.0, 1.0, 0.0])
    out = sc.is_reciprocal(a, np.stack([b, far]))
    assert out.shape == (2,) and bool(out[0]) and not bool(out[1])
    assert sc.Screw.from_plucker(a).is_reciprocal(sc.Screw.from_plucker(b))


def test_two_infinite_pitches_are_always_reciprocal() -> None:
    assert sc.Screw.couple([1, 2, 3]).is_reciprocal(sc.Screw.prismatic([1, 2, 3]))
    assert sc.reciprocal_product(sc.Screw.couple([1, 0, 0]), sc.Screw.prismatic([1, 0, 0])) == 0.0


# ---- frames: adjoint, displaced, in_frame ---------------------------------------------------------
def test_adjoint_structure_by_hand() -> None:
    r = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # 90° about z
    p = np.array([1.0, 2.0, 3.0])
    ad = sc.screws.adjoint(r, p)
    np.testing.assert_array_equal(ad[:3, :3], r)
    np.testing.assert_array_equal(ad[3:, 3:], r)
    np.testing.assert_array_equal(ad[:3, 3:], np.zeros((3, 3)))
    px = np.array([[0, -3, 2], [3, 0, -1], [-2, 1, 0]], dtype=float)  # [p]× by hand
    np.testing.assert_array_equal(sc.screws.skew(p), px)
    np.testing.assert_allclose(ad[3:, :3], px @ r)


def test_displaced_revolute_by_hand() -> None:
    # Rotate the z axis through the origin by 90° about x (z -> −y), then translate by (1, 2, 3):
    # the revolute about −y through (1, 2, 3).
    c, s = 0.0, 1.0
    rx = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    moved = sc.Screw.revolute([0, 0, 0], [0, 0, 1]).displaced(rx, [1, 2, 3])
    np.testing.assert_allclose(moved.coords, sc.Screw.revolute([1, 2, 3], [0, -1, 0]).coords, atol=1e-15)
    # (1, 2, 3) × (0, −1, 0) = (2·0 − 3·(−1), 3·0 − 1·0, 1·(−1) − 2·0) = (3, 0, −1).
    np.testing.assert_allclose(moved.coords, [0, -1, 0, 3, 0, -1], atol=1e-15)
    assert type(moved) is sc.Twist


def test_in_frame_by_hand() -> None:
    # The vertical line through (1, 2, ·) seen from a frame at (1, 2, 0): the z axis of that frame.
    t = sc.Screw.revolute([1, 2, 3], [0, 0, 1])
    np.testing.assert_allclose(t.in_frame(np.eye(3), [1, 2, 0]).coords, [0, 0, 1, 0, 0, 0], atol=1e-15)
    # A frame rotated 90° about z (its x axis is world y): world z is still z, world x is −y there.
    rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    f = sc.Screw.force([0, 0, 0], [1, 0, 0]).in_frame(rz, [0, 0, 0])
    np.testing.assert_allclose(f.coords, [0, -1, 0, 0, 0, 0], atol=1e-15)


@settings(max_examples=40, deadline=None)
@given(unit_screws(bound=5.0), rigid_motions(size=1.0), rigid_motions(size=1.0))
def test_displaced_matches_the_hand_rule_and_in_frame_undoes_it(
    screw: tuple[np.ndarray, np.ndarray, float],
    m1: tuple[np.ndarray, np.ndarray],
    m2: tuple[np.ndarray, np.ndarray],
) -> None:
    x = sc.Screw.from_plucker(line(*screw))
    (r1, p1), (r2, p2) = m1, m2
    moved = x.displaced(r1, p1)
    scale = 1.0 + np.linalg.norm(p1) + np.linalg.norm(x.coords)
    np.testing.assert_allclose(moved.coords, move(x.coords, r1, p1), atol=1e-12 * scale)
    np.testing.assert_allclose(sc.screws.adjoint(r1, p1) @ x.coords, moved.coords, atol=1e-12 * scale)
    np.testing.assert_allclose(moved.in_frame(r1, p1).coords, x.coords, atol=1e-11 * scale)
    # Composition: Ad(R1, p1) Ad(R2, p2) = Ad(R1 R2, p1 + R1 p2).
    both = sc.screws.adjoint(r1, p1) @ sc.screws.adjoint(r2, p2)
    atol = 1e-12 * (scale + np.linalg.norm(p2))
    np.testing.assert_allclose(both, sc.screws.adjoint(r1 @ r2, p1 + r1 @ p2), atol=atol)
    # The moved screw has the same pitch (a rigid motion keeps the geometry).
    if math.isinf(screw[2]):
        assert math.isinf(moved.pitch)
    else:
        assert moved.pitch == pytest.approx(screw[2], abs=1e-9 * scale)


@settings(max_examples=40, deadline=None)
@given(st.lists(unit_screws(bound=3.0), min_size=2, max_size=2), rotations(), directions(), reals(0.0, 1e3))
def test_reciprocal_product_is_frame_invariant(
    pair: list[tuple[np.ndarray, np.ndarray, float]], rot: np.ndarray, u: np.ndarray, dist: float
) -> None:
    a = sc.Screw.from_plucker(line(*pair[0]))
    b = sc.Screw.from_plucker(line(*pair[1]))
    p = dist * u
    before = a.reciprocal_product(b)
    after = a.displaced(rot, p).reciprocal_product(b.displaced(rot, p))
    seen = a.in_frame(rot, p).reciprocal_product(b.in_frame(rot, p))
    tol = 1e-12 * (1.0 + dist) * (1.0 + np.linalg.norm(a.coords)) * (1.0 + np.linalg.norm(b.coords))
    assert after == pytest.approx(before, abs=tol)
    assert seen == pytest.approx(before, abs=tol)
    # In matrix form: Adᵀ Δ Ad = Δ.
    ad = sc.screws.adjoint(rot, p)
    np.testing.assert_allclose(ad.T @ sc.screws.DELTA @ ad, sc.screws.DELTA, atol=1e-12 * (1.0 + dist))


def test_displaced_batches_broadcast() -> None:
    rng = np.random.default_rng(3)
    pts = rng.uniform(-1, 1, (3, 2, 3))
    s = sc.Screw.revolute(pts, [0, 0, 1])
    # Pure translation by t: every axis moves by t.
    t = np.array([10.0, -20.0, 30.0])
    np.testing.assert_allclose(s.displaced(np.eye(3), t).coords, sc.Screw.revolute(pts + t, [0, 0, 1]).coords)
    # One rotation per screw (batch of rotations).
    rots = np.broadcast_to(np.eye(3), (3, 2, 3, 3))
    assert s.displaced(rots, np.zeros(3)).shape == (3, 2)


def test_screws_compare_by_value_and_hash_alike() -> None:
    z = [0.0, 0.0, 1.0]
    a, b = sc.Screw.revolute([1, 0, 0], z), sc.Screw.revolute([1.0, 0.0, 0.0], z)
    assert a == b and not (a != b) and hash(a) == hash(b) and len({a, b}) == 1
    assert a != sc.Screw.revolute([2, 0, 0], z)
    # the same numbers as a wrench are another value (a twist is no wrench), as is a plain Screw
    assert a != sc.Wrench(a.coords) and a != sc.Screw(a.coords)
    assert sc.Screw([0.0, 0, 0, 0, 0, 1]) == sc.Screw([-0.0, 0, 0, 0, 0, 1])
    assert hash(sc.Screw([0.0, 0, 0, 0, 0, 1])) == hash(sc.Screw([-0.0, 0, 0, 0, 0, 1]))
    # batches: equal only with the same shape and every number; never an array of booleans
    batch = sc.Screw(np.arange(12.0).reshape(2, 6))
    assert batch == sc.Screw(np.arange(12.0).reshape(2, 6))
    assert batch != sc.Screw(np.arange(12.0).reshape(2, 6) + [0, 0, 0, 0, 0, 1e-15])
    assert batch != sc.Screw(np.arange(12.0).reshape(1, 2, 6))
    assert (a == "not a screw") is False


def test_isclose_compares_within_a_tolerance() -> None:
    a = sc.Screw([1.0, 0, 0, 0, 2, 0])  # |a| = √5
    near = sc.Screw([1.0, 0, 0, 0, 2, 1e-10])
    assert a.isclose(near) is True  # |a − near| = 1e-10 <= SCREW_RTOL · √5 = 2.2e-9
    assert a.isclose(near, rtol=1e-11) is False
    assert a.isclose(near, rtol=0.0, atol=2e-10) is True
    assert a.isclose(a.scaled(2.0)) is False  # the amplitude counts
    pair = sc.Screw(np.stack([a.coords, near.coords + [0, 0, 0, 0, 0, 1.0]]))
    np.testing.assert_array_equal(pair.isclose(a), [True, False])
    with pytest.raises(ValueError, match="rtol"):
        a.isclose(near, rtol=-1.0)
