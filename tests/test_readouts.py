"""Screw readouts from MuJoCo state against hand-derived planar 2R kinematics."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from storm_sim import body_twist, joint_screws

TWO_R = """<mujoco><worldbody>
<body name="l1"><joint name="j1" type="hinge" axis="0 0 1"/>
  <geom type="capsule" fromto="0 0 0 1 0 0" size=".05"/>
  <body name="l2" pos="1 0 0"><joint name="j2" type="hinge" axis="0 0 1"/>
    <geom type="capsule" fromto="0 0 0 0.8 0 0" size=".05"/>
    <body name="tip" pos="0.8 0 0"><joint name="slide" type="slide" axis="1 0 0"/>
      <geom type="sphere" size=".05"/>
      <body name="wrist"><joint name="ball" type="ball"/><geom type="sphere" size=".03"/></body>
    </body>
  </body>
</body></worldbody></mujoco>"""


@pytest.fixture()
def arm() -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_string(TWO_R)
    data = mujoco.MjData(model)
    data.qpos[:3] = [0.3, 0.5, 0.1]
    data.qvel[:3] = [0.7, -0.2, 0.4]
    mujoco.mj_forward(model, data)
    return model, data


def test_hinge_screw_is_zero_pitch_line_through_elbow(arm: tuple[mujoco.MjModel, mujoco.MjData]) -> None:
    model, data = arm
    elbow = np.array([math.cos(0.3), math.sin(0.3), 0.0])  # link 1 of length 1 turned by q1
    twist = joint_screws(model, data, "j2").twists[0]
    # [s; r x s] with s = z, r = elbow: r x z = (y, -x, 0)
    np.testing.assert_allclose(twist, [0, 0, 1, elbow[1], -elbow[0], 0], atol=1e-12)


def test_slide_and_ball_screws(arm: tuple[mujoco.MjModel, mujoco.MjData]) -> None:
    model, data = arm
    slide = joint_screws(model, data, "slide")
    angle = 0.3 + 0.5  # the slide axis turns with both hinges
    np.testing.assert_allclose(slide.twists[0], [0, 0, 0, math.cos(angle), math.sin(angle), 0], atol=1e-12)
    ball = joint_screws(model, data, "ball")
    assert ball.twists.shape == (3, 6)
    centre = data.xpos[model.body("wrist").id]
    for row in ball.twists:  # every rotation of the ball passes through its centre: v(centre) = 0
        assert np.allclose(row[3:] + np.cross(row[:3], centre), 0.0, atol=1e-12)


def test_body_twist_matches_sum_of_joint_rates(arm: tuple[mujoco.MjModel, mujoco.MjData]) -> None:
    model, data = arm
    elbow = np.array([math.cos(0.3), math.sin(0.3), 0.0])
    expected = 0.7 * np.array([0, 0, 1, 0, 0, 0]) - 0.2 * np.array([0, 0, 1, elbow[1], -elbow[0], 0])
    np.testing.assert_allclose(body_twist(model, data, "l2").coords, expected, atol=1e-12)
    # the velocity of a body point p is v_O + ω x p; at the elbow only joint 1 contributes
    t = body_twist(model, data, "l2").coords
    v_elbow = t[3:] + np.cross(t[:3], elbow)
    np.testing.assert_allclose(v_elbow, 0.7 * np.array([-elbow[1], elbow[0], 0]), atol=1e-12)


def test_unknown_names_are_value_errors(arm: tuple[mujoco.MjModel, mujoco.MjData]) -> None:
    model, data = arm
    with pytest.raises(ValueError, match="joint: no joint named 'nope'"):
        joint_screws(model, data, "nope")
    with pytest.raises(ValueError, match="body: index 99 out of range"):
        body_twist(model, data, 99)
