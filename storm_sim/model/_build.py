"""``build_sim``: the MuJoCo model of a mechanism, built as one ``mujoco.MjSpec`` and compiled once.

The spec gets the body tree (:mod:`storm_sim.model._spec_bodies`), the loop closures
(:mod:`storm_sim.model._spec_equalities`), the actuators, cables and sensors
(:mod:`storm_sim.model._spec_actuators`); the compiled model gives the joint-space inertia the gains are
measured from (:mod:`storm_sim.model._gains`), which are then written into the spec and the model alike.
The model file is the spec's XML (:func:`storm_sim.model._xml_text.spec_xml`).
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import numpy.typing as npt

from storm_core import Mechanism
from storm_core.io import Dynamics, LinkVisuals, require_usable
from storm_sim.model._gains import _actuated_joint_names, _measure_gains, _per_mj_joint, _servo_ranges
from storm_sim.model._plan import _Plan, _scale
from storm_sim.model._settings import TIMESTEP, Actuator, FloatArray, IntArray, Spherical
from storm_sim.model._sim import SimMechanism, _jid
from storm_sim.model._spec_actuators import add_actuators, cable_names, tune
from storm_sim.model._spec_bodies import body_tree
from storm_sim.model._spec_equalities import equalities
from storm_sim.model._xml_text import spec_xml


def _checked(mechanism: Mechanism, q: npt.ArrayLike | None, actuator: str, timestep: float, spherical: str,
             visuals: LinkVisuals | None, dynamics: Dynamics | None) -> FloatArray:
    """The arguments checked (one-line errors naming the argument); the assembled configuration."""
    if not isinstance(mechanism, Mechanism):
        raise ValueError(f"mechanism: expected a storm_core Mechanism, got {type(mechanism).__name__}")
    if spherical not in ("ball", "hinges"):
        raise ValueError(f"spherical: must be 'ball' or 'hinges', got {spherical!r}")
    if actuator not in ("position", "motor"):
        raise ValueError(f"actuator: must be 'position' or 'motor', got {actuator!r}")
    if not (math.isfinite(timestep) and timestep > 0):
        raise ValueError(f"timestep: must be a positive number of seconds, got {timestep!r}")
    require_usable(visuals)  # a mesh that was not found, not readable or refused (storm_core.io)
    if dynamics is not None and not isinstance(dynamics, Dynamics):
        raise ValueError(f"dynamics: expected a storm_core Dynamics, got {type(dynamics).__name__}")
    if q is None:
        return np.zeros(mechanism.nq)
    res = mechanism.close(np.asarray(q, dtype=float))
    if not bool(res.converged):
        err = float(np.max(res.error))
        raise ValueError(f"q: the loops do not close from this configuration (error {err:.3e})")
    return np.array(res.q)


def _addresses(model: mujoco.MjModel, plan: _Plan) -> tuple[list[str], list[str], IntArray, IntArray]:
    """Per mechanism coordinate: the MuJoCo joint, its kind, its qpos and qvel addresses (SimMechanism)."""
    mech = plan.mech
    joints: list[str] = [""] * mech.nq
    kinds: list[str] = [""] * mech.nq
    qadr = np.full(mech.nq, -1, np.int64)
    vadr = np.full(mech.nq, -1, np.int64)
    for m in plan.maps:
        j = m.joint
        off = mech.index(j.name, 0)
        if m.kind in ("ball", "connect"):
            for f in range(3):
                kinds[off + f] = m.kind
                if m.kind == "ball":
                    jid = _jid(model, m.steps[0])
                    joints[off + f] = m.steps[0]
                    qadr[off + f] = model.jnt_qposadr[jid]
                    vadr[off + f] = model.jnt_dofadr[jid]
            continue
        idx, _ = j.elementary()
        for f, n in zip(idx, m.steps, strict=True):
            jid = _jid(model, n)
            joints[off + f] = n
            slide = int(model.jnt_type[jid]) == int(mujoco.mjtJoint.mjJNT_SLIDE)
            kinds[off + f] = "slide" if slide else "hinge"
            qadr[off + f] = model.jnt_qposadr[jid]
            vadr[off + f] = model.jnt_dofadr[jid]
    return joints, kinds, qadr, vadr


def build_sim(mechanism: Mechanism, q: npt.ArrayLike | None = None, *, actuator: Actuator = "position",
              timestep: float = TIMESTEP, spherical: Spherical = "ball", close_spherical: bool = True,
              visuals: LinkVisuals | None = None, mesh_dir: str | None = None,
              dynamics: Dynamics | None = None) -> SimMechanism:
    """The MuJoCo model of ``mechanism`` (see :mod:`storm_sim.model._mjcf`), assembled at ``q``.

    ``q (nq,)``: a start configuration, closed with ``mechanism.close(q)`` holding the actuated
    coordinates (default: the reference, closed by construction); it becomes the ``"assembled"``
    keyframe and the servo set points. ``actuator``: "position" servos (``kp`` for a 2 Hz natural
    frequency on the joint's own inertia, critically damped, range = the joint limits or a band
    around the assembled value) or "motor" (torque/force in ±kp·band). ``timestep``: seconds (the
    equality ``solref`` time constant is 2·timestep). ``spherical``: an S as a MuJoCo "ball" or as three
    "hinges" (an actuated S is always three hinges, one servo each). ``close_spherical``: close a leg
    that ends in an unactuated S with a connect (else the S and a weld). ``visuals``: meshes per link
    name (they replace the capsules, which stay as hidden inertia); ``mesh_dir``: the compiler
    ``meshdir`` (mesh files are then referred to by file name). ``dynamics``: the file's mass properties
    and joint damping (:mod:`storm_core.io._dynamics`, by mechanism link and joint name): a link with
    an inertia gets it instead of the capsules' (density :data:`DENSITY`), a joint with a damping gets
    it instead of the default one (inertia / :data:`DAMPING_TIME`), and its armature.
    """
    if not isinstance(mechanism, Mechanism):
        raise ValueError(f"mechanism: expected a storm_core Mechanism, got {type(mechanism).__name__}")
    if spherical not in ("ball", "hinges"):
        raise ValueError(f"spherical: must be 'ball' or 'hinges', got {spherical!r}")
    if actuator not in ("position", "motor"):
        raise ValueError(f"actuator: must be 'position' or 'motor', got {actuator!r}")
    if not (math.isfinite(timestep) and timestep > 0):
        raise ValueError(f"timestep: must be a positive number of seconds, got {timestep!r}")
    require_usable(visuals)  # a mesh that was not found, not readable or refused (storm_core.io._visuals)
    q0 = _checked(mechanism, q, actuator, timestep, spherical, visuals, dynamics)
    plan = _Plan(mechanism, close_spherical, spherical)
    spec = mujoco.MjSpec()
    armature = _per_mj_joint(plan, dynamics.armature) if dynamics is not None else {}
    body_tree(spec, plan, timestep, visuals, mesh_dir, dynamics, armature)
    equalities(spec, plan)
    servos, kinds = add_actuators(spec, plan, actuator)
    model = spec.compile()
    joints, jkinds, qadr, vadr = _addresses(model, plan)
    cables = tuple(cable_names(plan))
    sim = SimMechanism("", mechanism, q0, tuple(joints), tuple(jkinds), qadr, vadr, plan.platform,
                       plan.end_body, cables, tuple(kinds), tuple(f"{c}:tension" for c in cables),
                       tuple(c.name for c in plan.closures), tuple(plan.maps), tuple(plan.leg_maps))
    object.__setattr__(sim, "model", model)  # the compiled model (cached_property slot)
    qpos = sim.qpos(q0)
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)  # the gains: the joint-space inertia at the assembled pose
    gains = _measure_gains(model, data, _actuated_joint_names(plan))
    gains.ranges.update(_servo_ranges(plan, q0, _scale(plan)[1]))
    if dynamics is not None:
        gains.damping.update(_per_mj_joint(plan, dynamics.damping))
        gains.resisted.update(_per_mj_joint(plan, dynamics.damping))
    tune(spec, model, plan, servos, gains, actuator, q0, qpos)
    out = dataclasses.replace(sim, xml=spec_xml(spec), built_spec=spec)
    object.__setattr__(out, "model", model)
    return out
