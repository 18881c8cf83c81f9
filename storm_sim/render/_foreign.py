"""Renders of robot files nobody here wrote: MJCF and URDF drawn with their own geoms and meshes.

:func:`render_robot_file` compiles the file with MuJoCo itself (an MJCF file as it is; a URDF through
``mujoco.MjSpec`` with its ``<visual>`` geoms kept, mesh names resolved as the URDF importer of
``storm_core`` resolves them, and a small inertia given to massless links so that the model compiles), puts
it at its first keyframe (else ``qpos0``), fits the camera to its visible geoms and draws on it the screw
systems of the analysis there: the URDF's mechanism as ``storm_core`` imports it, an MJCF model's as
:func:`storm_sim.model.mechanism_from_mujoco` reads it (for a tree, the chain to its deepest body). Both live
in the world frame of that state, so the overlays sit on the robot. A model whose mechanism cannot be read is
drawn without overlays, and the caller is told why.
"""

from __future__ import annotations

from storm_sim.render._gl import select_backend

select_backend()  # MUJOCO_GL must be set before the first `import mujoco`.

import math  # noqa: E402
import os  # noqa: E402
from collections.abc import Iterable  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402

from storm_core import Analysis, Mechanism, analyze  # noqa: E402
from storm_core.io import file_kind  # noqa: E402
from storm_sim.render._framing import box_of, fit_camera, geom_points, primitive_points  # noqa: E402
from storm_sim.render._legend import TABLE_I, draw_legend, legend_entries, legend_fraction  # noqa: E402
from storm_sim.render._overlay import OverlayStyle, build_primitives  # noqa: E402
from storm_sim.render._render import OverlayRenderer, check_size, frame_camera, resolve_camera, write_png  # noqa: E402
from storm_sim.render._scenes import VIEW_PAD, SceneVideo, analysis_overlays  # noqa: E402

FloatArray = npt.NDArray[np.float64]

#: Mass (kg) and principal inertia (kg m²) given to a URDF link without an ``<inertial>``.
MASSLESS_LINK = (1e-3, 1e-6)


@dataclass(frozen=True)
class RobotRender:
    """What :func:`render_robot_file` drew: the image, the analysis of the drawn state (``None`` when the
    mechanism could not be read: ``note`` says why), the number of geoms drawn."""

    image: npt.NDArray[np.uint8]
    analysis: Analysis | None
    note: str
    geoms: int


class NoGeometryError(ValueError):
    """The model has no visible geom (a URDF of bare links and joints)."""


class CompileError(ValueError):
    """MuJoCo cannot compile the file (the message names it and gives the compiler's first line)."""


def compile_urdf(path: str | Path, *, package_paths: Iterable[str | os.PathLike[str]] = (),
                 allow_outside: bool = False) -> Any:
    """The MuJoCo model of a URDF file with its visual geoms (see the module docstring); mesh files are
    found as ``storm_core`` finds them (:class:`storm_core.io._visuals.MeshSearch`: ``package_paths``, and
    nothing outside the model's package or folder unless ``allow_outside``)."""
    from storm_core.io import MeshSearch

    p = Path(path)
    search = MeshSearch.for_file(p, package_paths, allow_outside)
    text = p.read_text(encoding="utf-8")
    # MuJoCo's URDF reader keeps the <visual> geoms only when told so before parsing
    head = text.find(">", text.find("<robot"))
    extension = '<mujoco><compiler discardvisual="false" strippath="false" fusestatic="false"/></mujoco>'
    spec = mujoco.MjSpec.from_string(text[:head + 1] + extension + text[head + 1:])
    for mesh in spec.meshes:
        mesh.file = str(search.resolve(str(mesh.file)))
    mass, inertia = MASSLESS_LINK
    for body in spec.bodies[1:]:
        if not body.explicitinertial and body.mass <= 0.0:
            body.mass, body.inertia, body.explicitinertial = mass, [inertia] * 3, True
    return spec.compile()


def load_robot_model(path: str | Path, *, package_paths: Iterable[str | os.PathLike[str]] = (),
                     allow_outside: bool = False) -> tuple[Any, str]:
    """``(model, kind)``: the MuJoCo model of an MJCF (``kind`` "mjcf") or URDF ("urdf") file; a
    ``ValueError`` naming the file for anything else or when MuJoCo cannot compile it."""
    from storm_core.io import MeshError

    p = Path(path)
    kind = file_kind(p)
    if kind == "mjcf":  # its own one-line errors: a refused file, or MuJoCo's first message
        from storm_sim.model._mjcf_file import compile_mjcf

        return compile_mjcf(p, package_paths=package_paths, allow_outside=allow_outside), "mjcf"
    try:
        if kind == "urdf":
            return compile_urdf(p, package_paths=package_paths, allow_outside=allow_outside), "urdf"
    except MeshError as exc:
        raise ValueError(f"{p}: mesh {exc}") from None
    except ValueError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise CompileError(f"{p}: MuJoCo cannot compile the model: {first}") from None
    what = {"sdf": "an SDF file (<sdf>)", "xml": "a mechanism XML file (<mechanism>)"}[kind]
    raise ValueError(f"{p}: {what}, not an MJCF (<mujoco>) or URDF (<robot>) file")


def _deepest_body(model: Any) -> str | None:
    """The body with the most joints between it and the world (a tree's longest chain ends there)."""
    best, depth_best = None, 0
    for b in range(1, model.nbody):
        depth, k = 0, b
        while k > 0:
            depth += int(model.body_jntnum[k])
            k = int(model.body_parentid[k])
        if depth > depth_best:
            best, depth_best = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b), depth
    return best


def robot_mechanism(path: Path, kind: str, model: Any, data: Any) -> tuple[Mechanism | None, str]:
    """The mechanism to draw on the robot, or ``None`` and why not."""
    try:
        if kind == "urdf":
            from storm_core.io import load_urdf

            return load_urdf(path, check_meshes=False, allow_outside=True).mechanism, ""  # meshes not read
        from storm_sim.model._from_mujoco import mechanism_from_mujoco

        end = _default_tip(model, data)
        note = f"the chain to body {end!r} is analysed" if end is not None else ""
        return mechanism_from_mujoco(model, data, end_body=end), note
    except ValueError as exc:
        return None, f"no screw overlays: {str(exc).splitlines()[0]}"


def _default_tip(model: Any, data: Any) -> str | None:
    """``None`` when the model's mechanism reads without a tip (a chain, a parallel mechanism), else the
    deepest body (:func:`_deepest_body`: a tree's longest chain ends there)."""
    from storm_sim.model._from_mujoco import mechanism_from_mujoco

    try:
        mechanism_from_mujoco(model, data)
    except ValueError:
        end = _deepest_body(model)
        if end is None:
            raise
        return end
    return None


def render_robot_file(path: str | Path, out: str | Path | None = None, *, size: tuple[int, int] = (960, 720),
                      camera: Any = None, legend: bool = True, style: OverlayStyle | None = None,
                      package_paths: Iterable[str | os.PathLike[str]] = (), allow_outside: bool = False
                      ) -> RobotRender:
    """Render an MJCF or URDF file with its own geoms and meshes and its screw systems (see the module
    docstring), from ``camera``: ``None`` or ``(azimuth, elevation)`` degrees (default an oblique view; the
    distance fitted to the robot), ``(az, el, dist)`` (model extents) or a camera of the model (name or
    id); a PNG at ``out`` if given. ``package_paths``, ``allow_outside``: where a URDF's meshes may be read
    (:func:`compile_urdf`)."""
    p = Path(path)
    width, height = check_size(size)
    model, kind = load_robot_model(p, package_paths=package_paths, allow_outside=allow_outside)
    data, body, size_m = _at_start(p, model)
    mech, note = robot_mechanism(p, kind, model, data)
    analysis = None
    overlays: list[Any] = []
    if mech is not None:
        try:
            analysis = analyze(mech)
        except ValueError as exc:
            note = f"no screw overlays: {str(exc).splitlines()[0]}"
        else:
            overlays = analysis_overlays(analysis, size_m, view=box_of(body, VIEW_PAD * size_m))
    st = style or OverlayStyle()
    entries = legend_entries(TABLE_I) if (legend and overlays) else []
    bottom = legend_fraction(height, entries, width) if entries else 0.0
    cam = _camera(model, camera, body, overlays, size_m, width / height, bottom, st)
    with OverlayRenderer(model, (width, height)) as renderer:
        image = renderer.render(data, overlays or None, camera=cam, style=st, scale=size_m)
    if entries:
        image = draw_legend(image, entries, panel=0.8)  # readable over a model's own dark sky or floor
    if out is not None:
        write_png(out, image)
    return RobotRender(image, analysis, note, int(model.ngeom))


def _at_start(p: Path, model: Any) -> tuple[Any, FloatArray, float]:
    """The state drawn first (the first keyframe, else ``qpos0``; a brighter headlight for a model without
    lights), the corners of its visible geoms (not the arena's) and the robot's size (m)."""
    if model.nlight == 0:  # a URDF has no lights: a brighter headlight, as a viewer would give
        model.vis.headlight.ambient[:] = 0.35
        model.vis.headlight.diffuse[:] = 0.65
    data = mujoco.MjData(model)
    if model.nkey:
        mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    body = geom_points(model, data, world=False)  # the robot, not its arena
    if body.shape[0] == 0:
        raise NoGeometryError(f"{p}: the model has no visible geom to draw")
    lo, hi = body.min(axis=0), body.max(axis=0)
    return data, body, max(float(np.linalg.norm(hi - lo)), 1e-6)


def _camera(model: Any, camera: Any, body: FloatArray, overlays: list[Any], size_m: float, aspect: float,
            bottom: float, style: OverlayStyle | None = None) -> Any:
    """The camera of :func:`render_robot_file`: ``None`` or ``(az, el)`` fitted to the robot and its
    overlays (above the legend's ``bottom`` fraction), ``(az, el, dist)``, or a camera of the model."""
    if camera is None or (isinstance(camera, tuple) and len(camera) == 2):
        az, el = camera if camera is not None else (135.0, -22.0)
        pts = [body]
        if overlays:
            lo, hi = body.min(axis=0), body.max(axis=0)
            pts.append(primitive_points(build_primitives(overlays, style or OverlayStyle(), size_m,
                                                         0.5 * (lo + hi))))
        return fit_camera(model, np.concatenate(pts), azimuth=az, elevation=el, aspect=aspect, bottom=bottom)
    if isinstance(camera, tuple):
        return frame_camera(model, azimuth=float(camera[0]), elevation=float(camera[1]),
                            distance=float(camera[2]))
    return resolve_camera(model, camera)


@dataclass
class _FrameOverlays:
    """The overlays of an MJCF model's state, recomputed at every frame (:func:`video_robot_file`): the
    mechanism read from a copy of the state (its loops closed there), analysed; a state that cannot be
    read keeps the previous overlays (``stale`` counts them)."""

    model: Any
    size_m: float
    view: Any
    tip: str | None
    base: str | None
    last: list[Any]
    stale: int = 0
    seconds: float = 0.0
    dof: list[int] | None = None

    def __call__(self, model: Any, data: Any) -> list[Any]:
        import time

        from storm_sim.model._from_mujoco import mechanism_from_mujoco

        t0 = time.perf_counter()
        state = mujoco.MjData(model)
        state.qpos[:] = data.qpos
        try:
            mech = mechanism_from_mujoco(model, state, end_body=self.tip, base_body=self.base, close=True)
            analysis = analyze(mech)
        except ValueError:
            self.stale += 1
            if self.dof is not None:
                self.dof.append(-1)
        else:
            self.last = analysis_overlays(analysis, self.size_m, view=self.view)
            if self.dof is not None:
                self.dof.append(analysis.dof)
        self.seconds += time.perf_counter() - t0
        return self.last


def video_robot_file(path: str | Path, out: str | Path, *, seconds: float = 3.0, fps: float = 20.0,
                     size: tuple[int, int] = (480, 360), camera: Any = None, seed: int = 0, hold: float = 0.5,
                     tip: str | None = None, base: str | None = None,
                     package_paths: Iterable[str | os.PathLike[str]] = (), allow_outside: bool = False,
                     progress: bool | None = None) -> SceneVideo:
    """An MP4 of an MJCF file simulated as written (its own bodies, geoms, meshes, actuators), from its
    first keyframe (else ``qpos0``) under random actuation in the actuators' ranges (set points drawn every
    ``hold`` s, ramped), with the screw systems of the chain to ``tip`` (from ``base``; default as
    :func:`robot_mechanism`) recomputed from the simulated state at every frame; the camera fitted to the
    robot at the start as :func:`render_robot_file` fits it (the same first frame)."""
    import time

    from storm_sim.model._mjcf import random_controls
    from storm_sim.render._video import check_video_target, render_video

    t_start = time.perf_counter()
    target, fps_value, width, height = check_video_target(out, fps, size)
    secs = float(seconds)
    if not (math.isfinite(secs) and secs > 0.0):
        raise ValueError(f"seconds: must be a positive number, got {seconds!r}")
    p = Path(path)
    model, kind = load_robot_model(p, package_paths=package_paths, allow_outside=allow_outside)
    if kind != "mjcf":
        raise ValueError(f"{p}: a URDF file; storm video draws it as its mechanism's model "
                         "(storm_sim.build_sim with its meshes)")
    data, body, size_m = _at_start(p, model)
    if tip is None and base is None:
        tip = _default_tip(model, data)
    frames = _FrameOverlays(model, size_m, box_of(body, VIEW_PAD * size_m), tip, base, [], dof=[])
    first = frames(model, data)
    entries = legend_entries(TABLE_I) if first else []
    cam = _camera(model, camera, body, first, size_m, width / height,
                  legend_fraction(height, entries, width) if entries else 0.0)
    n_frames = max(1, int(round(secs * fps_value)))
    dt = float(model.opt.timestep)
    steps = int(math.ceil(n_frames / fps_value / dt)) + 1
    ctrl = random_controls(model, steps, data.ctrl, seed=seed, hold=hold) if model.nu else None
    frames.stale, frames.seconds, frames.dof = 0, 0.0, []
    counter = [0]

    def advance(m: Any, d: Any, t: float) -> None:
        while d.time < t - 0.5 * dt and counter[0] < steps:
            if ctrl is not None:
                d.ctrl[:] = ctrl[counter[0]]
            mujoco.mj_step(m, d)
            counter[0] += 1
        mujoco.mj_forward(m, d)

    def finish(image: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]:
        return draw_legend(image, entries, panel=0.8) if entries else image

    render_video(model, data, target, frames, seconds=n_frames / fps_value, fps=fps_value,
                 size=(width, height), camera=cam, step=advance, scale=size_m, progress=progress,
                 finish=finish)
    return SceneVideo(target, n_frames, fps_value, (width, height), frames.stale, frames.seconds,
                      time.perf_counter() - t_start, tuple(frames.dof or ()))


def render_file(path: str | Path, out: str | Path, *, size: tuple[int, int] = (960, 720), camera: Any = None,
                space: str = "spatial", package_paths: Iterable[str | os.PathLike[str]] = (),
                allow_outside: bool = False) -> str:
    """Render any robot or mechanism file for ``storm render``: MJCF and URDF with their own geoms and meshes
    (:func:`render_robot_file`; a URDF without any geometry, or one MuJoCo cannot compile, as the model
    :func:`storm_sim.build_sim` makes of its mechanism, with its meshes), SDF and the mechanism XML through
    :func:`storm_sim.build_sim` with the file's meshes (found as ``package_paths`` and ``allow_outside``
    say). Returns a note for the user ("" if none)."""
    from storm_core import load as load_core
    from storm_sim.model._mjcf import build_sim
    from storm_sim.render._scenes import render_mechanism

    p = Path(path)
    kind = file_kind(p)
    paths = tuple(package_paths)
    if kind == "mjcf":
        return render_robot_file(p, out, size=size, camera=camera, package_paths=paths,
                                 allow_outside=allow_outside).note
    note = ""
    visuals = None
    if kind == "urdf":
        try:
            return render_robot_file(p, out, size=size, camera=camera, package_paths=paths,
                                     allow_outside=allow_outside).note
        except (NoGeometryError, CompileError) as exc:  # drawn as the mechanism's own model instead
            note = f"drawn as its joints and links ({str(exc).split(': ', 1)[-1]})"
        from storm_core.io import load_urdf

        imported = load_urdf(p, package_paths=paths, allow_outside=allow_outside)
        mech, visuals = imported.mechanism, imported.visuals
    elif kind == "sdf":
        from storm_core.io import load_sdf

        imported = load_sdf(p, package_paths=paths, allow_outside=allow_outside)
        mech, visuals = imported.mechanism, imported.visuals
    else:
        mech = load_core(str(p), package_paths=paths, allow_outside=allow_outside)
    render_mechanism(build_sim(mech, visuals=visuals or None), out, size=size, camera=camera, space=space)
    return note


__all__ = ["MASSLESS_LINK", "CompileError", "NoGeometryError", "RobotRender", "compile_urdf",
           "load_robot_model", "render_file", "render_robot_file", "video_robot_file"]
