"""``storm/Mechanism-v0``: reach a random closed configuration with any STORM-Sim mechanism."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from ._base import (
    StormEnv,
    finite_number,
    quaternion_angle,
    resolve_mechanism,
)

FloatArray = npt.NDArray[np.float64]

#: Half-width (rad) of the target band of a coordinate without a servo (a cable chain's joints).
TARGET_BAND = 0.25
#: Steps of the continuation (``Mechanism.follow``) from the reference to a target configuration.
TARGET_PATH_STEPS = 16
#: Attempts at drawing a target configuration whose loops close along the way.
TARGET_ATTEMPTS = 20


class MechanismEnv(StormEnv):
    """
    ## Description
    Any mechanism of the STORM-Sim library (``storm list``; default ``"3-rps"``), a mechanism file or a
    :class:`storm_core.Mechanism`, simulated in MuJoCo (``storm_sim.build_sim``: the loops are closed by
    equality constraints, actuated joints are position servos, cables are pull-only tendon motors). The
    task: bring the tool body (the platform; for a hybrid such as ``exechon`` the end of the carried
    chain) to the pose it has at a random target configuration, drawn at every reset from closed
    configurations (the actuated coordinates uniform in the servo ranges, the loops closed by
    continuation from the reference, ``Mechanism.follow``).

    Every step is also an experiment on the mobility prediction: the simulated coordinates are projected
    onto the nearest closed configuration, analysed with ``storm_core.analyze`` (STORM Algorithm 1) and
    the observed platform twist is compared with the predicted freedom system (``info["twist_residual"]``,
    the relative residual of ``storm validate``'s freedom check, eq. 3 units of
    :class:`storm_sim.validation.Scale`).

    ## Action Space
    ``Box(low, 1, (nu,), float32)``; ``nu`` = number of actuated coordinates ``n_a`` plus number of cables
    ``n_c`` (3-RPS: 3 servos, no cables).

    | Num | Action | Min | Max | Name (MuJoCo actuator) | Unit |
    |-----|--------|-----|-----|------------------------|------|
    | 0 … n_a−1 | set point of servo i, linear on ``ctrlrange`` | −1 | 1 | coordinate (``leg1.P``) | rad, m |
    | n_a … nu−1 | tension of cable j, share of ``[0, T_max]`` | 0 | 1 | cable (``c1`` …) | N |

    Servos are the actuated coordinates in coordinate order; a servo's range is its joint's limits, else a
    band around the reference whose ends close the loops (``storm_sim.build_sim``).

    ## Observation Space
    ``Box(-inf, inf, (2 nq + 20,), float64)``; ``nq`` = number of mechanism coordinates (3-RPS: 15, so 50).

    | Num | Observation | Unit |
    |-----|-------------|------|
    | 0 … nq−1 | coordinates ``q`` (``mechanism.coordinates`` order = MuJoCo joint names) | rad or m |
    | nq … 2nq−1 | coordinate rates ``q̇`` | rad/s or m/s |
    | 2nq … 2nq+2 | platform position (body ``sim.platform``, the frame at its first joint) | m |
    | 2nq+3 … 2nq+6 | platform orientation quaternion (w, x, y, z) | — |
    | 2nq+7 … 2nq+12 | platform twist ``[ω; v]`` (world; ``v`` of the body point at the origin) | rad/s, m/s |
    | 2nq+13 … 2nq+15 | target position of the tool body | m |
    | 2nq+16 … 2nq+19 | target orientation quaternion of the tool body (w, x, y, z) | — |

    ## Rewards
    ``reward = reward_pose + reward_ctrl`` (both in ``info``):

    - ``reward_pose = −pose_weight · e``, the tool's pose error ``e = |p − p*| / L + θ`` (``L`` the
      model's RMS size, :class:`storm_sim.validation.Scale`; ``θ`` the rotation angle to the target
      orientation);
    - ``reward_ctrl = −ctrl_cost_weight · effort``, the mean over the frame's substeps and the actuators of
      ``(actuator force / force scale)²`` (servo: ``kp`` times half its range; cable: its top tension).

    ## Starting State
    The assembled (reference) configuration at rest, servos holding it, cables slack; the target is drawn
    from ``np_random`` (``reset(seed=...)``).

    ## Episode End
    - Termination: the pose error is at most ``success_tolerance`` (``info["is_success"]``), or the
      simulation diverged (``info["diverged"]``).
    - Truncation: 250 steps (5 s at the default ``frame_skip``) through ``gymnasium.make``.

    ## Info
    ``pose_error``, ``position_error`` (m), ``orientation_error`` (rad), ``effort``, ``reward_pose``,
    ``reward_ctrl``, ``is_success``, ``diverged``, ``target_q (nq,)``; with ``analysis=True`` (default) the
    screw analysis at the state from MuJoCo's joint screws (``storm_envs._probe.LiveProbe``): ``dof``,
    ``motion_type``, ``freedoms`` ``(dof, 6)``, ``twist_residual``, ``prediction_holds``,
    ``constraint_margin``, ``analysis_age``, ``analysis_stale``.

    ## Arguments
    ``model`` (library name, file path or Mechanism; default ``"3-rps"``), ``frame_skip`` (20: 50 steps/s
    at the 1 ms time step), ``width``/``height`` (480), ``camera`` (None, ``(azimuth, elevation[,
    distance])`` or a model camera name), ``overlays`` (True: draw the screw overlays), ``render_mode``
    (None or ``"rgb_array"``), ``analysis`` (True), ``analysis_every`` (1: the screw analysis every k steps,
    the twist residual at every step), ``pose_weight`` (1), ``ctrl_cost_weight`` (0.1),
    ``success_tolerance`` (0.02), ``target_range`` (1: the fraction of each servo range around the
    reference that targets are drawn from).

    ## Version History
    - v0: initial version.
    """

    def __init__(self, model: Any = "3-rps", *, frame_skip: int = 20, width: int = 480, height: int = 480,
                 camera: Any = None, overlays: bool = True, render_mode: str | None = None,
                 analysis: bool = True, analysis_every: int = 1, pose_weight: float = 1.0,
                 ctrl_cost_weight: float = 0.1,
                 success_tolerance: float = 0.02, target_range: float = 1.0) -> None:
        mechanism = resolve_mechanism(model)
        self.pose_weight = finite_number(pose_weight, "pose_weight", low=0.0)
        self.ctrl_cost_weight = finite_number(ctrl_cost_weight, "ctrl_cost_weight", low=0.0)
        self.success_tolerance = finite_number(success_tolerance, "success_tolerance", positive=True)
        self.target_range = finite_number(target_range, "target_range", low=0.0, high=1.0)
        super().__init__(mechanism, frame_skip=frame_skip, width=width, height=height, camera=camera,
                         overlays=overlays, render_mode=render_mode, analysis=analysis,
                         analysis_every=analysis_every)
        nu = int(self.model.nu)
        if nu == 0:
            raise ValueError(f"model: {mechanism.name or 'the mechanism'} has no actuated joint and no cable "
                             "to act with")
        low = np.where(self.is_cable, 0.0, -1.0).astype(np.float32)
        self.action_space = spaces.Box(low, np.ones(nu, np.float32), dtype=np.float32)
        n = 2 * mechanism.nq + 20
        self.observation_space = spaces.Box(-np.inf, np.inf, (n,), dtype=np.float64)
        self.target_q = np.array(self.sim.q0, dtype=float)
        self.target_position, self.target_quat = self.pose_at(self.target_q, self.tool_id)

    # ---- targets ----------------------------------------------------------------------------
    def _draw_target(self) -> FloatArray:
        mech = self.mechanism
        q0 = np.array(self.sim.q0, dtype=float)
        act = mech.actuated_indices
        rng = self.np_random
        if act.size == 0:  # a cable chain: every joint free, any configuration closes
            kinds = [c.kind for c in mech.coordinates]
            band = np.array([TARGET_BAND if k in ("R", "H") else TARGET_BAND * 0.2 * self.scale.length
                             for k in kinds])
            out: FloatArray = q0 + self.target_range * band * rng.uniform(-1.0, 1.0, mech.nq)
            return out
        servo = ~self.is_cable
        lo, hi = self.ctrl_low[servo], self.ctrl_high[servo]
        centre = q0[act]
        for _ in range(TARGET_ATTEMPTS):
            u = rng.uniform(0.0, 1.0, act.size)
            goal = centre + self.target_range * (lo + u * (hi - lo) - centre)
            path = centre + np.linspace(0.0, 1.0, TARGET_PATH_STEPS + 1)[1:, None] * (goal - centre)
            try:
                qs = mech.follow(path, q0)
            except ValueError:
                continue
            q_goal: FloatArray = np.asarray(qs[-1], dtype=float)
            return q_goal
        return q0  # pragma: no cover - the servo ranges are chosen so that their ends close

    # ---- gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[FloatArray, dict[str, Any]]:
        super().reset(seed=seed)
        self.set_state(np.array(self.sim.q0, dtype=float))
        self.target_q = self._draw_target()
        self.target_position, self.target_quat = self.pose_at(self.target_q, self.tool_id)
        self.reset_probe(np.array(self.sim.q0, dtype=float))
        obs, info = self._observe(0.0)
        return obs, info

    def conclude(self, ctrl: FloatArray, effort: float) -> tuple[FloatArray, float, bool, dict[str, Any]]:
        obs, info = self._observe(effort)
        reward = float(info["reward_pose"] + info["reward_ctrl"])
        return obs, reward, bool(info["is_success"] or info["diverged"]), info

    def observation_blocks(self) -> tuple[tuple[str, int], ...]:
        nq = self.mechanism.nq
        return (("coordinates", nq), ("rates", nq), ("platform_position", 3), ("platform_quaternion", 4),
                ("platform_twist", 6), ("target_position", 3), ("target_quaternion", 4))

    def _observe(self, effort: float) -> tuple[FloatArray, dict[str, Any]]:
        diverged = not self.finite()
        q, rates = self.read_coordinates(diverged)
        xpos, xquat = self.data.xpos, self.data.xquat
        twist = self.platform_twist()
        platform, tool = self.platform_id, self.tool_id
        obs = np.concatenate([q, rates, xpos[platform], xquat[platform], twist, self.target_position,
                              self.target_quat])
        if diverged:
            obs = np.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0)
            dist, angle = float("inf"), float("inf")
        else:
            d = xpos[tool] - self.target_position
            dist = math.sqrt(d.dot(d))  # np.linalg.norm's sqrt(d · d)
            angle = quaternion_angle(xquat[tool], self.target_quat)
        error = dist / self.scale.length + angle
        info: dict[str, Any] = {
            "pose_error": error,
            "position_error": dist,
            "orientation_error": angle,
            "effort": effort,
            "reward_pose": -self.pose_weight * error if not diverged else -self.pose_weight * 1e3,
            "reward_ctrl": -self.ctrl_cost_weight * effort,
            "is_success": bool(error <= self.success_tolerance),
            "diverged": diverged,
            "target_q": self.target_q.copy(),
        }
        if not diverged:
            info.update(self.screw_info(q, twist))
        return obs, info


__all__ = ["MechanismEnv"]
