"""One loader for every format (``storm_core.io.load_model``, ``storm_sim.load``): URDF and SDF robots written
here (a 7-joint arm, an arm with a two-finger gripper), the tip and base chosen, poses as arguments of the
analysis, and MuJoCo's Jacobian of the same URDF as the independent check."""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
import pytest

import storm_core
import storm_sim
from storm_core import analyze
from storm_sim.app.cli import main

INERTIAL = ('<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/>'
            "</inertial>")
AXES7 = ["0 0 1", "0 1 0", "0 0 1", "0 1 0", "0 0 1", "0 1 0", "0 0 1"]


def arm7_urdf() -> str:
    """A 7-joint arm like an iiwa: axes z y z y z y z, stacked 0.3 m apart on the vertical line."""
    links = "".join(f'<link name="{n}">{INERTIAL}</link>' for n in [*(f"link{i}" for i in range(8)), "tool0"])
    joints = "".join(
        f'<joint name="j{i + 1}" type="revolute"><parent link="link{i}"/><child link="link{i + 1}"/>'
        f'<origin xyz="0 0 {0.1 if i == 0 else 0.3}"/><axis xyz="{AXES7[i]}"/>'
        '<limit lower="-2.9" upper="2.9" effort="100" velocity="1"/></joint>' for i in range(7))
    tool = ('<joint name="flange" type="fixed"><parent link="link7"/><child link="tool0"/>'
            '<origin xyz="0 0 0.1"/></joint>')
    return f'<?xml version="1.0"?><robot name="arm7">{links}{joints}{tool}</robot>'


def arm7_sdf() -> str:
    """The same arm in SDF (joint poses in the child link frame, which sits at the joint)."""
    links, joints = [], []
    for i in range(8):
        links.append(f'<link name="link{i}"><pose>0 0 {0.1 + 0.3 * (i - 1) if i else 0} 0 0 0</pose></link>')
    links.append('<link name="tool0"><pose>0 0 2.0 0 0 0</pose></link>')
    joints.append('<joint name="fix" type="fixed"><parent>world</parent><child>link0</child></joint>')
    for i in range(7):
        joints.append(f'<joint name="j{i + 1}" type="revolute"><parent>link{i}</parent>'
                      f'<child>link{i + 1}</child>'
                      f'<axis><xyz>{AXES7[i]}</xyz><limit><lower>-2.9</lower><upper>2.9</upper></limit></axis>'
                      '</joint>')
    joints.append('<joint name="flange" type="fixed"><parent>link7</parent><child>tool0</child></joint>')
    return f'<sdf version="1.7"><model name="arm7">{"".join(links)}{"".join(joints)}</model></sdf>'


def gripper_urdf() -> str:
    """A 3R arm (z, y, y) with a palm and two fingers sliding along +y and -y."""
    body = "".join(f'<link name="{n}">{INERTIAL}</link>' for n in
                   ("base", "l1", "l2", "l3", "palm", "left_finger", "right_finger"))

    def joint(name: str, kind: str, parent: str, child: str, xyz: str, axis: str) -> str:
        lim = '<limit lower="-1" upper="1" effort="1" velocity="1"/>' if kind != "fixed" else ""
        return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                f'<origin xyz="{xyz}"/><axis xyz="{axis}"/>{lim}</joint>')

    joints = (joint("shoulder_pan", "revolute", "base", "l1", "0 0 0.1", "0 0 1")
              + joint("shoulder_lift", "revolute", "l1", "l2", "0 0 0.2", "0 1 0")
              + joint("elbow", "revolute", "l2", "l3", "0 0 0.4", "0 1 0")
              + joint("wrist", "fixed", "l3", "palm", "0 0 0.3", "1 0 0")
              + joint("left", "prismatic", "palm", "left_finger", "0 0.02 0.05", "0 1 0")
              + joint("right", "prismatic", "palm", "right_finger", "0 -0.02 0.05", "0 -1 0"))
    return f'<robot name="gripper">{body}{joints}</robot>'


@pytest.fixture()
def files(tmp_path: Path) -> dict[str, Path]:
    out = {}
    texts = {"arm7.urdf": arm7_urdf(), "arm7.sdf": arm7_sdf(), "gripper.urdf": gripper_urdf()}
    for name, text in texts.items():
        (tmp_path / name).write_text(text, encoding="utf-8")
        out[name] = tmp_path / name
    # the same URDF under a name that says nothing: the content decides
    (tmp_path / "robot.txt").write_text(arm7_urdf(), encoding="utf-8")
    out["robot.txt"] = tmp_path / "robot.txt"
    return out


def _json(capsys: pytest.CaptureFixture[str], *args: str) -> dict:  # type: ignore[type-arg]
    assert main(["analyze", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)  # type: ignore[no-any-return]


def test_every_format_gives_an_imported_model(files: dict[str, Path]) -> None:
    urdf = storm_core.io.load_model(files["arm7.urdf"])
    sdf = storm_core.io.load_model(files["arm7.sdf"])
    same = storm_sim.load(files["robot.txt"])
    assert (urdf.format, sdf.format, same.format) == ("urdf", "sdf", "urdf")
    assert [j.name for j in urdf.mechanism.joints] == [f"j{i}" for i in range(1, 8)]
    for m in (sdf, same):  # the same arm, joint for joint
        np.testing.assert_allclose(m.mechanism.joint_screws(), urdf.mechanism.joint_screws(), atol=1e-12)
    assert urdf.tip == "link7" and set(urdf.joints) == {f"j{i}" for i in range(1, 8)}
    assert storm_core.io.load_urdf(files["arm7.urdf"]).mechanism.joint_screws().shape == (7, 6)  # old API
    mjcf = files["arm7.urdf"].with_name("m.xml")
    mjcf.write_text("<mujoco><worldbody/></mujoco>", encoding="utf-8")
    with pytest.raises(ValueError, match="storm_sim.load"):
        storm_core.io.load_model(mjcf)


def test_straight_seven_joint_arm_is_rank_3_of_6(files: dict[str, Path],
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    """Upright, the four z joints are one line (the rotation about z), the three y joints at heights 0.4,
    1.0, 1.6 on that line span the rotation about y and the translation along x: rank 3; generic 6, so
    three directions are lost. The tool point on the line moves along x only: rank 1 of 3."""
    for name in ("arm7.urdf", "arm7.sdf"):
        pose = _json(capsys, str(files[name]), "--tip", "tool0", "--point", "0,0,0")["pose"]
        assert (pose["dof"], pose["generic_dof"], pose["singular"]) == (3, 6, True), name
        assert len(pose["lost_directions"]) == 3
        assert (pose["point"]["rank"], pose["point"]["generic_rank"]) == (1, 3)
        assert pose["point"]["world"] == pytest.approx([0, 0, 2.0])
        assert pose["whole_body"] == {"freedoms": 7, "mobility": 7}
    assert main(["analyze", str(files["arm7.urdf"])]) == 0
    assert "singular: rank 3 of 6; lost directions (3):" in capsys.readouterr().out


@pytest.mark.parametrize("values", ["", "j2=0.5", "j2=0.5,j4=-0.7", "j2=0.5,j4=-0.7,j6=1.1,j3=0.4",
                                    "j4=1e-12"])
def test_urdf_and_sdf_agree_with_mujocos_jacobian(files: dict[str, Path], values: str,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    """MuJoCo compiles the same URDF; the rank of mj_jacBody of link7 (twist) and of its origin's
    velocity at the same joint values is the independent answer."""
    extra = ["--q", values] if values else []
    poses = [_json(capsys, str(files[n]), "--point", "0,0,0", *extra)["pose"]
             for n in ("arm7.urdf", "arm7.sdf")]
    m = mujoco.MjModel.from_xml_path(str(files["arm7.urdf"]))
    d = mujoco.MjData(m)
    for item in filter(None, values.split(",")):
        name, v = item.split("=")
        d.qpos[m.jnt_qposadr[m.joint(name).id]] = float(v)
    mujoco.mj_forward(m, d)
    jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacBody(m, d, jp, jr, m.body("link7").id)

    def rank(a: np.ndarray) -> int:
        s = np.linalg.svd(a, compute_uv=False)
        return int(np.sum(s > 1e-9 * s[0]))

    for pose in poses:
        assert pose["dof"] == rank(np.vstack([jr, jp]))
        assert pose["point"]["rank"] == rank(jp)
        np.testing.assert_allclose(pose["point"]["world"], d.xpos[m.body("link7").id], atol=1e-9)


def test_gripper_tip_choice_and_base(files: dict[str, Path], capsys: pytest.CaptureFixture[str]) -> None:
    path = str(files["gripper.urdf"])
    assert main(["analyze", path]) == 2
    err = capsys.readouterr().err
    assert "link 'l3' has 2 moving child joints ('left', 'right')" in err  # the palm is fixed to l3
    assert "tip= (--tip) one of left_finger, right_finger" in err
    # pan z at the origin; lift and elbow about y, one above the other: rotation y and translation x;
    # the finger slides along y: rank 4, at zero and in general
    pose = _json(capsys, path, "--tip", "left_finger")["pose"]
    assert (pose["dof"], pose["generic_dof"]) == (4, 4)
    assert pose["whole_body"] == {"freedoms": 5, "mobility": 5}
    # finger against finger: two slides on one line, rank 1 (1T)
    data = _json(capsys, path, "--base", "left_finger", "--tip", "right_finger")
    assert (data["pose"]["dof"], data["motion_type"]) == (1, "1T")
    model = storm_core.io.load_model(path, base="left_finger", tip="right_finger")
    # coordinates keep their file meaning (child relative to parent) though "left" is traversed backwards:
    # seen from the left finger, the right finger moves by -(left + right) along y
    p0 = model.point(model.q(), np.zeros(3))
    np.testing.assert_allclose(model.point(model.q("left=0.01,right=0.02"), np.zeros(3)) - p0, [0, -0.03, 0],
                               atol=1e-12)


def test_pose_is_an_argument_of_the_analysis(files: dict[str, Path]) -> None:
    """One import, then poses one by one and as a batch; random poses stay inside the limits."""
    model = storm_sim.load(files["arm7.urdf"])
    qs = model.random_q(7, 50)
    assert qs.shape == (50, 7) and np.all(np.abs(qs) <= 2.9)
    batch = storm_core.analyze_batch(model.mechanism, qs)
    assert set(batch.dof.tolist()) == {6}
    assert [analyze(model.mechanism, q).dof for q in qs[:3]] == batch.dof[:3].tolist()
    # upright but for the elbow j4: the z joints 1, 3 on one line, 5, 7 on another, and three y joints:
    # j1 = j3 and j5 = j7 leave five distinct screws (rank 5)
    assert analyze(model.mechanism, model.q(j4=0.9)).dof == 5
    with pytest.raises(ValueError, match="no joint named 'j9'"):
        model.q(j9=1.0)


@pytest.mark.parametrize(("name", "case"), [(e.name, c.name) for e in storm_core.library.LIBRARY
                                            for c in e.singular if c.constraint_singular])
def test_pose_check_finds_the_librarys_constraint_singularities(name: str, case: str) -> None:
    """The library's constraint-singular geometries (literature values: the four-bar flat at crank angle
    π, the 3-UPU with equal radii): DOF here as recorded, generic DOF the entry's own."""
    from storm_core.analysis._singular import pose_check

    entry = storm_core.library.LIBRARY[name]
    c = entry.singular_case(case)
    check = pose_check(analyze(entry.build(**c.params)))
    assert (check.dof, check.generic_dof, check.singular) == (c.dof, entry.expected.dof, True)
    text = "\n".join(check.lines())
    assert f"singular: DOF {c.dof} here, {entry.expected.dof} nearby (a constraint singularity)" in text
    assert len(check.gained) == c.dof - entry.expected.dof


def test_first_order_mobile_model_has_no_generic_dof(capsys: pytest.CaptureFixture[str]) -> None:
    """No nearby pose of the first-order deployable four-bar closes its loops: said, not guessed."""
    assert main(["analyze", "deployable-four-bar-first-order"]) == 0
    assert "generic DOF not known (no nearby pose closes the loops)" in capsys.readouterr().out


def test_an_mjcf_file_is_compiled_once_for_its_load_and_its_dynamics(tmp_path: Path) -> None:
    """``storm validate FILE.xml`` loads the file, then reads its masses: one compile serves both, and a
    file changed in between is compiled again."""
    from storm_sim.model import mjcf_dynamics
    from storm_sim.model._load import compiled_mjcf

    path = tmp_path / "arm.xml"
    body = '<body name="b1"><joint name="j1" type="hinge"/><geom size="0.1" mass="2"/></body>'
    path.write_text(f"<mujoco><worldbody>{body}</worldbody></mujoco>")
    first = compiled_mjcf(path)
    assert storm_sim.load(path).mechanism.nq == 1
    assert compiled_mjcf(path) is first
    assert mjcf_dynamics(path).inertias["b1"].mass == pytest.approx(2.0)
    assert compiled_mjcf(path) is first
    second = '<body name="b2" pos="1 0 0"><joint name="j2" type="slide"/><geom size="0.1" mass="3"/></body>'
    path.write_text(f"<mujoco><worldbody>{body}{second}</worldbody></mujoco>")
    assert compiled_mjcf(path) is not first
    assert mjcf_dynamics(path).inertias["b2"].mass == pytest.approx(3.0)
