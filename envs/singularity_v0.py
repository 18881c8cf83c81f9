"""``storm/Singularity-v0``: reach random targets and keep away from singularities (the margin observed)."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from storm_sim.readouts import LiveAnalysis

from ._base import RESIDUAL_SPEED_FLOOR, finite_number
from ._probe import LiveProbe
from .mechanism_v0 import MechanismEnv

FloatArray = npt.NDArray[np.float64]


class SingularityEnv(MechanismEnv):
    """
    ## Description
    ``storm/Mechanism-v0``'s reaching task (default model ``"3-rrr-planar"``, the planar 3-RRR whose
    singularities are the classic example; any library model, file or Mechanism) with the distance to a
    singularity observed: at every step the live screw analysis (:class:`storm_sim.readouts.LiveAnalysis`,
    STORM Algorithm 1 on MuJoCo's joint screws) is also taken with the actuated joints locked, and
    ``singularity_margin = σ₆ / σ₁`` of the locked platform constraints (0 when the locked platform can
    move: an actuation singularity; for a serial chain ``σ_n / σ₁`` of its twist system) joins the
    observation, with ``constraint_margin`` (the smallest kept over the largest singular value of the
    platform constraints: 0 at a constraint singularity). The targets are drawn over the whole servo
    ranges, some of them near singular configurations: the agent has to trade reaching against the margin.

    ## Action Space
    As ``storm/Mechanism-v0``: ``Box(low, 1, (nu,), float32)``, servo set points over their ranges.

    ## Observation Space
    ``Box(-inf, inf, (2 nq + 22,), float64)``: ``storm/Mechanism-v0``'s ``2 nq + 20`` entries, then

    | Num | Observation | Unit |
    |-----|-------------|------|
    | 2nq+20 | ``singularity_margin`` (actuators locked) | — |
    | 2nq+21 | ``constraint_margin`` | — |

    ## Rewards
    ``reward = reward_pose + reward_ctrl + reward_margin`` (all in ``info``): the first two as
    ``storm/Mechanism-v0``; the optional shaping
    ``reward_margin = −margin_weight · max(0, 1 − m / safe_margin)`` (``m`` the smaller margin;
    ``margin_weight=0`` turns it off).

    ## Starting State
    As ``storm/Mechanism-v0``.

    ## Episode End
    - Termination: the target reached (``is_success``), the simulation diverged, or a singularity entered:
      the smaller margin below ``singular_margin`` (``info["singular"]``).
    - Truncation: 250 steps through ``gymnasium.make``.

    ## Info
    ``storm/Mechanism-v0``'s entries, ``singularity_margin``, ``reward_margin``, ``singular``.

    ## Arguments
    ``storm/Mechanism-v0``'s (``model`` default ``"3-rrr-planar"``), ``margin_weight`` (1),
    ``safe_margin`` (0.1), ``singular_margin`` (0.005).

    ## Version History
    - v0: initial version.
    """

    def __init__(self, model: Any = "3-rrr-planar", *, margin_weight: float = 1.0, safe_margin: float = 0.1,
                 singular_margin: float = 0.005, analysis_every: int = 1, **kwargs: Any) -> None:
        self.margin_weight = finite_number(margin_weight, "margin_weight", low=0.0)
        self.safe_margin = finite_number(safe_margin, "safe_margin", positive=True)
        self.singular_margin = finite_number(singular_margin, "singular_margin", low=0.0)
        kwargs.pop("analysis", None)
        super().__init__(model, analysis=True, analysis_every=analysis_every, **kwargs)
        if not isinstance(self.probe, LiveProbe):
            raise ValueError(f"model: {self.mechanism.name or 'the mechanism'} has couplings: the live screw "
                             "analysis (and this task) does not cover them")
        live = LiveAnalysis(self.sim, self.scale.centre, self.scale.length, reader=self.reader, locked=True)
        self.probe = LiveProbe(live, RESIDUAL_SPEED_FLOOR * self.scale.length, self.analysis_every)
        n = 2 * self.mechanism.nq + 22
        self.observation_space = spaces.Box(-np.inf, np.inf, (n,), dtype=np.float64)

    def _observe(self, effort: float) -> tuple[FloatArray, dict[str, Any]]:
        obs, info = super()._observe(effort)
        margin = float(info.get("singularity_margin", 0.0))
        constraint = float(info.get("constraint_margin", 0.0))
        smaller = min(margin, constraint)
        info["reward_margin"] = -self.margin_weight * max(0.0, 1.0 - smaller / self.safe_margin)
        info["singular"] = bool(smaller < self.singular_margin)
        out: FloatArray = np.concatenate([obs, [margin, constraint]])
        return out, info

    def conclude(self, ctrl: FloatArray, effort: float) -> tuple[FloatArray, float, bool, dict[str, Any]]:
        obs, info = self._observe(effort)
        reward = float(info["reward_pose"] + info["reward_ctrl"] + info["reward_margin"])
        return obs, reward, bool(info["is_success"] or info["diverged"] or info["singular"]), info

    def observation_blocks(self) -> tuple[tuple[str, int], ...]:
        return (*super().observation_blocks(), ("singularity_margin", 1), ("constraint_margin", 1))


__all__ = ["SingularityEnv"]
