"""dm_control environments of the STORM-Sim tasks: a Physics of the mechanism and a Task that runs the
gymnasium environment's step on it (see :mod:`storm_envs.dm`)."""

from __future__ import annotations

import collections
from typing import Any

import numpy as np
import storm_envs  # noqa: F401  (registers the gymnasium ids)
from dm_control import mujoco as dm_mujoco
from dm_control.mujoco import wrapper
from dm_control.rl import control
from dm_control.suite import base
from dm_env import specs
from gymnasium.envs.registration import registry

#: dm_control task name -> the gymnasium environment id it runs.
TASKS: dict[str, str] = {
    "reach": "storm/Mechanism-v0",
    "deploy": "storm/Deployment-v0",
    "cable_hold": "storm/CableHold-v0",
    "track": "storm/Track-v0",
    "avoid_singularity": "storm/Singularity-v0",
    "cable_track": "storm/CableTrack-v0",
}


class StormPhysics(dm_mujoco.Physics):
    """A ``dm_control.mujoco.Physics`` of a STORM-Sim mechanism model, with named readouts.

    ``platform`` and ``tool`` are the MuJoCo body names of the platform and of the tool (the end of a
    carried chain, else the platform); ``coordinate_joints`` the MuJoCo joint of each mechanism
    coordinate (``""`` for a spherical joint closed by a connect)."""

    platform: str = ""
    tool: str = ""
    coordinate_joints: tuple[str, ...] = ()

    def platform_position(self) -> np.ndarray:
        """World position of the platform body (m): ``named.data.xpos[platform]``."""
        return np.array(self.named.data.xpos[self.platform])

    def platform_quaternion(self) -> np.ndarray:
        """Orientation of the platform body (w, x, y, z): ``named.data.xquat[platform]``."""
        return np.array(self.named.data.xquat[self.platform])

    def tool_position(self) -> np.ndarray:
        """World position of the tool body (m)."""
        return np.array(self.named.data.xpos[self.tool])

    def joint_positions(self) -> np.ndarray:
        """``named.data.qpos`` of the coordinates' hinge and slide joints (rad, m), in coordinate order."""
        names = [n for n in self.coordinate_joints if n]
        return np.array(self.named.data.qpos[names]) if names else np.zeros(0)


class StormTask(base.Task):
    """A ``dm_control.suite.base.Task`` that runs the gymnasium environment ``core`` on the physics.

    ``core``: a :class:`storm_envs._base.StormEnv` whose ``model`` is the physics' model and whose
    ``data`` is the physics' data. ``initialize_episode`` resets it (seeded from the task's
    ``random``); ``before_step`` sets the controls of the normalized action; ``after_step`` reads the
    observation, reward and termination (the effort is that of the last physics substep). ``info``: the
    gymnasium info of the last step (the screw information among it).
    """

    def __init__(self, core: Any, random: Any = None) -> None:
        super().__init__(random=random)
        self.core = core
        self.info: dict[str, Any] = {}
        self._observation: np.ndarray = np.zeros(0)
        self._reward = 0.0
        self._terminated = False
        self._ctrl = np.zeros(core.model.nu)

    def action_spec(self, physics: StormPhysics) -> specs.BoundedArray:
        space = self.core.action_space
        return specs.BoundedArray(space.shape, np.float64, np.asarray(space.low, float),
                                  np.asarray(space.high, float), name="action")

    def initialize_episode(self, physics: StormPhysics) -> None:
        obs, info = self.core.reset(seed=int(self.random.randint(2**31 - 1)))
        self._observation, self.info, self._reward, self._terminated = obs, info, 0.0, False
        super().initialize_episode(physics)

    def before_step(self, action: Any, physics: StormPhysics) -> None:
        self._ctrl = self.core.prepare(np.asarray(action, dtype=np.float32))
        physics.set_control(self._ctrl)

    def after_step(self, physics: StormPhysics) -> None:
        obs, reward, terminated, info = self.core.conclude(self._ctrl, self.core.effort_now())
        self._observation, self._reward, self._terminated, self.info = obs, reward, terminated, info

    def get_observation(self, physics: StormPhysics) -> collections.OrderedDict[str, np.ndarray]:
        out: collections.OrderedDict[str, np.ndarray] = collections.OrderedDict()
        start = 0
        for name, size in self.core.observation_blocks():
            out[name] = np.array(self._observation[start:start + size], dtype=np.float64)
            start += size
        return out

    def get_reward(self, physics: StormPhysics) -> float:
        return float(self._reward)

    def get_termination(self, physics: StormPhysics) -> float | None:
        return 0.0 if self._terminated else None


def load(task: str, *, time_limit: float | None = None, random: Any = None,
         **kwargs: Any) -> control.Environment:
    """The dm_control environment of ``task`` (:data:`TASKS`); ``kwargs`` go to the gymnasium environment
    (``model=``, ``frame_skip=``, ...); ``time_limit`` (s) defaults to its episode length; ``random``: the
    task's seed or ``numpy.random.RandomState``."""
    if task not in TASKS:
        raise ValueError(f"task: unknown task {task!r} (known: {', '.join(TASKS)})")
    spec = registry[TASKS[task]]
    core = _make_core(TASKS[task], kwargs)
    physics = StormPhysics.from_model(wrapper.MjModel(core.model))
    physics.platform = core.sim.platform
    physics.tool = core.sim.end_body
    physics.coordinate_joints = tuple(core.sim.joints)
    core.adopt_data(physics.data.ptr)
    steps = spec.max_episode_steps or 1000
    limit = steps * core.dt if time_limit is None else float(time_limit)
    return control.Environment(physics, StormTask(core, random=random), time_limit=limit,
                               control_timestep=core.dt)


def _make_core(env_id: str, kwargs: dict[str, Any]) -> Any:
    import gymnasium as gym

    return gym.make(env_id, disable_env_checker=True, **kwargs).unwrapped


__all__ = ["TASKS", "StormPhysics", "StormTask", "load"]
