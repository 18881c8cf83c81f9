"""The public names of storm_sim (issue 12): each package ``__init__`` lists its names once for mypy
(imports under ``TYPE_CHECKING``) and once for the lazy import (``_EXPORTS``, :mod:`storm_sim._lazy`);
the two lists agree, every listed name imports, and importing a package loads no MuJoCo.
"""

from __future__ import annotations

import ast
import importlib
import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
PACKAGES = ("storm_sim", "storm_sim.model", "storm_sim.readouts", "storm_sim.validation", "storm_sim.render",
            "storm_sim.app")


def _typed_imports(package: str) -> dict[str, str]:
    """Name -> module of the ``from module import name as name`` lines under ``if TYPE_CHECKING:``."""
    tree = ast.parse((REPO / package.replace(".", "/") / "__init__.py").read_text())
    found: dict[str, str] = {}
    for node in tree.body:
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING":
            for line in node.body:
                if isinstance(line, ast.ImportFrom) and line.module:
                    for alias in line.names:
                        assert alias.asname == alias.name, f"{package}: import {alias.name} as itself"
                        found[alias.name] = line.module
    return found


@pytest.mark.parametrize("package", PACKAGES)
def test_typed_and_lazy_names_agree(package: str) -> None:
    module = importlib.import_module(package)
    assert _typed_imports(package) == module._EXPORTS
    assert sorted(set(module.__all__) - {"__version__"}) == sorted(module._EXPORTS)


@pytest.mark.parametrize("package", PACKAGES)
def test_every_listed_name_imports(package: str) -> None:
    module = importlib.import_module(package)
    missing = [name for name in module.__all__ if getattr(module, name, None) is None]
    assert missing == []
    assert set(module.__all__) <= set(dir(module))
    with pytest.raises(AttributeError, match="no attribute 'not_a_name'"):
        module.not_a_name  # noqa: B018


def test_top_level_names_come_from_the_subpackages() -> None:
    import storm_sim

    for name, package in storm_sim._EXPORTS.items():
        assert package.count(".") == 1 and not package.rsplit(".", 1)[1].startswith("_"), (name, package)
        assert getattr(storm_sim, name) is getattr(importlib.import_module(package), name)


def test_importing_the_packages_loads_no_mujoco(tmp_path: Path) -> None:
    code = ("import json, sys\n" + "".join(f"import {p}\n" for p in PACKAGES)
            + "print(json.dumps(sorted(sys.modules)))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                          check=True, cwd=tmp_path)
    loaded = {name.split(".")[0] for name in json.loads(done.stdout)}
    assert not loaded & {"mujoco", "dm_control", "mediapy", "matplotlib", "scipy", "sympy"}


#: The top level: what a user calls (issue 12: a narrow API); the rest is public in its subpackage.
TOP_LEVEL = {
    "__version__",
    # models
    "SimMechanism", "build_sim", "load", "mechanism_from_file", "write_menagerie",
    # readouts of a simulated state
    "JointScrews", "StateReadout", "body_twist", "joint_screws", "read_state",
    # overlays, scenes, stills and videos
    "MechanismScene", "OverlayRenderer", "OverlayStyle", "PencilOverlay", "PlaneOverlay",
    "RenderBackendError", "RenderQuality", "SceneOptions", "SceneVideo", "ScrewOverlay",
    "ScrewOverlayCallback", "VideoInfo",
    "render_mechanism", "render_still", "render_video", "replay_video", "simulate_video",
    # validation by simulation
    "Check", "Excitation", "Thresholds", "Validation", "validate",
}


def test_the_top_level_api_is_pinned() -> None:
    import storm_sim

    assert set(storm_sim.__all__) == TOP_LEVEL
    assert len(storm_sim.__all__) == len(TOP_LEVEL)  # no name twice


def test_every_top_level_name_has_a_docstring() -> None:
    import storm_sim

    undocumented = [name for name in storm_sim.__all__ if name != "__version__"
                    and not (getattr(storm_sim, name).__doc__ or "").strip()]
    assert undocumented == []
    assert isinstance(storm_sim.__version__, str) and storm_sim.__version__


def test_the_subpackages_are_attributes_of_the_top_level() -> None:
    import storm_sim

    for sub in storm_sim.SUBPACKAGES:
        assert getattr(storm_sim, sub) is importlib.import_module(f"storm_sim.{sub}")
        assert sub in dir(storm_sim)
