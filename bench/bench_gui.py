"""Benchmark: the time from a slider change to the updated screws on the page (``storm gui``, issue 15).

* ``server``: a :class:`storm_sim.gui.GuiServer` in this process (127.0.0.1, any free port) showing the
  model; ``--n`` slider states along the first actuated joint, each handed over as a slider change is
  (:meth:`GuiApp.request`) once the previous one is on the page. The figure is the time from the hand-over
  to the scene update sent (loops closed, analysed, the systems shown drawn with the renderer's glyphs,
  link poses and readouts, flushed to the websocket). Baselines in the same run, same states:
  :meth:`Design.snapshot` alone (closing, analysis and all five systems drawn, nothing sent), the same
  with every system drawn as its basis (``patterns=False``: no classification, the page's default is the
  Table III patterns) and the bare ``storm_core.analyze`` of the closed configurations.
* ``drag``: ``--drag`` slider states handed over back to back, faster than they can be analysed (a fast
  drag): how many were analysed and dropped (the worker keeps only the latest), and the time until the last
  one is on the page.
* ``browser`` (when Debian's chromium and Playwright are installed; ``--no-browser`` skips it): the page of
  a three-joint wrist in headless chromium (software WebGL); a key press on the pitch slider, which moves
  the wrist between DOF 2 and 3, until the browser shows the new DOF (readout and screws travel in one
  batch); median over ``--presses`` presses.

Usage: ``python bench/bench_gui.py [--model 3-rps] [--n 40] [--drag 100] [--presses 10] [--quick]
[--no-browser]``. Measures the installed package.
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402

WRIST = """<?xml version="1.0" encoding="utf-8"?>
<mechanism version="1" name="wrist" topology="serial">
  <leg name="chain">
    <joint type="R" name="yaw" point="0 0 -0.3" axis="0 0 1" actuated="true"/>
    <joint type="R" name="pitch" point="0 0 0" axis="1 0 0" actuated="true"/>
    <joint type="R" name="roll" point="0 0 0.3" axis="0 0 1" actuated="true"/>
  </leg>
</mechanism>
"""


def _ms(xs: list[float]) -> str:
    a = 1e3 * np.array(xs)
    return f"median {np.median(a):.2f} ms, p90 {np.percentile(a, 90):.2f} ms"


def _path(gui, n: int) -> list[list[float]]:
    """``n`` slider states: every slider together from its start value over a quarter of its range each
    way (clipped to the range), or an eighth, a sixteenth, when a state of the wider path does not
    assemble (the Delta's hips at a quarter of theirs reach a pose where the loops do not close)."""
    design = gui.app.latest
    for frac in (0.25, 0.125, 0.0625):
        states = [[min(s.upper, max(s.lower, s.value + frac * t * (s.upper - s.lower)))
                   for s in design.sliders] for t in np.linspace(-1.0, 1.0, n)]
        try:
            for v in states:
                design.closed(v)
        except ValueError:
            continue
        return states
    raise SystemExit("bench_gui: no slider path around the start values assembles")


def server_side(model: str, n: int, drag: int) -> None:
    from storm_core import analyze
    from storm_sim.gui import GuiServer

    with GuiServer(model, port=0) as gui:
        app = gui.app
        assert app.worker.idle(60)
        design = app.latest
        states = _path(gui, n)
        latencies, snaps, bases, bare = [], [], [], []
        q = None
        for v in states:
            app.request(v)
            assert app.worker.idle(60), "no scene update within 60 s"
            if app.message:
                raise SystemExit(f"bench_gui: {model}: {app.message}")
            latencies.append(app.latency)
        for v in states:  # the baselines, same states, after the page's run
            t0 = time.perf_counter()
            snap = design.snapshot(v, q)
            snaps.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            design.snapshot(v, q, patterns=False)
            bases.append(time.perf_counter() - t0)
            q = snap.q
            t0 = time.perf_counter()
            analyze(design.mechanism, snap.q, space=design.space)  # type: ignore[arg-type]
            bare.append(time.perf_counter() - t0)
        med, base = float(np.median(latencies)), float(np.median(bare))
        print(f"server   {model}: slider change -> scene update sent: {_ms(latencies)} (n={n})")
        print(f"         baselines: Design.snapshot {_ms(snaps)}; bare analyze {_ms(bare)}; "
              f"update / bare analyze = {med / base:.0f}x")
        print(f"         Design.snapshot with bases (patterns off) {_ms(bases)}; with patterns / bases = "
              f"{np.median(snaps) / np.median(bases):.2f}x")
        handled, dropped = app.worker.handled, app.worker.dropped
        t0 = time.perf_counter()
        for v in _path(gui, drag):
            app.request(v)
        assert app.worker.idle(60)
        last = time.perf_counter() - t0
        print(f"drag     {model}: {drag} states back to back: {app.worker.handled - handled} analysed, "
              f"{app.worker.dropped - dropped} dropped (stale), the last on the page after "
              f"{1e3 * last:.0f} ms")


def browser_side(presses: int) -> None:
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        chromium = None
    if chromium is None:
        print("browser  skipped: needs Debian's chromium and Playwright")
        return
    from storm_sim.gui import GuiServer

    folder = Path(tempfile.mkdtemp(prefix="bench-gui-"))
    (folder / "wrist.xml").write_text(WRIST)
    with GuiServer(str(folder / "wrist.xml"), port=0) as gui, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=["--use-angle=swiftshader",
                                                                    "--enable-unsafe-swiftshader",
                                                                    "--no-sandbox"])
        page = browser.new_page(viewport={"width": 900, "height": 620})
        page.set_default_timeout(60_000)
        t0 = time.perf_counter()
        page.goto(gui.url)
        page.wait_for_function("document.body.innerText.includes('DOF 2')")
        load = time.perf_counter() - t0
        thumb = page.locator("xpath=//label[normalize-space()='pitch']/ancestor::div"
                             "[contains(@class, 'mantine-Flex-root')][1]//*[@role='slider']").first
        thumb.focus()
        page.screenshot()  # the first frame compiles the shaders (software WebGL: seconds): not timed
        times = []
        for k in range(presses + 2):
            key, dof = ("ArrowRight", 3) if k % 2 == 0 else ("ArrowLeft", 2)
            t0 = time.perf_counter()
            thumb.press(key)
            page.wait_for_function(f"document.body.innerText.includes('DOF {dof}')", polling=20)
            times.append(time.perf_counter() - t0)
        times = times[2:]  # the first two presses draw new nodes (shaders again): not timed
        browser.close()
    shutil.rmtree(folder, ignore_errors=True)
    print(f"browser  wrist: key press on a slider -> new DOF shown in chromium: {_ms(times)} (n={presses}); "
          f"page load {load:.1f} s")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default="3-rps")
    parser.add_argument("--n", type=int, default=40)
    parser.add_argument("--drag", type=int, default=100)
    parser.add_argument("--presses", type=int, default=10)
    parser.add_argument("--quick", action="store_true", help="a few states only (smoke test)")
    parser.add_argument("--no-browser", action="store_true")
    args = parser.parse_args(argv)
    if args.quick:
        args.n, args.drag, args.presses = 5, 10, 2
    print(f"bench_gui: python {sys.version.split()[0]}, {os.cpu_count()} CPUs, load "
          f"{os.getloadavg()[0]:.1f}")
    server_side(args.model, args.n, args.drag)
    if not args.no_browser:
        browser_side(args.presses)
    return 0


if __name__ == "__main__":
    sys.exit(main())
