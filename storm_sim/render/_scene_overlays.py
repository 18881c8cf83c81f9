"""The overlays of an analysed mechanism (STORM Figs. 4-9): leg constraint wrenches, platform twists and
the planes of the joints, as :mod:`storm_sim.render._overlay` descriptions; :class:`SceneOptions` says
which are drawn and how long their lines are."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from storm_core import Analysis, Mechanism
from storm_core.tolerances import DIRECTION_TOL
from storm_sim.render._framing import clip_axis
from storm_sim.render._overlay import (
    Overlay,
    PlaneOverlay,
    ScrewOverlay,
)

FloatArray = npt.NDArray[np.float64]
RGBA = tuple[float, float, float, float]

#: Colours of the planes normal to families of parallel joint axes (grey first, then tints).
MOTION_PLANE_RGBA: tuple[RGBA, ...] = (
    (0.55, 0.55, 0.62, 0.18),
    (0.45, 0.62, 0.90, 0.18),
    (0.50, 0.80, 0.50, 0.18),
    (0.78, 0.60, 0.90, 0.18),
)
#: Colour of the planes that hold two consecutive parallel joint axes (beige, Fig. 4).
AXIS_PLANE_RGBA: RGBA = (0.93, 0.78, 0.50, 0.30)
#: Cable colours at zero and at full tension (linear blend in between).
SLACK_RGBA: RGBA = (0.10, 0.30, 0.95, 1.0)
TAUT_RGBA: RGBA = (0.95, 0.10, 0.05, 1.0)
_PARALLEL = 1e-6


@dataclass(frozen=True)
class SceneOptions:
    """What a :class:`MechanismScene` draws.

    ``constraints`` / ``twists`` / ``planes`` / ``cables``: the leg constraint wrenches, platform
    twists, joint planes and tension-coloured cables; ``max_planes``: at most this many planes;
    ``line_length`` / ``arrow_length``: axis segments of finite-pitch wrenches and the arrows of
    couples, as fractions of the scene scale; ``twist_line_length`` / ``twist_arrow_length`` the same
    for twists (shorter lines, longer arrows: a force and a rotation on one axis, or a couple and a
    translation along one direction, both stay visible); ``link_alpha``: opacity given to the model's
    moving geoms (``None``: as modelled; the base stays opaque); ``trail``: draw the last this many
    points of the platform's instantaneous axis (0: none); ``cable_width``: pixels at 480 rows;
    ``tension_max``: tension (N) drawn full red (``None``: the largest cable actuator's ``ctrlrange``);
    ``ground``: draw the ground link, a thick grey line through the fixed joints (the base).
    """

    constraints: bool = True
    twists: bool = True
    planes: bool = True
    cables: bool = True
    max_planes: int = 6
    line_length: float = 0.8
    arrow_length: float = 0.3
    twist_line_length: float = 0.6
    twist_arrow_length: float = 0.45
    link_alpha: float | None = 0.55
    trail: int = 0
    cable_width: float = 4.0
    tension_max: float | None = None
    ground: bool = True

    def __post_init__(self) -> None:
        for name in ("max_planes", "trail"):
            v = getattr(self, name)
            if not isinstance(v, int) or isinstance(v, bool) or v < 0:
                raise ValueError(f"options.{name}: must be a non-negative integer, got {v!r}")
        for name in ("line_length", "arrow_length", "twist_line_length", "twist_arrow_length", "cable_width"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"options.{name}: must be a positive number, got {v!r}")
        a = self.link_alpha
        if a is not None and not (isinstance(a, (int, float)) and 0.0 <= a <= 1.0):
            raise ValueError(f"options.link_alpha: must be None or in [0, 1], got {a!r}")
        t = self.tension_max
        if t is not None and not (isinstance(t, (int, float)) and math.isfinite(t) and t > 0):
            raise ValueError(f"options.tension_max: must be None or a positive tension, got {t!r}")



# ---- overlays of an analysis ------------------------------------------------------------------
def _split(rows: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Rows with an axis (finite pitch) and rows of infinite pitch (couples, translations)."""
    inf = np.linalg.norm(rows[:, :3], axis=1) <= DIRECTION_TOL * np.linalg.norm(rows, axis=1)
    return rows[~inf], rows[inf]


Box = tuple[FloatArray, FloatArray]


def _screw_overlays(rows: FloatArray, role: str, anchor: FloatArray, scale: float,
                    options: SceneOptions, view: Box | None = None) -> tuple[list[Overlay], int]:
    """The overlays of ``rows`` near ``anchor``, and how many of them were left out: with a ``view`` box,
    each axis segment is moved along its line into the box and shortened to it (:func:`clip_axis`), and an
    axis that misses the box is not drawn."""
    out: list[Overlay] = []
    axial, infinite = _split(rows)
    twist = role == "twist"
    line = (options.twist_line_length if twist else options.line_length) * scale
    arrow = options.twist_arrow_length if twist else options.arrow_length
    hidden = 0
    if axial.shape[0] and view is None:
        out.append(ScrewOverlay(axial, role=role, anchor=anchor, length=line))  # type: ignore[arg-type]
    elif axial.shape[0] and view is not None:
        lo, hi = view
        w, v = axial[:, :3], axial[:, 3:]
        ww = np.einsum("ij,ij->i", w, w)
        u = w / np.sqrt(ww)[:, None]
        p = np.cross(w, v) / ww[:, None]
        p = p + np.einsum("ij,ij->i", anchor - p, u)[:, None] * u  # the point nearest the anchor
        for row, point, direction in zip(axial, p, u, strict=True):
            clipped = clip_axis(point, direction, line, lo, hi)
            if clipped is None:
                hidden += 1
                continue
            centre, length = clipped
            out.append(ScrewOverlay(row, role=role, anchor=centre, length=length))  # type: ignore[arg-type]
    if infinite.shape[0]:
        out.append(ScrewOverlay(infinite, role=role, anchor=anchor,  # type: ignore[arg-type]
                                length=arrow * scale))
    return out, hidden


def _leg_axes(mechanism: Mechanism, analysis: Analysis) -> list[tuple[FloatArray, FloatArray, bool]]:
    """Per leg: the axes of its revolute joints (kind "R"; not the elementary rotations of S, U or C
    joints, whose axes depend on the joint's state) at the analysed state, as ``(points (k, 3),
    directions (k, 3), simple)``; the point of each axis is the one nearest the leg's joint centroid;
    ``simple``: the leg is a chain of revolute joints only (no sub-loop, no other joint kind)."""
    screws = mechanism.joint_screws(analysis.q)
    kind = {j.name: j.kind for j in mechanism.joints}
    step_kind = [kind[mechanism.coordinates[int(c)].joint] for c in mechanism.program.coord]
    out = []
    for plan, la in zip(mechanism.leg_plans, analysis.legs, strict=True):
        steps = list(plan.joints) + [s for sub in plan.subloops for branch in sub for s in branch]
        rev = np.array([step_kind[k] == "R" for k in steps], bool)
        rows = screws[np.array(steps, np.int64)[rev]].reshape(-1, 6)
        w, v = rows[:, :3], rows[:, 3:]
        ww = np.einsum("ij,ij->i", w, w)
        u = w / np.sqrt(ww)[:, None]
        p = np.cross(w, v) / ww[:, None]  # nearest the origin (eq. 2)
        c = la.ref
        p = p + np.einsum("ij,ij->i", c - p, u)[:, None] * u
        out.append((p, u, bool(rev.all()) and not plan.subloops))
    return out


def joint_planes(mechanism: Mechanism, analysis: Analysis, scale: float,
                 max_planes: int = 6) -> list[PlaneOverlay]:
    """The planes of the joints at the analysed state (see the module docstring), at most ``max_planes``:
    first the planes normal to each family of parallel revolute axes (families of different legs in one
    plane are merged into one plane covering all their axes), then the planes holding two consecutive
    parallel axes of legs of revolute joints only."""
    tol = 1e-6 * scale
    families: list[tuple[FloatArray, FloatArray]] = []  # normal, axis points (k, 3)
    axis_planes: list[tuple[FloatArray, FloatArray, float, FloatArray]] = []  # point, normal, half, u
    for p, u, simple in _leg_axes(mechanism, analysis):
        used = np.zeros(len(u), bool)
        for i in range(len(u)):
            if used[i]:
                continue
            fam = np.flatnonzero(~used & (np.linalg.norm(np.cross(u, u[i]), axis=1) < _PARALLEL))
            used[fam] = True
            n, pts = u[i], p[fam]
            for k, (m, others) in enumerate(families):
                offset = abs(float((pts.mean(0) - others.mean(0)) @ m))
                if abs(abs(float(n @ m)) - 1.0) < _PARALLEL and offset < tol:
                    families[k] = (m, np.concatenate([others, pts]))
                    break
            else:
                families.append((n, pts))
            if simple:
                for a, b in zip(fam[:-1], fam[1:], strict=True):
                    d = p[b] - p[a]
                    d -= (d @ n) * n
                    length = float(np.linalg.norm(d))
                    if length > tol:
                        axis_planes.append((0.5 * (p[a] + p[b]), np.cross(n, d / length),
                                            0.5 * length + 0.08 * scale, d))
    out: list[PlaneOverlay] = []
    for n, pts in families:
        centre = pts.mean(axis=0)
        spread = pts - centre
        spread -= np.outer(spread @ n, n)
        dist = np.linalg.norm(spread, axis=1)
        if float(dist.max()) <= tol:
            continue  # one axis (or several on one line): no plane
        rgba = MOTION_PLANE_RGBA[len(out) % len(MOTION_PLANE_RGBA)]
        out.append(PlaneOverlay(centre, n, size=0.9 * float(dist.max()) + 0.06 * scale,
                                u=spread[int(np.argmax(dist))], rgba=rgba))
    for point, normal, half, u in axis_planes:
        out.append(PlaneOverlay(point, normal, size=half, u=u, rgba=AXIS_PLANE_RGBA))
    return out[:max_planes]


def analysis_overlays(analysis: Analysis, scale: float, options: SceneOptions | None = None,
                      view: Box | None = None) -> list[Overlay]:
    """The overlays of ``analysis``: leg constraint wrenches (red, near each leg's joints), platform
    twists (black, near all joints) and joint planes, sized for a scene of ``scale`` metres; with a
    ``view`` box ``(lo, hi)``, axes clipped to it (those that miss it left out)."""
    return _analysis_overlays(analysis, scale, options, view)[0]


def _analysis_overlays(analysis: Analysis, scale: float, options: SceneOptions | None,
                       view: Box | None) -> tuple[list[Overlay], int]:
    opts = options or SceneOptions()
    out: list[Overlay] = []
    hidden = 0
    if opts.planes and opts.max_planes:
        out.extend(joint_planes(analysis.mechanism, analysis, scale, opts.max_planes))
    if opts.constraints:
        for leg in analysis.legs:
            if leg.constraint_rows.shape[0]:  # the readable basis of legs[i].constraints
                rows = np.array([d.coords for d in leg.constraint_descriptions]).reshape(-1, 6)
                drawn, left = _screw_overlays(rows, "wrench", leg.ref, scale, opts, view)
                out.extend(drawn)
                hidden += left
    if opts.twists and analysis.dof:  # the readable basis of platform_twists
        rows = np.array([d.coords for d in analysis.platform_twist_descriptions]).reshape(-1, 6)
        drawn, left = _screw_overlays(rows, "twist", analysis.ref, scale, opts, view)
        out.extend(drawn)
        hidden += left
    return out, hidden


def tension_rgba(tensions: npt.ArrayLike, tension_max: float) -> FloatArray:
    """Colours ``(n, 4)`` of cables at ``tensions (n,)``: blue at 0 to red at ``tension_max`` (clipped)."""
    t = np.clip(np.asarray(tensions, dtype=float) / float(tension_max), 0.0, 1.0)[:, None]
    out: FloatArray = (1.0 - t) * np.array(SLACK_RGBA) + t * np.array(TAUT_RGBA)
    return out
