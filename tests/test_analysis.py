"""Mobility and constraint analysis (STORM Sec. II-E, III) of mechanisms from the literature.

Each expected value is derived in the test from the geometry, with its source:
- four-bar as two 2R legs in space (paper Sec. III-A, Fig. 4);
- 3-RPS (Hunt 1983, "Structural kinematics of in-parallel-actuated robot-arms"): one constraint force per leg
  through the S centre parallel to the R axis, motion 1T2R; actuation force along the leg (Joshi & Tsai 2002);
- 3-UPU (Tsai 1996; constraint singularity at equal radii, Zlatanov, Bonev & Gosselin 2002): one couple per
  leg normal to both U axes;
- Delta (Clavel 1988): parallelogram sub-loops, couples only, 3T;
- spherical 3-RRR (Gosselin & Angeles 1989): three forces through the centre per leg, 3R;
- Bennett (1903), Sarrus (1853): over-constrained loops that CGK calls immobile;
- Exechon (paper Sec. III-C, Fig. 8): planar pencil of forces and a couple per RRPR leg, a force through the S
  centre for the SPR leg, 1T2R;
- planar 2R chain (paper Fig. 9a): twist 2-system, reciprocal 4-system containing the force along the link.
"""

from __future__ import annotations

import math
from dataclasses import replace

import mechanism_models as models
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from storm_core import Analysis, Joint, Mechanism, Screw, ScrewSystem, analyze, analyze_batch
from storm_core.analysis import cgk_count
from storm_core.analysis._recip import _svd_small
from storm_core.library import load_mechanism
from storm_core.screws import batch_reciprocal

pytestmark = pytest.mark.numerics

X, Y, Z = np.eye(3)
METHODS = ("svd", "cofactor", "exact")


def _force(point: object, direction: object) -> np.ndarray:
    return Screw.force(point, direction).coords


def _couple(direction: object) -> np.ndarray:
    return Screw.couple(direction).coords


def _spans(system: ScrewSystem, *rows: np.ndarray) -> bool:
    """``system`` is exactly the span of ``rows``."""
    return system.same_as(ScrewSystem(np.array(rows)))


# ---- closed chain: the planar four-bar (Sec. III-A) ----------------------------------------------
def test_four_bar_is_1R_and_spatial_cgk_says_minus_two() -> None:
    a = analyze(models.four_bar())
    assert (a.dof, a.motion_type, a.rotations, a.translations) == (1, "1R", 1, 0)
    # spatial CGK: 6 (4 links − 1 − 4 joints) + 4 = −2; planar: 3 (4 − 1 − 4) + 4 = 1
    assert a.cgk == -2 and a.cgk_disagrees
    assert cgk_count(models.four_bar(), "planar") == 1
    assert analyze(models.four_bar(), space="planar").cgk_disagrees is False
    # each 2R leg: two couples normal to z and two forces, along the link and along z (Fig. 4)
    o2, a_pt, b_pt, o4 = (
        np.array([0, 0, 0.0]),
        np.array([1, 2, 0.0]),
        np.array([4, 2.5, 0.0]),
        np.array([3.5, 0, 0.0]),
    )
    leg1, leg2 = a.legs
    assert leg1.twists.order == 2 and leg1.constraints.order == 4
    assert _spans(leg1.constraints, _couple(X), _couple(Y), _force(o2, a_pt - o2), _force(o2, Z))
    assert _spans(leg2.constraints, _couple(X), _couple(Y), _force(o4, b_pt - o4), _force(o4, Z))
    kinds = [d.kind for d in leg1.constraint_descriptions]
    assert kinds == ["couple", "couple", "force", "force"]
    # 4 + 4 constraints spanning a 5-system: 3 redundant
    assert a.platform_constraints.order == 5 and a.redundant_constraints == 3
    # the coupler turns about the instant centre: crank line y = 2x meets rocker line x = 3.5 + y/5
    centre = np.array([35 / 6, 35 / 3, 0.0])
    assert a.platform_twists.same_as(ScrewSystem(Screw.revolute(centre, Z).coords[None]))
    (d,) = a.platform_twist_descriptions
    assert (
        d.kind == "rotation" and d.text == "rotation about the axis through (5.833, 11.67, 0) along (0, 0, 1)"
    )
    assert a.mobility == 1 and a.idle_dof == 0
    assert a.actuation.rigid and not a.actuation.singular


def test_four_bar_actuation_singularity_when_coupler_and_rocker_align() -> None:
    # A, B, O4 collinear: with the crank locked, R(A) lies in the span of R(B), R(O4) (parallel axes through
    # collinear points), so the locked coupler can still turn about A: locked DOF 1 with one actuator.
    m = models.four_bar((0, 0), (1, 1), (3, 1), (4, 1))
    a = analyze(m)
    assert a.dof == 1
    assert a.actuation.locked_dof == 1 and a.actuation.singular and not a.actuation.rigid
    assert a.actuation.locked_twists.same_as(ScrewSystem(Screw.revolute([1, 1, 0], Z).coords[None]))
    regular = analyze(models.four_bar())
    assert regular.actuation.locked_dof == 0


# ---- 3-RPS ---------------------------------------------------------------------------------------
def test_three_rps_is_1T2R_with_one_force_per_leg() -> None:
    m = models.three_rps(1.0, 0.5, 1.0)
    a = analyze(m)
    assert (a.dof, a.motion_type) == (3, "1T2R")
    # CGK: 8 links, 9 joints, 15 freedoms: 6 (8 − 1 − 9) + 15 = 3, as the screw count
    assert a.cgk == 3 and not a.cgk_disagrees and a.redundant_constraints == 0
    forces = []
    for k, leg in enumerate(a.legs):
        t = 2 * math.pi * k / 3
        s_centre = np.array([0.5 * math.cos(t), 0.5 * math.sin(t), 1.0])
        tangent = np.array([-math.sin(t), math.cos(t), 0.0])
        forces.append(_force(s_centre, tangent))
        assert _spans(leg.constraints, forces[-1])
        (d,) = leg.constraint_descriptions
        assert d.kind == "force" and d.pitch == 0.0
        assert abs(abs(d.direction @ tangent) - 1) < 1e-12
        assert np.linalg.norm(np.cross(d.point - s_centre, tangent)) < 1e-12  # the line passes through S
        # actuation wrench: the force along the leg (through S and the base point on the R axis)
        (w,) = leg.actuation_descriptions
        base = np.array([math.cos(t), math.sin(t), 0.0])
        axis = (s_centre - base) / np.linalg.norm(s_centre - base)
        assert w.kind == "force" and abs(abs(w.direction @ axis) - 1) < 1e-12
        assert np.linalg.norm(np.cross(w.point - base, axis)) < 1e-12
    # the platform twists are the screws reciprocal to the three forces, all in the plane z = 1: the
    # translation along z and the rotations about x and y through (0, 0, 1)
    assert _spans(
        a.platform_twists,
        Screw.prismatic(Z).coords,
        Screw.revolute([0, 0, 1], X).coords,
        Screw.revolute([0, 0, 1], Y).coords,
    )
    assert [d.text for d in a.platform_twist_descriptions] == [
        "translation along (0, 0, 1)",
        "rotation about the axis through (0, 0, 1) along (1, 0, 0)",
        "rotation about the axis through (0, 0, 1) along (0, 1, 0)",
    ]
    assert a.actuation.rigid and a.actuation.n_actuated == 3


def test_three_rps_stays_1T2R_when_moved() -> None:
    m = models.three_rps()
    q = m.configuration({"leg1.P2": 0.1, "leg2.P2": -0.05, "leg3.P2": 0.02})
    q = m.close(q).q
    a = analyze(m, q)
    assert (a.dof, a.motion_type) == (3, "1T2R")
    assert a.closure_error <= 1e-12
    # each leg constraint still passes through its S centre (moved with the platform)
    g = m.step_displacements(q)
    for plan, leg in zip(m.leg_plans, a.legs, strict=True):
        s_centre = g[plan.end, :3, :3] @ m.legs[leg.index].joints[2].point + g[plan.end, :3, 3]
        (d,) = leg.constraint_descriptions
        assert np.linalg.norm(np.cross(d.point - s_centre, d.direction)) < 1e-9


# ---- 3-UPU ---------------------------------------------------------------------------------------
def test_three_upu_is_translational_with_couples() -> None:
    a = analyze(models.three_upu(1.0, 0.5, 1.0))
    assert (a.dof, a.motion_type) == (3, "3T")
    for k, leg in enumerate(a.legs):
        t = 2 * math.pi * k / 3
        d = np.array([-0.5 * math.cos(t), -0.5 * math.sin(t), 1.0])
        # couple normal to a_i (tangent) and b_i = d × a_i: along a_i × (d × a_i) = d (d ⟂ a_i)
        assert _spans(leg.constraints, _couple(d))
    assert _spans(a.platform_constraints, _couple(X), _couple(Y), _couple(Z))
    assert not a.constraint_singular


def test_three_upu_constraint_singularity_at_equal_radii() -> None:
    # equal radii: all legs vertical, b_i radial, every couple along z: the constraints span 1, DOF 5
    a = analyze(models.three_upu(1.0, 1.0, 1.0))
    assert a.dof == 5 and a.dof > 3 and a.motion_type == "3T2R"
    assert _spans(a.platform_constraints, _couple(Z))
    assert a.redundant_constraints == 2
    assert a.generic_dof == 3 and a.constraint_singular
    # just off the singularity: the couples are (ε cos θi, ε sin θi, 1) / √(1 + ε²); their normalized
    # singular values are √3 and ε √(3/2) (twice), so the order is 3 with margin ε / √2: near-singular
    eps = 1e-7
    b = analyze(models.three_upu(1.0, 1.0 + eps, 1.0))
    assert b.dof == 3 and b.near_singular and b.platform_decision.near_singular
    assert b.platform_decision.smallest_kept == pytest.approx(eps / math.sqrt(2), rel=1e-6)


def test_batched_analysis_flags_the_singular_configuration() -> None:
    m = models.three_upu(1.0, 1.0, 1.0)
    rng = np.random.default_rng(11)
    closed = m.close(1e-2 * rng.standard_normal((5, m.nq)), fixed=[])
    assert closed.converged.all()
    qs = np.concatenate([np.zeros((1, m.nq)), closed.q])
    batch = analyze_batch(m, qs)
    np.testing.assert_array_equal(batch.dof, [5, 3, 3, 3, 3, 3])
    np.testing.assert_array_equal(batch.constraint_singular, [True, False, False, False, False, False])


# ---- Delta ---------------------------------------------------------------------------------------
def test_delta_with_parallelograms_is_3T_and_cgk_is_wrong() -> None:
    m = models.delta()
    a = analyze(m)
    assert (a.dof, a.motion_type) == (3, "3T")
    # 17 links (base, 5 per leg, platform), 21 R joints: 6 (17 − 1 − 21) + 21 = −9
    assert a.cgk == -9 and a.cgk_disagrees and a.mobility == 3 and a.idle_dof == 0
    for g, leg in zip(models.delta_geometry(), a.legs, strict=True):
        # R(u) R(u) T R(u): couples normal to u (the parallelogram only translates, Clavel)
        u = g["u"]
        v, w = np.cross(u, Z), Z
        assert _spans(leg.constraints, _couple(v), _couple(w))
        assert all(d.kind == "couple" for d in leg.constraint_descriptions)
        (act,) = leg.actuation_descriptions
        # actuation force along the rods: in the plane of the elbow and platform axes, normal to the
        # parallelogram's translation n × d
        d = g["F"] - g["E"]
        assert act.kind == "force" and abs(abs(act.direction @ d / np.linalg.norm(d)) - 1) < 1e-9
    assert a.redundant_constraints == 3
    assert a.actuation.rigid


def test_delta_spherical_rods_count_the_spins_as_idle() -> None:
    a = analyze(models.delta(spherical=True))
    assert (a.dof, a.motion_type) == (3, "3T")
    # each S-S rod spins about its own axis: 6 idle freedoms; CGK 6 (11 − 1 − 15) + 39 = 9 = 3 + 6
    assert a.idle_dof == 6 and a.mobility == 9 and a.cgk == 9 and not a.cgk_disagrees
    for g, leg in zip(models.delta_geometry(), a.legs, strict=True):
        assert _spans(leg.constraints, _couple(g["n"]))  # normal to the parallelogram plane


def test_delta_stays_translational_along_a_motion() -> None:
    m = models.delta()
    q = np.zeros(m.nq)
    q[m.actuated_indices] = [0.05, -0.03, 0.02]
    q = m.close(q).q
    a = analyze(m, q)
    assert (a.dof, a.motion_type) == (3, "3T")
    platform = m.link_displacements(q)[m.link_names.index("platform")]
    np.testing.assert_allclose(platform[:3, :3], np.eye(3), atol=1e-9)  # a pure translation


# ---- spherical, over-constrained loops, serial --------------------------------------------------
def test_spherical_3rrr_is_3R_and_spatial_cgk_is_wrong() -> None:
    m = models.three_rrr_spherical()
    a = analyze(m)
    assert (a.dof, a.motion_type) == (3, "3R")
    # 8 links, 9 joints: spatial 6 (8 − 1 − 9) + 9 = −3, spherical 3 (8 − 1 − 9) + 9 = 3
    assert a.cgk == -3 and a.cgk_disagrees
    s = analyze(m, space="spherical")
    assert s.cgk == 3 and not s.cgk_disagrees
    o = [0.1, 0.2, 0.3]
    for leg in a.legs:
        assert _spans(leg.constraints, _force(o, X), _force(o, Y), _force(o, Z))
    assert a.redundant_constraints == 6


def test_bennett_is_mobile_though_cgk_says_minus_two() -> None:
    m, _ = models.bennett()
    a = analyze(m)
    assert a.dof == 1 and a.cgk == -2 and a.cgk_disagrees
    # two 2-systems of twists meet in one twist (Bennett's condition a / sin α = b / sin β)
    assert [leg.twists.order for leg in a.legs] == [2, 2]
    assert a.platform_constraints.order == 5
    # a 4R loop that breaks the condition is rigid
    alpha, beta = math.radians(40), math.radians(70)
    frames = [np.eye(4)]
    for t, length, tw in zip(
        models.bennett_angles(alpha, beta, 0.9), (1.0, 1.3, 1.0, 1.3), (alpha, beta, alpha, beta), strict=True
    ):
        frames.append(frames[-1] @ models.dh(t, length, tw))
    # (not closed as a loop, but the first three joints and the base joint give a generic 4R loop)
    joints = [Joint.revolute(f[:3, 3], f[:3, 2]) for f in frames[:4]]
    generic = analyze(Mechanism.loop(joints, platform_link=2))
    assert generic.dof == 0 and generic.motion_type == "0"


def test_sarrus_translates_and_cgk_says_zero() -> None:
    a = analyze(models.sarrus())
    # limb 1: rotation about x and translations in the yz plane; limb 2: about y, translations in xz: only z
    assert (a.dof, a.motion_type) == (1, "1T") and a.cgk == 0 and a.cgk_disagrees
    assert _spans(a.platform_twists, Screw.prismatic(Z).coords)


def test_6r_arm_is_3T3R() -> None:
    a = analyze(models.arm_6r())
    assert (a.dof, a.motion_type, a.cgk) == (6, "3T3R", 6)
    assert a.platform_constraints.order == 0
    # no actuators declared: locking nothing leaves all six
    assert a.actuation.locked_dof == 6 and not a.actuation.singular


def test_planar_2r_twists_and_reciprocal_four_system() -> None:
    a = analyze(models.planar_2r(1.0, 0.8))
    (leg,) = a.legs
    assert leg.twists.order == 2 and a.dof == 2
    c = a.platform_constraints
    assert c.order == 4
    # Fig. 9a: the force along the link (through both joint centres), plus the couples in the plane
    # and forces parallel to the axes
    assert c.contains(_force([0, 0, 0], X)) and c.contains(_force([1, 0, 0], X))
    assert c.contains(_couple(X)) and c.contains(_couple(Y)) and c.contains(_force([0.3, -2, 0], Z))
    assert not c.contains(_couple(Z)) and not c.contains(_force([0, 0, 0], Y))
    assert "force through (0.5, 0, 0) along (1, 0, 0)" in [d.text for d in a.platform_constraint_descriptions]


@pytest.mark.parametrize("driven", [0, 1, 2])
def test_planar_3r_reciprocal_screws_pass_through_the_other_two_joints(driven: int) -> None:
    # Fig. 9b: the reciprocal 3-system of a planar 3R chain is two couples in the plane and the force
    # normal to it; the screw reciprocal to all joints but one passes through the other two joint axes.
    pts = np.array([[0, 0, 0], [1, 0, 0], [1.8, 0.5, 0]], float)
    m = Mechanism.serial([Joint.revolute(p, Z, actuated=(i == driven)) for i, p in enumerate(pts)])
    a = analyze(m)
    assert a.dof == 3 and a.motion_type == "2T1R"
    assert _spans(a.platform_constraints, _couple(X), _couple(Y), _force([0, 0, 0], Z))
    (w,) = a.legs[0].actuation_descriptions
    others = np.delete(pts, driven, axis=0)
    line = (others[1] - others[0]) / np.linalg.norm(others[1] - others[0])
    assert w.kind == "force" and abs(abs(w.direction @ line) - 1) < 1e-12
    for p in others:
        assert np.linalg.norm(np.cross(p - w.point, line)) < 1e-12


def test_exechon_hybrid() -> None:
    a = analyze(models.exechon())
    assert (a.dof, a.motion_type) == (3, "1T2R")
    y, c1 = Y, np.array([-0.3, 0, 1.0])
    leg1, leg2, leg3 = a.legs
    # RRPR: a planar pencil of forces parallel to y meeting the base axis x, and the couple along y × x = −z
    assert _spans(leg1.constraints, _force([-0.6, 0, 0], y), _couple(Z))
    assert leg1.constraints.contains(_force([0.25, 0, 0], y))
    assert not leg1.constraints.contains(_force(c1, y))  # a y-force off the base axis is not a constraint
    # SPR: the force through the S centre parallel to the R axis (x)
    assert _spans(leg3.constraints, _force([0, 0.8, 0], X))
    assert [d.kind for d in leg1.constraint_descriptions] == ["couple", "force"]
    # 2 + 2 + 1 constraints, legs 1 and 2 share theirs up to the couple: 3 independent, 2 redundant
    assert a.platform_constraints.order == 3 and a.redundant_constraints == 2
    assert _spans(
        a.platform_twists,
        Screw.prismatic(Z).coords,
        Screw.revolute([0, 0, 0], X).coords,
        Screw.revolute([0, 0.8, 0], Y).coords,
    )
    # the wrist (S + R, 4 freedoms) completes the end effector: 3T3R, one freedom more than needed
    assert (a.end_effector_dof, a.end_effector_motion_type) == (6, "3T3R")
    assert a.mobility == 7 and a.idle_dof == 1
    assert a.end_effector_twists.order == 6
    assert a.actuation.rigid


# ---- method independence, batches, bad input ---------------------------------------------------
#: Mechanisms whose joint screws are exact rationals at the reference (integer points, axis-aligned axes).
EXACT_OK = {"four-bar", "2R", "Sarrus", "6R"}


@pytest.mark.parametrize(
    "name",
    ["four-bar", "2R", "3-RPS", "3-UPU", "Delta", "3-RRR spherical", "Bennett", "Sarrus", "6R", "Exechon"],
)
def test_results_do_not_depend_on_the_method(name: str) -> None:
    m = {
        "four-bar": models.four_bar,
        "2R": models.planar_2r,
        "3-RPS": models.three_rps,
        "3-UPU": models.three_upu,
        "Delta": models.delta,
        "3-RRR spherical": models.three_rrr_spherical,
        "Bennett": lambda: models.bennett()[0],
        "Sarrus": models.sarrus,
        "6R": models.arm_6r,
        "Exechon": models.exechon,
    }[name]()
    methods = METHODS if name in EXACT_OK else METHODS[:2]
    results: list[Analysis] = [analyze(m, method=meth) for meth in methods]  # type: ignore[arg-type]
    first = results[0]
    for r in results[1:]:
        assert (r.dof, r.motion_type, r.redundant_constraints, r.mobility, r.end_effector_dof) == (
            first.dof,
            first.motion_type,
            first.redundant_constraints,
            first.mobility,
            first.end_effector_dof,
        )
        assert r.platform_twists.same_as(first.platform_twists)
        assert r.platform_constraints.same_as(first.platform_constraints)
        assert r.actuation.locked_dof == first.actuation.locked_dof
        for a, b in zip(r.legs, first.legs, strict=True):
            assert a.constraints.same_as(b.constraints)
            assert [d.text for d in a.constraint_descriptions] == [d.text for d in b.constraint_descriptions]


def test_exact_method_refuses_inexact_coordinates() -> None:
    # unit axes such as (0.3, 1, 0)/|.| are irrational: the floats are not exactly concurrent, so exact
    # arithmetic finds the nine constraint forces of the spherical 3-RRR independent (rank 6, not 3).
    # The joints' points are spread along their axes (0.2 from the centre): with all nine at the centre
    # the mechanism is one point, computed about it, and its moments are exact zeros (rank 3 exactly).
    m = models.three_rrr_spherical()
    spread = Mechanism.parallel(
        [[replace(j, point=j.point + 0.2 * j.axes[0]) for j in leg.joints] for leg in m.legs], name="spread"
    )
    assert not spread.program.origin.any()
    with pytest.raises(
        ValueError, match="method: the exact rank 6 of a screw system differs from its numeric rank 3"
    ):
        analyze(spread, method="exact")
    exact = analyze(m, method="exact")  # about its centre: concurrent to the last bit
    assert (exact.dof, exact.motion_type) == (3, "3R")


def _random_closed(m: Mechanism, n: int, scale: float, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    q0 = np.zeros((n, m.nq))
    q0[:, m.actuated_indices] = scale * rng.standard_normal((n, m.actuated_indices.size))
    closed = m.close(q0)
    assert closed.converged.all()
    return closed.q


@pytest.mark.parametrize("build", [models.three_rps, models.delta, models.four_bar, models.exechon])
def test_batched_analysis_equals_one_at_a_time(build: object) -> None:
    m = build()  # type: ignore[operator]
    qs = _random_closed(m, 12, 0.05, 5)
    for method in ("svd", "cofactor"):
        batch = analyze_batch(m, qs, method=method)  # type: ignore[arg-type]
        assert len(batch) == 12
        for i in range(12):
            one = analyze(m, qs[i])
            assert batch.dof[i] == one.dof and batch.rotations[i] == one.rotations
            assert batch.motion_types[i] == one.motion_type
            np.testing.assert_array_equal(batch.leg_orders[i], [leg.twists.order for leg in one.legs])
            assert batch.redundant_constraints[i] == one.redundant_constraints
            assert batch.mobility[i] == one.mobility and batch.idle_dof[i] == one.idle_dof
            assert batch.locked_dof[i] == one.actuation.locked_dof
            assert batch.end_effector_dof[i] == one.end_effector_dof
            assert bool(batch.near_singular[i]) == one.near_singular
        assert batch.motion_type_counts == {analyze(m, qs[0]).motion_type: 12}


def test_analyze_rejects_open_loops_and_bad_arguments() -> None:
    m = models.four_bar()
    with pytest.raises(
        ValueError, match=r"q: the loops do not close \(error .*\); solve them first with mechanism.close"
    ):
        analyze(m, [0.3, 0, 0, 0])
    with pytest.raises(ValueError, match="method: must be one of svd, cofactor, exact, got 'qr'"):
        analyze(m, method="qr")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="method: must be one of svd, cofactor, got 'exact'"):
        analyze_batch(m, np.zeros((2, 4)), method="exact")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="space: must be one of spatial, planar, spherical"):
        analyze(m, space="flat")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"q: expected shape \(4,\) or \(N, 4\)"):
        analyze(m, np.zeros(3))
    with pytest.raises(ValueError, match="mechanism: expected a Mechanism"):
        analyze("four-bar")  # type: ignore[arg-type]
    # a batch reports open configurations instead of refusing them
    batch = analyze_batch(m, np.array([[0.0, 0, 0, 0], [0.3, 0, 0, 0]]))
    assert batch.closure_error[0] == 0.0 and batch.closure_error[1] > 0.1


def test_report_reads_like_the_paper() -> None:
    text = analyze(models.exechon()).report()
    assert "DOF 3 (1T2R)" in text and "end effector: DOF 6 (3T3R)" in text
    assert "constraint: couple about (0, 0, 1)" in text
    assert "constraint: force through (0, 0.8, 0) along (1, 0, 0)" in text


@settings(max_examples=60, deadline=None)
@given(
    st.integers(1, 8),
    st.integers(0, 6),
    st.integers(0, 2**31 - 1),
    st.sampled_from(["plain", "couple", "zero", "far", "concurrent"]),
)
def test_small_svd_path_decides_as_batch_reciprocal(k: int, rank: int, seed: int, shape: str) -> None:
    # _svd_small (the single-configuration path) must take the decisions of storm_core.batch_reciprocal
    rng = np.random.default_rng(seed)
    r = min(rank, k)
    rows = rng.standard_normal((k, r)) @ rng.standard_normal((r, 6)) if r else np.zeros((k, 6))
    if shape == "couple":
        rows[0, :3] = 0.0
    elif shape == "zero":
        rows[-1] = 0.0
    elif shape == "far":
        rows[:, 3:] *= 1e3
    elif shape == "concurrent":  # lines through one point far from the origin
        p = np.array([50.0, -20.0, 7.0])
        d = rng.standard_normal((k, 3))
        rows = np.concatenate([d, np.cross(p, d)], axis=1)
    mine = _svd_small(rows[None], 1e-9)
    ref = batch_reciprocal(rows[None])
    assert int(mine.order[0]) == int(ref.orders[0])
    n = 6 - int(mine.order[0])
    if n:
        assert ScrewSystem(mine.rows[0, :n]).same_as(ScrewSystem(ref.coords[0, :n]))
    assert (
        mine.kept[0] == pytest.approx(ref.smallest_kept[0], rel=1e-6) or mine.kept[0] == ref.smallest_kept[0]
    )
    assert mine.dropped[0] == pytest.approx(ref.largest_dropped[0], rel=1e-6, abs=1e-12)


def test_batch_without_actuation_keeps_the_mobility() -> None:
    m = models.three_rps()
    qs = _random_closed(m, 6, 0.05, 9)
    full, lean = analyze_batch(m, qs), analyze_batch(m, qs, actuation=False)
    np.testing.assert_array_equal(full.dof, lean.dof)
    np.testing.assert_array_equal(full.rotations, lean.rotations)
    np.testing.assert_array_equal(full.locked_dof, np.zeros(6))  # all three legs actuated: rigid
    assert not lean.actuation_singular.any()


def test_exact_method_on_the_delta_gives_the_translations() -> None:
    # Clavel's Delta (issue 12): the corners of its parallelograms are a parallelogram only to rounding (a
    # loop closes only to rounding), so the exact rank of a sub-loop's span ran one too high; there the
    # numeric decision rules. Hand values: the platform translates (3T), each leg's constraints are two
    # couples, given as unit screws
    a = analyze(load_mechanism("delta"), method="exact")
    assert (a.dof, a.motion_type) == (3, "3T")
    np.testing.assert_allclose(a.plat_rows[:, :3], 0.0, atol=1e-12)  # translations [0; v]
    np.testing.assert_allclose(np.linalg.norm(a.plat_rows[:, 3:], axis=1), 1.0, atol=1e-12)
    for leg in a.legs:
        rows = leg.constraint_rows
        assert rows.shape == (2, 6)
        np.testing.assert_allclose(rows[:, :3], 0.0, atol=1e-12)  # couples [0; m]
        np.testing.assert_allclose(np.linalg.norm(rows[:, 3:], axis=1), 1.0, atol=1e-12)
        assert all(d.kind == "couple" for d in leg.constraint_descriptions)


def test_batch_bases_of_the_3rps_at_its_reference() -> None:
    # analyze_batch(bases=True): the systems themselves, world coordinates. Hand values (Hunt 1983): each
    # 3-RPS leg leaves one constraint, a force through its spherical joint's centre parallel to its
    # revolute axis; the platform has three freedoms (1T2R), each reciprocal to all three forces
    m = load_mechanism("3-rps")
    res = analyze_batch(m, np.zeros((2, m.nq)), method="svd", bases=True)
    assert res.bases is not None
    assert (res.bases.platform_twists.shape, res.bases.leg_constraints.shape) == ((2, 6, 6), (2, 3, 6, 6))
    np.testing.assert_array_equal(res.leg_orders, 5)
    np.testing.assert_array_equal(res.dof, 3)
    forces = []
    for i, leg in enumerate(m.legs):
        axis, centre = leg.joints[0].axes[0], leg.joints[2].point
        f = res.bases.leg_constraints[0, i, 0]
        np.testing.assert_allclose(res.bases.leg_constraints[0, i, 1:], 0.0)  # one row, the rest zero
        assert abs(abs(f[:3] @ axis) - 1.0) <= 1e-12  # unit force along the revolute axis
        np.testing.assert_allclose(f[3:], np.cross(centre, f[:3]), atol=1e-12)  # through the centre
        forces.append(f)
    twists, w = res.bases.platform_twists[0, :3], np.array(forces)
    # every freedom reciprocal to every constraint (eq. 3)
    np.testing.assert_allclose(w[:, :3] @ twists[:, 3:].T + w[:, 3:] @ twists[:, :3].T, 0.0, atol=1e-12)
    np.testing.assert_array_equal(res.bases.platform_twists[:, 3:], 0.0)
    np.testing.assert_allclose(res.bases.leg_smallest_kept[0], res.bases.leg_smallest_kept[1])
