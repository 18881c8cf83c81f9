"""The tasks that use the screw theory (issue 16): tracking a motion pattern inside the predicted freedom
space (``storm/Track-v0``), keeping away from singularities (``storm/Singularity-v0``) and a cable chain
holding a moving target with pull-only tensions (``storm/CableTrack-v0``)."""

from __future__ import annotations

import math

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
import storm_envs  # noqa: E402, F401
from gymnasium.utils import seeding  # noqa: E402

pytestmark = [pytest.mark.mujoco, pytest.mark.filterwarnings("ignore:.*infinity.*:UserWarning")]


# ---- Track-v0 ------------------------------------------------------------------------------------

def test_track_reference_lies_in_the_predicted_freedoms_and_the_outside_part_is_penalized() -> None:
    env = gym.make("storm/Track-v0")
    obs, info = env.reset(seed=0)
    u = env.unwrapped
    projector = obs[32:68].reshape(6, 6)
    np.testing.assert_allclose(obs[26:32], u.direction)
    assert (info["dof"], info["motion_type"]) == (3, "1T2R")  # 3-RPS (Hunt)
    # the freedoms' projector: symmetric, idempotent, trace = DOF, the same as from any other basis
    np.testing.assert_allclose(projector, projector.T, atol=1e-12)
    np.testing.assert_allclose(projector @ projector, projector, atol=1e-9)
    assert np.trace(projector) == pytest.approx(3.0, abs=1e-9)
    basis = u.probe.state.basis
    mixed = np.linalg.qr((np.array([[2.0, 1.0, 0.0], [0.0, -1.0, 3.0], [1.0, 0.0, 1.0]]) @ basis).T)[0].T
    np.testing.assert_allclose(mixed.T @ mixed, projector, atol=1e-9)
    # the pattern's direction: P g / |P g|, g the seed's first standard normal 6-vector (basis-free)
    g = seeding.np_random(0)[0].standard_normal(6)
    np.testing.assert_allclose(u.direction, projector @ g / np.linalg.norm(projector @ g), atol=1e-9)
    # the reference twist (scaled) is a combination of the freedoms
    t = u.probe.live.scaled_twist(u.reference_twist(0.5))
    assert np.linalg.norm(t) > 0 and np.linalg.norm(t - basis.T @ (basis @ t)) < 1e-9 * np.linalg.norm(t)
    # a command along the freedoms is executed whole; along a constraint direction (orthogonal to the
    # freedoms) it is all outside: reported and penalized by its size
    inside = (basis[0] / np.max(np.abs(basis[0]))).astype(np.float32)
    _, _, _, _, info = env.step(inside)
    assert info["outside_share"] < 1e-6 and info["reward_outside"] == pytest.approx(0.0, abs=1e-6)
    env.reset(seed=0)
    complement = np.linalg.svd(basis)[2][3]  # a unit row orthogonal to the three freedoms
    action = (complement / np.max(np.abs(complement))).astype(np.float32)
    _, _, _, _, info = env.step(action)
    command = u.command_speed * np.linalg.norm(action.astype(float))
    assert info["outside_share"] == pytest.approx(1.0, abs=1e-6)
    assert info["reward_outside"] == pytest.approx(-command / u.command_speed, rel=1e-6)


def test_track_controller_follows_the_pattern_better_than_holding_still() -> None:
    errors = {}
    for name in ("controller", "still"):
        env = gym.make("storm/Track-v0", max_episode_steps=100)
        env.reset(seed=1)
        err = []
        for _ in range(100):
            a = env.unwrapped.tracking_action() if name == "controller" else np.zeros(6, np.float32)
            _, _, terminated, truncated, info = env.step(a)
            err.append(info["tracking_error"])
            assert info["twist_residual"] < 0.05  # the platform moves inside the predicted freedoms
            if terminated or truncated:
                break
        errors[name] = float(np.mean(err))
    assert errors["controller"] < 0.5 * errors["still"], errors


# ---- Singularity-v0 ------------------------------------------------------------------------------

@pytest.mark.parametrize("model", ["3-rrr-planar", "3-rps"])
def test_singularity_margins_are_observed_and_shape_the_reward(model: str) -> None:
    env = gym.make("storm/Singularity-v0", model=model)
    obs, info = env.reset(seed=0)
    nq = env.unwrapped.mechanism.nq
    assert obs.shape == (2 * nq + 22,)
    assert obs[-2] == info["singularity_margin"] and obs[-1] == info["constraint_margin"]
    assert 0.0 < info["singularity_margin"] <= 1.0 and not info["singular"]  # the assembled pose is regular
    _, reward, _, _, info = env.step(np.zeros(env.action_space.shape, np.float32))
    smaller = min(info["singularity_margin"], info["constraint_margin"])
    assert info["reward_margin"] == pytest.approx(-max(0.0, 1.0 - smaller / 0.1))
    assert reward == pytest.approx(info["reward_pose"] + info["reward_ctrl"] + info["reward_margin"])


def test_singularity_entered_ends_the_episode() -> None:
    env = gym.make("storm/Singularity-v0", singular_margin=0.999)  # every real configuration is "singular"
    env.reset(seed=0)
    _, _, terminated, _, info = env.step(np.zeros(3, np.float32))
    assert terminated and info["singular"]


@pytest.mark.parametrize("q5", [math.pi / 2, -math.pi / 2])
def test_singularity_margin_vanishes_at_the_6r_arms_wrist_singularity(q5: float) -> None:
    """Hand-derived: the 6R arm's wrist is spherical (joint 4 along x, joint 5 along y, joint 6 along −z,
    all through the wrist centre (0.432, 0, 1.092) m at the reference). Joint 5 at ±π/2 turns joint 6's axis
    to Rot_y(±π/2)(−z) = ∓x through the same centre: joints 4 and 6 on one line, the six joint twists of
    rank 5, σ₆ / σ₁ = 0 and DOF 5. Joint 5 at ±π/2 ∓ 0.3 rad is regular; a step from the singular pose (the
    servos sag it about 0.03 rad) stays within a 0.05 margin of it, and the episode ends there."""
    env = gym.make("storm/Singularity-v0", model="6r-arm", singular_margin=0.05)
    env.reset(seed=0)
    u = env.unwrapped
    q = np.array(u.sim.q0, dtype=float)
    for angle, singular in ((q5 - math.copysign(0.3, q5), False), (q5, True)):
        q[4] = angle
        u.set_state(q)
        state = u.probe.live(u.data)
        if singular:
            assert state.singularity_margin < 1e-9 and state.dof == 5
        else:
            assert state.singularity_margin > 0.05 and state.dof == 6
    hold = u.normalized(u.data.ctrl).astype(np.float32)  # the servos' set points at the singular pose
    _, _, terminated, _, info = env.step(hold)
    assert info["singularity_margin"] < 0.05 and info["singular"] and terminated


# ---- CableTrack-v0 -------------------------------------------------------------------------------

@pytest.mark.parametrize("model", ["cable-2r", "cable-3r"])
def test_cable_track_force_closure_margin_is_storm_cores_at_the_simulated_state(model: str) -> None:
    env = gym.make("storm/CableTrack-v0", model=model)
    obs, info = env.reset(seed=0)
    u = env.unwrapped
    n = u.mechanism.nq
    assert obs.shape == (5 * n + 7,)
    for _ in range(5):
        q = u.coordinates()[0]
        # MuJoCo's tendons and joint axes against storm_core's kinematics of the chain at the same q
        assert obs[-1] == pytest.approx(u.mechanism.force_closure(q).margin, abs=1e-6)
        obs, _, terminated, _, info = env.step(info["static_action"])
        if terminated:
            break
    q_t, rate_t = u.target(u.time)
    np.testing.assert_allclose(obs[3 * n + 6:4 * n + 6], q_t)
    np.testing.assert_allclose(obs[4 * n + 6:5 * n + 6], rate_t)
    # the target: amplitude 0.15 rad, period 2 s, joint j phased by 2π j / n
    t = u.time
    np.testing.assert_allclose(q_t - u.q_home, [0.15 * math.sin(math.pi * t + 2 * math.pi * j / n)
                                                for j in range(n)])


# ---- the documentation ---------------------------------------------------------------------------

def test_docs_envs_md_is_the_environments_pages() -> None:
    """docs/envs.md holds every environment's page (its docstring: spaces, rewards, episode end) as
    ``python -m storm_envs._doc docs/envs.md`` writes it."""
    from pathlib import Path

    from storm_envs import ENV_IDS
    from storm_envs._doc import text

    doc = (Path(__file__).resolve().parent.parent / "docs" / "envs.md").read_text(encoding="utf-8")
    assert doc == text(), "docs/envs.md is stale: run python -m storm_envs._doc docs/envs.md"
    for env_id in ENV_IDS:
        assert f"## `{env_id}`" in doc


# ---- any model by argument -----------------------------------------------------------------------

def test_new_tasks_take_a_mechanism_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from storm_core import save_mechanism
    from storm_core.library import load_mechanism

    path = save_mechanism(load_mechanism("delta"), tmp_path / "delta.xml")
    env = gym.make("storm/Track-v0", model=path)
    _, info = env.reset(seed=0)
    assert (info["dof"], info["motion_type"]) == (3, "3T")  # the Delta translates (Clavel)
    env = gym.make("storm/Singularity-v0", model=str(path))
    assert env.observation_space.shape == (2 * 21 + 22,)
    path = save_mechanism(load_mechanism("cable-3r"), tmp_path / "cable-3r.xml")
    assert gym.make("storm/CableTrack-v0", model=path).observation_space.shape == (5 * 3 + 7,)
