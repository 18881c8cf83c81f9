"""The gymnasium environments of ``storm_envs`` (envs/): Gymnasium's API checker, same-seed determinism, the
documented spaces, the tasks themselves (deployment, cable hold, reach), rendering and the import rule.

Expected numbers are derived in the tests (deployment geometry of STORM Sec. III-B, motion types of the
textbook mechanisms), not read from the code under test.
"""

from __future__ import annotations

import filecmp
import importlib.util
import math
import os
import subprocess
import sys
import warnings
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

REPO = Path(__file__).resolve().parent.parent


def _load_storm_envs() -> ModuleType:
    """``storm_envs`` as installed; or the source folder envs/ when the installed copy is not this source
    tree's (a run against the source tree, ``PYTHONPATH=<repo>``, with an older install in the venv)."""
    import storm_envs

    source = REPO / "envs"
    installed = Path(storm_envs.__file__).resolve().parent
    if not source.is_dir() or installed == source.resolve():
        return storm_envs
    names = sorted(p.name for p in source.glob("*.py"))
    same = sorted(p.name for p in installed.glob("*.py")) == names and all(
        filecmp.cmp(source / n, installed / n, shallow=False) for n in names)
    if same:
        return storm_envs
    for name in [m for m in sys.modules if m == "storm_envs" or m.startswith("storm_envs.")]:
        del sys.modules[name]
    spec = importlib.util.spec_from_file_location("storm_envs", source / "__init__.py",
                                                  submodule_search_locations=[str(source)])
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["storm_envs"] = module
    spec.loader.exec_module(module)
    return module


ENV_IDS = ("storm/Mechanism-v0", "storm/Deployment-v0", "storm/CableHold-v0", "storm/Track-v0",
           "storm/Singularity-v0", "storm/CableTrack-v0")


@pytest.fixture(scope="module", autouse=True)
def storm_envs() -> Iterator[ModuleType]:
    """The package under test, for this module's tests only (the modules it replaced are put back)."""
    saved = {k: v for k, v in sys.modules.items() if k == "storm_envs" or k.startswith("storm_envs.")}
    module = _load_storm_envs()
    yield module
    for name in [m for m in sys.modules if m == "storm_envs" or m.startswith("storm_envs.")]:
        del sys.modules[name]
    sys.modules.update(saved)

# check_env warns about the unbounded observation boxes (as it does for Gymnasium's MuJoCo envs)
pytestmark = pytest.mark.filterwarnings("ignore:.*infinity.*:UserWarning")


def make(env_id: str, **kwargs: Any) -> Any:
    return gym.make(env_id, **kwargs)


def rollout(env: Any, seed: int, steps: int) -> tuple[list[np.ndarray], list[float]]:
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    observations, rewards = [obs], []
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        observations.append(obs)
        rewards.append(float(reward))
        if terminated or truncated:
            break
    return observations, rewards


# ---- registration and the API ------------------------------------------------------------------

def test_ids_are_registered_by_string_entry_point(storm_envs: ModuleType) -> None:
    assert storm_envs.ENV_IDS == ENV_IDS
    for env_id in ENV_IDS:
        spec = gym.spec(env_id)
        assert isinstance(spec.entry_point, str) and spec.entry_point.startswith("storm_envs.")
        assert spec.max_episode_steps is not None and spec.max_episode_steps > 0


def test_import_does_not_import_mujoco(tmp_path: Path, storm_envs: ModuleType) -> None:
    # the package under test (the installed one, or this tree's envs/) under its installed name
    (tmp_path / "storm_envs").symlink_to(Path(storm_envs.__file__).resolve().parent)
    code = ("import storm_envs, sys, gymnasium; "
            "assert 'mujoco' not in sys.modules and 'storm_sim' not in sys.modules, sorted(sys.modules); "
            "assert 'storm/Deployment-v0' in gymnasium.registry; print(storm_envs.__file__)")
    path = os.pathsep.join([str(tmp_path), str(REPO), os.environ.get("PYTHONPATH", "")])
    env = dict(os.environ, PYTHONPATH=path)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env=env)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().startswith(str(tmp_path))


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_check_env(env_id: str) -> None:
    """Gymnasium's checker with every warning an error, except the standard note on unbounded boxes."""
    env = make(env_id, render_mode="rgb_array", width=96, height=64)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            warnings.filterwarnings("ignore", message=".*infinity.*", category=UserWarning)
            check_env(env.unwrapped, skip_render_check=False)
    finally:
        env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_same_seed_same_rollout_other_seed_other_rollout(env_id: str) -> None:
    a, b = make(env_id), make(env_id)
    obs_a, rew_a = rollout(a, 7, 12)
    obs_b, rew_b = rollout(b, 7, 12)
    assert len(obs_a) == len(obs_b)
    for x, y in zip(obs_a, obs_b, strict=True):
        np.testing.assert_array_equal(x, y)
    assert rew_a == rew_b
    obs_c, _ = rollout(b, 8, 0)
    assert not np.array_equal(obs_a[0], obs_c[0])


# ---- the documented spaces ---------------------------------------------------------------------

# (id, kwargs, observation size, action low, action high, boxes the page states): sizes from the tables —
# Mechanism: 2 nq + 20 (3-RPS: 3 legs R-P-S, 1 + 1 + 3 coordinates each: nq = 15; 3 prismatic servos;
# cable-3r: nq = 3, five cables; four-bar: 4 revolute joints, one crank); Deployment: 11, one servo;
# CableHold: 3 n + 6 (n joints, m cables).
SPACES = [
    ("storm/Mechanism-v0", {}, 2 * 15 + 20, [-1.0] * 3, [1.0] * 3,
     ["Box(low, 1, (nu,), float32)", "Box(-inf, inf, (2 nq + 20,), float64)"]),
    ("storm/Mechanism-v0", {"model": "cable-3r"}, 2 * 3 + 20, [0.0] * 5, [1.0] * 5, []),
    ("storm/Mechanism-v0", {"model": "four-bar"}, 2 * 4 + 20, [-1.0], [1.0], []),
    ("storm/Deployment-v0", {}, 11, [-1.0], [1.0],
     ["Box(-1, 1, (1,), float32)", "Box(-inf, inf, (11,), float64)"]),
    ("storm/CableHold-v0", {}, 3 * 2 + 6, [0.0] * 4, [1.0] * 4,
     ["Box(0, 1, (m,), float32)", "Box(-inf, inf, (3n + 6,), float64)"]),
    ("storm/CableHold-v0", {"model": "cable-3r"}, 3 * 3 + 6, [0.0] * 5, [1.0] * 5, []),
]


@pytest.mark.parametrize(("env_id", "kwargs", "n_obs", "low", "high", "boxes"), SPACES)
def test_spaces_match_the_documented_tables(env_id: str, kwargs: dict[str, Any], n_obs: int,
                                            low: list[float], high: list[float], boxes: list[str]) -> None:
    env = make(env_id, **kwargs)
    assert env.observation_space.shape == (n_obs,)
    assert env.observation_space.dtype == np.float64
    assert np.all(np.isneginf(env.observation_space.low)) and np.all(np.isposinf(env.observation_space.high))
    assert env.action_space.dtype == np.float32
    np.testing.assert_array_equal(env.action_space.low, low)
    np.testing.assert_array_equal(env.action_space.high, high)
    doc = type(env.unwrapped).__doc__ or ""
    for box in boxes:
        assert box in doc
    for heading in ("## Description", "## Action Space", "## Observation Space", "## Rewards",
                    "## Starting State", "## Episode End", "## Version History"):
        assert heading in doc


def test_mechanism_observation_blocks() -> None:
    """q at the reference, unit quaternions, and the target position from storm_core's kinematics."""
    env = make("storm/Mechanism-v0")
    obs, info = env.reset(seed=3)
    u = env.unwrapped
    nq = u.mechanism.nq
    np.testing.assert_allclose(obs[:nq], 0.0, atol=1e-9)  # the reference configuration, at rest
    np.testing.assert_allclose(obs[nq:2 * nq], 0.0, atol=1e-9)
    assert np.linalg.norm(obs[2 * nq + 3:2 * nq + 7]) == pytest.approx(1.0)
    assert np.linalg.norm(obs[2 * nq + 16:2 * nq + 20]) == pytest.approx(1.0)
    # the tool (3-RPS: the platform) frame sits at its first joint's point at the reference; at the
    # target it is moved by storm_core's link displacement G(q*) = [R t; 0 1]
    link = u.mechanism.link_names.index(u.sim.platform)
    g = u.mechanism.link_displacements(info["target_q"])[link]
    origin = obs[2 * nq:2 * nq + 3]
    np.testing.assert_allclose(obs[2 * nq + 13:2 * nq + 16], g[:3, :3] @ origin + g[:3, 3], atol=1e-9)
    # actions map linearly onto the servo ranges
    lo, hi = u.model.actuator_ctrlrange.T
    np.testing.assert_allclose(u.controls(-np.ones(3)), lo)
    np.testing.assert_allclose(u.controls(np.ones(3)), hi)
    np.testing.assert_allclose(u.controls(np.zeros(3)), 0.5 * (lo + hi))


def test_model_from_a_mechanism_file_or_object(tmp_path: Path) -> None:
    from storm_core import save_mechanism
    from storm_core.library import load_mechanism

    path = save_mechanism(load_mechanism("four-bar"), tmp_path / "four-bar.xml")
    for model in (path, str(path), load_mechanism("four-bar")):
        env = make("storm/Mechanism-v0", model=model)
        assert env.observation_space.shape == (2 * 4 + 20,) and env.action_space.shape == (1,)


# ---- the tasks -------------------------------------------------------------------------------------

def test_deployment_proportional_policy_deploys_and_terminates() -> None:
    env = make("storm/Deployment-v0")
    u = env.unwrapped
    travel = 2.0 * math.pi / 3.0  # elevation 150° -> 30°
    assert u.travel == pytest.approx(travel)
    obs, info = env.reset(seed=0)
    start, p0 = float(obs[0]), obs[2:5].copy()
    assert 0.0 <= start <= 0.02
    residuals, omega = [], []
    terminated = truncated = False
    steps = 0
    while not (terminated or truncated):
        q = float(obs[0])
        obs, _, terminated, truncated, info = env.step(u.deployment_action(travel + 8.0 * (travel - q)))
        steps += 1
        assert (info["dof"], info["motion_type"]) == (1, "1T")
        residuals.append(info["twist_residual"])
        omega.append(np.linalg.norm(obs[5:8]) * 0.2 / max(np.linalg.norm(obs[8:11]), 1e-3))
    assert terminated and not truncated and info["is_success"], f"not deployed after {steps} steps"
    assert abs(obs[0] - travel) <= 0.04 and abs(obs[1]) <= 0.1
    assert info["elevation"] == pytest.approx(math.pi / 6.0, abs=0.04)
    assert max(residuals) <= 0.05  # the bar moves along the predicted 1T freedom all the way
    assert max(omega) < 1e-2  # ... and translates: |ω| L << |v|
    # Sec. III-B geometry: crank c = 0.20 m, units 1 and 2 in the xz and yz planes, so the bar moves by
    # c (cos φ − cos φ0) along x and y and c (sin φ − sin φ0) along z (φ the elevation, 150° − q)
    phi0, phi = math.radians(150.0) - start, math.radians(150.0) - float(obs[0])
    dc, ds = 0.20 * (math.cos(phi) - math.cos(phi0)), 0.20 * (math.sin(phi) - math.sin(phi0))
    np.testing.assert_allclose(obs[2:5] - p0, [dc, dc, ds], atol=2e-3)


@pytest.mark.parametrize("model", ["cable-2r", "cable-3r"])
def test_cable_hold_storm_core_tensions_hold_zero_tensions_sag(model: str) -> None:
    env = make("storm/CableHold-v0", model=model)
    for seed in (0, 1):
        obs, info = env.reset(seed=seed)
        assert info["static_feasible"]
        n = env.unwrapped.mechanism.nq
        np.testing.assert_array_equal(obs[2 * n:2 * n + 6], info["wrench"])
        assert obs[2 * n + 6 + info["link"] - 1] == 1.0
        held = []
        for _ in range(50):
            obs, _, terminated, _, info = env.step(info["static_action"])
            held.append(info["pose_error"])
            assert not terminated
        # the sensed cable tensions are the commanded ones (pull-only motors)
        np.testing.assert_allclose(info["tensions"], info["static_tensions"], rtol=1e-5, atol=1e-5)
        obs, info = env.reset(seed=seed)
        sag = []
        for _ in range(50):
            obs, _, terminated, _, info = env.step(np.zeros(env.action_space.shape, np.float32))
            sag.append(info["pose_error"])
            if terminated:
                break
        assert max(held) < 1e-4, f"seed {seed}: storm_core's tensions let the chain move {max(held):.2e} rad"
        assert sag[-1] > 1e-2 and sag[-1] > 100 * max(held), f"seed {seed}: no sag without tensions"


def test_mechanism_reach_by_commanding_the_target() -> None:
    """The four-bar (planar, gravity along its axes): servo to the target's crank angle and arrive."""
    env = make("storm/Mechanism-v0", model="four-bar")
    u = env.unwrapped
    obs, info = env.reset(seed=5)
    first = info["pose_error"]
    act = u.mechanism.actuated_indices
    action = u.normalized(info["target_q"][act]).astype(np.float32)
    for _ in range(250):
        obs, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    assert first > 0.02 and terminated and info["is_success"] and info["pose_error"] <= 0.02


# The screw analysis along random actuation: DOF and motion type as in the literature (four-bar 1R,
# 3-RPS 1T2R (Hunt), Delta 3T, spherical 3-RRR 3R, Sarrus 1T, planar 3R chain 2T1R) and the observed
# platform twist inside the predicted freedom system (RMS relative residual <= 0.05, storm validate's).
MOBILITY = [("four-bar", 1, "1R"), ("3-rps", 3, "1T2R"), ("delta", 3, "3T"), ("3-rrr-spherical", 3, "3R"),
            ("sarrus", 1, "1T"), ("cable-3r", 3, "2T1R")]


@pytest.mark.parametrize(("model", "dof", "motion"), MOBILITY)
def test_mechanism_env_checks_the_mobility_prediction(model: str, dof: int, motion: str) -> None:
    env = make("storm/Mechanism-v0", model=model)
    _, info = env.reset(seed=1)
    env.action_space.seed(1)
    assert (info["dof"], info["motion_type"]) == (dof, motion)
    residuals = []
    for _ in range(15):
        _, _, terminated, _, info = env.step(env.action_space.sample())
        assert (info["dof"], info["motion_type"]) == (dof, motion) and not info["analysis_stale"]
        assert info["freedoms"].shape == (dof, 6)
        residuals.append(info["twist_residual"])
        if terminated:
            break
    assert math.sqrt(float(np.mean(np.square(residuals)))) <= 0.05


# ---- rendering ---------------------------------------------------------------------------------

@pytest.mark.parametrize("env_id", ENV_IDS)
def test_rendered_frame_has_the_size_and_shows_the_overlays(env_id: str) -> None:
    env = make(env_id, render_mode="rgb_array", width=160, height=120, frame_skip=10)
    plain = make(env_id, render_mode="rgb_array", width=160, height=120, frame_skip=10, overlays=False)
    try:
        assert env.metadata["render_fps"] == pytest.approx(1.0 / (10 * 1e-3))  # frame_skip · timestep
        for e in (env, plain):
            e.reset(seed=0)
            e.step(e.action_space.sample())
        frame, bare = env.render(), plain.render()
        assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8
        assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 20 and frame.std() > 5.0  # not blank
        assert np.mean(np.any(frame != bare, axis=2)) > 0.002  # the screw overlays are drawn
    finally:
        env.close()
        plain.close()


def test_default_render_fps_is_frame_skip_times_timestep() -> None:
    for env_id in ENV_IDS:
        assert make(env_id).metadata["render_fps"] == 50  # 20 × 1 ms


# ---- bad input ---------------------------------------------------------------------------------

BAD = [
    ("storm/Mechanism-v0", {"model": "nope"}, r"model: unknown model 'nope' \(known: four-bar, deployable"),
    ("storm/Mechanism-v0", {"model": 3.0}, "model: expected"),
    ("storm/Mechanism-v0", {"frame_skip": 0}, "frame_skip: must be a positive integer"),
    ("storm/Mechanism-v0", {"width": -1}, "width: must be a positive integer"),
    ("storm/Mechanism-v0", {"camera": "nowhere"}, "camera: .*no camera named 'nowhere'"),
    ("storm/Mechanism-v0", {"camera": (10.0,)}, "camera: expected"),
    ("storm/Mechanism-v0", {"render_mode": "ansi"}, "render_mode: must be None or one of"),
    ("storm/Mechanism-v0", {"target_range": 2.0}, r"target_range: must be in \[0, 1\]"),
    ("storm/Deployment-v0", {"model": "3-rps"}, "model: expected a mechanism with one actuated coordinate"),
    ("storm/Deployment-v0", {"travel": 4.0}, "travel: 4 rad leaves the servo range"),
    ("storm/CableHold-v0", {"model": "3-rps"}, "model: expected a serial chain with cables"),
    ("storm/CableHold-v0", {"wrench_scale": -1.0}, "wrench_scale: must be positive"),
]


@pytest.mark.filterwarnings("ignore:.*not in the possible render_modes:UserWarning")
@pytest.mark.parametrize(("env_id", "kwargs", "message"), BAD)
def test_bad_constructor_input_is_a_value_error_naming_the_argument(env_id: str, kwargs: dict[str, Any],
                                                                     message: str) -> None:
    with pytest.raises(ValueError, match=message):
        make(env_id, **kwargs)


# ---- the step's checks: actions and diverged states -----------------------------------------------

@pytest.mark.parametrize("env_id", ["storm/Mechanism-v0", "storm/Deployment-v0", "storm/CableHold-v0"])
def test_actions_must_be_finite_and_are_clipped_to_their_box(env_id: str) -> None:
    env = make(env_id, analysis=False)
    env.reset(seed=0)
    u = env.unwrapped
    n = env.action_space.shape[0]
    for bad in (np.nan, np.inf, -np.inf):
        action = np.zeros(n)
        action[-1] = bad
        with pytest.raises(ValueError, match="action: must be finite"):
            u.controls(action)
    with pytest.raises(ValueError, match=r"action: expected shape"):
        u.controls(np.zeros(n + 1))
    # finite but far outside the box: every control at an end of its range
    np.testing.assert_array_equal(u.controls(np.full(n, 1e308)), u.ctrl_high)
    np.testing.assert_array_equal(u.controls(np.full(n, -1e308)), u.ctrl_low)


@pytest.mark.parametrize("env_id", ["storm/Mechanism-v0", "storm/Deployment-v0", "storm/CableHold-v0"])
def test_a_diverged_state_ends_the_episode_with_a_finite_observation(env_id: str) -> None:
    env = make(env_id, analysis=False)
    env.reset(seed=0)
    u = env.unwrapped
    assert u.finite()
    u.data.qvel[0] = 1e200  # finite, however large
    assert u.finite()
    u.data.qpos[0] = np.nan
    assert not u.finite()
    q, rates = u.coordinates()
    assert np.all(np.isnan(q)) and np.all(np.isnan(rates))
    obs, reward, terminated, info = u.conclude(u.controls(np.zeros(env.action_space.shape)), 0.0)
    assert info["diverged"] and terminated
    assert np.all(np.isfinite(obs)) and math.isfinite(reward)
