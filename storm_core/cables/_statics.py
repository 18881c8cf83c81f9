"""Cable statics: cable wrenches, the structure matrix, the joint torques that balance an external wrench.

The conventions of the whole package are stated once in :mod:`storm_core.cables` (links numbered from
the base, link ``0``; joint ``j`` moves link ``j``); the paper's section III-D and Mustafa & Agrawal,
IEEE T-RO 28(1), 2012.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from storm_core._tolerances import CABLE_ZERO_LENGTH
from storm_core._validate import FloatArray, IntArray, as_float_array, as_vector3
from storm_core.screws._convention import reciprocal_product_array
from storm_core.screws._screw import Screw, Wrench


def cable_wrench(anchor: npt.ArrayLike, attachment: npt.ArrayLike) -> Wrench:
    """Unit wrench of a cable under unit tension on the link it pulls (zero pitch).

    ``[u; p × u]`` with ``p`` the attachment point and ``u = (anchor − p)/|anchor − p|``: a pure
    force along the cable toward the anchor, through the attachment point (eq. 1 with ``h = 0``).
    Shapes ``anchor (..., 3)``, ``attachment (..., 3)`` (broadcasting) → ``Wrench (..., 6)``.
    """
    a = as_vector3(anchor, "anchor")
    p = as_vector3(attachment, "attachment")
    a, p = np.broadcast_arrays(a, p)
    d = a - p
    length = np.linalg.norm(d, axis=-1)
    size = np.maximum(1.0, np.maximum(np.linalg.norm(a, axis=-1), np.linalg.norm(p, axis=-1)))
    short = length <= CABLE_ZERO_LENGTH * size
    if np.any(short):
        where = "" if short.ndim == 0 else f" at index {tuple(int(i) for i in np.argwhere(short)[0])}"
        raise ValueError(f"anchor: zero-length cable{where} (the anchor coincides with the attachment point)")
    u = d / length[..., None]
    return Wrench(np.concatenate([u, np.cross(p, u)], axis=-1))


def screw_rows(value: Screw | npt.ArrayLike, name: str) -> FloatArray:
    """Plücker rows ``(..., 6)`` of a screw or an array (finite)."""
    if isinstance(value, Screw):
        return value.coords
    return as_float_array(value, name, last_dim=6)


def _link_indices(value: npt.ArrayLike, name: str, m: int, low: int, high: int) -> IntArray:
    """Integer indices ``(m,)`` in ``[low, high]``."""
    arr = np.asarray(value)
    if arr.ndim == 0:
        arr = np.full(m, arr)
    if arr.shape != (m,):
        raise ValueError(f"{name}: expected one link index per cable, shape ({m},), got {arr.shape}")
    if arr.size and not (np.issubdtype(arr.dtype, np.integer) or np.all(np.mod(arr, 1) == 0)):
        raise ValueError(f"{name}: link indices must be integers, got {arr.tolist()}")
    out = arr.astype(np.int64)
    bad = (out < low) | (out > high)
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{name}: cable {i} has link index {int(out[i])}, outside [{low}, {high}]")
    return out


def acting_joints(n: int, links: IntArray, anchor_links: IntArray) -> npt.NDArray[np.bool_]:
    """``(n, m)``: whether cable ``i`` acts across joint ``j`` (row ``j − 1``): ``anchor_links[i] < j ≤
    links[i]``. A cable between two links pulls the anchor link back with ``−w``, which cancels its
    action on the joints up to the anchor link."""
    joints = np.arange(1, n + 1)[:, None]
    out: npt.NDArray[np.bool_] = (joints > anchor_links[None, :]) & (joints <= links[None, :])
    return out


def structure_matrix(
    joint_twists: Screw | npt.ArrayLike,
    cable_wrenches: Screw | npt.ArrayLike,
    links: npt.ArrayLike,
    anchor_links: npt.ArrayLike | None = None,
) -> FloatArray:
    """Structure matrix ``A (..., n, m)`` of a cable-driven serial chain: ``τ = A t``.

    ``A[j − 1, i] = $_j ∘ w_i`` (eq. 3) when cable ``i`` acts across joint ``j``, that is
    ``anchor_links[i] < j ≤ links[i]``, else 0. ``τ`` is the torque the cables apply about each
    joint (the generalized force on the joint's unit twist) under tensions ``t ≥ 0``.

    ``joint_twists (..., n, 6)``: unit joint twists from the base (joint 1 first), world frame;
    ``cable_wrenches (..., m, 6)``: unit cable wrenches on the links they pull (:func:`cable_wrench`; a
    single joint or cable may be given as ``(6,)``); ``links (m,)``: the link each cable is attached to
    (``1..n``); ``anchor_links (m,)``: the link holding each cable's anchor, ``0`` (the base, the
    default) up to ``links[i] − 1`` (Mustafa & Agrawal 2012). Batch shapes of the twists and wrenches
    broadcast.
    """
    tw = screw_rows(joint_twists, "joint_twists")
    wr = screw_rows(cable_wrenches, "cable_wrenches")
    tw, wr = (x[None] if x.ndim == 1 else x for x in (tw, wr))  # one joint / one cable
    if tw.ndim < 2 or tw.shape[-2] == 0:
        raise ValueError(f"joint_twists: expected shape (..., n, 6) with n >= 1, got {tw.shape}")
    if wr.ndim < 2 or wr.shape[-2] == 0:
        raise ValueError(f"cable_wrenches: expected shape (..., m, 6) with m >= 1, got {wr.shape}")
    n, m = tw.shape[-2], wr.shape[-2]
    try:
        np.broadcast_shapes(tw.shape[:-2], wr.shape[:-2])
    except ValueError:
        raise ValueError(
            f"cable_wrenches: batch shape {wr.shape[:-2]} does not broadcast with "
            f"joint_twists {tw.shape[:-2]}"
        ) from None
    last = _link_indices(links, "links", m, 1, n)
    first = _link_indices(0 if anchor_links is None else anchor_links, "anchor_links", m, 0, n - 1)
    same = first >= last
    if np.any(same):
        i = int(np.flatnonzero(same)[0])
        raise ValueError(
            f"anchor_links: cable {i} is anchored on link {int(first[i])}, not before its attachment link "
            f"{int(last[i])}"
        )
    prod = reciprocal_product_array(tw[..., :, None, :], wr[..., None, :, :])  # (..., n, m)
    out: FloatArray = np.where(acting_joints(n, last, first), prod, 0.0)
    return out


def torques_for_wrench(
    joint_twists: Screw | npt.ArrayLike, wrench: Screw | npt.ArrayLike, link: npt.ArrayLike
) -> FloatArray:
    """Joint torques ``(..., n)`` holding an external ``wrench`` on link ``link`` in static equilibrium.

    ``τ_j = −($_j ∘ w)`` for the joints ``j ≤ link`` that move the link, 0 beyond: the torque the
    actuators or cables must supply to balance ``w``, the wrench the environment applies to the link.
    For a force ``F`` at a point this is ``τ = −Jᵀ F`` with ``J`` the point's (linear-velocity) Jacobian.
    ``joint_twists (..., n, 6)``, ``wrench (..., 6)``, ``link`` an int or ``(...)`` ints in ``1..n``.
    """
    tw = screw_rows(joint_twists, "joint_twists")
    w = screw_rows(wrench, "wrench")
    if tw.ndim < 2 or tw.shape[-2] == 0:
        raise ValueError(f"joint_twists: expected shape (..., n, 6) with n >= 1, got {tw.shape}")
    n = tw.shape[-2]
    idx = np.asarray(link)
    if idx.size and not (np.issubdtype(idx.dtype, np.integer) or np.all(np.mod(idx, 1) == 0)):
        raise ValueError(f"link: must be an integer link index, got {link!r}")
    idx = idx.astype(np.int64)
    if np.any((idx < 1) | (idx > n)):
        raise ValueError(f"link: {idx.tolist()} outside [1, {n}]")
    try:
        prod = reciprocal_product_array(tw, w[..., None, :])  # (..., n)
        mask = np.arange(1, n + 1) <= idx[..., None]
        out: FloatArray = np.where(mask, -prod, 0.0)
    except ValueError:
        raise ValueError(
            f"wrench: batch shape {w.shape[:-1]} does not broadcast with joint_twists {tw.shape[:-2]} "
            f"and link {idx.shape}"
        ) from None
    return out


__all__ = ["cable_wrench", "structure_matrix", "torques_for_wrench"]
