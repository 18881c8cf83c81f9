"""The generated-file comparison (tests/text_compare.py): last-digit float noise passes, real changes fail."""

from __future__ import annotations

import re

import pytest
from text_compare import assert_same_text, text_difference


def test_a_last_digit_difference_is_not_a_difference() -> None:
    # the difference the Intel AVX-512 OpenBLAS kernel made in 3-upu.xml
    here, there = '<joint point="0.2113248654051869 0 -0"/>', '<joint point="0.2113248654051868 0 0"/>'
    assert text_difference(here, there) is None


@pytest.mark.parametrize(("expected", "actual", "fragment"), [
    ('<j point="0.21 0 0"/>', '<j point="0.2100001 0 0"/>', "number 0.21 != 0.2100001"),
    ('<j point="1 0 0"/>', '<j point="1 0"/>', "different number count"),
    ('<j kind="R"/>', '<j kind="P"/>', "text"),
    ("a\nb 1\nc 2", "a\nb 1\nc 3", "line 3"),
])
def test_a_real_difference_is_named(expected: str, actual: str, fragment: str) -> None:
    diff = text_difference(expected, actual)
    assert diff is not None and fragment in diff
    with pytest.raises(AssertionError, match=re.escape(fragment)):
        assert_same_text(expected, actual, "model.xml is out of date")


def test_a_library_file_with_its_numbers_nudged() -> None:
    """A whole generated library file: one ulp on every number passes, 1e-7 relative on one fails."""
    from storm_core.io import mechanism_to_xml
    from storm_core.library import LIBRARY

    text = mechanism_to_xml(LIBRARY["3-upu"].build())
    numbers = re.compile(r"\d+\.\d{6,}")
    nudged = numbers.sub(lambda m: repr(float(m.group()) * (1 + 2.3e-16)), text)
    assert nudged != text
    assert text_difference(text, nudged) is None
    first = numbers.search(text)
    assert first is not None
    changed = text[:first.start()] + repr(float(first.group()) * (1 + 1e-7)) + text[first.end():]
    assert text_difference(text, changed) is not None
