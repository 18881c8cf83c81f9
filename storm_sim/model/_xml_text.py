"""The model file of a ``mujoco.MjSpec``: ``spec.to_xml()`` with the geometry at full precision.

MuJoCo 4.0.1 writes every number of ``MjSpec.to_xml`` with 6 significant digits (the precision of its XML
writer is a private setting, raised only in MuJoCo's own tests). Six digits are enough for colours and
sizes but not for a closed loop: joint positions, axes and closure anchors rounded to 1e-6 leave the loops
of the assembled keyframe open by 1e-7 to 1e-6 m. So the numbers that carry the geometry (body, joint,
site and geom positions, joint axes and ranges, the capsules' ``fromto``, the equality anchors, mass
properties given by a file, servo ranges, the keyframe, the camera and light directions as given) are
written again from the spec in the shortest exact form (``repr``); everything else is MuJoCo's text. The
tendon ``springlength`` MuJoCo writes (the compiled rest length, unused without stiffness) is left out, and
servos and motors are written as ``<position>`` and ``<motor>`` again (MuJoCo writes their ``<general>``).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Iterable

import mujoco
import numpy as np
import numpy.typing as npt

from storm_sim.model._numbers import _v


def _put(el: ET.Element, attr: str, value: npt.ArrayLike) -> None:
    """Write ``value`` into ``el[attr]`` if MuJoCo wrote that attribute (a default it leaves out)."""
    if el.get(attr) is not None:
        el.set(attr, _v(value))


def _named(root: ET.Element, tag: str) -> Iterable[tuple[ET.Element, str]]:
    for el in root.iter(tag):
        name = el.get("name")
        if name:
            yield el, name


def _geoms(el: ET.Element, body: mujoco.MjsBody) -> None:
    """A body's geoms in spec order: a capsule given by ``fromto`` keeps it; others their exact pose."""
    for gel, geom in zip(el.findall("geom"), body.geoms, strict=True):
        fromto = np.asarray(geom.fromto)
        if not math.isnan(float(fromto[0])):
            for attr in ("pos", "quat", "size"):
                gel.attrib.pop(attr, None)
            gel.set("fromto", _v(fromto))
            continue
        _put(gel, "pos", geom.pos)
        _put(gel, "quat", geom.quat)


def _inertial(el: ET.Element, body: mujoco.MjsBody) -> None:
    iel = el.find("inertial")
    if iel is None or not body.explicitinertial:
        return
    _put(iel, "pos", body.ipos)
    _put(iel, "mass", [body.mass])
    full = np.asarray(body.fullinertia)
    if not math.isnan(float(full[0])):
        for attr in ("quat", "diaginertia"):
            iel.attrib.pop(attr, None)
        iel.set("fullinertia", _v(full))
    else:
        _put(iel, "diaginertia", body.inertia)


def _bodies(root: ET.Element, spec: mujoco.MjSpec) -> None:
    world = root.find("worldbody")
    if world is not None:
        _geoms(world, spec.worldbody)
    for el, name in _named(root, "body"):
        body = spec.body(name)
        _put(el, "pos", body.pos)
        _inertial(el, body)
        _geoms(el, body)
    for el, name in _named(root, "joint"):
        if el.get("joint1") is None:  # not a joint equality
            joint = spec.joint(name)
            _put(el, "pos", joint.pos)
            _put(el, "axis", joint.axis)
            _put(el, "range", joint.range)
    for el, name in _named(root, "site"):
        _put(el, "pos", spec.site(name).pos)
    for el, name in _named(root, "camera"):
        camera = spec.camera(name)
        if camera.alt.type == mujoco.mjtOrientation.mjORIENTATION_XYAXES:
            el.attrib.pop("quat", None)
            el.set("xyaxes", _v(camera.alt.xyaxes))
    for el, name in _named(root, "light"):
        _put(el, "dir", spec.light(name).dir)


def _equalities(root: ET.Element, spec: mujoco.MjSpec) -> None:
    section = root.find("equality")
    for el in section if section is not None else ():
        data = np.asarray(spec.equality(el.get("name", "")).data)
        if el.tag == "connect":
            _put(el, "anchor", data[0:3])
        elif el.tag == "weld":
            _put(el, "anchor", data[0:3])
            _put(el, "relpose", data[3:10])
        elif el.tag == "joint":
            _put(el, "polycoef", data[0:5])


def _shortcut(el: ET.Element, act: mujoco.MjsActuator) -> None:
    """Write a servo back as MJCF's ``<position kp kv>`` and a plain force as ``<motor>`` (MuJoCo writes
    the ``<general>`` each expands to: gains ``kp``, biases ``0, -kp, -kv``; gain 1, no bias)."""
    gain, bias = np.asarray(act.gainprm), np.asarray(act.biasprm)
    plain = act.gaintype == mujoco.mjtGain.mjGAIN_FIXED and act.dyntype == mujoco.mjtDyn.mjDYN_NONE
    if el.tag != "general" or not plain:
        return
    if act.biastype == mujoco.mjtBias.mjBIAS_AFFINE and bias[0] == 0 and bias[1] == -gain[0] and not (
            gain[1:].any() or bias[3:].any()):
        el.tag = "position"
        for attr in ("input", "biastype", "gainprm", "biasprm"):
            el.attrib.pop(attr, None)
        el.set("kp", _v([gain[0]]))
        if bias[2]:
            el.set("kv", _v([-bias[2]]))
    elif act.biastype == mujoco.mjtBias.mjBIAS_NONE and gain[0] == 1 and not gain[1:].any():
        el.tag = "motor"


def _controls(root: ET.Element, spec: mujoco.MjSpec) -> None:
    section = root.find("actuator")
    for el in section if section is not None else ():
        act = spec.actuator(el.get("name", ""))
        _put(el, "ctrlrange", act.ctrlrange)
        _shortcut(el, act)
    for el, name in _named(root, "key"):
        key = spec.key(name)
        _put(el, "qpos", key.qpos)
        _put(el, "ctrl", key.ctrl)
    for el in root.iter("spatial"):
        el.attrib.pop("springlength", None)


def spec_xml(spec: mujoco.MjSpec) -> str:
    """The MJCF text of ``spec`` (``spec.to_xml()``, geometry at full precision: module docstring),
    indented by two spaces."""
    root = ET.fromstring(spec.to_xml())
    _bodies(root, spec)
    _equalities(root, spec)
    _controls(root, spec)
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode") + "\n"
