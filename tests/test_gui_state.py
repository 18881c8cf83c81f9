"""What the page shows, without a browser: the design of a file, a snapshot per slider state (DOF by hand),
the screw systems in Table I colours, the worker that analyses only the latest slider state, and the
errors that become the page's message.

The wrist (as in tests/test_gui.py): yaw about z through (0, 0, -0.3), pitch about x through the origin,
roll about z through (0, 0, 0.3); DOF 2 (2R) at pitch 0, where roll and yaw share an axis, 3 (3R) otherwise.
"""

from __future__ import annotations

import threading
import time
from pathlib import Path

import numpy as np
import pytest
from test_gui import WRIST

pytestmark = pytest.mark.mujoco


@pytest.fixture(scope="module")
def design(tmp_path_factory: pytest.TempPathFactory):
    from storm_sim.gui import Design

    path = tmp_path_factory.mktemp("gui") / "wrist.xml"
    path.write_text(WRIST)
    return Design.open(str(path))


def test_sliders_are_the_actuated_joints(design) -> None:
    assert [s.name for s in design.sliders] == ["yaw", "pitch", "roll"]
    for s in design.sliders:
        assert s.lower == pytest.approx(-np.pi) and s.upper == pytest.approx(np.pi) and s.value == 0.0


def test_snapshot_dof_and_motion_type_follow_the_pitch(design) -> None:
    at_zero = design.snapshot([0.0, 0.0, 0.0])
    assert (at_zero.dof, at_zero.motion_type) == (2, "2R")
    assert at_zero.platform_dropped < 1e-9  # the dropped rotation: a singular pose
    tilted = design.snapshot([0.0, 0.4, 0.0])
    assert (tilted.dof, tilted.motion_type) == (3, "3R")
    assert "DOF 3" in tilted.readout() and "3R" in tilted.readout()
    # the roll link turns with the pitch: its geoms move, the base's do not
    moved = np.linalg.norm(tilted.positions - at_zero.positions, axis=1)
    assert moved.max() > 0.05 and moved.min() < 1e-12


def test_systems_are_drawn_in_table_i_colours(design) -> None:
    from storm_sim.gui import SYSTEMS

    snap = design.snapshot([0.0, 0.4, 0.0])
    assert set(snap.systems) == set(SYSTEMS)

    def colours(key: str) -> np.ndarray:
        return np.concatenate([ln.colors.reshape(-1, 3) for ln in snap.systems[key].lines]).astype(int)

    red = colours("leg_constraints")  # three forces through the wrist centre
    assert np.all(red[:, 0] > 180) and np.all(red[:, 1:] < 60)
    dark = colours("platform_twists")  # three rotations
    assert np.all(dark.max(axis=1) < 60)
    blue = colours("joints")
    assert np.all(blue[:, 2] > blue[:, 0] + 80)


def test_a_bad_file_is_a_one_line_error_naming_it(tmp_path: Path) -> None:
    from storm_sim.gui import Design

    bad = tmp_path / "bad.xml"
    bad.write_text('<mechanism version="1" name="bad" topology="serial"><leg name="a">'
                   '<joint type="R" name="j" point="0 0" axis="0 0 1"/></leg></mechanism>')
    with pytest.raises(ValueError, match="bad.xml"):
        Design.open(str(bad))
    with pytest.raises(FileNotFoundError, match="no-such"):
        Design.open(str(tmp_path / "no-such.xml"))


def test_the_worker_runs_the_latest_request_only() -> None:
    from storm_sim.gui import LatestWorker

    release = threading.Event()
    seen: list[int] = []
    errors: list[str] = []

    def handle(k: int) -> None:
        if k == 0:
            release.wait(10)
        if k == 3:
            raise ValueError("three")
        seen.append(k)

    worker = LatestWorker(handle, lambda k, e: errors.append(f"{k}: {e}"))
    worker.submit(0)
    time.sleep(0.2)  # 0 is running; 1..5 arrive meanwhile and only 5 is kept
    for k in range(1, 6):
        worker.submit(k)
    release.set()
    assert worker.idle(10)
    assert seen == [0, 5] and worker.dropped == 4 and worker.handled == 2
    worker.submit(3)  # an error goes to on_error and the thread goes on
    worker.submit(6) if worker.idle(10) else None
    assert worker.idle(10)
    assert errors == ["3: three"] and seen[-1] == 6
    worker.stop()


def test_edits_of_the_mechanism_xml(tmp_path: Path) -> None:
    from storm_core import analyze, load
    from storm_sim.gui import _edit

    names = [e.name for e in _edit.joints_of(WRIST)]
    assert names == ["yaw", "pitch", "roll"]
    # roll made a slide along z: at pitch 0 rotations about z and x and a translation along z (1T2R)
    slid = _edit.edit_joint(WRIST, "roll", type="P", point=(0, 0, 0.3), axes=[(0, 0, 1)], pitch=0.0,
                            actuated=True)
    path = tmp_path / "slid.xml"
    path.write_text(slid)
    a = analyze(load(str(path)), np.zeros(3))
    assert (a.dof, a.motion_type) == (3, "1T2R")
    # a helix needs its pitch, and gets it
    helix = _edit.joints_of(_edit.edit_joint(WRIST, "roll", type="H", point=(0, 0, 0.3), axes=[(0, 0, 1)],
                                             pitch=0.01, actuated=False))
    assert (helix[2].type, helix[2].pitch, helix[2].actuated) == ("H", 0.01, "false")
    added = _edit.joints_of(_edit.add_joint(WRIST, "pitch"))
    assert [e.name for e in added] == ["yaw", "pitch", "pitch2", "roll"]
    assert [e.name for e in _edit.joints_of(_edit.remove_joint(WRIST, "roll"))] == ["yaw", "pitch"]
    with pytest.raises(ValueError, match="no joint named 'elbow'"):
        _edit.remove_joint(WRIST, "elbow")


def test_a_leg_added_and_removed(design) -> None:
    from storm_sim.gui import Design, _edit

    rps = Design.open("3-rps")
    four = _edit.add_leg(rps.xml, "leg1.R")
    legs = {e.leg for e in _edit.joints_of(four)}
    assert legs == {"leg1", "leg2", "leg3", "leg4"}
    assert "leg4.P" in [e.name for e in _edit.joints_of(four)]
    two = _edit.remove_leg(rps.xml, "leg3.S")
    assert {e.leg for e in _edit.joints_of(two)} == {"leg1", "leg2"}


DATA = Path(__file__).resolve().parent / "data"


@pytest.mark.parametrize(("name", "topology", "dof", "motion"), [
    ("planar_2r.urdf", "serial", 2, "1T1R"),  # two parallel hinges: a turn and a slide in their plane
    ("fourbar_loop.sdf", "loop", 1, "1R"),  # the four-bar's coupler turns about the instant centre
    ("../../assets/four-bar/four-bar.xml", "parallel", 1, "1R"),  # the same as MJCF, two legs to the coupler
])
def test_foreign_files_open(name: str, topology: str, dof: int, motion: str) -> None:
    from storm_sim.gui import Design

    d = Design.open(str(DATA / name))
    snap = d.snapshot([s.value for s in d.sliders])
    assert (d.mechanism.topology, snap.dof, snap.motion_type) == (topology, dof, motion)


def test_a_urdf_mesh_is_drawn_as_its_mesh(tmp_path: Path) -> None:
    import mujoco
    import trimesh

    from storm_sim.gui import Design

    (tmp_path / "meshes").mkdir()
    trimesh.creation.box(extents=(0.2, 0.1, 0.05)).export(tmp_path / "meshes" / "box.stl")
    path = tmp_path / "chain.urdf"
    path.write_text((DATA / "chain_3link_mesh.urdf").read_text())
    d = Design.open(str(path))
    assert d.note == ""
    kinds = {int(d.sim.model.geom_type[g.geom]) for g in d.geoms}
    assert int(mujoco.mjtGeom.mjGEOM_MESH) in kinds
    mesh = next(g for g in d.geoms if int(d.sim.model.geom_type[g.geom]) == int(mujoco.mjtGeom.mjGEOM_MESH))
    extent = mesh.vertices.max(axis=0) - mesh.vertices.min(axis=0)
    assert sorted(extent) == pytest.approx(sorted([0.1, 0.05, 0.025]), rel=1e-6)  # the box at scale 0.5


def test_the_command_line(tmp_path: Path) -> None:
    import subprocess
    import sys

    run = [sys.executable, "-m", "storm_sim.app.cli", "gui"]
    help_text = subprocess.run([*run, "--help"], capture_output=True, text=True, timeout=60,
                               check=True).stdout
    assert "--host" in help_text and "127.0.0.1" in help_text and "--port" in help_text
    bad = subprocess.run([*run, str(tmp_path / "no-such.xml"), "--port", "0"], capture_output=True, text=True,
                         timeout=60, check=False)
    assert bad.returncode == 2
    lines = bad.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("storm: error: ") and "no-such.xml" in lines[0]


def test_the_validation_run_is_replayed_with_its_verdict(design) -> None:
    """The video is the validation's own run: seed 0 from the assembled keyframe at rest, one frame per
    1/20 s; the wrist's hinges are MuJoCo hinges, so each frame's coordinates are the recorded qpos."""
    from storm_sim.gui._simulate import validation_frames, validation_markdown
    from storm_sim.validation import Excitation, validate

    v = validate(design.sim, Excitation(seconds=0.5, seeds=(0,)))
    frames = validation_frames(v, 20.0)
    dt = v.observation.runs.timestep
    steps, every = round(0.5 / dt), round(0.05 / dt)
    assert frames.shape == (-(-steps // every), 3)
    assert np.allclose(frames[0], 0.0)  # the keyframe: the assembled configuration
    recorded = v.observation.runs.qpos[0, ::every]
    assert np.allclose(frames, recorded, atol=1e-9)
    assert np.ptp(frames, axis=0).min() > 1e-3  # every joint moves under the excitation
    table = validation_markdown(v)
    assert table.startswith(f"**validation: {v.verdict}**")
    for c in v.checks:  # one line per check, its verdict first
        assert f"**{'pass' if c.passed else 'FAIL'}** {c.name}:" in table


def test_the_animation_moves_every_actuated_joint_along_the_freedoms(design) -> None:
    """A serial chain moves in all of joint space: the three joints turn together (rates 1, 1, 1) by a
    quarter of their 2 pi slider range, up and back, then down and back."""
    from storm_sim.gui._simulate import freedom_direction, freedom_path

    assert np.allclose(freedom_direction(design.mechanism, design.q0), [1.0, 1.0, 1.0])
    values, qs = freedom_path(design, design.q0, 60)
    assert np.allclose(values[:, 0:1], values)
    assert values.max() == pytest.approx(np.pi / 2) and values.min() == pytest.approx(-np.pi / 2)
    assert np.allclose(values[[0, -1]], 0.0) and np.allclose(qs, values)


def test_the_animation_closes_the_loops_of_a_parallel_mechanism() -> None:
    """The planar 3-RRR: its three actuated base joints move together, every frame closes its loops, and
    the platform keeps its three planar freedoms (2T1R) along the way."""
    from storm_sim.gui import Design
    from storm_sim.gui._simulate import freedom_path

    d = Design.open("3-rrr-planar")
    values, qs = freedom_path(d, d.q0, 40)
    assert np.ptp(values, axis=0).min() > 1e-3
    assert np.abs(d.mechanism.closure_residual(qs)).max() < 1e-9
    assert np.allclose(values, qs[:, d.mechanism.actuated_indices])
    for k in (1, values.shape[0] // 4, values.shape[0] // 2):
        snap = d.snapshot(values[k], qs[k])
        assert (snap.dof, snap.motion_type) == (3, "2T1R")


def _segments(d) -> np.ndarray:
    return np.concatenate([ln.points for ln in d.lines])


def test_systems_are_drawn_as_their_patterns(design) -> None:
    """Table III: at pitch 0 the platform freedoms are the planar pencil of lines through the wrist centre
    in the plane of z and x (normal y), drawn as a fan of the style's ``pencil_count`` member lines; at
    pitch 0.4 the leg constraints are the bundle of forces through the centre, a star of ``bundle_count``
    lines. Without patterns, the bases: two twists, three wrenches, each with its glyph."""
    from storm_sim.render import OverlayStyle

    style = OverlayStyle()
    fan = design.snapshot([0.0, 0.0, 0.0], patterns=True).systems["platform_twists"]
    assert fan.triangles == () and fan.count == style.pencil_count
    ends = _segments(fan)
    assert np.allclose(np.cross(ends[:, 0], ends[:, 1] - ends[:, 0]), 0.0, atol=1e-12)  # through the origin
    assert np.allclose(ends[..., 1], 0.0, atol=1e-12)  # in the plane y = 0
    star = _segments(design.snapshot([0.0, 0.4, 0.0], patterns=True).systems["leg_constraints"])
    assert star.shape[0] == style.bundle_count
    assert np.allclose(np.cross(star[:, 0], star[:, 1] - star[:, 0]), 0.0, atol=1e-12)
    basis = design.snapshot([0.0, 0.4, 0.0], patterns=False).systems
    assert len(basis["leg_constraints"].triangles) == 1 and len(basis["platform_twists"].triangles) == 1


def test_vertex_colours_show_the_srgb_colours() -> None:
    """three.js takes vertex colours as linear and writes sRGB: the page sends the linear values (IEC
    61966-2-1 by hand: sRGB 26 -> 0.0103 -> 3; 188 -> 0.503 -> 128)."""
    from storm_sim.gui._drawing import vertex_colors

    got = vertex_colors(np.array([0, 26, 188, 219, 255], dtype=np.uint8))
    assert got.tolist() == [0, 3, 128, 181, 255]


def test_the_validation_widgets_make_its_excitation() -> None:
    from storm_sim.gui._simulate import page_excitation

    ex = page_excitation(0.75, 3, 2)
    assert (ex.seconds, ex.seeds) == (0.75, (3, 4))
    bad = [((0.0, 0, 1), "run length"), ((31.0, 0, 1), "run length"), ((float("nan"), 0, 1), "run length"),
           ((1.0, -1, 1), "excitation seed"), ((1.0, 0.5, 1), "excitation seed"), ((1.0, 0, 0), "runs"),
           ((1.0, 0, 9), "runs")]
    for args, widget in bad:
        with pytest.raises(ValueError, match=f"^validation: {widget}: expected"):
            page_excitation(*args)


def test_the_page_validates_with_its_run_length_and_seed(tmp_path: Path) -> None:
    """The page's validation in a server in this process: one run of 0.3 s from seed 4 (the widgets set as
    a browser sets them), its steps counted from the model's time step, its video of that seed's run."""
    from storm_sim.gui import GuiServer

    path = tmp_path / "wrist.xml"
    path.write_text(WRIST)
    with GuiServer(str(path), port=0) as gui:
        panel = gui.app.run
        panel.seconds.value, panel.seed.value, panel.runs.value = 0.3, 4, 1
        assert panel.plan_text() == "to run: 1 run(s) of 0.3 s, seed(s) 4"
        panel.runs.value = 3
        assert panel.plan_text() == "to run: 3 run(s) of 0.3 s, seed(s) 4, 5, 6"
        panel.seconds.value = 0.0
        assert panel.plan_text().startswith("validation: run length: expected seconds in (0, ")
        panel.seconds.value, panel.runs.value = 0.3, 1
        panel._validate()  # what the button runs on its own thread
        steps = round(0.3 / gui.app.latest.sim.model.opt.timestep)
        assert f"(1 run(s), seed(s) 4, 0.3 s = {steps} steps of " in panel.result.content
        assert "video: the validation's run (seed 4, " in panel.result.content
        assert panel.player.content.startswith("<video ")
