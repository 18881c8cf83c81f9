"""Numerically hostile input (issue 10): no silently wrong answer, no cryptic numpy error.

Each case states the hand-derived answer: a refusal with a one-line message naming what is wrong, or
the value a correct computation gives.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import storm_core as sc
from storm_core.analysis._common import _named_failures, rotation_count
from storm_core.screws._rank import ANALYSIS_RTOL_RANGE

Z = [0.0, 0.0, 1.0]
FOUR_BAR_XML = sc.io.mechanism_to_xml(sc.library.LIBRARY.build("four-bar"))


def one_line(exc: pytest.ExceptionInfo[ValueError], *needles: str) -> str:
    msg = str(exc.value)
    assert "\n" not in msg, msg
    for needle in needles:
        assert needle in msg, (needle, msg)
    return msg


# ---- the tolerance of an analysis and the motion type ----------------------------------------------
@pytest.mark.parametrize("tol", [1.0, 0.5, 0.011, 0.0, -1e-9, 1e-12, math.nan, math.inf])
def test_tolerance_outside_the_documented_range_is_refused(tol: float) -> None:
    m = sc.library.LIBRARY.build("3-rps")
    with pytest.raises(ValueError) as info:
        sc.analyze(m, tol=tol)
    assert one_line(info, "between 1e-09 and 1e-02").startswith("tol:")
    with pytest.raises(ValueError, match="^tol: must be between"):
        sc.analyze_batch(m, np.zeros((2, m.nq)), tol=tol)


def test_tolerance_range_ends_are_accepted_and_give_the_literature_answer() -> None:
    m = sc.library.LIBRARY.build("3-rps")  # Hunt's 3-RPS: 1T2R at its reference geometry (well-conditioned)
    for tol in ANALYSIS_RTOL_RANGE:
        a = sc.analyze(m, tol=tol)
        assert (a.dof, a.motion_type) == (3, "1T2R")


@pytest.mark.parametrize("name", sc.library_names())
@pytest.mark.parametrize("tol", [1e-9, 1e-6, 1e-3, 1e-2])
def test_motion_type_always_adds_up_to_the_dof(name: str, tol: float) -> None:
    a = sc.analyze(sc.library.LIBRARY.build(name), tol=tol)
    assert 0 <= a.translations <= 3 and 0 <= a.rotations <= 3
    assert a.translations + a.rotations == a.dof
    assert a.motion_type == sc.analysis.motion_type(a.translations, a.rotations)


@pytest.mark.parametrize(
    ("dof", "rotations", "want"),
    [(6, 0, 3), (6, 3, 3), (0, 2, 0), (2, -1, 0), (5, 1, 2), (4, 3, 3), (1, 1, 1), (3, 4, 3)],
)
def test_rotation_count_is_clamped_to_what_a_dof_system_can_hold(dof: int, rotations: int, want: int) -> None:
    # rank of the rotation parts of a dof-system: at most min(3, dof), at least dof - 3
    assert int(rotation_count(dof, rotations)) == want


# ---- analyze_batch on zero configurations ----------------------------------------------------------
@pytest.mark.parametrize("name", ["3-rps", "delta", "exechon", "four-bar"])
@pytest.mark.parametrize("method", ["cofactor", "svd"])
@pytest.mark.parametrize("empty", ["rows", "flat"])
def test_analyze_batch_of_no_configuration_is_empty(name: str, method: str, empty: str) -> None:
    m = sc.library.LIBRARY.build(name)
    qs = np.zeros((0, m.nq)) if empty == "rows" else []
    b = sc.analyze_batch(m, qs, method=method)  # type: ignore[arg-type]
    assert len(b) == 0
    assert b.dof.shape == b.mobility.shape == b.closure_error.shape == (0,)
    assert b.leg_orders.shape == (0, len(m.legs))
    assert b.motion_types == [] and b.motion_type_counts == {}
    assert b.constraint_singular.shape == (0,)


def test_analyze_batch_still_refuses_a_wrong_width() -> None:
    m = sc.library.LIBRARY.build("3-rps")
    with pytest.raises(ValueError, match=r"^qs: expected shape"):
        sc.analyze_batch(m, np.zeros((0, m.nq + 1)))


# ---- overflow and the range of coordinates ---------------------------------------------------------
@pytest.mark.parametrize(
    ("axis", "unit"),
    [
        ([1e200, 1e200, 0.0], [math.sqrt(0.5), math.sqrt(0.5), 0.0]),
        ([0.0, 0.0, 1e300], Z),
        ([1e-200, 0.0, 1e-200], [math.sqrt(0.5), 0.0, math.sqrt(0.5)]),
        ([0.0, -5e-320, 0.0], [0.0, -1.0, 0.0]),  # subnormal
    ],
)
def test_huge_and_tiny_axes_are_normalized_without_overflow(axis: list[float], unit: list[float]) -> None:
    j = sc.Joint.revolute([0.0, 0.0, 0.0], axis, name="j")
    np.testing.assert_allclose(j.axes[0], unit, rtol=0, atol=1e-15)


# the loader's own zero-length check of the axis warns (its norm overflows); the joint normalizes safely
@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
def test_a_four_bar_with_axes_of_1e200_is_still_a_one_dof_loop() -> None:
    xml = FOUR_BAR_XML.replace('axis="0.0 0.0 1.0"', 'axis="0.0 1e200 1e200"')
    a = sc.analyze(sc.io.mechanism_from_xml(xml))  # every axis (0, 1, 1)/√2: a planar four-bar, tilted
    assert (a.dof, a.motion_type) == (1, "1R")


@pytest.mark.parametrize("value", ["1e154", "-3e9", "1.5e300"])
def test_a_point_beyond_the_coordinate_range_is_refused_naming_the_file_and_joint(
    tmp_path: Path, value: str
) -> None:
    path = tmp_path / "far.xml"
    path.write_text(FOUR_BAR_XML.replace('point="0.4 0.0 0.0"', f'point="{value} 0.0 0.0"'), encoding="utf-8")
    with pytest.raises(ValueError) as info:
        sc.io.load_mechanism_xml(path)
    one_line(info, "far.xml", "rocker", "point", "outside the meaningful range", "1e+09")


def test_points_and_pitches_beyond_the_range_are_refused_by_the_constructors() -> None:
    with pytest.raises(ValueError) as info:
        sc.Joint.revolute([1e154, 0.0, 0.0], Z, name="far")
    assert one_line(info, "point", "1e+154").startswith("joint 'far' (R): point:")
    with pytest.raises(ValueError, match="^joint 'h' \\(H\\): pitch: .*outside"):
        sc.Joint.helical([0.0, 0.0, 0.0], Z, 1e12, name="h")
    with pytest.raises(ValueError, match="^cable 'c': anchor: coordinate"):
        sc.Cable([2e9, 0.0, 0.0], [0.0, 0.0, 0.0], 1, "c")
    # the range itself is fine: a revolute joint 1e9 from the origin is a joint
    assert sc.Joint.revolute([1e9, 0.0, 0.0], Z).point[0] == 1e9


def test_a_configuration_beyond_the_range_is_refused() -> None:
    m = sc.library.LIBRARY.build("6r-arm")  # an open chain: no closure error would catch it
    with pytest.raises(ValueError) as info:
        sc.analyze(m, np.full(m.nq, 1e300))
    assert one_line(info, "outside the meaningful range").startswith("q:")
    with pytest.raises(ValueError, match="^qs: coordinate"):
        sc.analyze_batch(m, np.full((3, m.nq), -1e200))


@pytest.mark.parametrize("entry", [1e300, 1e-300])
def test_screw_rows_whose_squares_overflow_are_refused_not_svd_errors(entry: float) -> None:
    rows = [[1.0, 0.0, 0.0, 0.0, 0.0, 0.0], [entry, 0.0, 0.0, 0.0, 0.0, entry]]
    with pytest.raises(ValueError) as info:
        sc.ScrewSystem(rows)
    assert one_line(info, "row 1", "scale the row").startswith("coords:")
    with pytest.raises(ValueError, match="^screws: row \\(0, 1\\)"):
        sc.screws.batch_reciprocal(np.array([rows]))
    # scaled to unit entries the same screw is the pitch-1 screw along x through the origin: a 2-system
    assert sc.ScrewSystem([[1.0, 0, 0, 0, 0, 0], [1.0, 0, 0, 0, 0, 1.0]]).order == 2


def test_a_lapack_failure_names_the_mechanism() -> None:
    m = sc.library.LIBRARY.build("delta")
    with pytest.raises(ValueError) as info, _named_failures(m):
        raise np.linalg.LinAlgError("SVD did not converge")
    assert one_line(info, "SVD did not converge").startswith("mechanism 'delta':")


# ---- near-singular geometry is reported, with the tolerance ----------------------------------------
def test_a_near_singular_leg_is_reported_with_the_tolerance() -> None:
    # three parallel R axes through (0, 0), (1e-7, 0), (0.5, 0.8): a planar 3R chain (2T1R), but two of
    # its twists differ by ~1e-7 of the chain's length, within a factor 1000 of tol = 1e-9 (kept, flagged)
    joints = [sc.Joint.revolute([x, y, 0.0], Z) for x, y in ((0.0, 0.0), (1e-7, 0.0), (0.5, 0.8))]
    a = sc.analyze(sc.Mechanism.serial(joints, name="close-pair"))
    assert (a.dof, a.motion_type) == (3, "2T1R")
    assert a.near_singular and a.legs[0].decision.near_singular
    assert 1e-9 < a.legs[0].decision.smallest_kept < 1e-6
    report = a.report()
    assert "NEAR-SINGULAR leg twist system: rank 3 (svd, tol 1.0e-09" in report
    far = sc.analyze(sc.Mechanism.serial([sc.Joint.revolute([x, y, 0.0], Z)
                                          for x, y in ((0.0, 0.0), (0.4, 0.0), (0.5, 0.8))]))
    assert far.dof == 3
    assert not far.near_singular and "NEAR-SINGULAR" not in far.report()


# ---- a negative seed names the seed (numpy said "expected non-negative integer") ---------------------
def test_a_negative_seed_is_refused_naming_the_seed() -> None:
    import mujoco

    from storm_sim.model import random_controls
    from storm_sim.validation import Excitation

    model = mujoco.MjModel.from_xml_string("<mujoco/>")
    with pytest.raises(ValueError, match="^seed: must be a non-negative integer"):
        random_controls(model, 10, np.zeros(0), seed=-1)
    assert random_controls(model, 10, np.zeros(0), seed=3).shape == (10, 0)
    with pytest.raises(ValueError, match="^seeds: must be non-negative integers, got -2"):
        Excitation(seeds=(0, -2))
