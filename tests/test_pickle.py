"""Values pickle (issue 12): every value type of storm_core survives ``pickle`` with its content.

Each object is rebuilt from its pickle and compared field by field (arrays exactly, shape and every
number): screws, screw systems, joints, mechanisms (legs, sub-loops, cables, couplings), analyses of one
configuration and of a batch, force closure. The rebuilt object works: it is analysed again and gives the
literature values (3-RPS: 3 DOF, 1T2R, Hunt 1983).
"""

from __future__ import annotations

import dataclasses
import math
import pickle
from typing import Any

import numpy as np
import pytest

import storm_core as sc


def _same(a: Any, b: Any, where: str = "value") -> None:
    """Assert ``a`` and ``b`` hold the same content (dataclass fields, sequences, mappings, arrays)."""
    assert type(a) is type(b), f"{where}: {type(a).__name__} != {type(b).__name__}"
    if isinstance(a, np.ndarray):
        assert a.shape == b.shape and a.dtype == b.dtype, where
        np.testing.assert_array_equal(a, b, err_msg=where)
    elif isinstance(a, float):
        assert a == b or (math.isnan(a) and math.isnan(b)), where
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _same(x, y, f"{where}[{i}]")
    elif isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for k in a:
            _same(a[k], b[k], f"{where}[{k!r}]")
    elif dataclasses.is_dataclass(a) and not isinstance(a, type):
        for f in dataclasses.fields(a):
            if f.compare:
                _same(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
    elif type(a).__eq__ is object.__eq__ and hasattr(a, "__dict__"):  # a plain object: its attributes
        _same(vars(a), vars(b), where)
    else:
        assert a == b, where


def _round_trip(value: Any) -> Any:
    return pickle.loads(pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL))


def _values() -> dict[str, Any]:
    rps = sc.library.load_mechanism("3-rps")
    delta = sc.library.load_mechanism("delta")  # legs with parallelogram sub-loops
    cables = sc.library.load_mechanism("cable-2r")
    z = np.array([0.0, 0.0, 1.0])
    return {
        "twist": sc.Screw.revolute([0.0, 1.0, 0.0], z),
        "wrench": sc.Screw.force([1.0, 0.0, 0.0], z),
        "screw batch": sc.Screw.from_plucker(np.arange(12.0).reshape(2, 6)),
        "screw system": sc.ScrewSystem.from_screws([sc.Screw.revolute([0, 0, 0], z), sc.Screw.prismatic(z)]),
        "joint": rps.joints[0],
        "3-rps": rps,
        "delta": delta,
        "cable-2r": cables,
        "coupled": rps.with_couplings([sc.Coupling.mimic(rps.coordinates[1].name, rps.coordinates[0].name)]),
        "analysis": sc.analyze(rps),
        "leg analysis": sc.analyze(delta).legs[0],
        "batch analysis": sc.analyze_batch(rps, np.zeros((4, rps.nq))),
        "force closure": sc.force_closure([[1.0, -1.0]]),
    }


@pytest.mark.parametrize("name", list(_values()))
def test_value_round_trips_through_pickle(name: str) -> None:
    value = _values()[name]
    back = _round_trip(value)
    _same(value, back, name)
    if isinstance(value, (sc.Screw, sc.Joint, sc.Mechanism, sc.ScrewSystem, sc.Analysis, sc.LegAnalysis)):
        assert back == value


def test_a_pickled_mechanism_analyses_as_before() -> None:
    back = _round_trip(sc.library.load_mechanism("3-rps"))
    a = sc.analyze(back)
    assert (a.dof, a.motion_type) == (3, "1T2R")  # Hunt 1983
