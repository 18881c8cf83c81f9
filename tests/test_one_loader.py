"""One obvious way to get a mechanism (issue 12): ``storm_core.load(name_or_path, ...)``, a registered model
by name (with its builder's parameters) or a file of any format storm_core reads; the format-specific
readers stay in :mod:`storm_core.io`, the registry in :mod:`storm_core.library`.

Hand values: the 3-RPS is 1T2R with 3 DOF (Hunt 1983); the 3-UPU with equal radii is constraint singular,
3T2R with 5 DOF (Zlatanov, Bonev & Gosselin 2002).
"""

from __future__ import annotations

from pathlib import Path

import pytest

import storm_core as sc


def test_a_registered_name_gives_the_registered_model() -> None:
    m = sc.load("3-rps")
    assert m == sc.library.load_mechanism("3-rps")
    a = sc.analyze(m)
    assert (a.dof, a.motion_type) == (3, "1T2R")


def test_builder_parameters_are_keywords() -> None:
    a = sc.analyze(sc.load("3-upu", platform_radius=0.30))
    assert (a.dof, a.motion_type) == (5, "3T2R")


def test_a_file_of_any_format_gives_its_mechanism(tmp_path: Path) -> None:
    import storm_assets

    xml = storm_assets.asset_path("mechanisms", "3-rps.xml")
    a = sc.analyze(sc.load(xml))
    assert (a.dof, a.motion_type) == (3, "1T2R")
    assert sc.load(str(xml)) == sc.io.read_mechanism(xml)  # the format reader, in storm_core.io
    # the name does not decide the format: the same XML under another name
    renamed = tmp_path / "robot.urdf"
    renamed.write_bytes(Path(xml).read_bytes())
    assert sc.analyze(sc.load(renamed)).motion_type == "1T2R"


def test_neither_a_name_nor_a_file_lists_the_registered_names() -> None:
    with pytest.raises(FileNotFoundError, match=r"no-such-model: no such file and no registered model.*3-rps"
                       ):
        sc.load("no-such-model")


def test_options_of_the_wrong_kind_are_refused(tmp_path: Path) -> None:
    import storm_assets

    with pytest.raises(ValueError, match=r"3-rps: tip: options of a file"):
        sc.load("3-rps", tip="platform")
    with pytest.raises(ValueError, match=r"height: builder parameters are for a registered model"):
        sc.load(storm_assets.asset_path("mechanisms", "3-rps.xml"), height=0.5)


def test_the_top_level_is_narrow() -> None:
    # the few dozen names a user needs; the rest from the subpackages
    assert len(sc.__all__) <= 45
    moved = (("load_mechanism", sc.library), ("read_mechanism", sc.io), ("describe_system", sc.screws),
             ("cable_wrench", sc.cables), ("motion_type", sc.analysis), ("Coordinate", sc.mechanism))
    for gone, home in moved:
        assert not hasattr(sc, gone) and hasattr(home, gone), gone
