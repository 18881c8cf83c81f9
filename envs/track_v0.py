"""``storm/Track-v0``: the platform tracks a motion pattern inside its predicted freedom space."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from ._base import ActionArray, StormEnv, finite_number, quaternion_angle, resolve_mechanism
from ._probe import LiveProbe

FloatArray = npt.NDArray[np.float64]


def _rodrigues(w: FloatArray) -> FloatArray:
    """The rotation ``exp([w]×)`` of the rotation vector ``w`` (3,)."""
    angle = float(np.linalg.norm(w))
    if angle < 1e-15:
        return np.eye(3)
    k = w / angle
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    out: FloatArray = np.eye(3) + math.sin(angle) * kx + (1.0 - math.cos(angle)) * (kx @ kx)
    return out


class TrackEnv(StormEnv):
    """
    ## Description
    A parallel mechanism of the STORM-Sim library (default ``"3-rps"``; any library model, mechanism file
    or :class:`storm_core.Mechanism` with servo-actuated joints) whose platform must follow a motion
    pattern: a reference twist ``t_ref(t) = speed · sin(2π t / period) · b`` with ``b`` a random unit twist
    *inside the predicted freedom space* at the start (the live screw analysis of the simulated state,
    :class:`storm_sim.readouts.LiveAnalysis`: STORM Algorithm 1 on MuJoCo's joint screws), integrated
    into a reference pose: ``b = P g / |P g|``, ``g`` a standard normal 6-vector and ``P`` the orthogonal
    projector onto the freedoms (uniform on the space's unit sphere, and the same whatever basis of the
    space the analysis returns). The agent commands a platform twist; the part of it inside the current
    predicted freedoms is executed (turned into servo set-point rates through the mechanism's velocity
    closure), the part outside them (the constraint directions: motion the mechanism cannot make) is
    reported and penalized. The freedoms enter the observation as their orthogonal projector, which is
    one value per freedom space whatever basis the analysis returns.

    Twists are in the scaled units of :class:`storm_sim.validation.Scale`: ``t̂ = [L ω; v_c]`` (m/s; ``L``
    the model's RMS size, ``v_c`` the velocity of the point at the model centre ``c``).

    ## Action Space
    ``Box(-1, 1, (6,), float32)``: the commanded platform twist ``t_cmd = command_speed · a``.

    | Num | Action | Min | Max | Unit |
    |-----|--------|-----|-----|------|
    | 0 … 2 | ``L ω`` of the commanded twist, over ``command_speed`` | −1 | 1 | m/s |
    | 3 … 5 | ``v_c`` of the commanded twist, over ``command_speed`` | −1 | 1 | m/s |

    ## Observation Space
    ``Box(-inf, inf, (n_a + 74,), float64)`` (3-RPS: 77), ``n_a`` the number of servos.

    | Num | Observation | Unit |
    |-----|-------------|------|
    | 0 … 2 | platform position (MuJoCo body ``platform``, ``data.xpos``) | m |
    | 3 … 6 | platform orientation quaternion (w, x, y, z; ``data.xquat``) | — |
    | 7 … 12 | platform twist ``[ω; v]`` (world; ``v`` of the body point at the origin) | rad/s, m/s |
    | 13 … 15 | reference position | m |
    | 16 … 19 | reference orientation quaternion | — |
    | 20 … 25 | reference twist ``[ω; v]`` | rad/s, m/s |
    | 26 … 31 | the pattern's direction ``b`` (scaled unit twist) | — |
    | 32 … 67 | the predicted freedoms' projector ``P`` (scaled; 6 × 6 row-major, ``P² = P``, trace DOF) | — |
    | 68 … 73 | the last commanded twist's part outside the freedoms (scaled) | m/s |
    | 74 … | servo set points (MuJoCo actuators, coordinate order) | rad, m |

    ## Rewards
    ``reward = reward_track + reward_outside`` (both in ``info``):

    - ``reward_track = −tracking_weight · e``, ``e = |p − p_ref| / L + θ`` (``θ`` the rotation angle to the
      reference orientation);
    - ``reward_outside = −outside_weight · |t_out| / command_speed``, the commanded motion outside the
      predicted freedoms.

    ## Starting State
    The assembled configuration at rest (servos holding it); ``b`` drawn from ``np_random``.

    ## Episode End
    - Termination: the tracking error exceeds ``lost_error``, or the simulation diverged.
    - Truncation: 200 steps (4 s: two periods at the defaults) through ``gymnasium.make``.

    ## Info
    ``tracking_error``, ``outside`` (``|t_out|``, m/s), ``outside_share`` (``|t_out| / |t_cmd|``),
    ``reward_track``, ``reward_outside``, ``diverged``, and the screw information (``dof``,
    ``motion_type``, ``freedoms``, ``twist_residual``, ``prediction_holds``, ``constraint_margin``, ...).

    ## Arguments
    ``model`` (``"3-rps"``), ``speed`` (0.02 m/s, scaled), ``period`` (2 s), ``command_speed`` (0.05 m/s),
    ``tracking_weight`` (1), ``outside_weight`` (1), ``lost_error`` (0.5), ``frame_skip`` (20),
    ``width``/``height`` (480), ``camera``, ``overlays`` (True), ``render_mode``, ``analysis_every`` (1).

    ## Version History
    - v0: initial version.
    """

    def __init__(self, model: Any = "3-rps", *, speed: float = 0.02, period: float = 2.0,
                 command_speed: float = 0.05, tracking_weight: float = 1.0, outside_weight: float = 1.0,
                 lost_error: float = 0.5, frame_skip: int = 20, width: int = 480, height: int = 480,
                 camera: Any = None, overlays: bool = True, render_mode: str | None = None,
                 analysis: bool = True, analysis_every: int = 1) -> None:
        mechanism = resolve_mechanism(model)
        self.speed = finite_number(speed, "speed", low=0.0)
        self.period = finite_number(period, "period", positive=True)
        self.command_speed = finite_number(command_speed, "command_speed", positive=True)
        self.tracking_weight = finite_number(tracking_weight, "tracking_weight", low=0.0)
        self.outside_weight = finite_number(outside_weight, "outside_weight", low=0.0)
        self.lost_error = finite_number(lost_error, "lost_error", positive=True)
        if mechanism.actuated_indices.size == 0 or mechanism.cables:
            raise ValueError(f"model: expected a mechanism driven by servos only, {mechanism.name or 'it'} "
                             f"has {mechanism.actuated_indices.size} actuated joints and "
                             f"{len(mechanism.cables)} cables")
        super().__init__(mechanism, frame_skip=frame_skip, width=width, height=height, camera=camera,
                         overlays=overlays, render_mode=render_mode, analysis=True,
                         analysis_every=analysis_every)
        if not isinstance(self.probe, LiveProbe):
            raise ValueError(f"model: {mechanism.name or 'the mechanism'} has couplings: the live screw "
                             "analysis (and this task) does not cover them")
        self._velocity_tables()
        n_a = int(mechanism.actuated_indices.size)
        self.action_space = spaces.Box(-1.0, 1.0, (6,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (n_a + 74,), dtype=np.float64)
        self.direction = np.zeros(6)
        self.setpoint = np.array(self.sim.q0, dtype=float)[mechanism.actuated_indices]
        self.outside = np.zeros(6)
        self.time = 0.0
        self.ref_position, self.ref_rotation = np.zeros(3), np.eye(3)

    # ---- the velocity closure -----------------------------------------------------------------
    def _velocity_tables(self) -> None:
        """Steps on the platform's path, the closure terms (signed), the actuated steps."""
        mech = self.mechanism
        prog = mech.program
        path, k = [], int(mech.leg_plans[0].end)
        while k >= 0:
            path.append(k)
            k = int(prog.parent[k])
        self._path = np.array(path, np.int64)
        terms = np.asarray(prog.closure_terms, np.int64).reshape(-1, 3)
        self._terms = terms
        self._n_closures = int(np.asarray(prog.closures).reshape(-1, 2).shape[0])
        step_of = np.empty(mech.nq, np.int64)
        step_of[np.asarray(prog.coord, np.int64)] = np.arange(prog.coord.size)
        self._act_steps = step_of[mech.actuated_indices]

    def actuator_rates(self, twist_scaled: FloatArray) -> FloatArray:
        """Rates of the actuated coordinates that give the platform the scaled twist ``twist_scaled`` (the
        least-norm joint rates of ``[J; T] θ̇ = [0; t̂]``: ``J`` the loop closures' twist Jacobian, ``T`` the
        platform's path, with MuJoCo's joint screws at the current state)."""
        screws = self.probe.live.scaled_screws(self.data)[:-4] if isinstance(self.probe, LiveProbe) else None
        assert screws is not None
        k = screws.shape[0]
        rows = 6 * self._n_closures
        a = np.zeros((rows + 6, k))
        p, s, side = self._terms.T
        sign = np.where(side == 0, 1.0, -1.0)
        np.add.at(a, (6 * p[:, None] + np.arange(6), s[:, None]), sign[:, None] * screws[s])
        a[rows:, self._path] = screws[self._path].T
        b = np.zeros(rows + 6)
        b[rows:] = twist_scaled
        rates = np.linalg.lstsq(a, b, rcond=1e-9)[0]
        out: FloatArray = rates[self._act_steps]
        return out

    # ---- gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[FloatArray, dict[str, Any]]:
        super().reset(seed=seed)
        q0 = np.array(self.sim.q0, dtype=float)
        self.set_state(q0)
        self.reset_probe(q0)
        assert isinstance(self.probe, LiveProbe) and self.probe.state is not None
        basis = self.probe.state.basis
        d = basis.T @ (basis @ self.np_random.standard_normal(6))  # the basis-free projection P g
        self.direction = d / max(float(np.linalg.norm(d)), 1e-300)
        self.setpoint = q0[self.mechanism.actuated_indices].copy()
        self.outside = np.zeros(6)
        self.time = 0.0
        self.ref_position, quat = self.body_pose(self.platform_id)
        m9 = np.zeros(9)
        mujoco.mju_quat2Mat(m9, quat)
        self.ref_rotation = m9.reshape(3, 3)
        obs, _, _, info = self.conclude(self.setpoint, 0.0)
        return obs, info

    def reference_twist(self, time: float) -> FloatArray:
        """The reference twist ``[ω; v]`` (world, ``v`` at the origin) at ``time`` (s)."""
        t = self.speed * math.sin(2.0 * math.pi * time / self.period) * self.direction
        w = t[:3] / self.scale.length
        out: FloatArray = np.concatenate([w, t[3:] - np.cross(w, self.scale.centre)])
        return out

    def prepare(self, action: ActionArray) -> FloatArray:
        a = np.asarray(action, dtype=float).reshape(-1)
        if a.shape != (6,) or not np.all(np.isfinite(a)):
            raise ValueError(f"action: expected 6 finite numbers, got {action!r}")
        assert isinstance(self.probe, LiveProbe) and self.probe.state is not None
        command = self.command_speed * np.clip(a, -1.0, 1.0)
        basis = self.probe.state.basis
        inside = basis.T @ (basis @ command)
        self.outside = command - inside
        self._command = float(np.linalg.norm(command))
        rates = self.actuator_rates(inside)
        servo = ~self.is_cable
        self.setpoint = np.clip(self.setpoint + rates * self.dt, self.ctrl_low[servo], self.ctrl_high[servo])
        ctrl = np.array(self.data.ctrl, dtype=float)
        ctrl[servo] = self.setpoint
        # the reference advances over the step (first order in the step)
        t_ref = self.reference_twist(self.time + 0.5 * self.dt)
        w, v = t_ref[:3], t_ref[3:]
        self.ref_position = self.ref_position + (v + np.cross(w, self.ref_position)) * self.dt
        self.ref_rotation = _rodrigues(w * self.dt) @ self.ref_rotation
        self.time += self.dt
        return ctrl

    def conclude(self, ctrl: FloatArray, effort: float) -> tuple[FloatArray, float, bool, dict[str, Any]]:
        diverged = not self.finite()
        pos, quat = self.body_pose(self.platform_id)
        twist = self.platform_twist()
        ref_quat = np.zeros(4)
        mujoco.mju_mat2Quat(ref_quat, self.ref_rotation.reshape(9))
        info = self.screw_info(self.coordinates()[0], twist) if not diverged else {}
        projector = np.zeros((6, 6))
        if isinstance(self.probe, LiveProbe) and self.probe.state is not None:
            b = self.probe.state.basis
            np.matmul(b.T, b, out=projector)
        obs = np.concatenate([pos, quat, twist, self.ref_position, ref_quat, self.reference_twist(self.time),
                              self.direction, projector.reshape(-1), self.outside, self.setpoint])
        if diverged:
            obs = np.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0)
            error = math.inf
        else:
            error = float(np.linalg.norm(pos - self.ref_position)) / self.scale.length + quaternion_angle(
                quat, ref_quat)
        outside = float(np.linalg.norm(self.outside))
        command = getattr(self, "_command", 0.0)
        info.update({
            "tracking_error": error,
            "outside": outside,
            "outside_share": outside / command if command > 0 else 0.0,
            "reward_track": -self.tracking_weight * (error if not diverged else 1e3),
            "reward_outside": -self.outside_weight * outside / self.command_speed,
            "diverged": diverged,
        })
        reward = float(info["reward_track"] + info["reward_outside"])
        return obs, reward, bool(diverged or error > self.lost_error), info

    def observation_blocks(self) -> tuple[tuple[str, int], ...]:
        return (("platform_position", 3), ("platform_quaternion", 4), ("platform_twist", 6),
                ("reference_position", 3), ("reference_quaternion", 4), ("reference_twist", 6),
                ("reference_direction", 6), ("freedom_projector", 36), ("outside", 6),
                ("setpoints", int(self.mechanism.actuated_indices.size)))

    def tracking_action(self, gain: float = 2.0) -> ActionArray:
        """A proportional controller: the reference twist plus ``gain`` times the pose error (scaled twist),
        over ``command_speed`` (the example's controller)."""
        pos, quat = self.body_pose(self.platform_id)
        m9 = np.zeros(9)
        mujoco.mju_quat2Mat(m9, quat)
        rot_err = self.ref_rotation @ m9.reshape(3, 3).T
        qe = np.zeros(4)
        mujoco.mju_mat2Quat(qe, rot_err.reshape(9))
        w_err = np.zeros(3)
        mujoco.mju_quat2Vel(w_err, qe, 1.0)
        t = self.reference_twist(self.time)
        w = t[:3] + gain * w_err
        v = t[3:] + gain * ((self.ref_position - pos) - np.cross(w_err, pos))  # v at the origin
        scaled = np.concatenate([self.scale.length * w, v + np.cross(w, self.scale.centre)])
        out: ActionArray = np.clip(scaled / self.command_speed, -1.0, 1.0).astype(np.float32)
        return out


__all__ = ["TrackEnv"]
