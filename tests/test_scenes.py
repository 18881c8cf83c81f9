"""Mechanism scenes (storm_sim.render._scenes): overlays drawn from the analysis at the simulated state.

Pixel checks render library models from a free camera (azimuth AZ, elevation EL, distance D, looking at
LOOKAT) and project known 3D points with the pinhole model derived here (not from the overlay code): as in
MuJoCo's ``mjv_updateCamera``, the view direction is ``f = (cos EL cos AZ, cos EL sin AZ, sin EL)``, the
image up ``u = (−sin EL cos AZ, −sin EL sin AZ, cos EL)``, right ``f × u``, the eye at ``LOOKAT − D f``,
and the focal length ``(H/2) / tan(fovy/2)`` with ``fovy = model.vis.global_.fovy``; then read the
colour. The points are derived by hand from the library's geometry (Fig. 4: each 2R leg of the four-bar
carries a constraint force along the line through its two joints; the coupler turns about the
instantaneous centre, where the two lines meet).
"""

from __future__ import annotations

import math
from pathlib import Path

import mediapy
import mujoco
import numpy as np
import pytest

from storm_core.library import load_mechanism
from storm_sim import OverlayStyle, build_sim
from storm_sim.render import (
    frame_camera,
    instantaneous_motion,
    render_mechanism,
    replay_video,
    simulate_video,
)
from storm_sim.render._scenes import (
    AXIS_PLANE_RGBA,
    MechanismScene,
    SceneOptions,
    joint_planes,
    parse_camera,
    tension_rgba,
)
from storm_sim.render._video import _ensure_ffmpeg

pytestmark = [pytest.mark.mujoco, pytest.mark.render]

W, H = 480, 360
THICK = OverlayStyle(line_width=7.0, arc_width=3.0)
NO_PLANES = SceneOptions(planes=False, link_alpha=None)


AZ, EL = 120.0, -60.0
LOOKAT = np.array([0.2, 0.2, 0.0])


DIST = 1.4


def camera(model: mujoco.MjModel, distance: float = DIST) -> mujoco.MjvCamera:
    return frame_camera(model, azimuth=AZ, elevation=EL, distance=distance / float(model.stat.extent),
                        lookat=LOOKAT)


def project(model: mujoco.MjModel, p: np.ndarray, distance: float = DIST) -> tuple[float, float]:
    """Pixel (column, row) of world point ``p`` seen by :func:`camera` (see the module docstring)."""
    az, el = math.radians(AZ), math.radians(EL)
    f = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    up = np.array([-math.sin(el) * math.cos(az), -math.sin(el) * math.sin(az), math.cos(el)])
    right = np.cross(f, up)
    q = np.asarray(p, dtype=float) - (LOOKAT - distance * f)
    depth = q @ f
    focal = (H / 2) / math.tan(math.radians(float(model.vis.global_.fovy)) / 2)
    return W / 2 + focal * (q @ right) / depth, H / 2 - focal * (q @ up) / depth


def patch(img: np.ndarray, uv: tuple[float, float], r: int = 1) -> np.ndarray:
    u, v = int(round(uv[0])), int(round(uv[1]))
    assert 0 <= u < W and 0 <= v < H, f"point projects outside the image: {uv}"
    return img[max(v - r, 0):v + r + 1, max(u - r, 0):u + r + 1].reshape(-1, 3).astype(int)


def any_red(px: np.ndarray) -> bool:
    return bool(np.any((px[:, 0] > 150) & (px[:, 1] < 90) & (px[:, 2] < 90)))


def any_dark(px: np.ndarray) -> bool:
    return bool(np.any(px.max(axis=1) < 90))


def any_blue(px: np.ndarray) -> bool:
    return bool(np.any((px[:, 2] > 150) & (px[:, 0] < 100)))


def line_meet(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Intersection of the lines ab and cd in the plane z = 0 (2x2 solve)."""
    m = np.array([b[:2] - a[:2], c[:2] - d[:2]]).T
    s, _ = np.linalg.solve(m, c[:2] - a[:2])
    return a + s * (b - a)


@pytest.fixture(scope="module")
def fourbar():  # type: ignore[no-untyped-def]
    mech = load_mechanism("four-bar")
    return mech, build_sim(mech)


def render(sim, data, options=NO_PLANES, style=THICK, distance=DIST):  # type: ignore[no-untyped-def]
    return render_mechanism(sim, data=data, size=(W, H), camera=camera(sim.model, distance), options=options,
                            style=style)


def test_four_bar_leg_forces_red_and_coupler_rotation_black(fourbar) -> None:  # type: ignore[no-untyped-def]
    mech, sim = fourbar
    data = sim.make_data()
    img = render(sim, data)
    pts = {j.name: np.array(j.point) for j in mech.joints}
    a, b, c, d = pts["crank"], pts["crank_coupler"], pts["coupler_rocker"], pts["rocker"]
    # leg 1 = crank - coupler (joints A, B), leg 2 = rocker - coupler (D, C): forces along AB and DC, drawn
    # as segments of SceneOptions.line_length model extents centred at the midpoint of the two joints;
    # sample them beyond the joints (the links hide the lines between them)
    half = 0.5 * SceneOptions().line_length * float(sim.model.stat.extent)
    for p, q in ((a, b), (d, c)):
        e = (q - p) / np.linalg.norm(q - p)
        n = np.cross([0.0, 0.0, 1.0], e)
        for s in (-0.85 * half, 0.85 * half):
            x = 0.5 * (p + q) + s * e
            assert min(np.linalg.norm(x - p), np.linalg.norm(x - q)) > 0.025  # clear of the joint spheres
            assert any_red(patch(img, project(sim.model, x))), (p, q, s)
            # control: a point beside the line (in the plane, normal to it) is not red
            assert not any_red(patch(img, project(sim.model, x + 0.05 * n), r=0))
    # the coupler's instantaneous rotation axis: vertical through AB ∩ DC (Kennedy), drawn dark
    ic = line_meet(a, b, d, c)
    for z in (-0.08, 0.08):
        assert any_dark(patch(img, project(sim.model, ic + [0.0, 0.0, z])))
    assert not any_dark(patch(img, project(sim.model, ic + [0.08, 0.0, 0.08]), r=0))


def test_overlays_follow_the_simulated_state(fourbar) -> None:  # type: ignore[no-untyped-def]
    mech, sim = fourbar
    q1 = mech.follow(np.array([[0.6]]))[0]
    data = sim.make_data()
    data.qpos[:] = sim.qpos(q1)  # the scene reads the coordinates back from the MuJoCo state
    mujoco.mj_forward(sim.model, data)
    img = render(sim, data)
    a = np.array(data.xanchor[sim.model.joint("crank").id])
    b = np.array(data.xanchor[sim.model.joint("crank_coupler").id])
    b0 = next(np.array(j.point) for j in mech.joints if j.name == "crank_coupler")
    assert np.linalg.norm(b - b0) > 0.05  # the crank really turned
    assert any_red(patch(img, project(sim.model, a + 1.5 * (b - a))))
    assert not any_red(patch(img, project(sim.model, a + 1.5 * (b0 - a)), r=0))


def test_scene_reports_analysis_and_closes_drifted_states(fourbar) -> None:  # type: ignore[no-untyped-def]
    mech, sim = fourbar
    data = sim.make_data()
    data.qpos[sim.qpos_address[1]] += 1e-4  # open the loop a little: the scene closes it again
    mujoco.mj_forward(sim.model, data)
    scene = MechanismScene(sim)
    q = scene.configuration(data)
    assert q is not None and float(mech.closure_error(q)) < 1e-9
    assert abs(q[1] - sim.q0[1]) < 2e-4
    scene.update(data)
    assert scene.analysis is not None and scene.analysis.dof == 1 and scene.stale == 0


def test_four_bar_joint_planes() -> None:
    mech = load_mechanism("four-bar")
    from storm_core import analyze

    a = analyze(mech)
    planes = joint_planes(mech, a, 0.5)
    pts = [np.array(j.point) for j in mech.joints]
    base = [p for p in planes if abs(abs(p.normal[2]) - 1.0) < 1e-9]
    assert len(base) == 1 and abs(base[0].point[2]) < 1e-12  # the plane of motion z = 0
    assert all(np.max(np.abs(p - base[0].point)) <= base[0].size for p in pts)  # covers every joint
    beige = [p for p in planes if p.rgba == AXIS_PLANE_RGBA]
    assert len(beige) == 2  # one per 2R leg: the plane holding both joint axes
    for plane, (i, j) in zip(beige, ((0, 1), (3, 2)), strict=True):
        for p in (pts[i], pts[j], pts[i] + [0, 0, 1.0]):
            assert abs(float((p - plane.point) @ plane.normal)) < 1e-9


def test_cables_coloured_by_tension() -> None:
    mech = load_mechanism("cable-2r")
    sim = build_sim(mech)
    data = sim.make_data()
    t_max = float(sim.model.actuator_ctrlrange[0, 1])
    data.ctrl[:] = [0.0, 0.0, t_max, 0.0]  # c3 taut, the others slack
    mujoco.mj_forward(sim.model, data)
    assert np.allclose(sim.tensions(data), [0.0, 0.0, t_max, 0.0])
    img = render(sim, data, options=SceneOptions(planes=False, constraints=False, twists=False), distance=2.0)
    cab = {c.name: c for c in mech.cables}
    for name, check in (("c1", any_blue), ("c2", any_blue), ("c3", any_red), ("c4", any_blue)):
        c = cab[name]
        p = np.asarray(c.anchor) + 0.3 * (np.asarray(c.attachment) - np.asarray(c.anchor))
        assert check(patch(img, project(sim.model, p, 2.0))), name
    assert np.allclose(tension_rgba([0.0, t_max, 2 * t_max], t_max)[:, :3],
                       [[0.10, 0.30, 0.95], [0.95, 0.10, 0.05], [0.95, 0.10, 0.05]])


def test_instantaneous_motion_of_the_four_bar_by_the_instant_centre() -> None:
    mech = load_mechanism("four-bar")
    v = instantaneous_motion(mech)
    assert v.shape == (1, 4)
    v = v[0]
    assert v[0] == pytest.approx(1.0)  # the crank rate
    assert v.sum() == pytest.approx(0.0, abs=1e-6)  # planar loop in relative angles: Σ q = 0
    pts = {j.name: np.array(j.point) for j in mech.joints}
    a, b, c, d = pts["crank"], pts["crank_coupler"], pts["coupler_rocker"], pts["rocker"]
    ic = line_meet(a, b, d, c)
    # v_B = ω1 × (B − A) = ω2 × (B − I): ω2 = ω1 (B − A)·(B − I) / |B − I|²; q̇2 = ω2 − ω1
    w2 = float((b - a) @ (b - ic) / ((b - ic) @ (b - ic)))
    assert v[1] == pytest.approx(w2 - 1.0, rel=1e-5)


def test_deployable_four_bar_first_order_moves_to_first_order_only() -> None:
    mech = load_mechanism("deployable-four-bar-first-order")
    v = instantaneous_motion(mech)
    assert v.shape == (1, mech.nq)  # one instantaneous motion (Sec. III-B: DOF 1)
    e1 = float(mech.closure_error(0.02 * v[0]))
    e2 = float(mech.closure_error(0.04 * v[0]))
    assert 1e-7 < e1 and e2 / e1 == pytest.approx(4.0, rel=0.1)  # the loops open with the square


def test_parse_camera() -> None:
    assert parse_camera(None) is None and parse_camera(" ") is None
    assert parse_camera("135,-30") == (135.0, -30.0)
    assert parse_camera("90, -45, 2") == (90.0, -45.0, 2.0)
    assert parse_camera("overview") == "overview"
    for bad in ("1,x", "1,2,3,4", "1,2,-1", "7"):
        with pytest.raises(ValueError, match="camera"):
            parse_camera(bad)


def test_scene_options_are_checked() -> None:
    with pytest.raises(ValueError, match="options.trail"):
        SceneOptions(trail=-1)
    with pytest.raises(ValueError, match="options.link_alpha"):
        SceneOptions(link_alpha=2.0)
    with pytest.raises(ValueError, match="sim"):
        MechanismScene("not a sim")  # type: ignore[arg-type]


def test_simulated_video_frames_and_size(tmp_path: Path) -> None:
    sim = build_sim(load_mechanism("exechon"))
    out = tmp_path / "exechon.mp4"
    video = simulate_video(sim, out, seconds=0.5, fps=12, size=(160, 120), progress=False)
    assert video.frames == 6 and video.stale == 0 and set(video.dof) == {3}
    _ensure_ffmpeg()
    frames = mediapy.read_video(out)
    assert frames.shape == (6, 120, 160, 3)
    assert float(np.abs(frames[-1].astype(int) - frames[0].astype(int)).mean()) > 0.05  # it moved


def test_replay_video_recomputes_each_frame(tmp_path: Path, fourbar) -> None:  # type: ignore[no-untyped-def]
    mech, sim = fourbar
    qs = mech.follow(np.linspace(0.0, 2.0 * math.pi, 8)[:, None])
    out = tmp_path / "turn.mp4"
    video = replay_video(sim, out, qs, fps=8, size=(160, 120), options=SceneOptions(trail=8), progress=False)
    assert video.frames == 8 and video.dof == (1,) * 8
    _ensure_ffmpeg()
    assert mediapy.read_video(out).shape == (8, 120, 160, 3)
    with pytest.raises(ValueError, match="qs"):
        replay_video(sim, out, qs[:, :2])
    with pytest.raises(ValueError, match="even"):
        replay_video(sim, out, qs, size=(161, 120))


def test_render_mechanism_takes_a_mechanism_as_validate_does() -> None:
    """A storm_core Mechanism is built with build_sim (as ``validate`` does): the same image as from the
    SimMechanism; anything else is a one-line TypeError naming the function."""
    from storm_sim.render import render_mechanism

    mech = load_mechanism("four-bar")
    from_mech = render_mechanism(mech, size=(160, 120), legend=False)
    from_sim = render_mechanism(build_sim(mech), size=(160, 120), legend=False)
    assert from_mech.shape == (120, 160, 3)
    assert np.array_equal(from_mech, from_sim)
    with pytest.raises(TypeError, match=r"^render_mechanism: expected a storm_sim SimMechanism .* got str$"):
        render_mechanism("four-bar")  # type: ignore[arg-type]
