"""The STORM-Sim tasks as dm_control environments (``dm_env.Environment``), for dm_control's habits.

Each task is a ``dm_control.rl.control.Environment`` of a :class:`StormPhysics` (a ``dm_control.mujoco
.Physics`` of the mechanism's model, with ``physics.named`` readouts of its platform) and a
:class:`StormTask` (a ``dm_control.suite.base.Task``) that runs the gymnasium environment of the same name
on that physics: the same model, actions, observations (a dict of the documented blocks), rewards and
episode end; the screw information of the last step is ``env.task.info``::

    from storm_envs import dm

    env = dm.load("reach", model="3-rps")          # like dm_control.suite.load(domain, task)
    time_step = env.reset()
    time_step = env.step(np.zeros(env.action_spec().shape))
    time_step.observation["platform_position"], env.physics.named.data.xpos["platform"]
    env.task.info["dof"], env.task.info["motion_type"]

Tasks (:data:`TASKS`): ``reach`` (``storm/Mechanism-v0``), ``deploy`` (``storm/Deployment-v0``),
``cable_hold`` (``storm/CableHold-v0``), ``track`` (``storm/Track-v0``), ``avoid_singularity``
(``storm/Singularity-v0``), ``cable_track`` (``storm/CableTrack-v0``). The control step is the gymnasium
environment's (``frame_skip`` physics steps), the time limit its episode length.

Importing this module imports dm_control and MuJoCo (``import storm_envs`` does not).
"""

from storm_envs.dm._tasks import TASKS, StormPhysics, StormTask, load

__all__ = ["TASKS", "StormPhysics", "StormTask", "load"]
