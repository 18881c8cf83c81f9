"""Mechanisms read back from MuJoCo models (storm_sim.model._from_mujoco): hand-written MJCF and URDF files,
and every library model through the MJCF builder, analysed against literature values."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from storm_core import Joint, SubLoop, analyze, library_names
from storm_core.library import LIBRARY, load_mechanism
from storm_sim.model import build_sim, mechanism_from_file, mechanism_from_mujoco, model_name

pytestmark = [pytest.mark.mujoco, pytest.mark.numerics]

#: Planar four-bar A = 0, B = (1, 2), C = (4, 2.5), D = (3.5, 0), closed at C by a connect.
FOUR_BAR = """<mujoco model="four-bar-mjcf"><worldbody>
  <body name="crank"><joint name="A" type="hinge" axis="0 0 1"/>
    <geom type="capsule" fromto="0 0 0 1 2 0" size=".05"/>
    <body name="coupler" pos="1 2 0"><joint name="B" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 3 .5 0" size=".05"/></body></body>
  <body name="rocker" pos="3.5 0 0"><joint name="D" type="hinge" axis="0 0 1"/>
    <geom type="capsule" fromto="0 0 0 .5 2.5 0" size=".05"/></body>
</worldbody>
<equality><connect name="C" body1="rocker" body2="coupler" anchor=".5 2.5 0"/></equality></mujoco>"""

#: Planar 2R arm, links of length 1 and 0.8.
ARM = """<mujoco model="arm"><compiler angle="radian"/><worldbody>
  <body name="l1"><joint name="j1" type="hinge" axis="0 0 1" range="-1 2"/>
    <geom type="capsule" fromto="0 0 0 1 0 0" size=".05"/>
    <body name="l2" pos="1 0 0"><joint name="j2" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 .8 0 0" size=".05"/>
      <body name="tip" pos=".8 0 0"><geom type="sphere" size=".05"/></body></body></body>
</worldbody><actuator><motor joint="j1"/></actuator></mujoco>"""


def load(xml: str, qpos: list[float] | None = None) -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    if qpos is not None:
        data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    return model, data


def test_four_bar_closed_by_a_connect_moves_with_one_rotation() -> None:
    """STORM Sec. III-A: the planar four-bar has DOF 1, the coupler's motion a rotation (1R)."""
    model, data = load(FOUR_BAR)
    mech = mechanism_from_mujoco(model, data)
    assert mech.name == model_name(model) == "four-bar-mjcf"
    assert mech.topology == "parallel" and len(mech.legs) == 2
    assert [j.name for j in mech.legs[0].joints] == ["A", "B"]  # the coupler (deeper link) is the platform
    assert [j.name for j in mech.legs[1].joints] == ["D", "C"]
    assert mech.legs[1].joints[1].kind == "S"
    np.testing.assert_allclose(mech.legs[1].joints[1].point, [4, 2.5, 0], atol=1e-12)
    a = analyze(mech)
    assert a.dof == 1 and a.motion_type == "1R"
    # a state where the connect is open is refused with its gap, never analysed as if assembled
    model, data = load(FOUR_BAR, [0.2, -0.3, 0.1])
    with pytest.raises(ValueError, match=r"equality 'C' \(connect\): loop gap"):
        mechanism_from_mujoco(model, data)
    # closed first: the connect's S sits at the anchor carried by body1 (the rocker turned by q_D about D)
    mech = mechanism_from_mujoco(model, data, close=True)
    qd = float(data.qpos[2])
    co, si = math.cos(qd), math.sin(qd)
    c = np.array([3.5, 0, 0]) + [0.5 * co - 2.5 * si, 0.5 * si + 2.5 * co, 0]
    np.testing.assert_allclose(mech.legs[1].joints[1].point, c, atol=1e-9)


def test_four_bar_with_the_rocker_as_platform() -> None:
    model, data = load(FOUR_BAR)
    mech = mechanism_from_mujoco(model, data, platform="rocker")
    assert [j.name for j in mech.legs[0].joints] == ["A", "B", "C"]
    assert mech.legs[0].joints[2].inverted  # traversed from the coupler to the rocker
    assert [j.name for j in mech.legs[1].joints] == ["D"]
    a = analyze(mech)
    assert a.dof == 1 and a.motion_type == "1R"


def test_two_r_arm_is_a_serial_two_system() -> None:
    """At q = (0.3, 0.5) joint 2 is the zero-pitch screw on the vertical line through the elbow
    (cos 0.3, sin 0.3, 0): [z; r × z] = [0, 0, 1; sin 0.3, −cos 0.3, 0]."""
    model, data = load(ARM, [0.3, 0.5])
    mech = mechanism_from_mujoco(model, data)
    assert mech.topology == "serial" and [j.name for j in mech.joints] == ["j1", "j2"]
    elbow = mech.joints[1]
    want = [0, 0, 1, math.sin(0.3), -math.cos(0.3), 0]
    np.testing.assert_allclose(elbow.reference_screws()[0], want, atol=1e-12)
    assert mech.joints[0].actuated == (True,) and mech.joints[1].actuated == (False,)
    # the state is q = 0, so the range [-1, 2] of qpos is [-1 - 0.3, 2 - 0.3] in q
    np.testing.assert_allclose(mech.joints[0].limits, [[-1.3, 1.7]])
    a = analyze(mech)
    assert a.legs[0].twists.order == 2 and a.end_effector_dof == 2 and a.end_effector_motion_type == "1T1R"


def test_a_weld_locks_the_joint_between_its_bodies() -> None:
    xml = ARM.replace("</mujoco>", "<equality><weld body1=\"l1\" body2=\"l2\"/></equality></mujoco>")
    model, data = load(xml)
    mech = mechanism_from_mujoco(model, data)
    assert [j.name for j in mech.joints] == ["j1"]


@pytest.mark.parametrize(("slide_axis", "coupling", "pitch"), [
    ("0 0 1", 'joint1="s" joint2="h" polycoef="0 0.01 0 0 0"', 0.01),   # slide = 0.01 hinge
    ("0 0 -1", 'joint1="s" joint2="h" polycoef="0 0.01 0 0 0"', -0.01),  # the slide runs down the axis
    ("0 0 1", 'joint1="h" joint2="s" polycoef="0 50 0 0 0"', 0.02),      # hinge = 50 slide
])
def test_a_coupled_hinge_and_slide_are_one_helical_joint(slide_axis: str, coupling: str,
                                                         pitch: float) -> None:
    xml = f"""<mujoco><worldbody><body name="nut" pos="0.1 0 0">
      <joint name="h" type="hinge" axis="0 0 1"/><joint name="s" type="slide" axis="{slide_axis}"/>
      <geom size=".05"/></body></worldbody><equality><joint {coupling}/></equality></mujoco>"""
    model, data = load(xml)
    mech = mechanism_from_mujoco(model, data)
    (h,) = mech.joints
    assert h.kind == "H" and h.name == "h"
    assert h.pitch == pytest.approx(pitch, rel=1e-12)
    np.testing.assert_allclose(h.reference_screws()[0], [0, 0, 1, 0, -0.1, pitch], atol=1e-12)


def test_a_free_body_has_six_freedoms() -> None:
    model, data = load('<mujoco><worldbody><body pos="0 0 1"><freejoint name="f"/><geom size=".1"/></body>'
                       "</worldbody></mujoco>")
    mech = mechanism_from_mujoco(model, data)
    assert [j.kind for j in mech.joints] == ["P", "P", "P", "S"]
    a = analyze(mech)
    assert a.end_effector_dof == 6 and a.end_effector_motion_type == "3T3R"


def test_urdf_chain(tmp_path: Path) -> None:
    link = ('<link name="{n}"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" '
            'ixz="0" iyz="0"/></inertial></link>')
    urdf = f"""<robot name="urdf-2r">{link.format(n="base")}{link.format(n="a")}{link.format(n="b")}
      <joint name="q1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="q2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.5 0 0"/>
        <axis xyz="0 1 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""
    path = tmp_path / "arm.urdf"
    path.write_text(urdf)
    mech = mechanism_from_file(path)
    assert [j.name for j in mech.joints] == ["q1", "q2"]
    np.testing.assert_allclose(mech.joints[1].reference_screws()[0], [0, 1, 0, 0, 0, 0.5], atol=1e-12)
    mech = mechanism_from_file(path, qpos=[math.pi / 2, 0.0])
    np.testing.assert_allclose(mech.joints[1].reference_screws()[0], [-1, 0, 0, 0, 0, 0.5], atol=1e-12)


def test_keyframe_of_a_file(tmp_path: Path) -> None:
    path = tmp_path / "arm.xml"
    key = '<keyframe><key name="up" qpos="1.5707963267948966 0"/></keyframe></mujoco>'
    path.write_text(ARM.replace("</mujoco>", key))
    mech = mechanism_from_file(path, keyframe="up")
    np.testing.assert_allclose(mech.joints[1].point, [0, 1, 0], atol=1e-12)


# ---- every library model through the MJCF builder ----------------------------------------------------

@pytest.mark.parametrize("name", library_names())
def test_library_model_read_back_has_its_literature_mobility(name: str) -> None:
    """build_sim, then read the compiled model back: the analysis gives the entry's literature DOF and
    motion type (welded closing bodies merge into the platform, connects become S joints)."""
    sim = build_sim(load_mechanism(name))
    back = mechanism_from_mujoco(sim.model, sim.make_data())
    exp = LIBRARY.get(name).expected
    a = analyze(back)
    assert (a.dof, a.motion_type) == (exp.dof, exp.motion_type)
    assert a.end_effector_dof == exp.end_effector_dof
    assert a.end_effector_motion_type == exp.end_effector_motion_type
    assert a.mobility == exp.mobility


def test_sub_loops_are_found_where_paths_of_a_leg_differ() -> None:
    sim = build_sim(load_mechanism("delta"))
    back = mechanism_from_mujoco(sim.model, sim.make_data())
    assert len(back.legs) == 3
    for leg in back.legs:
        kinds = [type(e).__name__ for e in leg.elements]
        assert kinds == ["Joint", "Joint", "SubLoop", "Joint"]
        sub = leg.elements[2]
        assert isinstance(sub, SubLoop) and [len(b) for b in sub.branches] == [2, 2]


def test_cables_are_read_from_two_site_tendons() -> None:
    orig = load_mechanism("cable-2r")
    sim = build_sim(orig)
    back = mechanism_from_mujoco(sim.model, sim.make_data())
    assert [c.name for c in back.cables] == [c.name for c in orig.cables]
    for c, o in zip(back.cables, orig.cables, strict=True):
        assert c.link == o.link
        np.testing.assert_allclose(c.anchor, o.anchor, atol=1e-12)
        np.testing.assert_allclose(c.attachment, o.attachment, atol=1e-12)


def test_hybrid_read_back_carries_the_wrist() -> None:
    sim = build_sim(load_mechanism("exechon"))
    back = mechanism_from_mujoco(sim.model, sim.make_data())
    assert back.topology == "hybrid"
    assert [j.name for j in back.carried] == ["wrist.S[0]", "wrist.S[1]", "wrist.S[2]", "wrist.spindle"]
    assert all(isinstance(j, Joint) and j.actuated == (True,) for j in back.carried)


# ---- bad input -----------------------------------------------------------------------------------------

def test_unsupported_models_raise_value_errors(tmp_path: Path) -> None:
    tendon_eq = """<mujoco><worldbody><site name="a"/><body><joint name="j" type="slide"/><geom size=".1"/>
      <site name="b" pos="1 0 0"/></body></worldbody>
      <tendon><spatial name="t"><site site="a"/><site site="b"/></spatial></tendon>
      <equality><tendon name="te" tendon1="t"/></equality></mujoco>"""
    with pytest.raises(ValueError, match="equality 'te'"):
        mechanism_from_mujoco(*load(tendon_eq))
    gear = """<mujoco><worldbody><body><joint name="a" type="hinge"/><geom size=".1"/></body>
      <body pos="1 0 0"><joint name="b" type="hinge"/><geom size=".1"/></body></worldbody>
      <equality><joint name="gear" joint1="a" joint2="b" polycoef="0 2 0 0 0"/></equality></mujoco>"""
    with pytest.raises(ValueError, match="end_body"):  # the gear is a Coupling (test_mjcf_couplings.py);
        mechanism_from_mujoco(*load(gear))  # the two bodies hanging from the world are a tree
    tree = """<mujoco><worldbody><body name="a"><joint name="ja"/><geom size=".1"/></body>
      <body name="b"><joint name="jb"/><geom size=".1"/></body></worldbody></mujoco>"""
    with pytest.raises(ValueError, match="end_body"):
        mechanism_from_mujoco(*load(tree))
    assert [j.name for j in mechanism_from_mujoco(*load(tree), end_body="b").joints] == ["jb"]
    with pytest.raises(ValueError, match="no body named 'nowhere'"):
        mechanism_from_mujoco(*load(FOUR_BAR), platform="nowhere")
    with pytest.raises(ValueError, match="no closed loop"):
        mechanism_from_mujoco(*load(ARM), platform="l2")
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody><body><joint type='nonsense'/></body></worldbody></mujoco>")
    with pytest.raises(ValueError, match="bad.xml"):
        mechanism_from_file(bad)
    with pytest.raises(ValueError, match="keyframe"):
        mechanism_from_file(_write(tmp_path, ARM), keyframe="missing")


def _write(folder: Path, xml: str) -> Path:
    path = folder / "model.xml"
    path.write_text(xml)
    return path
