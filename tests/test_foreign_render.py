"""Renders of robot files nobody here wrote (storm_sim.render._foreign, `storm render FILE`): their own geoms
and meshes, the camera framed to the robot, the screw systems on it."""

from __future__ import annotations

import os
from pathlib import Path

import mediapy
import numpy as np
import pytest
import trimesh

from storm_core.io import load_urdf
from storm_sim import build_sim
from storm_sim.app import cli
from storm_sim.render import render_mechanism, render_robot_file
from storm_sim.render._foreign import compile_urdf

pytestmark = [pytest.mark.mujoco, pytest.mark.render]

W, H = 320, 240

ARM = """<?xml version="1.0"?>
<robot name="box-arm">
  <link name="base"><visual><geometry><cylinder radius="0.12" length="0.1"/></geometry></visual></link>
  <link name="upper">
    <visual><origin xyz="0 0 0.25"/><geometry><mesh filename="meshes/upper.stl"/></geometry></visual>
  </link>
  <link name="fore">
    <visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.08 0.08"/></geometry></visual>
  </link>
  <joint name="yaw" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0 0 0.05"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="pitch" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0 0 0.5"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>
"""


@pytest.fixture(scope="module")
def arm(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("arm")
    (folder / "meshes").mkdir()
    trimesh.creation.box(extents=[0.1, 0.1, 0.5]).export(folder / "meshes" / "upper.stl")
    path = folder / "arm.urdf"
    path.write_text(ARM, encoding="utf-8")
    return path


def drawn(img: np.ndarray) -> np.ndarray:
    return img.min(axis=2) < 235  # not the white backdrop


def test_urdf_compiles_with_its_visual_geoms_and_mesh(arm: Path) -> None:
    model = compile_urdf(arm)
    types = sorted(int(t) for t in model.geom_type)
    import mujoco

    assert types == sorted([int(mujoco.mjtGeom.mjGEOM_CYLINDER), int(mujoco.mjtGeom.mjGEOM_MESH),
                            int(mujoco.mjtGeom.mjGEOM_BOX)])
    assert model.nmesh == 1 and np.allclose(sorted(model.mesh_vert.max(axis=0) - model.mesh_vert.min(axis=0)),
                                            [0.1, 0.1, 0.5])


def test_urdf_arm_renders_with_its_meshes_not_as_a_stick_figure(arm: Path, tmp_path: Path,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "arm.png"
    assert cli.main(["render", str(arm), "-o", str(out), "--size", f"{W}x{H}"]) == 0
    assert "wrote" in capsys.readouterr().out
    img = mediapy.read_image(out)
    assert img.shape == (H, W, 3)
    ink = drawn(img[: int(0.8 * H)])  # above the legend
    rows, cols = np.nonzero(ink)
    assert rows.max() - rows.min() > 0.6 * H  # framed to the robot: it spans most of the height
    # the same mechanism as the project's own capsule model draws far fewer pixels (a stick figure)
    sticks = render_mechanism(build_sim(load_urdf(arm).mechanism), size=(W, H), legend=False,
                              options=None)
    assert ink.sum() > 1.5 * drawn(sticks).sum()
    # the screw overlays are on it: red constraint pixels
    assert np.any((img[..., 0] > 150) & (img[..., 1] < 80) & (img[..., 2] < 80))


def test_dm_control_reacher_renders_framed_to_the_arm(tmp_path: Path) -> None:
    import dm_control

    path = Path(os.path.dirname(dm_control.__file__)) / "suite" / "reacher.xml"
    result = render_robot_file(path, tmp_path / "reacher.png", size=(W, H))
    img = mediapy.read_image(tmp_path / "reacher.png")
    assert img.shape == (H, W, 3) and float(img.std()) > 20  # not blank
    assert result.analysis is not None and result.analysis.dof == 2  # its two hinges
    # the arm (the orange capsules, rgba ~(0.7, 0.5, 0.3)) fills a good part of the frame, not one sphere
    orange = (img[..., 0].astype(int) - img[..., 2].astype(int) > 60) & (img[..., 1] > 60)
    assert orange.mean() > 0.05, orange.mean()
    cols = np.nonzero(orange.any(axis=0))[0]
    assert cols.max() - cols.min() > 0.4 * W


def test_render_of_a_urdf_without_geometry_falls_back_to_the_mechanism_model(tmp_path: Path) -> None:
    model = Path(__file__).parent / "data" / "planar_2r.urdf"
    out = tmp_path / "bare.png"
    assert cli.main(["render", str(model), "-o", str(out), "--size", "120x90"]) == 0
    assert mediapy.read_image(out).shape == (90, 120, 3)


def test_a_file_mujoco_cannot_compile_is_a_one_line_error(tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.xml"
    bad.write_text('<mujoco><worldbody><geom type="mesh" mesh="nowhere"/></worldbody></mujoco>')
    assert cli.main(["render", str(bad), "-o", str(tmp_path / "x.png"), "--size", "64x48"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("storm: error: ") and err.count("\n") == 1 and "bad.xml" in err


def test_a_urdf_mesh_outside_its_folder_is_refused_unless_allowed(tmp_path: Path,
                                                                  capsys: pytest.CaptureFixture[str]) -> None:
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    trimesh.creation.box(extents=[0.1, 0.1, 0.1]).export(outside / "m.stl")
    folder = tmp_path / "robot"
    folder.mkdir()
    (folder / "r.urdf").write_text(ARM.replace("meshes/upper.stl", "../elsewhere/m.stl"), encoding="utf-8")
    out = tmp_path / "r.png"
    assert cli.main(["render", str(folder / "r.urdf"), "-o", str(out), "--size", "64x48"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("storm: error: ") and err.count("\n") == 1 and "m.stl" in err
    assert not out.exists()
    assert cli.main(["render", str(folder / "r.urdf"), "-o", str(out), "--size", "64x48",
                     "--allow-outside-paths"]) == 0


def test_urdf_arm_video_moves_its_meshes(arm: Path, tmp_path: Path) -> None:
    """`storm video FILE.urdf` draws the file's meshes (the upper link's 0.1 m box), not only capsules."""
    bare = tmp_path / "bare.urdf"
    mesh_visual = ('<visual><origin xyz="0 0 0.25"/><geometry><mesh filename="meshes/upper.stl"/>'
                   "</geometry></visual>")
    assert mesh_visual in ARM
    bare.write_text(ARM.replace(mesh_visual, ""), encoding="utf-8")
    with_mesh, without = tmp_path / "mesh.mp4", tmp_path / "bare.mp4"
    args = ["--seconds", "0.2", "--fps", "10", "--size", f"{W}x{H}", "--camera", "45,-20"]
    assert cli.main(["video", str(arm), "-o", str(with_mesh), *args]) == 0
    assert cli.main(["video", str(bare), "-o", str(without), *args]) == 0
    first_mesh, first_bare = mediapy.read_video(with_mesh)[0], mediapy.read_video(without)[0]
    assert drawn(first_mesh).sum() > 1.3 * drawn(first_bare).sum()


def test_mjcf_video_draws_the_files_own_geoms(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`storm video FILE.xml` simulates dm_control's reacher as written: its first frame is the still that
    `storm render` draws of the file (the same state, camera and overlays; H.264 blurs a few levels), the
    orange arm geoms fill the frame as in the still, and the arm moves under its two motors."""
    import dm_control

    path = Path(os.path.dirname(dm_control.__file__)) / "suite" / "reacher.xml"
    png, mp4 = tmp_path / "reacher.png", tmp_path / "reacher.mp4"
    assert cli.main(["render", str(path), "-o", str(png), "--size", f"{W}x{H}"]) == 0
    assert cli.main(["video", str(path), "-o", str(mp4), "--seconds", "1.0", "--fps", "10",
                     "--size", f"{W}x{H}"]) == 0
    out = capsys.readouterr().out
    assert "wrote" in out and "10 frames" in out
    still = mediapy.read_image(png).astype(float)
    frames = mediapy.read_video(mp4)
    first = frames[0].astype(float)
    assert first.shape == still.shape
    assert float(np.abs(first - still).mean()) < 4.0  # the same picture (pixel values 0..255)

    def orange(img: np.ndarray) -> np.ndarray:
        return (img[..., 0] - img[..., 2] > 60) & (img[..., 1] > 60)

    assert orange(first).mean() > 0.05 and abs(orange(first).mean() - orange(still).mean()) < 0.01
    assert float(np.abs(frames[-1].astype(float) - first).mean()) > 1.0  # the arm moved
