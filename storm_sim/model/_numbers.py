"""Numbers as the model files write them: the shortest exact form (``repr``), or a stated number of
significant digits (gains, sizes, the camera), and the value a file with that text holds."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from storm_sim.model._settings import FloatArray


def _f(x: float, digits: int = 0) -> str:
    """A number for the XML: the shortest exact form (``repr``), or ``digits`` significant digits."""
    v = float(x)
    s = repr(v) if digits <= 0 else f"{round(v, 9):.{digits}g}"
    if s.endswith(".0"):
        s = s[:-2]
    return "0" if s in ("-0", "0", "-0.0") else s


def _v(v: npt.ArrayLike, digits: int = 0) -> str:
    return " ".join(_f(x, digits) for x in np.asarray(v, dtype=float).reshape(-1))


def rounded(x: float, digits: int) -> float:
    """``x`` at ``digits`` significant digits, as :func:`_f` writes it (the value the file holds)."""
    return float(_f(x, digits))


def rounded_all(v: npt.ArrayLike, digits: int) -> FloatArray:
    out: FloatArray = np.array([rounded(x, digits) for x in np.asarray(v, dtype=float).reshape(-1)])
    return out
