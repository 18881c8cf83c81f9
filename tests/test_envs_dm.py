"""The STORM-Sim tasks as dm_control environments (issue 16, "dm_env too"): dm_env's own conformance
tests (``dm_env.test_utils.EnvironmentTestMixin``: step types, specs that validate every observation,
reward and discount), ``physics.named`` readouts, seeding, time limit and termination."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

pytest.importorskip("dm_control")
test_utils = pytest.importorskip("dm_env.test_utils")
import dm_env  # noqa: E402
from absl.testing import absltest  # noqa: E402

pytestmark = pytest.mark.mujoco

# small episodes: the mixin runs several action sequences to the end of an episode
TASKS: dict[str, dict[str, Any]] = {
    "reach": {"model": "four-bar"},
    "deploy": {},
    "cable_hold": {},
    "track": {},
    "avoid_singularity": {},
    "cable_track": {},
}


def load(task: str, **kwargs: Any) -> Any:
    from storm_envs import dm

    return dm.load(task, **{"time_limit": 0.2, "random": 0, **TASKS[task], **kwargs})


def _conformance(task: str) -> type:
    class Conformance(test_utils.EnvironmentTestMixin, absltest.TestCase):
        def make_object_under_test(self) -> Any:
            return load(task)

        def make_action_sequence(self) -> Any:  # seeded actions within the spec, past an episode's end
            spec = self.environment.action_spec()
            rng = np.random.default_rng(0)
            for _ in range(25):
                yield rng.uniform(spec.minimum, spec.maximum).astype(spec.dtype)

    Conformance.__name__ = Conformance.__qualname__ = f"TestDmEnvConformance_{task}"
    return Conformance


for _task in TASKS:
    globals()[f"TestDmEnvConformance_{_task}"] = _conformance(_task)


def test_tasks_are_the_registered_gymnasium_environments() -> None:
    from storm_envs import ENV_IDS, dm

    assert set(dm.TASKS.values()) == set(ENV_IDS)
    with pytest.raises(ValueError, match="task: unknown task 'nope'"):
        dm.load("nope")


def test_observation_blocks_are_the_gymnasium_observation_and_named_readouts() -> None:
    import gymnasium as gym

    env = load("reach", model="3-rps")
    ts = env.reset()
    assert ts.step_type == dm_env.StepType.FIRST and ts.reward is None and ts.discount is None
    obs = ts.observation
    assert list(obs) == ["coordinates", "rates", "platform_position", "platform_quaternion", "platform_twist",
                         "target_position", "target_quaternion"]
    np.testing.assert_array_equal(obs["platform_position"], env.physics.named.data.xpos["platform"])
    np.testing.assert_array_equal(obs["platform_quaternion"], env.physics.named.data.xquat["platform"])
    flat = np.concatenate(list(obs.values()))
    assert flat.shape == gym.make("storm/Mechanism-v0", model="3-rps").observation_space.shape
    # hinges and slides of the coordinates read by name (3-RPS: R, P of each leg)
    joints = [n for n in env.physics.coordinate_joints if n]
    np.testing.assert_allclose(env.physics.joint_positions(), env.physics.named.data.qpos[joints])
    ts = env.step(np.zeros(3))
    assert ts.step_type == dm_env.StepType.MID and ts.discount == 1.0
    assert (env.task.info["dof"], env.task.info["motion_type"]) == (3, "1T2R")


def test_same_seed_same_episode() -> None:
    a, b = load("deploy", random=5), load("deploy", random=5)
    ta, tb = a.reset(), b.reset()
    for _ in range(5):
        for k in ta.observation:
            np.testing.assert_array_equal(ta.observation[k], tb.observation[k])
        ta, tb = a.step(np.array([0.3])), b.step(np.array([0.3]))
        assert ta.reward == tb.reward


def test_time_limit_and_termination() -> None:
    env = load("reach", time_limit=0.1)  # 5 control steps of 20 ms
    ts = env.reset()
    steps = 0
    while not ts.last():
        ts = env.step(np.zeros(1))
        steps += 1
    assert steps == 5 and ts.discount == 1.0  # truncated: the episode would go on
    held = load("cable_hold", time_limit=2.0, give_way=0.005)  # no tension: the chain gives way
    ts = held.reset()
    while not ts.last():
        ts = held.step(np.zeros(4))
    assert ts.discount == 0.0 and held.task.info["gave_way"]
