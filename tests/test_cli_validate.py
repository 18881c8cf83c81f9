"""`storm validate`: each check, prediction against simulation, exit 0 on agreement, 1 on disagreement,
2 on bad input (one line on stderr). Run as ``python -m storm_sim.app.cli`` with this interpreter."""

from __future__ import annotations

import json
from pathlib import Path

from cli_helpers import assert_one_line_error, storm

from storm_core import save_mechanism
from storm_core.library import LIBRARY


def test_validate_a_registered_model_agrees_and_writes_json(tmp_path: Path) -> None:
    out = tmp_path / "four-bar.json"
    result = storm("validate", "four-bar", "--seconds", "0.8", "--seeds", "2", "--json", str(out))
    assert result.returncode == 0, (result.stdout, result.stderr)
    text = result.stdout
    assert text.startswith("four-bar: agrees — 2 seed(s) x 0.8 s (1600 steps)")
    for check in ("freedoms", "span", "work", "closure", "finite"):
        assert f"[ok  ] {check}" in text, text
    assert "predicted DOF 1 (1R)" in text and "observed dimension 1" in text
    data = json.loads(out.read_text())
    assert [d["name"] for d in data] == ["four-bar"] and data[0]["passed"] is True
    assert {c["name"] for c in data[0]["checks"]} == {"freedoms", "span", "work", "closure", "finite"}
    assert data[0]["excitation"]["seeds"] == [0, 1]


def test_validate_a_cable_chain_adds_the_cable_checks() -> None:
    result = storm("validate", "cable-2r", "--seconds", "0.5", "--seeds", "1")
    assert result.returncode == 0, (result.stdout, result.stderr)
    assert "[ok  ] hold" in result.stdout and "[ok  ] give-way" in result.stdout


def test_validate_a_mechanism_file_that_disagrees_exits_1(tmp_path: Path) -> None:
    """The 3-UPU at its constraint singularity (platform radius = base radius, Zlatanov, Bonev & Gosselin
    2002): the simulated platform rotates about the singular configuration's extra first-order freedoms,
    which the analysis at the nearby closed configurations (3T) does not have: a real disagreement."""
    path = save_mechanism(LIBRARY["3-upu"].build(platform_radius=0.30), tmp_path / "upu-equal.xml")
    result = storm("validate", str(path), "--seconds", "1", "--seeds", "1")
    assert result.returncode == 1, (result.stdout, result.stderr)
    assert "DISAGREES" in result.stdout and "[FAIL] freedoms" in result.stdout


def test_bad_file_is_one_line_and_exit_2(tmp_path: Path) -> None:
    bad = tmp_path / "bad.xml"
    bad.write_text("<mechanism>\n", encoding="utf-8")
    assert_one_line_error(storm("validate", str(bad)), "bad.xml", "malformed XML")
    assert_one_line_error(storm("validate", str(tmp_path / "missing.xml")), "missing.xml", "no such file")


def test_usage_errors_exit_2() -> None:
    assert_one_line_error(storm("validate"), "give either NAME|FILE or --all")
    assert_one_line_error(storm("validate", "four-bar", "--all"), "give either NAME|FILE or --all")
    assert_one_line_error(storm("validate", "four-bar", "--seconds", "0"), "--seconds")
    assert_one_line_error(storm("validate", "four-bar", "--seeds", "0"), "--seeds")
    result = storm("validate", "four-bar", "--seeds", "two")
    assert result.returncode == 2 and "invalid int value" in result.stderr
