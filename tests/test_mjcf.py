"""MuJoCo models built from storm_core mechanisms (storm_sim.model._mjcf): joint mapping, screw readouts
against the mechanism's product of exponentials, loop closure under random actuation, cables, and
the menagerie folders in assets/."""

from __future__ import annotations

import functools
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from text_compare import assert_same_text

from storm_core import Cable, Joint, Mechanism, SubLoop, library_names
from storm_core.library import LIBRARY, load_mechanism
from storm_sim.model import (
    SimMechanism,
    build_sim,
    closure_gaps,
    menagerie_folders,
    random_controls,
    random_rollout,
    sim_leg_screws,
    warning_counts,
)
from storm_sim.model._mjcf import spherical_angles

pytestmark = [pytest.mark.mujoco, pytest.mark.numerics]

ASSETS = Path(__file__).resolve().parent.parent / "assets"
Z = [0.0, 0.0, 1.0]
#: Loop-closure gap allowed during a random-actuation rollout (issue 4).
GAP_TOL = 1e-4


# ---- mechanisms built here ----------------------------------------------------------------------

def four_bar() -> Mechanism:
    """Planar four-bar of the notes (STORM Sec. III-A): A = 0, B = (1, 2), C = (4, 2.5), D = (3.5, 0)."""
    return Mechanism.loop([Joint.revolute([0, 0, 0], Z, name="crank", actuated=True),
                           Joint.revolute([1, 2, 0], Z), Joint.revolute([4, 2.5, 0], Z),
                           Joint.revolute([3.5, 0, 0], Z)], platform_link=2, name="four-bar")


def rps() -> Mechanism:
    """3-RPS (Hunt 1983): R tangent to the base circle, P along the leg, S on the platform."""
    legs = []
    for k in range(3):
        t = 2 * np.pi * k / 3
        b = np.array([np.cos(t), np.sin(t), 0.0])
        p = 0.5 * b + [0, 0, 1.0]
        legs.append([Joint.revolute(b, [-np.sin(t), np.cos(t), 0]),
                     Joint.prismatic(b, p - b, actuated=True), Joint.spherical(p)])
    return Mechanism.parallel(legs=legs, name="3-RPS")


def delta_like() -> Mechanism:
    """Delta-like legs R (actuated) - R - parallelogram of four R (a sub-loop) - R."""
    legs = []
    for k in range(3):
        t = 2 * np.pi * k / 3
        c = np.array([np.cos(t), np.sin(t), 0.0])
        u = np.array([-np.sin(t), np.cos(t), 0.0])
        a = 0.4 * c
        e = a + 0.5 * c
        f = e + np.array([0, 0, -0.8]) - 0.2 * c
        n = np.cross(f - e, u)
        n /= np.linalg.norm(n)
        pa = SubLoop.of([Joint.revolute(e + 0.1 * u, n), Joint.revolute(f + 0.1 * u, n)],
                        [Joint.revolute(e - 0.1 * u, n), Joint.revolute(f - 0.1 * u, n)], name="Pa")
        legs.append([Joint.revolute(a, u, actuated=True), Joint.revolute(e, u), pa, Joint.revolute(f, u)])
    return Mechanism.parallel(legs=legs, name="delta-like")


def cable_chain() -> Mechanism:
    """2R chain with four cables (STORM Fig. 9c), in the plane z = 0."""
    return Mechanism.serial([Joint.revolute([0, 0, 0], Z), Joint.revolute([1, 0, 0], Z)],
                            cables=[Cable([-0.5, 1, 0], [0.5, 0, 0], link=1, name="c1"),
                                    Cable([-0.5, -1, 0], [0.5, 0, 0], link=1, name="c2"),
                                    Cable([1.5, 1, 0], [1.8, 0, 0], link=2, name="c3"),
                                    Cable([1.5, -1, 0], [1.8, 0, 0], link=2, name="c4")], name="2R-cables")


def every_kind(order: str) -> Mechanism:
    """A spatial loop through the base with one joint of each kind in ``order`` (R P H C U S E):
    leg 2 holds the last three joints inverted, so inverted multi-DOF joints are covered too."""
    angles = np.linspace(0, 2 * np.pi, 7)[:-1]
    pts = [np.array([math.cos(t), math.sin(t), 0.2 * math.sin(3 * t)]) for t in angles]
    make = {
        "R": lambda p: Joint.revolute(p, [0.5, 0.5, 1.0], name="r"),
        "P": lambda p: Joint.prismatic(p, [0.3, 1.0, 0.2], name="p"),
        "H": lambda p: Joint.helical(p, [0.2, 0.3, 1.0], 0.05, name="h"),
        "C": lambda p: Joint.cylindrical(p, [1.0, 0.1, 0.3], name="c"),
        "U": lambda p: Joint.universal(p, [0, 0, 1.0], [1.0, 0.2, 0], name="u"),
        "S": lambda p: Joint.spherical(p, name="s"),
        "E": lambda p: Joint.planar(p, [0.1, 0.2, 1.0], name="e"),
    }
    joints = [make[k](pts[i]) for i, k in enumerate(order)]
    return Mechanism.loop(joints, platform_link=3, name=f"loop-{order}")


HAND = {"four-bar-notes": four_bar, "3-RPS": rps, "delta-like": delta_like, "2R-cables": cable_chain,
        "loop-HCUEPS": lambda: every_kind("HCUEPS"), "loop-SEPUCH": lambda: every_kind("SEPUCH"),
        "loop-RUCHES": lambda: every_kind("RUCHES")}


def mechanism(name: str) -> Mechanism:
    return HAND[name]() if name in HAND else load_mechanism(name)


@functools.cache
def sim_of(name: str, spherical: str = "ball") -> SimMechanism:
    return build_sim(mechanism(name), spherical=spherical)  # type: ignore[arg-type]


def closed_configuration(mech: Mechanism, seed: int, spread: float = 0.05) -> np.ndarray:
    """A closed configuration near the reference: random coordinates, then every one solved."""
    rng = np.random.default_rng(seed)
    res = mech.close(rng.uniform(-spread, spread, mech.nq), fixed=[], max_iter=100)
    assert bool(res.converged)
    return np.asarray(res.q)


# ---- joint mapping ------------------------------------------------------------------------------

def _joint(model: mujoco.MjModel, name: str) -> tuple[str, np.ndarray, int]:
    jid = model.joint(name).id
    kinds = {0: "free", 1: "ball", 2: "slide", 3: "hinge"}
    return kinds[int(model.jnt_type[jid])], np.array(model.jnt_axis[jid]), int(model.jnt_bodyid[jid])


def test_joint_kinds_become_hinges_slides_and_balls() -> None:
    """R hinge, P slide, S ball, U two hinges, C hinge + slide, H hinge + coupled slide, E two slides and a
    hinge: each multi-DOF joint in one body, in its elementary order, axes as given."""
    p = np.array([0.1, 0.2, 0.3])
    a, b = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    joints = [Joint.revolute(p, Z, name="R"), Joint.prismatic(p, a, name="P"),
              Joint.helical(p, a, 0.02, name="H"), Joint.cylindrical(p, b, name="C"),
              Joint.universal(p, a, b, name="U"), Joint.planar(p, Z, u=a, name="E"),
              Joint.spherical(p, name="S")]
    sim = build_sim(Mechanism.serial(joints, name="kinds"))
    m = sim.model
    assert _joint(m, "R")[0] == "hinge" and np.allclose(_joint(m, "R")[1], Z)
    assert _joint(m, "P")[0] == "slide" and np.allclose(_joint(m, "P")[1], a)
    assert [_joint(m, n)[0] for n in ("H", "H:slide")] == ["hinge", "slide"]
    assert [_joint(m, n)[0] for n in ("C[0]", "C[1]")] == ["hinge", "slide"]
    assert [_joint(m, n)[0] for n in ("U[0]", "U[1]")] == ["hinge", "hinge"]
    assert np.allclose(_joint(m, "U[0]")[1], a) and np.allclose(_joint(m, "U[1]")[1], b)
    assert [_joint(m, n)[0] for n in ("E[0]", "E[1]", "E[2]")] == ["slide", "slide", "hinge"]
    assert np.allclose(_joint(m, "E[0]")[1], a) and np.allclose(_joint(m, "E[1]")[1], np.cross(Z, a))
    assert _joint(m, "S")[0] == "ball"
    for group in (("H", "H:slide"), ("C[0]", "C[1]"), ("U[0]", "U[1]"), ("E[0]", "E[1]", "E[2]")):
        assert len({_joint(m, n)[2] for n in group}) == 1  # one body per joint
    # the helical slide follows the hinge: joint equality slide = 0 + pitch * hinge
    eq = m.equality("H:pitch")
    assert int(m.eq_type[eq.id]) == int(mujoco.mjtEq.mjEQ_JOINT)
    assert np.allclose(m.eq_data[eq.id, :5], [0.0, 0.02, 0.0, 0.0, 0.0])
    assert m.eq_obj1id[eq.id] == m.joint("H:slide").id and m.eq_obj2id[eq.id] == m.joint("H").id


def test_inverted_joint_gets_negated_axes_and_keeps_its_coordinate() -> None:
    """Mechanism.loop inverts leg 2: the MuJoCo hinge turns about −axis, its qpos the loop coordinate."""
    sim = sim_of("four-bar-notes")
    assert np.allclose(sim.model.jnt_axis[sim.model.joint("R4").id], [0, 0, -1])
    assert np.allclose(sim.model.jnt_axis[sim.model.joint("crank").id], [0, 0, 1])


def test_joint_names_and_addresses_follow_the_coordinates() -> None:
    mech = every_kind("HCUEPS")
    sim = sim_of("loop-HCUEPS")
    q = closed_configuration(mech, 1)
    data = sim.make_data(q)
    for i, c in enumerate(mech.coordinates):
        if sim.kinds[i] in ("hinge", "slide"):
            assert sim.joints[i] == c.name
            assert data.qpos[sim.qpos_address[i]] == pytest.approx(q[i], abs=0.0)
            assert sim.qvel_address[i] == sim.model.jnt_dofadr[sim.model.joint(c.name).id]
        else:
            assert sim.kinds[i] == "ball" and sim.joints[i] == c.joint
    assert sim.platform == mech.link_names[3]


def test_spherical_joint_closing_a_leg_is_a_connect_at_its_centre() -> None:
    sim = sim_of("3-RPS")
    m = sim.model
    assert sim.closures == ("leg2.S3:connect", "leg3.S3:connect")
    for name, k in zip(sim.closures, (1, 2), strict=True):
        eq = m.equality(name)
        assert int(m.eq_type[eq.id]) == int(mujoco.mjtEq.mjEQ_CONNECT)
        assert m.body(int(m.eq_obj2id[eq.id])).name == "platform"
        t = 2 * np.pi * k / 3
        centre = 0.5 * np.array([np.cos(t), np.sin(t), 0.0]) + [0, 0, 1.0]
        data = sim.make_data()
        b1 = int(m.eq_obj1id[eq.id])
        assert np.allclose(data.xpos[b1] + data.xmat[b1].reshape(3, 3) @ m.eq_data[eq.id, :3], centre)
    assert [sim.kinds[i] for i in range(sim.mechanism.nq)].count("connect") == 6


# ---- screws and coordinates at closed configurations ----------------------------------------------

SCREW_CASES = [*library_names(), *HAND]


@pytest.mark.parametrize("spherical", ["ball", "hinges"])
@pytest.mark.parametrize("name", SCREW_CASES)
def test_leg_screws_from_mujoco_equal_the_mechanism_screws(name: str, spherical: str) -> None:
    """At a closed configuration q, the screws read from xanchor/xaxis equal mechanism.leg_screws(q)."""
    mech = mechanism(name)
    q = closed_configuration(mech, seed=len(name))
    sim = sim_of(name, spherical)
    data = sim.make_data(q)
    got = sim_leg_screws(sim, data)
    want = mech.leg_screws(q)
    assert [g.shape for g in got] == [w.shape for w in want]
    for g, w in zip(got, want, strict=True):
        np.testing.assert_allclose(g, w, atol=1e-12)
    np.testing.assert_allclose(sim.coordinates(data), q, atol=1e-12)
    assert sim.closure_gaps(data).max_distance < 1e-9


def test_the_assembled_keyframe_is_the_closed_configuration() -> None:
    mech = four_bar()
    q = mech.configuration({"crank": 0.3})
    sim = build_sim(mech, q)
    closed = mech.close(q).q
    np.testing.assert_allclose(sim.q0, closed, atol=0.0)
    assert sim.q0[0] == 0.3  # the actuated coordinate is held
    data = sim.make_data()
    np.testing.assert_allclose(data.qpos, sim.qpos(closed), atol=0.0)
    assert data.ctrl[0] == pytest.approx(0.3)  # the servo holds the assembled crank angle
    gaps = sim.closure_gaps(data)
    assert gaps.max_distance < 1e-12 and gaps.max_angle < 1e-12


def test_spherical_angles_invert_the_tait_bryan_product() -> None:
    """R = Rx(a) Ry(b) Rz(c) for an S about x, y, z; the inverted S has the transposed rotation."""
    def rx(t: float) -> np.ndarray:
        return np.array([[1, 0, 0], [0, math.cos(t), -math.sin(t)], [0, math.sin(t), math.cos(t)]])

    def ry(t: float) -> np.ndarray:
        return np.array([[math.cos(t), 0, math.sin(t)], [0, 1, 0], [-math.sin(t), 0, math.cos(t)]])

    def rz(t: float) -> np.ndarray:
        return np.array([[math.cos(t), -math.sin(t), 0], [math.sin(t), math.cos(t), 0], [0, 0, 1]])

    s = Joint.spherical([0.0, 0.0, 0.0])
    for a, b, c in [(0.3, -0.4, 1.2), (-2.5, 1.1, 3.0), (0.0, 0.0, 0.0)]:
        r = rx(a) @ ry(b) @ rz(c)
        np.testing.assert_allclose(spherical_angles(s, r), [a, b, c], atol=1e-12)
        np.testing.assert_allclose(spherical_angles(s.inverse(), r.T), [a, b, c], atol=1e-12)
    # the other solution (a + π, π − b, c + π) when the hint is near it
    r = rx(0.3) @ ry(0.2) @ rz(-0.1)
    other = spherical_angles(s, r, hint=[3.4, 2.9, 3.0])
    np.testing.assert_allclose(other, [0.3 + math.pi, math.pi - 0.2, -0.1 + math.pi], atol=1e-12)
    # left-handed axes (x, y, -z): the third angle changes sign
    lh = Joint.spherical([0, 0, 0], axes=[[1, 0, 0], [0, 1, 0], [0, 0, -1]])
    r = rx(0.3) @ ry(0.2) @ rz(-0.1)
    np.testing.assert_allclose(spherical_angles(lh, r), [0.3, 0.2, 0.1], atol=1e-12)
    # non-orthogonal axes: Gauss-Newton
    skew = Joint.spherical([0, 0, 0], axes=[[1, 0, 0], [1, 1, 0], [0, 1, 1]])
    ax = skew.axes

    def rot(axis: np.ndarray, t: float) -> np.ndarray:
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        return np.eye(3) + math.sin(t) * k + (1 - math.cos(t)) * k @ k

    r = rot(ax[0], 0.2) @ rot(ax[1], -0.3) @ rot(ax[2], 0.25)
    np.testing.assert_allclose(spherical_angles(skew, r), [0.2, -0.3, 0.25], atol=1e-10)


# ---- closure gaps ---------------------------------------------------------------------------------

def test_weld_gap_is_the_displacement_of_the_closing_point() -> None:
    """Turning only the rocker R4 by δ (about D) moves the closing point C = (4, 2.5) of leg 2 away from
    the coupler's C by the chord 2 |C − D| sin(δ/2), and turns the weld frame by δ."""
    sim = sim_of("four-bar-notes")
    q = np.zeros(4)
    delta = 0.01
    q[sim.mechanism.index("R4")] = delta
    data = sim.make_data(q)
    gaps = sim.closure_gaps(data)
    chord = 2 * math.hypot(4 - 3.5, 2.5) * math.sin(delta / 2)
    assert gaps.names == ("R3:weld",) and gaps.kinds == ("weld",)
    assert gaps.distance[0] == pytest.approx(chord, rel=1e-9)
    assert gaps.angle[0] == pytest.approx(delta, rel=1e-9)


def test_closure_gaps_of_site_and_body_connects() -> None:
    """A slide of 0.1 pulls both connects (site-defined and body-defined) apart by 0.1."""
    xml = """<mujoco><worldbody><site name="w" pos="0 0 0"/>
      <body name="a"><joint name="x" type="slide" axis="1 0 0"/><geom size=".1"/><site name="s"/></body>
      </worldbody><equality><connect name="sites" site1="s" site2="w"/>
      <connect name="bodies" body1="a" anchor="0 0 0"/><weld name="off" body1="a" active="false"/>
      </equality></mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    data.qpos[0] = 0.1
    mujoco.mj_kinematics(model, data)
    gaps = closure_gaps(model, data)
    assert gaps.names == ("sites", "bodies")  # the inactive weld is left out
    np.testing.assert_allclose(gaps.distance, [0.1, 0.1], rtol=1e-12)


# ---- random-actuation rollouts ----------------------------------------------------------------------

ROLLOUT_CASES = [*library_names(), "four-bar-notes", "3-RPS", "delta-like", "2R-cables"]


@pytest.mark.parametrize("name", ROLLOUT_CASES)
def test_model_steps_5_s_under_random_actuation(name: str) -> None:
    """5 s at 1 ms under random set points: no MuJoCo warning, finite state, loop gaps < 1e-4 m."""
    sim = sim_of(name)
    roll = random_rollout(sim, 5.0, seed=7)
    assert roll.steps == 5000 and roll.finite
    assert roll.warnings == {}
    assert warning_counts(sim.make_data()) == {}
    assert roll.closures == sim.closures
    assert roll.worst_distance < GAP_TOL, dict(zip(roll.closures, roll.max_distance, strict=True))
    assert roll.worst_angle < 1e-2


def test_random_controls_ramp_inside_the_control_ranges() -> None:
    model = sim_of("3-RPS").model
    start = np.zeros(model.nu)
    ctrl = random_controls(model, 1000, start, seed=3, hold=0.25)
    lo, hi = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
    assert ctrl.shape == (1000, model.nu)
    assert np.all(ctrl >= lo) and np.all(ctrl <= hi)
    np.testing.assert_allclose(ctrl[0], start)
    step = np.abs(np.diff(ctrl, axis=0)).max(axis=0)
    assert np.all(step <= (hi - lo) / 250 + 1e-15)  # a ramp over 250 steps at most spans the range


def test_servo_ranges_stay_where_the_loops_close() -> None:
    """The literal deployable four-bar only moves infinitesimally (its entry's description): its crank gets
    the narrowest band, SERVO_BAND_ANGLE / 64; the four-bar's crank closes over the full ±0.25 rad; the
    deploying design's crank has joint limits, which are its range."""
    dep = sim_of("deployable-four-bar-first-order").model
    four = sim_of("four-bar-notes").model
    assert np.allclose(np.diff(dep.actuator_ctrlrange[0]), 2 * 0.25 / 64)
    assert np.allclose(four.actuator_ctrlrange[0], [-0.25, 0.25])
    deploying = sim_of("deployable-four-bar").model
    assert np.allclose(deploying.actuator_ctrlrange[0], [-math.pi / 12, 3 * math.pi / 4])


# ---- cables ------------------------------------------------------------------------------------------

def test_cable_command_is_a_positive_tension_pulling_toward_the_anchor() -> None:
    """Cable c1 from A = (−0.5, 1) to the attachment P = (0.5, 0) on link 1: a command T reads back as
    tension T and puts the shoulder torque z · (P × T u), u = (A − P)/|A − P|, on joint 1 only."""
    sim = sim_of("2R-cables")
    assert sim.tendons == ("c1", "c2", "c3", "c4")
    model = sim.model
    data = sim.make_data()
    k = sim.actuators.index("c1")
    assert model.actuator_ctrlrange[k, 0] == 0.0 and model.actuator_ctrlrange[k, 1] > 0.0
    tension = 0.3 * model.actuator_ctrlrange[k, 1]
    data.ctrl[k] = tension
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(sim.tensions(data), [tension, 0, 0, 0], rtol=1e-12)
    u = np.array([-1.0, 1.0]) / math.hypot(1.0, 1.0)
    torque = 0.5 * tension * u[1] - 0.0 * tension * u[0]
    np.testing.assert_allclose(data.qfrc_actuator, [torque, 0.0], rtol=1e-12, atol=1e-12)


def test_motor_actuators_are_symmetric_torque_ranges() -> None:
    sim = build_sim(four_bar(), actuator="motor")
    lo, hi = sim.model.actuator_ctrlrange[0]
    assert lo == -hi and hi > 0
    assert sim.model.actuator_trntype[0] == int(mujoco.mjtTrn.mjTRN_JOINT)


# ---- bad input -----------------------------------------------------------------------------------------

def test_bad_arguments_raise_value_errors() -> None:
    with pytest.raises(ValueError, match="mechanism"):
        build_sim("four-bar")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="actuator"):
        build_sim(four_bar(), actuator="servo")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="timestep"):
        build_sim(four_bar(), timestep=0.0)
    with pytest.raises(ValueError, match="spherical"):
        build_sim(rps(), spherical="gimbal")  # type: ignore[arg-type]
    dep = load_mechanism("deployable-four-bar-first-order")
    with pytest.raises(ValueError, match="do not close"):
        build_sim(dep, dep.configuration({"crank1.crank1": 0.25}))
    with pytest.raises(ValueError, match="q: expected shape"):
        sim_of("3-RPS").qpos(np.zeros(3))


# ---- menagerie folders -----------------------------------------------------------------------------

@pytest.mark.parametrize("name", library_names())
def test_menagerie_folder_is_complete_up_to_date_and_compiles(name: str) -> None:
    """assets/<name>/ holds <name>.xml, scene.xml (including it) and README.md, equal to what the builder
    writes now; the scene compiles, and its keyframe starts with the loops closed."""
    folder = ASSETS / name
    files = menagerie_folders([name])[name]
    assert sorted(files) == sorted([f"{name}.xml", "scene.xml", "README.md"])
    for fname, text in files.items():
        path = folder / fname
        assert path.is_file(), f"{path} missing: run PYTHONPATH=. python -m storm_sim.model._mjcf"
        assert_same_text(text, path.read_text(encoding="utf-8"),
                         f"{path} is stale (regenerate: see its README)")
    scene = (folder / "scene.xml").read_text(encoding="utf-8")
    assert f'<include file="{name}.xml" />' in scene and "skybox" in scene and 'name="floor"' in scene
    readme = (folder / "README.md").read_text(encoding="utf-8")
    assert LIBRARY.get(name).description in readme and "## Derivation" in readme
    model = mujoco.MjModel.from_xml_path(str(folder / "scene.xml"))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    assert closure_gaps(model, data).max_distance < 1e-9
    assert model.ncam >= 1 and model.nlight >= 2


@pytest.mark.parametrize("actuator", ["position", "motor"])
@pytest.mark.parametrize("name", ["3-RPS", "2R-cables", "loop-HCUEPS", "delta", "exechon"])
def test_the_model_file_compiles_to_the_built_model(name: str, actuator: str) -> None:
    """The one compile of the spec and the model file (its XML) agree: geometry, closures, gains, damping,
    ranges and keyframe, to the last digits (the file writes them in full)."""
    sim = sim_of(name) if actuator == "position" else build_sim(mechanism(name), actuator="motor")
    built, read = sim.model, mujoco.MjModel.from_xml_string(sim.xml)
    for field in ("body_pos", "body_mass", "body_inertia", "jnt_pos", "jnt_axis", "jnt_range", "dof_damping",
                  "eq_data", "actuator_gainprm", "actuator_biasprm", "actuator_ctrlrange",
                  "actuator_forcerange", "actuator_gear", "actuator_gaintype", "actuator_biastype",
                  "actuator_dyntype", "actuator_ctrlspec", "actuator_ctrllimited", "actuator_forcelimited",
                  "tendon_width", "key_qpos", "key_ctrl"):
        np.testing.assert_allclose(getattr(read, field), getattr(built, field), rtol=1e-12, atol=1e-15,
                                   err_msg=field)
    assert (read.nbody, read.njnt, read.neq, read.nu, read.nsensor) == (
        built.nbody, built.njnt, built.neq, built.nu, built.nsensor)


def test_a_copy_of_the_spec_extends_the_model() -> None:
    """sim.spec() is a new spec of the same model: a position sensor of the platform body's frame added to
    it and compiled reads, at the assembled keyframe of the 3-RPS, the first leg's S centre (the body's
    origin): 0.5 (1, 0, 0) + (0, 0, 1); the gains and the keyframe stay, the original keeps its sensors."""
    sim = sim_of("3-RPS")
    spec = sim.spec()
    spec.add_sensor(name="platform:pos", type=mujoco.mjtSensor.mjSENS_FRAMEPOS,
                    objtype=mujoco.mjtObj.mjOBJ_XBODY, objname=sim.platform)
    model = spec.compile()
    assert model.nsensor == sim.model.nsensor + 1 and model.nu == sim.model.nu
    for field in ("actuator_gainprm", "actuator_biasprm", "actuator_ctrlrange", "dof_damping", "key_qpos"):
        np.testing.assert_array_equal(getattr(model, field), getattr(sim.model, field), err_msg=field)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.sensordata[-3:], [0.5, 0.0, 1.0], atol=1e-12)
    assert sim.spec().compile().nsensor == sim.model.nsensor


def test_every_registered_model_has_a_folder() -> None:
    folders = {p.name for p in ASSETS.iterdir() if p.is_dir() and (p / "scene.xml").exists()}
    assert set(library_names()) <= folders


def test_link_meshes_replace_the_capsules(tmp_path: Path) -> None:
    """A mesh given for link1 is drawn at its pose (group 2, no mass); the capsules of link1 move to
    group 3 and still carry the inertia."""
    trimesh = pytest.importorskip("trimesh")
    trimesh.creation.box(extents=[0.5, 0.1, 0.1]).export(tmp_path / "bar.stl")
    from storm_core.io import Visual

    joints = [Joint.revolute([0, 0, 0], Z, name="j1"), Joint.revolute([0.5, 0, 0], Z, name="j2")]
    mech = Mechanism.serial(joints, name="meshes")
    pose = np.eye(4)
    pose[:3, 3] = [0.25, 0.0, 0.0]
    plain = build_sim(mech)
    sim = build_sim(mech, visuals={"link1": (Visual(str(tmp_path / "bar.stl"), np.ones(3), pose),)},
                    mesh_dir=str(tmp_path))
    m = sim.model
    assert m.nmesh == 1
    body = m.body("link1").id
    geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] == body]
    mesh = [g for g in geoms if m.geom_type[g] == int(mujoco.mjtGeom.mjGEOM_MESH)]
    assert len(mesh) == 1 and m.geom_group[mesh[0]] == 2
    np.testing.assert_allclose(m.geom_pos[mesh[0]], [0.25, 0, 0], atol=1e-9)  # the box is centred
    assert all(m.geom_group[g] == 3 for g in geoms if g not in mesh)
    assert m.body_mass[body] == pytest.approx(plain.model.body_mass[body], rel=1e-12)
