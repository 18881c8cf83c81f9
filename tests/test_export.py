"""CSV and JSON export of an analysis (STORM Sec. II: "the computed results are exported as CSV files").

The CSV is read back with the csv module; counts and wrenches are derived by hand below.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

from storm_core import Joint, Mechanism, analyze
from storm_core.io import (
    CSV_COLUMNS,
    analysis_csv,
    analysis_dict,
    analysis_json,
    exported_systems,
    write_csv,
    write_json,
)

pytestmark = pytest.mark.numerics

Z = [0.0, 0.0, 1.0]
J1, J2 = np.array([0.0, 0, 0]), np.array([1.0, 2, 0])
J3, J4 = np.array([4.0, 2.5, 0]), np.array([3.5, 0.0, 0])


def four_bar() -> Mechanism:
    """The planar four-bar of Sec. III-A (Fig. 4): R joints about z at J1..J4, crank J1 actuated."""
    return Mechanism.loop([Joint.revolute(J1, Z, name="crank", actuated=True),
                           Joint.revolute(J2, Z, name="J2"), Joint.revolute(J3, Z, name="J3"),
                           Joint.revolute(J4, Z, name="J4")],
                          platform_link=2, name="four-bar")


def rows_of(text: str) -> list[dict[str, str]]:
    reader = csv.DictReader(io.StringIO(text))
    assert tuple(reader.fieldnames or ()) == CSV_COLUMNS
    return list(reader)


def test_csv_row_count_is_the_sum_of_the_system_orders() -> None:
    a = analyze(four_bar())
    rows = rows_of(analysis_csv(a))
    assert len(rows) == sum(s.order for s in exported_systems(a))
    # By hand: each leg is 2R (twist order 2, constraints 6 - 2 = 4); leg 1 has one actuated joint of two,
    # so its actuation wrenches (reciprocal to the one passive screw, 5, modulo the 4 constraints) number 1;
    # leg 2 has none. Platform: the two 4-systems span 5 constraints (planar: 2 couples + 3 forces), 1 twist;
    # with the crank locked the linkage is rigid (0 twists). 2+4+1 + 2+4+0 + 5 + 1 + 0 = 19.
    assert len(rows) == 19
    count: dict[tuple[str, str], int] = {}
    for r in rows:
        count[(r["system"], r["leg"])] = count.get((r["system"], r["leg"]), 0) + 1
    assert count == {("leg_twists", "leg1"): 2, ("leg_constraints", "leg1"): 4,
                     ("leg_actuation_wrenches", "leg1"): 1, ("leg_twists", "leg2"): 2,
                     ("leg_constraints", "leg2"): 4, ("platform_constraints", ""): 5,
                     ("platform_twists", ""): 1}
    # indices run 0.. within each block
    for (system, leg), n in count.items():
        assert [int(r["index"]) for r in rows if (r["system"], r["leg"]) == (system, leg)] == list(range(n))


def test_csv_has_the_force_through_both_joints_of_leg1() -> None:
    # A 2R leg with parallel axes is constrained by the force along the line through both joint centres
    # (a force meeting both axes is reciprocal to both: eq. 3 with the moment about each axis zero).
    # Leg 1 joins J1 = (0,0,0) and J2 = (1,2,0): direction ±(1,2,0)/√5, and since the line passes the
    # origin the wrench is [f; 0].
    rows = rows_of(analysis_csv(analyze(four_bar())))
    d = np.array([1.0, 2.0, 0.0]) / math.sqrt(5.0)
    hits = []
    for r in rows:
        if (r["system"], r["leg"], r["kind"]) != ("leg_constraints", "leg1", "force"):
            continue
        u = np.array([float(r[f"direction_{c}"]) for c in "xyz"])
        if abs(abs(float(u @ d)) - 1.0) < 1e-12:
            hits.append(r)
    assert len(hits) == 1
    r = hits[0]
    u = np.array([float(r[f"direction_{c}"]) for c in "xyz"])
    p = np.array([float(r[f"point_{c}"]) for c in "xyz"])
    coords = np.array([float(r[c]) for c in CSV_COLUMNS[4:10]])
    # the point lies on the line through J1 and J2 ...
    assert np.allclose(np.cross(p - J1, d), 0.0, atol=1e-12)
    assert np.allclose(np.cross(p - J2, d), 0.0, atol=1e-12)
    # ... and the coordinates are [u; p × u] = [±(1,2,0)/√5; 0]
    assert np.allclose(coords, np.concatenate([u, np.cross(p, u)]), atol=1e-12)
    assert np.allclose(np.abs(coords), [1 / math.sqrt(5), 2 / math.sqrt(5), 0, 0, 0, 0], atol=1e-12)
    assert float(r["pitch"]) == 0.0
    assert r["text"].startswith("force through (")


def test_csv_couples_have_no_point_and_infinite_pitch() -> None:
    # The reciprocal product of a couple [0; m] and a twist [ω; v] is m·ω (eq. 3); the leg's twists all have
    # ω along z, so the couples m ⊥ z (about x and y) constrain it.
    rows = rows_of(analysis_csv(analyze(four_bar())))
    couples = [r for r in rows
               if (r["system"], r["leg"], r["kind"]) == ("leg_constraints", "leg1", "couple")]
    assert len(couples) == 2
    for r in couples:
        assert (r["point_x"], r["point_y"], r["point_z"]) == ("", "", "")
        assert math.isinf(float(r["pitch"]))
        assert [float(r[c]) for c in ("s_x", "s_y", "s_z")] == [0.0, 0.0, 0.0]
        assert float(r["s0_z"]) == 0.0
    dirs = sorted(tuple(abs(float(r[f"s0_{c}"])) for c in "xyz") for r in couples)
    assert dirs == [(0.0, 1.0, 0.0), (1.0, 0.0, 0.0)]


def test_csv_numbers_read_back_exactly() -> None:
    a = analyze(four_bar())
    rows = rows_of(analysis_csv(a))
    expected = [d for s in exported_systems(a) for d in s.screws]
    assert len(rows) == len(expected)
    for r, d in zip(rows, expected, strict=True):
        assert np.array_equal([float(r[c]) for c in CSV_COLUMNS[4:10]], d.coords)
        assert r["kind"] == d.kind and r["text"] == d.text


def test_json_holds_the_whole_analysis() -> None:
    a = analyze(four_bar())

    def no_nan(name: str) -> float:
        raise AssertionError(f"non-standard JSON constant {name}")

    doc = json.loads(analysis_json(a), parse_constant=no_nan)
    assert doc["format"] == "storm-analysis" and doc["version"] == 1
    assert (doc["dof"], doc["motion_type"], doc["mobility"]) == (1, "1R", 1)
    # CGK by hand: 4 links (base, crank, coupler, rocker), 4 one-DOF joints: 6 (4 - 1 - 4) + 4 = -2 ≠ 1.
    assert doc["cgk"]["value"] == -2 and doc["cgk"]["disagrees"] is True and doc["cgk"]["lambda"] == 6
    # Redundant constraints: 4 + 4 leg constraints span 5 platform constraints: 3 redundant.
    assert doc["redundant_constraints"] == 3
    assert doc["mechanism"]["coordinates"] == ["crank", "J2", "J3", "J4"]
    assert doc["mechanism"]["actuated"] == ["crank"]
    systems = doc["systems"]
    assert sum(s["order"] for s in systems) == 19
    assert all(s["order"] == len(s["screws"]) and s["description"] for s in systems)
    by_name = {(s["name"], s["leg"]): s for s in systems}
    assert by_name[("platform_constraints", None)]["order"] == 5
    couple = next(x for x in by_name[("leg_constraints", "leg1")]["screws"] if x["kind"] == "couple")
    assert couple["point"] is None and couple["pitch"] is None
    margins = doc["rank_margins"]
    assert margins["platform_constraints"]["rank"] == 5
    assert margins["platform_constraints"]["smallest_kept"] > 1e3 * margins["platform_constraints"]["tol"]
    assert set(margins["legs"]) == {"leg1", "leg2"}
    assert doc == analysis_dict(a)


def test_json_of_3rps_has_one_constraint_force_per_leg() -> None:
    # 3-RPS (Hunt 1983): each R-P-S leg has 5 freedoms and one constraint, the force through the S centre
    # parallel to the R axis (it meets the S centre, so it is reciprocal to the three S rotations; it is
    # parallel to the R axis and normal to the P direction). Derived here from the model's own joints.
    from storm_core.library._library import load_mechanism

    mech = load_mechanism("3-rps")
    doc = analysis_dict(analyze(mech))
    assert (doc["dof"], doc["motion_type"]) == (3, "1T2R")
    for leg in mech.legs:
        r_joint, _, s_joint = leg.joints
        block = next(s for s in doc["systems"] if s["name"] == "leg_constraints" and s["leg"] == leg.name)
        (force,) = block["screws"]
        assert force["kind"] == "force"
        u = np.array(force["direction"])
        assert abs(abs(float(u @ r_joint.axes[0])) - 1.0) < 1e-9
        p = np.array(force["point"])
        assert np.allclose(np.cross(p - s_joint.point, u), 0.0, atol=1e-9)


def test_write_csv_and_json_files(tmp_path: Path) -> None:
    a = analyze(four_bar())
    c = write_csv(a, tmp_path / "four-bar.csv")
    j = write_json(a, tmp_path / "four-bar.json")
    assert c.read_text(encoding="utf-8") == analysis_csv(a)
    assert json.loads(j.read_text(encoding="utf-8")) == analysis_dict(a)


def test_hybrid_exports_end_effector_twists() -> None:
    from storm_core.library._library import load_mechanism

    a = analyze(load_mechanism("exechon"))
    names = [s.name for s in exported_systems(a)]
    assert "end_effector_twists" in names
    ee = next(s for s in exported_systems(a) if s.name == "end_effector_twists")
    assert ee.order == a.end_effector_dof


def test_export_rejects_what_is_not_an_analysis() -> None:
    with pytest.raises(ValueError, match="analysis: expected an Analysis"):
        analysis_csv(four_bar())  # type: ignore[arg-type]
