"""Nothing read outside an MJCF model (issue 10): includes, meshes, height fields, skins and textures that
point outside the model's folder are refused before MuJoCo opens them, in Python and through the CLI."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_helpers import assert_one_line_error, storm_batch

pytestmark = pytest.mark.mujoco

ARM = """<mujoco model="arm">
  {compiler}
  {assets}
  <worldbody>
    <body name="upper">
      <joint name="shoulder" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02"/>
      <body name="lower" pos="0.3 0 0">
        <joint name="elbow" type="hinge" axis="0 0 1"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02"/>
        {geom}
      </body>
    </body>
  </worldbody>
</mujoco>
"""

#: A tetrahedron as Wavefront OBJ (MuJoCo reads OBJ text; its STL reader wants binary STL).
TETRA_OBJ = """v 0 0 0
v 0.05 0 0
v 0 0.05 0
v 0 0 0.05
f 1 3 2
f 1 2 4
f 1 4 3
f 2 3 4
"""


def _model(folder: Path, *, mesh_file: str | None = None, meshdir: str | None = None,
           include: str | None = None) -> Path:
    """``folder/model/arm.xml`` (an outside mesh sits in ``folder/outside``)."""
    (folder / "model").mkdir(parents=True, exist_ok=True)
    (folder / "outside").mkdir(exist_ok=True)
    for place in (folder / "model", folder / "outside"):
        (place / "tetra.obj").write_text(TETRA_OBJ)
    compiler = f'<compiler meshdir="{meshdir}"/>' if meshdir is not None else ""
    assets, geom = "", ""
    if mesh_file is not None:
        assets = f'<asset><mesh name="tip" file="{mesh_file}"/></asset>'
        geom = '<geom type="mesh" mesh="tip" pos="0.3 0 0"/>'
    if include is not None:
        assets += f'<include file="{include}"/>'
    path = folder / "model" / "arm.xml"
    path.write_text(ARM.format(compiler=compiler, assets=assets, geom=geom))
    return path


def test_a_mesh_inside_the_model_loads(tmp_path: Path) -> None:
    from storm_sim.model import compile_mjcf

    model = compile_mjcf(_model(tmp_path, mesh_file="tetra.obj"))
    assert model.nmesh == 1 and model.njnt == 2


@pytest.mark.parametrize(("how", "fragment"), [
    ("absolute", "is outside the model's folder"),
    ("dotdot", "is outside the model's folder"),
    ("meshdir", "is outside the model's folder"),
    ("include", "<include file>"),
])
def test_files_outside_the_model_are_refused_and_read_with_the_flag(tmp_path: Path, how: str,
                                                                     fragment: str) -> None:
    from storm_sim.model import compile_mjcf

    outside = tmp_path / "outside"
    if how == "absolute":
        path = _model(tmp_path, mesh_file=str(outside / "tetra.obj"))
    elif how == "dotdot":
        path = _model(tmp_path, mesh_file="../outside/tetra.obj")
    elif how == "meshdir":
        path = _model(tmp_path, mesh_file="tetra.obj", meshdir=str(outside))
    else:
        (tmp_path / "outside").mkdir(exist_ok=True)
        (outside / "assets.xml").write_text('<mujoco><asset><texture name="t" type="2d" builtin="checker" '
                                            'width="8" height="8"/></asset></mujoco>')
        path = _model(tmp_path, include=str(outside / "assets.xml"))
    with pytest.raises(ValueError, match="refused") as err:
        compile_mjcf(path)
    assert fragment in str(err.value) and str(path) in str(err.value) and "\n" not in str(err.value)
    assert compile_mjcf(path, allow_outside=True).njnt == 2
    assert compile_mjcf(path, package_paths=[outside]).njnt == 2  # a search path the user gives


def test_the_cli_refuses_an_outside_mesh_in_one_line_and_reads_it_with_the_flag(tmp_path: Path) -> None:
    path = str(_model(tmp_path, mesh_file="../outside/tetra.obj"))
    refused, allowed, rendered = storm_batch([
        ["analyze", path],
        ["analyze", path, "--allow-outside-paths"],
        ["render", path, "-o", str(tmp_path / "arm.png"), "--size", "64x48"],
    ])
    assert_one_line_error(refused, "arm.xml", "<mesh>", "refused")
    assert allowed.returncode == 0, allowed.stderr
    assert "DOF" in allowed.stdout or "dof" in allowed.stdout.lower()
    assert_one_line_error(rendered, "arm.xml", "refused")
    assert not (tmp_path / "arm.png").exists()
