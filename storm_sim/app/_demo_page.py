"""The demo's page (``index.html``): what it shows of each headline mechanism (:class:`ModelResult`) and
the HTML it is written as, every text escaped."""

from __future__ import annotations

import html
import os
import platform
import sys
from dataclasses import dataclass, field

from storm_core import Analysis, analyze
from storm_core.analysis import cgk_count
from storm_core.io import exported_systems
from storm_core.library import LIBRARY
from storm_sim import __version__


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


def _space(name: str) -> str:
    return LIBRARY[name].expected.space if name in LIBRARY else "spatial"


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


#: The systems the page names by type, with their labels.
_NAMED = {"leg_constraints": "constraints", "platform_constraints": "platform constraints",
          "platform_twists": "platform freedoms"}


def _system_types(a: Analysis) -> str:
    """Each leg's constraint system and the platform's constraint and freedom systems, by type (a list)."""
    e = html.escape
    items = []
    for s in exported_systems(a):
        kind = s.system_type if s.name in _NAMED else None
        if kind is not None:
            label = (f"leg {s.leg} " if s.leg else "") + _NAMED[s.name]
            items.append(f"<li><b>{e(label)}</b>: {e(kind.text)}</li>")
    return "<ul>" + "".join(items) + "</ul>"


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
    rows.append(("screw systems by type (Table III)", _system_types(a)))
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
    parts += _section_media(r)
    parts.append(f"<h3>Validation against the simulation ({e(r.validation_source)})</h3>")
    parts += _section_validation(r)
    parts.append("</section>")
    return "\n".join(parts)


def _section_media(r: ModelResult) -> list[str]:
    """The still, the motion-pattern still if any, and the video of one mechanism's section."""
    e = html.escape
    parts = [f'<figure class="still"><img src="{e(r.image)}" alt="{e(r.name)} with its screw systems">'
             "<figcaption>Leg constraint wrenches (red), platform twists (black; a translucent helix: "
             "finite pitch), planes of the joints and the ground link, at the assembled configuration; "
             "the legend is drawn on the picture.</figcaption></figure>"]
    if r.extra_image:
        parts.append(f'<figure class="still"><img src="{e(r.extra_image)}" alt="{e(r.name)} motion pattern">'
                     f"<figcaption>{e(r.extra_caption)}</figcaption></figure>")
    parts.append(f'<figure class="still"><video src="{e(r.video)}" controls loop muted autoplay playsinline>'
                 f"</video><figcaption>{e(r.video_caption)}</figcaption></figure>")
    return parts


def _section_validation(r: ModelResult) -> list[str]:
    """The validation part of one mechanism's section: the checks table, the links, the plots."""
    e = html.escape
    parts = []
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
    return parts


def _page(models: list[ModelResult], gallery: dict[str, str], cfg: DemoSettings, timings: dict[str, float],
          validation: bool, quick: bool) -> str:
    e = html.escape
    body = [_page_head(cfg, validation, quick), _summary(models)] + [_section(r) for r in models]
    if gallery:
        body.append(_gallery_section(models, gallery))
    whole = ", ".join(f"{k} {v:.1f} s" for k, v in timings.items())
    body.append(f"<h2>Timings</h2><p>The whole page: {whole} (on {e(sys.platform)}, {os.cpu_count() or 1} "
                "CPUs); each mechanism's own times are in its section.</p>")
    body.append("</body></html>\n")
    return "\n".join(body)


def _page_head(cfg: DemoSettings, validation: bool, quick: bool) -> str:
    """The page's head, title and opening paragraph (versions and settings)."""
    import mujoco  # loaded already by the job that writes the page

    e = html.escape
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>STORM-Sim demo</title>"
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


def _summary(models: list[ModelResult]) -> str:
    """The table of the headline mechanisms: DOF, motion type, CGK, literature, validation, time."""
    e = html.escape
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
    return "\n".join(summary)


def _gallery_section(models: list[ModelResult], gallery: dict[str, str]) -> str:
    """The stills of every library model, each with its DOF, motion type and CGK count."""
    e = html.escape
    body = ["<h2>Every library model</h2><div class=\"gallery\">"]
    for name, file in gallery.items():
        found = [r.analysis for r in models if r.name == name]
        a = found[0] if found else analyze(LIBRARY.build(name), space=_space(name))  # type: ignore[arg-type]
        body.append(f'<figure><a href="{e(file)}"><img src="{e(file)}" alt="{e(name)}"></a>'
                    f'<figcaption><b>{e(name)}</b>: '
                    f"DOF {a.dof} ({e(a.motion_type)}), CGK {cgk_count(a.mechanism, 'spatial')}, "
                    "literature values "
                    f"{_mark(_expected_ok(name, a))}</figcaption></figure>")
    body.append("</div>")
    return "\n".join(body)
