"""The argument checks and the counts shared by :func:`analyze` and :func:`analyze_batch`: method, tolerance,
space and configurations checked once; the CGK count (λ = 6 spatial, 3 planar or spherical); the motion type
``nTmR``; LAPACK failures as one-line errors naming the mechanism."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Literal

import numpy as np
import numpy.typing as npt

from storm_core._tolerances import CLOSURE_TOL as CLOSURE_TOL
from storm_core._validate import FloatArray, IntArray, as_float_array, check_coordinates
from storm_core.mechanism._mechanism import Mechanism
from storm_core.screws._rank import RankDecision, check_analysis_tolerance, check_geometry_scale

Method = Literal["svd", "cofactor", "exact"]
Space = Literal["spatial", "planar", "spherical"]
_LAMBDA = {"spatial": 6, "planar": 3, "spherical": 3}



def rotation_count(dof: npt.ArrayLike, rotations: npt.ArrayLike) -> IntArray:
    """``rotations`` within what a ``dof``-system of twists can have: the rank of its rotation parts is at
    most ``min(3, dof)`` and at least ``dof − 3`` (at most three independent translations).

    The count is a difference of two rank decisions (with and without the three couples); near a
    singularity the two can disagree by one, which would give a motion type such as "6T" or "-1R". The
    clamp keeps ``translations + rotations = dof`` with both in 0..3; such a configuration is flagged
    near-singular by its margins anyway."""
    d = np.asarray(dof, np.int64)
    out: IntArray = np.clip(np.asarray(rotations, np.int64), np.maximum(d - 3, 0), np.minimum(d, 3))
    return out


def motion_type(translations: int, rotations: int) -> str:
    """``"nTmR"`` with the zero part left out, ``"0"`` when rigid (preamble convention)."""
    parts = (f"{translations}T" if translations else "") + (f"{rotations}R" if rotations else "")
    return parts or "0"


def _check(mech: object, method: str, tol: float, space: str, allowed: tuple[str, ...]) -> float:
    if not isinstance(mech, Mechanism):
        raise ValueError(f"mechanism: expected a Mechanism, got {type(mech).__name__}")
    if method not in allowed:
        raise ValueError(f"method: must be one of {', '.join(allowed)}, got {method!r}")
    if space not in _LAMBDA:
        raise ValueError(f"space: must be one of {', '.join(_LAMBDA)}, got {space!r}")
    # the precision of the mechanism's data (an imported file's rounded numbers) floors the tolerance
    t = max(check_analysis_tolerance(tol), mech.precision)
    extent, distance = mech.program.size
    check_geometry_scale(extent, distance, t, f"mechanism {mech.name!r}" if mech.name else "mechanism")
    return t


def cgk_count(mech: Mechanism, space: str = "spatial") -> int:
    """Chebychev-Grübler-Kutzbach count ``λ (n_links − 1 − n_joints) + Σ f_i − c`` (λ = 6; 3 planar/spherical;
    ``c``: freedoms removed by the joint couplings)."""
    lam = _LAMBDA[space]
    return lam * (mech.n_links - 1 - mech.n_joints) + sum(j.dof for j in mech.joints) - mech.coupling_rank



def _decision(order: int, tol: float, kept: float, dropped: float, method: str) -> RankDecision:
    return RankDecision(int(order), tol, float(kept), float(dropped), 1.0, method)


def _q_batch(mech: Mechanism, q: npt.ArrayLike | None, name: str) -> FloatArray:
    if q is None:
        return np.zeros((1, mech.nq))
    arr = as_float_array(q, name)
    if arr.ndim == 1:
        arr = arr[None] if arr.size or not mech.nq else np.zeros((0, mech.nq))  # []: no configuration
    if arr.ndim != 2 or arr.shape[1] != mech.nq:
        raise ValueError(f"{name}: expected shape ({mech.nq},) or (N, {mech.nq}), got {arr.shape}")
    return check_coordinates(arr, name)  # angles (rad) and lengths: beyond 1e9 nothing is meaningful



@contextmanager
def _named_failures(mech: Mechanism) -> Iterator[None]:
    """A LAPACK / kernel failure ("SVD did not converge": non-finite or pathological numbers) as a one-line
    ``ValueError`` naming the mechanism."""
    try:
        yield
    except np.linalg.LinAlgError as exc:
        label = f"mechanism {mech.name!r}" if mech.name else "mechanism"
        raise ValueError(f"{label}: the screw systems cannot be decomposed ({exc}): its numbers are not "
                         "finite or out of range at this configuration") from None



def _refuse(mech: Mechanism, q: FloatArray, err: float) -> None:
    worst = max(mech.loop_gaps(q), key=lambda g: max(g.distance, g.angle), default=None)
    gap = f"; {worst}" if worst is not None else ""
    raise ValueError(f"q: the loops do not close (error {err:.3e}{gap}); solve them first with "
                     "mechanism.close(q) (storm analyze --close)")


def _cgk_cached(mech: Mechanism, space: str) -> int:
    """:func:`cgk_count`, remembered on the mechanism's program."""
    memo = mech.program.memo
    key = f"cgk:{space}"
    value = memo.get(key)
    if not isinstance(value, int):
        value = memo[key] = cgk_count(mech, space)
    return value


