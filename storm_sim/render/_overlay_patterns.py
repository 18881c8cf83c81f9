"""Classified screw systems drawn as their patterns (STORM Sec. II-D, Table III; issue 13).

:func:`pattern_overlays` turns a :class:`storm_core.screws.SystemType` into the overlays that show what the
system *is*: a planar pencil as a fan of lines through its point in its (tinted) plane, a bundle as a star
of lines through its point, a planar field as fans at three points of its plane, a planar parallel pencil
and the parallel lines of every position as families of parallel lines, a cylindroid as its member lines
along the nodal axis with the two principal screws, a pencil of couples / translations as a fan of arrows
in its plane and all couples / translations as a star of arrows. Types without a pattern (single screws,
4- and 5-systems, the other 3-systems) return None: the caller draws their basis.
"""

from __future__ import annotations

import numpy as np

from storm_core.screws import ScrewSystem, SystemType, classify_system
from storm_sim.render._overlay_pencils import PencilOverlay
from storm_sim.render._overlay_planes import PlaneOverlay
from storm_sim.render._overlay_screws import ScrewOverlay
from storm_sim.render._overlay_style import RGBA, OverlayStyle
from storm_sim.render._primitives import FloatArray

#: Tints of the plane of a pattern (wrench systems reddish, twist systems grey), translucent.
PATTERN_PLANE_RGBA: dict[str, RGBA] = {"wrench": (0.90, 0.25, 0.20, 0.16), "twist": (0.25, 0.25, 0.30, 0.16),
                                       "screw": (0.30, 0.40, 0.80, 0.16)}

#: The kinds drawn as patterns (every other kind is drawn as its basis).
PATTERN_KINDS: tuple[str, ...] = (
    "planar_pencil_concurrent", "bundle", "planar_field", "planar_pencil_parallel", "parallel_lines_all",
    "cylindroid", "planar_pencil_infinite", "all_infinite_pitch",
)

Overlays = list[ScrewOverlay | PlaneOverlay | PencilOverlay]


def _in_plane(normal: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Two unit vectors spanning the plane normal to ``normal``."""
    n = normal / np.linalg.norm(normal)
    helper = np.eye(3)[int(np.argmin(np.abs(n)))]
    u = np.cross(n, helper)
    u /= np.linalg.norm(u)
    return u, np.cross(n, u)


def _parallel_lines(points: FloatArray, direction: FloatArray, pitch: float) -> FloatArray:
    """Screws ``[d; p × d + h d]`` (eq. 1) through each of ``points (m, 3)`` along the unit ``direction``."""
    d = direction / np.linalg.norm(direction)
    rows = np.empty((points.shape[0], 6))
    rows[:, :3] = d
    rows[:, 3:] = np.cross(points, d) + pitch * d
    return rows


def pattern_overlays(kind: SystemType, anchor: FloatArray, line: float, arrow: float,
                     tint: bool = True) -> Overlays | None:
    """The overlays of the pattern of ``kind`` (None when it has none: draw the basis instead).

    ``anchor``: a point near the system's mechanism part (the centre of the patterns that have no point of
    their own); ``line``: the length of drawn lines (metres); ``arrow``: that of couple / translation arrows;
    ``tint``: also draw the pattern's plane, translucent (a scene of a mechanism has its joint planes).
    """
    out = _pattern_overlays(kind, anchor, line, arrow)
    if out is None or tint:
        return out
    return [o for o in out if not isinstance(o, PlaneOverlay)]


def _pattern_overlays(kind: SystemType, anchor: FloatArray, line: float, arrow: float) -> Overlays | None:
    role = kind.role
    plane_rgba = PATTERN_PLANE_RGBA.get(role, PATTERN_PLANE_RGBA["screw"])
    point = kind.point if np.all(np.isfinite(kind.point)) else np.asarray(anchor, float)
    k = kind.kind
    if k == "planar_pencil_concurrent":
        return [PlaneOverlay(point, kind.normal, size=0.5 * line, rgba=plane_rgba),
                PencilOverlay.planar(point, kind.normal, role, length=line)]  # type: ignore[arg-type]
    if k == "bundle":
        return [PencilOverlay.bundle(point, role, length=line)]  # type: ignore[arg-type]
    if k == "planar_field":
        u, v = _in_plane(kind.normal)
        out: Overlays = [PlaneOverlay(point, kind.normal, size=0.5 * line, rgba=plane_rgba)]
        for angle in (0.0, 2.0 * np.pi / 3.0, 4.0 * np.pi / 3.0):
            at = point + 0.25 * line * (np.cos(angle) * u + np.sin(angle) * v)
            out.append(PencilOverlay.planar(at, kind.normal, role, count=4,  # type: ignore[arg-type]
                                            length=0.5 * line))
        return out
    if k == "planar_pencil_parallel":
        across = np.cross(kind.normal, kind.directions[0])
        offsets = np.linspace(-0.3, 0.3, 5)[:, None] * line * across / np.linalg.norm(across)
        rows = _parallel_lines(point + offsets, kind.directions[0], float(kind.pitches[0]))
        return [PlaneOverlay(point, kind.normal, size=0.5 * line, rgba=plane_rgba),
                ScrewOverlay(rows, role=role, anchor=point, length=line)]  # type: ignore[arg-type]
    if k == "parallel_lines_all":
        u, v = _in_plane(kind.directions[0])
        grid = np.array([a * u + b * v for a in (-1.0, 0.0, 1.0) for b in (-1.0, 0.0, 1.0)]) * 0.2 * line
        rows = _parallel_lines(point + grid, kind.directions[0], float(kind.pitches[0]))
        return [ScrewOverlay(rows, role=role, anchor=point, length=0.8 * line)]  # type: ignore[arg-type]
    if k == "cylindroid":
        principal = kind.principal.screws
        return [PencilOverlay(principal, role, count=12, anchor=kind.principal.centre,  # type: ignore[arg-type]
                              length=0.7 * line),
                ScrewOverlay(principal, role=role, anchor=kind.principal.centre,  # type: ignore[arg-type]
                             length=line)]
    if k in ("planar_pencil_infinite", "all_infinite_pitch"):
        couples = np.concatenate([np.zeros_like(kind.directions), kind.directions], axis=1)
        fan: Overlays = [PencilOverlay(couples, role, anchor=np.asarray(anchor, float),  # type: ignore[arg-type]
                                       length=arrow)]
        if k == "planar_pencil_infinite":
            fan.insert(0, PlaneOverlay(anchor, kind.normal, size=0.6 * arrow, rgba=plane_rgba))
        return fan
    return None


def pattern_still(system: ScrewSystem, path: str | None = None, *, size: tuple[int, int] = (320, 240),
                  azimuth: float = 120.0, elevation: float = -25.0, distance: float = 1.8,
                  patterns: bool = True, style: OverlayStyle | None = None) -> np.ndarray:
    """An image ``(height, width, 3)`` of ``system`` alone drawn as its pattern (its basis when it has none
    or ``patterns`` is False), a grey dot at its point, lines of unit length, seen from ``azimuth`` /
    ``elevation`` (degrees) at ``distance`` (metres) from its point, in ``style``; written as PNG to ``path``
    when given. Off-screen: set ``MUJOCO_GL`` (egl) before MuJoCo is imported."""
    import mujoco

    from storm_sim.render._render import render_still

    kind = classify_system(system)
    point = kind.point if np.all(np.isfinite(kind.point)) else np.zeros(3)
    at = " ".join(f"{x:.6g}" for x in point)
    model = mujoco.MjModel.from_xml_string(
        f'<mujoco><visual><global offwidth="{size[0]}" offheight="{size[1]}"/></visual><worldbody>'
        f'<light pos="{at}" dir="0 0 -1" directional="true"/>'
        f'<geom type="sphere" size="0.025" pos="{at}" rgba="0.5 0.5 0.5 1"/></worldbody></mujoco>')
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = point
    cam.distance, cam.azimuth, cam.elevation = distance, azimuth, elevation
    overlays = pattern_overlays(kind, point, 1.0, 0.45) if patterns else None
    if overlays is None:  # no pattern: the basis
        overlays = [ScrewOverlay(system.basis, role=kind.role, anchor=point,  # type: ignore[arg-type]
                                 length=1.0)]
    image: np.ndarray = render_still(model, data, overlays, camera=cam, size=size, scale=1.0, style=style,
                                     path=path)
    return image
