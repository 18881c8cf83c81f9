"""Residual plots of the demo page, drawn with matplotlib (Agg, imported only when a plot is drawn).

:func:`validation_plots` turns a :class:`storm_sim.validation._validation.Validation` into the per-window
residuals of
its checks (the platform twist outside the predicted freedom system, the power of the predicted constraint
wrenches, the loop-closure gap); :func:`rollout_plots` computes the same kind of figures from one simulated
run when the validation module is not available. :func:`write_plot` draws a :class:`Plot` as an SVG file
(log ``y`` axis, the pass limit dashed); a plot whose lines are all identically zero is not drawn:
:func:`is_identically_zero` tells, and the page says so in words instead of showing an empty box.
"""

from __future__ import annotations

from storm_sim.render._gl import select_backend

select_backend()  # MUJOCO_GL must be set before the first `import mujoco`.

import math  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402

from storm_core import analyze  # noqa: E402
from storm_core.tolerances import CLOSE_SOLVE_TOL, CLOSED_TOL, DEFAULT_RTOL  # noqa: E402
from storm_sim.model._mjcf import SimMechanism, random_controls  # noqa: E402
from storm_sim.readouts._readouts import body_twist  # noqa: E402

FloatArray = npt.NDArray[np.float64]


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

def is_identically_zero(plot: Plot) -> bool:
    """Every finite value of every line of ``plot`` is exactly zero (or there is none)."""
    ys = [s.y[np.isfinite(s.y)] for s in plot.series]
    return all(not np.any(y != 0.0) for y in ys)


def write_plot(plot: Plot, path: str | Path, *, width: float = 5.6, height: float = 3.2) -> Path:
    """Draw ``plot`` with matplotlib into the SVG file ``path`` (``width`` x ``height`` inches): one line per
    series, a log ``y`` axis when the values are positive over more than a decade (zeros drawn at its
    bottom), the pass ``threshold`` dashed, a legend; return the path."""
    from matplotlib.backends.backend_svg import FigureCanvasSVG  # Agg-free vector output, no GUI backend
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=100, layout="constrained")
    FigureCanvasSVG(fig)
    ax = fig.add_subplot()
    values = np.concatenate([s.y[np.isfinite(s.y)] for s in plot.series] + [np.zeros(0)])
    positive = values[values > 0]
    if plot.threshold is not None and plot.threshold > 0:
        positive = np.append(positive, plot.threshold)
    log = positive.size > 0 and float(positive.max()) > 10.0 * float(positive.min())
    floor = float(positive.min()) / 3.0 if log else 0.0
    for s in plot.series:
        ok = np.isfinite(s.x) & np.isfinite(s.y)
        y = np.maximum(s.y[ok], floor) if log else s.y[ok]
        ax.plot(s.x[ok], y, color=s.colour, lw=1.4, marker="." if ok.sum() < 12 else None, label=s.label)
    if plot.threshold is not None:
        ax.axhline(plot.threshold, color="#555555", ls="--", lw=1.0, label=f"pass limit {plot.threshold:g}")
    if log:
        ax.set_yscale("log")
    ax.set_title(plot.title, fontsize=10)
    ax.set_xlabel(plot.xlabel, fontsize=9)
    ax.set_ylabel(plot.ylabel, fontsize=9)
    ax.tick_params(labelsize=8)
    ax.grid(True, which="major", color="#e0e0e0", lw=0.6)
    ax.legend(fontsize=8, loc="best")
    out = Path(path)
    fig.savefig(out, format="svg", metadata={"Date": None})  # no date: the same plot, the same file
    return out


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
        keep = sv > DEFAULT_RTOL * max(float(sv[0]), 1e-300)
        basis = vt[keep]
        out[k] = float(np.linalg.norm(t[k] - basis.T @ (basis @ t[k])))
    return out


def validation_plots(validation: Any, name: str) -> list[Plot]:
    """Per-window residuals of a :class:`storm_sim.validation._validation.Validation` (checks (a), (c),
    (d)): the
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
        if mech.program.closures.shape[0] and float(mech.closure_error(q)) > CLOSED_TOL:
            q = np.array(mech.close(q, fixed=[], tol=CLOSE_SOLVE_TOL, max_iter=30).q)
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


__all__ = ["Plot", "SETTLE", "Series", "is_identically_zero", "rollout_plots", "validation_plots",
           "write_plot"]
