"""The environments' documentation page, docs/envs.md: an introduction and each environment's own page
(its class docstring, Gymnasium's layout). Write it with ``python -m storm_envs._doc docs/envs.md``;
tests/test_envs_tasks.py checks the file is what this writes."""

from __future__ import annotations

import importlib
import inspect
import sys
from pathlib import Path

from gymnasium.envs.registration import registry
from storm_envs import ENV_IDS

INTRO = '''# STORM-Sim environments

Gymnasium environments (package `storm_envs`, the `envs/` folder) and the same tasks as dm_control
environments (`storm_envs.dm`), with the screw-theoretic state of the simulated mechanism at every step.
Importing `storm_envs` registers the ids and imports no MuJoCo:

```python
import gymnasium as gym
import storm_envs  # noqa: F401

env = gym.make("storm/Track-v0", model="3-rps", render_mode="rgb_array")
obs, info = env.reset(seed=0)
obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
info["dof"], info["motion_type"], info["twist_residual"]   # 3, "1T2R", ~1e-3
```

| id | task | default model | steps | observation |
|----|------|---------------|-------|-------------|
| `storm/Mechanism-v0` | reach a random closed configuration | `3-rps` (any) | 250 | `2 nq + 20` |
| `storm/Deployment-v0` | deploy the deployable four-bar (Sec. III-B) | `deployable-four-bar` | 200 | 11 |
| `storm/CableHold-v0` | hold a cable chain against a wrench (Sec. III-D) | `cable-2r` | 100 | `3n + 6` |
| `storm/Track-v0` | track a motion pattern inside the predicted freedoms | `3-rps` (any) | 200 | `n_a + 74` |
| `storm/Singularity-v0` | reach, keeping away from singularities | `3-rrr-planar` (any) | 250 | `2 nq + 22` |
| `storm/CableTrack-v0` | a cable chain holds a moving target, pull-only | `cable-2r` | 200 | `5n + 7` |

Every environment takes `model=`: a library name (`storm list`), a mechanism file (XML, URDF, SDF) or a
`storm_core.Mechanism`; `frame_skip` (20: 50 steps/s at MuJoCo's 1 ms step), `render_mode="rgb_array"`
(off-screen, with the screw overlays unless `overlays=False`), `analysis` and `analysis_every`.

## The screw information

At every step `info` holds the screw analysis of the simulated state (`analysis=True`, the default):
STORM's Algorithm 1 on MuJoCo's joint screws (`data.xanchor`/`data.xaxis`; the simulation's equality
constraints keep the loops closed), in a few batched SVDs and without re-closing the loops by
Gauss-Newton (`storm_sim.readouts.LiveAnalysis`; rank tolerance `LIVE_RANK_TOL` = 1e-3, far above the
simulated loop gap and far below a regular configuration's margins). Mechanisms with couplings take
`storm_core.analyze` (the C kernel) at the nearest closed configuration instead.

| info key | meaning | unit |
|----------|---------|------|
| `dof`, `motion_type` | order of the platform freedom system, `nTmR` | — |
| `freedoms` | `(dof, 6)` world unit twists `[ω; v]` spanning the freedoms | — |
| `twist_residual` | `‖t̂ − P t̂‖ / max(‖t̂‖, 0.01 L)`: the platform twist outside the freedoms (scaled) | — |
| `prediction_holds` | `twist_residual` ≤ `storm validate`'s freedom tolerance (0.05) | — |
| `constraint_margin` | smallest kept / largest singular value of the platform constraints | — |
| `singularity_margin` | (Singularity-v0) `σ₆/σ₁` of the constraints with the actuators locked | — |
| `force_closure_margin` | (CableTrack-v0) `min t / max t`, best positive null vector of `A` | — |
| `analysis_age` | steps since the analysis (`analysis_every=k`; the residual every step) | steps |

Speed (`python bench/bench_envs.py`, the bare `mj_step` loop with the same frame skip as the baseline in
the same run): bench/README.md (what is measured, before/after lines) and the README's benchmarks.

## Vector environments

`gymnasium.vector.SyncVectorEnv`, `AsyncVectorEnv` and `gym.make_vec` run every id; the copies reproduce
single-environment rollouts seed for seed (`tests/test_envs_vector.py`):

```python
venv = gym.make_vec("storm/Mechanism-v0", num_envs=4, vectorization_mode="async", model="delta")
obs, info = venv.reset(seed=[0, 1, 2, 3])
```

## dm_control

`storm_envs.dm.load(task, **kwargs)` gives a `dm_control.rl.control.Environment` (a `dm_env.Environment`)
of the same task: a `StormPhysics` (`dm_control.mujoco.Physics` with `physics.named` readouts of the
platform) and a `StormTask` (`dm_control.suite.base.Task`); observations are dicts of the blocks of the
tables below; the screw information of the last step is `env.task.info`. Tasks: `reach`, `deploy`,
`cable_hold`, `track`, `avoid_singularity`, `cable_track`. The control step is `frame_skip` physics steps
and the time limit the episode length; the effort in the rewards is that of the last physics substep.

```python
from storm_envs import dm
env = dm.load("track", model="3-rps")
time_step = env.reset()
time_step = env.step(np.zeros(env.action_spec().shape))
time_step.observation["platform_position"]  # == env.physics.named.data.xpos["platform"]
```

## Example

`python examples/track_tuning.py --out example-output` tunes the tracking controller of `storm/Track-v0`
by random search and writes `learning_curve.png` (matplotlib), `tracking.mp4` (the best controller, with the
screw overlays) and `returns.csv`; the tests run it with 3 iterations of 6 steps.
'''


def page(env_id: str) -> str:
    """The section of ``env_id``: its class docstring with the headings one level down."""
    module, name = str(registry[env_id].entry_point).split(":")
    doc = inspect.cleandoc(getattr(importlib.import_module(module), name).__doc__ or "")
    return f"## `{env_id}` (`{name}`)\n\n{doc.replace('## ', '### ')}\n"


def text() -> str:
    """The whole page."""
    return INTRO + "\n" + "\n".join(page(e) for e in ENV_IDS)


if __name__ == "__main__":  # pragma: no cover - the writer
    Path(sys.argv[1]).write_text(text(), encoding="utf-8")
