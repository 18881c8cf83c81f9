"""Every report names the screw systems by type (issue 13): the analysis export (storm_core.io: CSV
columns, JSON ``type``), the text report lines, the CLI and the demo page, checked on library mechanisms
against their hand geometry."""

from __future__ import annotations

import csv
import io
import json
import math

import numpy as np
import pytest
from cli_helpers import storm

import storm_core
from storm_core.io import analysis_csv, analysis_dict, exported_systems, system_type_lines

THETA = (0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0)


def _types(name: str, **params: float) -> dict[tuple[str, str], storm_core.screws.SystemType]:
    a = storm_core.analyze(storm_core.load(name, **params))
    out = {}
    for s in exported_systems(a):
        if s.system_type is not None:
            out[(s.name, s.leg)] = s.system_type
    return out


def _parallel(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.linalg.norm(np.cross(a, b)) < 1e-9 * np.linalg.norm(a) * np.linalg.norm(b))


def test_3rps_leg_forces_span_the_planar_field_of_the_platform_plane() -> None:
    # 3-RPS (Hunt 1983), platform radius 0.15, height h: leg i is constrained by the force through its S
    # centre p_i = 0.15 (cos t, sin t, 0) + h z along its R axis (-sin t, cos t, 0). The three forces lie in
    # the plane z = h and no two are parallel: they span every force of that plane (a planar field), and
    # the platform's freedoms, reciprocal to it, are the planar field of rotations in the same plane.
    h = 0.55
    types = _types("3-rps", height=h)
    for i, t in enumerate(THETA):
        leg = types[("leg_constraints", f"leg{i + 1}")]
        assert leg.kind == "line" and leg.role == "wrench"
        p = 0.15 * np.array([math.cos(t), math.sin(t), 0.0]) + h * np.array([0.0, 0.0, 1.0])
        axis = np.array([-math.sin(t), math.cos(t), 0.0])
        assert _parallel(leg.directions[0], axis)
        assert np.linalg.norm(np.cross(leg.point - p, axis)) < 1e-9
        assert leg.text.startswith("a force along")
    for name, role in (("platform_constraints", "wrench"), ("platform_twists", "twist")):
        kind = types[(name, "")]
        assert kind.kind == "planar_field" and kind.role == role
        assert _parallel(kind.normal, np.array([0.0, 0.0, 1.0]))
        assert kind.point[2] == pytest.approx(h, abs=1e-9)
    assert types[("platform_twists", "")].text.startswith("planar field of rotations: every rotation in the "
                                                          "plane through")


def test_delta_legs_constrain_couples_normal_to_their_axes_and_the_platform_translates() -> None:
    # Delta: each leg's joints turn about axes parallel to its base tangent (the parallelogram keeps the
    # platform's orientation): its constraints are the couples normal to that tangent, a planar pencil of
    # couples; the three legs' tangents differ, so together they hold every couple: 3T (Clavel).
    types = _types("delta")
    for i, t in enumerate(THETA):
        leg = types[("leg_constraints", f"leg{i + 1}")]
        assert leg.kind == "planar_pencil_infinite"
        assert _parallel(leg.normal, np.array([-math.sin(t), math.cos(t), 0.0]))
    assert types[("platform_constraints", "")].kind == "all_infinite_pitch"
    assert types[("platform_twists", "")].text == "all translations (every infinite-pitch twist)"


def test_spherical_3rrr_is_a_bundle_through_its_centre() -> None:
    types = _types("3-rrr-spherical")
    centre = types[("platform_twists", "")].point
    for key, kind in types.items():
        if key[0] in ("leg_constraints", "platform_constraints", "platform_twists"):
            assert kind.kind == "bundle" and np.allclose(kind.point, centre, atol=1e-9)
    assert types[("platform_twists", "")].text.startswith("bundle of rotations through")


def test_json_csv_and_text_carry_the_types() -> None:
    a = storm_core.analyze(storm_core.load("3-rps"))
    doc = json.loads(json.dumps(analysis_dict(a), allow_nan=False))
    by_name = {(s["name"], s["leg"]): s for s in doc["systems"]}
    pc = by_name[("platform_constraints", None)]["type"]
    assert pc["kind"] == "planar_field" and pc["order"] == 3 and pc["normal"] is not None
    assert pc["margin"]["tol"] == a.tol and pc["margin"]["slack"] <= a.tol
    assert by_name[("leg_actuation_wrenches", "leg1")]["type"] is None
    rows = list(csv.DictReader(io.StringIO(analysis_csv(a))))
    leg = [r for r in rows if (r["system"], r["leg"]) == ("leg_constraints", "leg2")]
    assert len(leg) == 1 and leg[0]["system_type"] == "line" and leg[0]["system_text"].startswith("a force")
    lines = system_type_lines(a)
    assert lines[0].startswith("screw systems by type")
    assert any(line.startswith("  platform freedoms: planar field of rotations") for line in lines)
    assert sum(line.startswith("  leg leg") for line in lines) == 3


def test_cli_text_and_json_name_the_systems() -> None:
    text = storm("analyze", "delta")
    assert text.returncode == 0, text.stderr
    assert "  platform constraints: all couples (every infinite-pitch wrench)" in text.stdout
    assert "  leg leg2 constraints: planar pencil of couples: every couple normal to" in text.stdout
    out = storm("analyze", "3-rrr-spherical", "--json")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    kinds = {s["type"]["kind"] for s in doc["systems"] if s["type"] and s["name"] != "leg_twists"}
    assert kinds == {"bundle"}


def test_demo_page_table_names_the_systems() -> None:
    from storm_sim.app._demo_page import _analysis_table

    a = storm_core.analyze(storm_core.load("3-rps"))
    html_text = _analysis_table("3-rps", a)
    assert "<th>screw systems by type (Table III)</th>" in html_text
    assert ("<li><b>platform constraints</b>: planar field of forces: every force in the plane through"
            in html_text)
    assert html_text.count("<li><b>leg leg") == 3


def test_types_are_decided_at_the_analysis_tolerance() -> None:
    a = storm_core.analyze(storm_core.load("3-rps"), tol=1e-6)
    kinds = [s.system_type for s in exported_systems(a) if s.system_type is not None]
    assert kinds and all(k.margin.tol == 1e-6 for k in kinds)
