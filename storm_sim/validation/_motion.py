"""Simulated runs of a :class:`storm_sim.SimMechanism`, the platform readouts along them, and probes.

One run: start at rest in the assembled keyframe, drive the actuators with random set points
(:func:`storm_sim.model._mjcf.random_controls`, cable motors at a fraction of their range) and push the
platform with a random wrench through ``data.xfrc_applied`` (white noise at knots every
``wrench_hold`` seconds, linearly interpolated: ramps, not jumps, which would ring the soft loop
constraints). The controls are open loop, stepped by ``mujoco.rollout`` on the model instrumented with
frame sensors on the platform (:func:`instrumented_model`; sensors change nothing in the dynamics), in
stretches of ``rewhiten`` seconds for all seeds at once; no Python runs per step. Windows of the runs are
then read (:func:`storm_sim.validation._windows.sample_windows`): the platform twist from the sensors, and
at the window's centre the mechanism coordinates (:class:`storm_sim.validation._windows.CoordinateReader`)
and the loop-closure gaps (``mj_kinematics``).

The random wrench is *whitened* by the platform's constrained mobility at the state reached at the start
of each stretch: with ``M`` the joint-space inertia, ``N`` the null space of the loop-closing equality
Jacobian (free to first order: :data:`FREE_CUTOFF`) and ``J`` the platform Jacobian (in scaled units, see
:class:`Scale`), ``G = J N (Nᵀ M N)⁻¹ Nᵀ Jᵀ`` maps a wrench to the platform's acceleration
(:func:`mobility_matrix`); a wrench ``G⁺ ξ`` with ``ξ`` white accelerates the platform about equally in
every direction the *simulated* model lets it move (light wrists and heavy arms alike; the gain is
limited near singularities, :data:`RUN_WHITEN`). A share ``load`` of plain isotropic wrench loads the
constraints too. An open chain without cables gets position servos on its unactuated joints
(:func:`excitation_servos`), which hold it up against gravity and move it between random set points.
:func:`storm_sim.validation._probe.probe` branches the runs to measure the simulated freedoms at a state,
with computed joint forces (:func:`storm_sim.validation._probe.probe_forces`). Nothing here uses the
storm_core analysis: the excitation depends on the MuJoCo model only.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt
from mujoco import rollout

from storm_core.tolerances import DEFAULT_RTOL
from storm_sim.model._gains import _equality_jacobian, _measure_gains, servo_attributes
from storm_sim.model._gaps import warning_counts
from storm_sim.model._rollout import random_controls
from storm_sim.model._sim import SimMechanism

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

_CTRL_XFRC = int(mujoco.mjtState.mjSTATE_CTRL) | int(mujoco.mjtState.mjSTATE_XFRC_APPLIED)
_FULL = int(mujoco.mjtState.mjSTATE_FULLPHYSICS)

#: A motion counts as free (first order) when it violates the loop-closing equalities by less than this
#: fraction of the stiffest constraint direction (singular values of the equality Jacobian). The
#: simulated states close only to the solver's tolerance, so an exact free direction shows up at about
#: 1e-7 here, while the soft constraints resist a violation this small only weakly over a probe.
FREE_CUTOFF = 1e-3
#: Whitening limits: a direction less mobile than this fraction of the most mobile one is pushed as if it
#: were that mobile (full whitening near a singularity would need unbounded joint accelerations); one
#: below ``1e-9`` of it is not pushed at all. The runs only need to move (a mild limit keeps light
#: links from spinning up); the short probes must reach every free direction.
RUN_WHITEN = 1e-2
#: Half-width of the set points of the servos the excitation adds on an open chain's unactuated joints
#: (:func:`excitation_servos`): radians, and lengths as a fraction of the model size.
FREE_SERVO_BAND = 1.0


@dataclass(frozen=True)
class Scale:
    """A centre ``(3,)`` and a length ``L`` (m) that make twists and wrenches unit-consistent.

    A twist ``[ω; v]`` (``v``: velocity of the point at the world origin) becomes ``[L ω; v_c]`` with
    ``v_c = v + ω × c`` the velocity of the point at the centre; a wrench ``[f; m]`` becomes
    ``[m_c / L; f]`` with ``m_c = m − c × f`` the moment about the centre. Both are then in one unit
    (m/s, N), do not depend on where the world origin is, and their dot product is the power
    ``w ∘ t`` (eq. 3).
    """

    centre: FloatArray
    length: float

    @classmethod
    def of_points(cls, points: npt.ArrayLike) -> Scale:
        """The centroid of ``points (k, 3)`` and their RMS distance from it (at least 1 mm)."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        c = p.mean(axis=0) if p.size else np.zeros(3)
        rms = float(np.sqrt(np.mean(np.sum((p - c) ** 2, axis=1)))) if p.size else 1.0
        return cls(c, max(rms, 1e-3))

    def twists(self, t: npt.ArrayLike) -> FloatArray:
        """Scaled twists ``(..., 6)``: ``[L ω; v + ω × c]``."""
        a = np.asarray(t, dtype=float)
        w, v = a[..., :3], a[..., 3:]
        out: FloatArray = np.concatenate([self.length * w, v + np.cross(w, self.centre)], axis=-1)
        return out

    def wrenches(self, w: npt.ArrayLike) -> FloatArray:
        """Scaled wrenches ``(..., 6)``: ``[(m − c × f) / L; f]`` (so ``ŵ · t̂ = w ∘ t``)."""
        a = np.asarray(w, dtype=float)
        f, m = a[..., :3], a[..., 3:]
        out: FloatArray = np.concatenate([(m - np.cross(self.centre, f)) / self.length, f], axis=-1)
        return out


def mechanism_scale(sim: SimMechanism) -> Scale:
    """:class:`Scale` of a simulated mechanism: centroid and RMS spread of its joint points and cable
    anchors at the reference configuration."""
    mech = sim.mechanism
    pts = [np.asarray(mech.joint_points()).reshape(-1, 3)]
    if mech.cables:
        pts.append(np.array([c.anchor for c in mech.cables]))
        pts.append(np.array([c.attachment for c in mech.cables]))
    return Scale.of_points(np.concatenate(pts))


@dataclass(frozen=True)
class Excitation:
    """How the mechanism is shaken (see the module docstring); times in seconds.

    ``seconds`` per run, one run per seed in ``seeds``; ``servo_hold``: spacing of the random servo set
    points; ``wrench_hold``: how long each random platform wrench is held; ``acceleration``: RMS platform
    acceleration the whitened wrench gives along each free direction, in model lengths per s²;
    ``load``: the isotropic wrench added to the whitened one, as the RMS acceleration it would give the
    most mobile direction, relative to ``acceleration``; ``cable_fraction``: the random cable tensions'
    share of the cable motors' range; ``window``: length of a sampled window of consecutive steps;
    ``every``: spacing of the windows; ``rewhiten``: how often the wrench is whitened again at the
    state reached; ``probe_every``: spacing of the probed windows
    (:func:`storm_sim.validation._probe.probe`), ``probe_steps``: length of a probe in steps; ``gravity``:
    keep the model's gravity.
    """

    seconds: float = 2.0
    seeds: tuple[int, ...] = (0, 1)
    servo_hold: float = 0.25
    wrench_hold: float = 0.05
    acceleration: float = 20.0
    load: float = 0.1
    cable_fraction: float = 0.05
    window: float = 0.02
    every: float = 0.2
    rewhiten: float = 0.25
    probe_every: float = 0.5
    probe_steps: int = 10
    gravity: bool = True

    def __post_init__(self) -> None:
        for name in ("seconds", "servo_hold", "wrench_hold", "window", "every", "rewhiten", "probe_every"):
            v = float(getattr(self, name))
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name}: must be a positive number of seconds, got {getattr(self, name)!r}")
        for name in ("acceleration", "load", "cable_fraction"):
            v = float(getattr(self, name))
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name}: must be a finite number >= 0, got {getattr(self, name)!r}")
        steps = self.probe_steps
        if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 2:
            raise ValueError(f"probe_steps: must be an integer >= 2, got {self.probe_steps!r}")
        seeds = tuple(int(s) for s in self.seeds)
        if not seeds:
            raise ValueError("seeds: need at least one seed")
        if min(seeds) < 0:
            raise ValueError(f"seeds: must be non-negative integers, got {min(seeds)}")
        object.__setattr__(self, "seeds", seeds)


def platform_jacobian(model: mujoco.MjModel, data: mujoco.MjData, body: int) -> FloatArray:
    """``(6, nv)``: ``qvel`` to the body twist ``[ω; v_O]`` (world origin), from ``mj_jac``."""
    jacp = np.zeros((3, model.nv))
    jacr = np.zeros((3, model.nv))
    mujoco.mj_jac(model, data, jacp, jacr, np.zeros(3), body)
    out: FloatArray = np.vstack([jacr, jacp])
    return out


def _free_basis(model: mujoco.MjModel, data: mujoco.MjData) -> FloatArray:
    """``N (nv, r)``: the joint motions free to first order of the loop-closing equalities at ``data``
    (the null space of the equality Jacobian, :data:`FREE_CUTOFF`; all of joint space without loops)."""
    jeq = _equality_jacobian(model, data)
    if not jeq.shape[0]:
        return np.eye(model.nv)
    _, sv, vt = np.linalg.svd(jeq)
    rank = int(np.sum(sv > FREE_CUTOFF * float(sv[0]))) if sv.size else 0
    out: FloatArray = vt[rank:].T
    return out


def scaled_jacobian(model: mujoco.MjModel, data: mujoco.MjData, scale: Scale, body: int) -> FloatArray:
    """``S J (6, nv)``: ``qvel`` to the scaled platform twist ``[L ω; v_c]`` (:class:`Scale`); the power
    pairing makes ``(S J)ᵀ ŵ`` the generalized force of a scaled wrench ``ŵ``."""
    jac = platform_jacobian(model, data, body)
    s = np.zeros((6, 6))
    s[:3, :3] = scale.length * np.eye(3)
    s[3:, 3:] = np.eye(3)
    cx = np.array([[0.0, -scale.centre[2], scale.centre[1]], [scale.centre[2], 0.0, -scale.centre[0]],
                   [-scale.centre[1], scale.centre[0], 0.0]])
    s[3:, :3] = -cx  # ω × c = −c × ω
    out: FloatArray = s @ jac
    return out


def mobility_matrix(sim: SimMechanism, data: mujoco.MjData, scale: Scale, body: int) -> FloatArray:
    """``G (6, 6)``: scaled platform acceleration per scaled wrench at ``data`` (at rest), with the
    loop-closing equalities as hard constraints: ``G = J N (Nᵀ M N)⁻¹ Nᵀ Jᵀ``."""
    model = sim.model
    return _mobility(model, data, scaled_jacobian(model, data, scale, body), _free_basis(model, data))


def _mobility(model: mujoco.MjModel, data: mujoco.MjData, sj: FloatArray, basis: FloatArray,
              full: FloatArray | None = None) -> FloatArray:
    """``G`` of :func:`mobility_matrix` from the scaled Jacobian, the free motions and (if given) the
    joint-space inertia ``full`` at ``data``."""
    ju = sj @ basis
    if ju.shape[1] == 0:
        return np.zeros((6, 6))
    if full is None:
        full = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, full)
    k = basis.T @ full @ basis
    g: FloatArray = ju @ np.linalg.solve(k, ju.T)
    out: FloatArray = 0.5 * (g + g.T)
    return out


def _body(model: mujoco.MjModel, name: str) -> int:
    bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    if bid < 0:
        raise ValueError(f"body: no body named {name!r} in the model")
    return int(bid)


_MODELS: weakref.WeakKeyDictionary[SimMechanism, dict[str, mujoco.MjModel]] = weakref.WeakKeyDictionary()


def _cached(sim: SimMechanism, kind: str, make: Callable[[], mujoco.MjModel]) -> mujoco.MjModel:
    models = _MODELS.setdefault(sim, {})
    if kind not in models:
        models[kind] = make()
    return models[kind]


def _set_gravity(model: mujoco.MjModel, sim: SimMechanism, on: bool) -> None:
    model.opt.gravity[:] = sim.model.opt.gravity if on else 0.0


def instrumented_model(sim: SimMechanism) -> mujoco.MjModel:
    """``sim``'s model with frame sensors on the platform and the end body: position of the centre of
    mass, its linear velocity and the angular velocity (world frame), 9 numbers per body, appended after
    the model's own sensors. Sensors do not change the dynamics. Compiled once per ``sim``."""
    return _cached(sim, "instrumented", lambda: _instrument(sim))


def excitation_servos(sim: SimMechanism) -> list[dict[str, str]]:
    """Position servos (MJCF ``<position>`` attributes) that the excitation adds on the unactuated hinges
    and slides of an open chain without cables, which nothing else would hold up against gravity: gains
    from the joint-space inertia and the gravity load at the assembled configuration (the rule of
    :func:`storm_sim.model._mjcf.servo_attributes`), set points within :data:`FREE_SERVO_BAND` of the
    assembled
    value and inside the joint's limits. Relaxed in the probes, like every actuator."""
    mech = sim.mechanism
    if mech.program.closures.shape[0] or mech.cables:
        return []
    act = {int(i) for i in mech.actuated_indices}
    coords = [i for i in range(mech.nq) if i not in act and sim.kinds[i] in ("hinge", "slide")]
    if not coords:
        return []
    model = sim.model
    names = [sim.joints[i] for i in coords]
    gains = _measure_gains(model, sim.make_data(), names)
    for name in names:  # the model's own damping (a file's), which the servo must overcome
        gains.resisted[name] = float(model.dof_damping[model.jnt_dofadr[mujoco.mj_name2id(
            model, mujoco.mjtObj.mjOBJ_JOINT, name)]])
    length = mechanism_scale(sim).length
    for i, name in zip(coords, names, strict=True):
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        band = FREE_SERVO_BAND * (length if sim.kinds[i] == "slide" else 1.0)
        lo, hi = float(sim.q0[i]) - band, float(sim.q0[i]) + band
        if model.jnt_limited[jid]:
            jlo, jhi = (float(x) for x in model.jnt_range[jid])
            lo, hi = (max(lo, jlo), min(hi, jhi)) if max(lo, jlo) < min(hi, jhi) else (jlo, jhi)
        gains.ranges[name] = (lo, hi)
    dt = float(model.opt.timestep)
    return [servo_attributes(gains, name, dt) for name in names]


_FRAME_SENSORS = (("framepos", mujoco.mjtSensor.mjSENS_FRAMEPOS),
                  ("framelinvel", mujoco.mjtSensor.mjSENS_FRAMELINVEL),
                  ("frameangvel", mujoco.mjtSensor.mjSENS_FRAMEANGVEL))


def _instrument(sim: SimMechanism) -> mujoco.MjModel:
    """``sim``'s spec (:meth:`SimMechanism.spec`, a copy) with the excitation servos (their set points
    appended to the keyframe's controls) and the frame sensors of :func:`instrumented_model`, compiled."""
    spec = sim.spec()
    servos = excitation_servos(sim)
    for attrs in servos:  # the values the MJCF attributes of servo_attributes hold
        act = spec.add_actuator(name=attrs["name"], target=attrs["joint"], trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=float(attrs["kp"]), kv=float(attrs["kv"]))
        act.ctrlrange = [float(x) for x in attrs["ctrlrange"].split()]
        act.forcerange = [float(x) for x in attrs["forcerange"].split()]
    if servos and spec.keys:
        key = spec.keys[0]
        start = [float(sim.q0[sim.joints.index(a["name"])]) for a in servos]
        key.ctrl = np.concatenate([np.asarray(key.ctrl, float).reshape(-1), start])
    for tag, body in (("p", sim.platform), ("e", sim.end_body)):
        for kind, sensor in _FRAME_SENSORS:
            spec.add_sensor(name=f"storm:{tag}:{kind}", type=sensor, objtype=mujoco.mjtObj.mjOBJ_BODY,
                            objname=body)
    return spec.compile()


@dataclass(frozen=True)
class Runs:
    """Recorded runs, one per seed, on the instrumented model (:func:`instrumented_model`).

    Per run ``r`` and step ``t`` (``t = 0`` the start): ``qpos (R, T, nq_mj)``, ``qvel (R, T, nv)`` the
    state *before* step ``t``; ``twists (R, T, 6)`` the platform twist ``[ω; v_O]`` at that state,
    ``ee_twists`` the end body's; ``controls (R, T, nu + 6 nbody)`` the command applied in step ``t``
    (actuators, then ``xfrc_applied``), so stepping ``sim.model`` from the keyframe with them replays
    the runs exactly. ``warnings``: MuJoCo's warning counters summed over the runs.
    """

    seeds: tuple[int, ...]
    timestep: float
    qpos: FloatArray
    qvel: FloatArray
    twists: FloatArray
    ee_twists: FloatArray
    controls: FloatArray
    warnings: dict[str, int]

    @property
    def steps(self) -> int:
        return int(self.qpos.shape[1])

    @property
    def finite(self) -> bool:
        """Whether every recorded state is finite."""
        return bool(np.all(np.isfinite(self.qpos)) and np.all(np.isfinite(self.qvel)))


def _twists_from_sensors(sens: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Platform and end twists ``[ω; v − ω × p]`` from the 18 frame-sensor numbers per step."""
    out = []
    for k in (0, 9):
        p, v, w = sens[..., k:k + 3], sens[..., k + 3:k + 6], sens[..., k + 6:k + 9]
        out.append(np.concatenate([w, v - np.cross(w, p)], axis=-1))
    return out[0], out[1]


def simulate(sim: SimMechanism, excitation: Excitation) -> Runs:
    """Run ``sim`` once per seed of ``excitation`` from the assembled keyframe at rest.

    Random servo set points (and cable tensions) for the whole run; the platform wrench is whitened
    again every ``excitation.rewhiten`` seconds by :func:`mobility_matrix` at the state reached, and each
    such stretch of every run is stepped by ``mujoco.rollout`` (all seeds in one call)."""
    model = instrumented_model(sim)
    _set_gravity(model, sim, excitation.gravity)
    dt = float(model.opt.timestep)
    steps = max(2, int(round(excitation.seconds / dt)))
    nu, nv, nq = model.nu, model.nv, model.nq
    bid = _body(model, sim.platform)
    scale = mechanism_scale(sim)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    n_runs = len(excitation.seeds)
    controls = np.zeros((n_runs, steps, nu + 6 * model.nbody))
    cables = np.array([i < len(sim.actuators) and sim.actuators[i] in sim.tendons for i in range(nu)], bool)
    for r, seed in enumerate(excitation.seeds):
        if nu:
            ctrl = random_controls(model, steps, data.ctrl, seed=seed, hold=excitation.servo_hold)
            if cables.any():
                lo = model.actuator_ctrlrange[cables, 0]
                ctrl[:, cables] = lo + excitation.cable_fraction * (ctrl[:, cables] - lo)
            controls[r, :, :nu] = ctrl
    hold = max(1, int(round(excitation.wrench_hold / dt)))
    noise = np.stack([_smooth_noise(np.random.default_rng([seed, 4]), steps, hold, 12)
                      for seed in excitation.seeds])
    nstate = mujoco.mj_stateSize(model, _FULL)
    state = np.zeros((n_runs, nstate))
    mujoco.mj_getState(model, data, state[0], _FULL)
    state[:] = state[0]
    qpos = np.zeros((n_runs, steps, nq))
    qvel = np.zeros((n_runs, steps, nv))
    sens = np.zeros((n_runs, steps, 18))
    first = model.nsensordata - 18
    chunk = max(1, int(round(excitation.rewhiten / dt)))
    a_ref = excitation.acceleration * scale.length
    warnings: dict[str, int] = {}
    scratch = mujoco.MjData(model)
    col = nu + 6 * bid
    for a in range(0, steps, chunk):
        b = min(a + chunk, steps)
        for r in range(n_runs):
            mujoco.mj_setState(model, scratch, state[r], _FULL)
            mujoco.mj_forward(model, scratch)
            qpos[r, a], qvel[r, a] = scratch.qpos, scratch.qvel
            g = mobility_matrix(sim, scratch, scale, bid) if excitation.acceleration > 0 else np.zeros((6, 6))
            y = _wrenches(g, noise[r, a:b], a_ref, excitation.load, model, RUN_WHITEN)
            f, m_c = y[:, 3:], y[:, :3] * scale.length
            com = np.array(scratch.xipos[bid])
            controls[r, a:b, col:col + 3] = f
            controls[r, a:b, col + 3:col + 6] = m_c - np.cross(com - scale.centre, f)
        out, sd = rollout.rollout(model, data, state, controls[:, a:b], control_spec=_CTRL_XFRC)
        sens[:, a:b] = sd[:, :, first:]
        if b - a > 1:
            qpos[:, a + 1:b] = out[:, :-1, 1:1 + nq]
            qvel[:, a + 1:b] = out[:, :-1, 1 + nq:1 + nq + nv]
        state = np.array(out[:, -1])
        for k, v in warning_counts(data).items():
            warnings[k] = warnings.get(k, 0) + v
        if not np.all(np.isfinite(state)):
            qpos[:, b:] = np.nan
            qvel[:, b:] = np.nan
            sens[:, b:] = np.nan
            break
    tw, ee = _twists_from_sensors(sens)
    return Runs(excitation.seeds, dt, qpos, qvel, tw, ee, controls, warnings)


def _smooth_noise(rng: np.random.Generator, steps: int, hold: int, width: int) -> FloatArray:
    """``(steps, width)`` white noise at knots every ``hold`` steps, linearly interpolated in between
    (a random wrench that ramps instead of jumping: jumps excite the soft constraints' fast dynamics)."""
    knots = rng.standard_normal((steps // hold + 2, width))
    t = np.arange(steps) / hold
    k = np.floor(t).astype(np.int64)
    frac = (t - k)[:, None]
    out: FloatArray = (1.0 - frac) * knots[k] + frac * knots[k + 1]
    return out


def _wrenches(g: FloatArray, noise: FloatArray, a_ref: float, load: float, model: mujoco.MjModel,
              cutoff: float) -> FloatArray:
    """Scaled wrenches ``[m_c / L; f]`` per step from ``noise (n, 12)``: ``a_ref G⁺ ξ`` (first six columns)
    plus an isotropic wrench (last six) that would give the most mobile direction an RMS acceleration
    ``load · a_ref``."""
    u, sv, vt = np.linalg.svd(g)
    top = float(sv[0])
    keep = sv > DEFAULT_RTOL * max(top, 1e-300)
    white = np.zeros((noise.shape[0], 6))
    if keep.any():
        gain = 1.0 / np.maximum(sv[keep], cutoff * top)
        pinv = (vt[keep].T * gain) @ u[:, keep].T
        white = a_ref * noise[:, :6] @ pinv.T
        iso = load * a_ref / top
    else:  # rigid in the simulation: push with the weight of the whole model
        iso = load * a_ref * float(model.body_mass.sum())
    out: FloatArray = white + iso * noise[:, 6:]
    return out


__all__ = ["Excitation", "FREE_CUTOFF", "FREE_SERVO_BAND", "RUN_WHITEN", "Runs", "Scale", "excitation_servos",
           "instrumented_model", "mechanism_scale", "mobility_matrix", "platform_jacobian", "scaled_jacobian",
           "simulate"]
