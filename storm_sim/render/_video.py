"""MP4 videos of a simulated (or replayed) MuJoCo model with screw overlays, written by mediapy.

Frames are rendered one at a time by :class:`storm_sim.render._render.OverlayRenderer` and streamed to
ffmpeg (``mediapy.VideoWriter``; the ffmpeg binary of ``imageio-ffmpeg`` when none is on the PATH),
so a long video never sits in memory. Overlays may be a function of ``(model, data)``, evaluated at
every frame, so the screws follow the simulated state.
"""

from __future__ import annotations

from storm_sim.render._gl import select_backend

select_backend()  # MUJOCO_GL must be set before the first `import mujoco`.

import math  # noqa: E402
import shutil  # noqa: E402
from collections.abc import Callable  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import mediapy  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402
from tqdm import tqdm  # type: ignore[import-untyped]  # noqa: E402

from storm_sim.render._overlay import OverlayStyle  # noqa: E402
from storm_sim.render._render import (  # noqa: E402
    DEFAULT_SIZE,
    WHITE,
    CameraSpec,
    OnOverflow,
    OverlayRenderer,
    OverlaySource,
    RenderQuality,
    ScrewOverlayCallback,
    check_output_path,
    check_size,
    resolve_camera,
)

StepFn = Callable[[Any, Any, float], None]
"""``(model, data, t) -> None``: bring ``data`` to the state shown at time ``t`` (seconds)."""
FrameFn = Callable[[npt.NDArray[np.uint8]], npt.NDArray[np.uint8]]
"""``image (height, width, 3) -> image``: applied to each frame before it is written."""

#: Show a progress bar by default from this many frames on.
PROGRESS_FROM_FRAMES = 90


@dataclass(frozen=True)
class VideoInfo:
    """What :func:`render_video` wrote: the file, its frame count, rate and ``(width, height)``."""

    path: Path
    frames: int
    fps: float
    size: tuple[int, int]


def _ensure_ffmpeg() -> None:
    """Point mediapy at imageio-ffmpeg's binary when there is no ``ffmpeg`` on the PATH."""
    if shutil.which("ffmpeg") is None:
        import imageio_ffmpeg  # type: ignore[import-untyped]

        mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())


def physics_step(model: Any, data: Any, t: float) -> None:
    """The default :data:`StepFn`: ``mj_step`` until ``data.time`` reaches ``t`` (passive simulation)."""
    while data.time < t - 0.5 * model.opt.timestep:
        mujoco.mj_step(model, data)
    mujoco.mj_forward(model, data)


def check_video_target(path: str | Path, fps: float, size: tuple[int, int]) -> tuple[Path, float, int, int]:
    """The checked output of a video: ``.mp4`` path in an existing folder, positive ``fps``, even
    ``size = (width, height)`` (H.264); ValueError / FileNotFoundError naming the argument."""
    fps_value = float(fps)
    if not (math.isfinite(fps_value) and fps_value > 0.0):
        raise ValueError(f"fps: must be a positive number, got {fps!r}")
    out = check_output_path(path, ".mp4", "an .mp4 file")
    width, height = check_size(size)
    if width % 2 or height % 2:
        raise ValueError(f"size: width and height must be even for H.264 video, got {size!r}")
    return out, fps_value, width, height


def render_video(
    model: Any,
    data: Any,
    path: str | Path,
    overlays: OverlaySource | None = None,
    *,
    seconds: float | None = None,
    fps: float = 30.0,
    size: tuple[int, int] = DEFAULT_SIZE,
    camera: CameraSpec = None,
    step: StepFn | None = None,
    trajectory: npt.ArrayLike | None = None,
    style: OverlayStyle | None = None,
    scale: float | None = None,
    background: npt.ArrayLike | None = WHITE,
    quality: RenderQuality | None = None,
    on_overflow: OnOverflow = "raise",
    progress: bool | None = None,
    finish: FrameFn | None = None,
) -> VideoInfo:
    """Render frames of ``data`` with ``overlays`` and write them to the MP4 file ``path``.

    Frame ``i`` shows time ``t = i / fps``. What moves the state, one of:

    - ``trajectory``: an array ``(n_frames, model.nq)`` of ``qpos`` rows, one per frame
      (``seconds``, if given, must equal ``n_frames / fps``);
    - ``step``: a function ``(model, data, t)`` called before each frame;
    - neither: passive physics (:func:`physics_step`) for ``seconds``.

    ``size = (width, height)``, both even (H.264). A tqdm progress bar shows for long videos
    (``progress=None``: from :data:`PROGRESS_FROM_FRAMES` frames). ``finish``: applied to each rendered
    image before it is written (a legend drawn on it, say). ``data`` is modified.
    """
    out, fps_value, width, height = check_video_target(path, fps, size)
    if step is not None and trajectory is not None:
        raise ValueError("step, trajectory: give at most one of them")
    qpos: npt.NDArray[np.float64] | None = None
    if trajectory is not None:
        qpos = np.asarray(trajectory, dtype=float)
        if qpos.ndim != 2 or qpos.shape[1] != model.nq or qpos.shape[0] == 0:
            raise ValueError(f"trajectory: expected qpos rows (n_frames, {model.nq}), got {qpos.shape}")
        if not np.all(np.isfinite(qpos)):
            raise ValueError("trajectory: contains NaN or infinite entries")
        n_frames = qpos.shape[0]
        if seconds is not None and abs(float(seconds) * fps_value - n_frames) > 0.5:
            raise ValueError(f"seconds: {seconds} s at {fps_value} fps does not match the {n_frames} frames "
                             "of the trajectory")
    else:
        if seconds is None:
            raise ValueError("seconds: required unless a trajectory gives the frames")
        secs = float(seconds)
        if not (math.isfinite(secs) and secs > 0.0):
            raise ValueError(f"seconds: must be a positive number, got {seconds!r}")
        n_frames = max(1, int(round(secs * fps_value)))
    advance = step if step is not None else physics_step
    cam = resolve_camera(model, camera)
    show = n_frames >= PROGRESS_FROM_FRAMES if progress is None else bool(progress)

    _ensure_ffmpeg()
    t0 = float(data.time)
    with OverlayRenderer(model, size, background=background, quality=quality) as renderer:
        callback = None
        if overlays is not None:
            callback = ScrewOverlayCallback(overlays, style=style, scale=scale, on_overflow=on_overflow,
                                            pixel_scale=renderer.pixel_scale)
        with mediapy.VideoWriter(out, shape=(renderer.height, renderer.width), fps=fps_value) as writer:
            for i in tqdm(range(n_frames), desc=f"render {out.name}", unit="frame", disable=not show):
                if qpos is not None:
                    data.qpos[:] = qpos[i]
                    mujoco.mj_forward(model, data)
                else:
                    advance(model, data, t0 + i / fps_value)
                image = renderer.render(data, camera=cam, scene_callback=callback)
                writer.add_image(finish(image) if finish is not None else image)
    return VideoInfo(out, n_frames, fps_value, (renderer.width, renderer.height))
