"""The page's further panels, each acting through :class:`storm_sim.gui.GuiApp`: editing joints and legs
(:mod:`storm_sim.gui._edit` on the mechanism XML, opened again), the MuJoCo validation and its video with
the overlays, a motion animation (the first actuated joint swept through its range and back), and the
exports (mechanism XML, JSON and CSV reports, a PNG from the renderer). Long jobs run on their own thread;
their failures are the page's message."""

from __future__ import annotations

import base64
import json
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

from storm_sim.gui import _edit
from storm_sim.gui._errors import error_text

#: Frames per second and seconds of the motion animation.
ANIMATION_FPS = 20.0
ANIMATION_SECONDS = 3.0
#: Simulated seconds and size of the validation video.
VIDEO_SECONDS = 2.0
VIDEO_SIZE = (480, 360)


def _in_thread(app: Any, job: Any) -> None:
    """Run ``job()`` on a new thread; an exception is the page's message."""
    def run() -> None:
        try:
            job()
        except Exception as error:  # the page's message; the server stays up
            app.set_message(error_text(error))

    threading.Thread(target=run, daemon=True, name="storm-gui-job").start()


class EditPanel:
    """Joint parameters (type, point, axis, pitch, actuated) and the joint and leg structure."""

    def __init__(self, app: Any) -> None:
        gui = app.server.gui
        self.app = app
        with gui.add_folder("Edit joints and legs", expand_by_default=False):
            self.joint = gui.add_dropdown("joint", ["-"])
            self.type = gui.add_dropdown("type", list(_edit.JOINT_TYPES), initial_value="R")
            self.point = gui.add_vector3("point", (0.0, 0.0, 0.0), step=0.001)
            self.axis = gui.add_vector3("axis / normal", (0.0, 0.0, 1.0), step=0.001)
            self.pitch = gui.add_number("pitch (H)", 0.0, step=0.001)
            self.actuated = gui.add_checkbox("actuated", False)
            self.apply = gui.add_button("apply")
            self.add_joint = gui.add_button("add joint after")
            self.remove_joint = gui.add_button("remove joint")
            self.add_leg = gui.add_button("add leg (copy)")
            self.remove_leg = gui.add_button("remove leg")
        self.joint.on_update(lambda _: self._fill())
        self.apply.on_click(lambda _: self._edit(self._edited))
        self.add_joint.on_click(lambda _: self._edit(lambda x, n: _edit.add_joint(x, n)))
        self.remove_joint.on_click(lambda _: self._edit(lambda x, n: _edit.remove_joint(x, n)))
        self.add_leg.on_click(lambda _: self._edit(lambda x, n: _edit.add_leg(x, n)))
        self.remove_leg.on_click(lambda _: self._edit(lambda x, n: _edit.remove_leg(x, n)))
        self.entries: dict[str, _edit.JointEntry] = {}

    def refresh(self, design: Any) -> None:
        """The joints of the mechanism now on the page."""
        try:
            entries = _edit.joints_of(design.xml)
        except Exception:  # a mechanism the XML writer cannot write: nothing to edit
            entries = []
        self.entries = {e.name: e for e in entries}
        names = list(self.entries) or ["-"]
        self.joint.options = names
        self.joint.value = names[0]
        self._fill()

    def _fill(self) -> None:
        e = self.entries.get(str(self.joint.value))
        if e is None:
            return
        self.type.value = e.type if e.type in _edit.JOINT_TYPES else "R"
        self.point.value = e.point
        self.axis.value = e.axis or (0.0, 0.0, 1.0)
        self.pitch.value = e.pitch
        self.actuated.value = e.actuated.strip().lower() == "true"

    def _edited(self, xml: str, name: str) -> str:
        return _edit.edit_joint(xml, name, type=str(self.type.value), point=self.point.value,
                                axis=self.axis.value, pitch=float(self.pitch.value),
                                actuated=bool(self.actuated.value))

    def _edit(self, change: Any) -> None:
        design, name = self.app.latest, str(self.joint.value)
        try:
            text = change(design.xml, name)
        except Exception as error:
            self.app.set_message(error_text(error))
            return
        self.app.open_text(text, f"{design.mechanism.name or 'mechanism'}-edited.xml")


class RunPanel:
    """The MuJoCo validation, its video with the overlays, and the motion animation."""

    def __init__(self, app: Any) -> None:
        gui = app.server.gui
        self.app = app
        with gui.add_folder("Simulate", expand_by_default=False):
            self.play = gui.add_button("play motion (first actuated joint)")
            self.validate = gui.add_button("validate in MuJoCo")
            self.video = gui.add_button("simulate video with overlays")
            self.result = gui.add_markdown("")
            self.player = gui.add_html("")
        self.play.on_click(lambda _: _in_thread(app, self.animate))
        self.validate.on_click(lambda _: _in_thread(app, self._validate))
        self.video.on_click(lambda _: _in_thread(app, self._video))

    def animate(self) -> None:
        """Sweep the first actuated slider from its start to the top of its range, to the bottom and back,
        through the worker (frames that arrive faster than the analysis are dropped)."""
        design = self.app.latest
        if not design.sliders:
            raise ValueError(f"{design.label}: no actuated joint to move")
        s = design.sliders[0]
        n = max(2, int(ANIMATION_FPS * ANIMATION_SECONDS))
        path = s.value + np.concatenate([np.linspace(0, s.upper - s.value, n // 4),
                                         np.linspace(s.upper - s.value, s.lower - s.value, n // 2),
                                         np.linspace(s.lower - s.value, 0, n // 4)])
        values = [t.value for t in design.sliders]
        for v in path:
            if self.app.latest is not design:
                return
            values[0] = float(v)
            self.app.request(values)
            time.sleep(1.0 / ANIMATION_FPS)
        self.app.set_slider(0, float(path[-1]))

    def _validate(self) -> None:
        from storm_sim.validation import validate

        design = self.app.latest
        self.result.content = "validating in MuJoCo ..."
        v = validate(design.sim, name=design.mechanism.name or design.label)
        lines = [f"**validation: {v.verdict}**"]
        lines += [f"- {'pass' if c.passed else 'FAIL'} {c.name}: predicted {c.predicted}; "
                  f"observed {c.observed}" for c in v.checks]
        self.result.content = "\n".join(lines)

    def _video(self) -> None:
        from storm_sim.render import simulate_video

        design = self.app.latest
        self.result.content = "simulating and rendering ..."
        with tempfile.TemporaryDirectory() as folder:
            out = Path(folder, "video.mp4")
            simulate_video(design.sim, out, seconds=VIDEO_SECONDS, size=VIDEO_SIZE, space=design.space,
                           progress=False)
            data = base64.b64encode(out.read_bytes()).decode("ascii")
        self.player.content = (f'<video controls autoplay loop muted width="{VIDEO_SIZE[0]}" '
                               f'src="data:video/mp4;base64,{data}"></video>')
        self.result.content = f"video: {VIDEO_SECONDS:g} s simulated under random actuation"


class ExportPanel:
    """Downloads of the mechanism XML, the analysis as JSON and CSV, and a PNG from the renderer."""

    def __init__(self, app: Any) -> None:
        gui = app.server.gui
        self.app = app
        with gui.add_folder("Export", expand_by_default=False):
            buttons = {"mechanism XML": self._xml, "report JSON": self._json, "report CSV": self._csv,
                       "PNG (renderer)": self._png}
            for label, make in buttons.items():
                gui.add_button(label).on_click(lambda event, m=make: self._send(event, m))

    def _send(self, event: Any, make: Any) -> None:
        def job() -> None:
            name, content = make()
            event.client.send_file_download(name, content, save_immediately=True)

        _in_thread(self.app, job)

    def _stem(self) -> str:
        d = self.app.latest
        return (d.mechanism.name or "mechanism").replace(" ", "-")

    def _xml(self) -> tuple[str, bytes]:
        return f"{self._stem()}.xml", self.app.latest.xml.encode()

    def _analysis(self) -> Any:
        snap = self.app.snapshot
        if snap is None:
            raise ValueError("export: nothing analysed yet")
        return snap.analysis

    def _json(self) -> tuple[str, bytes]:
        from storm_core.io import analysis_dict

        return f"{self._stem()}.json", json.dumps(analysis_dict(self._analysis()), indent=2).encode()

    def _csv(self) -> tuple[str, bytes]:
        from storm_core.io import analysis_csv

        return f"{self._stem()}.csv", analysis_csv(self._analysis()).encode()

    def _png(self) -> tuple[str, bytes]:
        from storm_sim.render import render_mechanism

        snap = self.app.snapshot
        design = self.app.design
        if snap is None or design is None:
            raise ValueError("export: nothing analysed yet")
        with tempfile.TemporaryDirectory() as folder:
            out = Path(folder, "still.png")
            render_mechanism(design.sim, out, q=snap.q, space=design.space)
            return f"{self._stem()}.png", out.read_bytes()
