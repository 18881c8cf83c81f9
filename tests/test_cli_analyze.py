"""`storm list` and `storm analyze` (the STORM GUI's "library of mechanisms" and its analysis, as a command).

Run as ``python -m storm_sim.app.cli`` with this interpreter, so that the tests use whatever storm_sim this
interpreter imports (the installed package, or the source tree with PYTHONPATH).
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from cli_helpers import assert_one_line_error, storm

DATA = Path(__file__).resolve().parent / "data"




def test_list_prints_every_registered_model_with_its_description() -> None:
    from storm_core.library._library import LIBRARY

    result = storm("list")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert len(lines) == len(LIBRARY)
    for line, entry in zip(lines, LIBRARY, strict=True):
        name, _, description = line.partition(" ")
        assert name == entry.name
        assert description.strip() == entry.description.strip().splitlines()[0]


def test_analyze_registered_four_bar_prints_the_report() -> None:
    result = storm("analyze", "four-bar", "--space", "spatial")
    assert result.returncode == 0, result.stderr
    out = result.stdout
    # the four-bar (Sec. III-A): DOF 1, one rotation; CGK 6 (4 - 1 - 4) + 4 = -2 disagrees with it
    assert "DOF 1 (1R)" in out
    assert "CGK (spatial) -2 — disagrees" in out
    assert out.count("constraint: ") == 8  # two 2R legs, 4 constraint wrenches each, each described
    assert "force through (" in out and "couple about (" in out


def test_analyze_uses_the_registered_space_for_cgk() -> None:
    # planar 3-RRR: 8 links (base, platform, 2 per leg), 9 R joints; λ = 3: 3 (8 - 1 - 9) + 9 = 3 (agrees),
    # λ = 6 would give 6 (8 - 1 - 9) + 9 = -3.
    planar = json.loads(storm("analyze", "3-rrr-planar", "--json").stdout)
    spatial = json.loads(storm("analyze", "3-rrr-planar", "--json", "--space", "spatial").stdout)
    assert (planar["space"], planar["cgk"]["value"], planar["cgk"]["disagrees"]) == ("planar", 3, False)
    assert (spatial["space"], spatial["cgk"]["value"]) == ("spatial", -3)


def test_analyze_urdf_file_as_json_and_csv(tmp_path: Path) -> None:
    csv_path = tmp_path / "out.csv"
    result = storm("analyze", str(DATA / "fourbar_closure.urdf"), "--json", "--csv", str(csv_path))
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    assert (doc["dof"], doc["motion_type"], doc["cgk"]["value"]) == (1, "1R", -2)
    assert doc["mechanism"]["name"] == "four-bar"
    with csv_path.open(newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == sum(s["order"] for s in doc["systems"])


def test_analyze_sdf_and_xml_files_and_methods(tmp_path: Path) -> None:
    from storm_core import save_mechanism
    from storm_core.io import load_urdf

    xml = save_mechanism(load_urdf(DATA / "planar_3rrr.urdf").mechanism, tmp_path / "3rrr.xml")
    for method in ("svd", "cofactor", "exact"):
        result = storm("analyze", str(xml), "--method", method, "--space", "planar", "--json")
        assert result.returncode == 0, result.stderr
        doc = json.loads(result.stdout)
        # planar 3-RRR: 3 (8 - 1 - 9) + 9 = 3 in the plane, the DOF
        assert (doc["dof"], doc["motion_type"], doc["cgk"]["value"], doc["method"]) == (3, "2T1R", 3, method)
    result = storm("analyze", str(DATA / "fourbar_loop.sdf"))
    assert result.returncode == 0, result.stderr
    assert "DOF 1 (1R)" in result.stdout


def test_analyze_errors_are_one_line_with_exit_2(tmp_path: Path) -> None:
    missing = tmp_path / "missing.xml"
    assert_one_line_error(storm("analyze", str(missing)), str(missing), "no such file")
    assert_one_line_error(storm("analyze", "no-such-model"), "no-such-model", "four-bar")
    bad = tmp_path / "bad.xml"
    bad.write_text('<mechanism version="1" topology="serial"><leg><joint type="Q" name="j"/></leg>'
                   '</mechanism>',
                   encoding="utf-8")
    assert_one_line_error(storm("analyze", str(bad)), str(bad), "<joint> #1 'j'", "unknown joint type 'Q'")
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='r'><link name='a'>", encoding="utf-8")
    assert_one_line_error(storm("analyze", str(broken)), str(broken), "malformed XML")


@pytest.mark.parametrize("args", [["analyze"], ["analyze", "four-bar", "--method", "qr"]])
def test_analyze_usage_errors_exit_2(args: list[str]) -> None:
    result = storm(*args)
    assert result.returncode == 2
    assert "usage:" in result.stderr
