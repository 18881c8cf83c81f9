"""MuJoCo models (MJCF) built from a :class:`storm_core.Mechanism`, and readouts back to its coordinates.

The model mirrors the mechanism joint for joint (STORM Sec. II-A, Table I):

- R a hinge, P a slide, S a ball (three hinges when actuated, or with ``spherical="hinges"``), U two
  hinges, C a hinge and a slide, E (planar) two slides and a hinge, H a hinge and a slide on one axis
  coupled by a joint equality (``slide = pitch · hinge``). A multi-DOF joint puts its MuJoCo joints
  in one body, in the joint's elementary order: MuJoCo applies the joints of a body one after the
  other, each on the frame the previous ones moved, which is the product of exponentials inside the
  joint (the second U axis turns with the first), so no intermediate massless body is needed.
- Every body frame is aligned with the world at the reference configuration ``q = 0`` and sits at
  the point of the joint that moves it, so MuJoCo's ``qpos0`` *is* the reference and a hinge or
  slide ``qpos`` equals the mechanism coordinate (an inverted joint gets negated axes).
- Each leg is a chain of bodies from the world. The platform is the body at the end of leg 0; every
  other leg ends on it through an equality constraint: a ``connect`` at the centre of its last joint
  when that joint is spherical (the constraint *is* the ball joint), else a ``weld`` of a closing body
  (which carries the leg's last joint) onto the platform, with ``relpose`` the pose at the reference.
  Sub-loops alike: branch 0 continues the leg, the other branches close onto the link after it.
- Cables are spatial tendons from a site on the world (anchor) to a site on the link (attachment),
  pulled by a ``motor`` with ``gear="-1"`` and ``ctrlrange="0 T_max"``: a positive command is a
  positive tension (the actuator force shortens the tendon), read back by an ``actuatorfrc`` sensor.
- Joint names are the mechanism's coordinate names (joint name, plus ``[i]`` for a freedom of a
  multi-DOF joint; a ball keeps the joint name, a helical slide is ``<name>:slide``), body names the
  mechanism's link names, so readouts map back to the mechanism's coordinates.

Solver settings keep the loops closed: ``implicitfast`` at ``timestep`` 1 ms, Newton with enough
iterations, and stiff, nearly hard equality constraints (``solref`` time constant 2·timestep, the
smallest MuJoCo allows; ``solimp`` 0.999 … 0.9999); the gap left is the integration drift, which
scales with timestep². A closing body gets a link-like inertia (a tiny one makes the weld soft).
Joint damping and the servo gains come from one compile of the model without actuators: the
inertia each actuator drives through the closed loops (the others locked) and the gravity load it
holds. A servo's range is the joint's limits, else the widest band around the assembled value whose
ends still close the loops (so random set points stay reachable).
"""

from __future__ import annotations

import math
import re
import shutil
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Literal

import mujoco
import numpy as np
import numpy.typing as npt

from storm_core import Joint, LinkVisuals, Mechanism, SubLoop
from storm_core.io._dynamics import Dynamics
from storm_core.io._visuals import require_usable
from storm_sim.readouts._readouts import joint_screws

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
Actuator = Literal["position", "motor"]
Spherical = Literal["ball", "hinges"]

#: Default simulation time step (s).
TIMESTEP = 1e-3
#: Equality-constraint impedance (dmin, dmax, width, midpoint, power): nearly hard constraints.
EQUALITY_SOLIMP = (0.999, 0.9999, 0.001, 0.5, 2.0)
#: Servo natural frequency (Hz) that sets ``kp`` from the joint-space inertia.
SERVO_HZ = 2.0
#: Time constant (s) of the passive joint damping, from the joint-space inertia.
DAMPING_TIME = 0.5
#: Half-width of the default servo range around the assembled value: radians, and lengths as a
#: fraction of the model size (used when a joint has no finite limits).
SERVO_BAND_ANGLE = 0.25
SERVO_BAND_LENGTH = 0.05
#: Link capsule radius as a fraction of the model size.
RADIUS_FRACTION = 0.015
#: Density of the link geoms (kg/m³).
DENSITY = 1000.0
#: Name of the keyframe that holds the assembled configuration.
KEYFRAME = "assembled"

_ANGLE_ELEMENTS = ("R", "H")


# ---- small rotation helpers -------------------------------------------------------------------

def _rot(axis: FloatArray, angle: float) -> FloatArray:
    """Rotation matrix about the unit ``axis`` by ``angle`` (Rodrigues)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    out: FloatArray = np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)
    return out


def _log(rot: FloatArray) -> FloatArray:
    """Rotation vector of ``rot`` (axis times angle)."""
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rot).reshape(9))
    vel = np.zeros(3)
    mujoco.mju_quat2Vel(vel, quat, 1.0)
    return vel


def _quat(rot: FloatArray) -> FloatArray:
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rot, dtype=float).reshape(9))
    return quat


def _mat(quat: npt.ArrayLike) -> FloatArray:
    out = np.zeros(9)
    q = np.asarray(quat, dtype=float)
    mujoco.mju_quat2Mat(out, q / np.linalg.norm(q))
    return out.reshape(3, 3)


def _spherical_steps(joint: Joint) -> tuple[tuple[int, ...], FloatArray]:
    """Freedom index and rotation axis (reference, proximal frame) of each elementary step of an S."""
    idx, screws = joint.elementary()
    return idx, np.array(screws[:, :3])


def spherical_rotation(joint: Joint, angles: npt.ArrayLike) -> FloatArray:
    """Relative rotation ``(3, 3)`` of a spherical joint at its coordinates ``angles (3,)`` (freedom order):
    the product of its elementary rotations in traversal order (reversed and negated when inverted)."""
    a = np.asarray(angles, dtype=float)
    idx, axes = _spherical_steps(joint)
    out = np.eye(3)
    for f, ax in zip(idx, axes, strict=True):
        out = out @ _rot(ax, float(a[f]))
    return out


def spherical_angles(joint: Joint, rot: npt.ArrayLike, hint: npt.ArrayLike | None = None) -> FloatArray:
    """Coordinates ``(3,)`` (freedom order) of a spherical joint whose relative rotation is ``rot``.

    Orthonormal axes: closed form of the Tait-Bryan decomposition ``B^T R B = Rx(a) Ry(b) Rz(c)``
    (``B`` the step axes, made right-handed by flipping the last), of the two solutions the one
    nearer ``hint`` (default: the principal one, ``|b| <= π/2``), each angle unwrapped to the nearest
    turn of ``hint``. Other axes: Gauss-Newton from ``hint`` (default zero).
    """
    r = np.asarray(rot, dtype=float)
    idx, axes = _spherical_steps(joint)
    h = np.zeros(3) if hint is None else np.asarray(hint, dtype=float)
    hs = h[list(idx)]  # hint in step order
    basis = axes.T
    if np.allclose(basis.T @ basis, np.eye(3), atol=1e-9):
        flip = 1.0 if np.linalg.det(basis) > 0 else -1.0
        b = basis.copy()
        b[:, 2] *= flip
        m = b.T @ r @ b
        t1 = math.atan2(-m[1, 2], m[2, 2])
        t2 = math.atan2(m[0, 2], math.hypot(m[1, 2], m[2, 2]))
        t3 = math.atan2(-m[0, 1], m[0, 0])
        sols = [np.array([t1, t2, flip * t3]), np.array([t1 + math.pi, math.pi - t2, flip * (t3 + math.pi)])]
        sols = [hs + (s - hs + math.pi) % (2 * math.pi) - math.pi for s in sols]
        if hint is None:
            steps = sols[0]  # the principal solution
        else:
            steps = min(sols, key=lambda s: float(np.sum((s - hs) ** 2)))
    else:
        steps = hs.copy()
        for _ in range(50):
            cur = np.eye(3)
            cols = []
            for ax, t in zip(axes, steps, strict=True):
                cols.append(cur @ ax)
                cur = cur @ _rot(ax, float(t))
            err = _log(r @ cur.T)
            if float(np.linalg.norm(err)) < 1e-14:
                break
            steps = steps + np.linalg.lstsq(np.array(cols).T, err, rcond=None)[0]
    out = np.zeros(3)
    out[list(idx)] = steps
    return out


# ---- the build plan ---------------------------------------------------------------------------

@dataclass
class _MjJoint:
    name: str
    type: str  # "hinge" | "slide" | "ball"
    axis: FloatArray
    point: FloatArray  # world, reference
    range: tuple[float, float] | None = None
    coupled: bool = False  # the slide of a helical joint (not a coordinate)


@dataclass
class _Body:
    name: str
    parent: str  # "" = world
    origin: FloatArray
    joints: list[_MjJoint] = field(default_factory=list)
    points: list[FloatArray] = field(default_factory=list)
    closing: bool = False
    slides: list[tuple[FloatArray, FloatArray]] = field(default_factory=list)  # (point, far end) of child P


@dataclass(frozen=True)
class _JointMap:
    """How one mechanism joint appears in MuJoCo (see :meth:`SimMechanism.leg_screws`).

    ``kind``: "direct" (one hinge or slide per elementary step), "helical" (a hinge, and the slide
    coupled to it in ``slides``), "ball" (one ball) or "connect" (an S closed by a connect
    equality: no MuJoCo joint). ``steps``: the MuJoCo joint of each elementary step, in step order
    (a ball: the one ball; a connect: none); ``slides``: per step, the coupled helical slide or "".
    ``parent`` / ``child``: the bodies the joint joins ("" = world); ``centre``: the joint point
    (world, reference).
    """

    joint: Joint
    kind: str
    steps: tuple[str, ...]
    slides: tuple[str, ...]
    parent: str
    child: str
    centre: FloatArray


@dataclass(frozen=True)
class _Closure:
    name: str
    kind: str  # "connect" | "weld"
    body1: str
    body2: str
    point: FloatArray  # world, reference


class _Plan:
    """Bodies, joints and closures of the model, from one traversal of the mechanism in program order."""

    def __init__(self, mech: Mechanism, close_spherical: bool, spherical: Spherical) -> None:
        self.mech = mech
        self.close_spherical = close_spherical
        self.spherical = spherical
        names, steps = mech._links
        self.link_of_step = {int(s): n for n, s in zip(names, steps, strict=True)}
        self.link_index = {n: i for i, n in enumerate(names)}
        self.bodies: dict[str, _Body] = {}
        self.maps: list[_JointMap] = []
        self.closures: list[_Closure] = []
        self.couplings: list[tuple[str, str, str, float]] = []  # (name, slide, hinge, pitch)
        self.world_points: list[FloatArray] = []
        self.step = 0
        self.leg_maps: list[tuple[int, ...]] = []
        self._walk()

    def origin(self, body: str) -> FloatArray:
        return self.bodies[body].origin if body else np.zeros(3)

    def _note_point(self, body: str, point: FloatArray) -> None:
        if body:
            self.bodies[body].points.append(np.array(point))
        else:
            self.world_points.append(np.array(point))

    def _joints_of(self, joint: Joint) -> tuple[str, list[_MjJoint]]:
        """MuJoCo joints of ``joint`` in elementary order, and the map kind."""
        if joint.kind == "S" and not any(joint.actuated) and self.spherical == "ball":
            return "ball", [_MjJoint(joint.name, "ball", np.zeros(3), joint.point)]
        idx, screws = joint.elementary()
        out: list[_MjJoint] = []
        kind = "direct"
        for f, s in zip(idx, screws, strict=True):
            cname = joint.name if joint.dof == 1 else f"{joint.name}[{f}]"
            lo, hi = (float(x) for x in joint.limits[f])
            rng = (lo, hi) if math.isfinite(lo) and math.isfinite(hi) else None
            elem = joint.freedoms[f]
            if elem == "P":
                out.append(_MjJoint(cname, "slide", np.array(s[3:]), joint.point, rng))
            else:
                out.append(_MjJoint(cname, "hinge", np.array(s[:3]), joint.point, rng))
                if elem == "H":
                    kind = "helical"
                    out.append(_MjJoint(f"{cname}:slide", "slide", np.array(s[:3]), joint.point,
                                        coupled=True))
                    self.couplings.append((f"{cname}:pitch", f"{cname}:slide", cname, joint.pitch))
        return kind, out

    def joint(self, joint: Joint, parent: str, target: str | None) -> str:
        """Add ``joint`` after body ``parent``: to a new body (returned), or closing onto ``target``."""
        self.step += joint.dof
        last = self.step - 1
        self._note_point(parent, joint.point)
        if target is not None and joint.kind == "S" and self.close_spherical and not any(joint.actuated):
            self.maps.append(_JointMap(joint, "connect", (), (), parent, target, np.array(joint.point)))
            self.closures.append(_Closure(f"{joint.name}:connect", "connect", parent, target, joint.point))
            self._note_point(target, joint.point)
            return target
        kind, mj = self._joints_of(joint)
        name = self.link_of_step[last] if target is None else f"{joint.name}:end"
        self.bodies[name] = _Body(name, parent, np.array(joint.point), mj, closing=target is not None)
        if parent and joint.kind == "P":
            self.bodies[parent].slides.append((np.array(joint.point), np.array(joint.axes[0])))
        coupled = {j.name for j in mj if j.coupled}
        steps = tuple(j.name for j in mj if not j.coupled)
        slides = tuple(f"{n}:slide" if f"{n}:slide" in coupled else "" for n in steps)
        self.maps.append(_JointMap(joint, kind, steps, slides, parent, target or name, np.array(joint.point)))
        if target is None:
            return name
        self.closures.append(_Closure(f"{joint.name}:weld", "weld", name, target, joint.point))
        self._note_point(target, joint.point)
        return target

    def chain(self, joints: Sequence[Joint], parent: str, target: str | None) -> tuple[str, list[int]]:
        used = []
        for i, j in enumerate(joints):
            used.append(len(self.maps))
            parent = self.joint(j, parent, target if i == len(joints) - 1 else None)
        return parent, used

    def _walk(self) -> None:
        mech = self.mech
        platform: str | None = None
        for li, leg in enumerate(mech.legs):
            parent = ""
            path: list[int] = []
            n = len(leg.elements)
            for ei, e in enumerate(leg.elements):
                target = platform if (li > 0 and ei == n - 1) else None
                if isinstance(e, Joint):
                    path.append(len(self.maps))
                    parent = self.joint(e, parent, target)
                else:
                    assert isinstance(e, SubLoop)
                    start = parent
                    parent, used = self.chain(e.branches[0], start, target)
                    path.extend(used)
                    for branch in e.branches[1:]:
                        self.chain(branch, start, parent)
            if li == 0:
                platform = parent
            self.leg_maps.append(tuple(path))
        assert platform is not None
        self.platform = platform
        parent = platform
        for j in mech.carried:
            parent = self.joint(j, parent, None)
        self.end_body = parent
        for c in mech.cables:
            self._note_point(self.link_body(c.link), c.attachment)
            self.world_points.append(np.array(c.anchor))

    def bodies_after_slide(self, body: str, point: FloatArray) -> list[FloatArray]:
        """Points carried by the body that a slide at ``point`` on ``body`` moves (to size the cylinder)."""
        out: list[FloatArray] = []
        for b in self.bodies.values():
            if b.parent == body and np.allclose(b.origin, point) and b.joints and b.joints[0].type == "slide":
                out.extend(b.points)
        return out

    def link_body(self, link: int) -> str:
        """Body of mechanism link ``link`` ("" = world)."""
        return "" if link == 0 else self.mech.link_names[link]


# ---- XML --------------------------------------------------------------------------------------

def _f(x: float, digits: int = 0) -> str:
    """A number for the XML: the shortest exact form (``repr``), or ``digits`` significant digits."""
    v = float(x)
    s = repr(v) if digits <= 0 else f"{round(v, 9):.{digits}g}"
    if s.endswith(".0"):
        s = s[:-2]
    return "0" if s in ("-0", "0", "-0.0") else s


def _v(v: npt.ArrayLike, digits: int = 0) -> str:
    return " ".join(_f(x, digits) for x in np.asarray(v, dtype=float).reshape(-1))


def _sub(parent: ET.Element, tag: str, **attrs: str) -> ET.Element:
    return ET.SubElement(parent, tag, {k.rstrip("_"): v for k, v in attrs.items()})


def _slug(name: str) -> str:
    """A folder / file name for a model name (registry names pass unchanged: "3-rps")."""
    s = re.sub(r"[^0-9a-zA-Z_-]+", "_", name).strip("_-").lower()
    return s or "mechanism"


@dataclass(frozen=True)
class _Gains:
    damping: dict[str, float]
    kp: dict[str, float]
    inertia: dict[str, float]
    load: dict[str, float]
    ranges: dict[str, tuple[float, float]]
    t_max: float
    #: per joint, a damping the servo must overcome (a file's, N m s/rad or N s/m)
    resisted: dict[str, float] = field(default_factory=dict)


def _scale(plan: _Plan) -> tuple[FloatArray, float]:
    pts = [m.centre for m in plan.maps] + list(plan.world_points)
    for b in plan.bodies.values():
        pts.extend(b.points)
    arr = np.array(pts)
    lo, hi = arr.min(axis=0), arr.max(axis=0)
    return 0.5 * (lo + hi), max(float(np.linalg.norm(hi - lo)), 0.1)


def _camera(centre: FloatArray, size: float) -> tuple[FloatArray, FloatArray]:
    d = np.array([0.45, -1.0, 0.65])
    d /= np.linalg.norm(d)
    dist = 0.55 * size / math.tan(math.radians(22.5))
    x = np.cross([0.0, 0.0, 1.0], d)
    x /= np.linalg.norm(x)
    y = np.cross(d, x)
    return centre + dist * d, np.concatenate([x, y])


def _build_xml(plan: _Plan, q0: FloatArray, qpos: FloatArray | None, gains: _Gains | None,
               actuator: Actuator, timestep: float, visuals: LinkVisuals | None,
               mesh_dir: str | None, dynamics: Dynamics | None = None) -> tuple[str, dict[str, str]]:
    """The model file, and the actuator name per actuated coordinate / cable (name -> kind)."""
    mech = plan.mech
    centre, size = _scale(plan)
    radius = RADIUS_FRACTION * size
    name = mech.name or "mechanism"
    root = ET.Element("mujoco", {"model": name})
    comp = _sub(root, "compiler", angle="radian", autolimits="true")
    if dynamics is not None and dynamics.inertias:
        comp.set("balanceinertia", "true")  # files' tensors often miss the triangle inequality
    if mesh_dir is not None:
        comp.set("meshdir", mesh_dir)
    _sub(root, "option", timestep=_f(timestep), integrator="implicitfast", solver="Newton", iterations="100",
         ls_iterations="50", tolerance="1e-10")
    _sub(root, "statistic", center=_v(centre, 6), extent=_f(size, 6), meansize=_f(radius, 6))
    default = _sub(root, "default")
    _sub(default, "geom", contype="0", conaffinity="0", density=_f(DENSITY))
    _sub(default, "equality", solref=f"{_f(2 * timestep)} 1", solimp=_v(EQUALITY_SOLIMP))
    _sub(default, "site", size=_f(0.6 * radius, 6), rgba="0.9 0.2 0.2 1")
    link = _sub(default, "default", class_="link")
    _sub(link, "geom", type="capsule", size=_f(radius, 6), rgba="0.35 0.55 0.8 1")
    marker = _sub(default, "default", class_="joint")
    _sub(marker, "geom", type="sphere", size=_f(1.4 * radius, 6), rgba="0.9 0.6 0.2 1")
    slide = _sub(default, "default", class_="slide")
    _sub(slide, "geom", type="capsule", size=_f(1.6 * radius, 6), rgba="0.5 0.5 0.55 1")
    closing = _sub(default, "default", class_="closing")
    _sub(closing, "geom", type="sphere", size=_f(0.8 * radius, 6), rgba="0.9 0.6 0.2 0.5")
    base = _sub(default, "default", class_="base")
    _sub(base, "geom", type="sphere", size=_f(2.0 * radius, 6), rgba="0.3 0.3 0.3 1")
    cable = _sub(default, "default", class_="cable")
    _sub(cable, "tendon", width=_f(0.3 * radius, 6), rgba="0.95 0.85 0.1 1")
    if visuals:
        _sub(_sub(default, "default", class_="mesh"), "geom", type="mesh", density="0", group="2",
             rgba="0.7 0.7 0.75 1")
        asset = _sub(root, "asset")
        for (mesh, scale), mname in _mesh_names(visuals).items():
            mfile = Path(mesh).name if mesh_dir is not None else mesh
            _sub(asset, "mesh", name=mname, file=mfile, scale=scale)

    world = _sub(root, "worldbody")
    cam_pos, cam_axes = _camera(centre, size)
    _sub(world, "light", name="key", pos=_v(centre + np.array([0.0, -0.5, 2.0]) * size, 6),
         dir=_v(np.array([0.0, 0.25, -1.0]) / math.hypot(0.25, 1.0), 6), directional="true")
    _sub(world, "camera", name="overview", pos=_v(cam_pos, 6), xyaxes=_v(cam_axes, 6))
    for k, p in enumerate(_unique(plan.world_points)):
        _sub(world, "geom", name=f"base{k}", class_="base", pos=_v(p))
    for c_i, c in enumerate(mech.cables):
        cname = c.name or f"cable{c_i + 1}"
        _sub(world, "site", name=f"{cname}:anchor", pos=_v(c.anchor))

    elements: dict[str, ET.Element] = {"": world}
    armature = _per_mj_joint(plan, dynamics.armature) if dynamics is not None else {}
    for body in plan.bodies.values():
        parent_el = elements[body.parent]
        el = _sub(parent_el, "body", name=body.name, pos=_v(body.origin - plan.origin(body.parent)))
        elements[body.name] = el
        for mj in body.joints:
            attrs = {"name": mj.name, "type": mj.type}
            rel = mj.point - body.origin
            if np.any(rel != 0):
                attrs["pos"] = _v(rel)
            if mj.type != "ball":
                attrs["axis"] = _v(mj.axis)
            if mj.range is not None:
                attrs["range"] = _v(mj.range)
            if gains is not None:
                attrs["damping"] = _f(gains.damping.get(mj.name, 0.0), 4)
            if armature.get(mj.name):
                attrs["armature"] = _f(armature[mj.name], 4)
            ET.SubElement(el, "joint", attrs)
        meshes = () if body.closing or not visuals else tuple(visuals.get(body.name, ()))
        for vis in meshes:
            pose = np.asarray(vis.pose)
            mname = _mesh_names(visuals)[(vis.mesh, _v(vis.scale))] if visuals else ""
            _sub(el, "geom", class_="mesh", mesh=mname, pos=_v(pose[:3, 3] - body.origin),
                 quat=_v(_quat(pose[:3, :3])))
        # with meshes, the capsules stay for the inertia, hidden in group 3
        hidden = {"group": "3"} if meshes else {}
        if body.closing:
            # a closing body moves with the body it is welded to: give it a link-like inertia, since a
            # tiny one makes the weld's regularization (scaled by the inverse inertia) soft
            mass = 0.5 * DENSITY * math.pi * radius**2 * size / 3
            inertia = _v([mass * (0.1 * size) ** 2] * 3, 4)
            _sub(el, "inertial", pos="0 0 0", mass=_f(mass, 4), diaginertia=inertia)
            _sub(el, "geom", class_="closing")
            continue
        own = dynamics.inertias.get(body.name) if dynamics is not None else None
        if own is not None:  # the file's mass properties; the capsules then only show the links
            t = _regular_inertia(own.inertia, own.mass, radius)
            _sub(el, "inertial", pos=_v(own.com - body.origin), mass=_f(own.mass),
                 fullinertia=_v([t[0, 0], t[1, 1], t[2, 2], t[0, 1], t[0, 2], t[1, 2]]))
        _sub(el, "geom", class_="joint", **hidden)
        for p in _unique(body.points):
            rel = p - body.origin
            if float(np.linalg.norm(rel)) > radius:
                _sub(el, "geom", class_="link", fromto=f"0 0 0 {_v(rel)}", **hidden)
        for p, axis in body.slides:
            far = [np.dot(q - p, axis) for q in plan.bodies_after_slide(body.name, p)]
            length = 0.5 * max(far) if far and max(far) > 2 * radius else 4 * radius
            a = p - body.origin
            _sub(el, "geom", class_="slide", fromto=f"{_v(a)} {_v(a + length * axis)}", **hidden)
        for c_i, c in enumerate(mech.cables):
            if plan.link_body(c.link) == body.name:
                cname = c.name or f"cable{c_i + 1}"
                _sub(el, "site", name=f"{cname}:attachment", pos=_v(c.attachment - body.origin))

    eq_el = _sub(root, "equality") if plan.closures or plan.couplings else None
    for cl in plan.closures:
        assert eq_el is not None
        if cl.kind == "connect":
            _sub(eq_el, "connect", name=cl.name, body1=cl.body1, body2=cl.body2,
                 anchor=_v(cl.point - plan.origin(cl.body1)))
        else:
            # MuJoCo welds body1's point relpose.pos onto body2's point anchor and body2's frame onto
            # body1's frame turned by relpose.quat: both the closure point, frames aligned at reference
            _sub(eq_el, "weld", name=cl.name, body1=cl.body1, body2=cl.body2,
                 anchor=_v(cl.point - plan.origin(cl.body2)),
                 relpose=f"{_v(cl.point - plan.origin(cl.body1))} 1 0 0 0")
    for cname, slide_j, hinge_j, pitch in plan.couplings:
        assert eq_el is not None
        _sub(eq_el, "joint", name=cname, joint1=slide_j, joint2=hinge_j, polycoef=f"0 {_f(pitch)} 0 0 0")

    if mech.cables:
        tendon = _sub(root, "tendon")
        for c_i, c in enumerate(mech.cables):
            cname = c.name or f"cable{c_i + 1}"
            sp = _sub(tendon, "spatial", name=cname, class_="cable")
            _sub(sp, "site", site=f"{cname}:anchor")
            _sub(sp, "site", site=f"{cname}:attachment")

    kinds: dict[str, str] = {}
    ctrl: list[float] = []
    if gains is not None:
        act_el = _sub(root, "actuator")
        entries: list[tuple[int, str, dict[str, str], float]] = []  # coordinate, tag, attributes, ctrl
        for m in plan.maps:
            j = m.joint
            if not any(j.actuated):
                continue
            if m.kind in ("ball", "connect"):  # not reached: an actuated S is built as hinges
                raise ValueError(f"{j.label}: an actuated spherical joint needs hinges in the MuJoCo model")
            idx, _ = j.elementary()
            for f, jname in zip(idx, m.steps, strict=True):
                if not j.actuated[f]:
                    continue
                coord = mech.index(j.name, f)
                lo, hi = gains.ranges[jname]
                kp, _, _ = _servo_gains(gains, jname, timestep)
                if actuator == "position":
                    entries.append((coord, "position", servo_attributes(gains, jname, timestep),
                                    float(q0[coord])))
                else:
                    tau = max(kp * (hi - lo) / 2, 3.0 * gains.load[jname])
                    attrs = {"name": jname, "joint": jname, "ctrlrange": f"{_f(-tau, 4)} {_f(tau, 4)}"}
                    entries.append((coord, "motor", attrs, 0.0))
        for _, tag, attrs, value in sorted(entries, key=lambda e: e[0]):  # coordinate order
            ET.SubElement(act_el, tag, attrs)
            ctrl.append(value)
            kinds[attrs["name"]] = actuator
        for c_i, c in enumerate(mech.cables):
            cname = c.name or f"cable{c_i + 1}"
            _sub(act_el, "motor", name=cname, tendon=cname, gear="-1", ctrlrange=f"0 {_f(gains.t_max, 4)}")
            ctrl.append(0.0)
            kinds[cname] = "cable"
        if mech.cables:
            sens = _sub(root, "sensor")
            for c_i, c in enumerate(mech.cables):
                cname = c.name or f"cable{c_i + 1}"
                _sub(sens, "actuatorfrc", name=f"{cname}:tension", actuator=cname)
        if not len(act_el):
            root.remove(act_el)
    if qpos is not None:
        key = _sub(_sub(root, "keyframe"), "key", name=KEYFRAME, qpos=_v(qpos))
        if ctrl:
            key.set("ctrl", _v(ctrl))
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode") + "\n", kinds


def _regular_inertia(tensor: FloatArray, mass: float, radius: float) -> FloatArray:
    """A file's inertia tensor with its principal values raised, if need be, to at least a solid sphere's
    of the link radius (``0.4 m r²``): MuJoCo refuses a moving body without inertia (a point mass). Adding
    a multiple of the identity keeps the principal axes and the triangle inequality."""
    t = 0.5 * (tensor + tensor.T)
    floor = 0.4 * mass * radius**2
    low = float(np.linalg.eigvalsh(t)[0])
    out: FloatArray = t + max(floor - low, 0.0) * np.eye(3)
    return out


def _mesh_names(visuals: LinkVisuals) -> dict[tuple[str, str], str]:
    """One MuJoCo mesh asset per (file, scale), named after the file (``bar``, ``bar_2``, ...)."""
    out: dict[tuple[str, str], str] = {}
    for items in visuals.values():
        for vis in items:
            key = (vis.mesh, _v(vis.scale))
            if key not in out:
                stem = re.sub(r"[^0-9A-Za-z_.-]", "_", Path(vis.mesh).stem) or "mesh"
                taken = set(out.values())
                name, k = stem, 1
                while name in taken:
                    k += 1
                    name = f"{stem}_{k}"
                out[key] = name
    return out


def _unique(points: Sequence[FloatArray]) -> list[FloatArray]:
    out: list[FloatArray] = []
    for p in points:
        if not any(np.allclose(p, q, atol=1e-12) for q in out):
            out.append(np.asarray(p))
    return out


# ---- the simulated mechanism ------------------------------------------------------------------

@dataclass(frozen=True)
class ClosureGaps:
    """Violation of each loop-closing equality at one state: ``names``, ``kinds`` ("connect" /
    "weld"), ``distance (n,)`` between the two anchor points (m) and ``angle (n,)`` between the two
    weld frames (rad; 0 for a connect)."""

    names: tuple[str, ...]
    kinds: tuple[str, ...]
    distance: FloatArray
    angle: FloatArray

    @property
    def max_distance(self) -> float:
        return float(self.distance.max()) if self.distance.size else 0.0

    @property
    def max_angle(self) -> float:
        return float(self.angle.max()) if self.angle.size else 0.0


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise cross products of ``(..., 3)`` arrays (np.cross is slow on small arrays)."""
    out: FloatArray = np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                                a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                                a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], -1)
    return out


def _qmul(a: FloatArray, b: FloatArray) -> FloatArray:
    """Quaternion products ``a ⊗ b`` of ``(..., 4)`` arrays (w, x, y, z)."""
    aw, av = a[..., :1], a[..., 1:]
    bw, bv = b[..., :1], b[..., 1:]
    out: FloatArray = np.concatenate([aw * bw - np.sum(av * bv, -1, keepdims=True),
                                      aw * bv + bw * av + _cross(av, bv)], -1)
    return out


@dataclass(frozen=True)
class _GapProbe:
    """The loop-closing equalities of a model, as body frames and local anchors (vectorized gaps).

    Equality ``k`` holds when body ``b1[k]``'s point ``a1[k]`` meets body ``b2[k]``'s point ``a2[k]``
    and (welds) the frames ``xquat[b1] ⊗ r1`` and ``xquat[b2] ⊗ r2`` agree.
    """

    ids: IntArray
    names: tuple[str, ...]
    kinds: tuple[str, ...]
    weld: npt.NDArray[np.bool_]
    b1: IntArray
    b2: IntArray
    a1: FloatArray
    a2: FloatArray
    r1: FloatArray
    r2: FloatArray

    @classmethod
    def of(cls, model: mujoco.MjModel) -> _GapProbe:
        rows = []
        for i in range(model.neq):
            etype = int(model.eq_type[i])
            if etype not in (int(mujoco.mjtEq.mjEQ_CONNECT), int(mujoco.mjtEq.mjEQ_WELD)):
                continue
            weld = etype == int(mujoco.mjtEq.mjEQ_WELD)
            o1, o2 = int(model.eq_obj1id[i]), int(model.eq_obj2id[i])
            d = np.array(model.eq_data[i])
            ident = np.array([1.0, 0.0, 0.0, 0.0])
            if int(model.eq_objtype[i]) == int(mujoco.mjtObj.mjOBJ_SITE):
                row = (int(model.site_bodyid[o1]), int(model.site_bodyid[o2]),
                       np.array(model.site_pos[o1]), np.array(model.site_pos[o2]),
                       np.array(model.site_quat[o1]), np.array(model.site_quat[o2]))
            elif weld:  # MuJoCo: body1's point eq_data[3:6] on body2's point eq_data[0:3]; q2 = q1 ⊗ relquat
                row = (o1, o2, d[3:6], d[0:3], d[6:10], ident)
            else:  # connect: body1's point eq_data[0:3] on body2's point eq_data[3:6]
                row = (o1, o2, d[0:3], d[3:6], ident, ident)
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_EQUALITY, i) or f"equality{i}"
            rows.append((i, name, "weld" if weld else "connect", weld, *row))
        if not rows:
            z3, z4 = np.zeros((0, 3)), np.zeros((0, 4))
            zi = np.zeros(0, np.int64)
            return cls(zi, (), (), np.zeros(0, bool), zi, zi, z3, z3, z4, z4)
        cols = list(zip(*rows, strict=True))
        return cls(np.array(cols[0], np.int64), tuple(cols[1]), tuple(cols[2]), np.array(cols[3], bool),
                   np.array(cols[4], np.int64), np.array(cols[5], np.int64), np.array(cols[6]),
                   np.array(cols[7]), np.array(cols[8]), np.array(cols[9]))

    def measure(self, xpos: FloatArray, xmat: FloatArray, xquat: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Distances and angles ``(..., n)`` from body frames ``xpos (..., nbody, 3)``,
        ``xmat (..., nbody, 9)``, ``xquat (..., nbody, 4)`` (a batch of recorded states at once)."""
        rot = xmat.reshape(*xmat.shape[:-1], 3, 3)
        p1 = xpos[..., self.b1, :] + np.einsum("...kij,kj->...ki", rot[..., self.b1, :, :], self.a1)
        p2 = xpos[..., self.b2, :] + np.einsum("...kij,kj->...ki", rot[..., self.b2, :, :], self.a2)
        q1 = _qmul(xquat[..., self.b1, :], self.r1)
        q2 = _qmul(xquat[..., self.b2, :], self.r2) * np.array([1.0, -1.0, -1.0, -1.0])
        err = _qmul(q2, q1)
        half = np.arctan2(np.linalg.norm(err[..., 1:], axis=-1), np.abs(err[..., 0]))
        angle = np.where(self.weld, 2.0 * half, 0.0)
        return np.linalg.norm(p1 - p2, axis=-1), angle

    def __call__(self, data: mujoco.MjData) -> ClosureGaps:
        keep = np.flatnonzero(np.asarray(data.eq_active, bool)[self.ids])
        dist, angle = self.measure(np.asarray(data.xpos), np.asarray(data.xmat), np.asarray(data.xquat))
        return ClosureGaps(tuple(self.names[k] for k in keep), tuple(self.kinds[k] for k in keep), dist[keep],
                           angle[keep])


def closure_gaps(model: mujoco.MjModel, data: mujoco.MjData) -> ClosureGaps:
    """Gaps of every active ``connect`` / ``weld`` equality of any model at the current state.

    Uses ``data.xpos``/``xmat``/``xquat`` (after ``mj_kinematics``, ``mj_forward`` or ``mj_step``) and
    the compiled anchors in ``model.eq_data``, as MuJoCo's constraint does: connect anchors at
    ``eq_data[0:3]`` (body1) and ``[3:6]`` (body2); weld anchors at ``[3:6]`` (body1) and ``[0:3]``
    (body2), orientation error ``neg(q2) · q1 · relquat``; site-defined ones from the site frames.
    """
    return _GapProbe.of(model)(data)


def warning_counts(data: mujoco.MjData) -> dict[str, int]:
    """Non-zero MuJoCo warning counters of ``data`` by warning name (empty when all is well)."""
    out = {}
    for wname, w in mujoco.mjtWarning.__members__.items():
        if wname == "mjNWARNING":
            continue
        n = int(data.warning[int(w)].number)
        if n:
            out[wname] = n
    return out


@dataclass(frozen=True, eq=False)
class SimMechanism:
    """A mechanism as a MuJoCo model, with the map from its coordinates to MuJoCo's state.

    ``xml``: the model file (MJCF text); ``model``: it compiled (on first use); ``mechanism``: the
    source; ``q0 (nq,)``: the assembled configuration in the ``"assembled"`` keyframe.
    Per mechanism coordinate ``i`` (the order of ``mechanism.coordinates``): ``joints[i]`` the MuJoCo
    joint ("" for an S closed by a connect), ``kinds[i]`` ("hinge", "slide", "ball", "connect"),
    ``qpos_address[i]`` / ``qvel_address[i]`` its entries (a ball: the first of its 4 / 3; −1 for a
    connect), so for hinges and slides ``qpos[qpos_address[i]] == q[i]``; balls convert through
    :meth:`qpos` and :meth:`coordinates`. ``platform``: the platform (or end-effector) body;
    ``end_body``: the end of the carried chain (hybrid) or the platform. ``tendons``: one spatial
    tendon per cable; ``actuators``: actuator names (actuated coordinates in coordinate order, then
    the cables);
    ``tension_sensors``: one ``actuatorfrc`` sensor per cable (tension, N, positive when pulling);
    ``closures``: names of the loop-closing equalities.
    """

    xml: str
    mechanism: Mechanism
    q0: FloatArray
    joints: tuple[str, ...]
    kinds: tuple[str, ...]
    qpos_address: IntArray
    qvel_address: IntArray
    platform: str
    end_body: str
    tendons: tuple[str, ...]
    actuators: tuple[str, ...]
    tension_sensors: tuple[str, ...]
    closures: tuple[str, ...]
    maps: tuple[_JointMap, ...] = field(repr=False)
    leg_maps: tuple[tuple[int, ...], ...] = field(repr=False)

    @cached_property
    def model(self) -> mujoco.MjModel:
        """The compiled model (compiled once, on first use)."""
        return mujoco.MjModel.from_xml_string(self.xml)

    def make_data(self, q: npt.ArrayLike | None = None) -> mujoco.MjData:
        """A fresh ``MjData`` at the assembled configuration (or at ``q``), after ``mj_forward``."""
        data = mujoco.MjData(self.model)
        mujoco.mj_resetDataKeyframe(self.model, data, 0)
        if q is not None:
            data.qpos[:] = self.qpos(q)
        mujoco.mj_forward(self.model, data)
        return data

    # ---- coordinates <-> MuJoCo state ---------------------------------------------------------
    def _offset(self, joint: Joint) -> int:
        return self.mechanism.index(joint.name, 0)

    def qpos(self, q: npt.ArrayLike) -> FloatArray:
        """MuJoCo ``qpos (nq_mj,)`` of the mechanism configuration ``q (nq,)`` (helical slides and ball
        quaternions included; an S closed by a connect has no entry)."""
        qq = np.asarray(q, dtype=float)
        if qq.shape != (self.mechanism.nq,):
            raise ValueError(f"q: expected shape ({self.mechanism.nq},), got {qq.shape}")
        model = self.model
        out = np.array(model.qpos0)
        for m in self.maps:
            j = m.joint
            off = self._offset(j)
            if m.kind == "connect":
                continue
            if m.kind == "ball":
                adr = model.jnt_qposadr[_jid(model, m.steps[0])]
                out[adr:adr + 4] = _quat(spherical_rotation(j, qq[off:off + 3]))
                continue
            idx, _ = j.elementary()
            for f, n, sl in zip(idx, m.steps, m.slides, strict=True):
                out[model.jnt_qposadr[_jid(model, n)]] = qq[off + f]
                if sl:
                    out[model.jnt_qposadr[_jid(model, sl)]] = j.pitch * qq[off + f]
        return out

    def coordinates(self, data: mujoco.MjData, hint: npt.ArrayLike | None = None) -> FloatArray:
        """Mechanism coordinates ``(nq,)`` at the state of ``data`` (needs ``xmat`` filled for an S closed by
        a connect). Spherical angles are chosen nearest ``hint (nq,)`` (see :func:`spherical_angles`)."""
        model = self.model
        out = np.zeros(self.mechanism.nq)
        h = None if hint is None else np.asarray(hint, dtype=float)
        for m in self.maps:
            j = m.joint
            off = self._offset(j)
            if m.kind in ("ball", "connect"):
                out[off:off + 3] = spherical_angles(j, self._relative_rotation(m, data),
                                                    None if h is None else h[off:off + 3])
                continue
            idx, _ = j.elementary()
            for f, n in zip(idx, m.steps, strict=True):
                out[off + f] = data.qpos[model.jnt_qposadr[_jid(model, n)]]
        return out

    def _relative_rotation(self, m: _JointMap, data: mujoco.MjData) -> FloatArray:
        model = self.model
        if m.kind == "ball":
            adr = model.jnt_qposadr[_jid(model, m.steps[0])]
            return _mat(data.qpos[adr:adr + 4])
        rp = _body_rot(model, data, m.parent)
        rc = _body_rot(model, data, m.child)
        out: FloatArray = rp.T @ rc
        return out

    def reset(self, data: mujoco.MjData, q: npt.ArrayLike | None = None) -> None:
        """Put ``data`` at configuration ``q`` (default: the assembled one) at rest, controls at the
        keyframe's, then ``mj_forward``."""
        mujoco.mj_resetDataKeyframe(self.model, data, 0)
        if q is not None:
            data.qpos[:] = self.qpos(q)
        mujoco.mj_forward(self.model, data)

    # ---- readouts ----------------------------------------------------------------------------
    def leg_screws(self, data: mujoco.MjData, hint: npt.ArrayLike | None = None) -> list[FloatArray]:
        """Joint screws ``(k_L, 6)`` of each leg read from the simulated state, in the order of
        ``mechanism.leg_screws(q)`` (elementary steps; sub-loops: branch 0).

        Hinges and slides through :func:`storm_sim.joint_screws` (``xanchor``, ``xaxis``); a helical
        joint is its hinge twist plus ``pitch`` times its slide twist; a spherical joint is three
        rotations through its centre about the parent-frame axes turned by the preceding steps, at
        the angles decomposed from the relative rotation of its two bodies (nearest ``hint``).
        """
        model = self.model
        h = None if hint is None else np.asarray(hint, dtype=float)
        out = []
        for path in self.leg_maps:
            rows: list[FloatArray] = []
            for mi in path:
                m = self.maps[mi]
                rows.extend(self._joint_rows(model, data, m, h))
            out.append(np.array(rows).reshape(-1, 6))
        return out

    def _joint_rows(self, model: mujoco.MjModel, data: mujoco.MjData, m: _JointMap,
                    hint: FloatArray | None) -> list[FloatArray]:
        j = m.joint
        if m.kind == "direct":
            return [joint_screws(model, data, n).twists[0] for n in m.steps]
        if m.kind == "helical":
            hinge = joint_screws(model, data, m.steps[0]).twists[0]
            slide = joint_screws(model, data, m.slides[0]).twists[0]
            return [hinge + j.pitch * slide]
        off = self._offset(j)
        near = None if hint is None else hint[off:off + 3]
        angles = spherical_angles(j, self._relative_rotation(m, data), near)
        rp = _body_rot(model, data, m.parent)
        if m.kind == "ball":
            centre = np.array(data.xanchor[_jid(model, m.steps[0])])
        else:
            centre = _body_point(model, data, m.parent, m.centre - self._origin(m.parent))
        idx, axes = _spherical_steps(j)
        cur = rp
        rows = []
        for f, ax in zip(idx, axes, strict=True):
            w = cur @ ax
            rows.append(np.concatenate([w, np.cross(centre, w)]))
            cur = cur @ _rot(ax, float(angles[f]))
        return rows

    def _origin(self, body: str) -> FloatArray:
        if not body:
            return np.zeros(3)
        model = self.model
        bid = _bid(model, body)
        # reference world position of the body: the sum of the body offsets up the tree (frames are
        # world-aligned at the reference)
        pos = np.zeros(3)
        while bid > 0:
            pos += model.body_pos[bid]
            bid = int(model.body_parentid[bid])
        return pos

    @cached_property
    def _gaps(self) -> _GapProbe:
        return _GapProbe.of(self.model)

    def closure_gaps(self, data: mujoco.MjData) -> ClosureGaps:
        """Gaps of the loop-closing equalities at the state of ``data`` (see :func:`closure_gaps`)."""
        return self._gaps(data)

    def tensions(self, data: mujoco.MjData) -> FloatArray:
        """Cable tensions ``(n_cables,)`` (N, from the ``actuatorfrc`` sensors; positive = pulling)."""
        model = self.model
        out = np.zeros(len(self.tension_sensors))
        for i, s in enumerate(self.tension_sensors):
            sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, s)
            out[i] = data.sensordata[model.sensor_adr[sid]]
        return out


def sim_leg_screws(sim: SimMechanism, data: mujoco.MjData,
                   hint: npt.ArrayLike | None = None) -> list[FloatArray]:
    """Joint screws of each leg read from the simulated state, in the order of ``mechanism.leg_screws(q)``
    (the same as :meth:`SimMechanism.leg_screws`)."""
    return sim.leg_screws(data, hint)


def _jid(model: mujoco.MjModel, name: str) -> int:
    jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
    if jid < 0:
        raise ValueError(f"joint: no joint named {name!r} in the model")
    return int(jid)


def _bid(model: mujoco.MjModel, name: str) -> int:
    bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    if bid < 0:
        raise ValueError(f"body: no body named {name!r} in the model")
    return int(bid)


def _body_rot(model: mujoco.MjModel, data: mujoco.MjData, body: str) -> FloatArray:
    if not body:
        return np.eye(3)
    return np.array(data.xmat[_bid(model, body)]).reshape(3, 3)


def _body_point(model: mujoco.MjModel, data: mujoco.MjData, body: str, local: FloatArray) -> FloatArray:
    if not body:
        return np.array(local)
    bid = _bid(model, body)
    out: FloatArray = data.xpos[bid] + data.xmat[bid].reshape(3, 3) @ local
    return out


# ---- random-actuation rollouts ----------------------------------------------------------------

@dataclass(frozen=True)
class Rollout:
    """A simulated run under random actuation (:func:`random_rollout`): ``steps`` of the model's time
    step (``duration`` s simulated), per loop-closing equality (``closures``) the largest gap
    ``max_distance (n,)`` (m) and ``max_angle (n,)`` (rad) over the run, MuJoCo's non-zero
    ``warnings`` counters and whether the state stayed ``finite``."""

    steps: int
    duration: float
    closures: tuple[str, ...]
    max_distance: FloatArray
    max_angle: FloatArray
    warnings: dict[str, int]
    finite: bool

    @property
    def worst_distance(self) -> float:
        return float(self.max_distance.max()) if self.max_distance.size else 0.0

    @property
    def worst_angle(self) -> float:
        return float(self.max_angle.max()) if self.max_angle.size else 0.0


def random_controls(model: mujoco.MjModel, steps: int, start: npt.ArrayLike, *, seed: int = 0,
                    hold: float = 0.25) -> FloatArray:
    """``(steps, nu)`` controls: piecewise linear from ``start`` through points drawn uniformly in each
    actuator's ``ctrlrange`` every ``hold`` seconds (so servos see ramps, not steps)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed: must be a non-negative integer (of the random actuation), got {seed!r}")
    rng = np.random.default_rng(seed)
    lo, hi = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
    every = max(1, int(round(hold / model.opt.timestep)))
    n_knots = steps // every + 2
    knots = rng.uniform(lo, hi, size=(n_knots, model.nu))
    knots[0] = np.clip(np.asarray(start, dtype=float), lo, hi)
    t = np.arange(steps) / every
    k = np.floor(t).astype(np.int64)
    frac = (t - k)[:, None]
    out: FloatArray = (1.0 - frac) * knots[k] + frac * knots[k + 1]
    return out


def random_rollout(sim: SimMechanism, duration: float = 5.0, *, seed: int = 0, hold: float = 0.25,
                   q: npt.ArrayLike | None = None, chunk: int = 500) -> Rollout:
    """Step ``sim`` for ``duration`` simulated seconds from the assembled configuration (or ``q``) under
    random actuation (:func:`random_controls`), measuring every loop-closure gap at every step."""
    model = sim.model
    data = sim.make_data(q)
    steps = int(round(duration / model.opt.timestep))
    ctrl = random_controls(model, steps, data.ctrl, seed=seed, hold=hold)
    probe = sim._gaps
    n = len(probe.names)
    max_d, max_a = np.zeros(n), np.zeros(n)
    xpos = np.zeros((chunk, model.nbody, 3))
    xmat = np.zeros((chunk, model.nbody, 9))
    xquat = np.zeros((chunk, model.nbody, 4))
    finite = True
    i = 0
    while i < steps:
        m = min(chunk, steps - i)
        for k in range(m):
            data.ctrl[:] = ctrl[i + k]
            mujoco.mj_step(model, data)
            xpos[k] = data.xpos
            xmat[k] = data.xmat
            xquat[k] = data.xquat
        i += m
        if n:
            dist, ang = probe.measure(xpos[:m], xmat[:m], xquat[:m])
            max_d = np.maximum(max_d, dist.max(axis=0))
            max_a = np.maximum(max_a, ang.max(axis=0))
        if not (np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))):
            finite = False
            break
    return Rollout(i, i * float(model.opt.timestep), probe.names, max_d, max_a, warning_counts(data), finite)


# ---- building ---------------------------------------------------------------------------------

def _actuated_joint_names(plan: _Plan) -> list[str]:
    out: list[str] = []
    for m in plan.maps:
        j = m.joint
        if m.kind in ("ball", "connect") or not any(j.actuated):
            continue
        idx, _ = j.elementary()
        out.extend(n for f, n in zip(idx, m.steps, strict=True) if j.actuated[f])
    return out


def _equality_jacobian(model: mujoco.MjModel, data: mujoco.MjData) -> FloatArray:
    """Rows of the constraint Jacobian ``(n_eq_rows, nv)`` of the equality constraints at ``data``."""
    n = int(data.nefc)
    if mujoco.mj_isSparse(model):
        jac = np.zeros((n, model.nv))
        mujoco.mju_sparse2dense(jac, data.efc_J, data.efc_J_rownnz[:n], data.efc_J_rowadr[:n],
                                data.efc_J_colind)
    else:
        jac = np.array(data.efc_J[: n * model.nv]).reshape(n, model.nv)
    keep = np.asarray(data.efc_type[:n]) == int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)
    out: FloatArray = jac[keep]
    return out


def _measure_gains(model: mujoco.MjModel, data: mujoco.MjData, actuated: Sequence[str]) -> _Gains:
    """Joint damping from each joint's own inertia; for each actuated joint the inertia and the gravity
    load it sees through the closed loops with the other actuators locked.

    Closed-loop motions are the null space ``N`` of the equality Jacobian and the locked actuators;
    with ``g`` the row of ``N`` of the actuated dof, the least kinetic-energy motion of unit speed has
    inertia ``1 / (g K⁻¹ gᵀ)`` (``K = Nᵀ M N``) and feels the generalized gravity force along it.
    """
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    diag = np.diag(full)
    damping: dict[str, float] = {}
    own: dict[str, float] = {}
    for jid in range(model.njnt):
        jname = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, jid)
        dof = int(model.jnt_dofadr[jid])
        ndof = 3 if int(model.jnt_type[jid]) == int(mujoco.mjtJoint.mjJNT_BALL) else 1
        own[jname] = float(diag[dof:dof + ndof].mean())
        damping[jname] = own[jname] / DAMPING_TIME
    jeq = _equality_jacobian(model, data)
    dofs = {n: int(model.jnt_dofadr[_jid(model, n)]) for n in actuated}
    kp: dict[str, float] = {}
    inertia: dict[str, float] = {}
    load: dict[str, float] = {}
    omega = 2 * math.pi * SERVO_HZ
    for n, v in dofs.items():
        lock = np.zeros((len(dofs) - 1, model.nv))
        for r, w in enumerate(w for o, w in dofs.items() if o != n):
            lock[r, w] = 1.0
        a = np.vstack([jeq, lock])
        if a.shape[0]:
            _, sv, vt = np.linalg.svd(a)
            rank = int(np.sum(sv > 1e-9 * max(float(sv[0]), 1e-300))) if sv.size else 0
            basis = vt[rank:].T
        else:
            basis = np.eye(model.nv)
        g = basis[v]
        i_eff, tau = own[n], 0.0
        if basis.shape[1] and float(np.linalg.norm(g)) > 1e-12:
            k = basis.T @ full @ basis
            c = np.linalg.solve(k, g)
            i_eff = 1.0 / float(g @ c)
            motion = basis @ (c * i_eff)  # unit speed of dof v
            tau = abs(float(motion @ data.qfrc_bias))
        inertia[n] = i_eff
        kp[n] = i_eff * omega**2
        load[n] = tau
    mass = float(model.body_mass.sum())
    return _Gains(damping, kp, inertia, load, {}, 2.0 * mass * 9.81)


def _servo_gains(gains: _Gains, name: str, timestep: float) -> tuple[float, float, float]:
    """``kp``, critically damped ``kv`` and the force limit of the position servo of joint ``name``."""
    lo, hi = gains.ranges[name]
    # stiff enough that the gravity load sags the servo by at most a twentieth of its range, and that a
    # heavily damped joint (a file's damping) still follows at SERVO_HZ (the slow pole kp / damping),
    # soft enough to stay well inside the explicit stability limit of the time step
    kp = max(gains.kp[name], 20.0 * gains.load[name] / max(hi - lo, 1e-9),
             2 * math.pi * SERVO_HZ * gains.resisted.get(name, 0.0))
    kp = min(kp, gains.inertia[name] * (0.25 / timestep) ** 2)
    fmax = max(2.0 * kp * (hi - lo), 3.0 * gains.load[name])
    return kp, 2.0 * math.sqrt(kp * gains.inertia[name]), fmax


def servo_attributes(gains: _Gains, name: str, timestep: float) -> dict[str, str]:
    """The MJCF ``<position>`` attributes of the servo of joint ``name`` (:func:`_servo_gains`)."""
    lo, hi = gains.ranges[name]
    kp, kv, fmax = _servo_gains(gains, name, timestep)
    return {"name": name, "joint": name, "kp": _f(kp, 4), "kv": _f(kv, 4), "ctrlrange": f"{_f(lo)} {_f(hi)}",
            "forcerange": f"{_f(-fmax, 4)} {_f(fmax, 4)}"}


def _servo_ranges(plan: _Plan, q0: FloatArray, size: float) -> dict[str, tuple[float, float]]:
    """Control range per actuated MuJoCo joint: the joint's limits when finite, else the widest band
    ``value ± band / 2**k`` (``k`` = 0 … 6; band ``SERVO_BAND_ANGLE`` rad or ``SERVO_BAND_LENGTH · size``)
    whose two ends close the loops with the other actuated coordinates held (``mechanism.close``, one
    batched solve), so that random set points stay reachable; a mechanism that only moves
    infinitesimally gets the narrowest band."""
    mech = plan.mech
    rows: list[tuple[str, int, float, float, float]] = []  # name, coordinate, value, lo, hi (limits)
    for m in plan.maps:
        j = m.joint
        if m.kind in ("ball", "connect") or not any(j.actuated):
            continue
        idx, _ = j.elementary()
        for f, n in zip(idx, m.steps, strict=True):
            if j.actuated[f]:
                lo, hi = (float(x) for x in j.limits[f])
                c = mech.index(j.name, f)
                band = SERVO_BAND_ANGLE if j.freedoms[f] in _ANGLE_ELEMENTS else SERVO_BAND_LENGTH * size
                rows.append((n, c, band, lo, hi))
    out: dict[str, tuple[float, float]] = {}
    free = [r for r in rows if not (math.isfinite(r[3]) and math.isfinite(r[4]))]
    for n, _, _, lo, hi in rows:
        if math.isfinite(lo) and math.isfinite(hi):
            out[n] = (lo, hi)
    if not free:
        return out
    scales = 0.5 ** np.arange(7)
    trial = np.tile(q0, (len(free), scales.size, 2, 1))
    for i, (_, c, band, _, _) in enumerate(free):
        trial[i, :, 0, c] -= band * scales
        trial[i, :, 1, c] += band * scales
    converged: npt.NDArray[np.bool_] = np.asarray(mech.close(trial, tol=1e-10, max_iter=50).converged)
    ok: npt.NDArray[np.bool_] = np.all(converged, axis=2)
    for i, (n, c, band, _, _) in enumerate(free):
        good = np.flatnonzero(ok[i])
        half = band * float(scales[good[0]] if good.size else scales[-1])
        out[n] = (float(q0[c]) - half, float(q0[c]) + half)
    return out


def _per_mj_joint(plan: _Plan, values: dict[str, float]) -> dict[str, float]:
    """A file's value per mechanism joint (damping, armature) on every MuJoCo joint that carries it."""
    out: dict[str, float] = {}
    for m in plan.maps:
        d = values.get(m.joint.name)
        if d is None:
            continue
        for name in (*m.steps, *(n for n in m.slides if n)):
            out[name] = float(d)
    return out


def build_sim(mechanism: Mechanism, q: npt.ArrayLike | None = None, *, actuator: Actuator = "position",
              timestep: float = TIMESTEP, spherical: Spherical = "ball", close_spherical: bool = True,
              visuals: LinkVisuals | None = None, mesh_dir: str | None = None,
              dynamics: Dynamics | None = None) -> SimMechanism:
    """The MuJoCo model of ``mechanism`` (see the module docstring), assembled at ``q``.

    ``q (nq,)``: a start configuration, closed with ``mechanism.close(q)`` holding the actuated
    coordinates (default: the reference, closed by construction); it becomes the ``"assembled"``
    keyframe and the servo set points. ``actuator``: "position" servos (``kp`` for a 2 Hz natural
    frequency on the joint's own inertia, critically damped, range = the joint limits or a band
    around the assembled value) or "motor" (torque/force in ±kp·band). ``timestep``: seconds (the
    equality ``solref`` time constant is 2·timestep). ``spherical``: an S as a MuJoCo "ball" or as three
    "hinges" (an actuated S is always three hinges, one servo each). ``close_spherical``: close a leg
    that ends in an unactuated S with a connect (else the S and a weld). ``visuals``: meshes per link
    name (they replace the capsules, which stay as hidden inertia); ``mesh_dir``: the compiler
    ``meshdir`` (mesh files are then referred to by file name). ``dynamics``: the file's mass properties
    and joint damping (:mod:`storm_core.io._dynamics`, by mechanism link and joint name): a link with
    an inertia gets it instead of the capsules' (density :data:`DENSITY`), a joint with a damping gets
    it instead of the default one (inertia / :data:`DAMPING_TIME`), and its armature.
    """
    if not isinstance(mechanism, Mechanism):
        raise ValueError(f"mechanism: expected a storm_core Mechanism, got {type(mechanism).__name__}")
    if spherical not in ("ball", "hinges"):
        raise ValueError(f"spherical: must be 'ball' or 'hinges', got {spherical!r}")
    if actuator not in ("position", "motor"):
        raise ValueError(f"actuator: must be 'position' or 'motor', got {actuator!r}")
    if not (math.isfinite(timestep) and timestep > 0):
        raise ValueError(f"timestep: must be a positive number of seconds, got {timestep!r}")
    require_usable(visuals)  # a mesh that was not found, not readable or refused (storm_core.io._visuals)
    if q is None:
        q0 = np.zeros(mechanism.nq)
    else:
        res = mechanism.close(np.asarray(q, dtype=float))
        if not bool(res.converged):
            err = float(np.max(res.error))
            raise ValueError(f"q: the loops do not close from this configuration (error {err:.3e})")
        q0 = np.array(res.q)
    plan = _Plan(mechanism, close_spherical, spherical)
    # pass 1: the model without actuators, to measure the joint-space inertia at the assembled pose
    if dynamics is not None and not isinstance(dynamics, Dynamics):
        raise ValueError(f"dynamics: expected a storm_core Dynamics, got {type(dynamics).__name__}")
    bare, _ = _build_xml(plan, q0, None, None, actuator, timestep, visuals, mesh_dir, dynamics)
    model = mujoco.MjModel.from_xml_string(bare)
    maps = tuple(plan.maps)
    none = np.zeros(0, np.int64)
    probe = SimMechanism(bare, mechanism, q0, (), (), none, none, plan.platform, plan.end_body, (), (), (),
                         (), maps, tuple(plan.leg_maps))
    object.__setattr__(probe, "model", model)  # reuse the compiled model (cached_property slot)
    qpos = probe.qpos(q0)
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    gains = _measure_gains(model, data, _actuated_joint_names(plan))
    gains.ranges.update(_servo_ranges(plan, q0, _scale(plan)[1]))
    if dynamics is not None:
        gains.damping.update(_per_mj_joint(plan, dynamics.damping))
        gains.resisted.update(_per_mj_joint(plan, dynamics.damping))
    xml, kinds = _build_xml(plan, q0, qpos, gains, actuator, timestep, visuals, mesh_dir, dynamics)
    model = mujoco.MjModel.from_xml_string(xml)
    joints: list[str] = [""] * mechanism.nq
    jkinds: list[str] = [""] * mechanism.nq
    qadr = np.full(mechanism.nq, -1, np.int64)
    vadr = np.full(mechanism.nq, -1, np.int64)
    for m in maps:
        j = m.joint
        off = mechanism.index(j.name, 0)
        if m.kind in ("ball", "connect"):
            for f in range(3):
                jkinds[off + f] = m.kind
                if m.kind == "ball":
                    jid = _jid(model, m.steps[0])
                    joints[off + f] = m.steps[0]
                    qadr[off + f] = model.jnt_qposadr[jid]
                    vadr[off + f] = model.jnt_dofadr[jid]
            continue
        idx, _ = j.elementary()
        for f, n in zip(idx, m.steps, strict=True):
            jid = _jid(model, n)
            joints[off + f] = n
            slide = int(model.jnt_type[jid]) == int(mujoco.mjtJoint.mjJNT_SLIDE)
            jkinds[off + f] = "slide" if slide else "hinge"
            qadr[off + f] = model.jnt_qposadr[jid]
            vadr[off + f] = model.jnt_dofadr[jid]
    cables = tuple(c.name or f"cable{i + 1}" for i, c in enumerate(mechanism.cables))
    sim = SimMechanism(xml, mechanism, q0, tuple(joints), tuple(jkinds), qadr, vadr, plan.platform,
                       plan.end_body, cables, tuple(kinds), tuple(f"{c}:tension" for c in cables),
                       tuple(c.name for c in plan.closures), maps, tuple(plan.leg_maps))
    object.__setattr__(sim, "model", model)
    return sim


# ---- menagerie folders ------------------------------------------------------------------------

def scene_xml(sim: SimMechanism, model_file: str) -> str:
    """A ``scene.xml`` that includes ``model_file`` and adds floor, light and skybox (menagerie layout)."""
    model = sim.model
    centre = np.array(model.stat.center)
    size = float(model.stat.extent)
    data = sim.make_data()
    zmin = float(np.min(data.xpos[1:, 2])) if model.nbody > 1 else 0.0
    zmin = min(zmin, float(centre[2]) - 0.5 * size)
    root = ET.Element("mujoco", {"model": f"{sim.mechanism.name or 'mechanism'} scene"})
    _sub(root, "include", file=model_file)
    vis = _sub(root, "visual")
    _sub(vis, "headlight", diffuse="0.6 0.6 0.6", ambient="0.3 0.3 0.3", specular="0 0 0")
    _sub(vis, "rgba", haze="0.15 0.25 0.35 1")
    _sub(vis, "global", azimuth="-120", elevation="-25")
    asset = _sub(root, "asset")
    _sub(asset, "texture", type="skybox", builtin="gradient", rgb1="0.3 0.5 0.7", rgb2="0 0 0", width="512",
         height="3072")
    _sub(asset, "texture", type="2d", name="groundplane", builtin="checker", mark="edge", rgb1="0.2 0.3 0.4",
         rgb2="0.1 0.2 0.3", markrgb="0.8 0.8 0.8", width="300", height="300")
    _sub(asset, "material", name="groundplane", texture="groundplane", texuniform="true", texrepeat="5 5",
         reflectance="0.2")
    world = _sub(root, "worldbody")
    top = centre + np.array([0.0, 0.0, 2.0 * size])
    _sub(world, "light", pos=_v(top, 6), dir="0 0 -1", directional="true")
    _sub(world, "geom", name="floor", pos=f"0 0 {_f(zmin - 0.1 * size, 6)}", size="0 0 0.05", type="plane",
         material="groundplane", contype="0", conaffinity="0")
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode") + "\n"


def readme(sim: SimMechanism, folder: str, description: str = "") -> str:
    """The folder's README: the model's source and how the MJCF was derived from it."""
    mech = sim.mechanism
    lines = [f"# {mech.name or folder}", ""]
    if description:
        lines += [description.strip(), ""]
    lines += [
        f"Generated by `storm_sim.write_menagerie` from the storm_core library model `{mech.name}`"
        " (do not edit by hand: regenerate with `PYTHONPATH=. python -m storm_sim.model._mjcf`).", "",
        "## Mechanism", "", "```", str(mech), "```", "",
        "## Derivation", "",
        "- Every joint becomes MuJoCo joints in one body, in the joint's elementary order: R a hinge,"
        " P a slide, S a ball (three hinges when actuated), U two hinges, C a hinge and a slide, E two"
        " slides and a hinge, H a hinge and a slide coupled by a joint equality (`slide = pitch * hinge`).",
        "- Body frames are world-aligned at the reference configuration, so `qpos0` is the reference and a"
        " hinge or slide `qpos` is the mechanism coordinate; joint names are the mechanism's coordinate"
        " names, body names its link names.",
        f"- The platform is the body `{sim.platform}` at the end of the first leg. The other legs (and"
        " sub-loop branches) close onto it through equality constraints: a `connect` at the centre of a"
        " last spherical joint, else a `weld` of a closing body, with the relative pose of the reference.",
        f"- Solver: `implicitfast`, time step {_f(sim.model.opt.timestep)} s, Newton, 100 iterations;"
        f" equality `solref` {_f(2 * sim.model.opt.timestep)} 1, `solimp` {_v(EQUALITY_SOLIMP)}.",
        f"- Keyframe `{KEYFRAME}`: the assembled configuration (`mechanism.close`).",
    ]
    if sim.actuators:
        lines.append("- Actuators: " + ", ".join(f"`{a}`" for a in sim.actuators) + ".")
    if sim.tendons:
        lines.append("- Cables: spatial tendons from a world anchor site to a link attachment site, each"
                     " pulled by a `motor` with `gear=-1` and `ctrlrange` from 0: a positive command is a"
                     " positive tension, read by the `actuatorfrc` sensor `<cable>:tension`.")
    if sim.closures:
        lines.append("- Loop closures: " + ", ".join(f"`{c}`" for c in sim.closures) + ".")
    lines += ["", "## Files", "", f"- `{folder}.xml`: the model.",
              f"- `scene.xml`: includes `{folder}.xml`, adds floor, light and skybox.", ""]
    return "\n".join(lines)


def model_files(sim: SimMechanism, folder: str, description: str = "") -> dict[str, str]:
    """The files of a menagerie folder named ``folder``: ``<folder>.xml``, ``scene.xml``, ``README.md``."""
    return {f"{folder}.xml": sim.xml, "scene.xml": scene_xml(sim, f"{folder}.xml"),
            "README.md": readme(sim, folder, description)}


def menagerie_folders(names: Sequence[str] | None = None) -> dict[str, dict[str, str]]:
    """Folder name -> file name -> text, for the models of ``storm_core.LIBRARY`` (``names``: a subset;
    default all). The folder of a model is its registered name."""
    from storm_core import LIBRARY, library_names

    chosen = list(library_names()) if names is None else list(names)
    out: dict[str, dict[str, str]] = {}
    for name in chosen:
        entry = LIBRARY.get(name)  # raises ValueError naming the known models
        sim = build_sim(entry.build())
        folder = _slug(name)
        exp = entry.expected
        text = (f"{entry.description}\n\nSource: {entry.source}.\n\nScrew analysis (literature values the"
                f" library checks): DOF {exp.dof}, motion type {exp.motion_type}, mobility {exp.mobility}.")
        out[folder] = model_files(sim, folder, text)
    return out


def write_menagerie(folder: str | Path, names: Sequence[str] | None = None) -> list[Path]:
    """Write one menagerie folder per registered model under ``folder`` (``<name>/<name>.xml``,
    ``scene.xml``, ``README.md``); returns the paths written."""
    root = Path(folder)
    written: list[Path] = []
    for sub, files in menagerie_folders(names).items():
        d = root / sub
        d.mkdir(parents=True, exist_ok=True)
        for fname, text in files.items():
            p = d / fname
            p.write_text(text, encoding="utf-8")
            written.append(p)
    return written


def copy_meshes(visuals: LinkVisuals, folder: str | Path) -> None:
    """Copy the mesh files of ``visuals`` into ``folder`` (a menagerie ``assets/`` folder)."""
    dest = Path(folder)
    dest.mkdir(parents=True, exist_ok=True)
    for items in visuals.values():
        for vis in items:
            src = Path(vis.mesh)
            if src.exists():
                shutil.copyfile(src, dest / src.name)


#: ``assets/`` next to this package (the source tree's model folders).
DEFAULT_ASSETS = Path(__file__).resolve().parents[2] / "assets"


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m storm_sim.model._mjcf [FOLDER]``: write the menagerie folders (default: the source tree's
    ``assets/``) and print the paths."""
    import argparse

    parser = argparse.ArgumentParser(prog="python -m storm_sim.model._mjcf",
                                     description="Write FOLDER/<model>/{<model>.xml,scene.xml,README.md}.")
    parser.add_argument("folder", nargs="?", default=str(DEFAULT_ASSETS))
    args = parser.parse_args(argv)
    for path in write_menagerie(args.folder):
        print(path)
    return 0


__all__ = ["ClosureGaps", "Rollout", "SimMechanism", "build_sim", "closure_gaps", "copy_meshes",
           "menagerie_folders", "model_files", "random_controls", "random_rollout", "readme", "scene_xml",
           "sim_leg_screws", "spherical_angles", "spherical_rotation", "warning_counts", "write_menagerie"]


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
