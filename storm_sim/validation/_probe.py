"""Probes: the simulated freedoms of a :class:`storm_sim.SimMechanism` at recorded states.

:func:`probe` branches the recorded runs at the centre states of windows and pushes the passive
mechanism (actuators relaxed, :func:`relaxed_model`) along every scaled platform direction with computed
joint forces (:func:`probe_forces`); the responses span the directions the simulated model can move in.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt
from mujoco import rollout

from storm_core.tolerances import DEFAULT_RTOL
from storm_sim.model._mjcf import SimMechanism
from storm_sim.validation._motion import (
    _FULL,
    Excitation,
    Runs,
    Scale,
    _body,
    _cached,
    _free_basis,
    _instrument,
    _mobility,
    _set_gravity,
    _twists_from_sensors,
    mechanism_scale,
    scaled_jacobian,
)
from storm_sim.validation._windows import Samples

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

_QFRC = int(mujoco.mjtState.mjSTATE_QFRC_APPLIED)

#: The probes' kinematic whitening: a platform direction whose Jacobian singular value is below this
#: fraction of the largest is pushed as if it were that large (a singular pose would need unbounded joint
#: accelerations; a direction below ``1e-9`` of it is not pushed at all).
PROBE_CUTOFF = 1e-3


def relaxed_model(sim: SimMechanism) -> mujoco.MjModel:
    """The instrumented model (:func:`instrumented_model`) with every actuator relaxed (zero gain and
    bias: servos and cable motors apply no force), for probing the passive mechanism."""
    return _cached(sim, "relaxed", lambda: _relax(_instrument(sim)))


def _relax(model: mujoco.MjModel) -> mujoco.MjModel:
    model.actuator_gainprm[:] = 0.0
    model.actuator_biasprm[:] = 0.0
    return model


@dataclass(frozen=True)
class Probes:
    """Responses of the simulated mechanism to probe pushes at ``P`` recorded states.

    ``window (P,)``: the window (of :class:`Samples`) whose centre state was probed; ``responses (P, 6,
    6)``: scaled twist differences ``[L ω; v_c]`` after ``steps`` steps between the branch pushed along
    scaled platform direction ``b`` (:func:`probe_forces`) and the unpushed branch (actuators relaxed);
    ``free (P,)``: the number of platform directions the simulated model can move in at the state (loops
    free to first order, :data:`FREE_CUTOFF`); ``expected``: the response of a
    free direction, ``acceleration · L · steps · dt``.
    """

    window: IntArray
    responses: FloatArray
    free: IntArray
    steps: int
    expected: float


def probe(sim: SimMechanism, runs: Runs, samples: Samples, excitation: Excitation) -> Probes:
    """Branch the runs at the centre states of every ``probe_every / every``-th window: from each, seven
    branches of ``probe_steps`` steps with the actuators relaxed, one unpushed and six pushed by the
    computed joint forces of :func:`probe_forces` (platform accelerations ``acceleration · L`` along each
    scaled direction, whatever the masses and the damping) plus the isotropic wrench share ``load``;
    every branch also gets ``qfrc_bias − qfrc_passive`` of the state (gravity, Coriolis and damping
    compensated: the unpushed branch coasts); all branches in one ``mujoco.rollout``."""
    model = relaxed_model(sim)
    _set_gravity(model, sim, excitation.gravity)
    dt = runs.timestep
    n = int(excitation.probe_steps)
    stride = max(1, int(round(excitation.probe_every / excitation.every)))
    w = samples.twists.shape[1]
    centre = samples.start + w // 2
    chosen = np.arange(0, centre.size, stride, dtype=np.int64)
    chosen = chosen[centre[chosen] + n < runs.steps]
    scale = mechanism_scale(sim)
    bid = _body(model, sim.platform)
    a_ref = excitation.acceleration * scale.length
    data = mujoco.MjData(model)
    nstate = mujoco.mj_stateSize(model, _FULL)
    init = np.zeros((chosen.size, 7, nstate))
    ctl = np.zeros((chosen.size, 7, n + 1, model.nv))
    free = np.zeros(chosen.size, np.int64)
    rng = np.random.default_rng(7)
    for p, k in enumerate(chosen):
        r, step = int(samples.run[k]), int(centre[k])
        data.qpos[:] = runs.qpos[r, step]
        data.qvel[:] = runs.qvel[r, step]
        if not (np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))):
            continue
        mujoco.mj_forward(model, data)
        mujoco.mj_getState(model, data, init[p, 0], _FULL)
        init[p, 1:] = init[p, 0]
        forces, free[p] = probe_forces(model, data, scale, bid, a_ref, excitation.load, n,
                                       rng.standard_normal((6, 6)))
        ctl[p] = data.qfrc_bias - data.qfrc_passive
        ctl[p, 1:] += forces
    if chosen.size:
        branches = ctl.reshape(chosen.size * 7, n + 1, -1)
        _, sd = rollout.rollout(model, data, init.reshape(-1, nstate), branches, control_spec=_QFRC)
        tw, _ = _twists_from_sensors(sd[:, -1, model.nsensordata - 18:])
        t = scale.twists(tw).reshape(chosen.size, 7, 6)
        responses = t[:, 1:] - t[:, :1]
    else:
        responses = np.zeros((0, 6, 6))
    return Probes(chosen, responses, free, n, a_ref * n * dt)


def probe_forces(model: mujoco.MjModel, data: mujoco.MjData, scale: Scale, body: int, a_ref: float,
                 load: float, steps: int, noise: FloatArray) -> tuple[FloatArray, int]:
    """Joint forces ``(6, steps + 1, nv)`` that accelerate the platform by ``a_ref`` along each scaled
    direction (the rows of the identity) from the state ``data``, and the number of free directions.

    The joint acceleration of platform acceleration ``ξ`` is ``a = N A⁺ ξ`` (``A = S J N``, :func:`
    scaled_jacobian` on the free motions ``N``, :func:`_free_basis`; the gain limited to
    ``1 / (PROBE_CUTOFF σ_max)``); the computed force of step ``k`` is ``(M + D (k + 1) h) a``, which
    under MuJoCo's implicit damping (``(M + h D) v' = M v + h f``) gives the constant acceleration ``a``:
    the response after ``steps`` steps is ``a_ref · steps · h`` in every direction the simulated model
    can move in, light wrist or heavy damped shoulder alike. Plus an isotropic platform wrench, ``noise
    (6, 6)`` scaled to give the most mobile direction the RMS acceleration ``load · a_ref``."""
    sj = scaled_jacobian(model, data, scale, body)
    basis = _free_basis(model, data)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    forces = np.zeros((6, steps + 1, model.nv))
    a_mat = sj @ basis
    if a_mat.shape[1] == 0:
        return forces, 0
    u, sv, vt = np.linalg.svd(a_mat, full_matrices=False)
    top = float(sv[0]) if sv.size else 0.0
    keep = sv > DEFAULT_RTOL * max(top, 1e-300)
    if not keep.any():
        return forces, 0
    gain = 1.0 / np.maximum(sv[keep], PROBE_CUTOFF * top)
    acc = a_ref * basis @ ((vt[keep].T * gain) @ u[:, keep].T)  # (nv, 6): joint acceleration per direction
    damping = np.diag(_damping(model))
    h = float(model.opt.timestep)
    k = np.arange(1, steps + 2, dtype=float)
    # direction b, step k: M a_b + D a_b (k + 1) h
    forces[:] = (full @ acc).T[:, None, :] + h * k[None, :, None] * (damping @ acc).T[:, None, :]
    g_top = float(np.linalg.eigvalsh(_mobility(model, data, sj, basis, full))[-1])
    if g_top > 0:
        forces += (load * a_ref / g_top * noise @ sj)[:, None, :]
    return forces, int(np.sum(keep))


def _damping(model: mujoco.MjModel) -> FloatArray:
    """Per dof, the damping MuJoCo integrates implicitly: the joints' and the actuators' ``kv`` (relaxed
    actuators have none)."""
    out: FloatArray = np.array(model.dof_damping, dtype=float)
    return out


__all__ = ["PROBE_CUTOFF", "Probes", "probe", "probe_forces", "relaxed_model"]
