"""Validation by simulation (issue 4): the screw analysis against MuJoCo.

One validation per registered model (short runs), deliberately wrong predictions that must be caught,
the readouts at a simulated state against hand-derived values, the motion pattern (four-bar through a
full crank turn; the change-point four-bar through its flat configuration; the deployable four-bar of
STORM Sec. III-B), and Tsai's 3-UPU condition on the library model.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from negative_controls import assert_added_constraint_caught, assert_dropped_constraint_caught

from storm_core import analyze, library_names
from storm_core.cables import cable_wrench
from storm_core.library import DEPLOY_DEPLOYED, DEPLOY_FOLDED, load_mechanism
from storm_sim import Excitation, build_sim, read_state, validate
from storm_sim.validation import (
    Observation,
    Scale,
    compare,
    mobility_kind,
    motion_pattern,
    observe,
    predict,
    summary_table,
    sweep_path,
)

SHORT = Excitation(seconds=1.0, seeds=(0, 1))


@pytest.fixture(scope="module")
def observations() -> dict[str, Observation]:
    """Observations shared by the wrong-prediction tests (one simulation per model)."""
    return {name: observe(build_sim(load_mechanism(name)), SHORT) for name in ("four-bar", "3-rps", "delta")}


# ---- every registered model validates ------------------------------------------------------------

@pytest.mark.parametrize("name", library_names())
def test_library_model_validates(name: str) -> None:
    result = validate(load_mechanism(name), SHORT)
    assert result.passed, result.report()
    names = {c.name for c in result.checks}
    assert {"freedoms", "span", "work", "closure"} <= names
    span = result.check("span").figures
    # the observed dimension is the registered DOF (literature value of the library entry)
    from storm_core.library import LIBRARY

    dof = LIBRARY[name].expected.dof
    assert int(np.median(result.prediction.dof)) == dof
    assert span["observed_dimensions"].get(str(dof), 0) >= 1
    assert "DISAGREES" not in result.report()


def test_summary_table_has_a_row_per_model() -> None:
    short = Excitation(seconds=0.6, seeds=(0,))
    results = [validate(load_mechanism(n), short) for n in ("four-bar", "sarrus")]
    table = summary_table(results)
    assert table.splitlines()[2].startswith("four-bar") and table.splitlines()[3].startswith("sarrus")
    assert table.count("agrees") == 2


# ---- deliberately wrong predictions are caught -------------------------------------------------

@pytest.mark.parametrize("name", ["four-bar", "3-rps", "delta"])
def test_dropped_constraint_is_caught_by_the_span(name: str, observations: dict[str, Observation]) -> None:
    obs = observations[name]
    right = assert_dropped_constraint_caught(obs)
    # ... while the right prediction passes on the very same simulation
    assert all(c.passed for c in compare(right, obs))


@pytest.mark.parametrize("name", ["four-bar", "3-rps", "delta"])
def test_added_constraint_is_caught_by_work_freedoms_and_span(name: str,
                                                              observations: dict[str, Observation]) -> None:
    assert_added_constraint_caught(observations[name])


def test_an_arbitrary_added_wrench_does_work() -> None:
    """A couple about z on the planar four-bar's coupler does work on its rotation (1R about z): caught."""
    obs = observe(build_sim(load_mechanism("four-bar")), Excitation(seconds=0.6, seeds=(0,)))
    wrong = predict(obs).adding([0, 0, 0, 0, 0, 1.0])
    assert np.all(wrong.dof == 0)
    work = {c.name: c for c in compare(wrong, obs)}["work"]
    assert not work.passed


# ---- readouts at a simulated state -----------------------------------------------------------

def test_readouts_at_a_state_match_hand_values() -> None:
    """cable-2r at q = (0.3, −0.5): joints about z at (0,0) and (0.4 cos 0.3, 0.4 sin 0.3) (Sec. III-D)."""
    mech = load_mechanism("cable-2r")
    sim = build_sim(mech)
    q = np.array([0.3, -0.5])
    data = sim.make_data(q)
    data.qvel[:] = [0.7, -0.2]
    mujoco.mj_forward(sim.model, data)
    out = read_state(sim, data)
    elbow = 0.4 * np.array([math.cos(0.3), math.sin(0.3), 0.0])
    z = np.array([0.0, 0.0, 1.0])
    # joint screws [z; p × z] (eq. 1, zero pitch)
    np.testing.assert_allclose(out.leg_screws[0][0], np.concatenate([z, np.zeros(3)]), atol=1e-12)
    np.testing.assert_allclose(out.leg_screws[0][1], np.concatenate([z, np.cross(elbow, z)]), atol=1e-12)
    # platform (link 2) twist: the joint rates times the joint screws, Σ q̇_j [z; p_j × z]
    expected = 0.7 * np.concatenate([z, np.zeros(3)]) - 0.2 * np.concatenate([z, np.cross(elbow, z)])
    np.testing.assert_allclose(out.platform_twist, expected, atol=1e-12)
    # cable 4 (link 2): anchor (0.8, −0.35); attachment 0.2 m beyond the elbow along link 2, which is turned
    # by q1 + q2 = −0.2 rad
    r12 = np.array([[math.cos(-0.2), -math.sin(-0.2)], [math.sin(-0.2), math.cos(-0.2)]])
    p = np.append(elbow[:2] + r12 @ np.array([0.2, 0.0]), 0.0)
    u = np.array([0.8, -0.35, 0.0]) - p
    u /= np.linalg.norm(u)
    np.testing.assert_allclose(out.cable_lines[3], np.concatenate([u, np.cross(p, u)]), atol=1e-12)
    # and all four agree with storm_core's cable wrenches at q
    anchors = np.array([c.anchor for c in mech.cables])
    np.testing.assert_allclose(out.cable_lines, cable_wrench(anchors, mech.attachment_points(q)).coords,
                               atol=1e-12)
    np.testing.assert_array_equal(out.tensions, np.zeros(4))


def test_scale_makes_power_a_dot_product() -> None:
    """[L ω; v_c] · [m_c / L; f] = f·v + m·ω for any centre and length (eq. 3)."""
    rng = np.random.default_rng(3)
    sc = Scale(rng.standard_normal(3), 0.37)
    t, w = rng.standard_normal(6), rng.standard_normal(6)
    power = t[:3] @ w[3:] + t[3:] @ w[:3]
    assert sc.twists(t) @ sc.wrenches(w) == pytest.approx(power, rel=1e-12)


# ---- motion pattern -------------------------------------------------------------------------

def test_four_bar_turns_its_crank_a_full_revolution() -> None:
    """Grashof crank-rocker (0.12 + 0.40 < 0.35 + 0.28): the crank turns fully, DOF 1 all the way (Fig. 4)."""
    mech = load_mechanism("four-bar")
    path = np.linspace(0.0, 2.0 * math.pi, 49)[:, None]
    pattern = motion_pattern(mech, path, seconds=4.0)
    assert pattern.follows and pattern.changes == ()
    assert np.all(pattern.dof == 1)
    assert pattern.sim_follows, pattern.report()
    assert np.all(pattern.sim_dof == 1)


def test_change_point_four_bar_changes_dof_at_the_flat_configuration() -> None:
    """ground + crank = coupler + rocker (0.40 + 0.12 = 0.36 + 0.16) at crank angle π: all joints on one line,
    DOF 2 (1T1R) there and 1 away from it; the sweep starts at the flat configuration."""
    mech = load_mechanism("four-bar", ground=0.40, crank=0.12, coupler=0.36, rocker=0.16, crank_angle=math.pi)
    path = sweep_path(mech, np.zeros(mech.nq), -0.3, 0.3, 21)
    pattern = motion_pattern(mech, path, simulate=False)
    assert pattern.follows
    assert pattern.dof[0] == 2 and pattern.motion_types[0] == "1T1R"
    assert pattern.changes[0] == (1, 2, 1)
    assert np.all(pattern.dof[1:] == 1)


def test_deployable_deploys_from_folded_to_deployed_in_simulation() -> None:
    """STORM Sec. III-B, Fig. 6: with equal crank elevations the bar deploys. The servo drives crank 1 from
    the folded 150° to the deployed 30° over 4 s; the continuation closes the loops at every point with DOF 1
    (1T) throughout, the simulation tracks the path with the loops holding, and the simulated bar, driven to
    the deployed set point, ends where the kinematics puts it for the crank angle reached: translated by
    c (cos θ − cos 150°) along x and y and c (sin θ − sin 150°) along z (the docstring), not rotated."""
    mech = load_mechanism("deployable-four-bar")
    sim = build_sim(mech)
    travel = DEPLOY_FOLDED - DEPLOY_DEPLOYED
    path = np.linspace(0.0, travel, 41)[:, None]
    pattern = motion_pattern(sim, path, seconds=4.0)
    assert pattern.follows and not pattern.changes, pattern.report()
    assert set(pattern.motion_types) == {"1T"}
    assert pattern.sim_follows, pattern.report()
    assert set(pattern.sim_dof.tolist()) == {1}
    assert mobility_kind(mech)[0] == "full-cycle"
    # the simulated bar itself: hold the deployed set point and read the platform body's pose
    model = sim.model
    data = sim.make_data()
    k = sim.actuators.index(next(a for a in sim.actuators if a not in sim.tendons))
    # the crank's joint limits (elevations π/12 … 11π/12) are the servo's range: it covers the deployment
    lo, hi = model.actuator_ctrlrange[k]
    assert lo <= 0.0 and hi >= travel
    start_pos = data.body(sim.platform).xpos.copy()
    start_rot = data.body(sim.platform).xmat.reshape(3, 3).copy()
    steps = int(4.0 / model.opt.timestep)
    for i in range(steps):
        data.ctrl[k] = travel * min(1.0, (i + 1) / (0.75 * steps))
        mujoco.mj_step(model, data)
    # the servo sags under the bar's weight: compare with the kinematics at the simulated crank angle
    crank = float(data.qpos[model.jnt_qposadr[model.joint("crank1.crank1").id]])
    assert abs(crank - travel) < 0.2
    theta = DEPLOY_FOLDED - crank  # the elevation reached
    du = 0.20 * (math.cos(theta) - math.cos(DEPLOY_FOLDED))
    dz = 0.20 * (math.sin(theta) - math.sin(DEPLOY_FOLDED))
    shift = data.body(sim.platform).xpos - start_pos
    np.testing.assert_allclose(shift, [du, du, dz], atol=1e-3)
    rot = data.body(sim.platform).xmat.reshape(3, 3) @ start_rot.T
    assert float(np.linalg.norm(rot - np.eye(3))) < 1e-2


def test_deployable_first_order_reading_is_mobile_to_first_order_only() -> None:
    """STORM Sec. III-B read literally: with equal crank elevations the two leg 2-systems meet on the
    vertical line L with the same pitch −r cot φ, so the platform has DOF 1 at the assembled configuration.
    The motion is instantaneous only: the loops cannot follow a crank step (the closure error left grows
    with the square of the step), and neither can the simulation."""
    mech = load_mechanism("deployable-four-bar-first-order")
    a = analyze(mech)
    assert a.dof == 1 and a.motion_type == "1R"
    kind, err = mobility_kind(mech)
    assert kind == "first-order"
    errors = []
    for step in (1e-3, 1e-2):
        q = mech.configuration({"crank1.crank1": step})
        errors.append(float(np.max(mech.close(q, max_iter=100).error)))
    assert errors[1] / errors[0] == pytest.approx(100.0, rel=0.2)  # second order in the step
    pattern = motion_pattern(mech, np.linspace(0.0, 0.5, 11)[:, None], seconds=1.5)
    assert pattern.reached == 1 and not pattern.follows
    assert not pattern.sim_follows and pattern.final_error > 0.5
    # the validation agrees: first-order predicted, states off every closed configuration observed
    result = validate(mech, SHORT)
    assert result.passed, result.report()
    assert result.check("finite").figures["mobility"] == "first-order"


@pytest.mark.parametrize(("name", "elevations"), [
    ("deployable-four-bar", (DEPLOY_FOLDED, 2 * math.pi / 3, DEPLOY_FOLDED)),
    ("deployable-four-bar-first-order", (math.pi / 4, math.pi / 3, math.pi / 4)),
    ("deployable-four-bar-first-order", (math.pi / 4, math.pi / 4, math.pi / 3))])
def test_deployable_unequal_elevations_locks(name: str, elevations: tuple[float, float, float]) -> None:
    """Unequal elevations: the crank forces and leg 3's force span all force directions (the deploying
    design), or the 2-systems of legs 1, 2 (or leg 3's 4-system) miss each other (the literal reading): DOF
    0, locked in the analysis, in the continuation and in the simulation."""
    mech = load_mechanism(name, elevations=elevations)
    assert analyze(mech).dof == 0
    assert mobility_kind(mech)[0] == "rigid"
    pattern = motion_pattern(mech, np.linspace(0.0, 0.5, 11)[:, None], seconds=1.5)
    assert pattern.reached == 1 and pattern.dof[0] == 0
    assert not pattern.sim_follows and pattern.final_error > 0.5
    result = validate(mech, Excitation(seconds=0.8, seeds=(0,)))
    assert result.passed, result.report()
    span = result.check("span").figures
    assert span["observed_dimensions"] == {"0": span["probed"]}


# ---- Tsai's 3-UPU --------------------------------------------------------------------------

def test_library_3upu_satisfies_tsais_condition_and_only_translates() -> None:
    """Tsai 1996 / Tsai & Joshi 2000: in every leg the two intermediate U axes are parallel and the two outer
    ones are parallel; then each leg's constraint is a couple and the platform cannot rotate. Checked on the
    joint screws at closed configurations along a motion, and in simulation under gravity."""
    mech = load_mechanism("3-upu")
    act = mech.actuated_indices
    path = np.array([[0.0, 0.0, 0.0], [0.02, -0.01, 0.015], [0.04, 0.03, -0.02], [-0.03, 0.01, 0.04]])
    qs = mech.follow(path)
    for q in qs:
        for leg in mech.leg_screws(q):  # rows: U1 (a, c), P, U2 (c, a)
            w = leg[:, :3]
            assert np.linalg.norm(np.cross(w[1], w[3])) < 1e-9  # intermediate axes parallel
            assert np.linalg.norm(np.cross(w[0], w[4])) < 1e-9  # outer axes parallel
        np.testing.assert_allclose(mech.end_displacement(q)[:3, :3], np.eye(3), atol=1e-9)
        assert analyze(mech, q).motion_type == "3T"
    assert act.size == 3
    sim = build_sim(mech)
    data = sim.make_data()
    for _ in range(2000):  # 2 s under gravity, servos holding
        mujoco.mj_step(sim.model, data)
    platform = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_BODY, sim.platform)
    rot = np.array(data.xmat[platform]).reshape(3, 3)
    angle = math.acos(min(1.0, (np.trace(rot) - 1.0) / 2.0))
    assert angle < 1e-4  # the weld compliance only (gaps ~1e-8 m)
