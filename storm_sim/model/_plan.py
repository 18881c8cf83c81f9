"""The build plan of a MuJoCo model: bodies, joints and loop closures from one traversal of a mechanism.

The plan is the model's structure in the mechanism's terms (see :mod:`storm_sim.model._mjcf`); the spec
builders (:mod:`storm_sim.model._spec_bodies`, :mod:`storm_sim.model._spec_equalities`) turn it into a
``mujoco.MjSpec``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from storm_core import Joint, Mechanism, SubLoop
from storm_sim.model._settings import FloatArray, Spherical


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
            self._note_point(self.link_body(c.anchor_link), c.anchor)  # link 0: a world point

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



def _scale(plan: _Plan) -> tuple[FloatArray, float]:
    pts = [m.centre for m in plan.maps] + list(plan.world_points)
    for b in plan.bodies.values():
        pts.extend(b.points)
    arr = np.array(pts)
    lo, hi = arr.min(axis=0), arr.max(axis=0)
    return 0.5 * (lo + hi), max(float(np.linalg.norm(hi - lo)), 0.1)


def _unique(points: Sequence[FloatArray]) -> list[FloatArray]:
    """The points in order, each left out when it is ``np.allclose`` (``atol`` 1e-12) to one kept before.

    Kept points sit in a grid of cells as large as the largest tolerance (``1e-12 + 1e-5 |x|``), so a
    point is compared with the kept ones in its own and the neighbouring cells only (linear in the points:
    the base's points grow with the legs)."""
    out: list[FloatArray] = []
    if not len(points):
        return out
    arr = np.array([np.asarray(p, dtype=float) for p in points]).reshape(-1, 3)
    cell = 1e-12 + 1e-5 * float(np.abs(arr).max())
    keys = np.floor(arr / cell).astype(np.int64).tolist()
    grid: dict[tuple[int, int, int], list[int]] = {}
    around = [(dx, dy, dz) for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)]
    for i, (x, y, z) in enumerate(keys):
        near = [k for dx, dy, dz in around for k in grid.get((x + dx, y + dy, z + dz), ())]
        if near:
            seen = arr[near]
            if np.any(np.all(np.abs(arr[i] - seen) <= 1e-12 + 1e-5 * np.abs(seen), axis=1)):
                continue
        grid.setdefault((x, y, z), []).append(i)
        out.append(arr[i])
    return out
