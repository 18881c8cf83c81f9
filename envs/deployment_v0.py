"""``storm/Deployment-v0``: deploy the threefold deployable four-bar from folded to deployed."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from storm_core.library import DEPLOY_DEPLOYED, DEPLOY_FOLDED

from ._base import StormEnv, finite_number, resolve_mechanism

FloatArray = npt.NDArray[np.float64]

#: Crank turn (rad) from folded to deployed: the elevation falls from 150° to 30°.
DEPLOY_TRAVEL = DEPLOY_FOLDED - DEPLOY_DEPLOYED
#: Steps of the continuation (``Mechanism.follow``) that finds the deployed configuration.
DEPLOY_PATH_STEPS = 48


class DeploymentEnv(StormEnv):
    """
    ## Description
    The threefold deployable four-bar of STORM Sec. III-B (library model ``"deployable-four-bar"``,
    Figs. 5-6): a horizontal bar carried by three parallelogram crank units, driven by one servo on crank 1.
    Its predicted mobility is one translation (DOF 1, "1T") along which all crank elevations stay equal,
    so the bar deploys from folded (elevation ``DEPLOY_FOLDED`` = 150°) to deployed (``DEPLOY_DEPLOYED`` =
    30°): the crank coordinate ``q`` lowers the elevation by ``q``, so the deployment is ``q`` from 0 to
    ``travel`` = 2π/3. Gravity is on: the servo (a position servo without integral action) has to be
    commanded past the goal to hold the bar there.

    At every step the simulated state is analysed (``storm_core.analyze`` at the nearest closed
    configuration) and the observed twist of the bar is checked against the predicted freedom
    (``info["twist_residual"]``): the deployment is a simulation check of the full-cycle 1T prediction.

    ## Action Space
    ``Box(-1, 1, (1,), float32)``.

    | Num | Action | Min | Max | Name (MuJoCo actuator) | Unit |
    |-----|--------|-----|-----|------------------------|------|
    | 0 | set point of crank 1, linear on ``[−π/12, 3π/4]`` | −1 | 1 | ``crank1.crank1`` | rad |

    The servo range is the crank's joint limits: elevations 165° … 15°.

    ## Observation Space
    ``Box(-inf, inf, (11,), float64)``.

    | Num | Observation | Unit |
    |-----|-------------|------|
    | 0 | crank coordinate ``q`` (0 folded, ``travel`` deployed) | rad |
    | 1 | crank rate ``q̇`` | rad/s |
    | 2 … 4 | position of the bar (body ``platform``) | m |
    | 5 … 10 | twist of the bar ``[ω; v]`` (world; ``v`` of the body point at the origin) | rad/s, m/s |

    ## Rewards
    ``reward = reward_progress + reward_ctrl`` (both in ``info``):

    - ``reward_progress = progress_weight · (s_t − s_{t−1})``, the deployment fraction ``s = q / travel``
      gained in the step (a full deployment earns ``progress_weight``);
    - ``reward_ctrl = −ctrl_cost_weight · effort``, the servo's mean ``(torque / (kp · half range))²``
      over the frame's substeps.

    ## Starting State
    Folded, at rest, the crank at ``q`` uniform in ``[0, reset_noise_scale]`` (loops closed there), the
    servo holding it; drawn from ``np_random`` (``reset(seed=...)``).

    ## Episode End
    - Termination: deployed, ``|q − travel| <= deploy_tolerance`` and ``|q̇| <= rest_speed``
      (``info["is_success"]``), or the simulation diverged.
    - Truncation: 200 steps (4 s at the default ``frame_skip``) through ``gymnasium.make``.

    ## Info
    ``deployment`` (``s``), ``elevation`` (crank 1 elevation, rad), ``effort``, ``reward_progress``,
    ``reward_ctrl``, ``is_success``, ``diverged``, and the screw analysis at the state: ``dof``,
    ``motion_type``, ``freedoms``, ``twist_residual``, ``prediction_holds``, ``constraint_margin``,
    ``analysis_age``, ``analysis_stale``.

    ## Arguments
    ``model`` (``"deployable-four-bar"``, or a mechanism with one actuated coordinate), ``travel``
    (2π/3 rad), ``frame_skip`` (20), ``width``/``height`` (480), ``camera``, ``overlays`` (True),
    ``render_mode`` (None or ``"rgb_array"``), ``analysis`` (True), ``analysis_every`` (1),
    ``progress_weight`` (10),
    ``ctrl_cost_weight`` (1), ``deploy_tolerance`` (0.04 rad), ``rest_speed`` (0.1 rad/s),
    ``reset_noise_scale`` (0.02 rad).

    ## Version History
    - v0: initial version.
    """

    def __init__(self, model: Any = "deployable-four-bar", *, travel: float = DEPLOY_TRAVEL,
                 frame_skip: int = 20, width: int = 480, height: int = 480, camera: Any = None,
                 overlays: bool = True, render_mode: str | None = None, analysis: bool = True,
                 analysis_every: int = 1,
                 progress_weight: float = 10.0, ctrl_cost_weight: float = 1.0,
                 deploy_tolerance: float = 0.04, rest_speed: float = 0.1,
                 reset_noise_scale: float = 0.02) -> None:
        mechanism = resolve_mechanism(model)
        if mechanism.actuated_indices.size != 1 or mechanism.cables:
            raise ValueError(f"model: expected a mechanism with one actuated coordinate and no cables, "
                             f"{mechanism.name or 'this one'} has {mechanism.actuated_indices.size} and "
                             f"{len(mechanism.cables)} cables")
        self.travel = finite_number(travel, "travel", positive=True)
        self.progress_weight = finite_number(progress_weight, "progress_weight", low=0.0)
        self.ctrl_cost_weight = finite_number(ctrl_cost_weight, "ctrl_cost_weight", low=0.0)
        self.deploy_tolerance = finite_number(deploy_tolerance, "deploy_tolerance", positive=True)
        self.rest_speed = finite_number(rest_speed, "rest_speed", positive=True)
        self.reset_noise_scale = finite_number(reset_noise_scale, "reset_noise_scale", low=0.0)
        super().__init__(mechanism, frame_skip=frame_skip, width=width, height=height, camera=camera,
                         overlays=overlays, render_mode=render_mode, analysis=analysis,
                         analysis_every=analysis_every)
        self.crank = int(mechanism.actuated_indices[0])
        self._crank_home = float(self.sim.q0[self.crank])
        lo, hi = float(self.ctrl_low[0]), float(self.ctrl_high[0])
        q0 = float(self.sim.q0[self.crank])
        if not lo <= q0 + self.travel <= hi:
            raise ValueError(f"travel: {self.travel:g} rad leaves the servo range [{lo:g}, {hi:g}] rad")
        if self.reset_noise_scale > self.travel:
            raise ValueError(f"reset_noise_scale: must not exceed the travel {self.travel:g} rad, "
                             f"got {reset_noise_scale!r}")
        path = q0 + np.linspace(0.0, self.travel, DEPLOY_PATH_STEPS + 1)[1:, None]
        try:
            self.deployed_q = np.asarray(mechanism.follow(path, self.sim.q0), dtype=float)[-1]
        except ValueError as exc:
            raise ValueError(f"travel: the loops do not follow the deployment ({exc})") from None
        self.deployed_position, _ = self.pose_at(self.deployed_q, self.platform_id)
        self.frame_configurations = np.stack([np.asarray(self.sim.q0, dtype=float), self.deployed_q])
        self.action_space = spaces.Box(-1.0, 1.0, (1,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (11,), dtype=np.float64)
        self._fraction = 0.0

    def deployment_action(self, setpoint: float) -> FloatArray:
        """The normalized action of a crank set point (rad, the coordinate ``q``), clipped to [-1, 1]."""
        out: FloatArray = np.clip(self.normalized(np.array([setpoint])), -1.0, 1.0).astype(np.float32)
        return out

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[FloatArray, dict[str, Any]]:
        super().reset(seed=seed)
        q = np.array(self.sim.q0, dtype=float)
        q[self.crank] += self.reset_noise_scale * float(self.np_random.uniform(0.0, 1.0))
        closed = self.mechanism.close(q)
        if not bool(closed.converged):  # pragma: no cover - a small turn from the reference closes
            closed = self.mechanism.close(np.array(self.sim.q0, dtype=float))
        q = np.asarray(closed.q, dtype=float)
        self.set_state(q)
        self.reset_probe(q)
        obs, info, _ = self._observe(0.0, None)
        return obs, info

    def conclude(self, ctrl: FloatArray, effort: float) -> tuple[FloatArray, float, bool, dict[str, Any]]:
        obs, info, success = self._observe(effort, self._fraction)
        reward = float(info["reward_progress"] + info["reward_ctrl"])
        return obs, reward, bool(success or info["diverged"]), info

    def observation_blocks(self) -> tuple[tuple[str, int], ...]:
        return (("crank", 1), ("crank_rate", 1), ("platform_position", 3), ("platform_twist", 6))

    def _observe(self, effort: float, before: float | None) -> tuple[FloatArray, dict[str, Any], bool]:
        diverged = not self.finite()
        q, rates = self.read_coordinates(diverged)
        twist = self.platform_twist()
        angle = float(q[self.crank]) - self._crank_home
        rate = float(rates[self.crank])
        obs = np.concatenate([(angle, rate), self.data.xpos[self.platform_id], twist])
        if diverged:
            obs = np.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0)
            angle, rate = 0.0, 0.0
        fraction = angle / self.travel
        self._fraction = fraction
        gained = 0.0 if before is None else fraction - before
        success = (not diverged and abs(angle - self.travel) <= self.deploy_tolerance
                   and abs(rate) <= self.rest_speed)
        info: dict[str, Any] = {
            "deployment": fraction,
            "elevation": DEPLOY_FOLDED - angle,
            "effort": effort,
            "reward_progress": self.progress_weight * gained,
            "reward_ctrl": -self.ctrl_cost_weight * effort,
            "is_success": bool(success),
            "diverged": diverged,
        }
        if not diverged:
            info.update(self.screw_info(q, twist))
        return obs, info, bool(success)


__all__ = ["DEPLOY_TRAVEL", "DeploymentEnv"]
