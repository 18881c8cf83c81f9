"""Where mesh files are read from (issues 10 and 11): only inside the model's package or folder and the
package paths (``--package-path``, ``ROS_PACKAGE_PATH``, ``GAZEBO_MODEL_PATH``), unless allowed; ROS
``package://`` and Gazebo ``model://`` URIs resolved by the file's folders and the search paths; a mesh
that cannot be used is a one-line warning that never stops the analysis, and an error only for what
draws the meshes. Real files (trimesh boxes), the real loaders and the real ``storm`` command."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from cli_helpers import storm_batch

from storm_core.io import load_sdf, load_urdf
from storm_core.io._visuals import MeshWarning

URDF = ('<robot name="r"><link name="a"/><link name="b"><visual><geometry>'
        '<mesh filename="{mesh}"{scale}/></geometry></visual></link>'
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1"/></joint></robot>\n')
SDF = ('<?xml version="1.0"?>\n<sdf version="1.7"><model name="arm">\n<link name="a"/>\n'
       '<link name="b"><visual name="v"><geometry><mesh><uri>{mesh}</uri></mesh></geometry></visual></link>\n'
       '<joint name="w" type="fixed"><parent>world</parent><child>a</child></joint>\n'
       '<joint name="j" type="revolute"><parent>a</parent><child>b</child><axis><xyz>0 0 1</xyz></axis>'
       '</joint>\n</model></sdf>\n')


def _box(path: Path) -> Path:
    import trimesh

    path.parent.mkdir(parents=True, exist_ok=True)
    trimesh.creation.box(extents=[0.1, 0.1, 0.1]).export(path)
    return path


def _urdf(path: Path, mesh: str, scale: str = "") -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(URDF.format(mesh=mesh, scale=f' scale="{scale}"' if scale else ""), encoding="utf-8")
    return path


def _package(folder: Path, name: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "package.xml").write_text(f'<?xml version="1.0"?>\n<package format="2"><name>{name}</name>'
                                        "</package>\n", encoding="utf-8")
    return folder


# ---- nothing read outside the model ---------------------------------------------------------------
@pytest.fixture(scope="module")
def outside_cases(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[Path, Path]]:
    """URDF files in ``model/`` whose mesh points at a valid STL in ``outside/``, one way each."""
    tmp = tmp_path_factory.mktemp("outside")
    secret = _box(tmp / "outside" / "secret.stl")
    model = tmp / "model"
    (model / "meshes").mkdir(parents=True)
    (model / "meshes" / "link.stl").symlink_to(secret)
    ways = {"absolute": str(secret), "dotdot": "../outside/secret.stl", "file-uri": f"file://{secret}",
            "package-dotdot": "package://model/../outside/secret.stl", "symlink": "meshes/link.stl"}
    return {way: (_urdf(model / f"{way}.urdf", mesh), secret) for way, mesh in ways.items()}


WAYS = ["absolute", "dotdot", "file-uri", "package-dotdot", "symlink"]


@pytest.fixture(scope="module")
def outside_results(outside_cases: dict[str, tuple[Path, Path]]) -> dict[tuple[str, bool], object]:
    argvs = [["analyze", str(outside_cases[w][0]), *(["--allow-outside-paths"] if allow else [])]
             for w in WAYS for allow in (False, True)]
    results = storm_batch(argvs)
    return {(w, allow): results[2 * i + int(allow)] for i, w in enumerate(WAYS) for allow in (False, True)}


@pytest.mark.parametrize("way", WAYS)
def test_mesh_outside_the_model_is_refused_with_a_warning_and_the_analysis_goes_on(
        outside_results: dict[tuple[str, bool], object], way: str) -> None:
    result = outside_results[(way, False)]
    assert result.returncode == 0, result.stderr  # type: ignore[attr-defined]
    assert "DOF" in result.stdout  # type: ignore[attr-defined]
    lines = result.stderr.strip().splitlines()  # type: ignore[attr-defined]
    assert len(lines) == 1 and lines[0].startswith("storm: warning: "), lines
    assert f"{way}.urdf" in lines[0] and "<visual> #1" in lines[0] and "refused" in lines[0], lines[0]
    assert "outside the model's folder" in lines[0] and "--allow-outside-paths" in lines[0]


@pytest.mark.parametrize("way", WAYS)
def test_mesh_outside_the_model_is_read_with_the_flag(outside_results: dict[tuple[str, bool], object],
                                                      way: str) -> None:
    result = outside_results[(way, True)]
    assert result.returncode == 0 and result.stderr == "", result.stderr  # type: ignore[attr-defined]


@pytest.mark.parametrize("way", WAYS)
def test_python_refuses_outside_meshes_and_reads_them_when_allowed(
        outside_cases: dict[str, tuple[Path, Path]], way: str) -> None:
    path, secret = outside_cases[way]
    with pytest.raises(ValueError, match=r"<visual> #1: mesh .*refused"):
        load_urdf(path, require_meshes=True)
    with pytest.warns(MeshWarning, match="refused"):
        refused = load_urdf(path)
    (vis,) = refused.visuals["link1"]
    assert "refused" in vis.problem
    allowed = load_urdf(path, allow_outside=True, require_meshes=True)
    (vis,) = allowed.visuals["link1"]
    assert vis.problem == "" and Path(vis.mesh) == secret.resolve()


def test_missing_and_unreadable_meshes_give_the_same_message(tmp_path: Path) -> None:
    (tmp_path / "fold.stl").mkdir()  # not a readable file
    messages = []
    for mesh in ("gone.stl", "fold.stl"):
        with pytest.raises(ValueError) as info:
            load_urdf(_urdf(tmp_path / "r.urdf", mesh), require_meshes=True)
        messages.append(str(info.value).replace(mesh, "MESH"))
    assert messages[0] == messages[1] and messages[0].endswith("not found or not readable"), messages


def test_a_render_with_a_refused_mesh_stops_with_its_message(tmp_path: Path) -> None:
    from storm_sim import build_sim

    secret = _box(tmp_path / "outside.stl")
    with pytest.warns(MeshWarning):
        model = load_urdf(_urdf(tmp_path / "m" / "r.urdf", str(secret)))
    with pytest.raises(ValueError, match=r"r\.urdf.*<visual> #1: mesh .*refused"):
        build_sim(model.mechanism, visuals=model.visuals)


# ---- package:// and model:// ----------------------------------------------------------------------
@pytest.fixture
def workspace(tmp_path: Path) -> Path:
    """``ws/src/repo/`` holds ROS package ``my_pkg`` (its folder named otherwise) with meshes/box.stl;
    ``models/arm/`` a Gazebo model with meshes/box.stl; the robot files live in ``elsewhere/``."""
    pkg = _package(tmp_path / "ws" / "src" / "repo", "my_pkg")
    _box(pkg / "meshes" / "box.stl")
    (tmp_path / "models" / "arm").mkdir(parents=True)
    (tmp_path / "models" / "arm" / "model.config").write_text("<model><name>Arm</name></model>\n",
                                                              encoding="utf-8")
    _box(tmp_path / "models" / "arm" / "meshes" / "box.stl")
    _urdf(tmp_path / "elsewhere" / "robot.urdf", "package://my_pkg/meshes/box.stl")
    (tmp_path / "elsewhere" / "arm.sdf").write_text(SDF.format(mesh="model://arm/meshes/box.stl"),
                                                    encoding="utf-8")
    return tmp_path


def _only_mesh(model: object) -> Path:
    visuals = [v for items in model.visuals.values() for v in items]  # type: ignore[attr-defined]
    assert len(visuals) == 1 and visuals[0].problem == "", visuals
    return Path(visuals[0].mesh)


def test_package_uri_resolves_through_ros_package_path(workspace: Path, monkeypatch: pytest.MonkeyPatch
                                                       ) -> None:
    robot = workspace / "elsewhere" / "robot.urdf"
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("GAZEBO_MODEL_PATH", raising=False)
    with pytest.warns(MeshWarning, match=r"package 'my_pkg' not found .*ROS_PACKAGE_PATH"):
        load_urdf(robot)
    monkeypatch.setenv("ROS_PACKAGE_PATH", f"/nonexistent:{workspace / 'ws'}")  # found two folders down
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshWarning)
        mesh = _only_mesh(load_urdf(robot))
    assert mesh == (workspace / "ws" / "src" / "repo" / "meshes" / "box.stl").resolve()


def test_package_uri_resolves_through_package_paths(workspace: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    model = load_urdf(workspace / "elsewhere" / "robot.urdf", package_paths=[workspace / "ws" / "src"],
                      require_meshes=True)
    assert _only_mesh(model) == (workspace / "ws" / "src" / "repo" / "meshes" / "box.stl").resolve()


def test_package_uri_resolves_through_the_files_ancestors(tmp_path: Path, monkeypatch: pytest.MonkeyPatch
                                                          ) -> None:
    """package.xml naming the package two levels up, and (no package.xml) the parent folder's name."""
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    pkg = _package(tmp_path / "clone-main", "arm_description")
    _box(pkg / "meshes" / "box.stl")
    deep = _urdf(pkg / "urdf" / "gen" / "robot.urdf", "package://arm_description/meshes/box.stl")
    assert _only_mesh(load_urdf(deep, require_meshes=True)) == (pkg / "meshes" / "box.stl").resolve()
    bare = tmp_path / "plain_pkg"
    _box(bare / "meshes" / "box.stl")
    robot = _urdf(bare / "urdf" / "robot.urdf", "package://plain_pkg/meshes/box.stl")
    assert _only_mesh(load_urdf(robot, require_meshes=True)) == (bare / "meshes" / "box.stl").resolve()


def test_model_uri_resolves_through_gazebo_model_path(workspace: Path, monkeypatch: pytest.MonkeyPatch
                                                      ) -> None:
    arm = workspace / "elsewhere" / "arm.sdf"
    monkeypatch.delenv("GAZEBO_MODEL_PATH", raising=False)
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    with pytest.raises(ValueError, match=r"arm\.sdf:4: <link> #2 'b': <visual> #1 'v': mesh 'model://arm/"
                                         r"meshes/box\.stl': model 'arm' not found"):
        load_sdf(arm, require_meshes=True)
    monkeypatch.setenv("GAZEBO_MODEL_PATH", str(workspace / "models"))
    assert _only_mesh(load_sdf(arm, require_meshes=True)) == \
        (workspace / "models" / "arm" / "meshes" / "box.stl").resolve()


def test_cli_package_path_ros_package_path_and_gazebo_model_path(workspace: Path) -> None:
    robot, arm = str(workspace / "elsewhere" / "robot.urdf"), str(workspace / "elsewhere" / "arm.sdf")
    clean = {"ROS_PACKAGE_PATH": "", "GAZEBO_MODEL_PATH": ""}
    paths = ["--package-path", str(workspace / "nowhere"), "--package-path", str(workspace / "ws" / "src")]
    missing, given, sdf_missing, env, sdf_env = storm_batch(
        [["analyze", robot], ["analyze", robot, *paths], ["analyze", arm], ["analyze", robot],
         ["analyze", arm]],
        envs=[clean, {}, {}, {"ROS_PACKAGE_PATH": str(workspace / "ws" / "src")},
              {"GAZEBO_MODEL_PATH": str(workspace / "models")}])
    for result, what in ((missing, "package 'my_pkg'"), (sdf_missing, "model 'arm'")):
        assert result.returncode == 0 and "DOF" in result.stdout, result.stderr
        assert result.stderr.startswith("storm: warning: ") and f"{what} not found" in result.stderr
        assert len(result.stderr.strip().splitlines()) == 1
    for result in (given, env, sdf_env):
        assert result.returncode == 0 and result.stderr == "", result.stderr


# ---- as tolerant as yourdfpy: a 4-number scale ------------------------------------------------------
def test_a_four_number_mesh_scale_takes_the_first_three_with_a_warning(tmp_path: Path) -> None:
    _box(tmp_path / "box.stl")
    with pytest.warns(MeshWarning, match=r"<visual> #1: <mesh>: scale: 4 numbers .* the first three"):
        model = load_urdf(_urdf(tmp_path / "r.urdf", "box.stl", scale="0.5 0.25 2 1"))
    (vis,) = model.visuals["link1"]
    np.testing.assert_array_equal(vis.scale, [0.5, 0.25, 2.0])
    uniform = load_urdf(_urdf(tmp_path / "u.urdf", "box.stl", scale="0.5"))
    np.testing.assert_array_equal(uniform.visuals["link1"][0].scale, [0.5, 0.5, 0.5])
    with pytest.raises(ValueError, match=r"<visual> #1: <mesh>: scale: expected 1 or 3 finite numbers"):
        load_urdf(_urdf(tmp_path / "bad.urdf", "box.stl", scale="1 2"))
