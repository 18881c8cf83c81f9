"""A mechanism is a frozen value: the library builds one parameter set once and the XML reader reads one
document once (the second call returns the same mechanism, with the analysis plans it caches); anything
else — other parameters, another file content, parameters that are not plain values — builds anew, and a
bad input raises every time."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from storm_core import analyze
from storm_core.io import load_mechanism_xml, mechanism_from_xml, mechanism_to_xml, save_mechanism
from storm_core.library import LIBRARY, load_mechanism


def test_the_same_parameters_give_the_same_mechanism_and_others_a_new_one() -> None:
    m = load_mechanism("3-rps")
    assert load_mechanism("3-rps") is m
    height = LIBRARY.get("3-rps").parameters["height"]
    other = load_mechanism("3-rps", height=height + 0.1)
    assert other is not m and load_mechanism("3-rps", height=height + 0.1) is other
    # the platform 0.1 higher: every platform joint's point moves by 0.1 in z
    moved = [b.point[2] - a.point[2] for a, b in zip(m.joints, other.joints, strict=True)]
    assert sorted(np.round(moved, 12).tolist()) == [0.0] * 6 + [0.1] * 3
    # 1 and 1.0 and True, 0.0 and -0.0 are told apart (a builder may treat them differently)
    assert load_mechanism("3-rps", height=1) is not load_mechanism("3-rps", height=1.0)


def test_parameters_that_are_not_plain_values_build_every_time() -> None:
    entry = LIBRARY.get("3-rps")
    name = next(k for k, v in entry.parameters.items() if isinstance(v, float))
    value = np.float64(entry.parameters[name])
    assert load_mechanism("3-rps", **{name: value}) is not load_mechanism("3-rps", **{name: value})


def test_an_unknown_parameter_raises_every_time() -> None:
    for _ in range(2):
        with pytest.raises(ValueError, match=r"mechanism '3-rps': unknown parameter\(s\) nope"):
            load_mechanism("3-rps", nope=1.0)


def test_a_kept_mechanism_analyzes_as_a_new_one() -> None:
    a = analyze(load_mechanism("3-rps"))
    b = analyze(load_mechanism("3-rps"))
    fresh = analyze(LIBRARY.get("3-rps").builder())
    assert (a.dof, a.motion_type) == (b.dof, b.motion_type) == (fresh.dof, fresh.motion_type) == (3, "1T2R")


def test_the_same_file_content_gives_the_same_mechanism(tmp_path: Path) -> None:
    path = save_mechanism(load_mechanism("delta"), tmp_path / "delta.xml")
    m = load_mechanism_xml(path)
    assert load_mechanism_xml(path) is m and load_mechanism_xml(str(path)) is m
    assert analyze(m).motion_type == "3T"
    # another content under the same name: read anew
    save_mechanism(load_mechanism("3-rps"), path)
    other = load_mechanism_xml(path)
    assert other is not m and other.n_joints == 9 and analyze(other).motion_type == "1T2R"
    text = mechanism_to_xml(load_mechanism("3-rps"))
    assert mechanism_from_xml(text) is mechanism_from_xml(text)
    # the same text under another name is another document (its messages name it)
    assert mechanism_from_xml(text, filename="a.xml") is not mechanism_from_xml(text, filename="b.xml")


def test_a_bad_file_raises_every_time(tmp_path: Path) -> None:
    path = tmp_path / "bad.xml"
    path.write_text('<mechanism version="1" topology="parallel"><leg name="a"/></mechanism>')
    for _ in range(2):
        with pytest.raises(ValueError, match=r"bad\.xml:1: <leg> #1 'a': a leg needs at least one <joint>"):
            load_mechanism_xml(path)


def test_a_file_read_in_pieces_is_read_whole(tmp_path: Path) -> None:
    """The reader reads a file's size and one byte more: a file of any size comes back whole."""
    from storm_core.io import read_bytes

    for size in (0, 1, 4095, 4096, 70_001):
        path = tmp_path / f"f{size}.xml"
        data = bytes(range(256)) * (size // 256) + bytes(size % 256)
        path.write_bytes(data)
        assert read_bytes(path, "mechanism XML") == (data, str(path))
