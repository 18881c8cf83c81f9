"""Screw readouts of a simulated mechanism at any state (issue 4, "Readouts"), in the project's convention.

Twists ``[ω; v]`` with ``v`` the velocity of the body point at the world origin, wrenches ``[f; m]``
with ``m`` the moment about the origin (storm_core.screws._convention). :func:`read_state` gathers, for one
``MjData`` state of a :class:`storm_sim.SimMechanism`: the joint screws of every leg
(:meth:`SimMechanism.leg_screws`), the platform and end-body twists (:func:`storm_sim.body_twist`), and
per cable its *line* — the unit wrench it exerts on its link, read from MuJoCo's tendon path
(``data.wrap_xpos`` from ``model.ten_wrapadr`` / ``data.ten_wrapnum``: the last straight segment, from the
attachment toward the previous wrap point, the STORM cable wrench of Sec. III-D) — and its tension
(:meth:`SimMechanism.tensions`). Needs ``mj_forward`` (or ``mj_step``) to have filled ``data``.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from storm_sim.model._mjcf import SimMechanism
from storm_sim.readouts._readouts import body_twist

FloatArray = npt.NDArray[np.float64]


def tendon_path(model: mujoco.MjModel, data: mujoco.MjData, tendon: int | str) -> FloatArray:
    """``(k, 3)``: the wrap points of a spatial tendon at the current state (world), in path order."""
    if isinstance(tendon, str):
        tid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, tendon)
        if tid < 0:
            raise ValueError(f"tendon: no tendon named {tendon!r} in the model")
    else:
        tid = int(tendon)
        if not 0 <= tid < model.ntendon:
            raise ValueError(f"tendon: index {tendon} out of range (model has {model.ntendon} tendons)")
    adr, num = int(data.ten_wrapadr[tid]), int(data.ten_wrapnum[tid])
    points = np.asarray(data.wrap_xpos).reshape(-1, 3)  # 3 numbers per wrap point, stored contiguously
    out: FloatArray = np.array(points[adr:adr + num])
    return out


def cable_lines(sim: SimMechanism, data: mujoco.MjData) -> FloatArray:
    """``(n_cables, 6)``: the unit wrench of each cable on its link, ``[u; p × u]`` with ``p`` the tendon's
    last wrap point (the attachment site) and ``u`` the unit vector from it toward the point before (the
    anchor for a straight cable) — :func:`storm_core.cable_wrench` read from the simulated tendon."""
    out = np.zeros((len(sim.tendons), 6))
    for i, name in enumerate(sim.tendons):
        path = tendon_path(sim.model, data, name)
        p, before = path[-1], path[-2]
        d = before - p
        length = float(np.linalg.norm(d))
        if length == 0.0:
            raise ValueError(f"tendon {name!r}: zero-length last segment at this state")
        u = d / length
        out[i] = np.concatenate([u, np.cross(p, u)])
    return out


@dataclass(frozen=True)
class StateReadout:
    """Readouts at one simulated state: ``leg_screws`` (per leg ``(k_L, 6)``, the order of
    ``mechanism.leg_screws``), ``platform_twist (6,)``, ``end_twist (6,)`` (end of a carried chain; the
    platform's otherwise), ``cable_lines (m, 6)`` and ``tensions (m,)`` (N, positive when pulling)."""

    leg_screws: tuple[FloatArray, ...]
    platform_twist: FloatArray
    end_twist: FloatArray
    cable_lines: FloatArray
    tensions: FloatArray


def read_state(sim: SimMechanism, data: mujoco.MjData, hint: npt.ArrayLike | None = None) -> StateReadout:
    """Every readout of :class:`StateReadout` at the state of ``data`` (``hint``: coordinates near which
    spherical joints are decomposed, see :meth:`SimMechanism.leg_screws`)."""
    model = sim.model
    legs = tuple(np.asarray(x) for x in sim.leg_screws(data, hint))
    plat = body_twist(model, data, sim.platform).coords
    end = body_twist(model, data, sim.end_body).coords
    lines = cable_lines(sim, data) if sim.tendons else np.zeros((0, 6))
    return StateReadout(legs, np.asarray(plat), np.asarray(end), lines, sim.tensions(data))


__all__ = ["StateReadout", "cable_lines", "read_state", "tendon_path"]
