"""Screw overlay geometry (storm_sim.render._overlay): Table I glyphs as lines and triangles, no OpenGL.

Every expected position below is derived by hand from the screw's axis (STORM eq. 1-2) and the
documented style parameters; the rendering itself is checked in tests/test_render.py.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from storm_core import Screw, ScrewSystem
from storm_sim import OverlayStyle, PencilOverlay, PlaneOverlay, ScrewOverlay
from storm_sim.render import build_primitives
from storm_sim.render._overlay import GeomType, Primitives
from storm_sim.render._primitives import frames, triangles

STYLE = OverlayStyle()
RED = STYLE.wrench_rgba
DARK = STYLE.twist_rgba
ORIGIN = np.zeros(3)


def vertices(p: Primitives) -> np.ndarray:
    """Triangle vertices ``(n, 3, 3)``: pos, pos + mat e_x · size0, pos + mat e_y · size1."""
    mats = p.mats.reshape(-1, 3, 3)
    return np.stack([p.positions, p.positions + mats[:, :, 0] * p.sizes[:, :1],
                     p.positions + mats[:, :, 1] * p.sizes[:, 1:2]], axis=1)


def line_ends(p: Primitives) -> tuple[np.ndarray, np.ndarray]:
    """Start and end points of the line primitives: pos and pos + size[2] · (mat e_z)."""
    mats = p.mats.reshape(-1, 3, 3)
    return p.positions, p.positions + mats[:, :, 2] * p.sizes[:, 2:3]


def of_type(p: Primitives, kind: GeomType) -> Primitives:
    m = p.types == int(kind)
    return Primitives(p.types[m], p.sizes[m], p.positions[m], p.mats[m], p.rgba[m], p.two_sided[m])


def test_geom_codes_are_mujocos() -> None:
    assert int(GeomType.LINE) == int(mujoco.mjtGeom.mjGEOM_LINE)
    assert int(GeomType.TRIANGLE) == int(mujoco.mjtGeom.mjGEOM_TRIANGLE)


def test_frames_are_rotations_with_the_given_z() -> None:
    z = np.array([[0, 0, 1.0], [1, 0, 0], [0.6, 0.8, 0], [1, 1, 1]])
    z /= np.linalg.norm(z, axis=1, keepdims=True)
    r = frames(z)
    assert np.allclose(r @ np.swapaxes(r, 1, 2), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(r), 1.0)
    assert np.allclose(r[:, :, 2], z)


def test_triangle_lands_on_its_vertices() -> None:
    v0, v1, v2 = np.array([[0.1, 0.2, 0.3]]), np.array([[0.5, -0.1, 0.3]]), np.array([[0.0, 0.7, 0.9]])
    tri = triangles(v0, v1, v2, np.array([[1, 0, 0, 1.0]]))
    assert np.allclose(vertices(tri)[0], np.stack([v0[0], v1[0], v2[0]]))
    normal = tri.mats.reshape(3, 3)[:, 2]
    expected = np.cross(v1[0] - v0[0], v2[0] - v0[0])
    assert np.allclose(normal, expected / np.linalg.norm(expected))


def test_zero_pitch_force_axis_and_curved_arrow() -> None:
    # A force through (0.2, 0, 0) along y; reference at the origin, so the segment is centred at
    # the axis point nearest the origin, (0.2, 0, 0); length 0.7 (style.axis_length x scale 1).
    ov = ScrewOverlay(Screw.force([0.2, 0, 0], [0, 1, 0]))
    assert ov.role == "wrench"
    p = ov.primitives(STYLE, 1.0, ORIGIN)
    lines = of_type(p, GeomType.LINE)
    assert lines.count == 1 + STYLE.arc_segments and of_type(p, GeomType.TRIANGLE).count == 2
    a, b = line_ends(lines)
    assert np.allclose(a[0], [0.2, -0.35, 0.0]) and np.allclose(b[0], [0.2, 0.35, 0.0])
    assert lines.sizes[0, 0] == STYLE.line_width
    assert np.allclose(p.rgba, np.array(RED, np.float32))
    # Arc: on the circle of radius 0.05 about the axis, centred at y = 0.6 x 0.35 = 0.21.
    centre = np.array([0.2, 0.21, 0.0])
    arc_a, arc_b = a[1:], b[1:]
    assert np.allclose(np.linalg.norm(arc_a - centre, axis=1), STYLE.arc_radius)
    assert np.allclose(arc_a[:, 1], 0.21) and np.allclose(arc_b[:, 1], 0.21)
    assert np.allclose(arc_a[1:], arc_b[:-1])  # a connected polyline
    # Right-hand rule about +y: consecutive radius vectors turn positively about the axis.
    turn = np.cross(arc_a - centre, arc_b - centre) @ np.array([0, 1.0, 0])
    assert np.all(turn > 0)
    # The arc spans arc_angle: angle between its first and last radius vectors.
    first, last = arc_a[0] - centre, arc_b[-1] - centre
    swept = math.atan2(np.cross(first, last) @ [0, 1, 0], first @ last) % (2 * math.pi)
    assert swept == pytest.approx(STYLE.arc_angle)


def test_twist_colour_and_role_from_type() -> None:
    assert ScrewOverlay(Screw.revolute([0, 0, 0], [0, 0, 1])).role == "twist"
    assert ScrewOverlay(np.array([0, 0, 1, 0, 0, 0.0])).role == "screw"
    assert ScrewOverlay(np.array([0, 0, 1, 0, 0, 0.0]), role="wrench").role == "wrench"
    sys = ScrewSystem(np.array([[0, 0, 1, 0, 0, 0.0], [0, 0, 0, 1, 0, 0.0]]), role="twist")
    ov = ScrewOverlay(sys)
    assert ov.role == "twist" and ov.screws.shape == (2, 6)
    p = ov.primitives(STYLE, 1.0, ORIGIN)
    assert np.allclose(p.rgba, np.array(DARK, np.float32))


def test_infinite_pitch_pyramid_at_the_anchor() -> None:
    # A couple about x drawn at the anchor (0, 0, 0.15): a segment from anchor - 0.35 x to the
    # pyramid base at anchor + (0.35 - 0.07) x, apex at anchor + 0.35 x, base side 0.05.
    anchor = np.array([0.0, 0.0, 0.15])
    p = ScrewOverlay(Screw.couple([1, 0, 0]), anchor=anchor).primitives(STYLE, 1.0, ORIGIN)
    line = of_type(p, GeomType.LINE)
    assert line.count == 1
    a, b = line_ends(line)
    assert np.allclose(a[0], anchor - [0.35, 0, 0]) and np.allclose(b[0], anchor + [0.28, 0, 0])
    tri = of_type(p, GeomType.TRIANGLE)
    assert tri.count == 6 and not np.any(tri.two_sided)
    v = vertices(tri).reshape(-1, 3)
    apex = anchor + [0.35, 0, 0]
    assert np.sum(np.all(np.isclose(v, apex), axis=1)) == 4  # the 4 side faces meet at the apex
    others = v[~np.all(np.isclose(v, apex), axis=1)]
    base = anchor + [0.28, 0, 0]
    assert np.allclose(others[:, 0], base[0])  # base corners in the plane x = 0.28
    assert np.allclose(np.linalg.norm(others - base, axis=1), 0.05 / math.sqrt(2))  # half-diagonal
    # Faces are lit outwards: normal · (face centre - pyramid centre) > 0.
    centroid = (4 * base + apex) / 5
    normals = tri.mats.reshape(-1, 3, 3)[:, :, 2]
    assert np.all(np.einsum("ij,ij->i", normals, vertices(tri).mean(1) - centroid) > 0)


@pytest.mark.parametrize(("pitch", "lead"), [(0.005, 2 * math.pi * 0.005), (0.001, 0.025), (-0.1, -0.08)])
def test_finite_pitch_helix_and_transparency(pitch: float, lead: float) -> None:
    # Table I: a finite pitch is the axis with a transparent curved arrow, drawn as a helix of 2.5 turns
    # (20 lines) of radius 0.05 about the axis, lead per turn 2π h clipped to 0.025 .. 0.08 (hand values
    # from the style's documented defaults), centred where the zero-pitch arc sits (0.6 x 0.35 = 0.21);
    # right-handed for h > 0; alpha 0.4 x 1.
    p = ScrewOverlay(Screw.helical([0, 0, 0], [0, 0, 1], pitch)).primitives(STYLE, 1.0, ORIGIN)
    assert np.allclose(p.rgba[:, 3], 0.4)
    lines = of_type(p, GeomType.LINE)
    assert lines.count == 1 + STYLE.helix_segments and of_type(p, GeomType.TRIANGLE).count == 2
    a, b = line_ends(lines)
    helix_a, helix_b = a[1:], b[1:]
    assert np.allclose(helix_a[1:], helix_b[:-1])  # a connected polyline
    assert np.allclose(np.linalg.norm(helix_a[:, :2], axis=1), STYLE.arc_radius)
    assert b[-1, 2] - a[1, 2] == pytest.approx(2.5 * lead)  # 2.5 turns of the lead
    assert (a[1, 2] + b[-1, 2]) / 2 == pytest.approx(0.21)
    turn = helix_a[:, 0] * helix_b[:, 1] - helix_a[:, 1] * helix_b[:, 0]  # counter-clockwise about +z
    assert np.all(turn > 0)
    assert np.all(np.sign(helix_b[:, 2] - helix_a[:, 2]) == np.sign(pitch))  # hand of the helix
    swept = np.arctan2(turn, np.vecdot(helix_a[:, :2], helix_b[:, :2])).sum()
    assert swept == pytest.approx(2 * math.pi * STYLE.helix_turns)


def test_finite_and_zero_pitch_glyphs_differ_at_a_glance() -> None:
    # Same axis, same role: the zero-pitch arc is one 270° turn in one plane, the finite-pitch curve
    # several turns spread along the axis.
    zero = of_type(ScrewOverlay(Screw.revolute([0, 0, 0], [0, 0, 1])).primitives(STYLE, 1.0, ORIGIN),
                   GeomType.LINE)
    finite = of_type(ScrewOverlay(Screw.helical([0, 0, 0], [0, 0, 1], 0.01)).primitives(STYLE, 1.0, ORIGIN),
                     GeomType.LINE)
    drawn = lambda p: float(p.sizes[1:, 2].sum())  # noqa: E731 — length of the curved part
    assert drawn(finite) > 2.5 * drawn(zero)
    assert np.ptp(line_ends(zero)[0][1:, 2]) == 0.0 and np.ptp(line_ends(finite)[0][1:, 2]) > 0.05


def test_helix_style_is_checked() -> None:
    with pytest.raises(ValueError, match="helix_lead_min"):
        OverlayStyle(helix_lead_min=0.2, helix_lead_max=0.1)
    with pytest.raises(ValueError, match="helix_segments"):
        OverlayStyle(helix_segments=0)


def test_glyph_sizes_follow_the_scale() -> None:
    small = ScrewOverlay(Screw.force([0, 0, 0], [1, 0, 0])).primitives(STYLE, 1.0, ORIGIN)
    big = ScrewOverlay(Screw.force([0, 0, 0], [1, 0, 0])).primitives(STYLE, 3.0, ORIGIN)
    assert np.allclose(big.positions, 3.0 * small.positions)
    big_lines, small_lines = of_type(big, GeomType.LINE), of_type(small, GeomType.LINE)
    assert np.allclose(big_lines.sizes[:, 2], 3.0 * small_lines.sizes[:, 2])
    # Line widths are pixels: they follow pixel_scale, not the scale.
    assert np.allclose(big_lines.sizes[:, 0], small_lines.sizes[:, 0])
    wide = ScrewOverlay(Screw.force([0, 0, 0], [1, 0, 0])).primitives(STYLE, 1.0, ORIGIN, pixel_scale=2.0)
    assert np.allclose(of_type(wide, GeomType.LINE).sizes[:, 0], 2.0 * small_lines.sizes[:, 0])


def test_explicit_length_in_metres() -> None:
    p = ScrewOverlay(Screw.force([0, 0, 0], [1, 0, 0]), length=2.0).primitives(STYLE, 0.1, ORIGIN)
    a, b = line_ends(of_type(p, GeomType.LINE))
    assert np.allclose(a[0], [-1, 0, 0]) and np.allclose(b[0], [1, 0, 0])


def in_plane_angles(members: np.ndarray, e1: np.ndarray, e2: np.ndarray) -> np.ndarray:
    d = members[:, :3] / np.linalg.norm(members[:, :3], axis=1, keepdims=True)
    return np.sort(np.arctan2(d @ e2, d @ e1) % math.pi)


def test_planar_pencil_is_an_even_fan_through_the_point() -> None:
    point, normal = np.array([0.2, -0.1, 0.4]), np.array([1.0, 0.0, 0.0])
    pencil = PencilOverlay.planar(point, normal, count=6)
    members = pencil.members(STYLE, 1.0, ORIGIN)
    assert members.shape == (6, 6)
    s, s0 = members[:, :3], members[:, 3:]
    assert np.allclose(s @ normal, 0.0, atol=1e-12)  # in the plane
    assert np.allclose(s0, np.cross(point, s), atol=1e-12)  # zero pitch, through the point (eq. 1, h = 0)
    angles = in_plane_angles(members, np.array([0, 1.0, 0]), np.array([0, 0, 1.0]))
    assert np.allclose(np.diff(angles), math.pi / 6)


def test_pencil_from_a_skew_basis_is_still_even() -> None:
    # Two forces through p at 20 degrees: the fan must not bunch up near the two given lines.
    p = np.array([0.0, 0.0, 1.0])
    t = math.radians(20)
    basis = Screw.force(np.stack([p, p]), [[1, 0, 0], [math.cos(t), math.sin(t), 0]]).coords
    members = PencilOverlay(basis, count=9).members(STYLE, 1.0, ORIGIN)
    angles = in_plane_angles(members, np.array([1.0, 0, 0]), np.array([0, 1.0, 0]))
    assert np.allclose(np.diff(angles), math.pi / 9)
    assert np.allclose(members[:, 3:], np.cross(p, members[:, :3]), atol=1e-12)
    assert np.allclose(PencilOverlay(basis).common_point(ORIGIN), p, atol=1e-5)


def test_bundle_members_pass_through_the_point() -> None:
    point = np.array([1.0, 2.0, 3.0])
    bundle = PencilOverlay.bundle(point, role="twist")
    members = bundle.members(STYLE, 1.0, ORIGIN)
    assert members.shape == (STYLE.bundle_count, 6)
    assert np.allclose(members[:, 3:], np.cross(point, members[:, :3]), atol=1e-12)
    d = members[:, :3] / np.linalg.norm(members[:, :3], axis=1, keepdims=True)
    cos = np.abs(d @ d.T) - np.eye(len(d))
    assert cos.max() < 0.95  # distinct lines, no two within ~18 degrees


def test_parallel_pencil_members_are_parallel_lines_in_the_plane() -> None:
    # Forces along z through (0,0,0) and (1,0,0): their span holds the parallel lines along z in the
    # plane y = 0 (direction parts dependent, so the 6-vector metric is used) and a couple about y.
    basis = Screw.force([[0, 0, 0], [1, 0, 0]], [0, 0, 1]).coords
    pencil = PencilOverlay(basis, count=7)
    members = pencil.members(STYLE, 1.0, ORIGIN)
    s = members[:, :3]
    finite = np.linalg.norm(s, axis=1) > 1e-9
    assert np.allclose(np.cross(s[finite], [0, 0, 1]), 0.0, atol=1e-12)
    points = Screw(members[finite]).point
    assert np.allclose(points[:, 1], 0.0, atol=1e-12)
    prims = pencil.primitives(STYLE, 1.0, ORIGIN)
    assert prims.count >= 7


def test_plane_is_two_triangles_with_the_given_corners() -> None:
    plane = PlaneOverlay([0, 0, 1.0], [0, 0, 2.0], size=0.5, u=[1, 1, 0])
    p = plane.primitives(STYLE, 1.0, ORIGIN)
    assert p.count == 2 and np.all(p.two_sided)
    assert np.allclose(p.rgba, np.array(STYLE.plane_rgba, np.float32))
    v = np.unique(np.round(vertices(p).reshape(-1, 3), 12), axis=0)
    r = 0.5 * math.sqrt(2)  # corners p ± 0.5 u ± 0.5 (n × u), u = (1,1,0)/√2
    expected = np.array([[r, 0, 1], [-r, 0, 1], [0, r, 1], [0, -r, 1]])
    assert np.allclose(np.sort(v, axis=0), np.sort(expected, axis=0), atol=1e-12)


def test_plane_through_points() -> None:
    plane = PlaneOverlay.through_points([0, 0, 0], [1, 0, 0], [0, 1, 0])
    assert np.allclose(plane.normal, [0, 0, 1]) and np.allclose(plane.point, [1 / 3, 1 / 3, 0])
    with pytest.raises(ValueError, match="collinear"):
        PlaneOverlay.through_points([0, 0, 0], [1, 0, 0], [2, 0, 0])


def test_two_sided_triangles_turn_to_the_eye() -> None:
    p = PlaneOverlay([0, 0, 0], [0, 0, 1.0], size=1.0).primitives(STYLE, 1.0, ORIGIN)
    for eye, sign in (([0, 0, 5.0], 1.0), ([0, 0, -5.0], -1.0)):
        turned = p.facing(eye)
        normals = turned.mats.reshape(-1, 3, 3)[:, :, 2]
        assert np.allclose(normals, [0, 0, sign])
        # Same triangles: the vertex sets are unchanged.
        assert np.allclose(np.sort(vertices(turned).reshape(-1, 3), axis=0),
                           np.sort(vertices(p).reshape(-1, 3), axis=0))


def test_build_batches_all_overlays() -> None:
    items = [ScrewOverlay(Screw.force([0, 0, 0], [1, 0, 0])), PlaneOverlay([0, 0, 0], [0, 0, 1]),
             PencilOverlay.planar([0, 0, 0], [0, 0, 1], count=5)]
    p = build_primitives(items, STYLE, 1.0, ORIGIN)
    assert p.count == (1 + STYLE.arc_segments + 2) + 5 + 2
    with pytest.raises(ValueError, match=r"overlays\[1\]"):
        build_primitives([items[0], "not an overlay"], STYLE, 1.0, ORIGIN)  # type: ignore[list-item]


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: ScrewOverlay(np.zeros((2, 6))), "row 0 is the zero 6-vector"),
        (lambda: ScrewOverlay(np.ones((2, 5))), r"expected shape \(k, 6\)"),
        (lambda: ScrewOverlay(np.array([1, 0, 0, 0, 0, np.nan])), "NaN"),
        (lambda: ScrewOverlay(np.ones(6), role="force"), "role"),
        (lambda: ScrewOverlay(np.ones(6), anchor=[0, 0]), "anchor"),
        (lambda: ScrewOverlay(np.ones(6), length=-1.0), "length"),
        (lambda: ScrewOverlay(np.ones(6), rgba=(1, 0, 0, 2)), "rgba"),
        (lambda: PlaneOverlay([0, 0, 0], [0, 0, 0]), "normal: zero-length"),
        (lambda: PlaneOverlay([0, 0, 0], [0, 0, 1], u=[0, 0, 3]), "u: must not be parallel"),
        # float64 (3,) arrays take a shortcut through the checks: still checked
        (lambda: PlaneOverlay(np.array([0.0, np.inf, 0.0]), np.array([0.0, 0.0, 1.0])),
         "point: must be 3 finite"),
        (lambda: PlaneOverlay(np.zeros(3), np.array([0.0, np.nan, 1.0])), "normal: must be 3 finite"),
        (lambda: PlaneOverlay(np.zeros(3), np.zeros(3)), "normal: zero-length"),
        (lambda: PlaneOverlay(np.zeros(4), np.array([0.0, 0.0, 1.0])), "point: must be 3 finite"),
        (lambda: PencilOverlay.planar(np.array([np.nan, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])), "point"),
        (lambda: PencilOverlay.planar(np.zeros(3), np.zeros(3)), "normal: zero-length"),
        (lambda: PencilOverlay.planar(np.zeros(3), np.array([0.0, 0.0, 1.0]), role="force"), "role"),
        (lambda: ScrewOverlay.from_axes(np.zeros((2, 3)), [[0, 0, 1.0], [np.inf, 0, 0]], 0.0), "finite"),
        (lambda: ScrewOverlay.from_axes(np.zeros((1, 3)), [[0, 0, 1.0]], math.nan),
         "pitches: must be numbers"),
        (lambda: ScrewOverlay.from_axes(np.zeros((1, 3)), [[0, 0, 1.0]], 0.0,
                                        anchor=np.array([0.0, np.inf, 0])), "anchor"),
        (lambda: PencilOverlay(np.eye(6)[:1]), "a pencil needs 2 screws"),
        (lambda: PencilOverlay(np.array([[1, 0, 0, 0, 0, 0], [2, 0, 0, 0, 0, 0.0]])), "linearly dependent"),
        (lambda: PencilOverlay(np.eye(6)[:2], count=0), "count"),
        (lambda: OverlayStyle(finite_alpha=1.5), "style.finite_alpha"),
        (lambda: OverlayStyle(arc_segments=0), "style.arc_segments"),
        (lambda: OverlayStyle(wrench_rgba=(1, 0, 0)), "style.wrench_rgba"),
        (lambda: OverlayStyle(line_width=0.0), "style.line_width"),
    ],
)
def test_bad_input_names_the_argument(make, match: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match=match):
        make()


unit3 = st.tuples(*[st.floats(-1, 1)] * 3).map(np.array).filter(lambda v: np.linalg.norm(v) > 0.1)
point3 = st.tuples(*[st.floats(-3, 3)] * 3).map(np.array)


@settings(max_examples=60, deadline=None)
@given(point=point3, direction=unit3, pitch=st.one_of(st.just(0.0), st.floats(-2, 2)), ref=point3,
       amplitude=st.floats(0.01, 100))
def test_axis_segment_lies_on_the_screw_axis(point, direction, pitch, ref, amplitude) -> None:  # type: ignore[no-untyped-def]
    # Whatever the screw and its amplitude, the axis segment lies on the line through `point` along
    # `direction` (eq. 1) and is centred at the foot of the perpendicular from the reference point.
    coords = amplitude * Screw.from_axis(point, direction, pitch).coords
    rows = ScrewOverlay(coords, anchor=ref).primitives(STYLE, 1.0, ORIGIN)
    a, b = line_ends(of_type(rows, GeomType.LINE))
    u = direction / np.linalg.norm(direction)
    tol = 1e-9 * (1 + np.linalg.norm(point) + np.linalg.norm(ref))
    for q in (a[0], b[0]):
        assert np.linalg.norm(np.cross(q - point, u)) < tol
    mid = (a[0] + b[0]) / 2
    assert abs((mid - ref) @ u) < tol
    assert np.linalg.norm(b[0] - a[0]) == pytest.approx(STYLE.axis_length)


screw6 = st.tuples(*[st.floats(-5, 5)] * 6).map(np.array).filter(lambda v: np.linalg.norm(v) > 1e-3)


@settings(max_examples=80, deadline=None)
@given(rows=st.lists(screw6, min_size=1, max_size=5), zero_s=st.booleans(), zero_h=st.booleans())
def test_batched_classification_agrees_with_storm_core(rows, zero_s, zero_h) -> None:  # type: ignore[no-untyped-def]
    # The glyph code classifies screws in one pass; it must match storm_core.Screw exactly, including
    # couples/translations ([0; s], forced here by zero_s) and zero pitch (forced by zero_h).
    from storm_core import ScrewKind
    from storm_sim.render._glyphs import _classify

    coords = np.array(rows, dtype=float)
    if zero_s:
        coords[0, :3] = 0.0
        coords[0, 3:] += [1.0, 0, 0]
    if zero_h and np.linalg.norm(coords[-1, :3]) > 0:
        s = coords[-1, :3]
        coords[-1, 3:] -= (s @ coords[-1, 3:]) / (s @ s) * s  # remove the pitch part
    direction, point, pitch, code = _classify(coords)
    ref = Screw(coords)
    kinds = {ScrewKind.ZERO: 0, ScrewKind.FINITE: 1, ScrewKind.INFINITE: 2}
    assert code.tolist() == [kinds[k] for k in np.atleast_1d(np.asarray(ref.kind, dtype=object))]
    assert np.allclose(direction, ref.direction)
    assert np.allclose(np.nan_to_num(point, nan=7.0), np.nan_to_num(ref.point, nan=7.0))
    assert np.allclose(np.where(np.isinf(pitch), 7.0, pitch),
                       np.where(np.isinf(ref.pitch), 7.0, np.atleast_1d(ref.pitch)))


def test_plane_corners_match_its_triangles() -> None:
    plane = PlaneOverlay([0.3, -0.2, 0.5], [1.0, 2.0, 2.0])
    corners = plane.corners(STYLE, 2.0)
    tri = vertices(plane.primitives(STYLE, 2.0, ORIGIN))
    assert np.allclose(tri[0], corners[[0, 1, 2]]) and np.allclose(tri[1], corners[[0, 2, 3]])
    assert np.allclose((corners - plane.point) @ plane.normal, 0.0)  # in the plane
    assert np.allclose(np.linalg.norm(corners - plane.point, axis=1), STYLE.plane_size * 2.0 * math.sqrt(2))


@settings(max_examples=40, deadline=None)
@given(points=st.lists(point3, min_size=1, max_size=6), data=st.data())
def test_from_axes_matches_screw_from_axis(points, data) -> None:  # type: ignore[no-untyped-def]
    # ScrewOverlay.from_axes is eq. 1 batched: row i must be Screw.from_axis(point_i, dir_i, h_i),
    # infinite pitch [0; ±u] included; and the glyphs drawn from the axes it knows must be those
    # drawn from the same coordinates read back by _classify (line frames up to a turn about z).
    k = len(points)
    dirs = data.draw(st.lists(unit3, min_size=k, max_size=k))
    pitches = data.draw(st.lists(st.sampled_from([0.0, math.inf, -math.inf, 0.05, -0.3, 1e-13]),
                                 min_size=k, max_size=k))
    ov = ScrewOverlay.from_axes(np.array(points), np.array(dirs), np.array(pitches), role="twist")
    want = np.stack([Screw.from_axis(p, d, h).coords for p, d, h in zip(points, dirs, pitches, strict=True)])
    assert ov.role == "twist" and np.allclose(ov.screws, want, rtol=0.0, atol=1e-12)
    fast = ov.primitives(STYLE, 1.0, ORIGIN)
    slow = ScrewOverlay(want, role="twist").primitives(STYLE, 1.0, ORIGIN)
    assert np.array_equal(fast.types, slow.types)
    assert np.allclose(fast.positions, slow.positions, atol=1e-9)
    assert np.allclose(fast.sizes, slow.sizes, atol=1e-9) and np.allclose(fast.rgba, slow.rgba)
    tri = fast.types == int(GeomType.TRIANGLE)
    assert np.allclose(fast.mats[tri], slow.mats[tri], atol=1e-9)
    assert np.allclose(fast.mats[~tri][:, 2::3], slow.mats[~tri][:, 2::3], atol=1e-9)  # line directions


def test_from_axes_bad_input() -> None:
    with pytest.raises(ValueError, match="directions: row 1 is zero-length"):
        ScrewOverlay.from_axes(np.zeros((2, 3)), [[0, 0, 1.0], [0, 0, 0]], 0.0)
    with pytest.raises(ValueError, match="points: expected shape"):
        ScrewOverlay.from_axes(np.zeros((3, 3)), np.eye(3)[:2], 0.0)
    with pytest.raises(ValueError, match="pitches"):
        ScrewOverlay.from_axes(np.zeros((2, 3)), np.eye(3)[:2], [0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="finite"):
        ScrewOverlay.from_axes([[0, 0, np.nan]], [[0, 0, 1.0]], 0.0)


def test_facing_in_the_build_equals_facing_after() -> None:
    items = [ScrewOverlay(Screw.force([0, 0, 0], [1, 0, 0])), PlaneOverlay([0, 0, 0], [0, 0.3, 1]),
             PlaneOverlay([0, 1, 0], [1, 0, 0], u=[0, 1, 1])]
    for eye in ([0, 0, 5.0], [0, 0, -5.0], [3.0, -1.0, 0.5]):
        after = build_primitives(items, STYLE, 1.0, ORIGIN).facing(eye)
        during = build_primitives(items, STYLE, 1.0, ORIGIN, eye=eye)
        assert np.allclose(after.mats, during.mats) and np.allclose(after.positions, during.positions)
        normals = during.mats.reshape(-1, 3, 3)[during.two_sided][:, :, 2]
        to_eye = np.asarray(eye) - during.positions[during.two_sided]
        assert np.all(np.einsum("ij,ij->i", normals, to_eye) >= -1e-12)  # none turned away (edge-on: 0)
