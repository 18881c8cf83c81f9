"""The mechanism data model: joints and their screws, legs, sub-loops, topologies, coordinates, bad input.

Joint screws are checked against the convention [s; r × s + h s] (STORM eq. 1) worked by hand.
"""

from __future__ import annotations

import math

import mechanism_models as models
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from storm_core import Cable, Joint, Leg, Mechanism, SubLoop

pytestmark = pytest.mark.numerics

X, Y, Z = np.eye(3)


# ---- joints ------------------------------------------------------------------------------------
def test_revolute_screw_is_axis_and_moment_of_the_line() -> None:
    # R about the line through (1, 2, 3) along z: [0,0,1; (1,2,3) × (0,0,1)] = [0,0,1; 2,-1,0]
    j = Joint.revolute([1, 2, 3], [0, 0, 2])
    assert j.dof == 1 and j.freedoms == ("R",)
    np.testing.assert_allclose(j.screws(), [[0, 0, 1, 2, -1, 0]])


def test_prismatic_is_infinite_pitch_and_ignores_point() -> None:
    j = Joint.prismatic([5, 5, 5], [3, 0, 4])
    np.testing.assert_allclose(j.screws(), [[0, 0, 0, 0.6, 0, 0.8]])
    np.testing.assert_allclose(j.point, [5, 5, 5])
    np.testing.assert_allclose(Joint.from_spec("P", axis=[0, 0, 1]).point, [0, 0, 0])  # default: origin
    with pytest.raises(TypeError):
        Joint.prismatic([0, 0, 1])  # type: ignore[call-arg]  # (point, axis), as every joint


def test_helical_adds_pitch_times_axis() -> None:
    # through (0, 1, 0) along x with pitch 0.25: s0 = (0,1,0) × (1,0,0) + 0.25 (1,0,0) = (0.25, 0, -1)
    j = Joint.helical([0, 1, 0], [1, 0, 0], 0.25)
    np.testing.assert_allclose(j.screws(), [[1, 0, 0, 0.25, 0, -1]])


def test_multi_dof_joints_expand_to_elementary_screws() -> None:
    p = np.array([1.0, 0.0, 0.0])
    c = Joint.cylindrical(p, Z)
    np.testing.assert_allclose(c.screws(), [[0, 0, 1, 0, -1, 0], [0, 0, 0, 0, 0, 1]])
    assert c.freedoms == ("R", "P")
    u = Joint.universal(p, X, Y)
    np.testing.assert_allclose(u.screws(), [[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 1]])
    s = Joint.spherical(p)
    np.testing.assert_allclose(s.screws()[:, :3], np.eye(3))
    np.testing.assert_allclose(s.screws()[:, 3:], np.cross(p, np.eye(3)))
    e = Joint.planar(p, Z, u=X)
    assert e.freedoms == ("P", "P", "R")
    np.testing.assert_allclose(e.screws(), [[0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 1, 0, -1, 0]])


def test_universal_second_axis_turns_with_the_first() -> None:
    # U at the origin, R(x) then R(y): after turning 90° about x the second axis y becomes z.
    u = Joint.universal([0, 0, 0], X, Y)
    s = u.screws([math.pi / 2, 0.3])
    np.testing.assert_allclose(s[0], [1, 0, 0, 0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(s[1], [0, 0, 1, 0, 0, 0], atol=1e-12)
    batch = u.screws(np.array([[0.0, 0.0], [math.pi / 2, 1.0]]))
    assert batch.shape == (2, 2, 6)
    np.testing.assert_allclose(batch[0, 1], [0, 1, 0, 0, 0, 0], atol=1e-12)


def test_planar_in_plane_axes_are_orthonormal_and_normal_to_n() -> None:
    e = Joint.planar([0, 0, 1], [1, 1, 1])
    u, v, n = e.axes
    np.testing.assert_allclose(e.axes @ e.axes.T, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(n, np.ones(3) / math.sqrt(3))
    np.testing.assert_allclose(np.cross(n, u), v, atol=1e-12)


def test_actuated_spec_selects_freedoms() -> None:
    assert Joint.cylindrical([0, 0, 0], Z, actuated="P").actuated == (False, True)
    assert Joint.cylindrical([0, 0, 0], Z, actuated=0).actuated == (True, False)
    assert Joint.spherical([0, 0, 0], actuated=[0, 2]).actuated == (True, False, True)
    assert Joint.universal([0, 0, 0], X, Y, actuated=True).actuated == (True, True)
    assert Joint.revolute([0, 0, 0], Z).actuated == (False,)
    with pytest.raises(ValueError, match=r"joint 'e' \(E\): actuated: 'P' does not name exactly one freedom"):
        Joint.planar([0, 0, 0], Z, name="e", actuated="P")
    with pytest.raises(ValueError, match="freedom index 3 out of range 0..1"):
        Joint.cylindrical([0, 0, 0], Z, actuated=3)


def test_limits_per_freedom() -> None:
    j = Joint.cylindrical([0, 0, 0], Z, limits=[(-1, 1), (0, 0.5)])
    np.testing.assert_allclose(j.limits, [[-1, 1], [0, 0.5]])
    np.testing.assert_array_equal(Joint.revolute([0, 0, 0], Z).limits, [[-np.inf, np.inf]])
    with pytest.raises(ValueError, match="lower <= upper"):
        Joint.revolute([0, 0, 0], Z, name="j", limits=(1, -1))


def test_inverse_reverses_and_negates_the_elementary_screws() -> None:
    u = Joint.universal([0, 1, 0], X, Z)
    idx, rows = u.inverse().elementary()
    assert idx == (1, 0)
    np.testing.assert_allclose(rows, -u.screws()[::-1])
    assert u.inverse().inverse() == u
    assert u.inverse() != u


def test_from_spec_matches_named_constructors() -> None:
    a = Joint.from_spec("u", point=[1, 2, 3], axis=X, axis2=Y, name="u1")
    b = Joint.universal([1, 2, 3], X, Y, name="u1")
    np.testing.assert_array_equal(a.screws(), b.screws())
    assert a.kind == "U"
    h = Joint.from_spec("H", point=[0, 0, 0], axis=Z, pitch=0.1)
    np.testing.assert_allclose(h.screws(), [[0, 0, 1, 0, 0, 0.1]])


# ---- bad joints ----------------------------------------------------------------------------------
def test_unknown_joint_type_names_the_joint() -> None:
    with pytest.raises(
        ValueError, match=r"joint 'j3' \(X\): unknown joint type 'X' \(expected one of R, P, H, C, U, S, E\)"
    ):
        Joint.from_spec("X", point=[0, 0, 0], axis=Z, name="j3")
    with pytest.raises(ValueError, match="unknown joint type 'Q'"):
        Joint("Q", np.zeros(3), np.zeros((1, 3)))


def test_zero_axis_names_the_joint_and_the_axis() -> None:
    with pytest.raises(ValueError, match=r"joint 'elbow' \(R\): axes\[0\]: zero-length direction"):
        Joint.revolute([0, 0, 0], [0, 0, 0], name="elbow")
    with pytest.raises(ValueError, match=r"joint 'n' \(E\): normal: zero-length direction"):
        Joint.planar([0, 0, 0], [0, 0, 0], name="n")


def test_universal_with_parallel_axes_is_rejected() -> None:
    with pytest.raises(ValueError, match=r"joint 'u' \(U\): axis1 and axis2 are parallel"):
        Joint.universal([0, 0, 0], [0, 0, 1], [0, 0, -3], name="u")


def test_other_bad_joint_input() -> None:
    with pytest.raises(ValueError, match=r"joint 'p' \(R\): point: contains NaN"):
        Joint.revolute([0, np.nan, 0], Z, name="p")
    with pytest.raises(ValueError, match="a helical joint needs a finite pitch"):
        Joint.helical([0, 0, 0], Z, math.inf)
    with pytest.raises(ValueError, match="only a helical joint has a pitch"):
        Joint("R", np.zeros(3), np.array([Z]), 0.5)
    with pytest.raises(ValueError, match="not independent"):
        Joint.spherical([0, 0, 0], axes=[X, Y, X + Y])
    with pytest.raises(ValueError, match="axis2: required for a U joint"):
        Joint.from_spec("U", point=[0, 0, 0], axis=X)


# ---- mechanisms ----------------------------------------------------------------------------------
def test_serial_chain_links_coordinates_and_names() -> None:
    m = models.arm_6r()
    assert m.topology == "serial"
    assert m.nq == 6 and m.n_joints == 6 and m.n_links == 7
    assert m.link_names == ("base", "link1", "link2", "link3", "link4", "link5", "link6")
    assert [c.name for c in m.coordinates] == ["q1", "q2", "q3", "q4", "q5", "q6"]
    assert m.index("q3") == 2
    assert m.program.closures.shape == (0, 2)


def test_parallel_auto_names_and_actuated_indices() -> None:
    m = models.three_rps()
    assert [leg.name for leg in m.legs] == ["leg1", "leg2", "leg3"]
    assert [j.name for j in m.legs[1].joints] == ["leg2.R1", "leg2.P2", "leg2.S3"]
    # R, P, S (3) per leg: 5 coordinates per leg; the P of each leg is actuated
    assert m.nq == 15
    np.testing.assert_array_equal(m.actuated_indices, [1, 6, 11])
    assert [c.name for c in m.coordinates[2:5]] == ["leg1.S3[0]", "leg1.S3[1]", "leg1.S3[2]"]
    # links: base, 2 per leg, platform
    assert m.n_links == 8 and m.n_joints == 9
    assert m.program.closures.shape == (2, 2)


def test_loop_is_split_into_two_legs_with_loop_order_coordinates() -> None:
    m = models.four_bar()
    assert m.topology == "loop"
    assert [c.name for c in m.coordinates] == ["crank", "A", "B", "rocker"]
    assert [j.name for j in m.legs[0].joints] == ["crank", "A"]
    assert [j.name for j in m.legs[1].joints] == ["rocker", "B"]
    assert all(j.inverted for j in m.legs[1].joints)
    assert m.link_names == ("base", "link1", "link2", "link3")
    assert m.n_links == 4 and m.n_joints == 4


def test_loop_platform_link_range() -> None:
    joints = [Joint.revolute([i, 0, 0], Z) for i in range(4)]
    with pytest.raises(ValueError, match="platform_link: must be in 1..3"):
        Mechanism.loop(joints, platform_link=4)


def test_subloop_links_and_names() -> None:
    m = models.delta()
    leg = m.legs[0]
    pa = leg.elements[2]
    assert isinstance(pa, SubLoop) and len(pa.branches) == 2
    assert [j.name for j in pa.branches[1]] == ["leg1.Pa.b2.R1", "leg1.Pa.b2.R2"]
    # per leg: upper arm, elbow bar, 2 rods, platform-side bar; plus base and platform
    assert m.n_links == 17 and m.n_joints == 21
    # closures: 3 parallelograms + 2 legs
    assert m.program.closures.shape == (5, 2)


def test_hybrid_carried_chain() -> None:
    m = models.exechon()
    assert m.topology == "hybrid"
    assert [j.name for j in m.carried] == ["wrist.S", "wrist.R"]
    assert m.link_names[-3:] == ("platform", "carried.link1", "carried.link2")
    assert m.nq == 4 + 4 + 5 + 4


def test_configuration_by_name() -> None:
    m = models.four_bar()
    np.testing.assert_allclose(m.configuration({"crank": 0.3, "B": -0.1}), [0.3, 0, -0.1, 0])
    with pytest.raises(ValueError, match="no coordinate named 'C'"):
        m.configuration({"C": 1.0})


def test_cables_are_data_on_links() -> None:
    m = models.planar_2r(cables=True)
    assert len(m.cables) == 4 and m.cables[2].link == 2
    np.testing.assert_allclose(m.cables[0].anchor, [-0.5, 1, 0])
    with pytest.raises(ValueError, match=r"cables\[0\]: link 3 out of range 1..2"):
        Mechanism.serial(list(m.legs[0].joints), cables=[Cable([0, 0, 0], [1, 0, 0], 3)])


# ---- bad mechanisms ------------------------------------------------------------------------------
def test_leg_with_no_joints_is_rejected() -> None:
    r = Joint.revolute([0, 0, 0], Z)
    with pytest.raises(ValueError, match=r"legs\[1\]: a leg needs at least one joint"):
        Mechanism.parallel([[r], []])
    with pytest.raises(ValueError, match=r"legs\[0\]: a leg needs at least one joint"):
        Mechanism((Leg(()),))


def test_bad_elements_and_names() -> None:
    r = Joint.revolute([0, 0, 0], Z, name="r")
    with pytest.raises(ValueError, match=r"legs\[0\]\[1\]: expected a Joint or a SubLoop, got str"):
        Mechanism.parallel([[r.renamed("a"), "R"]])  # type: ignore[list-item]
    with pytest.raises(ValueError, match="joint name 'r' is used twice"):
        Mechanism.parallel([[r], [r]])
    with pytest.raises(ValueError, match="needs at least two branches"):
        SubLoop.of([r], name="pa")
    with pytest.raises(ValueError, match=r"sub-loop 'pa': branches\[1\]: a branch needs at least one joint"):
        SubLoop.of([r], [], name="pa")
    with pytest.raises(ValueError, match="a serial chain needs at least one joint"):
        Mechanism.serial([])


@settings(max_examples=30, deadline=None)
@given(st.lists(st.sampled_from(["R", "P", "H", "C", "U", "S", "E"]), min_size=1, max_size=6))
def test_coordinates_count_every_freedom(kinds: list[str]) -> None:
    dof = {"R": 1, "P": 1, "H": 1, "C": 2, "U": 2, "S": 3, "E": 3}
    joints = [
        Joint.from_spec(
            k,
            point=[i, 0.5 * i, 0],
            axis=[0, 1, 1],
            axis2=[1, 0, 0],
            normal=[0, 0, 1],
            pitch=0.2 if k == "H" else 0.0,
        )
        for i, k in enumerate(kinds)
    ]
    m = Mechanism.serial(joints)
    assert m.nq == sum(dof[k] for k in kinds)
    assert m.program.n_steps == m.nq
    assert m.n_links == len(kinds) + 1
