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

import html  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import os  # noqa: E402
import platform  # noqa: E402
import re  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable, Sequence  # noqa: E402
from dataclasses import dataclass, field  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any, TextIO  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402

from storm_core import (  # noqa: E402
    DEPLOY_DEPLOYED,
    DEPLOY_FOLDED,
    LIBRARY,
    Analysis,
    Mechanism,
    analyze,
    cgk_count,
    library_names,
)
from storm_sim import __version__  # noqa: E402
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


@dataclass(frozen=True)
class DemoSettings:
    """Sizes and durations of the demo: stills of ``still_size (width, height)``, videos of ``size`` for
    ``seconds`` at ``fps``; validation runs of ``validate_seconds`` for each of ``seeds``; ``gallery``:
    stills of the other library models too."""

    size: tuple[int, int] = (640, 480)
    still_size: tuple[int, int] = (960, 720)
    seconds: float = 3.0
    fps: float = 20.0
    validate_seconds: float = 2.0
    seeds: tuple[int, ...] = (0, 1)
    gallery: bool = True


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
class ModelResult:
    """Everything the page shows about one headline mechanism."""

    name: str
    analysis: Analysis
    image: str = ""
    extra_image: str = ""
    extra_caption: str = ""
    video: str = ""
    video_caption: str = ""
    report: str = ""
    validation_rows: list[tuple[str, bool, str, str, str]] = field(default_factory=list)
    validation_text: str = ""
    validation_json: str = ""
    validation_source: str = ""
    plots: list[tuple[str, str, str]] = field(default_factory=list)  # (file, title, caption)
    flat: list[tuple[str, str]] = field(default_factory=list)  # identically zero figures: (title, why)
    validation_report: str = ""
    notes: list[str] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)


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


def _space(name: str) -> str:
    return LIBRARY[name].expected.space if name in LIBRARY else "spatial"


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
    report = analysis.report()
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
    name, mech = res.name, sim.mechanism
    path = out / "videos" / f"{name}.mp4"
    n_frames = max(2, int(round(settings.seconds * settings.fps)))
    if name == "four-bar":
        qs = mech.follow(np.linspace(0.0, 2.0 * math.pi, n_frames)[:, None])
        res.video_caption = ("The crank driven through a full turn (Mechanism.follow); at every frame the "
                             "mechanism coordinates are read back from the MuJoCo state and analysed: the "
                             "platform twist (black) is the rotation about the instantaneous centre, the "
                             "intersection of the two leg constraint forces along the crank and the rocker; "
                             "the grey trail is the path of that axis (the fixed centrode).")
        return replay_video(sim, path, qs, fps=settings.fps, size=settings.size, space=space, camera=camera,
                            options=SceneOptions(trail=n_frames))
    if name == "deployable-four-bar":
        qs, note = _deployment(mech, n_frames)
        video = replay_video(sim, path, qs, fps=settings.fps, size=settings.size, space=space, camera=camera,
                             options=options)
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
    plots: list[Plot] = []
    if validator is not None:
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
            plots = validation_plots(v, name)
        except Exception as err:  # noqa: BLE001 — report it, and compute the figures here instead
            res.notes.append(f"The validation module failed on this model ({type(err).__name__}: {err}); "
                             "the figures below are computed by the demo itself.")
            validator = None
    if validator is None:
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
        for name in library_names():
            file = f"images/{name}.png"
            if name not in names:
                render_mechanism(build_sim(LIBRARY.build(name)), folder / file, size=cfg.still_size,
                                 space=_space(name))
            gallery[name] = file
        timings["gallery stills"] = time.perf_counter() - t
        say(f"gallery: {len(gallery)} stills")
    timings["total"] = time.perf_counter() - t_start
    index = folder / "index.html"
    index.write_text(_page(models, gallery, cfg, timings, validator is not None, quick), encoding="utf-8")
    files = sorted(p for p in folder.rglob("*") if p.is_file())
    return DemoResult(folder, index, files, models, gallery, timings, validator is not None)


# ---- the page ---------------------------------------------------------------------------------
_CSS = """
body { font-family: sans-serif; margin: 2em auto; max-width: 1100px; color: #222; line-height: 1.4; }
table { border-collapse: collapse; margin: 0.5em 0 1em; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: left; vertical-align: top; font-size: 0.92em; }
th { background: #f3f3f3; }
.ok { color: #1e7e34; font-weight: bold; } .bad { color: #b00020; font-weight: bold; }
figure { display: inline-block; margin: 0 1em 1em 0; vertical-align: top; max-width: 480px; }
figure.still { max-width: 720px; } figure.still img, figure.still video { width: 720px; max-width: 100%; }
figure.plot { max-width: 560px; } figure.plot img { width: 540px; max-width: 100%; }
table.checks td { max-width: 22em; overflow-wrap: anywhere; }
figcaption { font-size: 0.85em; color: #444; }
.note { background: #fff6d5; border-left: 4px solid #e0b000; padding: 0.4em 0.8em; margin: 0.5em 0; }
.gallery figure { max-width: 250px; } .gallery img { width: 240px; }
pre { background: #f7f7f7; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
code { background: #f3f3f3; }
"""


def _mark(ok: bool) -> str:
    return '<span class="ok">yes</span>' if ok else '<span class="bad">no</span>'


def _expected_ok(name: str, a: Analysis) -> bool:
    if name not in LIBRARY:
        return True
    x = LIBRARY[name].expected
    cgk_ok = cgk_count(a.mechanism, "spatial") == x.cgk and (
        x.cgk_in_space is None or cgk_count(a.mechanism, x.space) == x.cgk_in_space)
    return (a.dof == x.dof and a.motion_type == x.motion_type and cgk_ok and a.mobility == x.mobility
            and tuple(len(leg.constraint_descriptions) for leg in a.legs) == tuple(x.leg_constraints)
            and a.redundant_constraints == x.redundant_constraints)


def _analysis_table(name: str, a: Analysis, time_text: str = "") -> str:
    e = html.escape
    x = LIBRARY[name].expected if name in LIBRARY else None
    def verdict(count: int) -> str:
        return "agrees" if count == a.mobility else f"disagrees with the mobility {a.mobility}"

    spatial = cgk_count(a.mechanism, "spatial")
    cgk_text = f"spatial {spatial} ({verdict(spatial)})"
    if a.space != "spatial":
        cgk_text += f"; {a.space} (λ = 3) {a.cgk} ({verdict(a.cgk)})"
    rows = [("topology", e(a.mechanism.topology)),
            ("DOF (platform)", f"{a.dof}" + (f" (literature {x.dof})" if x else "")),
            ("motion type", e(a.motion_type) + (f" (literature {e(x.motion_type)})" if x else "")),
            ("CGK count", cgk_text),
            ("mobility (joint space)", f"{a.mobility} (idle {a.idle_dof})"),
            ("leg constraint orders",
             ", ".join(f"{leg.name}: {len(leg.constraint_descriptions)}" for leg in a.legs)),
            ("platform constraints", f"{len(a.platform_constraint_descriptions)} "
                                     f"(redundant {a.redundant_constraints})")]
    if a.mechanism.carried:
        rows.append(("end effector", f"DOF {a.end_effector_dof} ({e(a.end_effector_motion_type)})"))
    rows.append(("matches the library's literature values", _mark(_expected_ok(name, a))))
    if time_text:
        rows.append(("time on this machine", e(time_text)))
    body = "".join(f"<tr><th>{k}</th><td>{v}</td></tr>" for k, v in rows)
    screws = ["<table><tr><th>system</th><th>screw</th></tr>"]
    for leg in a.legs:
        for d in leg.constraint_descriptions:
            screws.append(f"<tr><td>leg {e(leg.name)} constraint</td><td>{e(d.text)}</td></tr>")
        for d in leg.actuation_descriptions:
            screws.append(f"<tr><td>leg {e(leg.name)} actuation</td><td>{e(d.text)}</td></tr>")
    for d in a.platform_constraint_descriptions:
        screws.append(f"<tr><td>platform constraint</td><td>{e(d.text)}</td></tr>")
    for d in a.platform_twist_descriptions:
        screws.append(f"<tr><td>platform freedom</td><td>{e(d.text)}</td></tr>")
    screws.append("</table>")
    return f"<table>{body}</table>\n<details><summary>every wrench and twist described</summary>" + \
        "".join(screws) + "</details>"


def _section(r: ModelResult) -> str:
    e = html.escape
    entry = LIBRARY[r.name]
    time_text = ", ".join(f"{k} {v:.1f} s" for k, v in r.timings.items())
    parts = [f'<section id="{e(r.name)}"><h2>{e(r.name)}</h2>',
             f"<p>{e(entry.description)} <i>Source: {e(entry.source)}.</i> "
             f'Full report: <a href="{e(r.report)}">{e(r.report)}</a>.</p>',
             _analysis_table(r.name, r.analysis, time_text)]
    for note in r.notes:
        parts.append(f'<p class="note">{e(note)}</p>')
    parts.append(f'<figure class="still"><img src="{e(r.image)}" alt="{e(r.name)} with its screw systems">'
                 "<figcaption>Leg constraint wrenches (red), platform twists (black; a translucent helix: "
                 "finite pitch), planes of the joints and the ground link, at the assembled configuration; "
                 "the legend is drawn on the picture.</figcaption></figure>")
    if r.extra_image:
        parts.append(f'<figure class="still"><img src="{e(r.extra_image)}" alt="{e(r.name)} motion pattern">'
                     f"<figcaption>{e(r.extra_caption)}</figcaption></figure>")
    parts.append(f'<figure class="still"><video src="{e(r.video)}" controls loop muted autoplay playsinline>'
                 f"</video><figcaption>{e(r.video_caption)}</figcaption></figure>")
    parts.append(f"<h3>Validation against the simulation ({e(r.validation_source)})</h3>")
    if r.validation_text:
        parts.append(f"<p><b>{e(r.validation_text)}</b></p>")
    if r.validation_rows:
        parts.append('<table class="checks"><tr><th>check</th><th>agrees</th><th>predicted</th>'
                     "<th>observed</th><th>figure</th></tr>")
        for name, ok, pred, obs, detail in r.validation_rows:
            parts.append(f"<tr><td>{e(name)}</td><td>{_mark(ok)}</td><td>{e(pred)}</td><td>{e(obs)}</td>"
                         f"<td>{e(detail)}</td></tr>")
        parts.append("</table>")
    else:
        parts.append('<p class="note">The validation module (storm_sim.validation._validation) was not '
                     'used: the '
                     "figures below are computed by the demo from one simulated run.</p>")
    links = [(r.validation_report, "the full validation report"), (r.validation_json, "its figures as JSON")]
    shown = [f'<a href="{e(f)}">{e(label)}</a>' for f, label in links if f]
    if shown:
        parts.append("<p>See " + " and ".join(shown) + ".</p>")
    for title, why in r.flat:
        parts.append(f"<p>{e(title[:1].upper() + title[1:])}: identically zero over the whole run"
                     + (f" ({e(why)})" if why else "") + "; not plotted.</p>")
    for file, title, caption in r.plots:
        parts.append(f'<figure class="plot"><img src="{e(file)}" alt="{e(title)}">'
                     f"<figcaption>{e(caption)}</figcaption></figure>")
    parts.append("</section>")
    return "\n".join(parts)


def _page(models: list[ModelResult], gallery: dict[str, str], cfg: DemoSettings, timings: dict[str, float],
          validation: bool, quick: bool) -> str:
    e = html.escape
    head = (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>STORM-Sim demo</title>"
            f"<style>{_CSS}</style></head><body>\n<h1>STORM-Sim demo</h1>\n"
            f"<p>Screw-theory analysis of the STORM paper's case studies, checked against MuJoCo and drawn "
            f"as screw overlays (Table I: zero pitch — axis with a curved arrow; infinite pitch — arrow with "
            f"a pyramid head; finite pitch — axis with a translucent helix; red constraints, black "
            f"freedoms). storm-sim {e(__version__)}, Python {e(platform.python_version())}, mujoco "
            f"{e(mujoco.__version__)}; {'quick' if quick else 'full'} settings: stills "
            f"{cfg.still_size[0]}x{cfg.still_size[1]}, videos "
            f"{cfg.size[0]}x{cfg.size[1]}, "
            f"{cfg.seconds:g} s at {cfg.fps:g} fps, validation {len(cfg.seeds)} x {cfg.validate_seconds:g} s."
            " Validation: "
            f"{'storm_sim.validation._validation' if validation else 'not available, computed here'}"
            ".</p>\n")
    summary = ["<table><tr><th>mechanism</th><th>DOF</th><th>motion type</th><th>CGK</th>"
               "<th>literature values</th><th>validation agrees</th><th>time (s)</th></tr>"]
    for r in models:
        a = r.analysis
        agree = all(ok for _, ok, *_ in r.validation_rows) if r.validation_rows else None
        summary.append(f'<tr><td><a href="#{e(r.name)}">{e(r.name)}</a></td><td>{a.dof}</td>'
                       f"<td>{e(a.motion_type)}</td><td>{cgk_count(a.mechanism, 'spatial')}</td>"
                       f"<td>{_mark(_expected_ok(r.name, a))}</td>"
                       f"<td>{_mark(agree) if agree is not None else 'n/a'}</td>"
                       f"<td>{sum(r.timings.values()):.1f}</td></tr>")
    summary.append("</table>")
    body = [head, "\n".join(summary)] + [_section(r) for r in models]
    if gallery:
        body.append("<h2>Every library model</h2><div class=\"gallery\">")
        for name, file in gallery.items():
            found = [r.analysis for r in models if r.name == name]
            a = found[0] if found else analyze(LIBRARY.build(name), space=_space(name))  # type: ignore[arg-type]
            body.append(f'<figure><a href="{e(file)}"><img src="{e(file)}" alt="{e(name)}"></a>'
                        f'<figcaption><b>{e(name)}</b>: '
                        f"DOF {a.dof} ({e(a.motion_type)}), CGK {cgk_count(a.mechanism, 'spatial')}, "
                        "literature values "
                        f"{_mark(_expected_ok(name, a))}</figcaption></figure>")
        body.append("</div>")
    whole = ", ".join(f"{k} {v:.1f} s" for k, v in timings.items())
    body.append(f"<h2>Timings</h2><p>The whole page: {whole} (on {e(sys.platform)}, {os.cpu_count() or 1} "
                "CPUs); each mechanism's own times are in its section.</p>")
    body.append("</body></html>\n")
    return "\n".join(body)


__all__ = ["DemoResult", "DemoSettings", "HEADLINE", "ModelResult", "Plot", "QUICK", "Series", "VIEWS",
           "rollout_plots", "run_demo", "validation_plots"]

