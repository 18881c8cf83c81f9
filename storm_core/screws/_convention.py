"""The one place where STORM-Sim states its screw convention.

A screw is a 6-vector ``[s; s0]`` of Plücker coordinates with

    s0 = r × s + h s                                  (STORM paper, eq. 1)

where ``s`` is the axis direction, ``r`` any point of the axis and ``h`` the pitch.
Twists are ``[ω; v]`` (angular velocity first, then the velocity of the point at the
origin), wrenches are ``[f; m]`` (force first, then the moment about the origin).
A screw of infinite pitch is written ``[0; s]`` (a pure translation, or a couple).

The reciprocal product (eq. 3) is the power of a wrench on a twist,

    a ∘ b = a[:3] · b[3:] + a[3:] · b[:3],

symmetric in its arguments. It equals ``a @ DELTA @ b`` with the elliptic polar
operator ``DELTA`` of eq. 6, which swaps the primary and the secondary part.

World frame in metres and radians. ``tests/test_convention.py`` pins all of this.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

#: The elliptic polar operator Δ of eq. 6: swaps the two 3-vector halves of a screw.
DELTA: npt.NDArray[np.float64] = np.block(
    [[np.zeros((3, 3)), np.eye(3)], [np.eye(3), np.zeros((3, 3))]]
)
DELTA.setflags(write=False)

#: Indices that swap the halves of a 6-vector (``x[..., SWAP] == x @ DELTA``).
SWAP: tuple[int, ...] = (3, 4, 5, 0, 1, 2)


def reciprocal_product_array(a: npt.ArrayLike, b: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """``a ∘ b = a[:3]·b[3:] + a[3:]·b[:3]`` (eq. 3) over the last axis, broadcasting."""
    aa = np.asarray(a, dtype=float)
    bb = np.asarray(b, dtype=float)
    out: npt.NDArray[np.float64] = np.einsum("...i,...i->...", aa[..., :3], bb[..., 3:]) + np.einsum(
        "...i,...i->...", aa[..., 3:], bb[..., :3]
    )
    return out


_C1 = np.array([1, 2, 0])
_C2 = np.array([2, 0, 1])


def cross(a: npt.NDArray[np.float64], b: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """``a × b`` over the last axis (3-vectors), broadcasting: the one cross product of the package."""
    out: npt.NDArray[np.float64] = a[..., _C1] * b[..., _C2] - a[..., _C2] * b[..., _C1]
    return out


#: ``a × b = vec(a bᵀ) @ CROSS9`` (``vec`` row-major): the Levi-Civita symbol ``ε_ijk`` at ``[3 j + k, i]``.
CROSS9: npt.NDArray[np.float64] = np.zeros((9, 3))
for _i, _j, _k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
    CROSS9[3 * _j + _k, _i], CROSS9[3 * _k + _j, _i] = 1.0, -1.0
CROSS9.setflags(write=False)
