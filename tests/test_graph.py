"""General graphs of bodies and joints (Davies' method over a cycle basis): loops that do not end on one
platform, whole-body mobility with mimic joints, loop gaps and closing. Expected values are derived by
hand in the comments."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from storm_core import Joint, JointGraph, analyze_graph
from storm_core.io import load_graph

pytestmark = pytest.mark.numerics

Y = [0.0, 1.0, 0.0]
Z = [0.0, 0.0, 1.0]


def four_bar() -> JointGraph:
    """Ground A(0,0) - crank - B(0,1) - coupler - C(2,1.5) - rocker - D(2.5,0) - ground, axes along z."""
    def r(p: list[float], n: str) -> Joint:
        return Joint.revolute(p, Z, name=n)

    return JointGraph.of(["ground", "crank", "coupler", "rocker"],
                         [(r([0, 0, 0], "A"), "ground", "crank"), (r([0, 1, 0], "B"), "crank", "coupler"),
                          (r([2, 1.5, 0], "C"), "coupler", "rocker"),
                          (r([2.5, 0, 0], "D"), "rocker", "ground")],
                         name="four-bar")


def test_four_bar_mobility_and_coupler_instant_centre() -> None:
    """Mobility 1; the coupler turns about the intersection of AB (x = 0) and DC (y = −3 (x − 2.5)):
    (0, 7.5), along z."""
    a = analyze_graph(four_bar(), body="coupler")
    assert (a.mobility, a.n_loops, a.loop_constraints, a.dof, a.motion_type) == (1, 1, 3, 1, "1R")
    (t,) = a.twist_rows
    u = t[:3] / np.linalg.norm(t[:3])
    point = np.cross(u, t[3:] / np.linalg.norm(t[:3]))  # the axis point nearest the origin
    assert np.allclose(np.abs(u), [0, 0, 1]) and np.allclose(point, [0, 7.5, 0], atol=1e-9)
    assert a.decision.smallest_kept > 0.1 and a.mobility_decision.largest_dropped < 1e-12


def test_an_open_loop_is_refused_with_its_gap_and_closed_when_asked() -> None:
    g = four_bar()
    q = g.configuration({"A": 0.2})
    (gap,) = g.gaps(q)
    # turning the crank alone by 0.2 rad carries C off the rocker's C: the angle between the two sides
    # of joint C is the 0.2 rad crank turn plus nothing else (coupler and rocker do not turn)
    assert gap.joint == "C" and gap.angle == pytest.approx(0.2) and gap.distance > 0.1
    with pytest.raises(ValueError, match=r"C: loop gap 0\.\d+ m, 11\.5 deg .*close=True") as exc:
        analyze_graph(g, q)
    assert "\n" not in str(exc.value)
    a = analyze_graph(g, q, close=True, body="coupler")
    assert a.closed and a.mobility == 1 and a.dof == 1
    assert max(x.distance + x.angle for x in g.gaps(a.q)) < 1e-9


def test_coupled_rates_in_a_loop() -> None:
    """A coupling across the loop (q_B = 2 q_A) on a 1-mobility four-bar leaves it rigid: mobility 0."""
    from storm_core import Coupling

    g = four_bar()
    rigid = JointGraph.of(g.bodies, g.edges, [Coupling.mimic("B", "A", 2.0)])
    assert analyze_graph(rigid).mobility == 0


# ---- a two-legged robot with four-bar knees (URDF and SDF) ---------------------------------------
#
# Pelvis (the ground) at the origin; leg s (s = L at y = +0.1, R at y = −0.1), all axes along y, points
# in the xz-plane: hip (0, 0); the knee four-bar thigh-A(0.05, −0.4)-linkA-C(0.03, −0.5)-shank and
# thigh-B(−0.05, −0.4)-linkB-D(−0.04, −0.5)-shank, D closing the loop; ankle (0, −0.9) to the foot.
# Each knee is a planar four-bar (1 freedom), so each leg has hip + knee + ankle = 3 freedoms and the
# robot a mobility of 6 (the spatial Grübler count would say 6 − 2·(6 − 3) = 0: each planar loop has
# 3 redundant constraints). The foot relative to the pelvis turns about three parallel axes (hip, the
# knee's instant centre AC ∩ BD = (−0.0167, −0.733), ankle) not in one plane: 3 DOF, 2T1R; one foot
# relative to the other the same (six parallel axes): 3 DOF, 2T1R.

LEG_URDF = """
  <link name="thigh{s}"/><link name="linkA{s}"/><link name="linkB{s}"/><link name="shank{s}"/>
  <link name="foot{s}"/>
  <joint name="hip{s}" type="revolute"><parent link="pelvis"/><child link="thigh{s}"/>
    <origin xyz="0 {y} 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="kneeA{s}" type="continuous"><parent link="thigh{s}"/><child link="linkA{s}"/>
    <origin xyz="0.05 0 -0.4"/><axis xyz="0 1 0"/></joint>
  <joint name="kneeC{s}" type="continuous"><parent link="linkA{s}"/><child link="shank{s}"/>
    <origin xyz="-0.02 0 -0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="kneeB{s}" type="continuous"><parent link="thigh{s}"/><child link="linkB{s}"/>
    <origin xyz="-0.05 0 -0.4"/><axis xyz="0 1 0"/></joint>
  <storm:loop_closure name="kneeD{s}" type="continuous"><parent link="linkB{s}"/><child link="shank{s}"/>
    <origin xyz="0.01 0 -0.1"/><axis xyz="0 1 0"/></storm:loop_closure>
  <joint name="ankle{s}" type="revolute"><parent link="shank{s}"/><child link="foot{s}"/>
    <origin xyz="-0.03 0 -0.4"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>"""


def biped_urdf(tmp_path: Path) -> Path:
    legs = "".join(LEG_URDF.format(s=s, y=y) for s, y in (("L", 0.1), ("R", -0.1)))
    path = tmp_path / "biped.urdf"
    head = '<robot name="biped" xmlns:storm="urn:storm-sim:1">\n  <link name="pelvis"/>'
    path.write_text(f"{head}{legs}\n</robot>\n")
    return path


def _sdf_link(name: str, x: float, y: float, z: float) -> str:
    return f'<link name="{name}"><pose>{x} {y} {z} 0 0 0</pose></link>'


def _sdf_joint(name: str, parent: str, child: str, x: float, y: float, z: float) -> str:
    return (f'<joint name="{name}" type="revolute"><parent>{parent}</parent><child>{child}</child>'
            f'<pose relative_to="__model__">{x} {y} {z} 0 0 0</pose><axis><xyz>0 1 0</xyz></axis></joint>')


def biped_sdf(tmp_path: Path) -> Path:
    """The same robot in SDF; joint kneeD closes each knee loop between linkB and the shank."""
    parts = ['<link name="pelvis"/>',
             '<joint name="fix" type="fixed"><parent>world</parent><child>pelvis</child></joint>']
    for s, y in (("L", 0.1), ("R", -0.1)):
        parts += [_sdf_link(f"thigh{s}", 0, y, 0), _sdf_link(f"linkA{s}", 0.05, y, -0.4),
                  _sdf_link(f"linkB{s}", -0.05, y, -0.4), _sdf_link(f"shank{s}", 0.03, y, -0.5),
                  _sdf_link(f"foot{s}", 0, y, -0.9),
                  _sdf_joint(f"hip{s}", "pelvis", f"thigh{s}", 0, y, 0),
                  _sdf_joint(f"kneeA{s}", f"thigh{s}", f"linkA{s}", 0.05, y, -0.4),
                  _sdf_joint(f"kneeC{s}", f"linkA{s}", f"shank{s}", 0.03, y, -0.5),
                  _sdf_joint(f"kneeB{s}", f"thigh{s}", f"linkB{s}", -0.05, y, -0.4),
                  _sdf_joint(f"kneeD{s}", f"linkB{s}", f"shank{s}", -0.04, y, -0.5),
                  _sdf_joint(f"ankle{s}", f"shank{s}", f"foot{s}", 0, y, -0.9)]
    path = tmp_path / "biped.sdf"
    path.write_text('<sdf version="1.7"><model name="biped">' + "\n".join(parts) + "</model></sdf>\n")
    return path


@pytest.mark.parametrize("make", [biped_urdf, biped_sdf])
def test_biped_with_four_bar_knees(tmp_path: Path, make: object) -> None:
    g = load_graph(str(make(tmp_path)))  # type: ignore[operator]
    assert g.n_loops == 2 and g.nq == 12
    a = analyze_graph(g, body="footL")
    assert (a.mobility, a.dof, a.motion_type) == (6, 3, "2T1R")
    b = analyze_graph(g, body="footL", relative_to="footR")
    assert (b.dof, b.motion_type) == (3, "2T1R")
    shank = analyze_graph(g, body="shankL", relative_to="thighL")  # the knee alone: one rotation
    assert (shank.dof, shank.motion_type) == (1, "1R")
    (t,) = shank.twist_rows
    # its axis: along y through the instant centre AC ∩ BD = (−0.05/3, 0.1, −0.4 − 1/3 · 1.0)
    point = np.cross(t[:3], t[3:]) / float(t[:3] @ t[:3])
    assert np.allclose(point[[0, 2]], [-0.05 / 3, -0.4 - 0.1 / 0.3], atol=1e-9)



@pytest.mark.parametrize("make", [biped_urdf, biped_sdf])
def test_a_graph_of_no_mechanism_shape_is_its_own_error_type(tmp_path: Path, make: object,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    """The biped's loops are inside its legs: no chain, loop or legs to one platform. ``storm_core.load``
    says so with :class:`storm_core.io.NotAMechanismError` (a ``ValueError``), which is what sends
    ``storm analyze`` to the graph analysis (the whole body: 12 joints, 2 loops, mobility 6)."""
    from storm_core.io import NotAMechanismError
    from storm_core.io import load_model as load
    from storm_sim.app.cli import main

    path = make(tmp_path)  # type: ignore[operator]
    with pytest.raises(NotAMechanismError, match="analyse it as a graph"):
        load(path)
    assert issubclass(NotAMechanismError, ValueError)
    assert main(["analyze", str(path), "--tip", "footL"]) == 0
    assert "mobility 6" in capsys.readouterr().out


# ---- a gripper whose fingers mimic: the whole body ------------------------------------------------

GRIPPER = """<robot name="gripper">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="palm"/><link name="f1"/><link name="f2"/>
  <link name="camera"/>
  <joint name="J1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="J2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 1"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="J3" type="continuous"><parent link="l2"/><child link="palm"/><origin xyz="1 0 0"/>
    <axis xyz="1 0 0"/></joint>
  <joint name="cam" type="fixed"><parent link="palm"/><child link="camera"/><origin xyz="0 0 0.1"/></joint>
  <joint name="F1" type="prismatic"><parent link="palm"/><child link="f1"/><origin xyz="0.1 0 0"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <joint name="F2" type="prismatic"><parent link="palm"/><child link="f2"/><origin xyz="0.1 0 0"/>
    <axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/>{mimic}</joint>
</robot>
"""


def test_gripper_whole_body_mobility_counts_the_mimic(tmp_path: Path) -> None:
    """Three arm joints and two fingers: 5 freedoms, 4 with F2 mimicking F1 (the fixed camera merges
    into the palm). The fingers slide on +y and −y: f2 relative to f1 moves along y (1T); with the
    multiplier −1 (q_F2 = −q_F1) both move the same way, so f2 cannot move relative to f1 (DOF 0)."""
    path = tmp_path / "gripper.urdf"
    path.write_text(GRIPPER.format(mimic=""))
    free = load_graph(str(path))
    assert len(free.bodies) == 6 and analyze_graph(free).mobility == 5
    assert analyze_graph(free, body="f2", relative_to="f1").motion_type == "1T"
    path.write_text(GRIPPER.format(mimic='<mimic joint="F1" multiplier="1"/>'))
    a = analyze_graph(load_graph(str(path)), body="f2", relative_to="f1")
    assert a.mobility == 4 and (a.dof, a.motion_type) == (1, "1T")
    path.write_text(GRIPPER.format(mimic='<mimic joint="F1" multiplier="-1"/>'))
    b = analyze_graph(load_graph(str(path)), body="f2", relative_to="f1")
    assert b.mobility == 4 and (b.dof, b.motion_type) == (0, "0")


# ---- SDF: mimic joints, several models, unsupported elements ----------------------------------------

def _slide(name: str, parent: str, child: str, axis: str, mimic: str = "") -> str:
    return (f'<joint name="{name}" type="prismatic"><parent>{parent}</parent><child>{child}</child>'
            f'<axis><xyz>{axis}</xyz>{mimic}</axis></joint>')


def gripper_sdf(mimic: str) -> str:
    """A palm on a slide (x) with two fingers sliding on +y and −y; two models in one file."""
    links = "".join(f'<link name="{n}"/>' for n in ("palm", "f1", "f2"))
    joints = (_slide("X", "world", "palm", "1 0 0") + _slide("F1", "palm", "f1", "0 1 0")
              + _slide("F2", "palm", "f2", "0 -1 0", mimic))
    other = '<model name="table"><link name="top"/></model>'
    return f'<sdf version="1.11"><model name="gripper">{links}{joints}</model>{other}</sdf>\n'


def test_sdf_mimic_and_several_models(tmp_path: Path) -> None:
    """X, F1, F2: mobility 3, 2 with F2 mimicking F1; the file has two models: model= chooses."""
    path = tmp_path / "gripper.sdf"
    path.write_text(gripper_sdf(""))
    with pytest.raises(ValueError, match=r"2 models \('gripper', 'table'\); pass model= to choose") as exc:
        load_graph(str(path))
    assert "\n" not in str(exc.value)
    assert analyze_graph(load_graph(str(path), model="gripper")).mobility == 3
    path.write_text(gripper_sdf('<mimic joint="F1"><multiplier>-1</multiplier></mimic>'))
    a = analyze_graph(load_graph(str(path), model="gripper"), body="f2", relative_to="f1")
    assert (a.mobility, a.dof) == (2, 0)  # q_F2 = −q_F1: both fingers move the same way
    path.write_text(gripper_sdf('<mimic joint="F9"/>'))
    with pytest.raises(ValueError, match=r"gripper\.sdf:1: <joint> .*'F2'.*<mimic>.*'F9' is not defined"):
        load_graph(str(path), model="gripper")


def test_unsupported_joint_types_name_the_element_and_its_line(tmp_path: Path) -> None:
    path = tmp_path / "screw.sdf"
    path.write_text('<sdf version="1.7"><model name="m">\n<link name="a"/><link name="b"/>\n'
                    '<joint name="s" type="gearbox"><parent>a</parent><child>b</child></joint>\n'
                    '</model></sdf>\n')
    with pytest.raises(ValueError, match=r"screw\.sdf:3: <joint> .*'s'.*unknown joint type 'gearbox'") as exc:
        load_graph(str(path))
    assert "\n" not in str(exc.value)
    urdf = tmp_path / "float.urdf"
    urdf.write_text('<robot name="r">\n<link name="a"/><link name="b"/>\n<joint name="f" type="floating">'
                    '<parent link="a"/><child link="b"/></joint>\n</robot>\n')
    with pytest.raises(ValueError, match=r"float\.urdf:3: <joint> .*'f'.*floating joint is not supported"):
        load_graph(str(urdf))


def test_a_graph_without_moving_joints_is_an_error(tmp_path: Path) -> None:
    path = tmp_path / "rigid.urdf"
    path.write_text('<robot name="rigid"><link name="a"/><link name="b"/><joint name="f" type="fixed">'
                    '<parent link="a"/><child link="b"/></joint></robot>')
    with pytest.raises(ValueError, match="'rigid': the model has no moving joint"):
        analyze_graph(load_graph(str(path)))


def test_a_mechanism_at_an_open_pose_names_its_loop_gap() -> None:
    """The four-bar as Mechanism.loop (platform: the coupler), the crank alone turned by 0.2 rad: leg 1
    carries the coupler's C to Rz(0.2)·C, leg 2 leaves it at C: 2 |C| sin(0.1) = 0.4992 m, 11.46 deg."""
    from storm_core import Mechanism, analyze

    g = four_bar()
    mech = Mechanism.loop([e.joint for e in g.edges], platform_link=2)
    q = mech.configuration({"A": 0.2})
    (gap,) = mech.loop_gaps(q)
    assert gap.distance == pytest.approx(2 * 2.5 * np.sin(0.1)) and gap.angle == pytest.approx(0.2)
    with pytest.raises(ValueError, match=r"the loop: loop gap 0\.499 m, 11\.5 deg\); solve them first"):
        analyze(mech, q)
    assert mech.loop_gaps(mech.close(q).q)[0].distance < 1e-9


def test_graph_analysis_as_json() -> None:
    import json

    a = analyze_graph(four_bar(), four_bar().configuration({"A": 0.2}), body="coupler", close=True)
    data = json.loads(json.dumps(a.to_dict(), allow_nan=False))
    assert (data["mobility"], data["dof"], data["motion_type"], data["loops"]) == (1, 1, "1R", 1)
    assert data["closed"] and data["gaps"][0]["joint"] == "C" and len(data["twists"]) == 1


def test_cli_analyzes_a_graph_file_closes_loops_and_takes_tol(tmp_path: Path) -> None:
    """``storm analyze`` of the biped (not a chain, a loop or legs to one platform) prints the graph
    analysis; --tip/--base choose the bodies; an open knee is refused with its gap unless --close; the
    four-bar URDF loop at an open --q likewise; --tol is the tolerance reported."""
    import json

    from cli_helpers import assert_one_line_error, storm_batch

    biped = str(biped_urdf(tmp_path))
    fourbar = str(Path(__file__).resolve().parent / "data" / "fourbar_closure.urdf")
    runs = storm_batch([
        ["analyze", biped, "--tip", "footL", "--base", "footR"],
        ["analyze", biped, "--json", "--tip", "shankL", "--base", "thighL", "--q", "kneeAL=0.1"],
        ["analyze", biped, "--json", "--tip", "shankL", "--base", "thighL", "--q", "kneeAL=0.1", "--close"],
        ["analyze", biped, "--keyframe", "home"],
        ["analyze", fourbar, "--q", "J1=0.3"],
        ["analyze", fourbar, "--q", "J1=0.3", "--close", "--tol", "1e-6"],
    ])
    assert runs[0].returncode == 0, runs[0].stderr
    assert "mobility 6" in runs[0].stdout and "footL relative to footR: DOF 3 (2T1R)" in runs[0].stdout
    assert_one_line_error(runs[1], "kneeDL", "loop gap", "--close")
    data = json.loads(runs[2].stdout)
    assert (data["dof"], data["motion_type"], data["closed"]) == (1, "1R", True)
    assert_one_line_error(runs[3], "--keyframe", "analysed as a graph")
    assert_one_line_error(runs[4], "the loops do not close", "loop gap", "--close")
    assert runs[5].returncode == 0, runs[5].stderr
    assert "DOF 1" in runs[5].stdout and "tol 1.0e-06" in runs[5].stdout
