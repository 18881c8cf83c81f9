"""Sweeps in one process: grids and random samples over actuated coordinates and design parameters, the
per-sample analysis and transmission indices against hand-derived values, the table files."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import storm_core as sc
from storm_core.sweep import Axis, pair_index, sweep, transmission_indices

DATA = Path(__file__).parent / "data"


def test_pair_index_by_hand() -> None:
    # rotation about z through the origin; force at P = (d, 0, 0): P moves along y
    rot = np.array([[0, 0, 1, 0, 0, 0.0]] * 3)
    d = 0.2
    p = np.array([[d, 0, 0]] * 3)
    c = math.cos(math.pi / 4)
    forces = np.array([[0, 1, 0], [1, 0, 0], [c, c, 0]])  # along the velocity, across it, at 45°
    wrench = np.concatenate([forces, np.cross(p, forces)], axis=1)
    np.testing.assert_allclose(pair_index(rot, wrench, p), [1.0, 0.0, c], atol=1e-12)
    # a translation along x and a force at 60° to it: cos 60°
    tr = np.array([[0, 0, 0, 1, 0, 0.0]])
    f = np.array([[0.5, math.sqrt(3) / 2, 0]])
    force = np.concatenate([f, np.zeros((1, 3))], axis=1)
    np.testing.assert_allclose(pair_index(tr, force, np.zeros((1, 3))), [0.5], atol=1e-12)


def test_transmission_indices_of_the_3rps_and_3prs_at_home_by_hand() -> None:
    # 3-RPS: the transmission wrench is the force along the leg through S; the actuated P slides along the
    # leg, so the input index is 1. With legs 2 and 3 locked the platform turns about the line S2 S3
    # (both points fixed; S1 moves vertically, normal to its R axis): the output index is the cosine of
    # the angle between leg 1 and the vertical, h / sqrt(h^2 + (rb - rp)^2).
    m = sc.load("3-rps")
    iti, oti, lti = transmission_indices(m, np.zeros((1, m.nq)))
    expected = 0.40 / math.hypot(0.40, 0.30 - 0.15)
    np.testing.assert_allclose(iti, 1.0, atol=1e-9)
    np.testing.assert_allclose(oti, expected, atol=1e-9)
    np.testing.assert_allclose(lti, expected, atol=1e-9)
    # 3-PRS: vertical actuated slides, force along the leg from R (at slider_height) to S: the input index is
    # the cosine of the leg's angle to the vertical, (h - s) / sqrt((h - s)^2 + (rb - rp)^2)
    m = sc.load("3-prs")
    iti, _, _ = transmission_indices(m, np.zeros((1, m.nq)))
    np.testing.assert_allclose(iti, 0.35 / math.hypot(0.35, 0.15), atol=1e-9)
    # where they do not apply (a serial arm, a Delta with sub-loops): NaN
    for name in ("6r-arm", "delta"):
        m = sc.load(name)
        assert np.isnan(transmission_indices(m, np.zeros((1, m.nq)))[2]).all()


def test_a_grid_over_actuated_coordinates_closes_each_sample() -> None:
    r = sweep("3-rps", ["leg1.P=-0.04:0.04:3", "leg2.P=-0.02:0.02:2"])
    assert len(r) == 6
    np.testing.assert_allclose(r["leg1.P"], [-0.04, -0.04, 0.0, 0.0, 0.04, 0.04])
    assert r["assembled"].all()
    assert (r["dof"] == 3).all() and set(r["motion_type"]) == {"1T2R"}
    assert r.nominal_dof == 3 and not r["constraint_singular"].any() and not r["actuation_singular"].any()
    assert (r["actuation_rank"] == 3).all()
    assert (r["closure_error"] < 1e-9).all()
    # near home the platform transmits well: the indices stay in (0.5, 1]
    assert ((r["local_index"] > 0.5) & (r["local_index"] <= 1.0)).all()
    # the analysis at each closed sample is the analysis of the closed configuration
    m = sc.load("3-rps")
    q = m.configuration({"leg1.P": 0.04, "leg2.P": 0.02})
    b = sc.analyze_batch(m, m.close(q).q[None])
    assert int(b.dof[0]) == int(r["dof"][5])


def test_samples_that_do_not_assemble_are_reported_not_dropped() -> None:
    # leg 1 a metre longer than the others cannot reach the platform
    r = sweep("3-rps", ["leg1.P=0.0:1.0:2"])
    assert len(r) == 2
    assert list(r["assembled"]) == [True, False]
    assert r["dof"][1] == -1 and r["motion_type"][1] == "" and "does not assemble" in r["problem"][1]
    assert r["closure_error"][1] > 1e-3


def test_a_design_parameter_sweep_finds_the_3upu_constraint_singularity() -> None:
    # Zlatanov, Bonev & Gosselin 2002: equal radii (0.30) give vertical legs at the reference pose, whatever
    # the height, and DOF 5 (3T2R) instead of 3 (3T)
    r = sweep("3-upu", ["platform_radius=0.10:0.30:5", "height=0.3:0.5:2"])
    radii = r["platform_radius"]
    singular = np.isclose(radii, 0.30)
    assert singular.sum() == 2
    assert (r["dof"][singular] == 5).all() and set(r["motion_type"][singular]) == {"3T2R"}
    assert (r["dof"][~singular] == 3).all() and set(r["motion_type"][~singular]) == {"3T"}
    assert list(r["constraint_singular"]) == list(singular)


def test_random_samples_are_seeded_and_within_range() -> None:
    a = sweep("3-rps", ["leg1.P=-0.03:0.03", "height=0.3:0.5"], samples=7, seed=3)
    b = sweep("3-rps", ["leg1.P=-0.03:0.03", "height=0.3:0.5"], samples=7, seed=3)
    assert len(a) == 7 and a.sampling == "random (seed 3)"
    np.testing.assert_array_equal(a["height"], b["height"])
    assert ((a["height"] >= 0.3) & (a["height"] <= 0.5)).all()
    np.testing.assert_array_equal(a["local_index"], b["local_index"])


def test_a_parametric_file_is_swept_like_the_library_model() -> None:
    f = sweep(DATA / "parametric-3-rps.xml", ["height=0.3:0.6:4", "leg1.P=-0.02:0.02:2"])
    g = sweep("3-rps", ["height=0.3:0.6:4", "leg1.P=-0.02:0.02:2"])
    np.testing.assert_array_equal(f["dof"], g["dof"])
    np.testing.assert_allclose(f["local_index"], g["local_index"], atol=1e-9)


@pytest.mark.parametrize(("over", "kwargs", "message"), [
    (["height=0.1:0.5:3"], {}, r"outside the declared range \[0.2, 0.8\] of design parameter 'height'"),
    (["nosuch=0:1:2"], {}, r"nosuch: not an actuated coordinate or design parameter of '3-rps'"),
    (["leg1.R=0:1:2"], {}, r"leg1.R: not an actuated coordinate"),
    (["leg1.P=0:1"], {}, r"a grid needs its number of points"),
    (["leg1.P=0:1:3"], {"samples": 5}, r"random samples take NAME=LOW:HIGH"),
    (["leg1.P=1:0:3"], {}, r"expected finite LOW <= HIGH"),
    (["leg1.P"], {}, r"expected NAME=LOW:HIGH:N"),
    (["leg1.P=0:1:2", "leg1.P=0:1:2"], {}, r"given twice"),
    ([], {}, r"at least one"),
])
def test_bad_sweeps_are_one_line_errors(over: list[str], kwargs: dict[str, int], message: str) -> None:
    with pytest.raises(ValueError, match=message) as info:
        sweep("3-rps", over, **kwargs)  # type: ignore[arg-type]
    assert "\n" not in str(info.value)


def test_the_table_round_trips_through_parquet_and_csv(tmp_path: Path) -> None:
    import pyarrow.csv as pc
    import pyarrow.parquet as pq

    r = sweep("3-rps", [Axis("leg1.P", 0.0, 1.0, 2), Axis("leg2.P", -0.01, 0.01, 2)])
    t = pq.read_table(r.write_parquet(tmp_path / "s.parquet"))
    assert t.num_rows == 4 and t.column_names[:2] == ["leg1.P", "leg2.P"]
    assert t.schema.metadata[b"model"] == b"3-rps"
    np.testing.assert_array_equal(t.column("dof").to_numpy(), r["dof"])
    assert t.column("problem").to_pylist() == list(r["problem"])
    c = pc.read_csv(r.write_csv(tmp_path / "s.csv"))
    assert c.num_rows == 4 and "local_index" in c.column_names
    assert "assembled: 2 of 4" in r.summary()


def test_without_the_transmission_indices_the_rest_is_the_same() -> None:
    over = ["leg1.P=-0.02:0.02:3", "leg2.P=0.0:0.01:2"]
    a, b = sweep("3-rps", over, transmission=False), sweep("3-rps", over)
    assert np.isnan(a["local_index"]).all() and np.isfinite(b["local_index"]).all()
    for name in ("dof", "smallest_kept", "closure_error", "actuation_rank"):
        np.testing.assert_array_equal(a[name], b[name])


def test_a_design_that_cannot_be_built_is_reported_per_sample() -> None:
    # four-bar with the crank at 1 rad: ground 0.25 / coupler 0.5 and ground 0.6 / coupler 0.2 leave the
    # coupler and rocker (0.28) unable to span B-D; every other design is the 1R four-bar (Fig. 4)
    r = sweep("four-bar", ["ground=0.25:0.6:3", "coupler=0.2:0.5:3"])
    bad = ~r["assembled"]
    assert list(np.flatnonzero(bad)) == [2, 6]
    assert all("design cannot be built" in p and "links cannot close" in p for p in r["problem"][bad])
    assert set(r["motion_type"][~bad]) == {"1R"} and (r["dof"][bad] == -1).all()
