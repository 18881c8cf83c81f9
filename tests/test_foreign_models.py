"""Robot files nobody on this project wrote: the MuJoCo models that ship inside dm_control and gymnasium,
through the ``storm`` command (one import, the tip chosen, the pose chosen, singular poses said out loud).

The DOF of each model is written down by hand from its joint list (the reasoning is beside each row) and
checked at the zero pose and at random poses; singular poses are checked against MuJoCo's own Jacobian
(``mj_jac`` of the tip body), an independent computation.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import mujoco
import numpy as np
import pytest
from cli_helpers import assert_one_line_error, storm

from storm_core import analyze
from storm_sim import load
from storm_sim.app.cli import main


def _package(name: str) -> Path:
    spec = importlib.util.find_spec(name)  # the installed package's folder, without importing it
    assert spec is not None and spec.submodule_search_locations
    return Path(next(iter(spec.submodule_search_locations)))


DM = _package("dm_control") / "suite"
GYM = _package("gymnasium") / "envs" / "mujoco" / "assets"

# (file, tip, base, DOF at the zero pose, generic DOF, freedoms of all the file's joints, whole-body
# mobility: the freedoms less the couplings; omitted when equal); the reasoning:
# "P" a slide, "R" a hinge; parallel hinges span one rotation and the translations perpendicular to the
# axis along the offsets between their lines; a free joint alone spans all six.
TABLE = [
    # two hinges about y on different lines: the rotation and one translation (1T1R), at any pose
    (DM / "acrobot.xml", None, None, 2, 2, 2),
    # slider along x, hinge about y: 1T1R
    (DM / "cartpole.xml", None, None, 2, 2, 2),
    # one hinge
    (DM / "pendulum.xml", None, None, 1, 1, 1),
    # two slides x, y: 2T
    (DM / "point_mass.xml", None, None, 2, 2, 2),
    # shoulder and wrist about z: 1T1R (the fingertip point is another matter, see below)
    (DM / "reacher.xml", None, None, 2, 2, 2),
    # slides x, y and a hinge about z: the planar 2T1R
    (DM / "swimmer.xml", None, None, 3, 3, 3),
    # slides x, z and five hinges about y, one chain to the foot: planar, 2T1R
    (DM / "hopper.xml", None, None, 3, 3, 7),
    # the same planar root (x, z, y) and the front leg: 2T1R; the back leg's 3 joints count in the body
    (DM / "cheetah.xml", "ffoot", None, 3, 3, 9),
    # from the torso: thigh, shin, foot about y, on three lines not in one plane (their joint points are
    # not collinear in x-z): 2T1R
    (DM / "cheetah.xml", "bfoot", "torso", 3, 3, 9),
    # planar root (z, x, y) and one leg: 2T1R
    (DM / "walker.xml", "left_foot", None, 3, 3, 9),
    # proximal and distal hinges: 2 (the spinner's hinge counts in the body)
    (DM / "finger.xml", "distal", None, 2, 2, 3),
    (DM / "finger.xml", "spinner", None, 1, 1, 3),
    # the ball's slides x, z: 2T; the cup's two slides count in the body
    (DM / "ball_in_cup.xml", "ball", None, 2, 2, 4),
    # the free root alone spans all six; the body: 6 + 21 hinges
    (DM / "humanoid.xml", "left_hand", None, 6, 6, 27),
    # from the torso: two shoulder hinges meeting at the shoulder and the elbow hinge off that point: 3
    (DM / "humanoid.xml", "left_hand", "torso", 3, 3, 27),
    # from the torso: two fin hinges (roll, pitch): 2; the body: free root 6 + 7 hinges
    (DM / "fish.xml", "finleft", "torso", 2, 2, 13),
    # gymnasium's ant: free root; one leg from the torso is hip + ankle: 2 (legs' bodies are unnamed:
    # the error and --tip name them body<id>); body: 6 + 8 hinges
    (GYM / "ant.xml", "body4", None, 6, 6, 14),
    (GYM / "ant.xml", "body4", "torso", 2, 2, 14),
    (GYM / "half_cheetah.xml", "ffoot", None, 3, 3, 9),
    # slides x, z, hinge y, then thigh, leg, foot about y: 2T1R
    (GYM / "hopper.xml", None, None, 3, 3, 6),
    # from the torso to the left foot: abdomen z, y, x and hip x, z, y and knee (7 hinges): 6
    (GYM / "humanoid.xml", "left_foot", "torso", 6, 6, 23),
    # slider along x, hinges about y at the cart and at the pole's top (0.6 above): at zero the offset
    # between the hinges is vertical, so their translation is along x, the slider's own direction: rank 2;
    # a tilted pole adds the z translation: generic 3 -- a singular pose from the file itself
    (GYM / "inverted_double_pendulum.xml", None, None, 2, 3, 3),
    (GYM / "inverted_pendulum.xml", None, None, 2, 2, 2),
    # slides x, y, hinge z: 2T1R
    (GYM / "point.xml", None, None, 3, 3, 3),
    # pusher's 7-joint arm, stretched along the line y = -0.6, z = 0 at zero: the three x rolls lie on
    # that line (one screw [x; 0.6 z]), the three y flexes at x = 0.1, 0.5, 0.821 on it span {ωy, vz},
    # the z pan at (0, -0.6, 0) is [z; -0.6 x]: rank 4 ({ωx, ωy, vz, ωz - 0.6 vx}); generic 6
    (GYM / "pusher.xml", "tips_arm", None, 4, 6, 11),
    # joint0, joint1 about z: 2; the target's two slides count in the body
    (GYM / "reacher.xml", "fingertip", None, 2, 2, 4),
    # two slides and three hinges about z: 2T1R
    (GYM / "swimmer.xml", None, None, 3, 3, 5),
    (GYM / "walker2d.xml", "foot_left", None, 3, 3, 9),
    # dm_control's quadruped: a front leg from the torso is yaw, pitch, knee, ankle, with a fixed-tendon
    # equality on pitch + knee + ankle: 3 joint freedoms left, spanning a 3-system (the yaw's rotation,
    # and the pitch-plane rotation and translation); the body: free root 6 + 16 hinges + the ball's free
    # joint 6 = 28, less the 4 leg couplings: 24
    (DM / "quadruped.xml", "toe_front_left", "torso", 3, 3, 28, 24),
    # the manipulator's arm and finger: six hinges about y (planar): 3; the thumb-finger tendon coupling
    # (the thumb is off this chain) takes one of the 14 freedoms
    (DM / "manipulator.xml", "fingertip", None, 3, 3, 14, 13),
]


Row = tuple[Path, str | None, str | None, int, int, int] | tuple[Path, str | None, str | None, int, int, int,
                                                                 int]


def _ids(row: Row) -> str:
    return "-".join(x for x in (row[0].parent.parent.name if row[0].parent == GYM else "dm", row[0].stem,
                                row[2], row[1]) if x)


def _analyze_json(capsys: pytest.CaptureFixture[str], path: Path, tip: str | None, base: str | None,
                  *extra: str) -> dict:  # type: ignore[type-arg]
    args = ["analyze", str(path), "--json", *extra]
    if tip is not None:
        args += ["--tip", tip]
    if base is not None:
        args += ["--base", base]
    assert main(args) == 0
    return json.loads(capsys.readouterr().out)  # type: ignore[no-any-return]


@pytest.mark.parametrize("row", TABLE, ids=[_ids(r) for r in TABLE])
def test_library_model_gives_the_dof_its_joints_imply(row: Row, capsys: pytest.CaptureFixture[str]) -> None:
    path, tip, base, zero, generic, freedoms = row[:6]
    mobility = row[6] if len(row) > 6 else freedoms
    data = _analyze_json(capsys, path, tip, base)
    pose = data["pose"]
    assert (pose["dof"], pose["generic_dof"], pose["singular"]) == (zero, generic, zero != generic)
    assert pose["whole_body"] == {"freedoms": freedoms, "mobility": mobility}
    for seed in (1, 2):  # random poses inside the limits: generic
        pose = _analyze_json(capsys, path, tip, base, "--random-pose", str(seed))["pose"]
        assert (pose["dof"], pose["generic_dof"], pose["singular"]) == (generic, generic, False), seed


def _mj_ranks(path: Path, tip: str, base: str | None, qpos: np.ndarray) -> tuple[int, int]:
    """MuJoCo's own answer: ranks of the tip body's twist Jacobian and of its origin's velocity Jacobian
    (relative to ``base`` when given), from ``mj_jac`` at ``qpos``."""
    m = mujoco.MjModel.from_xml_path(str(path))
    d = mujoco.MjData(m)
    d.qpos[:] = qpos
    mujoco.mj_forward(m, d)
    bid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, tip)
    point = np.array(d.xpos[bid])

    def jac(body: int) -> np.ndarray:
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jac(m, d, jp, jr, point, body)
        return np.vstack([jr, jp])

    j = jac(bid)
    if base is not None:
        j = j - jac(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, base))

    def rank(a: np.ndarray) -> int:
        s = np.linalg.svd(a, compute_uv=False)
        return int(np.sum(s > 1e-9 * s[0]))

    return rank(j), rank(j[3:])


MJ_CASES = [
    # (file, tip, base, {joint: qpos}): singular and regular poses of hinge-and-slide models
    (GYM / "inverted_double_pendulum.xml", "pole2", None, {}),
    (GYM / "inverted_double_pendulum.xml", "pole2", None, {"hinge": 0.4}),
    (GYM / "pusher.xml", "tips_arm", None, {}),
    (GYM / "pusher.xml", "tips_arm", None, {"r_elbow_flex_joint": -1.0}),
    (GYM / "pusher.xml", "tips_arm", None, {"r_elbow_flex_joint": -1.0, "r_wrist_flex_joint": -0.5,
                                            "r_shoulder_lift_joint": 0.3}),
    (DM / "reacher.xml", "finger", None, {}),
    (DM / "reacher.xml", "finger", None, {"wrist": 0.7}),
    (DM / "cheetah.xml", "bfoot", "torso", {}),
    (DM / "humanoid.xml", "left_hand", "torso", {"left_elbow": -1.2}),
]


@pytest.mark.parametrize("case", MJ_CASES, ids=lambda c: f"{c[0].stem}-{c[1]}-{len(c[3])}")
def test_dof_and_point_rank_agree_with_mujocos_jacobian(case: tuple[Path, str, str | None, dict[str, float]],
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    path, tip, base, values = case
    q_text = ",".join(f"{k}={v}" for k, v in values.items())
    data = _analyze_json(capsys, path, tip, base, "--point", "0,0,0", *(["--q", q_text] if values else []))
    pose = data["pose"]
    model = mujoco.MjModel.from_xml_path(str(path))
    qpos = np.array(model.qpos0)
    for name, v in values.items():
        qpos[model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)]] = v
    twist_rank, point_rank = _mj_ranks(path, tip, base, qpos)
    assert pose["dof"] == twist_rank
    assert pose["point"]["rank"] == point_rank


def test_straight_reacher_is_singular_for_its_fingertip(capsys: pytest.CaptureFixture[str]) -> None:
    """dm_control's reacher at zero: both hinges about z, the fingertip on the line through them: two
    independent twists, but the fingertip moves along y only (rank 1 of 2); the lost direction is the
    radial one, along x."""
    pose = _analyze_json(capsys, DM / "reacher.xml", None, None, "--point", "0,0,0")["pose"]
    assert (pose["dof"], pose["generic_dof"]) == (2, 2)
    assert (pose["point"]["rank"], pose["point"]["generic_rank"], pose["singular"]) == (1, 2, True)
    lost = np.array(pose["point"]["lost_directions"])
    assert lost.shape == (1, 3) and abs(abs(lost[0, 0]) - 1) < 1e-9
    assert main(["analyze", str(DM / "reacher.xml"), "--point", "0,0,0"]) == 0
    text = capsys.readouterr().out
    assert "velocity rank 1 of 2 (singular)" in text


def test_text_report_says_singular_and_names_the_lost_direction(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", str(GYM / "inverted_double_pendulum.xml")]) == 0
    text = capsys.readouterr().out
    assert "DOF at this pose 2, generic DOF 3" in text
    assert "singular: rank 2 of 3; lost directions (1):" in text
    assert "translation along (0, 0, 1)" in text  # the tilt the vertical pole cannot give
    assert "whole body: 3 joint freedoms, mobility 3" in text


def test_one_import_any_pose_matches_a_fresh_import_at_that_state() -> None:
    """The imported mechanism's coordinates are qpos - qpos0: its joint screws at q equal those of the
    file imported afresh at qpos0 + q (the old way, one import per pose)."""
    from storm_sim import mechanism_from_file

    path = GYM / "pusher.xml"
    model = load(path, tip="tips_arm")
    m = mujoco.MjModel.from_xml_path(str(path))
    rng = np.random.default_rng(5)
    for _ in range(3):
        q = model.random_q(int(rng.integers(1000)))
        qpos = np.array(m.qpos0)
        for name, joint in model.joints.items():
            if joint.indices:
                qpos[m.jnt_qposadr[m.joint(name).id]] += q[joint.indices[0]]
        fresh = mechanism_from_file(path, qpos=qpos, end_body="tips_arm")
        np.testing.assert_allclose(model.mechanism.joint_screws(q), fresh.joint_screws(), atol=1e-9)
        assert analyze(model.mechanism, q).dof == analyze(fresh).dof


def test_keyframes_and_free_and_ball_joints_convert_to_the_same_pose(tmp_path: Path) -> None:
    """A keyframe's qpos (a free root's position and quaternion, a ball's quaternion, a hinge with a ref)
    gives the q whose tip point is where MuJoCo puts it."""
    xml = tmp_path / "robot.mjcf"  # not a .xml name: the content decides
    xml.write_text("""<mujoco model="mixed"><compiler angle="radian"/><worldbody>
      <body name="root" pos="0.2 -0.1 1" quat="0.9 0.1 0.3 -0.2"><freejoint name="free"/><geom size=".1"/>
        <body name="upper" pos="0.3 0 0" quat="0.8 0 0.6 0"><joint name="ball" type="ball"/><geom size=".05"/>
          <body name="lower" pos="0 0.4 0.1"><joint name="elbow" axis="1 1 0" ref="0.5"/><geom size=".05"/>
            <site name="tip" pos="0.1 0.2 0.3"/></body></body></body></worldbody>
      <keyframe><key name="wave" qpos="1 2 3  0.7 0.1 -0.5 0.5  0.6 -0.3 0.7 0.2  1.4"/></keyframe>
    </mujoco>""", encoding="utf-8")
    model = load(xml, tip="lower")
    assert model.format == "mjcf" and model.joints["elbow"].offset == (0.5,)
    assert model.q(elbow=0.8)[model.joints["elbow"].indices[0]] == pytest.approx(0.3)
    m = mujoco.MjModel.from_xml_path(str(xml))
    d = mujoco.MjData(m)
    for key in (None, "wave"):
        if key is not None:
            mujoco.mj_resetDataKeyframe(m, d, 0)
        mujoco.mj_forward(m, d)
        q = model.keyframe(key) if key is not None else model.q()
        site = m.site("tip")
        np.testing.assert_allclose(model.point(q, np.array(site.pos)), d.site_xpos[site.id], atol=1e-9)


def test_unambiguous_default_and_candidate_tips() -> None:
    assert_one_line_error(storm("analyze", str(GYM / "humanoid.xml")), "4 tips",
                          "right_lower_arm, left_lower_arm, right_foot, left_foot", "--tip")
    assert_one_line_error(storm("analyze", str(GYM / "ant.xml")), "body4, body7, body10, body13")


@pytest.mark.parametrize(("args", "needles"), [
    (["--tip", "nowhere"], ["no body named 'nowhere'"]),
    (["--tip", "fingertip", "--keyframe", "home"], ["no keyframe named 'home'", "keyframes: none"]),
    (["--tip", "fingertip", "--q", "elbow=1"], ["no joint named 'elbow'", "joint0, joint1"]),
    (["--tip", "fingertip", "--q", "joint0"], ["expected NAME=VALUE"]),
    (["--tip", "fingertip", "--q", "joint0=nan"], ["expected NAME=VALUE"]),
    (["--tip", "fingertip", "--point", "1,2"], ["--point", "X,Y,Z"]),
    (["--tip", "fingertip", "--keyframe", "a", "--random-pose", "1"], ["give one of them"]),
])
def test_bad_options_are_one_line_errors(args: list[str], needles: list[str],
                                         capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", str(GYM / "reacher.xml"), *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("storm: error: ")
    for needle in needles:
        assert needle in err[0]


def test_a_model_without_joints_is_a_one_line_error() -> None:
    assert_one_line_error(storm("analyze", str(DM / "lqr.xml")), "lqr.xml", "no moving joint")


def test_every_command_takes_an_mjcf_file_with_its_tip(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    """render, video and validate read gymnasium's reacher (an MJCF file) the way analyze does."""
    import mediapy

    path = str(GYM / "reacher.xml")
    png = tmp_path / "reacher.png"
    assert main(["render", path, "--tip", "fingertip", "--q", "joint1=1.0", "-o", str(png),
                 "--size", "120x90"]) == 0
    assert mediapy.read_image(png).shape == (90, 120, 3)
    mp4 = tmp_path / "reacher.mp4"
    assert main(["video", path, "--end-body", "fingertip", "-o", str(mp4), "--seconds", "0.3", "--fps", "10",
                 "--size", "96x64"]) == 0
    assert mp4.stat().st_size > 0
    assert main(["validate", path, "--tip", "fingertip", "--seconds", "0.5", "--seeds", "1"]) == 0
    out = capsys.readouterr().out
    assert "agrees" in out and "DOF 2 (1T1R)" in out


def test_mjcf_rounding_floor_from_the_digits_written(tmp_path: Path) -> None:
    """dm_control's CMU humanoid writes rounded numbers: the femur quaternions "1 0 0 0.17365" (sin 10°
    to five digits, known to half a unit of the last: 0.5e-4 relative) and the foot's "0.707107" (six
    digits, 0.5e-5): the floor is the coarsest, 5e-5 -- the rule of URDF and SDF (a URDF whose rpy is
    written "0 0 0.17365" gets the same floor). Trailing zeros are padding, not rounding: the humanoid's
    "1.000 0 -.002 0" and the reacher's short numbers give no floor (0)."""
    cmu = load(DM / "humanoid_CMU.xml", tip="lfoot", base="root")
    assert cmu.mechanism.precision == pytest.approx(5e-5)
    assert analyze(cmu.mechanism).tol == pytest.approx(5e-5)  # the floor of the rank tolerance
    assert load(DM / "humanoid.xml", tip="left_hand", base="torso").mechanism.precision == 0.0
    assert load(DM / "reacher.xml").mechanism.precision == 0.0
    urdf = tmp_path / "one.urdf"
    urdf.write_text('<robot name="one"><link name="a"/><link name="b"/><joint name="j" type="revolute">'
                    '<parent link="a"/><child link="b"/><origin rpy="0 0 0.17365"/><axis xyz="0 0 1"/>'
                    '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')
    assert load(urdf).mechanism.precision == cmu.mechanism.precision


def test_nonlinear_polycoef_coupling_takes_its_slope_at_the_pose(tmp_path: Path) -> None:
    """dm_control's reacher (shoulder about z at the origin, wrist about z 0.12 m out along the arm) with a
    joint equality wrist = 0.5 shoulder + 0.3 shoulder² added: one freedom, the twist ξ_s + k ξ_w with
    k = p'(s) = 0.5 + 0.6 s, a rotation about z through the point k / (1 + k) of the way from the shoulder
    to the wrist. At s = 0.5: k = 0.8, the axis 4/9 of the way out (the linear coefficient alone, k = 0.5,
    would put it at 1/3); at s = 0 the slope is the linear coefficient."""
    import shutil

    shutil.copytree(DM / "common", tmp_path / "common")
    text = (DM / "reacher.xml").read_text()
    equality = '<equality><joint name="gear" joint1="wrist" joint2="shoulder" polycoef="0 0.5 0.3 0 0"/>'
    path = tmp_path / "reacher_gear.xml"
    path.write_text(text.replace("</mujoco>", equality + "</equality></mujoco>"))
    model = load(path)
    for s, k in ((0.5, 0.8), (0.0, 0.5), (-0.5, 0.2)):
        q = model.q(shoulder=s, wrist=0.5 * s + 0.3 * s * s)
        a = analyze(model.mechanism_at(q), q)
        assert (a.dof, a.mobility) == (1, 1)
        (t,) = a.plat_rows
        centre = np.cross(t[:3], t[3:]) / float(t[:3] @ t[:3])
        wrist = 0.12 * np.array([np.cos(s), np.sin(s)])
        assert np.allclose(centre[:2], k / (1 + k) * wrist, atol=1e-9)
    out = storm("analyze", str(path), "--q", "shoulder=0.5,wrist=0.325", "--json")  # the command too
    assert out.returncode == 0, out.stderr
    (twist,) = next(s for s in json.loads(out.stdout)["systems"] if s["name"] == "platform_twists")["screws"]
    assert np.allclose(twist["point"][:2], 0.8 / 1.8 * 0.12 * np.array([np.cos(0.5), np.sin(0.5)]), atol=1e-9)


FOUR_BAR_MJCF = """<mujoco model="fourbar">
  <worldbody>
    <body name="crank"><joint name="crank" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0 0 .3" size=".02"/>
      <body name="coupler" pos="0 0 .3"><joint name="knee" type="hinge" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 1 0 .3" size=".02"/></body>
    </body>
    <body name="rocker" pos="1 0 0"><joint name="rocker" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0 0 .6" size=".02"/></body>
  </worldbody>
  <equality><connect body1="coupler" body2="rocker" anchor="1 0 .3"/></equality>
  <actuator><motor joint="crank"/></actuator>
  <keyframe>{keys}</keyframe>
</mujoco>"""


def _four_bar_pose(theta: float) -> tuple[float, float, float]:
    """(crank, knee, rocker) of the four-bar below closed at crank angle ``theta`` (about y: z turns to x),
    by intersecting two circles in the x-z plane: crank 0.3 from (0, 0), rocker 0.6 from (1, 0), coupler
    |(1, 0.3)| = √1.09 between them (the branch through (1, 0.6), where the model is built)."""
    import math

    c = 0.3 * np.array([math.sin(theta), math.cos(theta)])
    b = np.array([1.0, 0.0])
    d = float(np.linalg.norm(b - c))
    along = (0.36 - 1.09 + d * d) / (2 * d)
    mid = b + along * (c - b) / d
    perp = np.array([-(c - b)[1], (c - b)[0]]) / d
    tip = min((mid + s * math.sqrt(0.36 - along * along) * perp for s in (1, -1)),
              key=lambda p: float(np.linalg.norm(p - [1.0, 0.6])))
    rocker = math.atan2(*(tip - b))
    coupler = math.atan2(*(tip - c)) - math.atan2(1.0, 0.3)
    return theta, coupler - theta, rocker


def test_settled_keyframe_within_the_files_precision_is_accepted(tmp_path: Path,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    """A four-bar written as MuJoCo users write one (a connect equality closing the loop) with keyframes
    saved at crank 0.3: "exact" in full digits, "rounded" to four decimals as a user copies them (each
    known to ±5e-5; the loop then gaps by 3e-5 m), "moved" with the crank turned by 0.05 rad (a gap of
    about 0.015 m). The connect's own rotation is not in qpos: it is solved from the loop, so the exact
    keyframe closes (it was refused). The rounded one is within what its digits allow: the mechanism's
    size (2 × 0.625 m from the joints' centre) times the sum of the three halves, 1.25 · 1.5e-4 =
    1.9e-4: closed, with a warning, DOF 1. The moved one is refused, naming that tolerance; --close
    closes it."""
    exact = _four_bar_pose(0.3)
    keys = (f'<key name="exact" qpos="{" ".join(repr(x) for x in exact)}"/>'
            f'<key name="rounded" qpos="{" ".join(f"{x:.4f}" for x in exact)}"/>'
            f'<key name="moved" qpos="{" ".join(f"{x:.4f}" for x in (0.35, *exact[1:]))}"/>')
    path = tmp_path / "fourbar.xml"
    path.write_text(FOUR_BAR_MJCF.format(keys=keys))
    assert main(["analyze", str(path), "--keyframe", "exact"]) == 0
    assert "DOF 1" in capsys.readouterr().out
    assert main(["analyze", str(path), "--keyframe", "rounded"]) == 0
    out, err = capsys.readouterr()
    assert "DOF 1" in out
    assert "storm: warning: --keyframe rounded: loop error" in err and "within the 1.9e-04" in err
    assert "written to +-5e-05" in err
    assert main(["analyze", str(path), "--keyframe", "moved"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--keyframe moved: the loops do not close" in err[0]
    assert "more than the 1.9e-04 the file's precision allows" in err[0] and "--close" in err[0]
    assert main(["analyze", str(path), "--keyframe", "moved", "--close"]) == 0
    assert "DOF 1" in capsys.readouterr().out


def test_a_floating_base_is_not_an_actuation_singularity(capsys: pytest.CaptureFixture[str]) -> None:
    """gymnasium's humanoid to the left foot: the free root (unactuated, 6 freedoms) and 7 motor-driven
    hinges. With the motors locked the foot still moves with the root: 6 DOF left, by the root's joints --
    the robot's design, not an actuation singularity, and the free joint is named as the floating base.
    dm_control's cheetah likewise keeps its planar root's 3 (slides x, z and the hinge y, unactuated)."""
    assert main(["analyze", str(GYM / "humanoid.xml"), "--tip", "left_foot"]) == 0
    out = capsys.readouterr().out
    assert "ACTUATION SINGULARITY" not in out
    assert ("actuators locked (7 actuated): 6 DOF left, by its unactuated joints (root.x, root.y, root.z, "
            "root.S): not an actuation singularity") in out
    assert "free joint 'root': a floating base, not actuated (its 6 freedoms stay" in out
    assert main(["analyze", str(DM / "cheetah.xml"), "--tip", "ffoot"]) == 0
    out = capsys.readouterr().out
    assert "3 DOF left, by its unactuated joints (rootx, rootz, rooty)" in out
    assert "ACTUATION SINGULARITY" not in out and "free joint" not in out


def test_whole_body_mobility_counts_loops_off_the_analysed_chain(tmp_path: Path,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    """Two copies of the four-bar above side by side (the second 1 m along y): the analysis takes one
    (mobility 1); the other's three hinges are off it, but its loop leaves them one freedom, not three.
    The whole body: 6 hinges, mobility 1 + 1 = 2 (counted as 1 + 3 = 4 before)."""
    one = FOUR_BAR_MJCF.format(keys="")
    second = (one.split("<worldbody>")[1].split("</worldbody>")[0]
              .replace('name="crank"', 'name="crank2"').replace('name="coupler"', 'name="coupler2"')
              .replace('name="knee"', 'name="knee2"').replace('name="rocker"', 'name="rocker2"'))
    text = one.replace("</worldbody>", f'<body name="copy" pos="0 1 0">{second}</body></worldbody>')
    loop2 = '<connect body1="coupler2" body2="rocker2" anchor="1 0 .3"/>'
    text = text.replace("</equality>", f"{loop2}</equality>")
    path = tmp_path / "two.xml"
    path.write_text(text)
    assert main(["analyze", str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["mobility"] == 1
    assert data["pose"]["whole_body"] == {"freedoms": 6, "mobility": 2}


FIVE_BAR_URDF = """<robot name="five-bar" xmlns:storm="urn:storm-sim:1">
  <link name="base"/><link name="l1"/><link name="d1"/><link name="l2"/><link name="d2"/><link name="plat"/>
  <joint name="A1" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>
  <joint name="E1" type="continuous"><parent link="l1"/><child link="d1"/><origin xyz="0 0.8 0"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="P1" type="continuous"><parent link="d1"/><child link="plat"/><origin xyz="0.4 0.5 0"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="A2" type="continuous"><parent link="base"/><child link="l2"/><origin xyz="1 0 0"/>
    <axis xyz="0 0 1"/>{mimic}</joint>
  <joint name="E2" type="continuous"><parent link="l2"/><child link="d2"/><origin xyz="0 0.8 0"/>
    <axis xyz="0 0 1"/></joint>
  <storm:loop_closure name="P2" type="revolute"><parent link="d2"/><child link="plat"/>
    <origin xyz="-0.4 0.5 0"/><axis xyz="0 0 1"/></storm:loop_closure>
  <storm:platform link="plat"/>
</robot>
"""


def test_a_coupling_across_legs_is_analysed_as_a_graph(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    """A planar parallel robot of two RRR legs (all axes z) to a bar from (0.4, 1.3) to (0.6, 1.3): one
    loop of six hinges, mobility 3(6 − 1) − 2 · 6 = 3, the bar's 2T1R. With the second base hinge mimicking
    the first (q_A2 = −q_A1, a URDF <mimic>) one rate relation more: mobility 2. The leg-by-leg analysis of
    a mechanism cannot hold a coupling of two legs: storm_core.load says so naming it; storm analyze
    analyses the file as a graph instead."""
    from storm_core.io import NotAMechanismError
    from storm_core.io import load_model as load_core

    free, coupled = tmp_path / "free.urdf", tmp_path / "coupled.urdf"
    free.write_text(FIVE_BAR_URDF.format(mimic=""))
    coupled.write_text(FIVE_BAR_URDF.format(mimic='<mimic joint="A1" multiplier="-1"/>'))
    a = analyze(load_core(free).mechanism)
    assert (a.dof, a.motion_type) == (3, "2T1R")
    with pytest.raises(NotAMechanismError, match="the coupling 'mimic:A2' joins the joints 'A2', 'A1' of "
                                                 "different legs"):
        load_core(coupled)
    assert main(["analyze", str(coupled), "--tip", "plat"]) == 0
    out = capsys.readouterr().out
    assert "mobility 2" in out and "plat relative to base: DOF 2" in out
