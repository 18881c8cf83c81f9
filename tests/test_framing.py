"""Framing (storm_sim.render._framing): cameras fitted to what a picture must show, axes clipped to the view;
and the scenes that use them (storm_sim.render._scenes: fitted stills, clipped glyphs, the ground link)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from storm_core import Screw
from storm_core.library import load_mechanism
from storm_sim import OverlayRenderer, ScrewOverlay, build_sim
from storm_sim.render import fit_camera, render_mechanism
from storm_sim.render._framing import camera_axes, clip_axis, geom_points
from storm_sim.render._scene_overlays import _screw_overlays
from storm_sim.render._scenes import GROUND_RGBA, MechanismScene, SceneOptions

pytestmark = [pytest.mark.mujoco]

LO, HI = np.array([-1.0, -1.0, -1.0]), np.array([1.0, 1.0, 1.0])


def test_clip_axis_inside_shortened_moved_and_missing() -> None:
    x = np.array([1.0, 0.0, 0.0])
    # fits: unchanged
    c, n = clip_axis(np.zeros(3), x, 1.0, LO, HI)  # type: ignore[misc]
    assert np.allclose(c, 0.0) and n == 1.0
    # the segment centred at x = 5 slides back along its line into the box (chord 2 >= length 1)
    c, n = clip_axis(np.array([5.0, 0.5, 0.0]), x, 1.0, LO, HI)  # type: ignore[misc]
    assert np.allclose(c, [0.5, 0.5, 0.0]) and n == 1.0
    # longer than the chord: shortened to the chord, centred in the box
    c, n = clip_axis(np.array([0.3, 0.0, 0.0]), x, 5.0, LO, HI)  # type: ignore[misc]
    assert np.allclose(c, 0.0) and n == pytest.approx(2.0)
    # a line that misses the box, or grazes it over less than 20% of the length: not drawn
    assert clip_axis(np.array([0.0, 3.0, 0.0]), x, 1.0, LO, HI) is None
    d = np.array([1.0, 1.0, 0.0]) / math.sqrt(2.0)
    assert clip_axis(np.array([1.9, 0.0, 0.0]), d, 1.0, LO, HI) is None  # corner cut of length 0.14


def test_fit_camera_fills_the_window_by_the_pinhole_model() -> None:
    model = mujoco.MjModel.from_xml_string("<mujoco/>")
    pts = np.array([[sx, sy, sz] for sx in (0.0, 2.0) for sy in (5.0, 5.4) for sz in (-0.3, 0.3)])
    cam = fit_camera(model, pts, azimuth=60.0, elevation=-30.0, aspect=4 / 3, margin=0.1, bottom=0.2)
    f, r, u = camera_axes(60.0, -30.0)
    eye = np.array(cam.lookat) - cam.distance * f
    ty = math.tan(math.radians(float(model.vis.global_.fovy)) / 2)
    q = pts - eye
    depth = q @ f
    xn, yn = (q @ r) / depth / (ty * 4 / 3), (q @ u) / depth / ty  # normalized image coordinates
    assert np.all(depth > 0)
    assert xn.min() >= -0.9 - 1e-6 and xn.max() <= 0.9 + 1e-6
    assert yn.min() >= -0.9 + 0.4 - 1e-6 and yn.max() <= 0.9 + 1e-6  # above the bottom 20 %
    # tight: one direction touches its window edge
    assert max(xn.max(), -xn.min()) > 0.89 or (yn.max() > 0.89 and yn.min() < -0.49)


@pytest.mark.render
def test_fitted_camera_frames_an_off_centre_box() -> None:
    xml = """<mujoco><worldbody><light pos="3 -2 4" dir="-0.5 0.3 -1"/>
      <geom type="box" pos="3 2 1" size="0.2 0.1 0.3" rgba="0.2 0.2 0.8 1"/></worldbody></mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    pts = geom_points(model, data)
    assert pts.shape == (8, 3) and np.allclose(pts.mean(axis=0), [3, 2, 1])
    cam = fit_camera(model, pts, aspect=160 / 120)
    with OverlayRenderer(model, (160, 120)) as r:
        img = r.render(data, camera=cam)
    drawn = np.argwhere(img.min(axis=2) < 200)
    (v0, u0), (v1, u1) = drawn.min(axis=0), drawn.max(axis=0)
    assert v0 > 0 and u0 > 0 and v1 < 119 and u1 < 159  # all inside the frame ...
    assert (v1 - v0) > 0.7 * 120 or (u1 - u0) > 0.7 * 160  # ... and filling it
    assert abs((u0 + u1) / 2 - 80) < 12 and abs((v0 + v1) / 2 - 60) < 12  # centred


def test_axes_far_from_the_mechanism_are_clipped_or_left_out() -> None:
    # Two forces along z: one through (0.2, 0.2, 0), inside the box, one through (10, 0, 0), far outside it.
    # The box is 0.1 thick in z: the inner axis is shortened to that chord, the outer one is left out.
    rows = Screw.force(np.array([[0.2, 0.2, 0.0], [10.0, 0.0, 0.0]]), [0.0, 0.0, 1.0]).coords
    lo, hi = np.array([-0.1, -0.1, -0.05]), np.array([0.5, 0.6, 0.05])
    opts = SceneOptions(line_length=0.8)
    drawn, hidden = _screw_overlays(rows, "wrench", np.zeros(3), 0.25, opts, (lo, hi))
    assert hidden == 1 and len(drawn) == 1
    o = drawn[0]
    assert isinstance(o, ScrewOverlay)
    assert np.allclose(o.anchor, [0.2, 0.2, 0.0]) and o.length == pytest.approx(0.1)
    unclipped, none = _screw_overlays(rows, "wrench", np.zeros(3), 0.25, opts)
    assert none == 0 and unclipped[0].length == pytest.approx(0.2)  # 0.8 x 0.25, both axes drawn


@pytest.mark.render
def test_default_still_draws_the_ground_link_inside_a_fitted_view() -> None:
    mech = load_mechanism("four-bar")
    sim = build_sim(mech)
    scene = MechanismScene(sim)
    assert "ground" in scene.legend_kinds()
    ground = [g for g in range(sim.model.ngeom) if (sim.model.geom(g).name or "").startswith("base")]
    a, b = (np.array(sim.model.geom_pos[g]) for g in ground)
    prims = scene.primitives(sim.model, sim.make_data())
    grey = np.all(np.isclose(prims.rgba, np.array(GROUND_RGBA, np.float32)), axis=1)
    assert grey.sum() == 1  # one line from one fixed pivot to the other
    assert np.allclose(prims.positions[grey][0], a) or np.allclose(prims.positions[grey][0], b)
    img = render_mechanism(sim, size=(320, 240), legend=False)
    assert img.shape == (240, 320, 3)
    drawn = np.argwhere(img.min(axis=2) < 230)
    (v0, u0), (v1, u1) = drawn.min(axis=0), drawn.max(axis=0)
    assert (u1 - u0) > 0.6 * 320 or (v1 - v0) > 0.6 * 240  # the mechanism fills the frame


def test_import_storm_sim_does_not_load_matplotlib() -> None:
    import subprocess
    import sys

    code = ("import sys, storm_sim, storm_sim.render._legend, storm_sim.render._plots\n"
            "import storm_sim.render._framing\n"
            "assert 'matplotlib' not in sys.modules, 'matplotlib imported'\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={**__import__("os").environ, "MUJOCO_GL": "egl"})
    assert done.returncode == 0, done.stderr


@pytest.mark.render
def test_four_bar_video_labels_the_centrode(tmp_path) -> None:  # type: ignore[no-untyped-def]
    import mediapy

    from storm_sim.render import draw_legend, legend_entries, replay_video
    from storm_sim.render._video import _ensure_ffmpeg

    mech = load_mechanism("four-bar")
    sim = build_sim(mech)
    qs = mech.follow(np.linspace(0.0, 1.0, 4)[:, None])
    options = SceneOptions(trail=4)
    kinds = MechanismScene(sim, options=options).legend_kinds()
    entries = legend_entries(kinds)
    assert any("centrode" in e.text for e in entries if e.kind == "trail")
    out = tmp_path / "turn.mp4"
    replay_video(sim, out, qs, fps=4, size=(320, 240), options=options, progress=False)
    _ensure_ffmpeg()
    frame = mediapy.read_video(out)[-1].astype(int)
    alone = draw_legend(np.full((240, 320, 3), 255, np.uint8), entries).astype(int)
    ink = alone.min(axis=2) < 100
    assert ink.sum() > 100
    assert np.mean(np.abs(frame - alone).max(axis=2)[ink] < 60) > 0.8  # the legend is in the video (H.264)
