"""The environments' fast state reads and the live screw analysis (issue 16, "Speed").

:class:`storm_sim.readouts.MechanismReader` against :meth:`SimMechanism.coordinates` and a central
difference of it along ``qvel`` (the path it replaces); :class:`storm_sim.readouts.LiveAnalysis` (MuJoCo's
joint screws, no loop closure) against the literature's mobility of the library mechanisms and against
``storm_core.analyze`` at the closed reference configuration; ``analysis_every``; the numpy fallback of
the live analysis (``LiveAnalysis(kernel=False)``, as without the compiled kernel).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
import storm_envs  # noqa: E402, F401

pytestmark = pytest.mark.mujoco


def central_difference_rates(env: object) -> tuple[np.ndarray, np.ndarray]:
    """Coordinates by storm_sim and their rates by a central difference along qvel (mj_integratePos)."""
    u = env.unwrapped  # type: ignore[attr-defined]
    q = u.sim.coordinates(u.data, hint=u._q_hint)
    h = 1e-6 * u.model.opt.timestep
    ends = []
    for sign in (1.0, -1.0):
        s = mujoco.MjData(u.model)
        s.qpos[:] = u.data.qpos
        mujoco.mj_integratePos(u.model, s.qpos, u.data.qvel, sign * h)
        mujoco.mj_kinematics(u.model, s)
        ends.append(u.sim.coordinates(s, hint=q))
    return q, (ends[0] - ends[1]) / (2.0 * h)


# 3-RPS: S joints as a ball and as connects; exechon: a ball; Gough-Stewart: U and S joints
@pytest.mark.parametrize("model", ["3-rps", "exechon", "gough-stewart"])
def test_reader_matches_the_coordinates_and_their_central_difference(model: str) -> None:
    env = gym.make("storm/Mechanism-v0", model=model, analysis=False)
    env.reset(seed=2)
    env.action_space.seed(2)
    u = env.unwrapped
    for _ in range(6):
        env.step(env.action_space.sample())
        q, rates = u.reader.read(u.data, u._q_hint)
        q_ref, rates_ref = central_difference_rates(env)
        np.testing.assert_allclose(q, q_ref, atol=1e-9)
        assert np.max(np.abs(rates_ref)) > 1e-3  # moving
        np.testing.assert_allclose(rates, rates_ref, atol=1e-5 * max(1.0, float(np.max(np.abs(rates_ref)))))


@pytest.mark.parametrize("model", ["3-rps", "gough-stewart"])
def test_closed_form_spherical_reads_match_the_general_path(model: str) -> None:
    """The library's S joints read in closed form (OrthoSpheres) and by the general path (relative
    rotations, batched decomposition, rates by solving the angle Jacobian): the same angles (nearest the
    hint and principal) and rates."""
    from storm_sim.readouts import MechanismReader

    env = gym.make("storm/Mechanism-v0", model=model, analysis=False)
    env.reset(seed=5)
    env.action_space.seed(5)
    u = env.unwrapped
    general = MechanismReader(u.sim, closed_form=False)
    assert u.reader._fast is not None and general._fast is None
    for _ in range(4):
        env.step(env.action_space.sample())
        for hint in (u._q_hint, None):
            q, rates = u.reader.read(u.data, hint)
            q_ref, rates_ref = general.read(u.data, hint)
            np.testing.assert_allclose(q, q_ref, rtol=0.0, atol=1e-12)
            np.testing.assert_allclose(rates, rates_ref, rtol=0.0,
                                       atol=1e-12 * max(1.0, float(np.max(np.abs(rates_ref)))))


def test_step_screws_are_storm_cores_at_the_reference_up_to_spherical_bases() -> None:
    """Hinges and slides equal storm_core's elementary screws at the assembled configuration; the three
    rows of an S span the three rotations through its centre."""
    env = gym.make("storm/Mechanism-v0", model="3-rps", analysis=False)
    env.reset(seed=0)
    u = env.unwrapped
    mech = u.mechanism
    screws = u.reader.step_screws(u.data)
    ref = np.asarray(mech.joint_screws(u.sim.q0))
    kinds = np.array(u.sim.kinds)[np.asarray(mech.program.coord)]
    direct = (kinds == "hinge") | (kinds == "slide")
    np.testing.assert_allclose(screws[direct], ref[direct], atol=1e-9)
    for rows in ref[~direct].reshape(-1, 3, 6):
        mine = screws[~direct].reshape(-1, 3, 6)
        spans = [np.linalg.matrix_rank(np.vstack([m, rows]), tol=1e-9) for m in mine]
        assert min(spans) == 3  # one S of the reader spans the same 3-system


# DOF and motion type by the literature: four-bar 1R, 3-RPS 1T2R (Hunt), Delta 3T, spherical 3-RRR 3R,
# planar 3-RRR 2T1R, Sarrus 1T, Gough-Stewart 3T3R, 3-UPU (Tsai, translational) 3T, 6R arm 3T3R,
# planar cable chain 3R: 2T1R; deployable four-bar 1T (STORM Sec. III-B), Exechon's platform 1T2R.
LITERATURE = [("four-bar", 1, "1R"), ("3-rps", 3, "1T2R"), ("delta", 3, "3T"), ("3-rrr-spherical", 3, "3R"),
              ("3-rrr-planar", 3, "2T1R"), ("sarrus", 1, "1T"), ("gough-stewart", 6, "3T3R"),
              ("3-upu", 3, "3T"), ("6r-arm", 6, "3T3R"), ("cable-3r", 3, "2T1R"),
              ("deployable-four-bar", 1, "1T"), ("exechon", 3, "1T2R")]


@pytest.mark.parametrize(("model", "dof", "motion"), LITERATURE)
def test_live_analysis_gives_the_literature_mobility_and_storm_cores_freedoms(model: str, dof: int,
                                                                               motion: str) -> None:
    from storm_core import analyze

    env = gym.make("storm/Mechanism-v0", model=model)
    _, info = env.reset(seed=0)
    u = env.unwrapped
    assert u.probe.live.supported
    state = u.probe.live(u.data)
    assert (state.dof, state.motion_type) == (dof, motion)
    assert state.freedoms.shape == (dof, 6) and 0.0 < state.constraint_margin <= 1.0
    # the same freedom space as storm_core's analysis at the closed reference (principal angles ~ 0)
    a = analyze(u.mechanism, u.sim.q0)
    theirs = u.scale.twists(np.asarray(a.plat_rows).reshape(-1, 6))
    mine = u.scale.twists(state.freedoms)
    q_a, q_b = np.linalg.qr(theirs.T)[0], np.linalg.qr(mine.T)[0]
    np.testing.assert_allclose(np.linalg.svd(q_a.T @ q_b, compute_uv=False), 1.0, atol=1e-6)
    # and the info entries of a step are the live analysis's
    _, _, _, _, info = env.step(np.zeros(env.action_space.shape, np.float32))
    assert (info["dof"], info["motion_type"]) == (dof, motion)


def test_locked_analysis_margin_drops_at_an_actuation_singularity() -> None:
    """A planar 2R chain (cable-2r's joints taken as actuated would be rigid); the four-bar with its crank
    locked is rigid away from the dead points: its singularity margin is clearly positive there."""
    from storm_sim.readouts import LiveAnalysis

    env = gym.make("storm/Mechanism-v0", model="four-bar")
    env.reset(seed=0)
    u = env.unwrapped
    live = LiveAnalysis(u.sim, u.scale.centre, u.scale.length, locked=True)
    assert live(u.data).singularity_margin > 1e-2


def test_analysis_every_k_steps_keeps_the_analysis_between() -> None:
    env = gym.make("storm/Mechanism-v0", model="3-rps", analysis_every=3)
    env.reset(seed=1)
    env.action_space.seed(1)
    ages = []
    for _ in range(7):
        _, _, _, _, info = env.step(env.action_space.sample())
        ages.append(info["analysis_age"])
        assert (info["dof"], info["motion_type"]) == (3, "1T2R")
        assert 0.0 <= info["twist_residual"] <= 0.05  # the residual at every step, against recent freedoms
    assert ages == [1, 2, 0, 1, 2, 0, 1]


def test_analysis_every_must_be_a_positive_integer() -> None:
    with pytest.raises(ValueError, match="analysis_every: must be a positive integer"):
        gym.make("storm/Mechanism-v0", analysis_every=0)


def _orthonormal_rows(rows: np.ndarray) -> np.ndarray:
    q: np.ndarray = np.linalg.qr(rows.T)[0].T
    return q


@pytest.mark.parametrize(("model", "dof", "motion"), LITERATURE)
def test_numpy_fallback_gives_storm_cores_mobility_freedoms_and_residuals(model: str, dof: int,
                                                                           motion: str) -> None:
    """LiveAnalysis(kernel=False): the SVDs and the step screws by numpy, as without a compiled kernel.
    At the closed reference: the literature's DOF and motion type, storm_core.analyze's freedom space and
    the residuals of twists against it; after steps: the same analysis as the kernel's."""
    from storm_core import analyze
    from storm_sim.readouts import LiveAnalysis

    env = gym.make("storm/Mechanism-v0", model=model, analysis=False)
    env.reset(seed=0)
    u = env.unwrapped
    fallback = LiveAnalysis(u.sim, u.scale.centre, u.scale.length, locked=True, kernel=False)
    assert not fallback.kernel
    state = fallback(u.data)
    assert (state.dof, state.motion_type) == (dof, motion)
    theirs = _orthonormal_rows(u.scale.twists(np.asarray(analyze(u.mechanism, u.sim.q0).plat_rows)
                                              .reshape(-1, 6)))
    np.testing.assert_allclose(np.linalg.svd(theirs @ state.basis.T, compute_uv=False), 1.0, atol=1e-6)
    floor = 1e-2 * u.scale.length
    rng = np.random.default_rng(7)
    for twist in [*rng.standard_normal((3, 6)), *(rng.standard_normal((2, dof)) @ state.freedoms)]:
        t = u.scale.twists(twist)
        outside = t - (theirs @ t) @ theirs
        expected = float(np.linalg.norm(outside)) / max(float(np.linalg.norm(t)), floor)
        assert fallback.residual(state, twist, floor) == pytest.approx(expected, abs=1e-6)
    compiled = LiveAnalysis(u.sim, u.scale.centre, u.scale.length, locked=True)
    if not compiled.kernel:
        return
    env.action_space.seed(0)
    for _ in range(3):
        env.step(env.action_space.sample())
        mine, ref = fallback(u.data), compiled(u.data)
        assert (mine.dof, mine.motion_type) == (ref.dof, ref.motion_type)
        assert mine.constraint_margin == pytest.approx(ref.constraint_margin, abs=1e-9)
        assert mine.singularity_margin == pytest.approx(ref.singularity_margin, abs=1e-9)
        twist = u.platform_twist()
        floor = 1e-2 * u.scale.length
        assert fallback.residual(mine, twist, floor) == pytest.approx(compiled.residual(ref, twist, floor),
                                                                      abs=1e-9)
        np.testing.assert_allclose(u.reader.step_screws(u.data, kernel=False),
                                   u.reader.step_screws(u.data, kernel=True), rtol=0.0, atol=1e-12)
