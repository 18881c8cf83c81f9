"""The demo job (``storm demo``): analyse, validate and render the paper's headline mechanisms.

For each of the headline mechanisms (:data:`HEADLINE`: the four-bar of Fig. 4, the threefold deployable
four-bar of Figs. 5-6, the Exechon hybrid of Figs. 7-8, the cable chains of Fig. 9) the job writes

- the analysis at the assembled configuration (:func:`storm_core.analyze`): DOF, motion type, CGK,
  constraint orders and every screw described, as a table in the page and as ``reports/<name>.txt``;
- a still image with the leg constraint wrenches (red), the platform twists (black) and the joint
  planes (:func:`storm_sim.render._scenes.render_mechanism`);
- a video: the four-bar driven through a full crank turn with its instantaneous rotation axis and
  the trail it leaves (the fixed centrode); the deployable four-bar deploying (``Mechanism.follow``),
  or — when the loops cannot follow a finite motion — its instantaneous motion at small amplitude,
  said so on the page; the Exechon and the cable chains simulated under random actuation with the
  overlays recomputed from the simulated state at every frame (cables coloured by tension);
- the validation against MuJoCo (:func:`storm_sim.validation._validation.validate`: checks and per-window
  residuals plotted with matplotlib as SVG, :mod:`storm_sim.render._plots`); if that module cannot be used,
  the figures computed here from a simulated run (loop-closure gaps, residual of the simulated platform
  twist outside the predicted freedom system), and the page says so;

then a still of every other library model, and ``index.html`` linking everything (paths relative to
the folder). ``quick`` makes everything smaller and shorter (for tests).
"""

from __future__ import annotations

from storm_sim.render._gl import select_backend

select_backend()  # MUJOCO_GL must be set before the first `import mujoco`.

import json  # noqa: E402
import math  # noqa: E402
import re  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable, Sequence  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any, TextIO  # noqa: E402

import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402

from storm_core import Mechanism, analyze, library_names  # noqa: E402
from storm_core.io import system_type_lines  # noqa: E402
from storm_core.library import DEPLOY_DEPLOYED, DEPLOY_FOLDED, LIBRARY  # noqa: E402
from storm_sim.app._demo_page import DemoSettings, ModelResult, _page, _space  # noqa: E402
from storm_sim.model._mjcf import SimMechanism, build_sim  # noqa: E402
from storm_sim.render._plots import (  # noqa: E402
    Plot,
    Series,
    is_identically_zero,
    rollout_plots,
    validation_plots,
    write_plot,
)
from storm_sim.render._scenes import (  # noqa: E402
    GhostStates,
    SceneOptions,
    SceneVideo,
    render_mechanism,
    replay_video,
    simulate_video,
)

FloatArray = npt.NDArray[np.float64]

#: The paper's headline mechanisms, in the order of its case studies.
HEADLINE: tuple[str, ...] = ("four-bar", "deployable-four-bar", "exechon", "cable-2r", "cable-3r")


#: ``--quick``: small images, one-second videos at 10 fps, short validation runs.
QUICK = DemoSettings(size=(240, 180), still_size=(320, 240), seconds=1.0, fps=10.0, validate_seconds=0.5,
                     seeds=(0,), gallery=True)

#: Views of the headline stills and videos that read better than the default one: ``(azimuth, elevation)``
#: (the distance fitted) and what to draw.
VIEWS: dict[str, tuple[tuple[float, float] | None, SceneOptions]] = {
    "deployable-four-bar": ((100.0, -35.0), SceneOptions(planes=False)),
}


# ---- results ----------------------------------------------------------------------------------
@dataclass
class DemoResult:
    """What :func:`run_demo` wrote: the folder, the page, every file written, the per-model results,
    the gallery stills (name -> file) and the timings (s)."""

    out: Path
    index: Path
    files: list[Path]
    models: list[ModelResult]
    gallery: dict[str, str]
    timings: dict[str, float]
    validation_module: bool


def _validation_module() -> Callable[..., Any] | None:
    """``(validate, Excitation)`` of the validation module, or ``None`` when it cannot be imported."""
    try:
        from storm_sim.validation._motion import Excitation
        from storm_sim.validation._validation import validate
    except Exception:  # noqa: BLE001 — any failure means: not usable, fall back
        return None

    def run(sim: SimMechanism, seconds: float, seeds: Sequence[int], name: str) -> Any:
        return validate(sim, Excitation(seconds=seconds, seeds=tuple(seeds)), name=name)

    return run


# ---- the job ----------------------------------------------------------------------------------
class _Log:
    def __init__(self, stream: TextIO | None) -> None:
        self.stream = stream

    def __call__(self, text: str) -> None:
        if self.stream is not None:
            print(f"[demo] {text}", file=self.stream, flush=True)


def _deployment(mech: Mechanism, n_frames: int) -> tuple[FloatArray, str]:
    """Configurations of the deployment video, ``Mechanism.follow`` from the assembled (folded) state to the
    deployed crank angle (the library model deploys: tests/test_validation.py), and a note."""
    # the library model's reference is the folded state; a crank turn q lowers the elevation by q
    travel = DEPLOY_FOLDED - DEPLOY_DEPLOYED
    qs = mech.follow(np.linspace(0.0, travel, n_frames)[:, None] * np.ones(mech.actuated_indices.size))
    return qs, (f"The loops close along the whole deployment (Mechanism.follow): crank 1 turns from "
                f"{math.degrees(DEPLOY_FOLDED):.0f}° (folded) to {math.degrees(DEPLOY_DEPLOYED):.0f}° "
                "(deployed) and the bar translates (1T).")


def _model_result(name: str, out: Path, settings: DemoSettings, log: _Log,
                  validator: Callable[..., Any] | None) -> ModelResult:
    t0 = time.perf_counter()
    mech = LIBRARY.build(name)
    space = _space(name)
    analysis = analyze(mech, space=space)  # type: ignore[arg-type]
    res = ModelResult(name, analysis)
    report = "\n".join([analysis.report(), *system_type_lines(analysis)])
    (out / "reports" / f"{name}.txt").write_text(report + "\n", encoding="utf-8")
    res.report = f"reports/{name}.txt"
    sim = build_sim(mech)
    res.timings["analyse + build"] = time.perf_counter() - t0

    t = time.perf_counter()
    camera, options = VIEWS.get(name, (None, SceneOptions()))
    render_mechanism(sim, out / "images" / f"{name}.png", size=settings.still_size, space=space,
                     camera=camera, options=options)
    res.image = f"images/{name}.png"
    res.timings["still"] = time.perf_counter() - t
    log(f"{name}: analysed (DOF {analysis.dof}, {analysis.motion_type}), still written")

    t = time.perf_counter()
    video = _model_video(res, sim, out, settings, space, camera, options)
    if video.stale:
        res.notes.append(f"{video.stale} of {video.frames} video frames had a state whose loops could not be "
                         "closed; the previous overlays were drawn on them.")
    res.video = f"videos/{name}.mp4"
    res.timings["video"] = time.perf_counter() - t
    log(f"{name}: video written ({video.frames} frames, {video.seconds:.1f} s)")

    t = time.perf_counter()
    _model_validation(res, sim, out, settings, validator)
    res.timings["validation"] = time.perf_counter() - t
    log(f"{name}: validation ({res.validation_source}) in {res.timings['validation']:.1f} s")
    return res


def _model_video(res: ModelResult, sim: SimMechanism, out: Path, settings: DemoSettings, space: str,
                 camera: tuple[float, float] | None, options: SceneOptions) -> SceneVideo:
    """The video of one headline mechanism (and, for the deployable four-bar, the motion-pattern still)."""
    path = out / "videos" / f"{res.name}.mp4"
    n_frames = max(2, int(round(settings.seconds * settings.fps)))
    if res.name == "four-bar":
        return _crank_video(res, sim, path, n_frames, settings, space, camera)
    if res.name == "deployable-four-bar":
        return _deployment_video(res, sim, out, n_frames, settings, space, camera, options)
    return _simulated_video(res, sim, path, settings, space, camera, options)


def _crank_video(res: ModelResult, sim: SimMechanism, path: Path, n_frames: int, settings: DemoSettings,
                 space: str, camera: tuple[float, float] | None) -> SceneVideo:
    """The four-bar's crank driven through a full turn, with the trail of its instantaneous axis."""
    qs = sim.mechanism.follow(np.linspace(0.0, 2.0 * math.pi, n_frames)[:, None])
    res.video_caption = ("The crank driven through a full turn (Mechanism.follow); at every frame the "
                         "mechanism coordinates are read back from the MuJoCo state and analysed: the "
                         "platform twist (black) is the rotation about the instantaneous centre, the "
                         "intersection of the two leg constraint forces along the crank and the rocker; "
                         "the grey trail is the path of that axis (the fixed centrode).")
    return replay_video(sim, path, qs, fps=settings.fps, size=settings.size, space=space, camera=camera,
                        options=SceneOptions(trail=n_frames))


def _deployment_video(res: ModelResult, sim: SimMechanism, out: Path, n_frames: int, settings: DemoSettings,
                      space: str, camera: tuple[float, float] | None, options: SceneOptions) -> SceneVideo:
    """The deployable four-bar's deployment (Fig. 6), and the still of its motion pattern."""
    name, mech = res.name, sim.mechanism
    qs, note = _deployment(mech, n_frames)
    video = replay_video(sim, out / "videos" / f"{name}.mp4", qs, fps=settings.fps, size=settings.size,
                         space=space, camera=camera, options=options)
    res.video_caption = "Deployment (Fig. 6)."
    res.notes.append(note)
    crank = qs[:, mech.actuated_indices[0]]
    ends = [qs[int(np.argmin(crank))], qs[len(qs) // 2], qs[int(np.argmax(crank))]]
    ghosts = GhostStates(sim.model, [sim.qpos(q) for q in ends],
                         [(0.1, 0.1, 0.1, 0.55), (0.95, 0.8, 0.1, 0.55), (0.86, 0.1, 0.1, 0.55)])
    render_mechanism(sim, out / "images" / f"{name}-motion.png", size=settings.still_size, space=space,
                     camera=camera, options=SceneOptions(link_alpha=0.0, planes=options.planes),
                     extra=ghosts, frame=np.array(ends))
    res.extra_image = f"images/{name}-motion.png"
    res.extra_caption = ("Motion pattern after Fig. 6: fully folded (black), partially folded (yellow) "
                         "and fully deployed (red) states of the motion shown in the video, with the "
                         "screws at the assembled state.")
    return video


def _simulated_video(res: ModelResult, sim: SimMechanism, path: Path, settings: DemoSettings, space: str,
                     camera: tuple[float, float] | None, options: SceneOptions) -> SceneVideo:
    """A simulation under random actuation, the overlays analysed from the simulated state."""
    mech = sim.mechanism
    res.video_caption = (
        "MuJoCo simulation under random actuation (servo set points"
        + (", cable tensions" if mech.cables else "") + " drawn in the actuator ranges); at every frame "
        "the mechanism coordinates are read from the simulated state, the loops closed and the mechanism "
        "analysed, and the overlays drawn from that analysis"
        + ("; cables coloured blue (slack) to red (full tension) by the simulated tension."
           if mech.cables else "."))
    return simulate_video(sim, path, seconds=settings.seconds, fps=settings.fps, size=settings.size,
                          space=space, camera=camera, options=options)


def _model_validation(res: ModelResult, sim: SimMechanism, out: Path, settings: DemoSettings,
                      validator: Callable[..., Any] | None) -> None:
    """The validation of one headline mechanism: its checks, report, JSON and plots (identically zero
    figures listed in words instead)."""
    name = res.name
    plots = None if validator is None else _module_validation(res, sim, out, settings, validator)
    if plots is None:
        plots, figures = rollout_plots(sim, settings.validate_seconds, settings.seeds[0], name)
        res.validation_source = "demo rollout"
        res.validation_text = ("simulation against prediction, computed by the demo: largest twist residual "
                               f"{figures['max_residual']:.2e}, largest loop gap {figures['max_gap']:.2e}")
    for p in plots:
        if is_identically_zero(p):
            res.flat.append((p.title, _FLAT_REASON.get(p.name.rsplit("-", 1)[-1], "")))
            continue
        write_plot(p, out / "plots" / f"{p.name}.svg")
        res.plots.append((f"plots/{p.name}.svg", p.title, p.caption))


def _module_validation(res: ModelResult, sim: SimMechanism, out: Path, settings: DemoSettings,
                       validator: Callable[..., Any]) -> list[Plot] | None:
    """Run the validation module on one headline mechanism, write its report and JSON and return its
    plots; ``None`` (and a note) if it fails, for the demo's own figures instead."""
    name = res.name
    try:
        v = validator(sim, settings.validate_seconds, settings.seeds, name)
        res.validation_rows = [(c.name, bool(c.passed), _text(c.predicted), _text(c.observed),
                                _text(c.detail)) for c in v.checks]
        report = v.report()
        res.validation_text = report.splitlines()[0] if report else ""
        (out / "reports" / f"{name}-validation.txt").write_text(report + "\n", encoding="utf-8")
        res.validation_report = f"reports/{name}-validation.txt"
        (out / "reports" / f"{name}-validation.json").write_text(
            json.dumps(v.to_dict(), indent=1, default=_json_default) + "\n", encoding="utf-8")
        res.validation_json = f"reports/{name}-validation.json"
        res.validation_source = "storm_sim.validation._validation"
        plots: list[Plot] = validation_plots(v, name)
        return plots
    except Exception as err:  # noqa: BLE001 — report it, and compute the figures here instead
        res.notes.append(f"The validation module failed on this model ({type(err).__name__}: {err}); "
                         "the figures below are computed by the demo itself.")
        return None


#: Why a validation figure can be identically zero (by the plot name's last word).
_FLAT_REASON = {
    "gaps": "an open chain: the model has no loop-closing equality",
    "work": "no leg constraint wrench acts on the platform",
    "freedoms": "the simulated twist lies exactly in the predicted freedom system",
}


def _text(value: object) -> str:
    """A table cell: numbers and arrays as rounded text (never a NumPy repr such as ``array(...)``)."""
    if isinstance(value, str):
        return re.sub(r"(?:np\.float64|array)\(([^()]*)\)", r"\1", value)
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.3g}"
    if isinstance(value, np.ndarray):
        return ", ".join(f"{float(x):.3g}" for x in value.ravel())
    return str(value)


def _json_default(value: object) -> object:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.integer, np.floating, np.bool_)):
        return value.item()
    return str(value)


def run_demo(out: str | Path = "demo-output", *, quick: bool = False, settings: DemoSettings | None = None,
             names: Sequence[str] = HEADLINE, log: TextIO | None = None,
             use_validation: bool = True) -> DemoResult:
    """Write the demo into the folder ``out`` (created if needed; see the module docstring) and return what
    was written. ``quick``: the :data:`QUICK` settings; ``settings`` overrides both; ``names``: the headline
    mechanisms; ``log``: a stream for progress lines; ``use_validation=False`` computes the validation
    figures here even when :mod:`storm_sim.validation._validation` is importable."""
    t_start = time.perf_counter()
    cfg = settings or (QUICK if quick else DemoSettings())
    unknown = [n for n in names if n not in LIBRARY]
    if unknown:
        raise ValueError(f"names: unknown mechanism(s) {', '.join(unknown)} "
                         f"(known: {', '.join(library_names())})")
    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"out: {str(folder)!r} exists and is not a folder")
    for sub in ("images", "videos", "plots", "reports"):
        (folder / sub).mkdir(parents=True, exist_ok=True)
    say = _Log(log)
    validator = _validation_module() if use_validation else None
    say(f"writing into {folder} ({'quick' if quick else 'full'} settings; validation: "
        f"{'storm_sim.validation._validation' if validator else 'computed by the demo'})")
    models = [_model_result(n, folder, cfg, say, validator) for n in names]
    timings = {"headline mechanisms": time.perf_counter() - t_start}
    gallery: dict[str, str] = {}
    if cfg.gallery:
        t = time.perf_counter()
        gallery = _gallery(folder, cfg, names)
        timings["gallery stills"] = time.perf_counter() - t
        say(f"gallery: {len(gallery)} stills")
    timings["total"] = time.perf_counter() - t_start
    index = folder / "index.html"
    index.write_text(_page(models, gallery, cfg, timings, validator is not None, quick), encoding="utf-8")
    files = sorted(p for p in folder.rglob("*") if p.is_file())
    return DemoResult(folder, index, files, models, gallery, timings, validator is not None)


def _gallery(folder: Path, cfg: DemoSettings, names: Sequence[str]) -> dict[str, str]:
    """A still of every library model (the headline ones have theirs already): name -> file."""
    gallery: dict[str, str] = {}
    for name in library_names():
        file = f"images/{name}.png"
        if name not in names:
            render_mechanism(build_sim(LIBRARY.build(name)), folder / file, size=cfg.still_size,
                             space=_space(name))
        gallery[name] = file
    return gallery


__all__ = ["DemoResult", "DemoSettings", "HEADLINE", "ModelResult", "Plot", "QUICK", "Series", "VIEWS",
           "rollout_plots", "run_demo", "validation_plots"]

