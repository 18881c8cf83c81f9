"""Stills and videos of a mechanism with its screw overlays at the simulated state (STORM Figs. 4-9).

The overlays come from :class:`MechanismScene` (:mod:`._scene_callback`), the one scene callback that
reads, closes and analyses the state and draws the systems of :mod:`._scene_overlays`; the cameras from
:mod:`._scene_camera`. This module renders them: :func:`render_mechanism` (a still),
:func:`simulate_video` and :func:`replay_video` (MP4s), and :func:`instantaneous_motion` (the first-order
motions a replay follows). Its ``__all__`` also names the scene modules' public names.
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

from storm_core import Analysis, Mechanism  # noqa: E402
from storm_sim.model._mjcf import SimMechanism, build_sim, random_controls  # noqa: E402
from storm_sim.render._legend import composite, draw_legend, legend_entries, legend_fraction, legend_strip  # noqa: E402
from storm_sim.render._overlay import (  # noqa: E402
    OverlayStyle,
)
from storm_sim.render._render import (  # noqa: E402
    OverlayRenderer,
    SceneCallback,
    check_size,
    write_png,
)
from storm_sim.render._scene_callback import (  # noqa: E402
    GROUND_RGBA,
    RECLOSE_TOL,
    TRAIL_RGBA,
    VIEW_PAD,
    GhostStates,
    MechanismScene,
    chain_callbacks,
    mechanism_view,
)
from storm_sim.render._scene_camera import (  # noqa: E402
    CameraArg,
    _fitted_camera,
    _scene_option,
    default_camera,
    framed_points,
    parse_camera,
    planar_normal,
    scene_camera,
)
from storm_sim.render._scene_overlays import (  # noqa: E402
    AXIS_PLANE_RGBA,
    MOTION_PLANE_RGBA,
    SceneOptions,
    analysis_overlays,
    joint_planes,
    tension_rgba,
)
from storm_sim.render._video import PROGRESS_FROM_FRAMES, _ensure_ffmpeg, check_video_target  # noqa: E402

FloatArray = npt.NDArray[np.float64]
RGBA = tuple[float, float, float, float]

#: Default image size (width, height) of videos.
SCENE_SIZE: tuple[int, int] = (480, 360)
#: Default image size (width, height) of stills.
STILL_SIZE: tuple[int, int] = (960, 720)


def _as_sim(target: Mechanism | SimMechanism, caller: str) -> SimMechanism:
    """``target`` as a :class:`SimMechanism` (a storm_core ``Mechanism`` is built with ``build_sim``, as
    ``validate`` does); anything else is a one-line ``TypeError`` naming the caller."""
    if isinstance(target, SimMechanism):
        return target
    if isinstance(target, Mechanism):
        return build_sim(target)
    raise TypeError(f"{caller}: expected a storm_sim SimMechanism (storm_sim.build_sim(mechanism)) or a "
                    f"storm_core Mechanism, got {type(target).__name__}")


# ---- stills -----------------------------------------------------------------------------------
def render_mechanism(sim: Mechanism | SimMechanism, path: str | Path | None = None, *, data: Any = None,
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
    sim = _as_sim(sim, "render_mechanism")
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


def simulate_video(sim: Mechanism | SimMechanism, path: str | Path, *, seconds: float = 3.0,
                   fps: float = 20.0, size: tuple[int, int] = SCENE_SIZE, camera: CameraArg = None,
                   seed: int = 0, hold: float = 0.5, space: str = "spatial",
                   options: SceneOptions | None = None, style: OverlayStyle | None = None,
                   progress: bool | None = None) -> SceneVideo:
    """An MP4 of ``sim`` simulated for ``seconds`` from the assembled state under random actuation
    (servo set points / cable tensions drawn in the actuator ranges every ``hold`` s, ramped), with the
    overlays recomputed from the simulated state at every frame."""
    sim = _as_sim(sim, "simulate_video")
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


def replay_video(sim: Mechanism | SimMechanism, path: str | Path, qs: npt.ArrayLike, *, fps: float = 20.0,
                 size: tuple[int, int] = SCENE_SIZE, camera: CameraArg = None, space: str = "spatial",
                 options: SceneOptions | None = None, style: OverlayStyle | None = None,
                 fixed: Analysis | None = None, extra: SceneCallback | None = None,
                 progress: bool | None = None) -> SceneVideo:
    """An MP4 of ``sim`` put at the mechanism configurations ``qs (n_frames, nq)`` one per frame
    (``qpos`` set, ``mj_forward``), with the overlays recomputed from each state (or ``fixed``)."""
    sim = _as_sim(sim, "replay_video")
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
    "AXIS_PLANE_RGBA", "GROUND_RGBA", "MOTION_PLANE_RGBA", "RECLOSE_TOL", "SCENE_SIZE", "STILL_SIZE",
    "TRAIL_RGBA", "VIEW_PAD", "CameraArg", "GhostStates", "MechanismScene", "SceneOptions", "SceneVideo",
    "analysis_overlays", "chain_callbacks", "closure_jacobian", "default_camera", "framed_points",
    "instantaneous_motion", "joint_planes", "mechanism_view", "parse_camera", "planar_normal",
    "render_mechanism", "replay_video", "scene_camera", "simulate_video", "tension_rgba",
]
