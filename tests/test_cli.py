"""The installed ``storm`` command, the installed package layout, and storm_core's independence of MuJoCo.

These tests run against the installed distribution (scripts/run.sh installs it non-editable and runs
pytest from outside the repo), so they also check what `pip install .` ships.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
STORM = Path(sys.executable).parent / "storm"
# Installed top-level package -> its folder in the repo.
SOURCE_FOLDERS = {
    "storm_core": "storm_core",
    "storm_sim": "storm_sim",
    "storm_envs": "envs",
    "storm_assets": "assets",
}


def run_storm(*args: str) -> subprocess.CompletedProcess[str]:
    if not STORM.exists():
        pytest.fail(f"console script not found at {STORM}; is storm-sim installed in this venv?")
    return subprocess.run([str(STORM), *args], capture_output=True, text=True, timeout=120, check=False)


def test_help_exits_0_and_lists_report() -> None:
    result = run_storm("--help")
    assert result.returncode == 0, result.stderr
    assert "report" in result.stdout


def test_version_prints_storm_0_1_0() -> None:
    result = run_storm("--version")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "storm 0.1.0"


def test_unknown_subcommand_exits_2() -> None:
    result = run_storm("no-such-subcommand")
    assert result.returncode == 2
    assert "invalid choice" in result.stderr


def test_no_subcommand_exits_2() -> None:
    assert run_storm().returncode == 2


def test_subcommand_error_is_one_line_without_traceback(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from storm_sim.app import cli

    def fail(args: object) -> int:
        raise FileNotFoundError("model.xml: no such file")

    monkeypatch.setitem(cli.SUBCOMMANDS, "report", cli.Subcommand("report", "test", fail))
    assert cli.main(["report"]) == 2
    assert capsys.readouterr().err == "storm: error: model.xml: no such file\n"


def test_registering_a_subcommand_twice_is_an_error() -> None:
    from storm_sim.app import cli

    with pytest.raises(ValueError, match="report"):
        cli.subcommand("report", help="again")(lambda args: 0)


def test_import_storm_core_does_not_import_mujoco() -> None:
    code = "import storm_core, sys; assert 'mujoco' not in sys.modules and 'dm_control' not in sys.modules"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr


def test_asset_path_is_an_existing_directory() -> None:
    import storm_assets

    root = storm_assets.asset_path()
    assert root.is_dir()
    assert (root / "__init__.py").is_file()


def test_asset_path_rejects_escaping_parts() -> None:
    import storm_assets

    with pytest.raises(ValueError):
        storm_assets.asset_path("..", "secrets")


def _source_packages() -> dict[str, Path]:
    """Every package folder in the repo, by its installed dotted name."""
    found: dict[str, Path] = {}
    for name, folder in SOURCE_FOLDERS.items():
        for init in sorted((REPO / folder).rglob("__init__.py")):
            rel = init.parent.relative_to(REPO / folder)
            found[".".join((name, *rel.parts))] = init.parent
    return found


@pytest.mark.parametrize(("name", "folder"), sorted(_source_packages().items()))
def test_every_source_package_is_installed(name: str, folder: Path) -> None:
    # A new subpackage must be added to [tool.setuptools] packages in pyproject.toml.
    spec = importlib.util.find_spec(name)
    assert spec is not None and spec.origin is not None, f"{name} is not installed"
    assert Path(spec.origin).resolve().parent != folder, f"{name} was imported from the source tree"


@pytest.mark.parametrize("suffix", [".xml", ".stl", ".urdf", ".sdf", ".md"])
def test_asset_files_are_installed(suffix: str) -> None:
    import storm_assets

    source = REPO / "assets"
    for path in sorted(source.rglob(f"*{suffix}")):
        installed = storm_assets.asset_path(*path.relative_to(source).parts)
        assert installed.is_file(), f"{path.relative_to(REPO)} is not installed as package data"
