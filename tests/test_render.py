"""Off-screen rendering of screw overlays (storm_sim.render._render, storm_sim.render._video)
with real MuJoCo.

The scene is seen from a fixed camera at (0, -3, 0) looking along +y (x right, z up, fovy 45°).
Each check projects a known 3D point of an overlay to its pixel with the pinhole model derived
here from the camera pose and fovy (not from MuJoCo), and reads the colour there.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import mediapy
import mujoco
import numpy as np
import pytest

from storm_core import Screw
from storm_sim import (
    OverlayRenderer,
    OverlayStyle,
    PencilOverlay,
    PlaneOverlay,
    RenderBackendError,
    ScrewOverlay,
    ScrewOverlayCallback,
    render_still,
    render_video,
)
from storm_sim.render import SceneOverflowError, active_backend, frame_camera, write_png

pytestmark = [pytest.mark.mujoco, pytest.mark.render]

W, H = 320, 240
CAM_POS = np.array([0.0, -3.0, 0.0])
CAM_X, CAM_Y = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])  # xyaxes: image right, image up
FOVY = 45.0
BLOCK = np.array([0.6, 0.0, -0.8])

XML = f"""
<mujoco>
  <worldbody>
    <light pos="0 -2 2" dir="0 1 -1"/>
    <camera name="front" pos="{' '.join(map(str, CAM_POS))}" xyaxes="1 0 0 0 0 1" fovy="{FOVY}"/>
    <body name="block" pos="{' '.join(map(str, BLOCK))}">
      <joint name="slide" type="slide" axis="1 0 0"/>
      <geom type="box" size="0.05 0.05 0.05" rgba="0.6 0.6 0.6 1"/>
    </body>
  </worldbody>
</mujoco>
"""

# Thick lines and big glyphs, so that a 320x240 image has several pixels on each.
STYLE = OverlayStyle(line_width=8.0, arc_width=6.0, arc_radius=0.2, head_length=0.06, head_width=0.06,
                     pyramid_length=0.2, pyramid_width=0.16)


def project(p: np.ndarray) -> tuple[float, float]:
    """Pixel (column, row) of world point ``p``: pinhole camera, focal length (H/2) / tan(fovy/2)."""
    z = np.cross(CAM_X, CAM_Y)  # the camera looks along -z
    q = np.asarray(p, dtype=float) - CAM_POS
    depth = -(q @ z)
    f = (H / 2) / math.tan(math.radians(FOVY) / 2)
    return W / 2 + f * (q @ CAM_X) / depth, H / 2 - f * (q @ CAM_Y) / depth


def pixel(img: np.ndarray, p: np.ndarray) -> np.ndarray:
    u, v = project(p)
    return img[int(v), int(u)].astype(int)


def is_red(c: np.ndarray) -> bool:
    return bool(c[0] > 150 and c[1] < 90 and c[2] < 90)


def is_dark(c: np.ndarray) -> bool:
    return bool(c.max() < 90)


def is_background(c: np.ndarray) -> bool:
    return bool(c.min() > 245)  # white backdrop


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(XML)


@pytest.fixture()
def data(model: mujoco.MjModel) -> mujoco.MjData:
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    return d


@pytest.fixture(scope="module")
def renderer(model: mujoco.MjModel):  # type: ignore[no-untyped-def]
    with OverlayRenderer(model, (W, H)) as r:
        yield r


# Segments are centred at the axis point nearest the anchor (here the origin, not the model centre).
ORIGIN = [0.0, 0.0, 0.0]
WRENCH = ScrewOverlay(Screw.force([0, 0, 0.5], [1, 0, 0]), anchor=ORIGIN, length=1.6)  # red, z = 0.5
TWIST = ScrewOverlay(Screw.revolute([0, 0, -0.5], [1, 0, 0]), anchor=ORIGIN, length=1.6)  # dark, z = -0.5
FINITE = ScrewOverlay(Screw.from_axis([0, 0, 0.3], [1, 0, 0], 0.05), role="wrench", anchor=ORIGIN,
                      length=1.6)  # translucent red, z = 0.3
PRISMATIC = ScrewOverlay(Screw.prismatic([0, 0, 1]), anchor=[1.1, 0, 0], length=0.6)  # apex at z = 0.3
TOWARDS = ScrewOverlay(Screw.force(ORIGIN, [0, 1, 0]), anchor=ORIGIN, length=0.6)  # along the view direction
SCENE = [WRENCH, TWIST, FINITE, PRISMATIC, TOWARDS]


@pytest.fixture(scope="module")
def image(model: mujoco.MjModel, renderer: OverlayRenderer) -> np.ndarray:
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    return renderer.render(d, SCENE, camera="front", style=STYLE, scale=1.0)


def test_image_shape_and_backend(image: np.ndarray) -> None:
    assert image.shape == (H, W, 3) and image.dtype == np.uint8
    assert active_backend() in ("egl", "osmesa")


def test_wrench_line_is_red_and_twist_line_is_dark(image: np.ndarray) -> None:
    for x in (-0.7, -0.4, 0.0, 0.3):  # away from the curved arrows at x = 0.6 x 0.8
        assert is_red(pixel(image, np.array([x, 0, 0.5]))), x
        assert is_dark(pixel(image, np.array([x, 0, -0.5]))), x
    # Just past the ends of the 1.6 m segments: background.
    assert is_background(pixel(image, np.array([-0.86, 0, 0.5])))
    assert is_background(pixel(image, np.array([-0.86, 0, -0.5])))


def test_far_from_overlays_is_background(image: np.ndarray) -> None:
    for p in ([-1.2, 0, -0.9], [0, 0, 0.9], [-1.3, 0, 0.9], [0.0, 0, -0.32]):
        assert is_background(pixel(image, np.array(p))), p


def test_block_is_drawn(image: np.ndarray) -> None:
    c = pixel(image, BLOCK + [0, -0.05, 0])
    assert not is_background(c) and abs(int(c[0]) - int(c[2])) < 20  # grey


def test_infinite_pitch_pyramid_where_expected(image: np.ndarray) -> None:
    # Prismatic twist along z at (1.1, 0, 0), 0.6 long: apex at z = 0.3, base (side 0.16) at z = 0.1.
    # Seen from the front the pyramid is a triangle of half-width 0.08 (1 - (z - 0.1) / 0.2).
    assert is_dark(pixel(image, np.array([1.1, 0, 0.15])))
    assert is_dark(pixel(image, np.array([1.1 + 0.045, 0, 0.14])))  # half-width there 0.06
    assert is_dark(pixel(image, np.array([1.1 - 0.045, 0, 0.14])))
    assert is_dark(pixel(image, np.array([1.1, 0, -0.2])))  # the shaft
    assert is_background(pixel(image, np.array([1.1, 0, 0.36])))  # beyond the apex
    assert is_background(pixel(image, np.array([1.1 + 0.12, 0, 0.12])))  # beyond the base corner
    assert is_background(pixel(image, np.array([1.1 + 0.06, 0, -0.2])))  # beside the thin shaft


def test_finite_pitch_is_a_translucent_blend(image: np.ndarray) -> None:
    # Same direction, so same lighting as the opaque wrench line: with opacity a = 0.4 over the
    # white backdrop the colour must be a c + (1 - a) 255 for the opaque line colour c.
    opaque = pixel(image, np.array([-0.4, 0, 0.5]))
    seen = pixel(image, np.array([-0.4, 0, 0.3]))
    expected = 0.4 * opaque + 0.6 * 255
    assert np.all(np.abs(seen - expected) < 12), (seen, expected)
    assert not is_red(seen) and not is_background(seen) and seen[0] - seen[1] > 60


def test_curved_arrow_turns_right_handed(image: np.ndarray) -> None:
    # Force along +y through the origin (its axis points away from the camera). The arc, radius 0.2,
    # centred at y = 0.6 x 0.3, starts at phi = 0 on the first frame axis (+z for u = y) and turns
    # 270 degrees by the right-hand rule about +y, i.e. from +z towards +x: the gap (270°..360°)
    # is the upper-left quadrant of the image.
    c = np.array([0.0, 0.18, 0.0])
    e1, e2 = np.array([0, 0, 1.0]), np.array([1.0, 0, 0])
    point = lambda deg: c + 0.2 * (math.cos(math.radians(deg)) * e1 + math.sin(math.radians(deg)) * e2)  # noqa: E731
    step = math.degrees(STYLE.arc_angle) / STYLE.arc_segments  # the polyline's corners lie on the circle
    for deg in step * np.arange(1, STYLE.arc_segments):
        assert is_red(pixel(image, point(deg))), deg
    for deg in (315, 340):
        assert is_background(pixel(image, point(deg))), deg


def test_plane_opacity(model: mujoco.MjModel, data: mujoco.MjData, renderer: OverlayRenderer) -> None:
    # A red plane facing the camera with alpha 0.3 over white: green = 0.7 x 255 + 0.3 x (lit green).
    img = renderer.render(data, [PlaneOverlay([0, 0, -0.1], [0, 1, 0], size=0.3, rgba=(1, 0, 0, 0.3))],
                          camera="front", style=STYLE, scale=1.0)
    c = pixel(img, np.array([0.2, 0, 0.1]))
    assert c[0] > 245 and 0.7 * 255 - 3 < c[1] < 0.7 * 255 + 0.3 * 80, c
    assert is_background(pixel(img, np.array([0.4, 0, 0.1])))  # outside the 0.3 half-side


def test_mjr_render_decides_transparency_by_alpha(model: mujoco.MjModel, data: mujoco.MjData,
                                                  renderer: OverlayRenderer) -> None:
    # single_pass_alpha assumes every shape with alpha < 1 goes through mjr_render's two blended
    # passes. MuJoCo's render_gl3.c re-derives `transparent` from rgba[3] < 0.995 at every render, so
    # writing transparent = 0 cannot route a translucent shape through the (unblended) opaque pass:
    # the flag comes back 1 and the picture is the two-pass one.
    plane = [PlaneOverlay([0, 0, -0.1], [0, 1, 0], size=0.3, rgba=(1, 0, 0, 0.3))]
    callback = ScrewOverlayCallback(plane, style=STYLE, scale=1.0)
    written: list[int] = []

    def flag_opaque(m: mujoco.MjModel, d: mujoco.MjData, scene: mujoco.MjvScene) -> None:
        start = scene.ngeom
        callback(m, d, scene)
        written[:] = range(start, scene.ngeom)
        for i in written:
            scene.geoms[i].transparent = 0

    two_pass = renderer.render(data, plane, camera="front", style=STYLE, scale=1.0)
    forced = renderer.render(data, camera="front", scene_callback=flag_opaque)
    assert len(written) == 2  # the square's two triangles
    assert all(renderer.scene.geoms[i].transparent == 1 for i in written)
    assert np.abs(forced.astype(int) - two_pass.astype(int)).max() <= 1


def test_finite_pitch_draws_a_helix_where_zero_pitch_draws_one_arc(
        model: mujoco.MjModel, data: mujoco.MjData, renderer: OverlayRenderer) -> None:
    # Table I: zero pitch = axis with a curved arrow; finite pitch = axis with a transparent curved
    # arrow, here a helix of 2.5 turns. The same vertical axis (x = -0.5, along z, 1.2 long) drawn
    # both ways: the two pictures differ by much more than the arc, and only around the axis, near
    # the curved arrow (centred at z = 0.6 x 0.6 = 0.36, radius 0.2; the helix spans 2.5 leads of at
    # most 0.08).
    axis = dict(anchor=[-0.5, 0.0, 0.0], length=1.2)
    zero = renderer.render(data, [ScrewOverlay(Screw.from_axis([-0.5, 0, 0], [0, 0, 1], 0.0), role="twist",
                                               **axis)], camera="front", style=STYLE, scale=1.0)
    finite = renderer.render(data, [ScrewOverlay(Screw.from_axis([-0.5, 0, 0], [0, 0, 1], 0.05), role="twist",
                                                 **axis)], camera="front", style=STYLE, scale=1.0)
    drawn = lambda img: img.min(axis=2) < 235  # noqa: E731 — not the white backdrop
    changed = np.abs(finite.astype(int) - zero.astype(int)).max(axis=2) > 40
    u0, v_top = project(np.array([-0.5 - 0.25, 0, 0.36 + 0.25]))
    u1, v_bottom = project(np.array([-0.5 + 0.25, 0, 0.36 - 0.25]))
    box = np.zeros_like(changed)
    box[int(v_top):int(v_bottom) + 1, int(u0):int(u1) + 1] = True
    column = int(project(np.array([-0.5, 0, 0]))[0])
    off_axis = box.copy()
    off_axis[:, column - 4:column + 5] = False  # the axis line itself differs too (translucent)
    on_axis = np.zeros_like(box)
    on_axis[:, column - 4:column + 5] = True
    assert changed[off_axis].sum() > 150, changed[off_axis].sum()  # a substantial difference ...
    assert changed[~box & ~on_axis].sum() == 0  # ... all of it around the axis, at the curved arrow
    # the helix covers far more of that box than the single arc (apart from the shared axis line)
    assert drawn(finite)[off_axis].sum() > 2 * drawn(zero)[off_axis].sum()
    # and it is translucent: no pixel of the helix is as dark as the opaque zero-pitch arc
    assert finite[off_axis & drawn(finite)].min() > zero[off_axis & drawn(zero)].min() + 60


def test_pencil_lines_through_the_point(model: mujoco.MjModel, data: mujoco.MjData,
                                        renderer: OverlayRenderer) -> None:
    # Planar pencil in the image plane (normal y) through (-0.5, 0, 0): 4 lines at 0°, 45°, 90°, 135°
    # from x towards z, each 0.7 long; points at 0.25 along each are on a line, mid-angles are not.
    centre = np.array([-0.5, 0.0, 0.0])
    pencil = PencilOverlay(Screw.force(np.stack([centre, centre]), [[1, 0, 0], [0, 0, 1]]).coords,
                           role="wrench", count=4)
    img = renderer.render(data, [pencil], camera="front", style=OverlayStyle(pencil_width=8.0), scale=1.0)
    for deg in (0, 45, 90, 135, 180, 225):
        d = np.array([math.cos(math.radians(deg)), 0, math.sin(math.radians(deg))])
        assert is_red(pixel(img, centre + 0.25 * d)), deg
    for deg in (22.5, 67.5, 112.5):
        d = np.array([math.cos(math.radians(deg)), 0, math.sin(math.radians(deg))])
        assert is_background(pixel(img, centre + 0.25 * d)), deg


def test_overlays_follow_the_state(model: mujoco.MjModel, data: mujoco.MjData,
                                   renderer: OverlayRenderer) -> None:
    # A force along z through the moving block, recomputed from `data` at every render.
    def at_block(m: mujoco.MjModel, d: mujoco.MjData) -> list[ScrewOverlay]:
        return [ScrewOverlay(Screw.force(d.xpos[1], [0, 0, 1]), length=0.6)]

    callback = ScrewOverlayCallback(at_block, style=STYLE, scale=1.0, pixel_scale=renderer.pixel_scale)
    before = renderer.render(data, camera="front", scene_callback=callback)
    data.qpos[0] = -1.2
    mujoco.mj_forward(model, data)
    after = renderer.render(data, camera="front", scene_callback=callback)
    old, new = BLOCK + [0, 0, 0.2], BLOCK + [-1.2, 0, 0.2]
    assert is_red(pixel(before, old)) and is_background(pixel(before, new))
    assert is_red(pixel(after, new)) and is_background(pixel(after, old))


def test_default_style_draws_role_colours(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    # Default style and scale (model.stat.extent), through render_still, PNG written and read back.
    img = render_still(model, data, [WRENCH, TWIST], camera="front", size=(W, H))
    def darkest(p: np.ndarray) -> np.ndarray:  # thin default lines: take the 3x3 neighbourhood
        u, v = project(p)
        patch = img[int(v) - 1:int(v) + 2, int(u) - 1:int(u) + 2].reshape(-1, 3).astype(int)
        return patch[np.argmin(patch.sum(1))]
    assert darkest(np.array([-0.4, 0, 0.5]))[0] - darkest(np.array([-0.4, 0, 0.5]))[1] > 80  # red
    assert darkest(np.array([-0.4, 0, -0.5])).max() < 120  # dark grey


def test_write_png_round_trip(tmp_path: Path, image: np.ndarray) -> None:
    out = write_png(tmp_path / "still.png", image)
    assert np.array_equal(mediapy.read_image(out), image)
    with pytest.raises(ValueError, match="not a .png"):
        write_png(tmp_path / "still.jpg", image)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        write_png(tmp_path / "missing" / "x.png", image)


def test_render_still_writes_png(tmp_path: Path, model: mujoco.MjModel, data: mujoco.MjData) -> None:
    img = render_still(model, data, SCENE, camera="front", size=(W, H), style=STYLE, scale=1.0,
                       path=tmp_path / "s.png")
    assert np.array_equal(mediapy.read_image(tmp_path / "s.png"), img)


def test_frame_camera_looks_at_the_model(model: mujoco.MjModel, data: mujoco.MjData,
                                         renderer: OverlayRenderer) -> None:
    cam = frame_camera(model, distance=2.0)
    assert np.allclose(cam.lookat, model.stat.center)
    assert cam.distance == pytest.approx(2.0 * model.stat.extent)
    img = renderer.render(data)  # default camera: frame_camera(model)
    assert not is_background(img[H // 2, W // 2].astype(int))  # the block is at the centre


def test_camera_errors_name_the_camera(model: mujoco.MjModel, data: mujoco.MjData,
                                       renderer: OverlayRenderer) -> None:
    with pytest.raises(ValueError, match=r"camera: no camera named 'side' in the model \(cameras: front\)"):
        renderer.render(data, camera="side")
    with pytest.raises(ValueError, match="camera: id 3 out of range"):
        renderer.render(data, camera=3)


def test_scene_overflow_raises_or_truncates(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    # max_geom 5: the block and the backdrop leave 3 free; one zero-pitch wrench needs 1 + 6 + 2 = 9.
    with OverlayRenderer(model, (W, H), max_geom=5) as small:
        with pytest.raises(SceneOverflowError, match=r"scene.maxgeom: the overlays need 9 geoms but only 3"):
            small.render(data, [WRENCH], camera="front")
        callback = ScrewOverlayCallback([WRENCH], on_overflow="truncate")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            img = small.render(data, camera="front", scene_callback=callback)
        assert callback.last_drawn == 3 and callback.last_dropped == 6
        assert any("dropped 6" in str(w.message) for w in caught)
        assert small.scene.ngeom == 5 and img.shape == (H, W, 3)


def test_bad_renderer_arguments(model: mujoco.MjModel) -> None:
    with pytest.raises(ValueError, match="size"):
        OverlayRenderer(model, (0, 10))
    with pytest.raises(ValueError, match="background"):
        OverlayRenderer(model, (W, H), background=(2, 0, 0))
    with pytest.raises(ValueError, match="on_overflow"):
        ScrewOverlayCallback([WRENCH], on_overflow="ignore")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"overlays\[0\]"):
        ScrewOverlayCallback(["line"])  # type: ignore[list-item]


# ---- video ---------------------------------------------------------------------------------------
def test_video_from_trajectory(tmp_path: Path, model: mujoco.MjModel, data: mujoco.MjData) -> None:
    def at_block(m: mujoco.MjModel, d: mujoco.MjData) -> list[ScrewOverlay]:
        return [ScrewOverlay(Screw.force(d.xpos[1], [0, 0, 1]), length=0.6)]

    n = 12
    path = tmp_path / "slide.mp4"
    info = render_video(model, data, path, at_block, trajectory=np.linspace(0.0, -1.2, n)[:, None], fps=12,
                        size=(W, H), camera="front", style=STYLE, scale=1.0, progress=False)
    assert info.frames == n and info.size == (W, H) and info.path == path
    video = mediapy.read_video(path)
    assert video.shape == (n, H, W, 3)
    assert video.metadata.fps == pytest.approx(12.0)
    # H.264 blurs colours a little: test for a clear red tint only.
    red = lambda c: c[0] - c[1] > 80 and c[0] - c[2] > 80  # noqa: E731
    first, last = video[0], video[-1]
    assert red(pixel(first, BLOCK + [0, 0, 0.2])) and not red(pixel(first, BLOCK + [-1.2, 0, 0.2]))
    assert red(pixel(last, BLOCK + [-1.2, 0, 0.2])) and not red(pixel(last, BLOCK + [0, 0, 0.2]))


def test_video_from_physics_and_step(tmp_path: Path, model: mujoco.MjModel, data: mujoco.MjData) -> None:
    info = render_video(model, data, tmp_path / "p.mp4", [WRENCH], seconds=0.5, fps=10, size=(160, 120),
                        progress=False)
    assert info.frames == 5 and mediapy.read_video(tmp_path / "p.mp4").shape == (5, 120, 160, 3)
    assert data.time == pytest.approx(0.4, abs=model.opt.timestep)  # the last frame shows t = 4 / 10
    times: list[float] = []
    render_video(model, data, tmp_path / "s.mp4", seconds=0.3, fps=10, size=(160, 120),
                 step=lambda m, d, t: (times.append(t), mujoco.mj_forward(m, d)), progress=True)
    assert times == pytest.approx([0.4, 0.5, 0.6])  # frame i at data.time0 + i / fps


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"seconds": 1.0, "size": (161, 120)}, "even"),
        ({"seconds": 1.0, "fps": 0}, "fps"),
        ({}, "seconds: required"),
        ({"trajectory": np.zeros((3, 2))}, r"trajectory: expected qpos rows \(n_frames, 1\)"),
        ({"trajectory": np.zeros((3, 1)), "seconds": 1.0, "fps": 10}, "does not match"),
        ({"trajectory": np.zeros((3, 1)), "step": lambda m, d, t: None}, "at most one"),
    ],
)
def test_video_bad_arguments(tmp_path: Path, model: mujoco.MjModel, data: mujoco.MjData,
                             kwargs: dict[str, object], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        render_video(model, data, tmp_path / "x.mp4", **kwargs)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="not an .mp4"):
        render_video(model, data, tmp_path / "x.avi", seconds=1.0)


# ---- backend selection (child processes: MuJoCo fixes its backend at import) ----------------------
def run_child(code: str, env: dict[str, str]) -> str:
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], env=env, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


CHILD = """
    import mujoco, storm_sim
    from storm_sim.render._gl import active_backend
    from storm_sim import render_still, RenderBackendError
    m = mujoco.MjModel.from_xml_string("<mujoco/>")
    try:
        img = render_still(m, mujoco.MjData(m), size=(32, 32))
        print("OK", active_backend(), img.shape)
    except RenderBackendError as exc:
        print("ERR", exc)
"""


def child_env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY")}
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    env.update(extra)
    return env


def test_broken_egl_falls_back_or_names_what_to_install() -> None:
    # No EGL vendor library: EGL cannot make a context. storm_sim is imported first, so it probes
    # EGL, then OSMesa; either OSMesa renders, or the error names the packages for both.
    code = CHILD.replace("import mujoco, storm_sim", "import storm_sim.render._render\n    import mujoco")
    out = run_child(code, child_env(__EGL_VENDOR_LIBRARY_FILENAMES="/nonexistent/none.json"))
    if out.startswith("OK"):
        assert out.startswith("OK osmesa")
    else:
        assert out.startswith("ERR") and "egl probe failed" in out
        assert "libegl1" in out and "libosmesa6" in out and "MUJOCO_GL=osmesa" in out


def test_mujoco_imported_first_without_mujoco_gl_is_explained() -> None:
    out = run_child(CHILD, child_env())
    assert out.startswith("ERR") and "needs a display" in out and "set MUJOCO_GL=egl" in out


def test_error_type_is_exported() -> None:
    assert issubclass(RenderBackendError, RuntimeError)


# ---- the bulk geom writer (storm_sim.render._overlay_geoms) ----------------------------------------------
GEOM_FIELDS = ("type", "dataid", "objtype", "objid", "category", "matid", "texid", "texuniform", "texcoord",
               "segid", "size", "pos", "mat", "rgba", "emission", "specular", "shininess", "reflectance",
               "label", "castshadow", "transparent")


def test_bulk_write_leaves_the_geoms_as_mjv_init_geom_does(model: mujoco.MjModel) -> None:
    # The same shapes (lines, one-/two-sided and translucent triangles) written geom by geom through
    # mujoco.mjv_initGeom and in bulk into the geom buffer: every field of the written geoms, read
    # back through the bindings, must be equal; the geoms before and after must be untouched.
    from storm_sim.render import build_primitives, write_primitives
    from storm_sim.render._overlay_geoms import geom_writer

    assert geom_writer() is not None  # this MuJoCo build's layout is understood
    items = SCENE + [PlaneOverlay([0, 0, 0], [0, 1, 1.0], rgba=(0.2, 0.4, 0.6, 0.5)),
                     ScrewOverlay(Screw.helical([0, 0, 0], [1, 0, 0], 0.02), role="twist")]
    prims = build_primitives(items, STYLE, 1.0, np.zeros(3), 1.5, eye=CAM_POS)
    scenes = [mujoco.MjvScene(model, maxgeom=prims.count + 20) for _ in range(2)]
    for scene, bulk in zip(scenes, (False, True), strict=True):
        for g in scene.geoms:  # the same stale content in both scenes, every field
            g.label = "stale"
            for name in GEOM_FIELDS:
                value = getattr(g, name)
                if isinstance(value, np.ndarray):
                    value[...] = 0.25
                elif name != "label":
                    setattr(g, name, 7 if isinstance(value, int) else 0.75)
            g.segid = 777
        scene.ngeom = 3
        assert write_primitives(scene, prims, STYLE, bulk=bulk) == prims.count
        assert scene.ngeom == 3 + prims.count
    slow, fast = scenes
    assert {int(t) for t in prims.types} == {103, 108} and np.any(prims.rgba[:, 3] < 1.0)
    for i in range(slow.maxgeom):
        for name in GEOM_FIELDS:
            a, b = getattr(slow.geoms[i], name), getattr(fast.geoms[i], name)
            assert np.array_equal(np.asarray(a), np.asarray(b)), (i, name, a, b)
    assert fast.geoms[3 + prims.count].segid == 777 and fast.geoms[2].segid == 777
    assert fast.geoms[3 + prims.count].label == "stale" and fast.geoms[3].label == ""
    assert [fast.geoms[3 + i].segid for i in range(prims.count)] == list(range(3, 3 + prims.count))
