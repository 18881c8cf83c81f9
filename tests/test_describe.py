"""Readable bases of screw systems (storm_core.screws._describe): hand-checked cases and regressions."""

from __future__ import annotations

import numpy as np
import pytest

from storm_core import ScrewSystem
from storm_core.screws._describe import ScrewDescription, _num, describe_system

pytestmark = pytest.mark.numerics

REF = np.array([0.3, 0.2, 0.1])


def _rows(descriptions: tuple[ScrewDescription, ...]) -> np.ndarray:
    return np.array([d.coords for d in descriptions]).reshape(-1, 6)


@pytest.mark.parametrize("angle", np.linspace(0.05, 3.0, 25))
def test_a_pitched_wrench_beside_a_pencil_of_couples(angle: float) -> None:
    # couples about any two axes of the y-z plane, a wrench of pitch -1 along x, forces along y and z:
    # a 5-system. Hand values: the couples read as (0, 1, 0) and (0, 0, 1); the wrench keeps pitch -1, and
    # since the couples can move its axis anywhere in y and z, the axis passes through the reference point.
    # (Regression: the wrench's point came from a least-squares solve with a relative cutoff on a matrix of
    # rounding noise, 1e17 m away, and read as a third couple in the y-z plane: 4 independent screws.)
    c, s = np.cos(angle), np.sin(angle)
    rows = np.array([[0, 0, 0, 0, c, s], [0, 0, 0, 0, -s, c], [1, 0, 0, -1, 0.3, 0.2],
                     [0, 1, 0, -0.95, 0, 0.0111], [0, 0, 1, 0, -0.0111, 0]])
    d = describe_system(rows, "wrench", REF)
    assert [x.text for x in d[:2]] == ["couple about (0, 1, 0)", "couple about (0, 0, 1)"]
    assert d[2].text == "wrench of pitch -1 on the axis through (0.3, 0.2, 0.1) along (1, 0, 0)"
    assert [x.kind for x in d[3:]] == ["force", "force"]
    assert ScrewSystem(_rows(d), "wrench").same_as(ScrewSystem(rows, "wrench"))
    assert np.linalg.matrix_rank(_rows(d), 1e-9) == 5


def test_numbers_at_a_rounding_boundary_print_the_same_from_either_side() -> None:
    # 0.39375 and -1.0625 sit on a 4-digit boundary: a computation's rounding puts them a few ulps to
    # either side, and the text must not depend on which
    for x in (0.39375, -1.0625, 2.5e-5 * 1.00005):
        assert _num(x * (1 + 4e-16)) == _num(x * (1 - 4e-16)) == _num(x)
    assert _num(-0.0) == "0" and _num(1.0) == "1" and _num(0.70710678) == "0.7071"
