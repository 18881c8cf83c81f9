"""The demo job (``storm demo``): analyse, validate and render the paper's headline mechanisms.

For each of the headline mechanisms (:data:`HEADLINE`: the four-bar of Fig. 4, the threefold deployable
four-bar of Figs. 5-6, the Exechon hybrid of Figs. 7-8, the cable chains of Fig. 9) the job writes

- the analysis at the assembled configuration (:func:`storm_core.analyze`): DOF, motion type, CGK,
  constraint orders and every screw described, as a table in the page and as ``reports/<name>.txt``;
- a still image with the leg constraint wrenches (red), the platform twists (black) and the joint
  planes (:func:`storm_sim._scenes.render_mechanism`);
- a video: the four-bar driven through a full crank turn with its instantaneous rotation axis and
  the trail it leaves (the fixed centrode); the deployable four-bar deploying (``Mechanism.follow``),
  or — when the loops cannot follow a finite motion — its instantaneous motion at small amplitude,
  said so on the page; the Exechon and the cable chains simulated under random actuation with the
  overlays recomputed from the simulated state at every frame (cables coloured by tension);
- the validation against MuJoCo (:func:`storm_sim._validation.validate`: checks and per-window
  residuals plotted as SVG line plots); if that module cannot be used, the figures computed here from
  a simulated run (loop-closure gaps, residual of the simulated platform twist outside the predicted
  freedom system), and the page says so;

then a still of every other library model, and ``index.html`` linking everything (paths relative to
the folder). ``quick`` makes everything smaller and shorter (for tests).
"""

from __future__ import annotations

from storm_sim._gl import select_backend

select_backend()  # MUJOCO_GL must be set before the first `import mujoco`.

import html  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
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
from storm_sim._mjcf import SimMechanism, build_sim, random_controls  # noqa: E402
from storm_sim._readouts import body_twist  # noqa: E402
from storm_sim._scenes import (  # noqa: E402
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
    """Sizes and durations of the demo: image ``size (width, height)``; videos of ``seconds`` at ``fps``;
    validation runs of ``validate_seconds`` for each of ``seeds``; ``gallery``: stills of the other
    library models too."""

    size: tuple[int, int] = (480, 360)
    seconds: float = 3.0
    fps: float = 20.0
    validate_seconds: float = 2.0
    seeds: tuple[int, ...] = (0, 1)
    gallery: bool = True


#: ``--quick``: small images, one-second videos at 10 fps, short validation runs.
QUICK = DemoSettings(size=(240, 180), seconds=1.0, fps=10.0, validate_seconds=0.5, seeds=(0,), gallery=True)


# ---- results ----------------------------------------------------------------------------------
@dataclass
class Series:
    """One plotted line: ``label``, ``x``, ``y`` and its colour."""

    label: str
    x: FloatArray
    y: FloatArray
    colour: str = "#c0392b"


@dataclass
class Plot:
    """A line plot to write as SVG: ``name`` (file stem), ``title``, axis labels, the lines, an optional
    pass ``threshold`` drawn dashed, and a ``caption`` for the page."""

    name: str
    title: str
    xlabel: str
    ylabel: str
    series: list[Series]
    threshold: float | None = None
    caption: str = ""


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


# ---- SVG line plots ---------------------------------------------------------------------------
def _fmt_tick(v: float) -> str:
    if v == 0:
        return "0"
    e = math.log10(abs(v))
    if abs(e - round(e)) < 1e-9 and abs(e) >= 3:
        return f"1e{int(round(e))}"
    return f"{v:.3g}"


def svg_line_plot(plot: Plot, *, width: int = 460, height: int = 260, log: bool = True) -> str:
    """A self-contained SVG line plot of ``plot`` (log ``y`` by default; zero and negative values are
    drawn at the bottom of a log axis)."""
    left, right, top, bottom = 64, 12, 28, 42
    pw, ph = width - left - right, height - top - bottom
    xs = [s.x for s in plot.series if s.x.size]
    ys = [s.y for s in plot.series if s.y.size]
    xall = np.concatenate(xs) if xs else np.zeros(1)
    yall = np.concatenate(ys) if ys else np.ones(1)
    if plot.threshold is not None:
        yall = np.append(yall, plot.threshold)
    x0, x1 = float(np.nanmin(xall)), float(np.nanmax(xall))
    if x1 <= x0:
        x1 = x0 + 1.0
    finite = yall[np.isfinite(yall)]
    if log:
        pos = finite[finite > 0]
        lo = math.floor(math.log10(float(pos.min()))) if pos.size else -1
        hi = math.ceil(math.log10(float(pos.max()))) if pos.size else 0
        lo = max(lo, hi - 16)
        if hi <= lo:
            hi = lo + 1
        y0, y1 = float(lo), float(hi)

        def ty(v: FloatArray) -> FloatArray:
            out: FloatArray = np.log10(np.clip(v, 10.0**lo, None))
            return out

        step = max(1, int(math.ceil((hi - lo) / 6)))
        ticks = [10.0**e for e in range(lo, hi + 1, step)]
    else:
        y0 = float(finite.min()) if finite.size else 0.0
        y1 = float(finite.max()) if finite.size else 1.0
        if y1 <= y0:
            y1 = y0 + 1.0

        def ty(v: FloatArray) -> FloatArray:
            return np.asarray(v, dtype=float)

        ticks = list(np.linspace(y0, y1, 5))

    def px(x: FloatArray) -> FloatArray:
        out: FloatArray = left + (np.asarray(x, dtype=float) - x0) / (x1 - x0) * pw
        return out

    def py(y: FloatArray) -> FloatArray:
        out: FloatArray = top + ph - (ty(np.asarray(y, dtype=float)) - y0) / (y1 - y0) * ph
        return out

    e = html.escape
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
             f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="11">',
             f'<rect width="{width}" height="{height}" fill="white"/>',
             f'<text x="{left}" y="16" font-size="13">{e(plot.title)}</text>',
             f'<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#888"/>']
    for t in ticks:
        yy = float(py(np.array([t]))[0])
        parts.append(f'<line x1="{left - 4}" y1="{yy:.1f}" x2="{left + pw}" y2="{yy:.1f}" stroke="#ddd"/>')
        parts.append(f'<text x="{left - 6}" y="{yy + 4:.1f}" text-anchor="end">{e(_fmt_tick(t))}</text>')
    for t in np.linspace(x0, x1, 5):
        xx = float(px(np.array([t]))[0])
        parts.append(f'<line x1="{xx:.1f}" y1="{top + ph}" x2="{xx:.1f}" y2="{top + ph + 4}" stroke="#888"/>')
        parts.append(f'<text x="{xx:.1f}" y="{top + ph + 16}" text-anchor="middle">'
                     f'{e(_fmt_tick(float(t)))}</text>')
    parts.append(f'<text x="{left + pw / 2:.0f}" y="{height - 6}" text-anchor="middle">'
                 f'{e(plot.xlabel)}</text>')
    parts.append(f'<text x="12" y="{top + ph / 2:.0f}" text-anchor="middle" '
                 f'transform="rotate(-90 12 {top + ph / 2:.0f})">{e(plot.ylabel)}</text>')
    if plot.threshold is not None:
        yy = float(py(np.array([plot.threshold]))[0])
        parts.append(f'<line x1="{left}" y1="{yy:.1f}" x2="{left + pw}" y2="{yy:.1f}" stroke="#555" '
                     f'stroke-dasharray="5,4"/>')
        parts.append(f'<text x="{left + pw - 4}" y="{yy - 4:.1f}" text-anchor="end" fill="#555">'
                     f'pass limit {e(_fmt_tick(plot.threshold))}</text>')
    for k, s in enumerate(plot.series):
        ok = np.isfinite(s.x) & np.isfinite(s.y)
        if not np.any(ok):
            continue
        pts = " ".join(f"{a:.1f},{b:.1f}" for a, b in zip(px(s.x[ok]), py(s.y[ok]), strict=True))
        parts.append(f'<polyline points="{pts}" fill="none" stroke="{s.colour}" stroke-width="1.5"/>')
        ly = top + 14 + 14 * k
        parts.append(f'<line x1="{left + 8}" y1="{ly - 4}" x2="{left + 26}" y2="{ly - 4}" '
                     f'stroke="{s.colour}" stroke-width="2"/>')
        parts.append(f'<text x="{left + 30}" y="{ly}">{e(s.label)}</text>')
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


# ---- validation figures -----------------------------------------------------------------------
_COLOURS = ("#c0392b", "#2c3e50", "#2980b9", "#27ae60")


def _orthonormal_outside(rows: FloatArray, order: npt.NDArray[np.int64], t: FloatArray) -> FloatArray:
    """``|t − P t|`` per row for the span of the first ``order[k]`` rows of ``rows[k] (m, 6)``."""
    out = np.zeros(t.shape[0])
    for k in range(t.shape[0]):  # K windows of small SVDs: a few dozen
        r = rows[k, : int(order[k])]
        norms = np.linalg.norm(r, axis=1)
        r = r[norms > 0] / norms[norms > 0, None]  # unit rows: a near-translation may come with a huge moment
        if r.shape[0] == 0:
            out[k] = float(np.linalg.norm(t[k]))
            continue
        u, sv, vt = np.linalg.svd(r, full_matrices=False)
        keep = sv > 1e-9 * max(float(sv[0]), 1e-300)
        basis = vt[keep]
        out[k] = float(np.linalg.norm(t[k] - basis.T @ (basis @ t[k])))
    return out


def validation_plots(validation: Any, name: str) -> list[Plot]:
    """Per-window residuals of a :class:`storm_sim._validation.Validation` (checks (a), (c), (d)): the
    platform twist outside the predicted freedom system, the largest relative power of a predicted
    constraint wrench, and the loop-closure gap, against simulated time (one line per seed)."""
    obs, pred = validation.observation, validation.prediction
    ex, sc, smp = obs.excitation, obs.scale, obs.samples
    floor = max(ex.acceleration * sc.length * ex.window, 1e-300)
    t = sc.twists(smp.centre_twists)
    speed = np.maximum(np.linalg.norm(t, axis=1), floor)
    freedom = _orthonormal_outside(sc.twists(pred.twists), pred.dof, t) / speed
    w = sc.wrenches(pred.wrenches)
    valid = np.arange(w.shape[1])[None, :] < pred.n_wrenches[:, None]
    norms = np.linalg.norm(w, axis=2)
    power = np.abs(np.einsum("kmi,ki->km", w, t)) / (np.where(norms > 0, norms, 1.0) * speed[:, None])
    work = np.where(valid, power, 0.0).max(axis=1) if w.shape[1] else np.zeros(t.shape[0])
    gap = smp.gap / sc.length + smp.gap_angle
    limits = {c.name: c.threshold for c in validation.checks}
    runs = sorted(set(int(r) for r in smp.run))

    def lines(y: FloatArray) -> list[Series]:
        return [Series(f"seed {ex.seeds[r] if r < len(ex.seeds) else r}", smp.times[smp.run == r],
                       y[smp.run == r], _COLOURS[i % len(_COLOURS)]) for i, r in enumerate(runs)]

    return [
        Plot(f"{name}-freedoms", "platform twist outside the predicted freedom system", "simulated time (s)",
             "|t − P t| / |t|", lines(freedom), limits.get("freedoms"),
             "Check (a): per window, the simulated platform twist's relative component outside the span of "
             "the predicted platform twists (scaled coordinates about the model centre)."),
        Plot(f"{name}-work", "power of the predicted constraint wrenches", "simulated time (s)",
             "max |w ∘ t| / (|w| |t|)", lines(work), limits.get("work"),
             "Check (c): per window, the largest relative power of a predicted leg constraint wrench on the "
             "simulated platform twist (eq. 3: zero if the wrench is reciprocal)."),
        Plot(f"{name}-gaps", "loop-closure gap of the simulation", "simulated time (s)",
             "gap / L + angle (rad)", lines(gap), limits.get("closure"),
             "Check (d): the largest gap of the loop-closing equalities (distance over the model size L, "
             "plus the weld angle) at each window's centre."),
    ]


#: Simulated time (s) skipped by :func:`rollout_plots` while the solver settles the assembled state.
SETTLE = 0.05


def rollout_plots(sim: SimMechanism, seconds: float, seed: int, name: str, every: int = 20) -> tuple[
        list[Plot], dict[str, float]]:
    """Simulation-against-prediction figures computed here (when the validation module is unavailable):
    a run under random actuation, sampled every ``every`` steps after the first :data:`SETTLE` s: the
    loop-closure gap, and the simulated
    platform twist's relative residual outside the platform freedom system analysed at the sampled
    state (scaled coordinates ``[L ω; v_c]`` about the model centre)."""
    model = sim.model
    mech = sim.mechanism
    data = sim.make_data()
    steps = int(round(seconds / model.opt.timestep))
    ctrl = random_controls(model, steps, data.ctrl, seed=seed, hold=0.25)
    centre, length = np.array(model.stat.center), float(model.stat.extent)
    times, gaps = [], []
    outside: list[float] = []
    speeds: list[float] = []
    q_hint = np.array(sim.q0)
    for i in range(steps):
        data.ctrl[:] = ctrl[i]
        mujoco.mj_step(model, data)
        if i % every or data.time < SETTLE:
            continue
        mujoco.mj_forward(model, data)
        g = sim.closure_gaps(data)
        times.append(float(data.time))
        gaps.append(g.max_distance / length + g.max_angle)
        q = sim.coordinates(data, hint=q_hint)
        if mech.program.closures.shape[0] and float(mech.closure_error(q)) > 1e-9:
            q = np.array(mech.close(q, fixed=[], tol=1e-12, max_iter=30).q)
        try:
            a = analyze(mech, q)
        except ValueError:
            outside.append(math.nan)
            speeds.append(math.nan)
            continue
        q_hint = q
        tw = body_twist(model, data, sim.platform).coords
        scaled = np.concatenate([length * tw[:3], tw[3:] + np.cross(tw[:3], centre)])
        rows = a.plat_rows
        basis = np.concatenate([length * rows[:, :3], rows[:, 3:] + np.cross(rows[:, :3], centre)], axis=1)
        outside.append(_orthonormal_outside(basis[None], np.array([basis.shape[0]]), scaled[None])[0])
        speeds.append(float(np.linalg.norm(scaled)))
    # relative to the speed, floored at 1% of the median speed (a mechanism at rest shows only noise)
    sp = np.array(speeds)
    floor = max(0.01 * float(np.nanmedian(sp)) if sp.size else 0.0, 1e-12 * length)
    resid = np.array(outside) / np.maximum(sp, floor)
    x = np.array(times)
    plots = [
        Plot(f"{name}-freedoms", "platform twist outside the predicted freedom system", "simulated time (s)",
             "|t − P t| / |t|", [Series(f"seed {seed}", x, resid)], None,
             "Per sample, the simulated platform twist's relative component outside the span of the platform "
             "twists analysed at the simulated state."),
        Plot(f"{name}-gaps", "loop-closure gap of the simulation", "simulated time (s)",
             "gap / L + angle (rad)", [Series(f"seed {seed}", x, np.array(gaps), _COLOURS[1])], None,
             "The largest gap of the loop-closing equalities (distance over the model extent L, plus the "
             "weld angle)."),
    ]
    r = resid
    figures = {"max_residual": float(np.nanmax(r)) if np.any(np.isfinite(r)) else math.nan,
               "max_gap": float(np.max(gaps)) if gaps else 0.0}
    return plots, figures


def _validation_module() -> Callable[..., Any] | None:
    """``(validate, Excitation)`` of the validation module, or ``None`` when it cannot be imported."""
    try:
        from storm_sim._motion import Excitation
        from storm_sim._validation import validate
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
    render_mechanism(sim, out / "images" / f"{name}.png", size=settings.size, space=space)
    res.image = f"images/{name}.png"
    res.timings["still"] = time.perf_counter() - t
    log(f"{name}: analysed (DOF {analysis.dof}, {analysis.motion_type}), still written")

    t = time.perf_counter()
    n_frames = max(2, int(round(settings.seconds * settings.fps)))
    video: SceneVideo
    if name == "four-bar":
        turn = np.linspace(0.0, 2.0 * math.pi, n_frames)[:, None]
        qs = mech.follow(turn)
        video = replay_video(sim, out / "videos" / f"{name}.mp4", qs, fps=settings.fps, size=settings.size,
                             space=space, options=SceneOptions(trail=n_frames))
        res.video_caption = ("The crank driven through a full turn (Mechanism.follow); at every frame the "
                             "mechanism coordinates are read back from the MuJoCo state and analysed: the "
                             "platform twist (black) is the rotation about the instantaneous centre, the "
                             "intersection of the two leg constraint forces along the crank and the rocker; "
                             "the grey trail is the path of that axis (the fixed centrode).")
    elif name == "deployable-four-bar":
        qs, note = _deployment(mech, n_frames)
        video = replay_video(sim, out / "videos" / f"{name}.mp4", qs, fps=settings.fps, size=settings.size,
                             space=space)
        res.video_caption = "Deployment (Fig. 6)."
        res.notes.append(note)
        crank = qs[:, mech.actuated_indices[0]]
        ends = [qs[int(np.argmin(crank))], qs[len(qs) // 2], qs[int(np.argmax(crank))]]
        ghosts = GhostStates(sim.model, [sim.qpos(q) for q in ends],
                             [(0.1, 0.1, 0.1, 0.55), (0.95, 0.8, 0.1, 0.55), (0.86, 0.1, 0.1, 0.55)])
        render_mechanism(sim, out / "images" / f"{name}-motion.png", size=settings.size, space=space,
                         options=SceneOptions(link_alpha=0.0), extra=ghosts)
        res.extra_image = f"images/{name}-motion.png"
        res.extra_caption = ("Motion pattern after Fig. 6: fully folded (black), partially folded (yellow) "
                             "and fully deployed (red) states of the motion shown in the video, with the "
                             "screws at the assembled state.")
    else:
        video = simulate_video(sim, out / "videos" / f"{name}.mp4", seconds=settings.seconds,
                               fps=settings.fps, size=settings.size, space=space)
        res.video_caption = (
            "MuJoCo simulation under random actuation (servo set points"
            + (", cable tensions" if mech.cables else "") + " drawn in the actuator ranges); at every frame "
            "the mechanism coordinates are read from the simulated state, the loops closed and the mechanism "
            "analysed, and the overlays drawn from that analysis"
            + ("; cables coloured blue (slack) to red (full tension) by the simulated tension."
               if mech.cables else "."))
    if video.stale:
        res.notes.append(f"{video.stale} of {video.frames} video frames had a state whose loops could not be "
                         "closed; the previous overlays were drawn on them.")
    res.video = f"videos/{name}.mp4"
    res.timings["video"] = time.perf_counter() - t
    log(f"{name}: video written ({video.frames} frames, {video.seconds:.1f} s)")

    t = time.perf_counter()
    plots: list[Plot]
    if validator is not None:
        try:
            v = validator(sim, settings.validate_seconds, settings.seeds, name)
            res.validation_rows = [(c.name, bool(c.passed), c.predicted, c.observed, c.detail)
                                   for c in v.checks]
            res.validation_text = v.report()
            (out / "reports" / f"{name}-validation.json").write_text(
                json.dumps(v.to_dict(), indent=1, default=float) + "\n", encoding="utf-8")
            res.validation_json = f"reports/{name}-validation.json"
            res.validation_source = "storm_sim._validation"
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
        path = out / "plots" / f"{p.name}.svg"
        path.write_text(svg_line_plot(p), encoding="utf-8")
        res.plots.append((f"plots/{p.name}.svg", p.title, p.caption))
    res.timings["validation"] = time.perf_counter() - t
    log(f"{name}: validation ({res.validation_source}) in {res.timings['validation']:.1f} s")
    return res


def run_demo(out: str | Path = "demo-output", *, quick: bool = False, settings: DemoSettings | None = None,
             names: Sequence[str] = HEADLINE, log: TextIO | None = None,
             use_validation: bool = True) -> DemoResult:
    """Write the demo into the folder ``out`` (created if needed; see the module docstring) and return what
    was written. ``quick``: the :data:`QUICK` settings; ``settings`` overrides both; ``names``: the headline
    mechanisms; ``log``: a stream for progress lines; ``use_validation=False`` computes the validation
    figures here even when :mod:`storm_sim._validation` is importable."""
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
        f"{'storm_sim._validation' if validator else 'computed by the demo'})")
    models = [_model_result(n, folder, cfg, say, validator) for n in names]
    timings = {"headline mechanisms": time.perf_counter() - t_start}
    gallery: dict[str, str] = {}
    if cfg.gallery:
        t = time.perf_counter()
        for name in library_names():
            file = f"images/{name}.png"
            if name not in names:
                render_mechanism(build_sim(LIBRARY.build(name)), folder / file, size=cfg.size,
                                 space=_space(name))
            gallery[name] = file
        timings["gallery stills"] = time.perf_counter() - t
        say(f"gallery: {len(gallery)} stills")
    timings["total"] = time.perf_counter() - t_start
    index = folder / "index.html"
    index.write_text(_page(models, gallery, cfg, timings, validator is not None, quick), encoding="utf-8")
    files = sorted(p for p in folder.rglob("*") if p.is_file())
    say(f"wrote {index} ({len(files)} files) in {timings['total']:.1f} s")
    return DemoResult(folder, index, files, models, gallery, timings, validator is not None)


# ---- the page ---------------------------------------------------------------------------------
_CSS = """
body { font-family: sans-serif; margin: 2em auto; max-width: 1100px; color: #222; line-height: 1.4; }
table { border-collapse: collapse; margin: 0.5em 0 1em; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: left; vertical-align: top; font-size: 0.92em; }
th { background: #f3f3f3; }
.ok { color: #1e7e34; font-weight: bold; } .bad { color: #b00020; font-weight: bold; }
figure { display: inline-block; margin: 0 1em 1em 0; vertical-align: top; max-width: 480px; }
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


def _analysis_table(name: str, a: Analysis) -> str:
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
    parts = [f'<h2 id="{e(r.name)}">{e(r.name)}</h2>',
             f"<p>{e(entry.description)} <i>Source: {e(entry.source)}.</i> "
             f'Full report: <a href="{e(r.report)}">{e(r.report)}</a>.</p>',
             _analysis_table(r.name, r.analysis)]
    for note in r.notes:
        parts.append(f'<p class="note">{e(note)}</p>')
    parts.append(f'<figure><img src="{e(r.image)}" alt="{e(r.name)} with its screw systems">'
                 "<figcaption>Leg constraint wrenches (red), platform twists (black; translucent: finite "
                 "pitch), planes of the joints, at the assembled configuration.</figcaption></figure>")
    if r.extra_image:
        parts.append(f'<figure><img src="{e(r.extra_image)}" alt="{e(r.name)} motion pattern">'
                     f"<figcaption>{e(r.extra_caption)}</figcaption></figure>")
    parts.append(f'<figure><video src="{e(r.video)}" controls loop muted autoplay playsinline></video>'
                 f"<figcaption>{e(r.video_caption)}</figcaption></figure>")
    parts.append(f"<h3>Validation against the simulation ({e(r.validation_source)})</h3>")
    if r.validation_rows:
        parts.append("<table><tr><th>check</th><th>agrees</th><th>predicted</th><th>observed</th>"
                     "<th>figure</th></tr>")
        for name, ok, pred, obs, detail in r.validation_rows:
            parts.append(f"<tr><td>{e(name)}</td><td>{_mark(ok)}</td><td>{e(pred)}</td><td>{e(obs)}</td>"
                         f"<td>{e(detail)}</td></tr>")
        parts.append("</table>")
    else:
        parts.append('<p class="note">The validation module (storm_sim._validation) was not used: the '
                     "figures below are computed by the demo from one simulated run.</p>")
    if r.validation_text:
        parts.append(f"<pre>{e(r.validation_text)}</pre>")
    if r.validation_json:
        parts.append(f'<p>Figures as JSON: <a href="{e(r.validation_json)}">{e(r.validation_json)}</a></p>')
    for file, title, caption in r.plots:
        parts.append(f'<figure><img src="{e(file)}" alt="{e(title)}">'
                     f"<figcaption>{e(caption)}</figcaption></figure>")
    parts.append("<p>Time: " + ", ".join(f"{k} {v:.1f} s" for k, v in r.timings.items()) + "</p>")
    return "\n".join(parts)


def _page(models: list[ModelResult], gallery: dict[str, str], cfg: DemoSettings, timings: dict[str, float],
          validation: bool, quick: bool) -> str:
    e = html.escape
    head = (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>STORM-Sim demo</title>"
            f"<style>{_CSS}</style></head><body>\n<h1>STORM-Sim demo</h1>\n"
            f"<p>Screw-theory analysis of the STORM paper's case studies, checked against MuJoCo and drawn "
            f"as screw overlays (Table I: zero pitch — axis with a curved arrow; infinite pitch — arrow with "
            f"a pyramid head; red constraints, black freedoms). storm-sim {e(__version__)}, Python "
            f"{e(platform.python_version())}, mujoco {e(mujoco.__version__)}; "
            f"{'quick' if quick else 'full'} settings: images {cfg.size[0]}x{cfg.size[1]}, videos "
            f"{cfg.seconds:g} s at {cfg.fps:g} fps, validation {len(cfg.seeds)} x {cfg.validate_seconds:g} s."
            f" Validation: {'storm_sim._validation' if validation else 'not available, computed here'}"
            ".</p>\n")
    summary = ["<table><tr><th>mechanism</th><th>DOF</th><th>motion type</th><th>CGK</th>"
               "<th>literature values</th><th>validation agrees</th></tr>"]
    for r in models:
        a = r.analysis
        agree = all(ok for _, ok, *_ in r.validation_rows) if r.validation_rows else None
        summary.append(f'<tr><td><a href="#{e(r.name)}">{e(r.name)}</a></td><td>{a.dof}</td>'
                       f"<td>{e(a.motion_type)}</td><td>{cgk_count(a.mechanism, 'spatial')}</td>"
                       f"<td>{_mark(_expected_ok(r.name, a))}</td>"
                       f"<td>{_mark(agree) if agree is not None else 'n/a'}</td></tr>")
    summary.append("</table>")
    body = [head, "\n".join(summary)] + [_section(r) for r in models]
    if gallery:
        body.append("<h2>Every library model</h2><div class=\"gallery\">")
        for name, file in gallery.items():
            found = [r.analysis for r in models if r.name == name]
            a = found[0] if found else analyze(LIBRARY.build(name), space=_space(name))  # type: ignore[arg-type]
            body.append(f'<figure><img src="{e(file)}" alt="{e(name)}"><figcaption><b>{e(name)}</b>: '
                        f"DOF {a.dof} ({e(a.motion_type)}), CGK {cgk_count(a.mechanism, 'spatial')}, "
                        "literature values "
                        f"{_mark(_expected_ok(name, a))}</figcaption></figure>")
        body.append("</div>")
    body.append("<h2>Timings</h2><p>" + ", ".join(f"{k} {v:.1f} s" for k, v in timings.items()) +
                f" (on {e(sys.platform)}).</p>")
    body.append("</body></html>\n")
    return "\n".join(body)


__all__ = ["DemoResult", "DemoSettings", "HEADLINE", "ModelResult", "Plot", "QUICK", "Series",
           "rollout_plots", "run_demo", "svg_line_plot", "validation_plots"]

