"""The joint editor of the page, without a browser: every direction a joint type carries (STORM Table II;
storm_core.Joint's constructors: U two axes, S three, E a normal and an in-plane u) is shown and edited,
switching the type keeps the user's directions and shows the proposed ones, and a bad direction is the
page's message naming the joint (the mechanism on the page stays).

The wrist (tests/test_gui.py): yaw about z through (0, 0, -0.3), pitch about x through the origin, roll
about z through (0, 0, 0.3), at zero. By hand, with every joint screw's line: yaw's and roll's lines are the
z axis. Pitch made a U (x, then z): its second line is the z axis again, so the twists span rotations about
x and z (DOF 2, 2R, mobility 4); with y as its second axis the three rotations at the origin (DOF 3, 3R).
Pitch an S (x, y, z at the origin): 3R, mobility 5. Roll an E with normal z: slides along x and y and the
turn about z, with pitch's x turn: 2T2R (DOF 4).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from test_gui import WRIST

pytestmark = pytest.mark.mujoco


def _dof(xml: str, tmp_path: Path) -> tuple[int, str]:
    from storm_core import analyze, load

    path = tmp_path / "edited.xml"
    path.write_text(xml)
    mech = load(str(path))
    a = analyze(mech, np.zeros(len(mech.coordinates)))
    return a.dof, a.motion_type


def test_every_direction_of_a_type_is_read_and_written(tmp_path: Path) -> None:
    from storm_sim.gui import _edit

    u = _edit.edit_joint(WRIST, "pitch", type="U", point=(0, 0, 0), axes=[(1, 0, 0), (0, 1, 0)], pitch=0.0,
                         actuated=True)
    entry = {e.name: e for e in _edit.joints_of(u)}["pitch"]
    assert (entry.type, entry.axes) == ("U", ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)))
    assert _dof(u, tmp_path) == (3, "3R")
    z = _edit.edit_joint(WRIST, "pitch", type="U", point=(0, 0, 0), axes=[(1, 0, 0), (0, 0, 1)], pitch=0.0,
                         actuated=True)
    assert _dof(z, tmp_path) == (2, "2R")
    s = _edit.edit_joint(WRIST, "pitch", type="S", point=(0, 0, 0), axes=[(0, 1, 0), (0, 0, 1), (1, 0, 0)],
                         pitch=0.0, actuated=False)
    assert {e.name: e for e in _edit.joints_of(s)}["pitch"].axes == ((0, 1, 0), (0, 0, 1), (1, 0, 0))
    assert _dof(s, tmp_path) == (3, "3R")
    e = _edit.edit_joint(WRIST, "roll", type="E", point=(0, 0, 0.3), axes=[(0, 0, 2), (0, 1, 0)], pitch=0.0,
                         actuated=False)
    assert {j.name: j for j in _edit.joints_of(e)}["roll"].axes[:1] == ((0.0, 0.0, 2.0),)
    assert _dof(e, tmp_path) == (4, "2T2R")


def test_a_library_mechanism_shows_its_spherical_joints_three_axes() -> None:
    from storm_sim.gui import Design, _edit

    joints = {e.name: e for e in _edit.joints_of(Design.open("3-rps").xml)}
    s = joints["leg1.S"]
    assert s.type == "S" and len(s.axes) == 3
    assert np.allclose(np.abs(np.linalg.det(np.array(s.axes))), 1.0)  # the writer's three unit axes
    assert len(joints["leg1.R"].axes) == 1


def test_switching_the_type_keeps_the_users_directions() -> None:
    from storm_sim.gui._edit import retyped_axes

    x, y, z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
    assert retyped_axes([x], "U") == (x, (0.0, 0.0, -1.0))  # the axis stays first; a perpendicular second
    assert retyped_axes([x, y], "S") == (x, y, z)  # the third completes the frame x, y, x × y
    assert retyped_axes([x, y, z], "U") == (x, y)
    assert retyped_axes([x, y, z], "R") == (x,)
    assert retyped_axes([z, (1.0, 0.0, 1.0)], "E") == (z, x)  # u keeps its in-plane part
    assert retyped_axes(retyped_axes([y], "E"), "R") == (y,)  # the normal is E's turn axis


@pytest.mark.parametrize(("kind", "axes", "problem"), [
    ("U", [(1, 0, 0), (-2, 0, 0)], "axis1 and axis2 are parallel"),
    ("U", [(1, 0, 0), (0, 0, 0)], "axis 2: a zero vector"),
    ("S", [(1, 0, 0), (0, 1, 0), (1, 1, 0)], "three axes of a spherical joint are not independent"),
    ("E", [(0, 0, 1), (0, 0, 3)], "u: is parallel to the normal"),
    ("R", [(float("nan"), 0, 1)], "axis: expected three finite numbers"),
])
def test_a_bad_direction_names_the_joint_and_the_problem(kind: str, axes: list, problem: str) -> None:
    from storm_sim.gui import _edit

    with pytest.raises(ValueError, match=rf"^joint 'pitch' \({kind}\): .*{problem}"):
        _edit.edit_joint(WRIST, "pitch", type=kind, point=(0, 0, 0), axes=axes, pitch=0.0, actuated=True)


def test_the_editor_widgets_follow_the_type(tmp_path: Path) -> None:
    """The page's editor in a server in this process (its widgets set as a browser sets them)."""
    from storm_sim.gui import GuiServer

    path = tmp_path / "wrist.xml"
    path.write_text(WRIST)
    with GuiServer(str(path), port=0) as gui:
        app, panel = gui.app, gui.app.edit
        assert app.worker.idle(30) and app.snapshot is not None

        def shown() -> list[tuple[str, tuple[float, ...]]]:
            return [(w.label, tuple(w.value)) for w in panel.axes if w.visible]

        panel.joint.value = "pitch"
        assert shown() == [("axis", (1.0, 0.0, 0.0))] and not panel.pitch.visible
        panel.type.value = "U"  # the axis stays the first; the proposed second is in its widget
        assert shown() == [("axis 1", (1.0, 0.0, 0.0)), ("axis 2", (0.0, 0.0, -1.0))]
        panel.axes[1].value = (3.0, 0.0, 0.0)
        panel.apply.value = True  # a click
        assert "joint 'pitch' (U): axis1 and axis2 are parallel" in app.message
        assert app.latest.mechanism.n_joints == 3 and app.latest.mechanism.legs[0].joints[1].kind == "R"
        panel.axes[1].value = (0.0, 1.0, 0.0)
        panel.apply.value = True
        assert app.worker.idle(30) and app.message == ""
        assert (app.snapshot.dof, app.snapshot.motion_type, app.snapshot.mobility) == (3, "3R", 4)
        panel.joint.value = "pitch"  # the edited joint's two axes come back from the mechanism on the page
        assert shown() == [("axis 1", (1.0, 0.0, 0.0)), ("axis 2", (0.0, 1.0, 0.0))]
        panel.type.value = "S"
        assert shown() == [("axis 1", (1.0, 0.0, 0.0)), ("axis 2", (0.0, 1.0, 0.0)),
                           ("axis 3", (0.0, 0.0, 1.0))]
        panel.type.value = "H"
        assert shown() == [("axis", (1.0, 0.0, 0.0))] and panel.pitch.visible
        panel.joint.value = "roll"
        panel.type.value = "E"
        assert shown() == [("normal", (0.0, 0.0, 1.0)), ("in-plane u", (0.0, -1.0, 0.0))]
        panel.apply.value = True
        assert app.worker.idle(30) and app.message == ""
        assert (app.snapshot.dof, app.snapshot.motion_type) == (5, "2T3R")  # pitch's U kept: x, y, z turns
