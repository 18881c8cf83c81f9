"""``storm/CableHold-v0``: hold a cable-driven chain at its pose against a random external wrench."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from ._base import ActionArray, StormEnv, finite_number, resolve_mechanism

FloatArray = npt.NDArray[np.float64]

#: Times a drawn wrench is halved at most until storm_core finds tensions within the bounds for it.
WRENCH_HALVINGS = 10


class CableHoldEnv(StormEnv):
    """
    ## Description
    A planar serial chain driven by base-anchored cables (STORM Sec. III-D, Fig. 9; library models
    ``"cable-2r"``, the default, and ``"cable-3r"``, or any serial chain with cables). The cables are
    MuJoCo tendons pulled by motors (pull-only, tensions in ``[0, T_max]``). At every reset a random
    external wrench is put on one link (through ``xfrc_applied``, constant over the episode); the task is
    to hold the chain at its reference pose with the cable tensions.

    The analytic answer is in ``info``: the tensions storm_core computes for that wrench at the reference
    pose (``storm_core.Mechanism.tensions``: ``A t = τ`` with ``τ`` the joint torques balancing the wrench,
    ``A`` the structure matrix of the cable wrenches' reciprocal products with the joint twists, eq. 3;
    pull-only tensions in ``[min_tension · T_max, T_max]``, least total tension), as tensions (N) and as the
    action that applies them, so that an agent's tensions can be compared with them. Gravity is off by
    default (``gravity=False``), as in ``storm validate``'s cable checks: on these planar chains it acts
    along the joint axes and loads only the hinges.

    ## Action Space
    ``Box(0, 1, (m,), float32)``, ``m`` the number of cables (cable-2r: 4, cable-3r: 5).

    | Num | Action | Min | Max | Name (MuJoCo actuator) | Unit |
    |-----|--------|-----|-----|------------------------|------|
    | 0 … m−1 | tension of cable i, share of its range ``[0, T_max]`` | 0 | 1 | cable (``c1`` …) | N |

    ## Observation Space
    ``Box(-inf, inf, (3n + 6,), float64)``, ``n`` the number of joints (cable-2r: 12, cable-3r: 15).

    | Num | Observation | Unit |
    |-----|-------------|------|
    | 0 … n−1 | joint angles ``q`` (reference pose: 0; MuJoCo joints ``shoulder``, ``elbow``, …) | rad |
    | n … 2n−1 | joint rates ``q̇`` | rad/s |
    | 2n … 2n+2 | force ``f`` of the external wrench (world frame) | N |
    | 2n+3 … 2n+5 | moment ``m`` of the external wrench about the world origin | N·m |
    | 2n+6 … 3n+5 | the loaded link, one-hot (link 1 … n) | — |

    ## Rewards
    ``reward = reward_pose + reward_tension`` (both in ``info``):

    - ``reward_pose = −pose_weight · |q − q_ref|`` (rad, the joint-space distance from the reference pose);
    - ``reward_tension = −tension_weight · mean((t / T_max)²)`` over the cables, ``t`` the commanded tensions.

    ## Starting State
    The reference pose at rest, cables slack; the wrench is drawn from ``np_random``
    (``reset(seed=...)``): a force of RMS ``wrench_scale · T_max`` per component through a random point of
    the chain's span and a random moment, on a random link (``storm_sim.validation.random_wrenches``),
    halved until storm_core finds tensions within the bounds for it.

    ## Episode End
    - Termination: the chain gave way, ``max |q − q_ref| > give_way`` (rad), or the simulation diverged.
    - Truncation: 100 steps (2 s at the default ``frame_skip``) through ``gymnasium.make``.

    ## Info
    ``pose_error`` (rad), ``tensions`` (sensed, N), ``static_tensions`` (storm_core's, N),
    ``static_action`` (the action applying them), ``static_feasible``, ``wrench (6,)``, ``link`` (1-based),
    ``reward_pose``, ``reward_tension``, ``gave_way``, ``diverged``, and with ``analysis=True`` the screw
    analysis of the chain at the state (``dof``, ``motion_type``, ``freedoms``, ``twist_residual``, ...).

    ## Arguments
    ``model`` (``"cable-2r"``), ``frame_skip`` (20), ``width``/``height`` (480), ``camera``, ``overlays``
    (True), ``render_mode`` (None or ``"rgb_array"``), ``analysis`` (True), ``analysis_every`` (1),
    ``gravity`` (False),
    ``wrench_scale`` (0.1), ``min_tension`` (0.01), ``pose_weight`` (1), ``tension_weight`` (0.1),
    ``give_way`` (0.5 rad).

    ## Version History
    - v0: initial version.
    """

    def __init__(self, model: Any = "cable-2r", *, frame_skip: int = 20, width: int = 480, height: int = 480,
                 camera: Any = None, overlays: bool = True, render_mode: str | None = None,
                 analysis: bool = True, analysis_every: int = 1, gravity: bool = False,
                 wrench_scale: float = 0.1,
                 min_tension: float = 0.01, pose_weight: float = 1.0, tension_weight: float = 0.1,
                 give_way: float = 0.5) -> None:
        mechanism = resolve_mechanism(model)
        if mechanism.topology != "serial" or not mechanism.cables:
            name = mechanism.name or "the mechanism"
            raise ValueError(f"model: expected a serial chain with cables, {name} is a {mechanism.topology} "
                             f"mechanism with {len(mechanism.cables)} cables")
        if mechanism.actuated_indices.size:
            raise ValueError(f"model: the chain's joints must be driven by the cables only, "
                             f"{mechanism.name or 'the mechanism'} has {mechanism.actuated_indices.size} "
                             "actuated joints")
        self.wrench_scale = finite_number(wrench_scale, "wrench_scale", positive=True)
        self.min_tension = finite_number(min_tension, "min_tension", low=0.0, high=0.5)
        self.pose_weight = finite_number(pose_weight, "pose_weight", low=0.0)
        self.tension_weight = finite_number(tension_weight, "tension_weight", low=0.0)
        self.give_way = finite_number(give_way, "give_way", positive=True)
        super().__init__(mechanism, frame_skip=frame_skip, width=width, height=height, camera=camera,
                         overlays=overlays, render_mode=render_mode, analysis=analysis,
                         analysis_every=analysis_every, gravity=gravity)
        n, m = mechanism.nq, len(mechanism.cables)
        self.t_max = float(self.ctrl_high.min())
        self.q_ref = np.array(self.sim.q0, dtype=float)
        # the statics at the reference pose (storm_core): joint twists, cable wrenches, structure matrix
        statics = mechanism.cable_statics(self.q_ref)
        self.joint_twists = np.asarray(statics.twists, dtype=float)
        self.structure = np.asarray(statics.structure, dtype=float)
        self.link_bodies = [self.body_id(name) for name in mechanism.link_names[1:]]
        self.action_space = spaces.Box(0.0, 1.0, (m,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (3 * n + 6,), dtype=np.float64)
        self.wrench = np.zeros(6)
        self.link = 1
        self.static_tensions = np.zeros(m)
        self.static_feasible = True
        self._static_action = self.static_action
        self._loaded = np.zeros(n)  # the one-hot loaded link of the observation
        # the cables' tension sensors (storm_sim.SimMechanism.tensions) by sensordata address
        self._tension_rows = np.array([self.model.sensor_adr[self.model.sensor(name).id]
                                       for name in self.sim.tension_sensors], np.int64)

    # ---- the load ---------------------------------------------------------------------------
    def _draw_wrench(self) -> None:
        from storm_sim.validation import random_wrenches

        seed = int(self.np_random.integers(2**31 - 1))
        loads, links = random_wrenches(self.mechanism, 1, seed=seed, force=self.wrench_scale * self.t_max)
        w, link = np.asarray(loads[0], dtype=float), int(links[0])
        lo = self.min_tension * self.t_max
        for _ in range(WRENCH_HALVINGS):
            dist = self.mechanism.tensions(w, link, self.q_ref, t_min=lo, t_max=self.t_max)
            if bool(dist.feasible):
                break
            w = 0.5 * w
        self.wrench, self.link = w, link
        self.static_feasible = bool(dist.feasible)
        t = np.asarray(dist.tensions, dtype=float)
        self.static_tensions = np.where(np.isfinite(t), t, 0.0)
        self._static_action = self.static_action
        self._loaded = np.zeros(self.mechanism.nq)
        self._loaded[link - 1] = 1.0

    def _apply_wrench(self) -> None:
        body = self.link_bodies[self.link - 1]
        f0, f1, f2, m0, m1, m2 = self.wrench.tolist()
        x0, x1, x2 = self.data.xipos[body].tolist()
        xfrc = self.data.xfrc_applied
        xfrc.fill(0.0)
        # xfrc_applied: a force at the body's centre of mass and a torque; the wrench's moment is about 0,
        # so the torque is m_O − c × f (c the centre of mass)
        xfrc[body] = (f0, f1, f2,
                      m0 - (x1 * f2 - x2 * f1), m1 - (x2 * f0 - x0 * f2), m2 - (x0 * f1 - x1 * f0))

    @property
    def static_action(self) -> FloatArray:
        """The action that applies storm_core's tensions for the current wrench."""
        out: FloatArray = np.clip(self.normalized(self.static_tensions), 0.0, 1.0).astype(np.float32)
        return out

    # ---- gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[FloatArray, dict[str, Any]]:
        super().reset(seed=seed)
        self.set_state(self.q_ref)
        self._draw_wrench()
        self._apply_wrench()
        self.reset_probe(self.q_ref)
        obs, info = self._observe(np.zeros(len(self.mechanism.cables)))
        return obs, info

    def prepare(self, action: ActionArray) -> FloatArray:
        ctrl = self.controls(action)
        self._apply_wrench()  # the point of application moves with the link
        return ctrl

    def conclude(self, ctrl: FloatArray, effort: float) -> tuple[FloatArray, float, bool, dict[str, Any]]:
        obs, info = self._observe(ctrl)
        reward = float(info["reward_pose"] + info["reward_tension"])
        return obs, reward, bool(info["gave_way"] or info["diverged"]), info

    def observation_blocks(self) -> tuple[tuple[str, int], ...]:
        n = self.mechanism.nq
        return (("joint_angles", n), ("joint_rates", n), ("wrench", 6), ("loaded_link", n))

    def _observe(self, ctrl: FloatArray) -> tuple[FloatArray, dict[str, Any]]:
        diverged = not self.finite()
        q, rates = self.read_coordinates(diverged)
        obs = np.concatenate([q, rates, self.wrench, self._loaded])
        dev = q - self.q_ref
        if diverged:
            obs = np.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0)
            dev = np.full_like(dev, np.inf)
        error = math.sqrt(dev.dot(dev))  # np.linalg.norm's sqrt(dev · dev)
        share = ctrl / self.t_max
        info: dict[str, Any] = {
            "pose_error": error,
            "tensions": self.data.sensordata[self._tension_rows],
            "static_tensions": self.static_tensions.copy(),
            "static_action": self._static_action.copy(),
            "static_feasible": self.static_feasible,
            "wrench": self.wrench.copy(),
            "link": self.link,
            "reward_pose": -self.pose_weight * (error if not diverged else 1e3),
            "reward_tension": -self.tension_weight * (float((share * share).sum()) / share.size),
            "gave_way": bool(diverged or float(np.abs(dev).max()) > self.give_way),
            "diverged": diverged,
        }
        if not diverged:
            info.update(self.screw_info(q))
        return obs, info


__all__ = ["CableHoldEnv"]
