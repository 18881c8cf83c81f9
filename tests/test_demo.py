"""The demo job (storm_sim.app._demo): one quick run into a temporary folder, its page and the files it
links."""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET
from html.parser import HTMLParser
from pathlib import Path

import mediapy
import numpy as np
import pytest

from storm_core import library_names
from storm_core.library import LIBRARY
from storm_sim import build_sim
from storm_sim.app import DemoResult, run_demo
from storm_sim.app._demo import HEADLINE, QUICK, DemoSettings
from storm_sim.render import Plot, Series, draw_legend, legend_entries, write_plot
from storm_sim.render._plots import is_identically_zero
from storm_sim.render._scenes import MechanismScene
from storm_sim.render._video import _ensure_ffmpeg

pytestmark = [pytest.mark.mujoco, pytest.mark.render]


class Links(HTMLParser):
    """Every ``src`` / ``href`` of the page, and the tags seen."""

    def __init__(self) -> None:
        super().__init__()
        self.links: list[tuple[str, str]] = []
        self.tags: list[str] = []
        self.log = ""

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.tags.append(tag)
        for key, value in attrs:
            if key in ("src", "href") and value is not None:
                self.links.append((tag, value))


@pytest.fixture(scope="module")
def demo(tmp_path_factory: pytest.TempPathFactory) -> tuple[DemoResult, Links]:
    out = tmp_path_factory.mktemp("demo")
    log = io.StringIO()
    result = run_demo(out, quick=True, log=log)
    page = Links()
    page.log = log.getvalue()
    page.feed(result.index.read_text(encoding="utf-8"))
    return result, page


def test_page_links_only_to_files_that_exist(demo: tuple[DemoResult, Links]) -> None:
    result, page = demo
    local = [v for _, v in page.links if not v.startswith("#")]
    assert local, "the page links to nothing"
    for value in local:
        assert "://" not in value and not value.startswith("/"), value  # relative to the folder
        assert (result.out / value).is_file(), value
    anchors = {v[1:] for _, v in page.links if v.startswith("#")}
    assert anchors == set(HEADLINE)  # the summary table links to each section


def test_page_shows_images_videos_and_plots(demo: tuple[DemoResult, Links]) -> None:
    result, page = demo
    videos = [v for tag, v in page.links if tag == "video"]
    assert sorted(videos) == sorted(f"videos/{n}.mp4" for n in HEADLINE)
    images = {v for tag, v in page.links if tag == "img"}
    assert {f"images/{n}.png" for n in library_names()} <= images  # every library model has a still
    svgs = [v for v in images if v.endswith(".svg")]
    assert len(svgs) >= 2 * len(HEADLINE)
    for v in svgs:  # each plot is an SVG drawn by matplotlib, with at least one line
        text = (result.out / v).read_text(encoding="utf-8")
        assert "Matplotlib v" in text, v
        root = ET.fromstring(text)
        assert root.tag.endswith("svg")
        assert root.findall(".//{http://www.w3.org/2000/svg}path")


def test_stills_are_large_with_a_legend(demo: tuple[DemoResult, Links]) -> None:
    result, _ = demo
    full = DemoSettings()
    assert full.still_size[0] >= 960 and full.still_size[1] >= 720  # the full demo's stills
    for name in HEADLINE:
        img = mediapy.read_image(result.out / "images" / f"{name}.png")
        assert img.shape[:2] == (QUICK.still_size[1], QUICK.still_size[0]), name
    # the four-bar's still carries its legend: where the legend alone draws ink on white, the still shows it
    img = mediapy.read_image(result.out / "images" / "four-bar.png")
    kinds = MechanismScene(build_sim(LIBRARY.build("four-bar"))).legend_kinds()
    assert "ground" in kinds and "plane" in kinds
    alone = draw_legend(np.full_like(img, 255), legend_entries(kinds)).astype(int)
    ink = alone.min(axis=2) < 120
    assert ink.sum() > 200
    assert np.mean(np.abs(img.astype(int) - alone).max(axis=2)[ink] < 12) > 0.95


def test_page_is_clean(demo: tuple[DemoResult, Links]) -> None:
    result, page = demo
    assert "[demo] cable-3r" in page.log and "index.html" not in page.log  # `storm demo` says "wrote" once
    text = result.index.read_text(encoding="utf-8")
    assert "array(" not in text and "np.float64" not in text  # no NumPy reprs in the tables
    assert "<pre>" not in text  # the validation report is a table and a link, shown once
    for r in result.models:
        assert text.count("<h3>Validation against the simulation") == len(result.models)
        if r.validation_report:
            assert (result.out / r.validation_report).is_file()
            for check, *_ in r.validation_rows:  # each check in the page once, in its table
                assert text.count(f"<tr><td>{check}</td>") >= 1
        # this mechanism's timings sit in its own section
        section = text.split(f'<section id="{r.name}">')[1].split("</section>")[0]
        assert "time on this machine" in section and "analyse + build" in section
    cable = next(r for r in result.models if r.name == "cable-2r")  # an open chain: no loop gap at all
    assert not any("gaps" in f for f, *_ in cable.plots)
    assert any("identically zero" in t or "loop" in t for t, _ in cable.flat) or cable.flat
    assert "identically zero over the whole run" in text


def test_videos_read_back(demo: tuple[DemoResult, Links]) -> None:
    result, _ = demo
    _ensure_ffmpeg()
    n = int(round(QUICK.seconds * QUICK.fps))
    w, h = QUICK.size
    for name in HEADLINE:
        frames = mediapy.read_video(result.out / "videos" / f"{name}.mp4")
        assert frames.shape == (n, h, w, 3), name


def test_report_tables_carry_the_analysis(demo: tuple[DemoResult, Links]) -> None:
    result, _ = demo
    text = result.index.read_text(encoding="utf-8")
    for r in result.models:
        x = LIBRARY[r.name].expected
        assert r.analysis.dof == x.dof and r.analysis.motion_type == x.motion_type
        assert f"<th>DOF (platform)</th><td>{x.dof} (literature {x.dof})</td>" in text
        for leg in r.analysis.legs:
            for d in leg.constraint_descriptions:
                assert d.text in text  # each wrench described
        assert (result.out / r.report).read_text(encoding="utf-8").startswith(r.analysis.mechanism.topology)
    four = next(r for r in result.models if r.name == "four-bar")
    # Sec. III-A: the spatial CGK count -2 fails the planar four-bar; the planar count (λ = 3) gives 1
    assert ("CGK count</th><td>spatial -2 (disagrees with the mobility 1); planar (λ = 3) 1 (agrees)"
            in text)
    assert text.count('literature values</th><td><span class="ok">yes</span></td></tr>') >= len(HEADLINE)
    assert four.validation_rows and four.validation_source == "storm_sim.validation._validation"


def test_deployable_four_bar_says_how_it_moves(demo: tuple[DemoResult, Links]) -> None:
    result, _ = demo
    r = next(r for r in result.models if r.name == "deployable-four-bar")
    text = result.index.read_text(encoding="utf-8")
    assert r.video_caption == "Deployment (Fig. 6)."
    assert any("150° (folded) to 30° (deployed)" in n for n in r.notes)
    assert "150° (folded) to 30° (deployed)" in text


def test_fallback_figures_without_the_validation_module(tmp_path: Path) -> None:
    cfg = DemoSettings(size=(160, 120), still_size=(160, 120), seconds=0.5, fps=8, validate_seconds=0.3,
                       seeds=(0,), gallery=False)
    result = run_demo(tmp_path, settings=cfg, names=("cable-2r",), use_validation=False)
    text = result.index.read_text(encoding="utf-8")
    assert "was not used" in text and not result.validation_module
    r = result.models[0]
    # an open chain: the loop gap is identically zero, said in words instead of an empty plot
    assert r.validation_source == "demo rollout" and len(r.plots) == 1 and len(r.flat) == 1
    assert "open chain" in r.flat[0][1] and "identically zero" in text
    for file, _, _ in r.plots:
        assert (tmp_path / file).is_file()
    # an open chain: the simulated end-link twist lies in the chain's twist system (to rounding)
    assert "largest twist residual" in r.validation_text
    residual = float(r.validation_text.split("largest twist residual ")[1].split(",")[0])
    assert residual < 1e-6


def test_plots_are_matplotlib_svgs_and_zero_lines_are_not_plotted(tmp_path: Path) -> None:
    x = np.linspace(0.0, 1.0, 5)
    plot = Plot("p", "a <title>", "t (s)", "r", [Series("one", x, 10.0 ** -np.arange(5.0)),
                                                 Series("two", x, np.zeros(5), "#000")], threshold=0.05)
    assert not is_identically_zero(plot)
    out = write_plot(plot, tmp_path / "p.svg")
    text = out.read_text(encoding="utf-8")
    assert "Matplotlib v" in text and "a &lt;title&gt;" in text
    root = ET.fromstring(text)
    assert root.tag.endswith("svg")
    flat = Plot("q", "gap", "t", "g", [Series("one", x, np.zeros(5)), Series("two", x, np.full(5, np.nan))])
    assert is_identically_zero(flat)
    tiny = Series("one", x, np.array([0, 0, 1e-300, 0, 0]))
    assert not is_identically_zero(Plot("r", "t", "t", "y", [tiny]))


def test_bad_arguments(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="names"):
        run_demo(tmp_path, names=("no-such-model",))
    f = tmp_path / "file.txt"
    f.write_text("x")
    with pytest.raises(ValueError, match="out"):
        run_demo(f)
