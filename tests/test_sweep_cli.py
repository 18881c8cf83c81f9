"""``storm sweep`` end to end: the table files, the plots and the page; bad arguments are one-line errors;
``--validate`` checks samples by simulation."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_helpers import assert_one_line_error, storm, storm_batch

DATA = Path(__file__).parent / "data"


def test_storm_sweep_writes_the_table_plots_and_page(tmp_path: Path) -> None:
    import pyarrow.parquet as pq

    out = tmp_path / "sw"
    r = storm("sweep", "3-upu", "--over", "platform_radius=0.10:0.30:5", "--over", "height=0.3:0.5:3",
              "--out", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    assert "sweep of 3-upu: 15 samples (grid) over platform_radius, height" in r.stdout
    # the three samples with equal radii are the constraint singularity (DOF 5, 3T2R)
    assert "motion types: 3T 12, 3T2R 3" in r.stdout
    assert "constraint singular: 3 (DOF != 3)" in r.stdout
    for name in ("samples.parquet", "samples.csv", "motion-map.png", "transmission-map.png", "margins.png",
                 "index.html"):
        assert (out / name).stat().st_size > 0, name
    t = pq.read_table(out / "samples.parquet")
    assert t.num_rows == 15 and t.column_names[:2] == ["platform_radius", "height"]
    assert (out / "motion-map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    page = (out / "index.html").read_text()
    assert "Sweep of 3-upu" in page and 'src="motion-map.png"' in page


def test_a_parametric_file_and_random_samples(tmp_path: Path) -> None:
    r = storm("sweep", str(DATA / "parametric-3-rps.xml"), "--over", "height=0.3:0.6", "--over",
              "leg1.P=-0.02:0.02", "--samples", "20", "--seed", "4", "--out", str(tmp_path / "o"), "--quiet")
    assert r.returncode == 0, r.stderr
    assert "20 samples (random (seed 4))" in r.stdout and "assembled: 20 of 20" in r.stdout


def test_bad_arguments_are_one_line_errors(tmp_path: Path) -> None:
    out = str(tmp_path / "o")
    (tmp_path / "file").write_text("x")
    cases = [
        (["3-rps", "--over", "height=0.1:0.5:3"], "outside the declared range [0.2, 0.8]"),
        (["3-rps", "--over", "hieght=0.3:0.5:3"], "hieght: not an actuated coordinate or design parameter"),
        (["3-rps", "--over", "height=0.3:0.5"], "a grid needs its number of points"),
        (["3-rps", "--over", "height=0.3:0.5:3", "--samples", "4"], "random samples take NAME=LOW:HIGH"),
        (["3-rps", "--over", "height=0.3:0.5:x"], "N must be a whole number"),
        (["3-rps", "--over", "height=0.3:0.5:3", "--workers", "0"], "--workers: expected at least 1"),
        (["3-rps", "--over", "height=0.3:0.5:3", "--dask", "nowhere"],
         "--dask: expected a scheduler address"),
        (["3-rps", "--over", "height=0.3:0.5:3", "--validate", "99"], "--validate: expected 0..32"),
        (["3-rps", "--over", "height=0.3:0.5:3", "--out", str(tmp_path / "file")], "is a file"),
        (["no-such-model", "--over", "height=0.3:0.5:3"], "no such file and no registered model"),
    ]
    results = storm_batch([["sweep", *argv, "--out", out, "--quiet"] if "--out" not in argv
                           else ["sweep", *argv, "--quiet"] for argv, _ in cases])
    for (_, needle), result in zip(cases, results, strict=True):
        assert_one_line_error(result, needle)


@pytest.mark.mujoco
@pytest.mark.slow
def test_validate_checks_samples_by_simulation(tmp_path: Path) -> None:
    r = storm("sweep", "3-upu", "--over", "platform_radius=0.20:0.30:2", "--validate", "2", "--out",
              str(tmp_path / "v"), "--quiet", env={"MUJOCO_GL": "egl"})
    assert r.returncode == 0, r.stderr
    # the constraint singular sample (equal radii) is picked first, as the one on that locus
    assert "(on the constraint singular locus): simulation" in r.stdout
    assert r.stdout.count("): simulation ") == 2
    assert "Samples checked by simulation" in (tmp_path / "v" / "index.html").read_text()
