"""The page's further panels, each acting through :class:`storm_sim.gui.GuiApp`: editing joints and legs
(:mod:`storm_sim.gui._edit` on the mechanism XML, opened again), the MuJoCo validation and its video with
the overlays (the validation's own run), a motion animation (every actuated joint along the predicted
platform freedoms, the loops closed at every frame), and the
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

from storm_sim.gui import _edit
from storm_sim.gui._errors import error_text
from storm_sim.gui._simulate import (
    MAX_RUN_SECONDS,
    MAX_RUNS,
    freedom_path,
    page_excitation,
    validation_frames,
    validation_markdown,
)

#: Frames per second and seconds of the motion animation.
ANIMATION_FPS = 20.0
ANIMATION_SECONDS = 3.0
#: Frames per simulated second and size of the validation video.
VIDEO_FPS = 20.0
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
    """Joint parameters (type, point, every direction of the type, pitch, actuated) and the joint and leg
    structure. The direction widgets follow the type (:data:`storm_sim.gui._edit.AXIS_LABELS`: one for R,
    P, H, C; two for U; three for S; normal and in-plane u for E); switching the type keeps the user's
    directions and shows the proposed new ones (:func:`storm_sim.gui._edit.retyped_axes`)."""

    def __init__(self, app: Any) -> None:
        gui = app.server.gui
        self.app = app
        with gui.add_folder("Edit joints and legs", expand_by_default=False):
            self.joint = gui.add_dropdown("joint", ["-"])
            self.type = gui.add_dropdown("type", list(_edit.JOINT_TYPES), initial_value="R")
            self.point = gui.add_vector3("point", (0.0, 0.0, 0.0), step=0.001)
            self.axes = [gui.add_vector3(f"direction {k + 1}", (0.0, 0.0, 1.0), step=0.001) for k in range(3)]
            self.pitch = gui.add_number("pitch (H)", 0.0, step=0.001)
            self.actuated = gui.add_checkbox("actuated", False)
            self.apply = gui.add_button("apply")
            self.add_joint = gui.add_button("add joint after")
            self.remove_joint = gui.add_button("remove joint")
            self.add_leg = gui.add_button("add leg (copy)")
            self.remove_leg = gui.add_button("remove leg")
        self.kind = "R"
        self._show_kind("R")
        self.joint.on_update(lambda _: self._fill())
        self.type.on_update(lambda _: self._retype())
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

    def _show_kind(self, kind: str) -> None:
        """The direction widgets of type ``kind``: labelled, shown; the others hidden; pitch for H only."""
        labels = _edit.AXIS_LABELS[kind]
        for k, widget in enumerate(self.axes):
            widget.visible = k < len(labels)
            if k < len(labels):
                widget.label = labels[k]
        self.pitch.visible = kind == "H"

    def _set_axes(self, axes: Any) -> None:
        for widget, a in zip(self.axes, axes, strict=False):
            widget.value = tuple(float(x) for x in a)

    def _fill(self) -> None:
        e = self.entries.get(str(self.joint.value))
        if e is None:
            return
        kind = e.type if e.type in _edit.JOINT_TYPES else "R"
        self.kind = kind  # first: the type widget's callback sees no switch
        self.type.value = kind
        self._show_kind(kind)
        self.point.value = e.point
        self._set_axes(e.axes)
        self.pitch.value = e.pitch
        self.actuated.value = e.actuated.strip().lower() == "true"

    def _retype(self) -> None:
        """The type widget changed: keep the directions the user had, propose the missing ones, show them."""
        kind = str(self.type.value)
        if kind == self.kind or kind not in _edit.AXIS_LABELS:
            return
        shown = [w.value for w in self.axes[:len(_edit.AXIS_LABELS[self.kind])]]
        self.kind = kind
        self._set_axes(_edit.retyped_axes(shown, kind))
        self._show_kind(kind)

    def axes_shown(self) -> list[tuple[float, ...]]:
        """The directions in the widgets the current type shows."""
        return [tuple(float(x) for x in w.value) for w in self.axes[:len(_edit.AXIS_LABELS[self.kind])]]

    def _edited(self, xml: str, name: str) -> str:
        return _edit.edit_joint(xml, name, type=str(self.type.value), point=self.point.value,
                                axes=self.axes_shown(), pitch=float(self.pitch.value),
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
    """The MuJoCo validation (run length, excitation seed and runs as widgets; its verdict per check and
    the video of its first simulated run with the overlays) and the motion animation along the predicted
    platform freedoms."""

    def __init__(self, app: Any) -> None:
        gui = app.server.gui
        self.app = app
        with gui.add_folder("Simulate", expand_by_default=False):
            self.play = gui.add_button("play motion (platform freedoms)")
            self.seconds = gui.add_number("run length (s)", 2.0, min=0.05, max=MAX_RUN_SECONDS, step=0.05,
                                          hint="simulated seconds of each validation run")
            self.seed = gui.add_number("excitation seed", 0, min=0, step=1,
                                       hint="seed of the first run's random excitation (the video's run)")
            self.runs = gui.add_number("runs", 2, min=1, max=MAX_RUNS, step=1,
                                       hint="validation runs, seeds counted up from the excitation seed")
            self.plan = gui.add_markdown(self.plan_text())
            self.validate = gui.add_button("validate in MuJoCo (with its video)")
            self.result = gui.add_markdown("")
            self.player = gui.add_html("")
        for widget in (self.seconds, self.seed, self.runs):
            widget.on_update(lambda _: setattr(self.plan, "content", self.plan_text()))
        self.play.on_click(lambda _: _in_thread(app, self.animate))
        self.validate.on_click(lambda _: _in_thread(app, self._validate))

    def plan_text(self) -> str:
        """The validation the widgets ask for, as the server holds it (or what is wrong with them)."""
        try:
            ex = page_excitation(self.seconds.value, self.seed.value, self.runs.value)
        except ValueError as error:
            return str(error)
        seeds = ", ".join(str(s) for s in ex.seeds)
        return f"to run: {len(ex.seeds)} run(s) of {ex.seconds:g} s, seed(s) {seeds}"

    def animate(self) -> None:
        """Move every actuated joint along the predicted platform freedoms from the pose on the page, up,
        down and back (:func:`storm_sim.gui._simulate.freedom_path`, the loops closed at every frame),
        through the worker (frames that arrive faster than the analysis are dropped)."""
        design, snap = self.app.latest, self.app.snapshot
        if not design.sliders:
            raise ValueError(f"{design.label}: no actuated joint to move")
        q = snap.q if snap is not None and self.app.design is design else design.q0
        values, _ = freedom_path(design, q, int(ANIMATION_FPS * ANIMATION_SECONDS))
        for v in values:
            if self.app.latest is not design:
                return
            self.app.request(v.tolist())
            time.sleep(1.0 / ANIMATION_FPS)
        for i, v in enumerate(values[-1]):
            self.app.set_slider(i, float(v))

    def _validate(self) -> None:
        from storm_sim.render import replay_video
        from storm_sim.validation import validate

        design = self.app.latest
        excitation = page_excitation(self.seconds.value, self.seed.value, self.runs.value)
        self.result.content = "validating in MuJoCo ..."
        v = validate(design.sim, excitation, name=design.mechanism.name or design.label)
        table = validation_markdown(v)
        self.result.content = table + "\n\nrendering the validation's run ..."
        frames = validation_frames(v, VIDEO_FPS)
        with tempfile.TemporaryDirectory() as folder:
            out = Path(folder, "video.mp4")
            replay_video(design.sim, out, frames, fps=VIDEO_FPS, size=VIDEO_SIZE, space=design.space,
                         progress=False)
            data = base64.b64encode(out.read_bytes()).decode("ascii")
        self.player.content = (f'<video controls autoplay loop muted width="{VIDEO_SIZE[0]}" '
                               f'src="data:video/mp4;base64,{data}"></video>')
        seconds = (frames.shape[0] - 1) / VIDEO_FPS
        seed = v.observation.excitation.seeds[0]
        self.result.content = (table + f"\n\nvideo: the validation's run (seed {seed}, {seconds:.3g} s "
                               "simulated) with the overlays")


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
