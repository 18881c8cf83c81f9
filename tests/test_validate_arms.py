"""Validation by simulation on ordinary robot arms imported from URDF (issue 11).

The arms are written here: a UR5-like 6R arm (link masses 1-8.4 kg with inertia tensors, links 0.1-0.43 m,
joint damping 0.5-2 N m s/rad) and a Panda-like 7R arm (offsets of 0.0825 and 0.088 m), both under gravity
with no actuator (no ``<transmission>``), and a planar 2R reacher. ``storm validate`` must agree on each,
with the file's masses and damping simulated, and the deliberately wrong predictions must be caught: an
added constraint on every arm, a dropped one on the same arms with joints fixed (a 6-DOF arm has no
constraint to drop).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from cli_helpers import assert_one_line_error, storm
from negative_controls import assert_added_constraint_caught, assert_dropped_constraint_caught

from storm_core import Mechanism
from storm_core.io import load_sdf, load_urdf
from storm_core.io._dynamics import LinkInertia, urdf_dynamics
from storm_sim import Excitation, build_sim
from storm_sim.validation import Observation, compare, mechanism_scale, observe, predict
from storm_sim.validation._motion import _body
from storm_sim.validation._probe import probe_forces, relaxed_model

SHORT = Excitation(seconds=1.0, seeds=(0, 1))
H = math.pi / 2


def _cylinder(mass: float, radius: float, length: float, axis: str = "z",
              com: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> str:
    """An ``<inertial>`` of a solid cylinder (I = m (3r² + l²) / 12 across, m r² / 2 along its axis)."""
    across, along = mass * (3 * radius**2 + length**2) / 12, 0.5 * mass * radius**2
    ixx, iyy, izz = {"x": (along, across, across), "y": (across, along, across),
                     "z": (across, across, along)}[axis]
    return (f'<inertial><origin xyz="{com[0]} {com[1]} {com[2]}"/><mass value="{mass}"/>'
            f'<inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/></inertial>')


Vec = tuple[float, ...]
Joint = tuple[str, str, str, Vec, Vec, Vec, tuple[float, float], float]


def _urdf(name: str, links: dict[str, str], joints: list[Joint], fixed: tuple[str, ...] = ()) -> str:
    out = ['<?xml version="1.0"?>', f'<robot name="{name}">']
    out += [f'  <link name="{ln}">{inertial}</link>' for ln, inertial in links.items()]
    for jname, parent, child, xyz, rpy, axis, (lo, hi), damping in joints:
        kind = "fixed" if jname in fixed else "revolute"
        out.append(f'  <joint name="{jname}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                   f'<origin xyz="{" ".join(map(str, xyz))}" rpy="{" ".join(map(str, rpy))}"/>'
                   f'<axis xyz="{" ".join(map(str, axis))}"/>'
                   f'<limit lower="{lo}" upper="{hi}" effort="150" velocity="3"/>'
                   f'<dynamics damping="{damping}" friction="0"/></joint>')
    return "\n".join([*out, "</robot>", ""])


def ur5_like(fixed: tuple[str, ...] = ()) -> str:
    """A UR5-like arm: shoulder offset 0.136 m, upper arm 0.425 m, forearm 0.392 m, wrist offsets 0.093 and
    0.095 m; masses 3.7 / 8.4 / 2.3 / 1.2 / 1.2 / 1.0 kg; straight (singular) at the zero configuration."""
    lim = (-3.14, 3.14)
    links = {"base": _cylinder(4.0, 0.06, 0.1), "shoulder": _cylinder(3.7, 0.06, 0.15),
             "upper_arm": _cylinder(8.4, 0.06, 0.425, com=(0.0, 0.0, 0.21)),
             "forearm": _cylinder(2.3, 0.05, 0.39, com=(0.0, 0.0, 0.19)),
             "wrist1": _cylinder(1.2, 0.04, 0.12, "y"), "wrist2": _cylinder(1.2, 0.04, 0.12),
             "wrist3": _cylinder(1.0, 0.04, 0.06, "y", com=(0.0, 0.03, 0.0))}
    joints: list[Joint] = [
        ("shoulder_pan", "base", "shoulder", (0, 0, 0.089), (0, 0, 0), (0, 0, 1), lim, 2.0),
        ("shoulder_lift", "shoulder", "upper_arm", (0, 0.136, 0), (0, H, 0), (0, 1, 0), lim, 2.0),
        ("elbow", "upper_arm", "forearm", (0, -0.12, 0.425), (0, 0, 0), (0, 1, 0), lim, 1.5),
        ("wrist_1", "forearm", "wrist1", (0, 0, 0.392), (0, H, 0), (0, 1, 0), lim, 1.0),
        ("wrist_2", "wrist1", "wrist2", (0, 0.093, 0), (0, 0, 0), (0, 0, 1), lim, 0.5),
        ("wrist_3", "wrist2", "wrist3", (0, 0, 0.095), (0, 0, 0), (0, 1, 0), lim, 0.5)]
    return _urdf("ur5_like", links, joints, fixed)


def panda_like(fixed: tuple[str, ...] = ()) -> str:
    """A Panda-like 7R arm (axes along each frame's z, alternate frames turned by ±90° about x; offsets
    0.316, 0.0825, 0.384 and 0.088 m; joint 4's range excludes its zero value, as on the Panda)."""
    masses = (4.0, 4.97, 0.65, 3.23, 3.59, 1.23, 1.67, 0.74)
    links = {f"l{i}": _cylinder(m, 0.06, 0.2, com=(0.0, 0.0, -0.05 if i else 0.05))
             for i, m in enumerate(masses)}
    z = (0, 0, 1)
    joints: list[Joint] = [
        ("j1", "l0", "l1", (0, 0, 0.333), (0, 0, 0), z, (-2.9, 2.9), 1.0),
        ("j2", "l1", "l2", (0, 0, 0), (-H, 0, 0), z, (-1.76, 1.76), 1.0),
        ("j3", "l2", "l3", (0, -0.316, 0), (H, 0, 0), z, (-2.9, 2.9), 1.0),
        ("j4", "l3", "l4", (0.0825, 0, 0), (H, 0, 0), z, (-3.07, -0.07), 1.0),
        ("j5", "l4", "l5", (-0.0825, 0.384, 0), (-H, 0, 0), z, (-2.9, 2.9), 0.5),
        ("j6", "l5", "l6", (0, 0, 0), (H, 0, 0), z, (-0.02, 3.75), 0.5),
        ("j7", "l6", "l7", (0.088, 0, 0), (H, 0, 0), z, (-2.9, 2.9), 0.5)]
    return _urdf("panda_like", links, joints, fixed)


def reacher() -> str:
    """A planar 2R reacher in the horizontal plane: links 0.1 m and 0.11 m, 0.5 kg and 0.3 kg."""
    links = {"ground": _cylinder(1.0, 0.02, 0.02), "arm": _cylinder(0.5, 0.01, 0.1, "x", com=(0.05, 0, 0)),
             "forearm": _cylinder(0.3, 0.01, 0.11, "x", com=(0.055, 0, 0))}
    z = (0, 0, 1)
    joints: list[Joint] = [("joint0", "ground", "arm", (0, 0, 0.01), (0, 0, 0), z, (-3.14, 3.14), 0.5),
                           ("joint1", "arm", "forearm", (0.1, 0, 0), (0, 0, 0), z, (-3.0, 3.0), 0.5)]
    return _urdf("reacher", links, joints)


def _sdf_inertial(mass: float, ixx: float, iyy: float, izz: float, com: str = "0 0 0") -> str:
    return (f"<inertial><pose>{com} 0 0 0</pose><mass>{mass}</mass><inertia><ixx>{ixx:.6g}</ixx><ixy>0</ixy>"
            f"<ixz>0</ixz><iyy>{iyy:.6g}</iyy><iyz>0</iyz><izz>{izz:.6g}</izz></inertia></inertial>")


def ur5_like_sdf() -> str:
    """The UR5-like arm as SDF, stretched along x at the reference, every link frame aligned with the
    world (poses in the model frame, joints at their child link's origin, axes in that frame)."""
    def rod(mass: float, radius: float, length: float, along: str, com: str = "0 0 0") -> str:
        across, axial = mass * (3 * radius**2 + length**2) / 12, 0.5 * mass * radius**2
        ixx, iyy, izz = {"x": (axial, across, across), "y": (across, axial, across),
                         "z": (across, across, axial)}[along]
        return _sdf_inertial(mass, ixx, iyy, izz, com)
    links = [("base", "0 0 0", rod(4.0, 0.06, 0.1, "z")),
             ("shoulder", "0 0 0.089", rod(3.7, 0.06, 0.15, "z")),
             ("upper_arm", "0 0.136 0.089", rod(8.4, 0.06, 0.425, "x", "0.21 0 0")),
             ("forearm", "0.425 0.016 0.089", rod(2.3, 0.05, 0.39, "x", "0.19 0 0")),
             ("wrist1", "0.817 0.016 0.089", rod(1.2, 0.04, 0.12, "y")),
             ("wrist2", "0.817 0.109 0.089", rod(1.2, 0.04, 0.12, "z")),
             ("wrist3", "0.817 0.109 -0.006", rod(1.0, 0.04, 0.06, "y", "0 0.03 0"))]
    axes = ["0 0 1", "0 1 0", "0 1 0", "0 1 0", "0 0 1", "0 1 0"]
    damping = [2.0, 2.0, 1.5, 1.0, 0.5, 0.5]
    out = ['<?xml version="1.0"?>', '<sdf version="1.7"><model name="ur5_like_sdf">']
    out += [f'  <link name="{n}"><pose>{pose} 0 0 0</pose>{inertial}</link>' for n, pose, inertial in links]
    for i, (axis, d) in enumerate(zip(axes, damping, strict=True)):
        out.append(f'  <joint name="j{i + 1}" type="revolute"><parent>{links[i][0]}</parent>'
                   f'<child>{links[i + 1][0]}</child><axis><xyz>{axis}</xyz><limit><lower>-3.14</lower>'
                   f'<upper>3.14</upper></limit><dynamics><damping>{d}</damping></dynamics></axis></joint>')
    return "\n".join([*out, "</model></sdf>", ""])


def actuated(text: str) -> str:
    """The arm with a ``<transmission>`` on every joint: build_sim's own servos drive it."""
    names = [line.split('"')[1] for line in text.splitlines()
             if "<joint name=" in line and 'type="fixed"' not in line]
    items = "".join(f'<transmission name="t_{n}"><joint name="{n}"/></transmission>' for n in names)
    return text.replace("</robot>", f"  {items}\n</robot>")


ARMS = {"ur5": (ur5_like(), 6), "ur5-wrist3-fixed": (ur5_like(("wrist_3",)), 5), "panda": (panda_like(), 6),
        "ur5-actuated": (actuated(ur5_like()), 6),
        "panda-j5-j7-fixed": (panda_like(("j5", "j7")), 5), "reacher": (reacher(), 2)}


@pytest.fixture(scope="module")
def arm_files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("arms")
    out = {}
    for name, (text, _) in ARMS.items():
        out[name] = folder / f"{name}.urdf"
        out[name].write_text(text, encoding="utf-8")
    return out


@pytest.fixture(scope="module")
def observations(arm_files: dict[str, Path]) -> dict[str, Observation]:
    """One simulation per arm, with the file's masses and damping (shared by the wrong predictions)."""
    out = {}
    for name, path in arm_files.items():
        imported = load_urdf(path)
        sim = build_sim(imported.mechanism, dynamics=urdf_dynamics(path, imported.links))
        out[name] = observe(sim, SHORT)
    return out


# ---- the file's mass properties are simulated ------------------------------------------------------

def test_urdf_dynamics_merges_fixed_links_by_the_parallel_axis_theorem(tmp_path: Path) -> None:
    """Two point-like 1 kg and 3 kg masses 0.4 m apart on one rigid body (a fixed joint): 4 kg at 0.3 m
    from the first, inertia across the line m1 m2 / (m1 + m2) d² = 0.12 kg m² plus their own 0.01 each;
    an ``rpy`` of the inertial frame turns the tensor."""
    text = _urdf("pair", {"a": _cylinder(1.0, 0.0, 0.0), "b": _cylinder(3.0, 0.0, 0.0)}, [])
    text = text.replace("</robot>", '<joint name="weld" type="fixed"><parent link="a"/><child link="b"/>'
                        '<origin xyz="0.4 0 0"/></joint></robot>')
    own = '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>'
    text = text.replace('<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>', own)
    path = tmp_path / "pair.urdf"
    path.write_text(text, encoding="utf-8")
    dyn = urdf_dynamics(path, {"a": "link1", "b": "link1"})
    one = dyn.inertias["link1"]
    assert one.mass == pytest.approx(4.0)
    np.testing.assert_allclose(one.com, [0.3, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(np.diag(one.inertia), [0.02, 0.14, 0.14], atol=1e-12)
    # a rod's tensor in a frame turned by 90° about z: the long axis moves from x to y
    rod = LinkInertia(2.0, np.zeros(3), np.diag([0.001, 0.02, 0.02]))
    assert LinkInertia.combine([rod]).inertia[0, 0] == pytest.approx(0.001)
    turned = _urdf("rod", {"r": '<inertial><origin xyz="0 0 0" rpy="0 0 1.5707963267948966"/>'
                                '<mass value="2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.02" iyz="0" '
                                'izz="0.02"/></inertial>'}, [])
    (tmp_path / "rod.urdf").write_text(turned, encoding="utf-8")
    np.testing.assert_allclose(np.diag(urdf_dynamics(tmp_path / "rod.urdf").inertias["r"].inertia),
                               [0.02, 0.001, 0.02], atol=1e-12)


UPPER = '<mass value="8.4"/><inertia ixx="0.133997"'


@pytest.mark.parametrize(("old", "new", "fragment"), [
    ('<mass value="8.4"/>', '<mass value="-8.4"/>', "'upper_arm': <inertial>: <mass>: value must be >= 0"),
    ('<mass value="8.4"/>', '<mass value="heavy"/>', "<mass>: value: cannot read 'heavy' as numbers"),
    (UPPER, '<mass value="8.4"/><inertia ixx="-1"', "<inertia>: the tensor is not positive semi-definite"),
    ('damping="1.5"', 'damping="nan"', "'elbow': <dynamics>: damping: expected 1 finite number"),
    ('damping="1.5"', 'damping="-1.5"', "'elbow': <dynamics>: damping must be >= 0"),
])
def test_bad_mass_properties_are_errors_naming_the_element(tmp_path: Path, old: str, new: str,
                                                            fragment: str) -> None:
    text = ur5_like()
    assert old in text
    path = tmp_path / "bad.urdf"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    with pytest.raises(ValueError, match="bad.urdf:[0-9]+: ") as err:
        urdf_dynamics(path)
    assert fragment in str(err.value)


def test_bad_mass_properties_through_the_cli_are_one_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.urdf"
    path.write_text(ur5_like().replace('damping="1.5"', 'damping="-1.5"'), encoding="utf-8")
    assert_one_line_error(storm("validate", str(path)), "bad.urdf", "'elbow'", "damping must be >= 0")


def test_a_point_mass_link_gets_a_small_sphere_inertia(tmp_path: Path) -> None:
    """MuJoCo refuses a moving body without inertia: a point mass gets a solid sphere's of the link radius
    (0.4 m r²); the mass and the centre of mass stay the file's."""
    text = ur5_like().replace('<mass value="1.0"/><inertia ixx="0.0007" ixy="0" ixz="0" iyy="0.0008" iyz="0" '
                              'izz="0.0007"/>', '<mass value="1.0"/>')
    path = tmp_path / "point.urdf"
    path.write_text(text, encoding="utf-8")
    imported = load_urdf(path)
    sim = build_sim(imported.mechanism, dynamics=urdf_dynamics(path, imported.links))
    tip = sim.model.body(imported.links["wrist3"])
    assert float(tip.mass[0]) == pytest.approx(1.0)
    radius = 0.015 * float(sim.model.stat.extent)  # RADIUS_FRACTION of the model size
    np.testing.assert_allclose(tip.inertia, [0.4 * radius**2] * 3, rtol=1e-3)


def test_build_sim_simulates_the_files_masses_and_damping(arm_files: dict[str, Path]) -> None:
    imported = load_urdf(arm_files["ur5"])
    sim = build_sim(imported.mechanism, dynamics=urdf_dynamics(arm_files["ur5"], imported.links))
    model = sim.model
    masses = {model.body(i).name: float(model.body_mass[i]) for i in range(1, model.nbody)}
    assert sorted(round(m, 6) for m in masses.values()) == [1.0, 1.2, 1.2, 2.3, 3.7, 8.4]
    np.testing.assert_allclose(model.dof_damping, [2.0, 2.0, 1.5, 1.0, 0.5, 0.5])
    # the upper arm: 8.4 kg cylinder r 0.06 m, l 0.425 m: principal inertias m r²/2 and m (3r² + l²)/12
    upper = model.body(imported.links["upper_arm"])
    expected = sorted([0.5 * 8.4 * 0.06**2] + [8.4 * (3 * 0.06**2 + 0.425**2) / 12] * 2)
    np.testing.assert_allclose(sorted(upper.inertia), expected, rtol=1e-5)  # the file has 6 digits
    # without the file's dynamics the arm would weigh what its thin capsules weigh (well under 1 kg)
    assert float(build_sim(imported.mechanism).model.body_mass.sum()) < 1.0


@pytest.mark.parametrize("name", ["ur5", "ur5-actuated"])
def test_servos_overcome_the_files_damping(name: str, arm_files: dict[str, Path]) -> None:
    """Whether build_sim's (actuated joints) or the excitation's (an unactuated open chain): a servo on a
    joint damped by ``D`` has ``kp >= 2π · 2 Hz · D``, so its slow pole ``kp / D`` still follows the set
    points at 2 Hz (the 0.5 N m s/rad wrists weigh ~1 kg: critically damped gains alone would be about
    1 N m/rad)."""
    from storm_sim.validation._motion import instrumented_model

    imported = load_urdf(arm_files[name])
    sim = build_sim(imported.mechanism, dynamics=urdf_dynamics(arm_files[name], imported.links))
    model = instrumented_model(sim)
    assert model.nu == 6
    for a in range(model.nu):
        damping = float(model.dof_damping[model.jnt_dofadr[model.actuator_trnid[a, 0]]])
        assert float(model.actuator_gainprm[a, 0]) >= 4 * math.pi * damping * (1 - 1e-3)


def test_probe_forces_accelerate_every_platform_direction_equally(arm_files: dict[str, Path]) -> None:
    """At rest at a regular pose, the computed joint forces ``(M + D (k+1) h) a`` give the 10-step
    response ``a_ref · 10 h`` along each scaled platform direction and nothing across (implicit damping
    and all), on the arm whose links weigh 1 to 8.4 kg."""
    from mujoco import rollout

    from storm_sim.validation._motion import _FULL, _twists_from_sensors
    from storm_sim.validation._probe import _QFRC

    imported = load_urdf(arm_files["ur5"])
    sim = build_sim(imported.mechanism, dynamics=urdf_dynamics(arm_files["ur5"], imported.links))
    model = relaxed_model(sim)
    data = mujoco.MjData(model)
    data.qpos[:] = [0.3, -0.6, 1.2, -0.8, 0.9, 0.4]
    mujoco.mj_forward(model, data)
    scale = mechanism_scale(sim)
    a_ref, n = 20.0 * scale.length, 10
    body = _body(model, sim.platform)
    forces, free = probe_forces(model, data, scale, body, a_ref, 0.0, n, np.zeros((6, 6)))
    assert free == 6
    state = np.zeros(mujoco.mj_stateSize(model, _FULL))
    mujoco.mj_getState(model, data, state, _FULL)
    ctl = np.zeros((7, n + 1, model.nv))
    ctl[:] = data.qfrc_bias - data.qfrc_passive
    ctl[1:] += forces
    _, sens = rollout.rollout(model, data, np.tile(state, (7, 1)), ctl, control_spec=_QFRC)
    twists, _ = _twists_from_sensors(sens[:, -1, model.nsensordata - 18:])
    t = scale.twists(twists)
    response = (t[1:] - t[:1]) / (a_ref * n * float(model.opt.timestep))
    np.testing.assert_allclose(response, np.eye(6), atol=0.02)


def test_an_sdf_arm_is_simulated_with_its_masses_and_validates(tmp_path: Path) -> None:
    from storm_sim.model import file_dynamics

    path = tmp_path / "ur5_like.sdf"
    path.write_text(ur5_like_sdf(), encoding="utf-8")
    imported = load_sdf(path)
    sim = build_sim(imported.mechanism, dynamics=file_dynamics(path, "sdf", imported.links))
    model = sim.model
    assert sorted(round(float(m), 6) for m in model.body_mass[1:]) == [1.0, 1.2, 1.2, 2.3, 3.7, 8.4]
    np.testing.assert_allclose(model.dof_damping, [2.0, 2.0, 1.5, 1.0, 0.5, 0.5])
    upper = model.body(imported.links["upper_arm"])
    # the upper arm's centre of mass 0.21 m along x from its joint at (0, 0.136, 0.089)
    data = sim.make_data()
    np.testing.assert_allclose(data.xipos[upper.id], [0.21, 0.136, 0.089], atol=1e-9)
    out = tmp_path / "result.json"
    result = storm("validate", str(path), "--seconds", "1", "--seeds", "2", "--json", str(out))
    assert result.returncode == 0, (result.stdout, result.stderr)
    assert "predicted DOF 6 " in result.stdout
    span = next(c for c in json.loads(out.read_text())[0]["checks"] if c["name"] == "span")
    dims = span["figures"]["observed_dimensions"]
    assert max(dims, key=lambda k: dims[k]) == "6", result.stdout


# ---- storm validate agrees on the arms ---------------------------------------------------------------

@pytest.mark.parametrize("name", ["ur5", "panda", "reacher"])
def test_storm_validate_agrees_on_an_arm(name: str, arm_files: dict[str, Path], tmp_path: Path) -> None:
    """6 of 6 for the 6R arm; the 7R arm's end effector spans 6 (its seven joints have one self-motion,
    which moves no end-effector twist: validate compares the platform's twists); 2 for the reacher."""
    out = tmp_path / "result.json"
    result = storm("validate", str(arm_files[name]), "--seconds", "1", "--seeds", "2", "--json", str(out))
    assert result.returncode == 0, (result.stdout, result.stderr)
    dof = ARMS[name][1]
    assert "agrees" in result.stdout.splitlines()[0] and f"predicted DOF {dof} " in result.stdout
    span = next(c for c in json.loads(out.read_text())[0]["checks"] if c["name"] == "span")
    dims = span["figures"]["observed_dimensions"]
    assert max(dims, key=lambda k: dims[k]) == str(dof), result.stdout


@pytest.mark.parametrize("name", list(ARMS))
def test_the_right_prediction_agrees_with_the_files_dynamics(name: str,
                                                             observations: dict[str, Observation]) -> None:
    obs = observations[name]
    right = predict(obs)
    assert np.all(right.dof == ARMS[name][1])
    checks = compare(right, obs)
    assert all(c.passed for c in checks), [c.line() for c in checks]
    span = next(c for c in checks if c.name == "span").figures
    assert span["probed"] - span["near_singular"] >= 1  # something was judged
    assert span["rho_d"] > 0.3  # every predicted freedom moves clearly, not marginally


# ---- deliberately wrong predictions are caught on the arms --------------------------------------------

@pytest.mark.parametrize("name", list(ARMS))
def test_added_constraint_is_caught_on_an_arm(name: str, observations: dict[str, Observation]) -> None:
    assert_added_constraint_caught(observations[name])


@pytest.mark.parametrize("name", ["ur5-wrist3-fixed", "panda-j5-j7-fixed", "reacher"])
def test_dropped_constraint_is_caught_on_an_arm(name: str, observations: dict[str, Observation]) -> None:
    """One freedom too many: the weakest predicted direction is not seen in the probes."""
    assert_dropped_constraint_caught(observations[name])


# ---- MJCF arms shipped with gymnasium ------------------------------------------------------------------

def _gym_asset(name: str) -> Path:
    import gymnasium

    return Path(gymnasium.__file__).parent / "envs" / "mujoco" / "assets" / name


def _chain_links(model: mujoco.MjModel, first: str) -> dict[str, str]:
    """Body -> mechanism link of the serial chain from body ``first``: a body with a joint starts the next
    link ("link1", ...), a body without one moves with its parent."""
    start = model.body(first).id
    links = {first: "link1"}
    count = 1
    for b in range(start + 1, model.nbody):  # MuJoCo numbers bodies depth first
        parent = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, int(model.body_parentid[b]))
        if parent not in links:
            continue
        if model.body_jntnum[b]:
            count += 1
        links[model.body(b).name] = f"link{count}" if model.body_jntnum[b] else links[parent]
    return links


def test_mjcf_dynamics_of_gymnasiums_reacher_by_hand() -> None:
    """gymnasium's reacher: capsules of radius 0.01 m and length 0.1 m at density 1000 kg/m³, mass
    ρ (π r² l + 4/3 π r³) = 0.035605 kg; the fingertip sphere (4/3 π r³ ρ = 0.004189 kg) rides on the
    second link, 0.11 m from its joint; joint damping 1 and armature 1 (the file's defaults)."""
    from storm_sim.model import mechanism_from_file, mjcf_dynamics

    path = _gym_asset("reacher.xml")
    mech = mechanism_from_file(path, end_body="fingertip")
    dyn = mjcf_dynamics(path).per_link({"body0": "link1", "body1": "link2", "fingertip": "link2"})
    capsule = 1000 * (math.pi * 0.01**2 * 0.1 + 4 / 3 * math.pi * 0.01**3)
    sphere = 1000 * 4 / 3 * math.pi * 0.01**3
    assert dyn.inertias["link1"].mass == pytest.approx(capsule, rel=1e-6)
    assert dyn.inertias["link2"].mass == pytest.approx(capsule + sphere, rel=1e-6)
    np.testing.assert_allclose(dyn.inertias["link2"].com,
                               [(capsule * 0.15 + sphere * 0.21) / (capsule + sphere), 0.0, 0.01], atol=1e-9)
    sim = build_sim(mech, dynamics=dyn)
    np.testing.assert_allclose(sim.model.body_mass[1:], [capsule, capsule + sphere], rtol=1e-6)
    np.testing.assert_allclose(sim.model.dof_damping, [1.0, 1.0])
    np.testing.assert_allclose(sim.model.dof_armature, [1.0, 1.0])


def test_gymnasiums_7_joint_pusher_arm_validates_with_its_own_masses() -> None:
    """gymnasium's pusher (a PR2-like 7R arm, 0.005-7.3 kg links, damping 0.1-1, armature 0.04, motors on
    every joint): the end effector's twists span 6 of 6; an added constraint is caught."""
    from storm_sim.model import mechanism_from_file, mjcf_dynamics

    path = _gym_asset("pusher_v5.xml")
    mech = mechanism_from_file(path, end_body="tips_arm")
    model = mujoco.MjModel.from_xml_path(str(path))
    links = _chain_links(model, "r_shoulder_pan_link")
    sim = build_sim(mech, dynamics=mjcf_dynamics(path).per_link(links))
    chain = [model.body(b).id for b in links]
    assert float(sim.model.body_mass.sum()) == pytest.approx(float(model.body_mass[chain].sum()), rel=1e-9)
    obs = observe(sim, SHORT)
    right = predict(obs)
    assert np.all(right.dof == 6) and mech.nq == 7
    checks = compare(right, obs)
    assert all(c.passed for c in checks), [c.line() for c in checks]
    wrong = {c.name: c for c in compare(right.adding(), obs)}
    assert not wrong["work"].passed and not wrong["span"].passed


def test_storm_validate_takes_gymnasiums_pusher_with_its_masses(tmp_path: Path) -> None:
    """The MJCF file through the CLI (``--tip`` picks the arm out of the scene's tree) is simulated with
    the file's masses (the chain's bodies weigh what MuJoCo compiles them to) and agrees, 6 of 6."""
    from storm_sim.validation import open_target

    path = _gym_asset("pusher_v5.xml")
    sim = open_target(str(path), tip="tips_arm")
    assert not isinstance(sim, Mechanism)
    model = mujoco.MjModel.from_xml_path(str(path))
    chain = [model.body(b).id for b in _chain_links(model, "r_shoulder_pan_link")]
    assert float(sim.model.body_mass.sum()) == pytest.approx(float(model.body_mass[chain].sum()), rel=1e-9)
    np.testing.assert_allclose(sim.model.dof_armature, 0.04)
    out = tmp_path / "pusher.json"
    result = storm("validate", str(path), "--tip", "tips_arm", "--seconds", "1", "--seeds", "2",
                   "--json", str(out))
    assert result.returncode == 0, (result.stdout, result.stderr)
    assert "predicted DOF 6 " in result.stdout
    span = next(c for c in json.loads(out.read_text())[0]["checks"] if c["name"] == "span")
    dims = span["figures"]["observed_dimensions"]
    assert max(dims, key=lambda k: dims[k]) == "6", result.stdout
