"""Screw readouts from a simulated MuJoCo state, in the project's Plücker convention.

Convention (storm_core.screws._convention): twists ``[ω; v]`` with ``v`` the velocity of the body point
that is at the world origin; wrenches ``[f; m]`` with ``m`` the moment about the world origin.
These readouts need ``mj_forward`` (or ``mj_step``) to have filled ``data`` for the current state.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from storm_core import Screw, Twist

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class JointScrews:
    """Unit joint twists of one MuJoCo joint at the current state.

    ``twists`` has shape ``(dof, 6)``: one row per degree of freedom of the joint (1 for a
    hinge or slide, 3 for a ball — rotations about the world axes through the anchor — and 6
    for a free joint), in the order of the joint's ``qvel`` entries' *world* meaning.
    """

    name: str
    kind: str
    twists: FloatArray


_KINDS = {
    int(mujoco.mjtJoint.mjJNT_FREE): "free",
    int(mujoco.mjtJoint.mjJNT_BALL): "ball",
    int(mujoco.mjtJoint.mjJNT_SLIDE): "slide",
    int(mujoco.mjtJoint.mjJNT_HINGE): "hinge",
}


def joint_screws(model: mujoco.MjModel, data: mujoco.MjData, joint: int | str) -> JointScrews:
    """The twist system of one joint from ``data.xanchor`` and ``data.xaxis``."""
    jid = _joint_id(model, joint)
    kind = _KINDS[int(model.jnt_type[jid])]
    anchor = np.array(data.xanchor[jid])
    axis = np.array(data.xaxis[jid])
    if kind == "hinge":
        rows = Screw.revolute(anchor, axis).coords[None]
    elif kind == "slide":
        rows = Screw.prismatic(axis).coords[None]
    elif kind == "ball":
        rows = Screw.revolute(np.broadcast_to(anchor, (3, 3)), np.eye(3)).coords
    else:
        rows = np.vstack([Screw.revolute(np.broadcast_to(anchor, (3, 3)), np.eye(3)).coords,
                          Screw.prismatic(np.eye(3)).coords])
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, jid) or f"joint{jid}"
    return JointScrews(name, kind, np.array(rows))


def body_twist(model: mujoco.MjModel, data: mujoco.MjData, body: int | str) -> Twist:
    """The body's twist ``[ω; v_O]`` at the current state (``v_O``: velocity of the body point at
    the world origin), from the body Jacobian at the origin: ``ω = J_r q̇``, ``v_O = J_p(0) q̇``."""
    return Twist(body_twist_jacobian(model, data, body) @ data.qvel)


def body_twist_jacobian(model: mujoco.MjModel, data: mujoco.MjData, body: int | str) -> FloatArray:
    """``(6, nv)`` matrix mapping ``qvel`` to the body twist ``[ω; v_O]`` (see :func:`body_twist`)."""
    bid = _body_id(model, body)
    jacp = np.zeros((3, model.nv))
    jacr = np.zeros((3, model.nv))
    mujoco.mj_jac(model, data, jacp, jacr, np.zeros(3), bid)
    out: FloatArray = np.vstack([jacr, jacp])
    return out


def _joint_id(model: mujoco.MjModel, joint: int | str) -> int:
    if isinstance(joint, str):
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, joint)
        if jid < 0:
            raise ValueError(f"joint: no joint named {joint!r} in the model")
        return int(jid)
    if not 0 <= joint < model.njnt:
        raise ValueError(f"joint: index {joint} out of range (model has {model.njnt} joints)")
    return int(joint)


def _body_id(model: mujoco.MjModel, body: int | str) -> int:
    if isinstance(body, str):
        bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body)
        if bid < 0:
            raise ValueError(f"body: no body named {body!r} in the model")
        return int(bid)
    if not 0 <= body < model.nbody:
        raise ValueError(f"body: index {body} out of range (model has {model.nbody} bodies)")
    return int(body)
