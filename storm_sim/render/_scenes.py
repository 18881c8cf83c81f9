"""Screw overlays of a mechanism at a simulated state (STORM Figs. 4-9), stills and videos.

A :class:`MechanismScene` is one scene callback ``(model, data, scene) -> None`` for the MuJoCo model
of a mechanism (:func:`storm_sim.build_sim`). At every frame it reads the mechanism coordinates from
the simulated state (``SimMechanism.coordinates``), closes the loops if the simulation has drifted
(``Mechanism.close`` with no coordinate held: the nearest closed configuration), analyses that
configuration (:func:`storm_core.analyze`) and draws, with the Table I primitives of
:mod:`storm_sim.render._overlay`:

- each leg's constraint wrenches (the readable basis of ``legs[i].constraints``) in red, centred near
  the leg's joints (couples as pyramid arrows at the leg's joint centroid);
- the platform twists (``platform_twists``) in black, near the centroid of all joints;
- the planes of the joints: for every leg, the plane normal to each family of parallel revolute axes
  through them (grey and tints: "the plane of the rotating joints", Figs. 4, 5, 9), and for legs of
  parallel revolute joints only, the plane holding two consecutive axes (beige, Fig. 4: the plane of
  the constraint force through both joints);
- cables as lines from anchor to attachment coloured from blue (slack) to red (``tension_max``) by
  the simulated tension (Fig. 9c);
- optionally the trail of the platform's instantaneous screw axis (the fixed centrode of a planar
  four-bar).

The model's moving geoms are made translucent (``SceneOptions.link_alpha``) so that lines running along
a link (a leg constraint force through two joints lies on the link joining them) stay visible.
When a simulated state cannot be closed (a mechanism that is mobile to first order only), the
previous overlays are drawn again and counted in :attr:`MechanismScene.stale`.
"""

from __future__ import annotations

from storm_sim.render._gl import select_backend

select_backend()  # MUJOCO_GL must be set before the first `import mujoco`.

import math  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from dataclasses import dataclass, field  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import mediapy  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402
from tqdm import tqdm  # type: ignore[import-untyped]  # noqa: E402

from storm_core import Analysis, Mechanism, analyze  # noqa: E402
from storm_sim.model._mjcf import SimMechanism, random_controls  # noqa: E402
from storm_sim.render._framing import box_of, clip_axis, fit_camera, geom_points, primitive_points  # noqa: E402
from storm_sim.render._legend import composite, draw_legend, legend_entries, legend_fraction, legend_strip  # noqa: E402
from storm_sim.render._overlay import (  # noqa: E402
    Overlay,
    OverlayStyle,
    PlaneOverlay,
    Primitives,
    ScrewOverlay,
    build_primitives,
)
from storm_sim.render._primitives import lines  # noqa: E402
from storm_sim.render._render import (  # noqa: E402
    CameraSpec,
    OverlayRenderer,
    check_size,
    frame_camera,
    resolve_camera,
    write_png,
    write_primitives,
)
from storm_sim.render._video import PROGRESS_FROM_FRAMES, _ensure_ffmpeg, check_video_target  # noqa: E402

FloatArray = npt.NDArray[np.float64]
RGBA = tuple[float, float, float, float]
SceneCallback = Callable[[Any, Any, Any], None]
CameraArg = CameraSpec | str | tuple[float, ...] | None
"""A camera: ``None`` (the default view), ``(azimuth, elevation[, distance])``, a model camera name or id,
or a ``mujoco.MjvCamera``."""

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
#: Colour of the instantaneous-axis trail.
TRAIL_RGBA: RGBA = (0.25, 0.25, 0.25, 0.8)
#: Colour of the ground link drawn through the fixed joints.
GROUND_RGBA: RGBA = (0.33, 0.33, 0.33, 1.0)
#: Pad of the view box around the mechanism's visible geoms, as a fraction of the scene scale: screw axes
#: are clipped to that box.
VIEW_PAD = 0.35
#: Default image size (width, height) of videos.
SCENE_SIZE: tuple[int, int] = (480, 360)
#: Default image size (width, height) of stills.
STILL_SIZE: tuple[int, int] = (960, 720)
#: Closure error (radians / metres) above which a simulated state is closed again before analysis: well
#: below the rank tolerance, since a closure error e perturbs the singular values of the systems by ~e
#: (decisive for mechanisms that are mobile by a geometric coincidence, like the deployable four-bar).
RECLOSE_TOL = 1e-12

_GEOM = int(mujoco.mjtObj.mjOBJ_GEOM)
_DYNAMIC = int(mujoco.mjtCatBit.mjCAT_DYNAMIC)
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
    inf = np.linalg.norm(rows[:, :3], axis=1) <= 1e-9 * np.linalg.norm(rows, axis=1)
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


# ---- the scene callback -----------------------------------------------------------------------
def mechanism_view(sim: SimMechanism, qs: npt.ArrayLike | None = None, *, scale: float | None = None,
                   pad: float = VIEW_PAD) -> Box:
    """The box ``(lo, hi)`` around the visible geoms of ``sim`` and the platform's instantaneous axes near
    them (within 0.9 model extents of the model centre: an instantaneous centre of a planar linkage) at the
    assembled state and at the configurations ``qs (n, nq)``, grown by ``pad`` times ``scale`` (default
    the model's extent)."""
    model = sim.model
    size = float(model.stat.extent) if scale is None else float(scale)
    centre, extent = np.array(model.stat.center, dtype=float), float(model.stat.extent)
    data = sim.make_data()
    pts = []
    for q in [np.array(sim.q0)] + ([] if qs is None else list(np.asarray(qs, dtype=float))):
        data.qpos[:] = sim.qpos(q)
        mujoco.mj_kinematics(model, data)
        pts.append(geom_points(model, data))
        try:
            a = analyze(sim.mechanism, q)
        except ValueError:
            continue
        for row in a.plat_rows:
            w, v = row[:3], row[3:]
            ww = float(w @ w)
            if ww > 1e-12 * float(row @ row):
                p = np.cross(w, v) / ww
                p = p + float((a.ref - p) @ w) / ww * w
                if np.linalg.norm(p - centre) < 0.9 * extent:
                    pts.append(p[None])
    allpts = np.concatenate(pts)
    if allpts.shape[0] == 0:
        return centre - size, centre + size
    return box_of(allpts, pad * size)


def _ground_points(sim: SimMechanism) -> FloatArray:
    """The fixed joints (the world body's ``base`` geoms) in drawing order: the two ends of a ground link,
    or the closed polygon around three or more (ordered by angle in their best-fit plane)."""
    model = sim.model
    pts = [np.array(model.geom_pos[i], dtype=float) for i in range(model.ngeom)
           if int(model.geom_bodyid[i]) == 0
           and (mujoco.mj_id2name(model, _GEOM, i) or "").startswith("base")]
    if len(pts) < 2:
        return np.zeros((0, 3))
    p = np.array(pts)
    if len(pts) == 2:
        return p
    c = p.mean(axis=0)
    _, _, vt = np.linalg.svd(p - c)
    ang = np.arctan2((p - c) @ vt[1], (p - c) @ vt[0])
    ring = p[np.argsort(ang)]
    return np.concatenate([ring, ring[:1]])


def _cable_sites(sim: SimMechanism) -> tuple[list[int], list[int]]:
    model = sim.model
    anchors, attachments = [], []
    for name in sim.tendons:
        anchors.append(int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{name}:anchor")))
        attachments.append(int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{name}:attachment")))
    return anchors, attachments


def _tension_max(sim: SimMechanism) -> float:
    model = sim.model
    ids = [int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, n)) for n in sim.tendons]
    ids = [i for i in ids if i >= 0]
    if not ids:
        return 1.0
    return float(max(model.actuator_ctrlrange[ids, 1].max(), 1e-9))


class MechanismScene:
    """The scene callback ``(model, data, scene) -> None`` drawing a mechanism's screw systems at the
    simulated state of ``data`` (see the module docstring).

    ``sim``: the MuJoCo model of the mechanism; ``space``: the CGK space of the analyses;
    ``options`` / ``style``: what and how to draw; ``scale``: glyph scale in metres (default the
    model's ``stat.extent``); ``fixed``: an analysis to draw at every frame instead of analysing
    the state (used for motions that do not close). ``pixel_scale`` multiplies line widths (set it
    to image height / 480). ``view``: the box ``(lo, hi)`` the screw axes are clipped to (default: the
    visible geoms at the assembled state, grown by :data:`VIEW_PAD` of the scale; :func:`mechanism_view`).
    After each frame: ``analysis`` (the last one), ``frames``, ``stale`` (frames whose state could not be
    closed: previous overlays drawn), ``hidden`` (screws of the last frame whose axes miss the view),
    ``seconds`` (time spent in reading, closing and analysing states).
    """

    def __init__(self, sim: SimMechanism, *, space: str = "spatial", options: SceneOptions | None = None,
                 style: OverlayStyle | None = None, scale: float | None = None, fixed: Analysis | None = None,
                 pixel_scale: float = 1.0, view: Box | None = None) -> None:
        if not isinstance(sim, SimMechanism):
            raise ValueError(f"sim: expected a SimMechanism (storm_sim.build_sim), got {type(sim).__name__}")
        self.sim = sim
        self.mechanism = sim.mechanism
        self.space = space
        self.options = options or SceneOptions()
        self.style = style or OverlayStyle()
        self.scale = float(scale) if scale is not None else float(sim.model.stat.extent)
        self.centre = np.array(sim.model.stat.center, dtype=float)
        self.pixel_scale = float(pixel_scale)
        self.fixed = fixed
        self.analysis: Analysis | None = fixed
        self.q_hint: FloatArray = np.array(sim.q0)
        self.frames = 0
        self.stale = 0
        self.seconds = 0.0
        self.trail: list[FloatArray] = []
        self.view: Box = view if view is not None else mechanism_view(sim, scale=self.scale)
        self.hidden = 0
        self._overlays: list[Overlay] | None = None
        self._sites = _cable_sites(sim)
        self._tension_max = self.options.tension_max or _tension_max(sim)
        self._ground = _ground_points(sim) if self.options.ground else np.zeros((0, 3))

    def legend_kinds(self) -> list[str]:
        """The legend entries (:mod:`storm_sim.render._legend`) of what this scene draws."""
        kinds = ["wrench", "twist", "zero", "infinite", "finite"]
        if self.options.planes and self.options.max_planes:
            kinds.append("plane")
        if self._ground.shape[0] > 1:
            kinds.append("ground")
        if self.options.cables and self._sites[0]:
            kinds.append("cable")
        if self.options.trail:
            kinds.append("trail")
        return kinds

    # ---- state -> analysis -> overlays ---------------------------------------------------------
    def configuration(self, data: Any) -> FloatArray | None:
        """The closed mechanism configuration ``(nq,)`` at the state of ``data``, or ``None`` if the
        loops cannot be closed within :data:`storm_core.analysis._analysis.CLOSURE_TOL` of it."""
        mech = self.mechanism
        q = self.sim.coordinates(data, hint=self.q_hint)
        if not np.all(np.isfinite(q)):
            return None
        err = float(mech.closure_error(q))
        if err > RECLOSE_TOL:
            q = np.array(mech.close(q, fixed=[], tol=1e-12, max_iter=15).q)
            err = float(mech.closure_error(q))
        if not math.isfinite(err) or err > 1e-7:
            return None
        self.q_hint = q
        return q

    def update(self, data: Any) -> list[Overlay]:
        """Analyse the state of ``data`` and return the overlays to draw (the previous ones if the state
        does not close)."""
        t0 = time.perf_counter()
        self.frames += 1
        if self.fixed is None:
            q = self.configuration(data)
            if q is None:
                self.stale += 1
            else:
                try:
                    self.analysis = analyze(self.mechanism, q, space=self.space)  # type: ignore[arg-type]
                    self._overlays = None
                except ValueError:
                    self.stale += 1
        if self._overlays is None and self.analysis is not None:
            self._overlays, self.hidden = _analysis_overlays(self.analysis, self.scale, self.options,
                                                             self.view)
            if self.options.trail:
                self._extend_trail(self.analysis)
        self.seconds += time.perf_counter() - t0
        return list(self._overlays or [])

    def _extend_trail(self, analysis: Analysis) -> None:
        rows = np.array([d.coords for d in analysis.platform_twist_descriptions]).reshape(-1, 6)
        if rows.shape[0] != 1 or np.linalg.norm(rows[0, :3]) < 1e-9:
            return
        w, v = rows[0, :3], rows[0, 3:]
        u = w / np.linalg.norm(w)
        p = np.cross(w, v) / float(w @ w)
        p = p + float((analysis.ref - p) @ u) * u
        self.trail.append(p)
        del self.trail[: max(0, len(self.trail) - self.options.trail)]

    def primitives(self, model: Any, data: Any, eye: npt.ArrayLike | None = None) -> Primitives:
        """All shapes for the state of ``data`` (flat ones turned to ``eye``)."""
        overlays = self.update(data)
        parts = [build_primitives(overlays, self.style, self.scale, self.centre, self.pixel_scale)]
        width = self.options.cable_width * self.pixel_scale
        anchors, attachments = self._sites
        if self.options.cables and anchors:
            a = np.array(data.site_xpos[anchors], dtype=float)
            b = np.array(data.site_xpos[attachments], dtype=float)
            rgba = tension_rgba(self.sim.tensions(data), self._tension_max)
            parts.append(lines(a, b, width, rgba))
        if self._ground.shape[0] > 1:
            g = self._ground
            parts.append(lines(g[:-1], g[1:], 2.2 * width, np.array(GROUND_RGBA)))
        if len(self.trail) > 1:
            pts = np.array(self.trail)
            a, b = pts[:-1], pts[1:]
            lo, hi = self.view
            inside = np.all((pts >= lo) & (pts <= hi), axis=1)
            # skip jumps through infinity and the parts outside the view
            keep = (np.linalg.norm(b - a, axis=1) < 0.5 * self.scale) & inside[:-1] & inside[1:]
            if np.any(keep):
                parts.append(lines(a[keep], b[keep], 0.6 * width, np.array(TRAIL_RGBA)))
        return Primitives.concatenate(parts).facing(eye)

    def __call__(self, model: Any, data: Any, scene: Any) -> None:
        alpha = self.options.link_alpha
        if alpha is not None and alpha < 1.0:
            for i in range(int(scene.ngeom)):
                g = scene.geoms[i]
                if int(g.objtype) == _GEOM and int(g.category) == _DYNAMIC:  # links, not base or backdrop
                    g.rgba[3] = min(float(g.rgba[3]), alpha)
                    g.transparent = 1
        eye = (np.array(scene.camera[0].pos, dtype=float) + np.array(scene.camera[1].pos, dtype=float)) / 2.0
        write_primitives(scene, self.primitives(model, data, eye), self.style, "truncate")


class GhostStates:
    """A scene callback adding the model drawn again at other states ``qpos (k, nq_mj)``, each in one
    colour ``rgba (k, 4)`` (Fig. 6: folded black, partly folded yellow, deployed red)."""

    def __init__(self, model: Any, qpos: npt.ArrayLike, rgba: npt.ArrayLike) -> None:
        self.qpos = np.atleast_2d(np.asarray(qpos, dtype=float))
        self.rgba = np.atleast_2d(np.asarray(rgba, dtype=np.float32))
        if self.qpos.shape[1] != model.nq or self.rgba.shape != (self.qpos.shape[0], 4):
            raise ValueError(f"qpos, rgba: expected (k, {model.nq}) and (k, 4), got {self.qpos.shape} and "
                             f"{self.rgba.shape}")
        self._datas = []
        for row in self.qpos:
            d = mujoco.MjData(model)
            d.qpos[:] = row
            mujoco.mj_forward(model, d)
            self._datas.append(d)
        self._opt = mujoco.MjvOption()
        self._pert = mujoco.MjvPerturb()

    def __call__(self, model: Any, data: Any, scene: Any) -> None:
        for d, colour in zip(self._datas, self.rgba, strict=True):
            start = int(scene.ngeom)
            mujoco.mjv_addGeoms(model, d, self._opt, self._pert, int(mujoco.mjtCatBit.mjCAT_DYNAMIC), scene)
            for i in range(start, int(scene.ngeom)):
                g = scene.geoms[i]
                g.rgba[:] = colour
                g.transparent = int(colour[3] < 1.0)


def chain_callbacks(*callbacks: SceneCallback | None) -> SceneCallback:
    """One scene callback running ``callbacks`` in order (``None`` entries skipped)."""
    todo = [c for c in callbacks if c is not None]

    def run(model: Any, data: Any, scene: Any) -> None:
        for c in todo:
            c(model, data, scene)

    return run


# ---- cameras ----------------------------------------------------------------------------------
def planar_normal(mechanism: Mechanism, q: npt.ArrayLike | None = None) -> FloatArray | None:
    """The common axis direction when every joint screw is a rotation about a parallel axis or a
    translation normal to it (a planar mechanism), else ``None``."""
    rows = mechanism.joint_screws(q)
    w, v = rows[:, :3], rows[:, 3:]
    rot = np.linalg.norm(w, axis=1) > 1e-9
    if not np.any(rot):
        return None
    n = w[rot][0] / np.linalg.norm(w[rot][0])
    if np.any(np.linalg.norm(np.cross(w[rot], n), axis=1) > _PARALLEL):
        return None
    if np.any(np.abs(v[~rot] @ n) > _PARALLEL):
        return None
    out: FloatArray = n
    return out


def framed_points(sim: SimMechanism, qs: npt.ArrayLike | None = None, scene: MechanismScene | None = None
                  ) -> FloatArray:
    """Points a default view must show: the corners of the visible geoms, the sites (cable anchors and
    attachments) and the overlay shapes of ``scene`` (default: a :class:`MechanismScene` of ``sim``; its
    axes clipped to its view) at the assembled state and at every configuration of ``qs (n, nq)``."""
    model = sim.model
    data = sim.make_data()
    cb = scene if scene is not None else MechanismScene(sim, view=mechanism_view(sim, qs))
    saved = (cb.q_hint, cb.analysis, cb._overlays, list(cb.trail), cb.frames, cb.stale, cb.seconds, cb.hidden)
    states = [np.array(sim.q0)] + ([] if qs is None else list(np.asarray(qs, dtype=float)))
    pts = []
    for q in states:
        data.qpos[:] = sim.qpos(q)
        mujoco.mj_forward(model, data)
        pts += [geom_points(model, data), np.array(data.site_xpos).reshape(-1, 3)]
        pts.append(primitive_points(cb.primitives(model, data)))
    cb.q_hint, cb.analysis, cb._overlays, cb.trail, cb.frames, cb.stale, cb.seconds, cb.hidden = saved
    return np.concatenate(pts)


def default_camera(sim: SimMechanism, qs: npt.ArrayLike | None = None, *, aspect: float = 1.0,
                   bottom: float = 0.0, scene: MechanismScene | None = None, azimuth: float | None = None,
                   elevation: float | None = None) -> Any:
    """A free camera fitted (:func:`storm_sim.render._framing.fit_camera`) to :func:`framed_points` in an
    image
    of ``aspect`` = width / height with the lowest ``bottom`` fraction kept free (for a legend), from
    ``azimuth``, ``elevation`` (degrees; default: from above at 60° for a planar mechanism in the ``xy``
    plane, else an oblique view)."""
    n = planar_normal(sim.mechanism, sim.q0)
    planar = n is not None and abs(float(n[2])) > 0.9
    az = azimuth if azimuth is not None else (120.0 if planar else 135.0)
    el = elevation if elevation is not None else (-60.0 if planar else -22.0)
    pts = framed_points(sim, qs, scene)
    return fit_camera(sim.model, pts, azimuth=az, elevation=el, aspect=aspect, bottom=bottom)


def parse_camera(text: str | None) -> str | tuple[float, ...] | None:
    """A camera given on the command line: ``None``/"" (the default view), ``"AZ,EL"`` (degrees; the
    distance fitted to the model) or ``"AZ,EL,DIST"`` (degrees, degrees, multiples of the model extent),
    or a model camera name."""
    if text is None or not text.strip():
        return None
    parts = [s.strip() for s in text.split(",")]
    try:
        values = tuple(float(s) for s in parts)
    except ValueError:
        if len(parts) > 1:
            raise ValueError(f"camera: expected a camera name or AZ,EL[,DIST], got {text!r}") from None
        return text.strip()
    if len(values) not in (2, 3) or not all(math.isfinite(x) for x in values):
        raise ValueError(f"camera: expected AZ,EL or AZ,EL,DIST (degrees, degrees, extents), got {text!r}")
    if len(values) == 3 and values[2] <= 0:
        raise ValueError(f"camera: the distance must be positive, got {text!r}")
    return values


def scene_camera(sim: SimMechanism, camera: CameraArg = None, qs: npt.ArrayLike | None = None, *,
                 aspect: float = 1.0, bottom: float = 0.0, scene: MechanismScene | None = None) -> Any:
    """The camera to render ``sim`` from: ``None`` or ``(az, el)`` (:func:`default_camera`, fitted to the
    model at the configurations ``qs`` too, for an image of ``aspect`` with ``bottom`` kept free),
    ``(az, el, dist)`` (``dist`` model extents from the model centre), a model camera name or id, or a
    ``mujoco.MjvCamera``."""
    if camera is None:
        return default_camera(sim, qs, aspect=aspect, bottom=bottom, scene=scene)
    if isinstance(camera, tuple):
        az, el = float(camera[0]), float(camera[1])
        if len(camera) == 2:
            return default_camera(sim, qs, aspect=aspect, bottom=bottom, scene=scene, azimuth=az,
                                  elevation=el)
        return frame_camera(sim.model, azimuth=az, elevation=el, distance=float(camera[2]))
    return resolve_camera(sim.model, camera)


def _fitted_camera(sim: SimMechanism, camera: CameraArg, scene: MechanismScene, qs: FloatArray | None,
                   aspect: float, bottom: float) -> Any:
    """:func:`scene_camera`; a fitted one clips the scene's axes to the view of the states ``qs`` first."""
    if camera is None or (isinstance(camera, tuple) and len(camera) == 2):
        scene.view = mechanism_view(sim, qs, scale=scene.scale)
    return scene_camera(sim, camera, qs, aspect=aspect, bottom=bottom, scene=scene)


def _scene_option(sim: SimMechanism, options: SceneOptions) -> Any:
    opt = mujoco.MjvOption()
    if options.cables and sim.tendons:
        opt.flags[mujoco.mjtVisFlag.mjVIS_TENDON] = 0  # drawn by the scene, coloured by tension
    return opt


# ---- stills -----------------------------------------------------------------------------------
def render_mechanism(sim: SimMechanism, path: str | Path | None = None, *, data: Any = None,
                     q: npt.ArrayLike | None = None, size: tuple[int, int] = STILL_SIZE,
                     camera: CameraArg = None, space: str = "spatial",
                     options: SceneOptions | None = None, style: OverlayStyle | None = None,
                     extra: SceneCallback | None = None, legend: bool = True,
                     frame: npt.ArrayLike | None = None) -> npt.NDArray[np.uint8]:
    """An image ``(height, width, 3)`` of the mechanism at the state of ``data`` (default: a fresh state at
    configuration ``q``, else the assembled one) with its screw overlays; a PNG at ``path`` if given.
    ``extra``: a further scene callback run after the overlays (e.g. :class:`GhostStates`); ``legend``: the
    legend strip along the bottom (:mod:`storm_sim.render._legend`); ``frame``: further configurations
    ``(n, nq)`` the default camera frames (the states an ``extra`` callback draws)."""
    width, height = check_size(size)
    d = data if data is not None else sim.make_data(q)
    opts = options or SceneOptions()
    scene_cb = MechanismScene(sim, space=space, options=opts, style=style, pixel_scale=height / 480.0)
    entries = legend_entries(scene_cb.legend_kinds())
    bottom = legend_fraction(height, entries, width) if legend else 0.0
    shown = [] if frame is None else list(np.atleast_2d(np.asarray(frame, dtype=float)))
    here = scene_cb.configuration(d)
    if here is not None:
        shown.append(here)
        scene_cb.q_hint = np.array(sim.q0)
    cam = _fitted_camera(sim, camera, scene_cb, np.array(shown) if shown else None, width / height, bottom)
    with OverlayRenderer(sim.model, (width, height)) as renderer:
        image = renderer.render(d, camera=cam, scene_option=_scene_option(sim, opts),
                                scene_callback=chain_callbacks(scene_cb, extra))
    if legend:
        image = draw_legend(image, entries)
    if path is not None:
        write_png(path, image)
    return image


# ---- videos -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class SceneVideo:
    """What a scene video wrote: ``path``, ``frames``, ``fps``, ``size (width, height)``, ``stale`` (frames
    whose state could not be closed and analysed), ``analysis_seconds`` (reading, closing and analysing
    the states), ``seconds`` (wall time of the whole render) and the platform DOF seen per frame."""

    path: Path
    frames: int
    fps: float
    size: tuple[int, int]
    stale: int
    analysis_seconds: float
    seconds: float
    dof: tuple[int, ...] = field(default=())


def _write_video(sim: SimMechanism, out: Path, n_frames: int, fps: float, size: tuple[int, int],
                 camera: Any, scene_cb: MechanismScene, advance: Callable[[int], None], data: Any,
                 progress: bool | None, extra: SceneCallback | None = None,
                 qs: FloatArray | None = None, legend: bool = True) -> SceneVideo:
    t0 = time.perf_counter()
    _ensure_ffmpeg()
    show = n_frames >= PROGRESS_FROM_FRAMES if progress is None else bool(progress)
    width, height = size
    kinds = scene_cb.legend_kinds()
    strip = legend_strip(width, height, legend_entries(kinds)) if legend else np.zeros((0, width, 4))
    cam = _fitted_camera(sim, camera, scene_cb, qs, width / height, strip.shape[0] / height)
    opt = _scene_option(sim, scene_cb.options)
    callback = chain_callbacks(scene_cb, extra)
    dofs = []
    with OverlayRenderer(sim.model, size) as renderer:
        scene_cb.pixel_scale = renderer.pixel_scale
        with mediapy.VideoWriter(out, shape=(renderer.height, renderer.width), fps=fps) as writer:
            for i in tqdm(range(n_frames), desc=f"render {out.name}", unit="frame", disable=not show):
                advance(i)
                frame = renderer.render(data, camera=cam, scene_option=opt, scene_callback=callback)
                writer.add_image(composite(frame, strip) if strip.shape[0] else frame)
                dofs.append(scene_cb.analysis.dof if scene_cb.analysis is not None else -1)
    return SceneVideo(out, n_frames, fps, (renderer.width, renderer.height), scene_cb.stale, scene_cb.seconds,
                      time.perf_counter() - t0, tuple(dofs))


def simulate_video(sim: SimMechanism, path: str | Path, *, seconds: float = 3.0, fps: float = 20.0,
                   size: tuple[int, int] = SCENE_SIZE, camera: CameraArg = None, seed: int = 0,
                   hold: float = 0.5, space: str = "spatial", options: SceneOptions | None = None,
                   style: OverlayStyle | None = None, progress: bool | None = None) -> SceneVideo:
    """An MP4 of ``sim`` simulated for ``seconds`` from the assembled state under random actuation
    (servo set points / cable tensions drawn in the actuator ranges every ``hold`` s, ramped), with the
    overlays recomputed from the simulated state at every frame."""
    out, fps_value, width, height = check_video_target(path, fps, size)
    secs = float(seconds)
    if not (math.isfinite(secs) and secs > 0.0):
        raise ValueError(f"seconds: must be a positive number, got {seconds!r}")
    n_frames = max(1, int(round(secs * fps_value)))
    model = sim.model
    data = sim.make_data()
    dt = float(model.opt.timestep)
    steps = int(math.ceil(n_frames / fps_value / dt)) + 1
    ctrl = random_controls(model, steps, data.ctrl, seed=seed, hold=hold)
    scene_cb = MechanismScene(sim, space=space, options=options, style=style)
    counter = [0]

    def advance(i: int) -> None:
        target = i / fps_value
        while data.time < target - 0.5 * dt and counter[0] < steps:
            data.ctrl[:] = ctrl[counter[0]]
            mujoco.mj_step(model, data)
            counter[0] += 1
        mujoco.mj_forward(model, data)

    return _write_video(sim, out, n_frames, fps_value, (width, height), camera, scene_cb, advance, data,
                        progress)


def replay_video(sim: SimMechanism, path: str | Path, qs: npt.ArrayLike, *, fps: float = 20.0,
                 size: tuple[int, int] = SCENE_SIZE, camera: CameraArg = None, space: str = "spatial",
                 options: SceneOptions | None = None, style: OverlayStyle | None = None,
                 fixed: Analysis | None = None, extra: SceneCallback | None = None,
                 progress: bool | None = None) -> SceneVideo:
    """An MP4 of ``sim`` put at the mechanism configurations ``qs (n_frames, nq)`` one per frame
    (``qpos`` set, ``mj_forward``), with the overlays recomputed from each state (or ``fixed``)."""
    out, fps_value, width, height = check_video_target(path, fps, size)
    q = np.asarray(qs, dtype=float)
    nq = sim.mechanism.nq
    if q.ndim != 2 or q.shape[1] != nq or q.shape[0] == 0 or not np.all(np.isfinite(q)):
        raise ValueError(f"qs: expected finite configurations (n_frames, {nq}), got shape {q.shape}")
    model = sim.model
    data = sim.make_data()
    qpos = np.array([sim.qpos(row) for row in q])
    scene_cb = MechanismScene(sim, space=space, options=options, style=style, fixed=fixed)

    def advance(i: int) -> None:
        data.qpos[:] = qpos[i]
        mujoco.mj_forward(model, data)

    return _write_video(sim, out, q.shape[0], fps_value, (width, height), camera, scene_cb, advance, data,
                        progress, extra, q[:: max(1, q.shape[0] // 24)])


# ---- motions ----------------------------------------------------------------------------------
def closure_jacobian(mechanism: Mechanism, q: npt.ArrayLike, step: float = 1e-6) -> FloatArray:
    """``(6P, nq)``: derivative of :meth:`Mechanism.closure_residual` at ``q`` (central differences, one
    batched evaluation)."""
    q0 = np.asarray(q, dtype=float)
    n = q0.size
    shifts = np.concatenate([np.eye(n), -np.eye(n)]) * step
    res = mechanism.closure_residual(q0[None] + shifts)
    out: FloatArray = ((res[:n] - res[n:]) / (2.0 * step)).T
    return out


def instantaneous_motion(mechanism: Mechanism, q: npt.ArrayLike | None = None,
                         tol: float = 1e-7) -> FloatArray:
    """The joint velocities ``(k, nq)`` of the instantaneous (first-order) motions at ``q``: a basis of
    the null space of :func:`closure_jacobian` (all of joint space for a serial chain), each row scaled
    so that its largest actuated entry (else its largest entry) is 1."""
    q0 = np.zeros(mechanism.nq) if q is None else np.asarray(q, dtype=float)
    jac = closure_jacobian(mechanism, q0)
    if jac.shape[0] == 0:
        basis = np.eye(mechanism.nq)
    else:
        _, sv, vt = np.linalg.svd(jac)
        rank = int(np.sum(sv > tol * max(float(sv[0]), 1e-300))) if sv.size else 0
        basis = vt[rank:]
    act = mechanism.actuated_indices
    out = []
    for row in basis:
        key = row[act] if act.size and np.abs(row[act]).max() > 1e-9 else row
        big = key[int(np.argmax(np.abs(key)))]
        out.append(row / big)
    return np.array(out).reshape(-1, mechanism.nq)


__all__ = [
    "AXIS_PLANE_RGBA", "GhostStates", "MOTION_PLANE_RGBA", "MechanismScene", "SCENE_SIZE", "STILL_SIZE",
    "SceneOptions", "framed_points", "mechanism_view",
    "SceneVideo", "analysis_overlays", "chain_callbacks", "closure_jacobian", "default_camera",
    "instantaneous_motion", "joint_planes", "parse_camera", "planar_normal", "render_mechanism",
    "replay_video", "scene_camera", "simulate_video", "tension_rgba",
]
