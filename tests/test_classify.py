"""Screw systems named by type (storm_core.screws.classify_system): every type of Table III and the special
systems of Hunt ch. 12 / Gibson and Hunt 1990, built by hand (eq. 1) in a local frame, then moved by a random
rigid motion and given a random length unit (m or mm); the type and its data are checked against the hand
values moved the same way."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
from strategies import couple, line, move, rodrigues, scale_moments

from storm_core.screws import ScrewSystem, classify_system

X, Y, Z = np.eye(3)
ORIGIN = np.zeros(3)
P = np.array([0.1, -0.2, 0.3])
A = 0.25  # a length of the constructions (metres)
H = 0.15  # a pitch (metres)


@dataclass(frozen=True)
class Case:
    """Rows ``(k, 6)`` in the local frame and the hand data of their type (local frame, metres)."""

    rows: list[np.ndarray]
    kind: str
    role: str = "wrench"
    point: np.ndarray | None = None  # the centre / common point, exactly
    axis: tuple[np.ndarray, np.ndarray] | None = None  # the type's point lies on this line (point, dir)
    plane: tuple[np.ndarray, np.ndarray] | None = None  # ... or in this plane (point, normal)
    normal: np.ndarray | None = None
    directions: tuple[np.ndarray, ...] = ()
    pitches: tuple[float, ...] | None = None  # sorted, finite ones (metres)


def _mixed(principal: list[np.ndarray]) -> list[np.ndarray]:
    """Another basis of the same system: a fixed invertible mix (upper triangular, unit diagonal)."""
    mix = np.triu(np.full((len(principal), len(principal)), 0.7)) + 0.3 * np.eye(len(principal))
    return list(mix @ np.array(principal))


def _principal_at(point: np.ndarray, pitches: tuple[float, float, float]) -> list[np.ndarray]:
    frame = rodrigues(np.array([1.0, 2.0, 2.0]) / 3.0, 0.7)
    return [line(point, frame[:, i], pitches[i]) for i in range(3)]


THETA = 1.1  # angle between the two lines of the skew cylindroid
CASES: dict[str, Case] = {
    "line": Case([line(P, X)], "line", axis=(P, X), directions=(X,), pitches=(0.0,)),
    "screw": Case([line(P, X, H)], "screw", axis=(P, X), directions=(X,), pitches=(H,)),
    "couple": Case([couple(Z)], "infinite_pitch", directions=(Z,)),
    "planar pencil of forces": Case([line(P, X), line(P, Y)], "planar_pencil_concurrent", point=P, normal=Z,
                                    pitches=(0.0, 0.0)),
    "planar pencil of pitch h": Case([line(P, X, H), line(P, X + Y, H)], "planar_pencil_concurrent", point=P,
                                     normal=Z, pitches=(H, H)),
    # Two lines at right angles, a apart: pitches -a/2 on (x + y), +a/2 on (x - y), centre a/2 z (by hand:
    # x = α[x; 0] + β[y; -a x] has h = -a αβ / (α² + β²), stationary at α = ±β).
    "cylindroid, perpendicular lines": Case([line(ORIGIN, X), line(A * Z, Y)], "cylindroid", point=A / 2 * Z,
                                            normal=Z, directions=(X + Y, X - Y), pitches=(-A / 2, A / 2)),
    # Lines at angle θ, a apart: h = -a sinθ αβ / (α² + 2αβ cosθ + β²): -(a/2) tan(θ/2) and (a/2) cot(θ/2),
    # on the bisectors, centre at a/2.
    "cylindroid, skew lines": Case(
        [line(ORIGIN, X), line(A * Z, np.array([math.cos(THETA), math.sin(THETA), 0.0]))], "cylindroid",
        point=A / 2 * Z, normal=Z,
        pitches=(-A / 2 * math.tan(THETA / 2), A / 2 / math.tan(THETA / 2))),
    "planar parallel pencil": Case([line(ORIGIN, Z), line(A * X, Z)], "planar_pencil_parallel",
                                   plane=(ORIGIN, Y), normal=Y, directions=(Z,), pitches=(0.0,)),
    "line with a couple along it": Case([line(P, Z), couple(Z)], "coaxial_all_pitches", axis=(P, Z),
                                        directions=(Z,)),
    # [z; 0] + t [0; (y + z)/√2]: axis through -t x/√2, along z: the plane y = 0.
    "parallel screws of varying pitch": Case([line(ORIGIN, Z), couple(Y + Z)], "parallel_varying_pitch",
                                             plane=(ORIGIN, Y), normal=Y, directions=(Z,)),
    "planar pencil of couples": Case([couple(X), couple(X + Y)], "planar_pencil_infinite", normal=Z),
    "bundle of forces": Case([line(P, X), line(P, Y), line(P, Z)], "bundle", point=P, pitches=(0.0,) * 3),
    "bundle of pitch h": Case([line(P, X, H), line(P, Y, H), line(P, Z + X, H)], "bundle", point=P,
                              pitches=(H,) * 3),
    "general 3-system": Case(_mixed(_principal_at(P, (-0.1, 0.05, 0.2))), "general_3_system", point=P,
                             pitches=(-0.1, 0.05, 0.2)),
    "3-system, two equal pitches": Case(_mixed(_principal_at(P, (0.05, 0.05, 0.2))),
                                        "3_system_two_equal_pitches", point=P, pitches=(0.05, 0.05, 0.2)),
    "planar field": Case([line(ORIGIN, X), line(ORIGIN, Y), line(A * Y, X)], "planar_field",
                         plane=(ORIGIN, Z), normal=Z, pitches=(0.0, 0.0)),
    "3-system with a normal couple": Case([line(P, X, -H), line(P, Y, H), couple(Z)],
                                          "3_system_normal_couple", plane=(P, Z), normal=Z, directions=(X, Y),
                                          pitches=(-H, H)),
    "3-system with one couple": Case([line(ORIGIN, X), line(ORIGIN, Y), couple(X + Z)], "3_system_one_couple",
                                     normal=Z),
    "all parallel lines": Case([line(ORIGIN, Z), couple(X), couple(Y)], "parallel_lines_all", directions=(Z,),
                               pitches=(0.0,)),
    "plane of parallel lines with a couple along them": Case(
        [line(P, Z), couple(Z), couple(Y)], "parallel_plane_axial_couple", plane=(P, Y), normal=Y,
        directions=(Z,)),
    "3-system with two couples": Case([line(ORIGIN, Z), couple(X), couple(Y + Z)], "3_system_two_couples",
                                      directions=(Z,)),
    "three couples": Case([couple(X), couple(Y), couple(Z)], "all_infinite_pitch"),
    # 4-systems through the reciprocal: Schoenflies twists (3T1R about z) are reciprocal to the couples
    # normal to z; lines through P with the lines in its plane z = P_z are reciprocal to the planar pencil.
    "schoenflies": Case([couple(X), couple(Y), couple(Z), line(P, Z)], "reciprocal_of_planar_pencil_infinite",
                        role="twist", normal=Z),
    "lines through a point and in a plane": Case(
        [line(P, X), line(P, Y), line(P, Z), line(P + A * X, Y)], "reciprocal_of_planar_pencil_concurrent",
        point=P, normal=Z),
    # 5-systems: lines meeting the x line through P (one parallel to it), reciprocal to a force on it;
    # lines normal to z, reciprocal to a couple along z.
    "every line meeting a line": Case(
        [line(P, Y), line(P, Z), line(P + A * X, Y), line(P + A * X, Z), line(P + A * Y, X)],
        "reciprocal_of_line", axis=(P, X), directions=(X,)),
    "every line normal to a direction": Case(
        [line(ORIGIN, X), line(ORIGIN, Y), line(A * Z, X), line(A * Z, Y), line(A * X, Y)],
        "reciprocal_of_infinite_pitch", directions=(Z,)),
    "empty": Case([], "empty"),
    "everything": Case([line(ORIGIN, X), line(ORIGIN, Y), line(ORIGIN, Z), couple(X), couple(Y), couple(Z)],
                       "everything"),
}


def _frame(seed: int) -> tuple[np.ndarray, np.ndarray, float]:
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=3)
    rot = rodrigues(axis / np.linalg.norm(axis), float(rng.uniform(-math.pi, math.pi)))
    unit = 1000.0 if seed % 2 else 1.0  # metres or millimetres
    return rot, rng.uniform(-2.0, 2.0, size=3) * unit, unit


def _same_direction(a: np.ndarray, b: np.ndarray) -> bool:
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    return bool(np.linalg.norm(np.cross(a, b)) < 1e-9 and abs(abs(a @ b) - 1.0) < 1e-9)


def _check_data(got, case: Case, rot: np.ndarray, shift: np.ndarray, unit: float) -> None:
    def world(p: np.ndarray) -> np.ndarray:
        return rot @ (np.asarray(p, float) * unit) + shift

    size = unit * (1.0 + float(np.linalg.norm(shift)) / unit)
    if case.point is not None:
        np.testing.assert_allclose(got.point, world(case.point), atol=1e-9 * size)
    if case.axis is not None:
        off = np.cross(got.point - world(case.axis[0]), rot @ case.axis[1])
        assert np.linalg.norm(off) < 1e-9 * size
    if case.plane is not None:
        assert abs(float((got.point - world(case.plane[0])) @ (rot @ case.plane[1]))) < 1e-9 * size
    if case.normal is not None:
        assert _same_direction(got.normal, rot @ case.normal)
    for d in case.directions:
        assert any(_same_direction(g, rot @ d) for g in got.directions), (d, got.directions)
    if case.pitches is not None:
        finite = np.sort(got.pitches[np.isfinite(got.pitches)])
        np.testing.assert_allclose(finite, np.sort(case.pitches) * unit, atol=1e-9 * unit)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
@pytest.mark.parametrize("name", list(CASES))
def test_type_and_data_in_a_random_frame_and_unit(name: str, seed: int) -> None:
    case = CASES[name]
    rot, shift, unit = _frame(seed)
    rows = np.array(case.rows).reshape(-1, 6)
    rows = move(scale_moments(rows, unit), rot, shift) if rows.size else rows
    got = classify_system(ScrewSystem(rows, case.role))
    assert got.kind == case.kind, got.text
    assert got.order == rows.shape[0]
    assert got.role == case.role
    _check_data(got, case, rot, shift, unit)
    assert got.margin.tol == 1e-9
    assert got.margin.slack <= got.margin.tol < got.margin.nearest
    assert got.special == (case.kind not in ("screw", "cylindroid", "general_3_system"))


def test_text_names_the_pencil_its_point_and_plane() -> None:
    got = classify_system(ScrewSystem(np.array([line(P, X), line(P, Y)]), "wrench"))
    assert got.text == "planar pencil of forces through (0.1, -0.2, 0.3) in the plane normal to (0, 0, 1)"
    twist = classify_system(ScrewSystem(np.array([line(P, X), line(P, Y)]), "twist"))
    assert twist.text.startswith("planar pencil of rotations through (0.1, -0.2, 0.3)")
    data = got.to_dict()
    assert data["kind"] == "planar_pencil_concurrent" and data["point"] == pytest.approx(list(P))
    assert data["normal"] == pytest.approx([0.0, 0.0, 1.0]) and data["pitches"] == [0.0, 0.0]


# ---- tolerance: a perturbation beyond tol makes a special system general, one within does not -------------
def _offset(rows: list[np.ndarray], eps: float) -> np.ndarray:
    """The last line moved by ``eps`` (relative to the construction's size, about 1) out of the common
    point: the lines no longer meet."""
    out = np.array(rows)
    s = out[-1, :3]
    out[-1, 3:] = np.cross(P + eps * np.cross(s, X + 2 * Y) / np.linalg.norm(np.cross(s, X + 2 * Y)), s)
    return out


@pytest.mark.parametrize(("name", "general"), [("planar pencil of forces", "cylindroid"),
                                                ("bundle of forces", "general_3_system")])
@pytest.mark.parametrize("seed", [0, 1])
def test_perturbation_beyond_tol_is_general_within_is_special(name: str, general: str, seed: int) -> None:
    case = CASES[name]
    rot, shift, unit = _frame(seed)
    for eps, kind in ((1e-6, general), (1e-13, case.kind)):
        rows = move(scale_moments(_offset(case.rows, eps), unit), rot, shift)
        got = classify_system(ScrewSystem(rows, "wrench"))
        assert got.kind == kind or (kind == "general_3_system" and got.kind.startswith("3_system")), got.text
        if kind == case.kind:
            assert 0.0 <= got.margin.slack <= 1e-9
        else:  # the margin says how close it is to the special type: of the order of the perturbation
            assert 1e-8 < got.margin.nearest < 1e-4 and "equal" in got.margin.nearest_type


def test_margin_of_a_general_cylindroid_names_the_nearest_special_type() -> None:
    got = classify_system(ScrewSystem(np.array([line(ORIGIN, X), line(A * Z, Y)]), "wrench"))
    # |ĥa − ĥb| = a / L with L the RMS distance of the two lines from their centroid (a/2): 2
    assert got.margin.nearest_type in ("equal principal pitches", "an infinite-pitch screw")
    assert got.margin.nearest > 0.1 and not got.margin.near_special


# ---- the reciprocal of each type is the type the literature gives (Hunt ch. 12) ---------------------------
@pytest.mark.parametrize(("name", "reciprocal_kind"), [
    ("bundle of forces", "bundle"),  # the lines through a point are self-reciprocal
    ("planar field", "planar_field"),  # the lines of a plane too
    ("all parallel lines", "parallel_lines_all"),  # rotations about every parallel axis, normal translations
    ("three couples", "all_infinite_pitch"),  # couples and translations
    ("general 3-system", "general_3_system"),  # the same principal axes, pitches negated
    ("planar pencil of couples", "reciprocal_of_planar_pencil_infinite"),  # 3T1R (Schoenflies)
    ("line", "reciprocal_of_line"),
    ("planar pencil of forces", "reciprocal_of_planar_pencil_concurrent"),
])
def test_reciprocal_types(name: str, reciprocal_kind: str) -> None:
    case = CASES[name]
    rot, shift, unit = _frame(5)
    system = ScrewSystem(move(scale_moments(np.array(case.rows), unit), rot, shift), "wrench")
    mine = classify_system(system)
    theirs = classify_system(system.reciprocal())
    assert theirs.kind == reciprocal_kind and theirs.role == "twist"
    if name == "general 3-system":
        np.testing.assert_allclose(np.sort(theirs.pitches), np.sort(-mine.pitches), atol=1e-9 * unit)
        np.testing.assert_allclose(theirs.point, mine.point, atol=1e-9 * unit * 10)
    if name in ("bundle of forces", "planar field", "planar pencil of forces"):
        if mine.normal is not None and np.all(np.isfinite(mine.normal)):
            assert _same_direction(theirs.normal, mine.normal)
    if name == "bundle of forces":
        np.testing.assert_allclose(theirs.point, mine.point, atol=1e-9 * unit * 10)


def test_five_system_reciprocal_to_a_force_holds_every_line_meeting_it() -> None:
    force = ScrewSystem(np.array([line(P, X)]), "wrench")
    five = force.reciprocal()
    assert classify_system(five).kind == "reciprocal_of_line"
    rng = np.random.default_rng(3)
    for _ in range(5):
        foot = P + rng.normal() * X
        assert five.contains(line(foot, rng.normal(size=3)))
    assert not five.contains(line(P + 0.1 * Y, Z))


def test_schoenflies_holds_every_translation_and_the_rotations_along_its_axis() -> None:
    four = ScrewSystem(np.array([couple(X), couple(Y)]), "wrench").reciprocal()
    got = classify_system(four)
    assert got.kind == "reciprocal_of_planar_pencil_infinite" and got.order == 4
    assert "every translation and the rotations about axes along (0, 0, 1)" in got.text
    for row in (couple(X + 2 * Y - Z), line(P, Z), line(-3 * P, Z)):
        assert four.contains(row)
    assert not four.contains(line(P, X))


def test_batch_classification_agrees_with_one_at_a_time() -> None:
    from storm_core.screws import classify_batch

    arr = np.array([CASES["planar pencil of forces"].rows, CASES["cylindroid, perpendicular lines"].rows,
                    CASES["planar parallel pencil"].rows])
    kinds = [t.kind for t in classify_batch(arr, "wrench")]
    assert kinds == ["planar_pencil_concurrent", "cylindroid", "planar_pencil_parallel"]
