"""Cameras for mechanism scenes: a view fitted to everything a scene draws over a motion, or one given as
``AZ,EL[,DIST]`` or a model camera."""

from __future__ import annotations

from storm_sim.render._gl import select_backend

select_backend()  # MUJOCO_GL must be set before the first `import mujoco`.

import math  # noqa: E402
from typing import Any  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402

from storm_core import Mechanism  # noqa: E402
from storm_core.tolerances import DIRECTION_TOL  # noqa: E402
from storm_sim.model._mjcf import SimMechanism  # noqa: E402
from storm_sim.render._framing import fit_camera, geom_points, primitive_points  # noqa: E402
from storm_sim.render._render import (  # noqa: E402
    CameraSpec,
    frame_camera,
    resolve_camera,
)
from storm_sim.render._scene_callback import MechanismScene, mechanism_view  # noqa: E402
from storm_sim.render._scene_overlays import _PARALLEL, SceneOptions  # noqa: E402

FloatArray = npt.NDArray[np.float64]
RGBA = tuple[float, float, float, float]
CameraArg = CameraSpec | str | tuple[float, ...] | None
"""A camera: ``None`` (the default view), ``(azimuth, elevation[, distance])``, a model camera name or id,
or a ``mujoco.MjvCamera``."""


def planar_normal(mechanism: Mechanism, q: npt.ArrayLike | None = None) -> FloatArray | None:
    """The common axis direction when every joint screw is a rotation about a parallel axis or a
    translation normal to it (a planar mechanism), else ``None``."""
    rows = mechanism.joint_screws(q)
    w, v = rows[:, :3], rows[:, 3:]
    rot = np.linalg.norm(w, axis=1) > DIRECTION_TOL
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

