"""The page: a viser server's scene and panel for one :class:`Design` at a time.

The panel: the mechanism (a library dropdown, a file path to open, an upload), the screw systems to show
(STORM Table I colours), one slider per actuated joint, the readouts (DOF, motion type, singularity
margin) and a message line. Every slider change goes to one :class:`LatestWorker`, which closes the loops,
analyses and redraws for the latest slider state only; a failure is the message line, and the previous
state stays on the page.
"""

from __future__ import annotations

import os
import tempfile
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from storm_sim.gui._drawing import Drawing, vertex_colors
from storm_sim.gui._errors import error_text
from storm_sim.gui._panels import EditPanel, ExportPanel, RunPanel
from storm_sim.gui._state import SHOWN, SYSTEMS, Design, Snapshot
from storm_sim.gui._worker import LatestWorker

#: Opacity of the moving links (the base stays opaque), so that screw axes inside them show.
LINK_OPACITY = 0.5
#: Camera direction from the model centre, in model extents.
CAMERA_OFFSET = np.array([0.55, -0.75, 0.42])
#: Placeholder of the library dropdown while a file is shown.
NO_ENTRY = "(a file)"


@dataclass
class _Request:
    design: Design
    values: tuple[float, ...]
    submitted: float = field(default_factory=time.perf_counter)


class GuiApp:
    """The page of a running ``viser.ViserServer`` (see the module docstring).

    ``design``: the mechanism shown; ``snapshot``: the state on the page; ``message``: the last error
    ("" after a good update); ``updates``: scene updates sent; ``latency``: seconds from the last slider
    change handed over to its scene update sent (the benchmark's server-side figure).
    """

    def __init__(self, server: Any, design: Design, *, package_paths: tuple[str, ...] = (),
                 allow_outside: bool = False) -> None:
        self.server = server
        self.package_paths = package_paths
        self.allow_outside = allow_outside
        self.shown = set(SHOWN)
        self.design: Design | None = None
        self.latest: Design = design
        self.snapshot: Snapshot | None = None
        self.message = ""
        self.updates = 0
        self.latency = float("nan")
        self._lock = threading.Lock()
        self._geoms: list[Any] = []
        self._screws: dict[str, list[tuple[str, Any]]] = {k: [] for k in SYSTEMS}
        self._sliders: list[Any] = []
        self._upload_dir = tempfile.mkdtemp(prefix="storm-gui-")
        server.scene.set_up_direction("+z")
        # plain lights, no shadows and no environment map: both costly on software WebGL (no GPU)
        server.scene.configure_default_lights(True, cast_shadow=False)
        server.scene.configure_environment_map(None)
        server.scene.add_light_ambient("/light/ambient", intensity=1.2)
        self._build_panel(design)
        self.edit = EditPanel(self)
        self.run = RunPanel(self)
        self.export = ExportPanel(self)
        self.worker: LatestWorker[_Request] = LatestWorker(self._run, self._failed)
        self._show(design)

    # ---- the panel ---------------------------------------------------------------------------
    def _build_panel(self, design: Design) -> None:
        from storm_core.io import registered_names

        gui = self.server.gui
        with gui.add_folder("Mechanism"):
            names = [NO_ENTRY, *registered_names()]
            first = design.label if design.label in names else NO_ENTRY
            self.library = gui.add_dropdown("library", names, initial_value=first)
            self.path = gui.add_text("file", design.label if design.label not in names else "")
            self.open_button = gui.add_button("open file")
            self.upload = gui.add_upload_button("upload file")
            self.title = gui.add_markdown("")
        with gui.add_folder("Screw systems"):
            self.toggles = {k: gui.add_checkbox(label, k in self.shown) for k, label in SYSTEMS.items()}
            self.patterns = gui.add_checkbox("as patterns (Table III)", True,
                                             hint="a classified system as its pattern (a fan in its plane, "
                                                  "a star through its point ...); off: its basis")
        self.joints_folder = gui.add_folder("Actuated joints")
        self.readout = gui.add_markdown("")
        self.status = gui.add_markdown("")
        self.library.on_update(lambda _: self._picked())
        self.open_button.on_click(lambda _: self.open(str(self.path.value).strip()))
        self.upload.on_upload(lambda _: self._uploaded())
        for key, box in self.toggles.items():
            box.on_update(lambda _, k=key: self._toggle(k))
        self.patterns.on_update(lambda _: self._redraw())

    def _rebuild_sliders(self, design: Design) -> None:
        for s in self._sliders:
            s.remove()
        self._sliders = []
        with self.joints_folder:
            for s in design.sliders:
                h = self.server.gui.add_slider(s.name, min=s.lower, max=s.upper, step=s.step,
                                               initial_value=s.value)
                h.on_update(lambda _, d=design: self.move(d))
                self._sliders.append(h)
        self.title.content = (f"**{design.mechanism.name or design.label}**: {design.mechanism.topology}, "
                              f"{len(design.mechanism.legs)} leg(s), {design.mechanism.n_joints} joints, "
                              f"{len(design.sliders)} actuated")
        if design.note:
            self.title.content += f"\n\n{design.note}"

    # ---- actions ----------------------------------------------------------------------------
    def set_message(self, text: str) -> None:
        self.message = text
        self.status.content = f"**error:** {text}" if text else ""

    def open(self, source: str) -> bool:
        """Open ``source`` (a registered name or a file path) and show it; on failure the message line says
        why and the mechanism on the page stays. Whether it opened."""
        if not source:
            self.set_message("file: give the path of a mechanism XML, URDF, SDF or MJCF file")
            return False
        try:
            design = Design.open(source, package_paths=self.package_paths, allow_outside=self.allow_outside)
        except Exception as error:  # any failure is the page's message; the server stays up
            self.set_message(error_text(error))
            return False
        self._show(design)
        return True

    def _picked(self) -> None:
        name = str(self.library.value)
        if name != NO_ENTRY and (self.latest.label != name):
            self.open(name)

    def _uploaded(self) -> None:
        f = self.upload.value
        name = os.path.basename(f.name) or "upload.xml"
        path = os.path.join(self._upload_dir, name)
        with open(path, "wb") as out:
            out.write(f.content)
        self.path.value = path
        self.open(path)

    def open_text(self, xml: str, filename: str) -> bool:
        """Open the mechanism XML text ``xml`` (an edit) as the file ``filename`` in the page's folder."""
        path = os.path.join(self._upload_dir, os.path.basename(filename))
        with open(path, "w", encoding="utf-8") as out:
            out.write(xml)
        if self.open(path):
            self.path.value = path
            return True
        return False

    def set_slider(self, index: int, value: float) -> None:
        """Put slider ``index`` of the page at ``value`` (its change re-analyses as a user's would)."""
        self._sliders[index].value = value

    def _show(self, design: Design) -> None:
        with self._lock:
            self.latest = design
        self._rebuild_sliders(design)
        self.edit.refresh(design)
        self.worker.submit(_Request(design, tuple(s.value for s in design.sliders)))

    def move(self, design: Design) -> None:
        """A slider of ``design`` moved: hand the slider state to the worker (the UI thread never waits)."""
        if design is self.latest:
            self.request([float(s.value) for s in self._sliders])

    def request(self, values: Sequence[float]) -> None:
        """Hand the slider state ``values`` of the mechanism on the page to the worker, as a slider change
        does (only the latest one waiting is analysed)."""
        self.worker.submit(_Request(self.latest, tuple(float(v) for v in values)))

    def _toggle(self, key: str) -> None:
        if self.toggles[key].value:
            self.shown.add(key)
        else:
            self.shown.discard(key)
        with self._lock:
            snap = self.snapshot
        if snap is not None and key in self.shown and key not in snap.systems:
            self.request(snap.values.tolist())  # drawn with the next analysis
        elif snap is not None:
            with self.server.atomic():
                self._draw_system(key, snap.systems[key] if key in self.shown else Drawing((), ()))

    def _redraw(self) -> None:
        """Draw the state on the page again (the pattern toggle changed): with the next analysis."""
        with self._lock:
            snap, design = self.snapshot, self.design
        if snap is not None and design is self.latest:
            self.request(snap.values.tolist())

    # ---- the worker's side ------------------------------------------------------------------
    def _run(self, request: _Request) -> None:
        design = request.design
        if design is not self.latest:
            return
        start = self.snapshot.q if (self.snapshot is not None and design is self.design) else None
        snap = design.snapshot(request.values, start, frozenset(self.shown), bool(self.patterns.value))
        with self.server.atomic():
            if design is not self.design:
                self._place_geoms(design)
            self._pose(snap)
            for key in SYSTEMS:
                self._draw_system(key, snap.systems.get(key, Drawing((), ())) if key in self.shown
                                  else Drawing((), ()))
            self.readout.content = snap.readout()
            self.set_message("")
        self.server.flush()
        with self._lock:
            self.design, self.snapshot = design, snap
            self.updates += 1
            self.latency = time.perf_counter() - request.submitted

    def _failed(self, request: _Request, error: BaseException) -> None:
        self.set_message(error_text(error))

    def _place_geoms(self, design: Design) -> None:
        for h in self._geoms:
            h.remove()
        scene = self.server.scene
        self._geoms = []
        for k, g in enumerate(design.geoms):
            rgb = tuple(int(round(255 * c)) for c in g.rgba[:3])
            opacity = min(g.rgba[3], LINK_OPACITY) if g.moving else g.rgba[3]
            self._geoms.append(scene.add_mesh_simple(f"/mechanism/geom{k}", g.vertices, g.faces, color=rgb,
                                                     opacity=None if opacity >= 1.0 else opacity,
                                                     side="double", cast_shadow=False, receive_shadow=False))
        eye = design.centre + design.scale * CAMERA_OFFSET
        self.server.initial_camera.position = tuple(eye)
        self.server.initial_camera.look_at = tuple(design.centre)
        for client in self.server.get_clients().values():
            client.camera.position = tuple(eye)
            client.camera.look_at = tuple(design.centre)

    def _pose(self, snap: Snapshot) -> None:
        for h, p, q in zip(self._geoms, snap.positions, snap.quaternions, strict=True):
            h.position = tuple(p)
            h.wxyz = tuple(q)

    def _draw_system(self, key: str, d: Drawing) -> None:
        """Draw system ``key`` as ``d``: the scene nodes already there get the new shapes (the browser keeps
        their materials: no shader is compiled again), missing ones are added, extra ones hidden."""
        scene = self.server.scene
        slots = self._screws[key]
        used = 0
        for ln in d.lines:
            h = slots[used] if used < len(slots) and slots[used][0] == "lines" else None
            if h is None:
                node = scene.add_line_segments(f"/screws/{key}/part{len(slots)}", ln.points,
                                               vertex_colors(ln.colors), thickness=ln.width,
                                               thickness_units="screen")
                slots.insert(used, ("lines", node))
            else:
                node = h[1]
                node.points, node.colors = ln.points, vertex_colors(ln.colors)
                node.thickness, node.visible = ln.width, True
            used += 1
        for tri in d.triangles:
            opacity = None if tri.opacity >= 1.0 else tri.opacity
            h = slots[used] if used < len(slots) and slots[used][0] == "faces" else None
            if h is None:
                node = scene.add_mesh_simple(f"/screws/{key}/part{len(slots)}", tri.vertices, tri.faces,
                                             color=tri.color, opacity=opacity, side="double",
                                             cast_shadow=False, receive_shadow=False)
                slots.insert(used, ("faces", node))
            else:
                node = h[1]
                node.vertices, node.faces = tri.vertices, tri.faces
                node.color, node.opacity, node.visible = tri.color, opacity, True
            used += 1
        for _, node in slots[used:]:
            node.visible = False

    def close(self) -> None:
        """Stop the worker (the server is the caller's)."""
        self.worker.stop()
