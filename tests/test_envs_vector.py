"""Vector environments (issue 16): SyncVectorEnv, AsyncVectorEnv and gym.make_vec run every STORM-Sim
environment, and 4 copies reproduce 4 single-environment rollouts seed for seed."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
import storm_envs  # noqa: E402, F401
from gymnasium.vector import AsyncVectorEnv, SyncVectorEnv  # noqa: E402

pytestmark = [pytest.mark.mujoco, pytest.mark.filterwarnings("ignore:.*infinity.*:UserWarning")]

SEEDS = [3, 4, 5, 6]
STEPS = 6
# every id (small models and frame skips keep the 4 copies quick)
CASES: list[tuple[str, dict[str, Any]]] = [
    ("storm/Mechanism-v0", {"model": "four-bar"}),
    ("storm/Deployment-v0", {}),
    ("storm/CableHold-v0", {}),
    ("storm/Track-v0", {}),
    ("storm/Singularity-v0", {}),
    ("storm/CableTrack-v0", {}),
]


def actions_for(env_id: str, kwargs: dict[str, Any]) -> np.ndarray:
    """``(STEPS, 4, nu)``: seeded actions, one sequence per copy."""
    space = gym.make(env_id, **kwargs).action_space
    space.seed(0)
    return np.array([[space.sample() for _ in SEEDS] for _ in range(STEPS)])


def single_rollouts(env_id: str, kwargs: dict[str, Any],
                    actions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Observations ``(STEPS + 1, 4, n)`` and rewards ``(STEPS, 4)`` of 4 separate environments (NaN after an
    episode ends: vector environments reset there)."""
    obs_all, rew_all = [], []
    for i, seed in enumerate(SEEDS):
        env = gym.make(env_id, **kwargs)
        obs, _ = env.reset(seed=seed)
        observations, rewards = [obs], []
        done = False
        for t in range(STEPS):
            if done:
                observations.append(np.full_like(obs, np.nan))
                rewards.append(np.nan)
                continue
            obs, reward, terminated, truncated, _ = env.step(actions[t, i])
            observations.append(obs)
            rewards.append(reward)
            done = terminated or truncated
        env.close()
        obs_all.append(observations)
        rew_all.append(rewards)
    return np.array(obs_all).transpose(1, 0, 2), np.array(rew_all).T


def vector_rollout(venv: Any, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
    obs, info = venv.reset(seed=SEEDS)
    observations, rewards = [obs], []
    for t in range(STEPS):
        obs, reward, _, _, info = venv.step(actions[t])
        observations.append(obs)
        rewards.append(reward)
    venv.close()
    return np.array(observations), np.array(rewards), info


def assert_same(vec: tuple[np.ndarray, np.ndarray, dict[str, Any]],
                single: tuple[np.ndarray, np.ndarray]) -> None:
    obs, rew, _ = vec
    ref_obs, ref_rew = single
    seen = ~np.isnan(ref_rew)  # steps before a copy's episode ended
    np.testing.assert_array_equal(obs[0], ref_obs[0])
    np.testing.assert_array_equal(obs[1:][seen], ref_obs[1:][seen])
    np.testing.assert_array_equal(rew[seen], ref_rew[seen])


@pytest.mark.parametrize(("env_id", "kwargs"), CASES)
def test_sync_vector_env_matches_single_rollouts(env_id: str, kwargs: dict[str, Any]) -> None:
    actions = actions_for(env_id, kwargs)
    venv = SyncVectorEnv([lambda: gym.make(env_id, **kwargs) for _ in SEEDS])
    vec = vector_rollout(venv, actions)
    assert_same(vec, single_rollouts(env_id, kwargs, actions))
    info = vec[2]
    if "dof" in info:  # the screw information comes through, one entry per copy
        assert info["dof"].shape == (4,) and info["twist_residual"].shape == (4,)


@pytest.mark.slow
@pytest.mark.parametrize(("env_id", "kwargs"), CASES)
def test_async_vector_env_matches_single_rollouts(env_id: str, kwargs: dict[str, Any]) -> None:
    actions = actions_for(env_id, kwargs)
    venv = AsyncVectorEnv([lambda: gym.make(env_id, **kwargs) for _ in SEEDS])
    assert_same(vector_rollout(venv, actions), single_rollouts(env_id, kwargs, actions))


@pytest.mark.parametrize("mode", ["sync", "async"])
def test_make_vec_runs_a_registered_id(mode: str) -> None:
    env_id, kwargs = CASES[0]
    actions = actions_for(env_id, kwargs)
    venv = gym.make_vec(env_id, num_envs=4, vectorization_mode=mode, **kwargs)
    assert venv.num_envs == 4 and venv.single_observation_space.shape == (2 * 4 + 20,)
    assert_same(vector_rollout(venv, actions), single_rollouts(env_id, kwargs, actions))
