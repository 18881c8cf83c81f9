"""Off-screen rendering of MuJoCo models with screw overlays drawn by one scene callback.

The overlays enter the picture through a single callback ``(model, data, scene) -> None``
(:class:`ScrewOverlayCallback`) that appends ``mjvGeom`` shapes to the ``mjvScene`` after
``mjv_updateScene`` and before ``mjr_render``, so rendering never touches the screw math
(STYLE point 10). Rendering goes through ``mujoco.Renderer`` with an off-screen context (EGL, else
OSMesa: :mod:`storm_sim.render._gl`). The background is a light, camera-facing backdrop so that the dark
twist lines and the red wrench lines both read (the paper's figures are on white).
"""

from __future__ import annotations

from storm_sim.render._gl import select_backend

select_backend()  # MUJOCO_GL must be set before the first `import mujoco`.

import math  # noqa: E402
import warnings  # noqa: E402
from collections.abc import Callable, Sequence  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any, Literal  # noqa: E402

import mediapy  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402

from storm_sim.render._gl import RenderBackendError, backend_error, check_offscreen  # noqa: E402
from storm_sim.render._overlay import (  # noqa: E402
    OVERLAY_TYPES,
    Overlay,
    OverlayStyle,
    Primitives,
    build_primitives,
)
from storm_sim.render._overlay_geoms import geom_writer  # noqa: E402

SceneCallback = Callable[[Any, Any, Any], None]
"""``(model: MjModel, data: MjData, scene: MjvScene) -> None``: appends geoms to ``scene``."""

OverlaySource = Overlay | Sequence[Overlay] | Callable[[Any, Any], Overlay | Sequence[Overlay]]
"""Overlays to draw: a list of them, or a function ``(model, data) -> list`` evaluated every frame."""

CameraSpec = Any
"""``None`` (:func:`frame_camera`), a camera name or id of the model, or a ``mujoco.MjvCamera``."""

OnOverflow = Literal["raise", "truncate"]

#: Default background colour (RGB in [0, 1]).
WHITE: tuple[float, float, float] = (1.0, 1.0, 1.0)
DEFAULT_SIZE: tuple[int, int] = (640, 480)
_DECOR = int(mujoco.mjtCatBit.mjCAT_DECOR)


class SceneOverflowError(RuntimeError):
    """The overlays need more geoms than ``scene.maxgeom`` leaves free."""


@dataclass(frozen=True)
class RenderQuality:
    """Render settings of :class:`OverlayRenderer`.

    The defaults aim at >= 20 frames/s at 640x480 on CPU (Mesa llvmpipe): no shadows (the shadow
    map costs most of a frame there, and the paper's figures have none), no reflections.
    ``samples`` is the multisampling of the off-screen buffer (``model.vis.quality.offsamples``,
    MuJoCo's default 4); ``None`` keeps the model's value.
    """

    shadows: bool = False
    reflections: bool = False
    samples: int | None = None

    def __post_init__(self) -> None:
        for name in ("shadows", "reflections"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"quality.{name}: must be True or False, got {getattr(self, name)!r}")
        if self.samples is not None and (not isinstance(self.samples, int) or isinstance(self.samples, bool)
                                         or not 0 <= self.samples <= 16):
            raise ValueError(f"quality.samples: must be None or an integer in [0, 16], got {self.samples!r}")


# ---- writing shapes into a scene ----------------------------------------------------------------
def single_pass_alpha(rgba: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
    """Alphas to write so that shapes come out with the requested opacity ``rgba[:, 3]``.

    ``mjr_render`` draws every transparent geom twice (once for back faces, once for front
    faces). A line or a triangle has no back faces to cull, so it is blended twice, giving an
    opacity ``1 - (1 - a)²``; writing ``a' = 1 - sqrt(1 - a)`` restores ``a``
    (tests/test_render.py measures it). There is no single-pass route: ``mjr_render`` re-derives
    ``transparent`` from ``rgba[3] < 0.995`` at every frame and blends only in the transparent pass.
    """
    out = np.array(rgba, dtype=np.float32)
    alpha = out[:, 3]  # an opaque 1 stays exactly 1 (1 - sqrt(0)): no mask needed
    np.subtract(1.0, alpha, out=alpha)
    np.sqrt(alpha, out=alpha)
    np.subtract(1.0, alpha, out=alpha)
    return out


def write_primitives(
    scene: Any, primitives: Primitives, style: OverlayStyle, on_overflow: OnOverflow = "raise",
    *, bulk: bool = True,
) -> int:
    """Append ``primitives`` to ``scene`` (an ``mjvScene``); return how many were written.

    When they do not fit in ``scene.maxgeom``: ``on_overflow="raise"`` raises
    :class:`SceneOverflowError` and writes nothing; ``"truncate"`` writes what fits and warns.
    Each geom ends up as ``mujoco.mjv_initGeom`` makes it, decor category, no shadow, the style's
    emission and specular, ``segid`` its index. ``bulk``: write all of them with a few array
    assignments into the scene's geom buffer (:mod:`storm_sim.render._overlay_geoms`) when this MuJoCo
    build's layout checks out; otherwise, or with ``bulk=False``, one ``mjv_initGeom`` per geom.
    """
    start = int(scene.ngeom)
    free = int(scene.maxgeom) - start
    n = primitives.count
    if n > free:
        message = (
            f"scene.maxgeom: the overlays need {n} geoms but only {free} of {scene.maxgeom} are free "
            f"({start} used by the model); render with a larger max_geom"
        )
        if on_overflow == "raise":
            raise SceneOverflowError(message + " or on_overflow='truncate'")
        if on_overflow != "truncate":
            raise ValueError(f"on_overflow: must be 'raise' or 'truncate', got {on_overflow!r}")
        warnings.warn(message + f"; drew the first {free}, dropped {n - free}", RuntimeWarning, stacklevel=3)
        n = free
    rgba = single_pass_alpha(primitives.rgba[:n])
    emission, specular = float(style.emission), float(style.specular)
    writer = geom_writer() if bulk else None
    if writer is not None and writer.write(
        scene, start, primitives.types[:n], primitives.sizes[:n], primitives.positions[:n],
        primitives.mats[:n], rgba, rgba[:, 3] < 1.0, category=_DECOR, castshadow=0, emission=emission,
        specular=specular,
    ):
        scene.ngeom = start + n
        return n
    transparent = (rgba[:, 3] < 1.0).tolist()
    init = mujoco.mjv_initGeom
    # One pass over the geoms; iterating the arrays yields their rows without per-row indexing.
    for segid, g, kind, size, pos, mat, colour, see_through in zip(
        range(start, start + n), scene.geoms[start:start + n], primitives.types.tolist(), primitives.sizes,
        primitives.positions, primitives.mats, rgba, transparent, strict=False,  # arrays may run past n
    ):
        init(g, kind, size, pos, mat, colour)
        g.category = _DECOR
        g.castshadow = 0
        g.emission = emission
        g.specular = specular
        g.transparent = see_through
        g.segid = segid
    scene.ngeom = start + n
    return n


class ScrewOverlayCallback:
    """The scene callback ``(model, data, scene) -> None`` that draws screw overlays.

    ``overlays``: a list of :class:`~storm_sim.ScrewOverlay`, :class:`~storm_sim.PlaneOverlay`,
    :class:`~storm_sim.PencilOverlay`, or a function ``(model, data) -> list`` called at every frame
    (to recompute the screws from the simulated state). ``scale`` (metres) sets the glyph sizes;
    default ``model.stat.extent``. ``pixel_scale`` multiplies the line widths (:class:`OverlayRenderer`
    sets it to image height / 480). Flat shapes are lit on the side facing the scene's camera.
    After each call ``last_drawn`` and ``last_dropped`` tell how many shapes were written and how
    many did not fit (``on_overflow="truncate"``).
    """

    def __init__(
        self,
        overlays: OverlaySource,
        *,
        style: OverlayStyle | None = None,
        scale: float | None = None,
        on_overflow: OnOverflow = "raise",
        pixel_scale: float = 1.0,
    ) -> None:
        if on_overflow not in ("raise", "truncate"):
            raise ValueError(f"on_overflow: must be 'raise' or 'truncate', got {on_overflow!r}")
        if scale is not None and not (math.isfinite(float(scale)) and float(scale) > 0.0):
            raise ValueError(f"scale: must be a positive length in metres, got {scale!r}")
        if not callable(overlays) and not isinstance(overlays, OVERLAY_TYPES):
            overlays = list(overlays)  # Check the items now, not at the first frame.
            for i, item in enumerate(overlays):
                if not isinstance(item, OVERLAY_TYPES):
                    raise ValueError(f"overlays[{i}]: expected ScrewOverlay, PlaneOverlay or PencilOverlay, "
                                     f"got {type(item).__name__}")
        self.overlays = overlays
        self.style = style or OverlayStyle()
        self.scale = None if scale is None else float(scale)
        self.on_overflow: OnOverflow = on_overflow
        self.pixel_scale = float(pixel_scale)
        self._cache: tuple[tuple[float, tuple[float, ...], float], Primitives] | None = None
        self.last_drawn = 0
        self.last_dropped = 0

    def primitives(self, model: Any, data: Any, eye: npt.ArrayLike | None = None) -> Primitives:
        """The shapes this callback draws for the state in ``data``, flat ones turned to ``eye``.

        A fixed list of overlays is built once per scale, centre and pixel scale and then reused;
        a function of ``(model, data)`` is evaluated and built at every call.
        """
        scale = self.scale if self.scale is not None else float(model.stat.extent)
        centre = np.array(model.stat.center, dtype=float)
        if callable(self.overlays):  # built and turned to the eye in one pass
            return build_primitives(self.overlays(model, data), self.style, scale, centre, self.pixel_scale,
                                    eye)
        key = (scale, tuple(centre.tolist()), self.pixel_scale)
        if self._cache is None or self._cache[0] != key:
            built = build_primitives(self.overlays, self.style, scale, centre, self.pixel_scale)
            self._cache = (key, built)
        return self._cache[1].facing(eye)

    def __call__(self, model: Any, data: Any, scene: Any) -> None:
        eye = (np.array(scene.camera[0].pos, dtype=float) + np.array(scene.camera[1].pos, dtype=float)) / 2.0
        prims = self.primitives(model, data, eye)
        self.last_drawn = write_primitives(scene, prims, self.style, self.on_overflow)
        self.last_dropped = prims.count - self.last_drawn


def screw_overlay_callback(
    overlays: OverlaySource,
    *,
    style: OverlayStyle | None = None,
    scale: float | None = None,
    on_overflow: OnOverflow = "raise",
    pixel_scale: float = 1.0,
) -> ScrewOverlayCallback:
    """The scene callback ``(model, data, scene) -> None`` drawing ``overlays``.

    See :class:`ScrewOverlayCallback`.
    """
    return ScrewOverlayCallback(overlays, style=style, scale=scale, on_overflow=on_overflow,
                                pixel_scale=pixel_scale)


def add_backdrop(scene: Any, rgb: npt.ArrayLike, aspect: float) -> None:
    """Append an emissive, camera-facing square near the far plane so the background is ``rgb``.

    MuJoCo clears to black when the model has no skybox; this backdrop covers the view frustum
    at 90% of the far distance (``aspect`` = width / height), casts no shadow and is lit to full
    brightness by its emission.
    """
    if scene.ngeom >= scene.maxgeom:
        raise SceneOverflowError(f"scene.maxgeom: no room for the backdrop ({scene.maxgeom} geoms used)")
    cam = scene.camera[0]
    forward = np.array(cam.forward, dtype=float)
    up = np.array(cam.up, dtype=float)
    right = np.cross(forward, up)
    depth = 0.9 * float(cam.frustum_far)
    half_near = max(abs(float(cam.frustum_top)), abs(float(cam.frustum_bottom)))
    half_h = 1.5 * (half_near if cam.orthographic else half_near * depth / float(cam.frustum_near))
    half_w = half_h * max(aspect, 1.0 / aspect)
    half_h = max(half_h, half_w)
    rot = np.stack([right, up, -forward], axis=-1)
    colour = np.ones(4, np.float32)
    colour[:3] = np.asarray(rgb, dtype=np.float32)
    g = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(g, int(mujoco.mjtGeom.mjGEOM_BOX), np.array([half_w, half_h, 1e-3 * depth]),
                        np.array(cam.pos, dtype=float) + depth * forward, rot.ravel(), colour)
    g.category = _DECOR
    g.castshadow = 0
    g.emission = 1.0
    g.specular = 0.0
    g.segid = -1
    scene.ngeom += 1


# ---- cameras ------------------------------------------------------------------------------------
def frame_camera(
    model: Any,
    *,
    azimuth: float = 135.0,
    elevation: float = -25.0,
    distance: float = 1.6,
    lookat: npt.ArrayLike | None = None,
) -> Any:
    """A free ``mujoco.MjvCamera`` looking at ``model.stat.center`` (or ``lookat``) from
    ``distance × model.stat.extent``, at ``azimuth`` and ``elevation`` degrees: frames the whole model."""
    cam = mujoco.MjvCamera()
    mujoco.mjv_defaultFreeCamera(model, cam)
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = np.array(model.stat.center) if lookat is None else np.asarray(lookat, dtype=float)
    cam.distance = float(distance) * float(model.stat.extent)
    cam.azimuth = float(azimuth)
    cam.elevation = float(elevation)
    return cam


def resolve_camera(model: Any, camera: CameraSpec) -> Any:
    """The camera to render from: ``None`` → :func:`frame_camera`; a name or id → that model
    camera (ValueError naming it if absent); a ``mujoco.MjvCamera`` as given."""
    if camera is None:
        return frame_camera(model)
    if isinstance(camera, mujoco.MjvCamera):
        return camera
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, i) or str(i) for i in range(model.ncam)]
    listed = ", ".join(names) if names else "none"
    if isinstance(camera, str):
        cid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if cid < 0:
            raise ValueError(f"camera: no camera named {camera!r} in the model (cameras: {listed})")
        return int(cid)
    if isinstance(camera, (int, np.integer)) and not isinstance(camera, bool):
        if not -1 <= int(camera) < model.ncam:
            raise ValueError(f"camera: id {camera} out of range (model has {model.ncam} cameras: {listed})")
        return int(camera)
    raise ValueError(f"camera: expected None, a camera name, an id or a mujoco.MjvCamera, got {camera!r}")


def check_size(size: object) -> tuple[int, int]:
    """``(width, height)`` in pixels, both positive integers."""
    try:
        items = list(size)  # type: ignore[call-overload]
    except TypeError:
        items = []
    if len(items) != 2:
        raise ValueError(f"size: expected (width, height), got {size!r}")
    if not all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) and v > 0 for v in items):
        raise ValueError(f"size: width and height must be positive integers, got {size!r}")
    return int(items[0]), int(items[1])


# ---- renderer -----------------------------------------------------------------------------------
class OverlayRenderer:
    """An off-screen ``mujoco.Renderer`` that draws screw overlays on a light background.

    ``size = (width, height)``; the model's off-screen buffer (``model.vis.global_.offwidth`` /
    ``offheight``) is enlarged if it is smaller. ``background`` is an RGB colour in [0, 1], or
    ``None`` for MuJoCo's own background (skybox or black); ``quality`` see :class:`RenderQuality`
    (``samples`` is written into the model). Use as a context manager, or call
    :meth:`close`. Raises :class:`~storm_sim.RenderBackendError` when no off-screen OpenGL context
    can be made, naming what to install.
    """

    def __init__(
        self,
        model: Any,
        size: tuple[int, int] = DEFAULT_SIZE,
        *,
        max_geom: int = 10000,
        background: npt.ArrayLike | None = WHITE,
        quality: RenderQuality | None = None,
    ) -> None:
        self.model = model
        self.quality = quality or RenderQuality()
        if not isinstance(self.quality, RenderQuality):
            raise ValueError(f"quality: expected a RenderQuality, got {quality!r}")
        self.width, self.height = check_size(size)
        if not isinstance(max_geom, (int, np.integer)) or max_geom < 1:
            raise ValueError(f"max_geom: must be a positive integer, got {max_geom!r}")
        if background is not None:
            bg = np.asarray(background, dtype=float)
            if bg.shape != (3,) or not np.all((bg >= 0.0) & (bg <= 1.0)):
                raise ValueError(f"background: must be 3 numbers in [0, 1] (RGB) or None, got {background!r}")
            self.background: npt.NDArray[np.float64] | None = bg
        else:
            self.background = None
        model.vis.global_.offwidth = max(int(model.vis.global_.offwidth), self.width)
        model.vis.global_.offheight = max(int(model.vis.global_.offheight), self.height)
        if self.quality.samples is not None:
            model.vis.quality.offsamples = self.quality.samples
        #: Line-width factor for overlay callbacks: image height / 480.
        self.pixel_scale = self.height / 480.0
        check_offscreen()
        try:
            self._renderer = mujoco.Renderer(model, self.height, self.width, max_geom=int(max_geom))
        except ValueError:
            raise
        except Exception as exc:  # The GL layer raises ImportError, AttributeError, RuntimeError, ...
            raise backend_error(exc) from exc

    @property
    def scene(self) -> Any:
        """The ``mjvScene`` of the last :meth:`render`."""
        return self._renderer.scene

    def render(
        self,
        data: Any,
        overlays: OverlaySource | None = None,
        *,
        camera: CameraSpec = None,
        scene_option: Any = None,
        scene_callback: SceneCallback | None = None,
        style: OverlayStyle | None = None,
        scale: float | None = None,
    ) -> npt.NDArray[np.uint8]:
        """The image ``(height, width, 3)`` uint8 of ``data`` (which must be forwarded: ``mj_forward``).

        ``overlays`` are drawn with :class:`ScrewOverlayCallback` (``style``, ``scale``);
        ``scene_callback`` is any further callback ``(model, data, scene) -> None``, run after it.
        """
        cam = resolve_camera(self.model, camera)
        self._renderer.update_scene(data, camera=cam, scene_option=scene_option)
        scene = self._renderer.scene
        scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = self.quality.shadows
        scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = self.quality.reflections
        if self.background is not None:
            add_backdrop(scene, self.background, self.width / self.height)
        if overlays is not None:
            ScrewOverlayCallback(overlays, style=style, scale=scale, pixel_scale=self.pixel_scale)(
                self.model, data, scene)
        if scene_callback is not None:
            scene_callback(self.model, data, scene)
        image: npt.NDArray[np.uint8] = self._renderer.render()
        return image

    def close(self) -> None:
        self._renderer.close()

    def __enter__(self) -> OverlayRenderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def render_still(
    model: Any,
    data: Any,
    overlays: OverlaySource | None = None,
    *,
    camera: CameraSpec = None,
    size: tuple[int, int] = DEFAULT_SIZE,
    style: OverlayStyle | None = None,
    scale: float | None = None,
    background: npt.ArrayLike | None = WHITE,
    quality: RenderQuality | None = None,
    scene_option: Any = None,
    scene_callback: SceneCallback | None = None,
    path: str | Path | None = None,
) -> npt.NDArray[np.uint8]:
    """Render one image ``(height, width, 3)`` uint8 of ``data`` with ``overlays``; write a PNG
    to ``path`` if given. ``data`` must be forwarded (``mj_forward``) for its current state."""
    with OverlayRenderer(model, size, background=background, quality=quality) as renderer:
        image = renderer.render(data, overlays, camera=camera, scene_option=scene_option,
                                scene_callback=scene_callback, style=style, scale=scale)
    if path is not None:
        write_png(path, image)
    return image


def write_png(path: str | Path, image: npt.ArrayLike) -> Path:
    """Write an ``(H, W, 3)`` uint8 image as PNG (``mediapy.write_image``); return the path."""
    arr = np.asarray(image)
    if arr.ndim != 3 or arr.shape[2] not in (3, 4) or arr.dtype != np.uint8:
        raise ValueError(f"image: expected an (H, W, 3) uint8 array, got shape {arr.shape} dtype {arr.dtype}")
    out = check_output_path(path, ".png", "a .png file")
    mediapy.write_image(out, arr)
    return out


def check_output_path(path: str | Path, suffix: str, kind: str) -> Path:
    """``path`` as a file to write: ``suffix`` (".png", ".mp4"; ``kind`` names it in the message, "a .png
    file") and an existing folder, else ValueError / FileNotFoundError naming the argument."""
    out = Path(path)
    if out.suffix.lower() != suffix:
        raise ValueError(f"path: {str(out)!r} is not {kind}")
    if not out.parent.is_dir():
        raise FileNotFoundError(f"path: folder {str(out.parent)!r} does not exist")
    return out


__all__ = [
    "CameraSpec", "OnOverflow", "OverlayRenderer", "RenderQuality", "OverlaySource", "RenderBackendError",
    "SceneCallback",
    "SceneOverflowError", "ScrewOverlayCallback", "WHITE", "add_backdrop", "check_size", "frame_camera",
    "render_still", "resolve_camera", "screw_overlay_callback", "write_png", "write_primitives",
]
