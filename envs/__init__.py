"""STORM-Sim gymnasium environments (installed as ``storm_envs``), in the style of Gymnasium's MuJoCo envs.

Importing this package registers the environments with gymnasium by string entry point, so it imports
no MuJoCo (nor storm_sim); the model is built when an environment is made::

    import gymnasium as gym
    import storm_envs  # noqa: F401  (registers the "storm/..." ids)

    env = gym.make("storm/Deployment-v0", render_mode="rgb_array")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    info["dof"], info["motion_type"], info["twist_residual"]  # 1, "1T", ~1e-4

``gym.make("storm_envs:storm/Deployment-v0")`` imports the package itself. One module per environment
version (``deployment_v0.py``); the class docstring is the environment's page (spaces, rewards, episode
end, version history).

- ``storm/Mechanism-v0`` (:class:`~storm_envs.mechanism_v0.MechanismEnv`): any library model (``model=``),
  reach a random closed configuration; the screw analysis and the twist check at every step in ``info``.
- ``storm/Deployment-v0`` (:class:`~storm_envs.deployment_v0.DeploymentEnv`): deploy the deployable
  four-bar (STORM Sec. III-B) from folded to deployed.
- ``storm/CableHold-v0`` (:class:`~storm_envs.cable_hold_v0.CableHoldEnv`): hold a cable-driven chain
  (``cable-2r``, ``cable-3r``; Sec. III-D) against a random wrench; storm_core's tensions in ``info``.
"""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

#: Registered ids and their entry points (module of this package, class) and episode lengths (steps).
ENVIRONMENTS: dict[str, tuple[str, str, int]] = {
    "storm/Mechanism-v0": ("mechanism_v0", "MechanismEnv", 250),
    "storm/Deployment-v0": ("deployment_v0", "DeploymentEnv", 200),
    "storm/CableHold-v0": ("cable_hold_v0", "CableHoldEnv", 100),
    "storm/Track-v0": ("track_v0", "TrackEnv", 200),
    "storm/Singularity-v0": ("singularity_v0", "SingularityEnv", 250),
    "storm/CableTrack-v0": ("cable_track_v0", "CableTrackEnv", 200),
}
ENV_IDS: tuple[str, ...] = tuple(ENVIRONMENTS)


def _register() -> None:
    for env_id, (module, cls, steps) in ENVIRONMENTS.items():
        if env_id not in registry:  # importing the package twice (as storm_envs and envs) is harmless
            register(id=env_id, entry_point=f"{__name__}.{module}:{cls}", max_episode_steps=steps)


_register()

__all__ = ["ENVIRONMENTS", "ENV_IDS"]
