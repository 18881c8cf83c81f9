"""MJCF joint features of foreign files: polynomial joint equalities and fixed-tendon equalities as
joint-rate couplings, ball and free joints. Expected DOFs are derived by hand in the comments."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from storm_core import analyze
from storm_sim import mechanism_from_file

PLANAR = """<mujoco model="{name}">
  <worldbody>
    <body name="l1"><joint name="j1" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 1 0 0" size="0.05"/>
      <body name="l2" pos="1 0 0"><joint name="j2" type="hinge" axis="0 0 1"/>
        <geom type="capsule" fromto="0 0 0 1 0 0" size="0.05"/>
        <body name="l3" pos="1 0 0"><joint name="j3" type="hinge" axis="0 0 1"/>
          <geom type="capsule" fromto="0 0 0 1 0 0" size="0.05"/>{deeper}
        </body>
      </body>
    </body>
  </worldbody>
  {extra}
</mujoco>
"""
FOURTH = """
          <body name="l4" pos="1 0 0"><joint name="j4" type="hinge" axis="0 0 1"/>
            <geom type="capsule" fromto="0 0 0 1 0 0" size="0.05"/></body>"""


def planar(tmp_path: Path, extra: str = "", four: bool = False) -> Path:
    path = tmp_path / "arm.xml"
    path.write_text(PLANAR.format(name="arm", deeper=FOURTH if four else "", extra=extra))
    return path


def test_polycoef_joint_equality_is_a_coupling_at_the_state(tmp_path: Path) -> None:
    """Planar 3R (z axes at x = 0, 1, 2); j3 = 0.5 j2 + 0.2 j2² (polycoef 0 0.5 0.2 0 0, qpos0 = 0).
    At q2 = −0.5 the slope is 0.5 + 2 · 0.2 · (−0.5) = 0.3: the row q̇3 − 0.3 q̇2 = 0, so the arm moves
    by q1 and q2 only: DOF 2 (1T1R) instead of 3."""
    extra = '<equality><joint name="poly" joint1="j3" joint2="j2" polycoef="0 0.5 0.2 0 0"/></equality>'
    mech = mechanism_from_file(planar(tmp_path, extra), qpos=[0.3, -0.5, 0.8])
    (c,) = mech.couplings
    assert c.terms[0] == ("j3", 1.0) and c.terms[1][0] == "j2" and c.terms[1][1] == pytest.approx(-0.3)
    a = analyze(mech)
    assert (a.dof, a.mobility, a.motion_type) == (2, 2, "1T1R")
    assert analyze(mechanism_from_file(planar(tmp_path)), np.zeros(3)).dof == 2  # straight: singular
    assert analyze(mechanism_from_file(planar(tmp_path), qpos=[0.3, -0.5, 0.8])).dof == 3


def test_fixed_tendon_equality_couples_the_tendons_joints(tmp_path: Path) -> None:
    """Planar 3R; tendon a = j1, tendon b = j2 + j3, equality a − a₀ = 1 · (b − b₀): q̇1 = q̇2 + q̇3.
    The rates left: (q̇2, q̇3) with q̇1 = q̇2 + q̇3, twists s1 + s2 and s1 + s3: DOF 2, mobility 2."""
    extra = """<tendon><fixed name="a"><joint joint="j1" coef="1"/></fixed>
    <fixed name="b"><joint joint="j2" coef="1"/><joint joint="j3" coef="1"/></fixed></tendon>
  <equality><tendon name="same" tendon1="a" tendon2="b" polycoef="0 1 0 0 0"/></equality>"""
    mech = mechanism_from_file(planar(tmp_path, extra), qpos=[0.3, -0.5, 0.8])
    (c,) = mech.couplings
    assert dict(c.terms) == pytest.approx({"j1": 1.0, "j2": -1.0, "j3": -1.0})
    a = analyze(mech)
    assert (a.dof, a.mobility) == (2, 2)


def test_a_tendon_held_at_its_length(tmp_path: Path) -> None:
    """Planar 4R (3 DOF and 1 idle freedom at a generic pose); tendon t = j1 + j2 held at its length
    (one-tendon equality): q̇1 = −q̇2, the twists s1 − s2 (a translation), s3, s4: DOF 3, mobility 3,
    idle 0."""
    extra = """<tendon><fixed name="t"><joint joint="j1" coef="1"/><joint joint="j2" coef="1"/></fixed>
  </tendon>
  <equality><tendon name="hold" tendon1="t"/></equality>"""
    q = [0.3, -0.5, 0.8, 0.4]
    free = analyze(mechanism_from_file(planar(tmp_path, four=True), qpos=q))
    assert (free.dof, free.mobility, free.idle_dof) == (3, 4, 1)
    a = analyze(mechanism_from_file(planar(tmp_path, extra, four=True), qpos=q))
    assert (a.dof, a.mobility, a.idle_dof) == (3, 3, 0)


def test_a_spatial_tendon_equality_is_a_one_line_error(tmp_path: Path) -> None:
    extra = """<worldbody><site name="s0" pos="0 1 0"/></worldbody>
  <tendon><spatial name="rope"><site site="s0"/><site site="s1"/></spatial></tendon>
  <equality><tendon name="taut" tendon1="rope"/></equality>"""
    path = tmp_path / "arm.xml"
    path.write_text(PLANAR.format(name="arm", deeper='<site name="s1" pos="1 0 0"/>', extra=extra))
    with pytest.raises(ValueError, match=r"equality 'taut'.*tendon 'rope' is spatial") as exc:
        mechanism_from_file(path)
    assert "\n" not in str(exc.value)


FREE_BALL = """<mujoco model="bodies">
  <worldbody>
    <body name="box" pos="0 0 1"><freejoint name="float"/><geom type="box" size="0.1 0.1 0.1"/></body>
  </worldbody>
</mujoco>
"""
BALL = """<mujoco model="pendulum">
  <worldbody>
    <body name="bob" pos="0 0 1"><joint name="pivot" type="ball"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.05"/></body>
  </worldbody>
</mujoco>
"""


def test_free_and_ball_joints(tmp_path: Path) -> None:
    """A free body: 6 DOF (3T3R); a ball pendulum: the 3 rotations about its pivot (3R)."""
    (tmp_path / "free.xml").write_text(FREE_BALL)
    (tmp_path / "ball.xml").write_text(BALL)
    free = analyze(mechanism_from_file(tmp_path / "free.xml"))
    assert (free.dof, free.motion_type) == (6, "3T3R")
    ball = analyze(mechanism_from_file(tmp_path / "ball.xml"))
    assert (ball.dof, ball.motion_type) == (3, "3R")
    assert all("rotation" in d.text for d in ball.platform_twist_descriptions)


FOUR_BAR = """<mujoco model="four-bar"><option jacobian="{jac}"/><worldbody>
  <body name="crank"><joint name="A" type="hinge" axis="0 0 1"/>
    <geom type="capsule" fromto="0 0 0 1 2 0" size=".05"/>
    <body name="coupler" pos="1 2 0"><joint name="B" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 3 .5 0" size=".05"/></body></body>
  <body name="rocker" pos="3.5 0 0"><joint name="D" type="hinge" axis="0 0 1"/>
    <geom type="capsule" fromto="0 0 0 .5 2.5 0" size=".05"/></body>
</worldbody>
<equality><connect name="C" body1="rocker" body2="coupler" anchor=".5 2.5 0"/></equality></mujoco>"""


@pytest.mark.parametrize("jac", ["dense", "sparse"])
def test_an_open_connect_is_refused_with_its_gap_and_closed_when_asked(tmp_path: Path, jac: str) -> None:
    """The four-bar A(0,0)-B(1,2)-C(4,2.5)-D(3.5,0) with the crank turned by 0.2 rad alone: crank and
    coupler turn rigidly about A, so the coupler's C moves to Rz(0.2)·C, 2 |AC| sin(0.1) = 0.9418 m from
    the rocker's C."""
    import mujoco

    from storm_sim.model import close_loops, loop_gaps, mechanism_from_mujoco

    model = mujoco.MjModel.from_xml_string(FOUR_BAR.format(jac=jac))
    data = mujoco.MjData(model)
    data.qpos[:] = [0.2, 0.0, 0.0]
    (gap,) = loop_gaps(model, data)
    assert gap.distance == pytest.approx(2 * np.hypot(4.0, 2.5) * np.sin(0.1), rel=1e-9)
    with pytest.raises(ValueError, match=r"equality 'C' \(connect\): loop gap 0\.942 m.*close=True") as exc:
        mechanism_from_mujoco(model, data)
    assert "\n" not in str(exc.value)
    mech = mechanism_from_mujoco(model, data, close=True)
    assert max(g.distance for g in loop_gaps(model, data)) < 1e-9 and analyze(mech).dof == 1
    data.qpos[:] = [0.3, 0.1, -0.2]
    assert close_loops(model, data) < 1e-12


GRIPPER = """<mujoco model="gripper"><worldbody>
  <body name="palm"><joint name="X" type="slide" axis="1 0 0"/><geom type="box" size=".05 .05 .05"/>
    <body name="f1" pos="0.1 0 0"><joint name="F1" type="slide" axis="0 1 0"/><geom size=".01"/></body>
    <body name="f2" pos="0.1 0 0"><joint name="F2" type="slide" axis="0 -1 0"/><geom size=".01"/></body>
  </body></worldbody>
  <equality><joint name="sync" joint1="F2" joint2="F1" polycoef="0 {m} 0 0 0"/></equality></mujoco>"""


@pytest.mark.parametrize(("m", "mobility", "dof"), [("1", 2, 1), ("-1", 2, 0)])
def test_mjcf_whole_body_graph_with_coupled_fingers(m: str, mobility: int, dof: int) -> None:
    """A palm on a slide, fingers on +y and −y, F2 = m · F1: mobility 3 − 1 = 2; f2 relative to f1 moves
    along y (m = 1: they close together) or not at all (m = −1: they move the same way)."""
    import mujoco

    from storm_core import analyze_graph
    from storm_sim.model import graph_from_mujoco

    g = graph_from_mujoco(mujoco.MjModel.from_xml_string(GRIPPER.format(m=m)))
    a = analyze_graph(g, body="f2", relative_to="f1")
    assert (a.mobility, a.dof) == (mobility, dof)


def test_mjcf_errors_name_the_equality_and_its_line(tmp_path: Path) -> None:
    extra = """<worldbody><site name="s0" pos="0 1 0"/></worldbody>
  <tendon><spatial name="rope"><site site="s0"/><site site="s1"/></spatial></tendon>
  <equality>
    <tendon name="taut" tendon1="rope"/></equality>"""
    path = tmp_path / "arm.xml"
    path.write_text(PLANAR.format(name="arm", deeper='<site name="s1" pos="1 0 0"/>', extra=extra))
    line = 1 + path.read_text().splitlines().index('    <tendon name="taut" tendon1="rope"/></equality>')
    with pytest.raises(ValueError, match=rf"arm\.xml:{line}: <tendon>: .*equality 'taut'"):
        mechanism_from_file(path)
