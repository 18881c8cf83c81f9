"""Compare generated text (XML, CSV, Markdown) up to the last bits of its numbers.

Generated files are written with the shortest exact form of each float (``repr``), so the same model
built on another CPU or under another OpenBLAS kernel can differ in the last digit (0.2113248654051869
vs 0.2113248654051868). :func:`text_difference` splits both texts into numbers and the text between
them, compares the text exactly and the numbers within ``rtol``/``atol``, and names the first real
difference, so a "regenerate" message appears only for a difference that means something.
"""

from __future__ import annotations

import math
import re

#: Stated tolerance of generated-file comparisons: relative 1e-9 (files carry coordinates in metres
#: and radians of order 1; a real change of a model moves a number by far more), absolute 1e-12.
RTOL = 1e-9
ATOL = 1e-12

_NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?|(?<![A-Za-z_])[-+]?(?:inf|nan)\b")


def _split(text: str) -> tuple[list[str], list[str]]:
    """The text between numbers and the numbers, in order (``len(between) == len(numbers) + 1``)."""
    between: list[str] = []
    numbers: list[str] = []
    start = 0
    for m in _NUMBER.finditer(text):
        between.append(text[start:m.start()])
        numbers.append(m.group())
        start = m.end()
    between.append(text[start:])
    return between, numbers


def _line_of(text: str, index: int) -> int:
    return text.count("\n", 0, index) + 1


def text_difference(expected: str, actual: str, *, rtol: float = RTOL, atol: float = ATOL) -> str | None:
    """``None`` when the texts agree (numbers within ``atol + rtol * |expected|``), else the first
    difference as one line: where it is and the two values."""
    be, ne = _split(expected)
    ba, na = _split(actual)
    if len(ne) != len(na):
        return f"different number count ({len(ne)} expected, {len(na)} found)"
    pos = 0
    for i, (te, ta) in enumerate(zip(be, ba, strict=True)):
        if te != ta:
            return f"line {_line_of(expected, pos)}: text {te.strip()[:60]!r} != {ta.strip()[:60]!r}"
        pos += len(te)
        if i < len(ne):
            x, y = float(ne[i]), float(na[i])
            same = (math.isnan(x) and math.isnan(y)) or x == y or abs(x - y) <= atol + rtol * abs(x)
            if not same:
                line = _line_of(expected, pos)
                return f"line {line}: number {ne[i]} != {na[i]} (rtol {rtol:g}, atol {atol:g})"
            pos += len(ne[i])
    return None


def assert_same_text(expected: str, actual: str, what: str, *,
                     rtol: float = RTOL, atol: float = ATOL) -> None:
    """Fail with ``what`` and the first real difference (see :func:`text_difference`)."""
    diff = text_difference(expected, actual, rtol=rtol, atol=atol)
    assert diff is None, f"{what}: {diff}"
