"""Joint-rate couplings (a URDF mimic joint, an MJCF polynomial joint equality): ``Σ c_i q̇_i = 0`` removes
one freedom. Expected DOFs are derived by hand in the comments; the coupled leg's twist system is
checked against an independent rank of the hand-substituted screws."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from storm_core import Coupling, Joint, Mechanism, analyze, analyze_batch
from storm_core.analysis import cgk_count
from storm_core.analysis._fast import fast_batch
from storm_core.analysis._single import plan_of
from storm_core.io import load_urdf

pytestmark = pytest.mark.numerics


def planar_3r() -> list[Joint]:
    """Three parallel z axes through (0,0,0), (1,0,0), (2,0,0): a planar 3R chain (2T1R, 3 DOF off the
    straight pose)."""
    return [Joint.revolute([float(i), 0.0, 0.0], [0.0, 0.0, 1.0], name=f"J{i + 1}") for i in range(3)]


def spatial_6r() -> list[Joint]:
    """A general 6R arm (no two axes parallel or meeting): 6 DOF."""
    rng = np.random.default_rng(7)
    return [Joint.revolute(rng.normal(size=3), rng.normal(size=3), name=f"J{i + 1}") for i in range(6)]


Q_PLANAR = np.array([0.3, -0.7, 1.1])  # a bent pose (the straight q = 0 is singular)


def test_mimic_in_a_planar_chain_removes_one_freedom() -> None:
    free = Mechanism.serial(planar_3r())
    coupled = free.with_couplings([Coupling.mimic("J3", "J2", 2.0)])
    assert analyze(free, Q_PLANAR).dof == 3
    a = analyze(coupled, Q_PLANAR)
    # the chain moves by q1, q2 only (q3 = 2 q2): 1T1R in the plane at a generic pose
    assert (a.dof, a.mobility, a.idle_dof, a.motion_type) == (2, 2, 0, "1T1R")
    assert cgk_count(coupled) == cgk_count(free) - 1 == 2 and not a.cgk_disagrees


@pytest.mark.parametrize("method", ["svd", "cofactor"])
def test_coupled_twist_system_is_the_span_of_the_combined_screws(method: str) -> None:
    """6R with q4 = -0.5 q2: the twist system is span(s1, s2 - 0.5 s4, s3, s5, s6) (5 DOF), the same
    5-system a hand substitution of the screws at q gives."""
    mech = Mechanism.serial(spatial_6r()).with_couplings([Coupling.mimic("J4", "J2", -0.5)])
    q = np.array([0.2, -0.4, 0.9, 0.1, -1.2, 0.5])
    s = Mechanism.serial(spatial_6r()).joint_screws(q)
    combined = np.stack([s[0], s[1] - 0.5 * s[3], s[2], s[4], s[5]])
    assert np.linalg.matrix_rank(combined) == 5
    a = analyze(mech, q, method=method)  # type: ignore[arg-type]
    assert a.dof == 5 and a.mobility == 5
    basis = a.plat_rows
    # the same span: stacking either basis on the other adds no rank
    assert np.linalg.matrix_rank(np.concatenate([basis, combined]), tol=1e-8) == 5
    assert np.linalg.matrix_rank(np.concatenate([basis, s[3:4]]), tol=1e-8) == 6  # s4 alone is not free


def test_coupled_mechanisms_take_the_reference_path_and_agree_with_the_batch() -> None:
    mech = Mechanism.serial(spatial_6r()).with_couplings([Coupling.mimic("J4", "J2", -0.5)])
    assert plan_of(mech) is None  # the lean path (C kernel) does not take couplings ...
    q = np.random.default_rng(1).normal(size=(16, 6))
    assert fast_batch(mech, q, 1e-9, True) is None  # ... nor the numpy batch kernel
    batch = analyze_batch(mech, q)
    one = [analyze(mech, qi).dof for qi in q]
    assert list(batch.dof) == one == [5] * 16
    assert list(analyze_batch(mech, q, method="svd").mobility) == [5] * 16
    free = Mechanism.serial(spatial_6r())
    assert plan_of(free) is not None and list(analyze_batch(free, q).dof) == [6] * 16


def test_two_couplings_and_a_tendon_row() -> None:
    """6R with q2 = q3 and a fixed tendon 1·q4 + 2·q5 − q6 = const: 6 − 2 = 4 DOF."""
    mech = Mechanism.serial(spatial_6r()).with_couplings(
        [Coupling.mimic("J3", "J2"), Coupling((("J4", 1.0), ("J5", 2.0), ("J6", -1.0)), name="tendon")]
    )
    q = np.array([0.2, -0.4, 0.9, 0.1, -1.2, 0.5])
    assert analyze(mech, q).dof == 4 and analyze(mech, q, method="cofactor").dof == 4


def test_locked_actuators_and_coupled_joints() -> None:
    """Planar 3R, J2 actuated, J3 = J2: locking J2 locks J3 too; J1 is left (1 DOF left)."""
    js = planar_3r()
    js[1] = Joint.revolute([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], name="J2", actuated=True)
    mech = Mechanism.serial(js).with_couplings([Coupling.mimic("J3", "J2")])
    assert analyze(mech, Q_PLANAR).actuation.locked_dof == 1


@pytest.mark.parametrize(
    ("coupling", "fragment"),
    [
        (Coupling.mimic("J9", "J2"), "no coordinate named 'J9'"),
    ],
)
def test_bad_couplings_are_one_line_errors(coupling: Coupling, fragment: str) -> None:
    with pytest.raises(ValueError, match=fragment) as exc:
        Mechanism.serial(planar_3r()).with_couplings([coupling])
    assert "\n" not in str(exc.value)


def test_coupling_values_are_checked() -> None:
    with pytest.raises(ValueError, match="nonzero coefficient"):
        Coupling((("J1", 0.0),))
    with pytest.raises(ValueError, match="appears twice"):
        Coupling((("J1", 1.0), ("J1", -1.0)))


def test_a_coupling_across_legs_asks_for_the_graph_analysis() -> None:
    rz = [0.0, 0.0, 1.0]
    legs = [[Joint.revolute([0, 0, 0], rz, name="A1"), Joint.revolute([1, 0, 0], rz, name="A2")],
            [Joint.revolute([3, 0, 0], rz, name="B1"), Joint.revolute([2, 0, 0], rz, name="B2")]]
    mech = Mechanism.parallel(legs)
    with pytest.raises(ValueError, match="different legs.*graph"):
        mech.with_couplings([Coupling.mimic("B1", "A1")])


# ---- URDF mimic joints -----------------------------------------------------------------------------

FINGER = """<robot name="finger">
  <link name="base"/><link name="proximal"/><link name="middle"/><link name="distal"/>
  <joint name="J1" type="revolute"><parent link="base"/><child link="proximal"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="J2" type="revolute"><parent link="proximal"/><child link="middle"/><origin xyz="1 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="J3" type="revolute"><parent link="middle"/><child link="distal"/><origin xyz="1 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>{mimic}</joint>
</robot>
"""


def test_urdf_mimic_joint_is_a_coupling(tmp_path: Path) -> None:
    """The planar 3R finger of the file, J3 mimicking J2 (multiplier 0.5, offset 0.1): 2 DOF, not 3."""
    path = tmp_path / "finger.urdf"
    path.write_text(FINGER.format(mimic='<mimic joint="J2" multiplier="0.5" offset="0.1"/>'))
    mech = load_urdf(path).mechanism
    (c,) = mech.couplings
    assert c.terms == (("J3", 1.0), ("J2", -0.5)) and c.value == pytest.approx(0.1)
    assert analyze(mech, Q_PLANAR).dof == 2
    path.write_text(FINGER.format(mimic=""))
    assert analyze(load_urdf(path).mechanism, Q_PLANAR).dof == 3


@pytest.mark.parametrize(
    ("mimic", "fragment"),
    [
        ('<mimic joint="J7"/>', "joint 'J7' is not defined"),
        ('<mimic multiplier="2"/>', "missing attribute 'joint'"),
        ('<mimic joint="J3"/>', "cannot mimic itself"),
        ('<mimic joint="J2" multiplier="two"/>', "multiplier"),
    ],
)
def test_bad_mimic_is_a_one_line_error_naming_the_line(tmp_path: Path, mimic: str, fragment: str) -> None:
    path = tmp_path / "finger.urdf"
    path.write_text(FINGER.format(mimic=mimic))
    with pytest.raises(ValueError, match=fragment) as exc:
        load_urdf(path)
    msg = str(exc.value)
    assert "\n" not in msg and "finger.urdf:7" in msg and "<mimic>" in msg


SPHERICAL = """<robot name="ball">
  <link name="base"/><link name="arm"/><link name="hand"/>
  <joint name="shoulder" type="spherical"><parent link="base"/><child link="arm"/></joint>
  <joint name="wrist" type="revolute"><parent link="arm"/><child link="hand"/><origin xyz="0 0 1"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
"""


def test_pybullet_spherical_joint(tmp_path: Path) -> None:
    """A ball at the origin then a hinge on x at (0, 0, 1): 3 rotations + 1 = 4 DOF (3R about the ball
    centre and a rotation off it: 1T3R)."""
    path = tmp_path / "ball.urdf"
    path.write_text(SPHERICAL)
    mech = load_urdf(path).mechanism
    assert [j.kind for j in mech.joints] == ["S", "R"] and mech.nq == 4
    a = analyze(mech)
    assert (a.dof, a.motion_type) == (4, "1T3R")


# ---- rounded file data: the rank tolerance floor --------------------------------------------------

ROUNDED_URDF = """<robot name="planar4r">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/>
  <joint name="J1" type="continuous"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0" rpy="1.5708 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="J2" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="1 0 0"/>
    <axis xyz="0 1 0"/></joint>
  <joint name="J3" type="continuous"><parent link="l2"/><child link="l3"/><origin xyz="1 0 0"/>
    <axis xyz="0 1 0"/></joint>
  <joint name="J4" type="continuous"><parent link="l3"/><child link="l4"/><origin xyz="1 0 0"/>
    <axis xyz="0 1 0"/></joint>
</robot>
"""


def _sdf_joint(name: str, parent: str, child: str, pose: str, axis: str, quat: bool = False) -> str:
    fmt = ' rotation_format="quat_xyzw"' if quat else ""
    return (f'<joint name="{name}" type="continuous"><parent>{parent}</parent><child>{child}</child>'
            f'<pose relative_to="__model__"{fmt}>{pose}</pose><axis><xyz>{axis}</xyz></axis></joint>')


ROUNDED_SDF = "".join([
    '<sdf version="1.7"><model name="planar4r"><link name="base"/>',
    *(f'<link name="l{i}"><pose>{i - 1} 0 0 0 0 0</pose></link>' for i in range(1, 5)),
    '<joint name="fix" type="fixed"><parent>world</parent><child>base</child></joint>',
    _sdf_joint("J1", "base", "l1", "0 0 0 1.5708 0 0", "0 1 0"),  # z, rotated by a rounded pi/2
    _sdf_joint("J2", "l1", "l2", "1 0 0 0 0 0", "0 0 1"),  # z exactly
    _sdf_joint("J3", "l2", "l3", "2 0 0 0.7071 0 0 0.7071", "0 1 0", quat=True),  # z (a unit quaternion)
    _sdf_joint("J4", "l3", "l4", "3 0 0 1.5708 0 0", "0 1 0"),
    "</model></sdf>",
])


def test_written_precision_rule() -> None:
    from storm_core.screws._rank import written_precision

    assert written_precision(["1.5708"]) == pytest.approx(5e-5)
    assert written_precision(["3.14159", "0", "1", "0.5", "-0.25"]) == pytest.approx(5e-6)
    assert written_precision(["0.7071", "1.5708"]) == pytest.approx(5e-4)
    assert written_precision(["0", "1", "0.5", "90", "1e-3", "abc"]) == 0.0
    assert written_precision(["-1.234e-2"]) == pytest.approx(5e-4)


def test_rounded_urdf_and_sdf_give_the_same_dof(tmp_path: Path) -> None:
    """A planar 4R chain (four parallel axes: 3 DOF, 2T1R). The URDF rotates all axes by one rounded
    1.5708 (exactly parallel); the SDF writes each axis its own way (1.5708, exact z, the quaternion
    0.7071: 3.7e-6 rad apart), which at the default tolerance 1e-9 read as a spatial 4R (DOF 4). With
    the file's precision (0.7071: 4 digits, 5e-4) snapping the rounding and flooring the tolerance, both
    give 3, and say the tolerance."""
    from dataclasses import replace

    from storm_core.io import load_sdf
    from storm_core.io._linkgraph import build_mechanism
    from storm_core.io._sdf import sdf_graph

    (tmp_path / "r.urdf").write_text(ROUNDED_URDF)
    (tmp_path / "r.sdf").write_text(ROUNDED_SDF)
    urdf = load_urdf(tmp_path / "r.urdf").mechanism
    sdf = load_sdf(tmp_path / "r.sdf").mechanism
    q = np.array([0.3, -0.5, 0.8, 0.2])
    assert urdf.precision == pytest.approx(5e-5) and sdf.precision == pytest.approx(5e-4)
    a_u, a_s = analyze(urdf, q), analyze(sdf, q)
    assert (a_u.dof, a_u.motion_type) == (a_s.dof, a_s.motion_type) == (3, "2T1R")
    assert a_s.platform_decision.tol == pytest.approx(5e-4)
    assert a_s.platform_decision.largest_dropped < 5e-5  # the margin: the rounding, well below the floor
    assert "tol 5.0e-04" in a_s.report()
    raw = build_mechanism(replace(sdf_graph(tmp_path / "r.sdf"), precision=0.0)).mechanism
    assert analyze(raw, q).dof == 4  # the numbers as read, at tol 1e-9: the rounding is a fourth DOF
    assert list(analyze_batch(sdf, q[None]).dof) == [3]
    assert analyze(sdf, q, tol=1e-2).platform_decision.tol == pytest.approx(1e-2)  # tol= above the floor


def test_reference_path_with_a_coupling_agrees_with_the_kernel_on_the_substituted_chain() -> None:
    """At q = 0, J4 = 0.5 · J3 on parallel z axes through p3 and p4 moves like one revolute joint about
    the z axis through (p3 + 0.5 p4) / 1.5 (s3 + 0.5 s4 = 1.5 · that screw). The coupled 6R arm (reference
    path) and the 5R arm with that joint instead (lean path, C kernel) have the same twist and constraint
    systems."""
    rng = np.random.default_rng(3)
    z = np.array([0.0, 0.0, 1.0])
    p3, p4 = np.array([0.4, 0.1, 0.7]), np.array([0.9, -0.3, 0.7])
    ends = [Joint.revolute(rng.normal(size=3), rng.normal(size=3), name=n) for n in ("J1", "J2", "J5", "J6")]
    six = ends[:2] + [Joint.revolute(p3, z, name="J3"), Joint.revolute(p4, z, name="J4")] + ends[2:]
    coupled = Mechanism.serial(six).with_couplings([Coupling.mimic("J4", "J3", 0.5)])
    five = Mechanism.serial(ends[:2] + [Joint.revolute((p3 + 0.5 * p4) / 1.5, z, name="J34")] + ends[2:])
    assert plan_of(coupled) is None and plan_of(five) is not None
    a, b = analyze(coupled), analyze(five)
    # five screws whose directions span all three rotations (J1, J2, J5, J6 random, J34 on z): 2T3R
    assert (a.dof, a.motion_type, a.mobility) == (b.dof, b.motion_type, b.mobility) == (5, "2T3R", 5)
    for x, y in ((a.plat_rows, b.plat_rows), (a.legs[0].constraint_rows, b.legs[0].constraint_rows)):
        assert np.linalg.matrix_rank(np.concatenate([x, y]), tol=1e-8) == x.shape[0] == y.shape[0]


def test_couplings_and_precision_survive_the_mechanism_xml(tmp_path: Path) -> None:
    from storm_core import save_mechanism
    from storm_core.io import read_mechanism_document

    path = tmp_path / "finger.urdf"
    path.write_text(FINGER.format(mimic='<mimic joint="J2" multiplier="0.5" offset="0.1"/>'))
    mech = load_urdf(path).mechanism
    mech = Mechanism(mech.legs, mech.topology, name=mech.name, couplings=mech.couplings, precision=5e-5)
    save_mechanism(mech, tmp_path / "finger.xml")
    back = read_mechanism_document(tmp_path / "finger.xml").mechanism
    assert back == mech and back.couplings[0].value == pytest.approx(0.1) and back.precision == 5e-5
    assert analyze(back, Q_PLANAR).dof == 2
    bad = (tmp_path / "finger.xml").read_text().replace('coordinate="J2"', 'coordinate="J9"')
    (tmp_path / "bad.xml").write_text(bad)
    with pytest.raises(ValueError, match=r"bad\.xml:\d+: .*no coordinate named 'J9'") as exc:
        read_mechanism_document(tmp_path / "bad.xml")
    assert "\n" not in str(exc.value)
