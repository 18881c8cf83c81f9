"""The body tree of a model as a ``mujoco.MjSpec``: compiler and solver options, default classes, the world
(light, camera, base markers, cable anchors) and one body per link with its joints, capsules, meshes,
inertia and cable attachment sites (see :mod:`storm_sim.model._mjcf` for the joint mapping)."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from storm_core.io import Dynamics, LinkVisuals
from storm_sim.model._numbers import _v, rounded, rounded_all
from storm_sim.model._plan import _Body, _Plan, _scale, _unique
from storm_sim.model._settings import DENSITY, EQUALITY_SOLIMP, GAIN_DIGITS, RADIUS_FRACTION, FloatArray
from storm_sim.model._spherical import _quat

_JOINT_TYPES = {"hinge": mujoco.mjtJoint.mjJNT_HINGE, "slide": mujoco.mjtJoint.mjJNT_SLIDE,
                "ball": mujoco.mjtJoint.mjJNT_BALL}
_SPHERE = mujoco.mjtGeom.mjGEOM_SPHERE
_CAPSULE = mujoco.mjtGeom.mjGEOM_CAPSULE


@dataclass(frozen=True)
class _Look:
    """Where the model is and how big: ``centre``, ``size`` (the statistic), the link ``radius``."""

    centre: FloatArray
    size: float
    radius: float

    @classmethod
    def of(cls, plan: _Plan) -> _Look:
        centre, size = _scale(plan)
        return cls(centre, size, RADIUS_FRACTION * size)


def _camera(centre: FloatArray, size: float) -> tuple[FloatArray, FloatArray]:
    d = np.array([0.45, -1.0, 0.65])
    d /= np.linalg.norm(d)
    dist = 0.55 * size / math.tan(math.radians(22.5))
    x = np.cross([0.0, 0.0, 1.0], d)
    x /= np.linalg.norm(x)
    y = np.cross(d, x)
    return centre + dist * d, np.concatenate([x, y])


def _options(spec: mujoco.MjSpec, look: _Look, timestep: float, mesh_dir: str | None,
             dynamics: Dynamics | None) -> None:
    """Compiler (radians, automatic limits), solver and statistic (centre and extent, 6 digits)."""
    spec.compiler.degree = False
    spec.compiler.autolimits = True
    if dynamics is not None and dynamics.inertias:
        spec.compiler.balanceinertia = True  # files' tensors often miss the triangle inequality
    if mesh_dir is not None:
        spec.meshdir = mesh_dir
    opt = spec.option
    opt.timestep = timestep
    opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
    opt.iterations = 100
    opt.ls_iterations = 50
    opt.tolerance = 1e-10
    spec.stat.center = rounded_all(look.centre, 6)
    spec.stat.extent = rounded(look.size, 6)
    spec.stat.meansize = rounded(look.radius, 6)


def _defaults(spec: mujoco.MjSpec, look: _Look, timestep: float) -> dict[str, mujoco.MjsDefault]:
    """The default classes by name: the main one (no contacts, density, stiff equalities, sites) and
    ``link``, ``joint``, ``slide``, ``closing``, ``base``, ``cable``."""
    r = look.radius
    main = spec.default
    main.geom.contype = 0
    main.geom.conaffinity = 0
    main.geom.density = DENSITY
    main.equality.solref = [2 * timestep, 1.0]
    main.equality.solimp = list(EQUALITY_SOLIMP)
    main.site.size = [rounded(0.6 * r, 6), 0.005, 0.005]
    main.site.rgba = [0.9, 0.2, 0.2, 1.0]
    out = {"": main}
    shapes = {"link": (_CAPSULE, 1.0, [0.35, 0.55, 0.8, 1]), "joint": (_SPHERE, 1.4, [0.9, 0.6, 0.2, 1]),
              "slide": (_CAPSULE, 1.6, [0.5, 0.5, 0.55, 1]), "closing": (_SPHERE, 0.8, [0.9, 0.6, 0.2, 0.5]),
              "base": (_SPHERE, 2.0, [0.3, 0.3, 0.3, 1])}
    for name, (kind, scale, rgba) in shapes.items():
        d = spec.add_default(name, main)
        d.geom.type = kind
        d.geom.size = [rounded(scale * r, 6), 0.0, 0.0]
        d.geom.rgba = rgba
        out[name] = d
    cable = spec.add_default("cable", main)
    cable.tendon.width = rounded(0.3 * r, 6)
    cable.tendon.rgba = [0.95, 0.85, 0.1, 1]
    out["cable"] = cable
    return out


def _mesh_class(spec: mujoco.MjSpec) -> mujoco.MjsDefault:
    """Link meshes: drawn in group 2, massless (the hidden capsules carry the inertia)."""
    mesh = spec.add_default("mesh", spec.default)
    mesh.geom.type = mujoco.mjtGeom.mjGEOM_MESH
    mesh.geom.density = 0.0
    mesh.geom.group = 2
    mesh.geom.rgba = [0.7, 0.7, 0.75, 1]
    return mesh


def _world(spec: mujoco.MjSpec, plan: _Plan, look: _Look, classes: dict[str, mujoco.MjsDefault]) -> None:
    """Key light, overview camera, a marker at each base point and a site at each cable anchor."""
    world = spec.worldbody
    c, size = look.centre, look.size
    world.add_light(name="key", pos=rounded_all(c + np.array([0.0, -0.5, 2.0]) * size, 6),
                    dir=rounded_all(np.array([0.0, 0.25, -1.0]) / math.hypot(0.25, 1.0), 6),
                    type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
    cam_pos, cam_axes = _camera(c, size)
    cam = world.add_camera(name="overview", pos=rounded_all(cam_pos, 6))
    cam.alt.type = mujoco.mjtOrientation.mjORIENTATION_XYAXES
    cam.alt.xyaxes = rounded_all(cam_axes, 6)
    for k, p in enumerate(_unique(plan.world_points)):
        world.add_geom(default=classes["base"], name=f"base{k}", pos=p)
    for i, cable in enumerate(plan.mech.cables):
        if cable.anchor_link == 0:  # anchored on the base; on a link: in that link's body
            world.add_site(name=f"{cable.name or f'cable{i + 1}'}:anchor", pos=cable.anchor)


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


def _meshes(spec: mujoco.MjSpec, visuals: LinkVisuals, mesh_dir: str | None) -> dict[tuple[str, str], str]:
    names = _mesh_names(visuals)
    for (mesh, scale), name in names.items():
        spec.add_mesh(name=name, file=Path(mesh).name if mesh_dir is not None else mesh,
                      scale=[float(x) for x in scale.split()])
    return names


def _regular_inertia(tensor: FloatArray, mass: float, radius: float) -> FloatArray:
    """A file's inertia tensor with its principal values raised, if need be, to at least a solid sphere's
    of the link radius (``0.4 m r²``): MuJoCo refuses a moving body without inertia (a point mass). Adding
    a multiple of the identity keeps the principal axes and the triangle inequality."""
    t = 0.5 * (tensor + tensor.T)
    floor = 0.4 * mass * radius**2
    low = float(np.linalg.eigvalsh(t)[0])
    out: FloatArray = t + max(floor - low, 0.0) * np.eye(3)
    return out


def _joints(el: mujoco.MjsBody, body: _Body, armature: dict[str, float]) -> dict[str, mujoco.MjsJoint]:
    """The body's MuJoCo joints in elementary order (damping set later, from the measured inertia)."""
    out = {}
    for mj in body.joints:
        j = el.add_joint(name=mj.name, type=_JOINT_TYPES[mj.type], pos=mj.point - body.origin)
        if mj.type != "ball":
            j.axis = mj.axis
        if mj.range is not None:
            j.range = list(mj.range)
        if armature.get(mj.name):
            j.armature = rounded(armature[mj.name], GAIN_DIGITS)
        out[mj.name] = j
    return out


def _closing_inertia(el: mujoco.MjsBody, look: _Look, classes: dict[str, mujoco.MjsDefault]) -> None:
    """A closing body moves with the body it is welded to: give it a link-like inertia, since a tiny one
    makes the weld's regularization (scaled by the inverse inertia) soft."""
    mass = 0.5 * DENSITY * math.pi * look.radius**2 * look.size / 3
    el.explicitinertial = True
    el.mass = rounded(mass, GAIN_DIGITS)
    el.ipos = [0.0, 0.0, 0.0]
    el.inertia = [rounded(mass * (0.1 * look.size) ** 2, GAIN_DIGITS)] * 3
    el.add_geom(default=classes["closing"])


def _geoms(el: mujoco.MjsBody, body: _Body, plan: _Plan, look: _Look, classes: dict[str, mujoco.MjsDefault],
           group: int) -> None:
    """The joint marker, a capsule to each point the link carries, a thicker one along each slide."""
    r = look.radius
    el.add_geom(default=classes["joint"], group=group)
    for p in _unique(body.points):
        rel = p - body.origin
        if float(np.linalg.norm(rel)) > r:
            el.add_geom(default=classes["link"], fromto=[0.0, 0.0, 0.0, *rel], group=group)
    for p, axis in body.slides:
        far = [np.dot(q - p, axis) for q in plan.bodies_after_slide(body.name, p)]
        length = 0.5 * max(far) if far and max(far) > 2 * r else 4 * r
        a = p - body.origin
        el.add_geom(default=classes["slide"], fromto=[*a, *(a + length * axis)], group=group)


def _body(spec: mujoco.MjSpec, parent: mujoco.MjsBody, body: _Body, plan: _Plan, look: _Look,
          classes: dict[str, mujoco.MjsDefault], parts: _Parts) -> mujoco.MjsBody:
    el = parent.add_body(name=body.name, pos=body.origin - plan.origin(body.parent))
    parts.joints.update(_joints(el, body, parts.armature))
    visuals = parts.visuals
    meshes = () if body.closing or not visuals else tuple(visuals.get(body.name, ()))
    for vis in meshes:
        pose = np.asarray(vis.pose)
        el.add_geom(default=classes["mesh"], meshname=parts.mesh_names[(vis.mesh, _v(vis.scale))],
                    pos=pose[:3, 3] - body.origin, quat=_quat(pose[:3, :3]))
    if body.closing:
        _closing_inertia(el, look, classes)
        return el
    own = parts.dynamics.inertias.get(body.name) if parts.dynamics is not None else None
    if own is not None:  # the file's mass properties; the capsules then only show the links
        t = _regular_inertia(own.inertia, own.mass, look.radius)
        el.explicitinertial = True
        el.ipos = own.com - body.origin
        el.mass = float(own.mass)
        el.fullinertia = [t[0, 0], t[1, 1], t[2, 2], t[0, 1], t[0, 2], t[1, 2]]
    # with meshes, the capsules stay for the inertia, hidden in group 3
    _geoms(el, body, plan, look, classes, 3 if meshes else 0)
    for i, c in enumerate(plan.mech.cables):
        if c.anchor_link and plan.link_body(c.anchor_link) == body.name:
            el.add_site(name=f"{c.name or f'cable{i + 1}'}:anchor", pos=c.anchor - body.origin)
        if plan.link_body(c.link) == body.name:
            el.add_site(name=f"{c.name or f'cable{i + 1}'}:attachment", pos=c.attachment - body.origin)
    return el


@dataclass
class _Parts:
    """What the body builders share: the file's ``dynamics`` and ``armature`` per MuJoCo joint, the
    ``visuals`` and their mesh asset names, and (filled) the spec ``joints`` by name."""

    dynamics: Dynamics | None
    armature: dict[str, float]
    visuals: LinkVisuals | None
    mesh_names: dict[tuple[str, str], str]
    joints: dict[str, mujoco.MjsJoint]


def body_tree(spec: mujoco.MjSpec, plan: _Plan, timestep: float, visuals: LinkVisuals | None,
              mesh_dir: str | None, dynamics: Dynamics | None,
              armature: dict[str, float]) -> dict[str, mujoco.MjsJoint]:
    """Fill ``spec`` with the options, defaults, world and bodies of ``plan``; the spec joints by name."""
    look = _Look.of(plan)
    spec.modelname = plan.mech.name or "mechanism"
    _options(spec, look, timestep, mesh_dir, dynamics)
    classes = _defaults(spec, look, timestep)
    _world(spec, plan, look, classes)
    names: dict[tuple[str, str], str] = {}
    if visuals:
        classes["mesh"] = _mesh_class(spec)
        names = _meshes(spec, visuals, mesh_dir)
    parts = _Parts(dynamics, armature, visuals, names, {})
    bodies: dict[str, mujoco.MjsBody] = {"": spec.worldbody}
    for body in plan.bodies.values():
        bodies[body.name] = _body(spec, bodies[body.parent], body, plan, look, classes, parts)
    return parts.joints
