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
from typing import Any  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402

from storm_core import Analysis, analyze  # noqa: E402
from storm_core.tolerances import CLOSE_SOLVE_TOL, CLOSURE_TOL, DIRECTION_TOL  # noqa: E402
from storm_sim.model._mjcf import SimMechanism  # noqa: E402
from storm_sim.render._framing import box_of, geom_points  # noqa: E402
from storm_sim.render._overlay import (  # noqa: E402
    Overlay,
    OverlayStyle,
    Primitives,
    build_primitives,
)
from storm_sim.render._primitives import lines  # noqa: E402
from storm_sim.render._render import (  # noqa: E402
    SceneCallback,
    write_primitives,
)
from storm_sim.render._scene_overlays import (  # noqa: E402
    Box,
    SceneOptions,
    _analysis_overlays,
    tension_rgba,
)

FloatArray = npt.NDArray[np.float64]
RGBA = tuple[float, float, float, float]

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
RECLOSE_TOL = CLOSE_SOLVE_TOL

_GEOM = int(mujoco.mjtObj.mjOBJ_GEOM)
_DYNAMIC = int(mujoco.mjtCatBit.mjCAT_DYNAMIC)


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
            q = np.array(mech.close(q, fixed=[], tol=RECLOSE_TOL, max_iter=15).q)
            err = float(mech.closure_error(q))
        if not math.isfinite(err) or err > CLOSURE_TOL:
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
        if rows.shape[0] != 1 or np.linalg.norm(rows[0, :3]) < DIRECTION_TOL:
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

