"""``storm/CableTrack-v0``: a cable-driven chain holds a moving target with pull-only tensions."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from storm_core import force_closure, structure_matrix
from storm_sim.readouts import cable_lines

from ._base import ActionArray, finite_number
from .cable_hold_v0 import CableHoldEnv

FloatArray = npt.NDArray[np.float64]


class CableTrackEnv(CableHoldEnv):
    """
    ## Description
    ``storm/CableHold-v0``'s cable-driven chain (default ``"cable-2r"``; ``"cable-3r"`` or any serial chain
    with cables) and external wrench, with a moving target: joint ``j`` must follow
    ``q*_j(t) = q_ref,j + amplitude · sin(2π t / period + 2π j / n)``, with the cables' pull-only tensions
    (``[0, T_max]``, MuJoCo tendon motors). The chain's *force-closure margin* at the simulated state is in
    the observation: the structure matrix ``A`` of the cable wrenches' reciprocal products with the joint
    twists (STORM Sec. III-D, eq. 3), both read from MuJoCo (the tendons' last segments, the joints'
    ``xanchor``/``xaxis``), and ``storm_core.force_closure(A).margin`` (``min t / max t`` of the best
    positive null vector: 0 when no positive tension set balances, and the chain cannot be held stiff).

    ## Action Space
    ``Box(0, 1, (m,), float32)`` as ``storm/CableHold-v0``.

    ## Observation Space
    ``Box(-inf, inf, (5n + 7,), float64)`` (cable-2r: 17).

    | Num | Observation | Unit |
    |-----|-------------|------|
    | 0 … 3n+5 | ``storm/CableHold-v0``'s (angles, rates, wrench, loaded link) | rad, rad/s, N, N·m |
    | 3n+6 … 4n+5 | target angles ``q*`` | rad |
    | 4n+6 … 5n+5 | target rates ``q̇*`` | rad/s |
    | 5n+6 | force-closure margin at the state | — |

    ## Rewards
    ``reward = reward_pose + reward_tension`` as ``storm/CableHold-v0``, the pose error now against the
    moving target: ``−pose_weight · |q − q*|``.

    ## Starting State
    As ``storm/CableHold-v0`` (the target starts at the reference pose).

    ## Episode End
    - Termination: ``max |q − q*| > give_way`` (rad), or the simulation diverged.
    - Truncation: 200 steps (4 s) through ``gymnasium.make``.

    ## Info
    ``storm/CableHold-v0``'s entries (``static_tensions`` for the wrench at the reference pose),
    ``target_q``, ``force_closure_margin``, ``force_closed``.

    ## Arguments
    ``storm/CableHold-v0``'s, ``amplitude`` (0.15 rad), ``period`` (2 s).

    ## Version History
    - v0: initial version.
    """

    def __init__(self, model: Any = "cable-2r", *, amplitude: float = 0.15, period: float = 2.0,
                 **kwargs: Any) -> None:
        self.amplitude = finite_number(amplitude, "amplitude", low=0.0)
        self.period = finite_number(period, "period", positive=True)
        super().__init__(model, **kwargs)
        n = self.mechanism.nq
        self.q_home = self.q_ref.copy()
        self.time = 0.0
        self._phase = 2.0 * math.pi * np.arange(n) / n
        self._links = np.array([c.link for c in self.mechanism.cables], np.int64)
        self._anchor_links = np.array([c.anchor_link for c in self.mechanism.cables], np.int64)
        self.observation_space = spaces.Box(-np.inf, np.inf, (5 * n + 7,), dtype=np.float64)

    def target(self, time: float) -> tuple[FloatArray, FloatArray]:
        """Target angles and rates at ``time`` (s)."""
        arg = 2.0 * math.pi * time / self.period + self._phase
        q: FloatArray = self.q_home + self.amplitude * np.sin(arg)
        rate: FloatArray = self.amplitude * 2.0 * math.pi / self.period * np.cos(arg)
        return q, rate

    def force_closure_margin(self) -> tuple[float, bool]:
        """``storm_core.force_closure`` of the structure matrix read from MuJoCo at the current state."""
        twists = self.reader.step_screws(self.data)
        a = structure_matrix(twists, cable_lines(self.sim, self.data), self._links, self._anchor_links)
        fc = force_closure(a)
        return float(fc.margin), bool(fc.force_closed)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[FloatArray, dict[str, Any]]:
        self.time = 0.0
        self.q_ref = self.q_home.copy()  # the wrench and storm_core's tensions at the reference pose
        return super().reset(seed=seed, options=options)

    def prepare(self, action: ActionArray) -> FloatArray:
        self.time += self.dt
        self.q_ref = self.target(self.time)[0]
        return super().prepare(action)

    def _observe(self, ctrl: FloatArray) -> tuple[FloatArray, dict[str, Any]]:
        obs, info = super()._observe(ctrl)
        q_t, rate_t = self.target(self.time)
        margin, closed = self.force_closure_margin() if not info["diverged"] else (0.0, False)
        info.update({"target_q": q_t, "force_closure_margin": margin, "force_closed": closed})
        out: FloatArray = np.concatenate([obs, q_t, rate_t, [margin]])
        return out, info

    def observation_blocks(self) -> tuple[tuple[str, int], ...]:
        n = self.mechanism.nq
        return (*super().observation_blocks(), ("target_angles", n), ("target_rates", n),
                ("force_closure_margin", 1))


__all__ = ["CableTrackEnv"]
