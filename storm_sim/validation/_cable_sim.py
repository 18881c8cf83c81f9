"""Cable force closure in simulation (issue 4; STORM Sec. III-D, Mustafa & Agrawal 2012).

A cable-driven serial chain (library models ``cable-2r``, ``cable-3r``) is held at its assembled
configuration against an external wrench on one link (links numbered as in :mod:`storm_core.cables`: 1..n
from the base). storm_core computes the tensions (:meth:`storm_core.Mechanism.tensions`: ``A t = τ_req``
with pull-only tensions in ``[t_min, t_max]`` and the least total tension) from the joint screws and
cable wrenches at that configuration (:meth:`storm_core.Mechanism.cable_statics`); they are
sent as the commands of the tendon motors (``gear = −1``: a command is a pulling tension), the wrench is
applied through ``data.xfrc_applied`` and the model is stepped from rest. **Gravity is switched off**
(it acts along the joint axes of these planar chains, so it would load only the hinges, not the cables;
off, the check does not depend on it). The chain is held when its joints stay still: the largest joint
speed over the run and the drift of the joints stay tiny compared with the same wrench without cables.

A layout that is not force-closed (a cable removed, :func:`give_way`) has a joint-torque direction ``y`` no
tension can produce (``yᵀ A ≤ 0`` column by column: the polar of the cone ``{A t : t ≥ 0}``, found by a
linear program); an external load along ``−y`` cannot be resisted and the chain gives way along ``−y``.
In simulation the wrench is applied with the tensions that come closest (the least torque shortfall,
phase 1 of :func:`storm_core.tensions_for_torque`) and the joints' motion is compared with ``−y``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import mujoco
import numpy as np
import numpy.typing as npt
from mujoco import rollout
from scipy.optimize import linprog

from storm_core import Mechanism
from storm_core.tolerances import CLOSURE_MARGIN_TOL
from storm_sim.model._mjcf import SimMechanism, build_sim
from storm_sim.validation._check import Check
from storm_sim.validation._motion import _CTRL_XFRC, _FULL

FloatArray = npt.NDArray[np.float64]

#: The chain counts as held when its largest joint speed stays below this fraction of the speed the
#: same wrench gives it without cables, and likewise its joint drift.
HOLD_RATIO = 1e-3


def _check_chain(mech: Mechanism) -> None:
    if mech.topology != "serial" or not mech.cables:
        raise ValueError(f"mechanism {mech.name!r}: expected a serial chain with cables, "
                         f"got a {mech.topology} mechanism with {len(mech.cables)} cables")


@dataclass(frozen=True)
class CableHold:
    """One external ``wrench (6,)`` (world ``[f; m]``, moment about the origin) on link ``link`` (1-based).

    Analysis: ``tensions (m,)`` (NaN where infeasible), ``feasible``, ``residual`` (largest ``|A t − τ|``).
    Simulation (``seconds`` of stepping from rest at the assembled configuration, gravity off):
    ``max_speed`` / ``drift`` the largest joint speed (rad/s) and joint displacement (rad) with the
    cables, ``free_speed`` / ``free_drift`` the same without them, ``sensed (m,)`` the tensions read
    back from the ``actuatorfrc`` sensors.
    """

    wrench: FloatArray
    link: int
    tensions: FloatArray
    feasible: bool
    residual: float
    max_speed: float
    drift: float
    free_speed: float
    free_drift: float
    sensed: FloatArray
    hold_ratio: float = HOLD_RATIO

    @property
    def held(self) -> bool:
        """Feasible tensions, all within bounds, and the chain stays put (speed and drift at most
        ``hold_ratio`` of the unheld chain's)."""
        return (self.feasible and self.max_speed <= self.hold_ratio * self.free_speed
                and self.drift <= self.hold_ratio * self.free_drift)


def _run_chain(sim: SimMechanism, wrench: FloatArray, link: int, tensions: FloatArray, seconds: float
               ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Step from rest with gravity off: per run (with the tensions, then without), joint positions and
    speeds over time ``(2, T, n)``, and the sensed tensions of the first run at the end."""
    model = mujoco.MjModel.from_xml_string(sim.xml)
    model.opt.gravity[:] = 0.0
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, sim.mechanism.link_names[link])
    steps = max(2, int(round(seconds / model.opt.timestep)))
    ctl = np.zeros((2, steps, model.nu + 6 * model.nbody))
    cable_cols = [i for i, a in enumerate(sim.actuators) if a in sim.tendons]
    ctl[0, :, cable_cols] = tensions[:, None]
    f, m_o = wrench[:3], wrench[3:]
    torque = m_o - np.cross(np.array(data.xipos[body]), f)  # xfrc_applied: force at the centre of mass
    col = model.nu + 6 * body
    ctl[:, :, col:col + 3] = f
    ctl[:, :, col + 3:col + 6] = torque
    state0 = np.zeros(mujoco.mj_stateSize(model, _FULL))
    mujoco.mj_getState(model, data, state0, _FULL)
    states, sensors = rollout.rollout(model, data, np.tile(state0, (2, 1)), ctl, control_spec=_CTRL_XFRC)
    adr = np.asarray(sim.qpos_address)
    vadr = np.asarray(sim.qvel_address)
    qpos = states[:, :, 1:1 + model.nq][:, :, adr]
    qvel = states[:, :, 1 + model.nq:1 + model.nq + model.nv][:, :, vadr]
    sens = np.zeros(len(sim.tension_sensors))
    for i, name in enumerate(sim.tension_sensors):
        sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)
        sens[i] = sensors[0, -1, model.sensor_adr[sid]]
    return qpos - np.asarray(sim.q0), qvel, sens


def hold_wrench(target: Mechanism | SimMechanism, wrench: npt.ArrayLike, link: int, *, t_min: float = 0.0,
                t_max: float | None = None, seconds: float = 1.0) -> CableHold:
    """Tensions from storm_core for ``wrench`` on link ``link`` (1-based) at the assembled configuration,
    applied in simulation (see the module docstring). ``t_max`` defaults to the tendon motors' range."""
    sim = target if isinstance(target, SimMechanism) else build_sim(target)
    mech = sim.mechanism
    _check_chain(mech)
    w = np.asarray(wrench, dtype=float).reshape(6)
    if not 1 <= int(link) <= mech.nq:
        raise ValueError(f"link: must be in 1..{mech.nq} for this chain, got {link!r}")
    cols = [i for i, a in enumerate(sim.actuators) if a in sim.tendons]
    top = float(sim.model.actuator_ctrlrange[cols, 1].min()) if t_max is None else float(t_max)
    dist = mech.tensions(w, int(link), sim.q0, t_min=t_min, t_max=top)
    feasible = bool(dist.feasible)
    t = np.asarray(dist.tensions, dtype=float)
    applied = np.where(np.isfinite(t), t, 0.0)
    qpos, qvel, sensed = _run_chain(sim, w, int(link), applied, seconds)
    speed = np.abs(qvel).max(axis=(1, 2))
    drift = np.abs(qpos).max(axis=(1, 2))
    return CableHold(w, int(link), t, feasible, float(dist.residual) if feasible else float("nan"),
                     float(speed[0]), float(drift[0]), float(speed[1]), float(drift[1]), sensed)


def random_wrenches(mech: Mechanism, count: int, *, seed: int = 0, force: float = 1.0
                    ) -> tuple[FloatArray, npt.NDArray[np.int64]]:
    """``count`` random wrenches ``(count, 6)`` and links ``(count,)`` (1-based): a force of RMS ``force``
    (N) per component through a random point of the chain's span, and a random moment of the same size
    times the chain's reach."""
    _check_chain(mech)
    rng = np.random.default_rng(seed)
    pts = np.asarray(mech.joint_points())
    reach = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0))) or 1.0
    f = force * rng.standard_normal((count, 3))
    p = pts.min(axis=0) + rng.uniform(0.0, 1.0, (count, 3)) * (pts.max(axis=0) - pts.min(axis=0))
    m = np.cross(p, f) + 0.25 * force * reach * rng.standard_normal((count, 3))
    links = rng.integers(1, mech.nq + 1, size=count)
    return np.concatenate([f, m], axis=1), links.astype(np.int64)


# ---- give way ---------------------------------------------------------------------------------

def unresisted_direction(a: npt.ArrayLike) -> FloatArray | None:
    """A joint-torque direction ``y (n,)`` (``max |y_j| = 1``) that no pull-only tensions produce
    (``yᵀ A ≤ 0`` for every cable, with the largest total ``−Σ yᵀ A``), or ``None`` when the cables
    produce every direction (``{A t : t ≥ 0}`` is everything). Loads whose required cable torque points
    along ``y`` cannot be balanced; the chain gives way along ``−y`` under a load along ``−y``."""
    arr = np.asarray(a, dtype=float)
    n, m = arr.shape
    # maximize Σ_i −(Aᵀ y)_i  s.t.  Aᵀ y ≤ 0, −1 ≤ y ≤ 1
    res = linprog(arr.sum(axis=1), A_ub=arr.T, b_ub=np.zeros(m), bounds=[(-1.0, 1.0)] * n, method="highs")
    if res.status != 0 or res.x is None:
        return None
    y = np.asarray(res.x, dtype=float)
    if float(-(arr.T @ y).sum()) <= CLOSURE_MARGIN_TOL * float(np.abs(arr).sum()):
        return None
    out: FloatArray = y / np.abs(y).max()
    return out


@dataclass(frozen=True)
class GiveWay:
    """A cable layout without cable ``removed`` (its name), loaded where it is weakest.

    Analysis: ``force_closed`` (of the reduced layout) and its ``reason``; ``direction (n,)`` the joint
    direction it gives way in (``−y`` of :func:`unresisted_direction`, largest entry ±1; zero when the
    reduced layout is still force-closed); ``wrench`` / ``link``: the load, a pure moment about the joint
    axes on the outermost link ``direction`` names (pushing along it); ``tensions`` the closest tensions
    (least torque shortfall; the balancing ones when force-closed); ``unbalanced (n,)`` the joint torque
    left, ``τ_ext + A t`` (``τ_ext`` the load's generalized force, ``$_j ∘ w``). Simulation:
    ``observed (n,)`` the unbalanced joint torque MuJoCo applies at the start, ``M q̈`` (from rest);
    ``displacement (n,)`` of the joints after the run; ``held_drift`` the largest joint drift of the full
    layout under the same load (its tensions from :func:`storm_core.tensions_for_wrench`).
    """

    removed: str
    force_closed: bool
    reason: str | None
    direction: FloatArray
    wrench: FloatArray
    link: int
    tensions: FloatArray
    unbalanced: FloatArray
    observed: FloatArray
    displacement: FloatArray
    held_drift: float

    @property
    def torque_cosine(self) -> float:
        """Cosine between the observed and the predicted unbalanced joint torque."""
        a, b = self.observed, self.unbalanced
        norm = float(np.linalg.norm(a) * np.linalg.norm(b))
        return float(a @ b) / norm if norm > 0 else 0.0

    @property
    def named(self) -> npt.NDArray[np.int64]:
        """The joints the analysis says give way (``|direction_j| >= 0.5``), 0-based."""
        out: npt.NDArray[np.int64] = np.flatnonzero(np.abs(self.direction) >= 0.5).astype(np.int64)
        return out

    @property
    def cosine(self) -> float:
        """Cosine between the simulated joint displacement and ``direction``."""
        d = self.displacement
        norm = float(np.linalg.norm(d) * np.linalg.norm(self.direction))
        return float(d @ self.direction) / norm if norm > 0 else 0.0

    @property
    def agrees(self) -> bool:
        """Force-closed: the reduced layout holds the load (drift at most ``HOLD_RATIO`` rad). Not
        force-closed: the simulated unbalanced torque is the predicted one (cosine > 0.99) and pushes the
        joint the analysis names first (the largest ``|direction_j|``) its way, the chain moves far more
        than the full layout drifts, and the unbalanced torque does positive work on the motion."""
        moved = float(np.abs(self.displacement).max())
        if self.force_closed:
            return moved <= HOLD_RATIO
        j = int(np.argmax(np.abs(self.direction)))
        return (self.torque_cosine > 0.99 and np.sign(self.observed[j]) == np.sign(self.direction[j])
                and moved > 1e3 * max(self.held_drift, 1e-12)
                and float(self.unbalanced @ self.displacement) > 0)


def give_way(target: Mechanism | SimMechanism, removed: int | str, *, load: float = 1.0, seconds: float = 0.1,
             t_max: float | None = None) -> GiveWay:
    """Remove cable ``removed`` (index or name), find the joint direction the other cables cannot resist,
    load the chain along it (a pure moment of ``load`` N·m, see :class:`GiveWay`), apply the closest
    tensions and simulate ``seconds`` from rest (gravity off); the full layout under the same load for
    comparison."""
    sim = target if isinstance(target, SimMechanism) else build_sim(target)
    mech = sim.mechanism
    _check_chain(mech)
    names = [c.name or f"cable{i + 1}" for i, c in enumerate(mech.cables)]
    if isinstance(removed, str):
        if removed not in names:
            raise ValueError(f"removed: no cable {removed!r} (cables: {', '.join(names)})")
        idx = names.index(removed)
    else:
        idx = int(removed)
        if not 0 <= idx < len(names):
            raise ValueError(f"removed: no cable {removed!r} (cables: {', '.join(names)})")
    keep = [i for i in range(len(names)) if i != idx]
    reduced = replace(mech, cables=tuple(mech.cables[i] for i in keep))
    statics = reduced.cable_statics(sim.q0)
    a = statics.structure
    fc = reduced.force_closure(sim.q0)
    y = unresisted_direction(a)
    n = mech.nq
    direction = np.zeros(n) if y is None else -y
    link = int(np.flatnonzero(np.abs(direction) >= 0.5)[-1]) + 1 if y is not None else n
    sign = 1.0 if direction[link - 1] >= 0 else -1.0
    wrench = np.concatenate([np.zeros(3), sign * load * statics.twists[link - 1, :3]])
    cols = [i for i, a_ in enumerate(sim.actuators) if a_ in sim.tendons]
    top = float(sim.model.actuator_ctrlrange[cols, 1].min()) if t_max is None else float(t_max)
    tau_req = statics.torques_for_wrench(wrench, link)
    tensions = np.zeros(len(names))
    tensions[keep] = _closest_tensions(a, tau_req, top)
    unbalanced = a @ tensions[keep] - tau_req  # τ_ext + A t with τ_ext = −τ_req
    qpos, _, _ = _run_chain(sim, wrench, link, tensions, seconds)
    observed = _unbalanced_torque(sim, wrench, link, tensions)
    full = mech.tensions(wrench, link, sim.q0, t_min=0.0, t_max=top)
    held_drift = float("inf")
    if bool(full.feasible):
        qf, _, _ = _run_chain(sim, wrench, link, np.asarray(full.tensions, dtype=float), seconds)
        held_drift = float(np.abs(qf[0]).max())
    return GiveWay(names[idx], fc.force_closed, fc.reason, direction, wrench, link, tensions, unbalanced,
                   observed, qpos[0, -1], held_drift)


def _unbalanced_torque(sim: SimMechanism, wrench: FloatArray, link: int, tensions: FloatArray) -> FloatArray:
    """``M q̈`` at rest at the assembled configuration with ``tensions`` and ``wrench`` applied (gravity off):
    the joint torque the simulation leaves unbalanced, in mechanism coordinate order."""
    model = mujoco.MjModel.from_xml_string(sim.xml)
    model.opt.gravity[:] = 0.0
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    cols = [i for i, a in enumerate(sim.actuators) if a in sim.tendons]
    data.ctrl[cols] = tensions
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, sim.mechanism.link_names[link])
    mujoco.mj_forward(model, data)
    f, m_o = wrench[:3], wrench[3:]
    data.xfrc_applied[body, :3] = f
    data.xfrc_applied[body, 3:] = m_o - np.cross(np.array(data.xipos[body]), f)
    mujoco.mj_forward(model, data)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    out: FloatArray = (full @ data.qacc)[np.asarray(sim.qvel_address)]
    return out


def _closest_tensions(a: FloatArray, tau: FloatArray, t_max: float) -> FloatArray:
    """Tensions in ``[0, t_max]`` with the least ``Σ |A t − τ|`` (then the least total tension)."""
    n, m = a.shape
    # variables [t (m); s+ (n); s- (n)]: A t + s+ − s- = τ
    a_eq = np.concatenate([a, np.eye(n), -np.eye(n)], axis=1)
    cost = np.concatenate([1e-6 * np.ones(m), np.ones(2 * n)])
    bounds = [(0.0, t_max)] * m + [(0.0, None)] * (2 * n)
    res = linprog(cost, A_eq=a_eq, b_eq=tau, bounds=bounds, method="highs")
    if res.status != 0 or res.x is None:  # pragma: no cover - always feasible (slacks)
        raise RuntimeError(f"closest tensions LP failed: {res.message}")
    out: FloatArray = np.clip(np.asarray(res.x[:m], dtype=float), 0.0, t_max)
    return out


def cable_checks(sim: SimMechanism, *, seed: int = 0, wrenches: int = 4, seconds: float = 0.5
                 ) -> tuple[Check, ...]:
    """The cable checks of ``storm validate``: ``hold`` — ``wrenches`` random wrenches
    (:func:`random_wrenches`, RMS force a tenth of the motors' range, halved until storm_core finds
    tensions within the bounds) held by storm_core's tensions (:func:`hold_wrench`); ``give-way`` — each
    cable removed in turn (:func:`give_way`)."""
    mech = sim.mechanism
    cols = [i for i, a in enumerate(sim.actuators) if a in sim.tendons]
    top = float(sim.model.actuator_ctrlrange[cols, 1].min())
    loads, links = random_wrenches(mech, wrenches, seed=seed, force=0.1 * top)
    for _ in range(10):  # shrink the loads beyond the tension bounds until they fit (all at once)
        fits = np.asarray(mech.tensions(loads, links, sim.q0, t_min=0.01 * top, t_max=top).feasible)
        if fits.all():
            break
        loads[~fits] *= 0.5
    holds = [hold_wrench(sim, w, int(k), t_min=0.01 * top, seconds=seconds)
             for w, k in zip(loads, links, strict=True)]
    held = sum(h.held for h in holds)
    feasible = sum(h.feasible for h in holds)
    worst = max((h.max_speed / max(h.free_speed, 1e-300) for h in holds), default=0.0)
    t_lo = min((float(np.nanmin(h.tensions)) for h in holds if h.feasible), default=float("nan"))
    t_hi = max((float(np.nanmax(h.tensions)) for h in holds if h.feasible), default=float("nan"))
    hold = Check("hold", held == len(holds) and feasible == len(holds),
                 f"{feasible}/{len(holds)} random wrenches balanced by tensions in "
                 f"[{t_lo:.3g}, {t_hi:.3g}] N",
                 f"{held}/{len(holds)} held (joint speed at most {worst:.1e} of the unheld chain's)", worst,
                 HOLD_RATIO, f"gravity off; {seconds:g} s from rest per wrench",
                 {"tensions": [h.tensions.tolist() for h in holds],
                  "sensed": [h.sensed.tolist() for h in holds],
                  "speed_ratio": [h.max_speed / max(h.free_speed, 1e-300) for h in holds]})
    ways = [give_way(sim, i) for i in range(len(mech.cables))]
    ok = all(g.agrees for g in ways)
    pred = "; ".join(f"-{g.removed}: " + ("force-closed" if g.force_closed else
                                          "gives way along " + np.array2string(g.direction, precision=2))
                     for g in ways)
    obs = "; ".join(f"-{g.removed}: " + ("held" if g.force_closed else
                                         f"torque cos {g.torque_cosine:.4f}, moved "
                                         + np.array2string(g.displacement, precision=3)) for g in ways)
    way = Check("give-way", ok, pred, obs, float(sum(not g.agrees for g in ways)), 0.0,
                f"{sum(g.agrees for g in ways)}/{len(ways)} layouts with one cable removed agree",
                {"removed": [g.removed for g in ways], "force_closed": [g.force_closed for g in ways],
                 "direction": [g.direction.tolist() for g in ways],
                 "displacement": [g.displacement.tolist() for g in ways],
                 "torque_cosine": [g.torque_cosine for g in ways]})
    return hold, way


__all__ = ["CableHold", "GiveWay", "HOLD_RATIO", "cable_checks", "give_way", "hold_wrench", "random_wrenches",
           "unresisted_direction"]
