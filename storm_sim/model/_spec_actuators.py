"""Actuators, cables, sensors and the keyframe of a model, on its ``mujoco.MjSpec``.

Actuated coordinates get a position servo (or a motor) on their MuJoCo joint, in coordinate order; each
cable is a spatial tendon from its world anchor site to its link attachment site, pulled by a ``motor``
with ``gear = -1`` and ``ctrlrange = [0, T_max]`` (a positive command is a positive tension, the actuator
force shortens the tendon), read back by an ``actuatorfrc`` sensor ``<cable>:tension``.

The actuators are added before the one compile with placeholder gains (nothing in the compiled model's
inertia or constraints depends on them); :func:`tune` then writes the measured gains, the damping and
the assembled keyframe into the spec (for its file) and into the compiled model alike.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from storm_sim.model._gains import _Gains, _servo_gains
from storm_sim.model._numbers import rounded
from storm_sim.model._plan import _Plan
from storm_sim.model._settings import GAIN_DIGITS, KEYFRAME, Actuator, FloatArray


@dataclass(frozen=True)
class _Servo:
    """The actuator of coordinate ``coordinate`` on MuJoCo joint ``joint`` (named after it)."""

    coordinate: int
    joint: str


def _servos(plan: _Plan) -> list[_Servo]:
    """Actuated coordinates in coordinate order, each with its MuJoCo joint."""
    mech = plan.mech
    out: list[_Servo] = []
    for m in plan.maps:
        j = m.joint
        if not any(j.actuated):
            continue
        if m.kind in ("ball", "connect"):  # not reached: an actuated S is built as hinges
            raise ValueError(f"{j.label}: an actuated spherical joint needs hinges in the MuJoCo model")
        idx, _ = j.elementary()
        steps = zip(idx, m.steps, strict=True)
        out.extend(_Servo(mech.index(j.name, f), n) for f, n in steps if j.actuated[f])
    return sorted(out, key=lambda s: s.coordinate)


def cable_names(plan: _Plan) -> list[str]:
    return [c.name or f"cable{i + 1}" for i, c in enumerate(plan.mech.cables)]


def add_actuators(spec: mujoco.MjSpec, plan: _Plan,
                  actuator: Actuator) -> tuple[list[_Servo], dict[str, str]]:
    """Servos (placeholder gains), cable tendons with their motors and tension sensors, and the keyframe;
    the servos, and the kind of each actuator by name ("position", "motor" or "cable")."""
    servos = _servos(plan)
    kinds: dict[str, str] = {}
    for s in servos:
        act = spec.add_actuator(name=s.joint, target=s.joint, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        if actuator == "position":
            act.set_to_position(kp=1.0, kv=1.0)
            act.forcerange = [-1.0, 1.0]
        else:
            act.set_to_motor()
        act.ctrlrange = [-1.0, 1.0]
        kinds[s.joint] = actuator
    cables = cable_names(plan)
    for name in cables:
        tendon = spec.add_tendon(name=name, default=spec.find_default("cable"))
        tendon.wrap_site(f"{name}:anchor")
        tendon.wrap_site(f"{name}:attachment")
    for name in cables:
        spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_TENDON,
                          gear=[-1.0, 0, 0, 0, 0, 0], ctrlrange=[0.0, 1.0])
        kinds[name] = "cable"
    for name in cables:
        spec.add_sensor(name=f"{name}:tension", type=mujoco.mjtSensor.mjSENS_ACTUATORFRC,
                        objtype=mujoco.mjtObj.mjOBJ_ACTUATOR, objname=name)
    spec.add_key(name=KEYFRAME)
    return servos, kinds


def _set_actuator(spec: mujoco.MjSpec, model: mujoco.MjModel, name: str) -> None:
    """Copy the spec's actuator parameters into the compiled model (same order: the spec's)."""
    act = spec.actuator(name)
    i = int(model.actuator(name).id)
    model.actuator_gainprm[i] = act.gainprm
    model.actuator_biasprm[i] = act.biasprm
    model.actuator_ctrlrange[i] = act.ctrlrange
    model.actuator_forcerange[i] = act.forcerange


def _tune_servos(spec: mujoco.MjSpec, model: mujoco.MjModel, servos: list[_Servo], gains: _Gains,
                 actuator: Actuator, q0: FloatArray) -> list[float]:
    """Gains and ranges of the servos (4 significant digits; set points as assembled); their key ctrl."""
    timestep = float(model.opt.timestep)
    ctrl: list[float] = []
    for s in servos:
        act = spec.actuator(s.joint)
        lo, hi = gains.ranges[s.joint]
        kp, kv, fmax = _servo_gains(gains, s.joint, timestep)
        if actuator == "position":
            act.set_to_position(kp=rounded(kp, GAIN_DIGITS), kv=rounded(kv, GAIN_DIGITS))
            act.ctrlrange = [lo, hi]
            act.forcerange = [rounded(-fmax, GAIN_DIGITS), rounded(fmax, GAIN_DIGITS)]
            ctrl.append(float(q0[s.coordinate]))
        else:
            tau = max(kp * (hi - lo) / 2, 3.0 * gains.load[s.joint])
            act.ctrlrange = [rounded(-tau, GAIN_DIGITS), rounded(tau, GAIN_DIGITS)]
            ctrl.append(0.0)
        _set_actuator(spec, model, s.joint)
    return ctrl


def tune(spec: mujoco.MjSpec, model: mujoco.MjModel, plan: _Plan, servos: list[_Servo], gains: _Gains,
         actuator: Actuator, q0: FloatArray, qpos: FloatArray) -> None:
    """Write the joint damping, the servo gains, the cable tension limits and the assembled keyframe
    (``qpos``, the servo set points) into ``spec`` and the compiled ``model``."""
    # by name (``spec.joints`` costs the square of the joints in MuJoCo 4.0.1's bindings)
    for jid in range(model.njnt):
        joint = spec.joint(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, jid))
        value = rounded(gains.damping.get(joint.name, 0.0), GAIN_DIGITS)
        joint.damping = [value, 0.0, 0.0]  # the linear coefficient of the damping polynomial
        ndof = 3 if int(model.jnt_type[jid]) == int(mujoco.mjtJoint.mjJNT_BALL) else 1
        adr = int(model.jnt_dofadr[jid])
        model.dof_damping[adr:adr + ndof] = value
    ctrl = _tune_servos(spec, model, servos, gains, actuator, q0)
    for name in cable_names(plan):
        spec.actuator(name).ctrlrange = [0.0, rounded(gains.t_max, GAIN_DIGITS)]
        _set_actuator(spec, model, name)
        ctrl.append(0.0)
    key = spec.key(KEYFRAME)
    key.qpos = qpos
    model.key_qpos[0] = qpos
    if ctrl:
        key.ctrl = np.array(ctrl)
        model.key_ctrl[0] = ctrl
