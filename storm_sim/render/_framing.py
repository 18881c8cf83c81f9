"""Framing a picture: a free camera fitted to what it must show, and screw axes clipped to the view.

:func:`fit_camera` places a free ``mujoco.MjvCamera`` (given azimuth and elevation) so that a cloud of
world points fills the image with a margin: the lookat point centres their projection and the distance
is the smallest at which every point is inside the window, by the pinhole model MuJoCo uses for a free
camera (``mjv_updateCamera``: forward ``(cos el cos az, cos el sin az, sin el)``, vertical field of view
``model.vis.global_.fovy``). The points are the corners of the bounding boxes of the visible geoms
(:func:`geom_points`: the groups a default ``MjvOption`` shows, not planes or height fields, which are
unbounded floors) and, for screw overlays, the ends of their lines and the corners of their triangles
(:func:`primitive_points`).

:func:`clip_axis` shortens a screw's axis segment to a box (the mechanism's bounding box with a pad), so
that an axis far from the mechanism (the instantaneous axis of a nearly pure translation, say) is drawn
where it crosses the view, or not at all, instead of floating far away and pulling the camera back.
"""

from __future__ import annotations

from storm_sim.render._gl import select_backend

select_backend()  # MUJOCO_GL must be set before the first `import mujoco`.

import math  # noqa: E402
from typing import Any  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402

from storm_sim.render._primitives import GeomType, Primitives  # noqa: E402

FloatArray = npt.NDArray[np.float64]

_SIGNS = np.array([[sx, sy, sz] for sx in (-1.0, 1.0) for sy in (-1.0, 1.0) for sz in (-1.0, 1.0)])
_UNBOUNDED = (int(mujoco.mjtGeom.mjGEOM_PLANE), int(mujoco.mjtGeom.mjGEOM_HFIELD))


def geom_points(model: Any, data: Any, option: Any = None, *, world: bool = True) -> FloatArray:
    """World corners ``(8 n, 3)`` of the local bounding boxes (``model.geom_aabb``) of the geoms drawn with
    ``option`` (default ``mujoco.MjvOption()``: groups 0-2) at the state of ``data`` (kinematics done);
    not planes, height fields or fully transparent geoms; ``world=False``: not the world body's geoms
    either (a model's arena, walls and floor), unless it has no other."""
    opt = option if option is not None else mujoco.MjvOption()
    groups = np.asarray(opt.geomgroup, dtype=bool)
    g = np.asarray(model.geom_group, dtype=np.int64)
    shown = (g >= 0) & (g < groups.size)
    shown[shown] &= groups[g[shown]]
    shown &= ~np.isin(np.asarray(model.geom_type), _UNBOUNDED)
    shown &= np.asarray(model.geom_rgba)[:, 3] > 0.0
    if not world:
        robot = shown & (np.asarray(model.geom_bodyid) != 0)
        shown = robot if robot.any() else shown
    idx = np.flatnonzero(shown)
    if idx.size == 0:
        return np.zeros((0, 3))
    aabb = np.asarray(model.geom_aabb)[idx]
    local = aabb[:, None, :3] + aabb[:, None, 3:] * _SIGNS[None]  # (n, 8, 3) in each geom's frame
    rot = np.asarray(data.geom_xmat)[idx].reshape(-1, 3, 3)
    world = np.matmul(local, rot.transpose(0, 2, 1)) + np.asarray(data.geom_xpos)[idx][:, None, :]
    out: FloatArray = np.asarray(world, dtype=float).reshape(-1, 3)
    return out


def primitive_points(prims: Primitives) -> FloatArray:
    """The points ``(m, 3)`` a batch of overlay shapes covers: line ends, triangle corners."""
    mats = prims.mats.reshape(-1, 3, 3)
    line = prims.types == int(GeomType.LINE)
    ends = prims.positions[line] + mats[line][:, :, 2] * prims.sizes[line][:, 2:3]
    tri = ~line
    corners = [prims.positions[tri] + mats[tri][:, :, c] * prims.sizes[tri][:, c:c + 1] for c in (0, 1)]
    return np.concatenate([prims.positions, ends, *corners])


def camera_axes(azimuth: float, elevation: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(forward, right, up)`` of a free camera at ``azimuth``, ``elevation`` degrees (MuJoCo's)."""
    az, el = math.radians(azimuth), math.radians(elevation)
    forward = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    up = np.array([-math.sin(el) * math.cos(az), -math.sin(el) * math.sin(az), math.cos(el)])
    return forward, np.cross(forward, up), up


def fit_camera(model: Any, points: npt.ArrayLike, *, azimuth: float = 135.0, elevation: float = -25.0,
               aspect: float = 1.0, margin: float = 0.06, bottom: float = 0.0) -> Any:
    """A free camera at ``azimuth``, ``elevation`` (degrees) that shows every point of ``points (n, 3)``
    in an image of ``aspect`` = width / height, ``margin`` (a fraction of the half-size) from each edge
    and above the lowest ``bottom`` fraction of the image (kept free for a legend); the points' projection
    is centred in that window. With no points: ``model.stat`` (centre and extent)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    cam = mujoco.MjvCamera()
    mujoco.mjv_defaultFreeCamera(model, cam)
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.azimuth, cam.elevation = float(azimuth), float(elevation)
    if pts.shape[0] == 0:
        cam.lookat[:] = np.array(model.stat.center)
        cam.distance = 1.6 * float(model.stat.extent)
        return cam
    bottom = min(max(float(bottom), 0.0), 0.4)
    forward, right, up = camera_axes(azimuth, elevation)
    ty = math.tan(math.radians(float(model.vis.global_.fovy)) / 2.0)
    tx = ty * float(aspect)
    # the window, in tangent units of the image plane: x in [x0, x1], y in [y0, y1] (y up)
    x0, x1 = -tx * (1.0 - margin), tx * (1.0 - margin)
    y0, y1 = ty * (-1.0 + margin + 2.0 * bottom), ty * (1.0 - margin)
    lookat = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    size = max(float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0))), 1e-6)
    distance = size
    for _ in range(30):  # centre the projection in the window, then the distance at which it fits
        rel = pts - lookat
        x, y, z = rel @ right, rel @ up, rel @ forward
        # a point at (x, y) and depth D + z is inside when x0 <= x / (D + z) <= x1 (and so for y)
        need = [np.max(-z) + 0.05 * size]
        for c, lo, hi in ((x, x0, x1), (y, y0, y1)):
            need.append(float(np.max(np.where(c > 0, c / hi, c / lo) - z)))
        distance = float(max(need))
        depth = distance + z
        u, v = x / depth, y / depth
        du = 0.5 * (u.min() + u.max()) - 0.5 * (x0 + x1)
        dv = 0.5 * (v.min() + v.max()) - 0.5 * (y0 + y1)
        if abs(du) < 1e-4 * tx and abs(dv) < 1e-4 * ty:
            break
        lookat = lookat + distance * (du * right + dv * up)
    cam.lookat[:] = lookat
    cam.distance = distance
    return cam


def box_of(points: npt.ArrayLike, pad: float) -> tuple[FloatArray, FloatArray]:
    """The bounding box ``(lo, hi)`` of ``points (n, 3)`` grown by ``pad`` on every side."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    return pts.min(axis=0) - pad, pts.max(axis=0) + pad


def clip_axis(point: FloatArray, direction: FloatArray, length: float, lo: FloatArray, hi: FloatArray,
              min_fraction: float = 0.2) -> tuple[FloatArray, float] | None:
    """The axis segment of ``length`` centred at ``point`` along the unit ``direction``, moved along its
    line into the box ``lo .. hi`` and shortened to it: ``(centre, length)``, or ``None`` when the line
    crosses the box over less than ``min_fraction`` of ``length`` (or misses it)."""
    t_lo, t_hi = -math.inf, math.inf
    for i in range(3):
        d = float(direction[i])
        if abs(d) < 1e-12:
            if not lo[i] <= point[i] <= hi[i]:
                return None
            continue
        a, b = (float(lo[i]) - float(point[i])) / d, (float(hi[i]) - float(point[i])) / d
        t_lo, t_hi = max(t_lo, min(a, b)), min(t_hi, max(a, b))
    chord = t_hi - t_lo
    if chord < min_fraction * length:
        return None
    if chord >= length:  # the whole segment fits: the nearest position to the given one
        centre = min(max(0.0, t_lo + 0.5 * length), t_hi - 0.5 * length)
        return point + centre * direction, length
    return point + 0.5 * (t_lo + t_hi) * direction, chord


__all__ = ["box_of", "camera_axes", "clip_axis", "fit_camera", "geom_points", "primitive_points"]
