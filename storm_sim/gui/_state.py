"""What the page shows, computed away from the browser: a :class:`Design` (a mechanism opened from the
library or a file, with its MuJoCo model, the sliders of its actuated joints and its view) and, for each
slider state, a :class:`Snapshot` (the closed configuration, the analysis readouts, the screw systems as
drawings and the links' poses). Plain NumPy, storm_core and storm_sim; no browser."""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt

from storm_core import Analysis, analyze
from storm_sim.gui._drawing import Drawing, drawing
from storm_sim.gui._shapes import GeomMesh, geom_meshes, geom_poses
from storm_sim.render import (
    MechanismScene,
    OverlayStyle,
    SceneOptions,
    ScrewOverlay,
    analysis_overlays,
    build_primitives,
)

FloatArray = npt.NDArray[np.float64]

#: The screw systems the page draws (key -> label), STORM Table I colours: red wrenches, black twists,
#: blue joint screws.
SYSTEMS: dict[str, str] = {
    "leg_constraints": "leg constraints (wrenches)",
    "platform_twists": "platform freedoms (twists)",
    "platform_constraints": "platform constraints (wrenches)",
    "actuation": "actuation wrenches",
    "joints": "joint screws",
}
#: The systems shown when a mechanism is opened.
SHOWN: frozenset[str] = frozenset({"leg_constraints", "platform_twists"})
#: Slider half-range where a joint has no limits: radians for R and H, model extents for P.
ROTATION_RANGE = math.pi
TRANSLATION_RANGE = 0.25
#: Slider steps per range.
SLIDER_STEPS = 400
#: Line widths in the browser, relative to the renderer's (pixels at 480 image rows).
LINE_SCALE = 1.6


@dataclass(frozen=True)
class Slider:
    """One actuated coordinate: its ``name``, ``index`` in ``q``, range and start ``value``, ``step``."""

    name: str
    index: int
    lower: float
    upper: float
    value: float
    step: float


@dataclass(frozen=True)
class Snapshot:
    """The page at one slider state: ``values`` of the sliders, the closed configuration ``q (nq,)``, the
    analysis readouts (DOF, motion type ``nTmR``, mobility; the rank margins: the smallest kept relative
    singular value of the platform freedom decision, which goes to zero at a singularity, the largest
    dropped one, and the same for the actuation decision), ``systems`` (key of :data:`SYSTEMS` -> its
    drawing), the links' poses (``positions (n, 3)``, ``quaternions (n, 4)`` w-first, in
    :attr:`Design.geoms` order) and the ``seconds`` it took."""

    values: FloatArray
    q: FloatArray
    dof: int
    motion_type: str
    mobility: int
    platform_margin: float
    platform_dropped: float
    actuation_margin: float
    actuation_singular: bool
    near_singular: bool
    closure_error: float
    systems: Mapping[str, Drawing]
    positions: FloatArray
    quaternions: FloatArray
    seconds: float = field(compare=False)
    analysis: Analysis | None = field(default=None, compare=False, repr=False)

    def readout(self) -> str:
        """The readout panel (Markdown)."""
        sing = "**singular**" if self.actuation_singular else "regular"
        near = " (near a rank decision)" if self.near_singular else ""
        return (f"**DOF {self.dof}** · motion **{self.motion_type}** · mobility {self.mobility}\n\n"
                f"singularity margin: platform {self.platform_margin:.3g} (largest dropped "
                f"{self.platform_dropped:.1e}), actuation "
                f"{self.actuation_margin:.3g} ({sing}){near}\n\n"
                f"closure error {self.closure_error:.1e} · analysed in {1e3 * self.seconds:.1f} ms")


def _rows(descriptions: Sequence[Any]) -> FloatArray:
    return np.array([d.coords for d in descriptions], dtype=float).reshape(-1, 6)


class Design:
    """A mechanism opened for the page: ``model`` (a :class:`storm_core.io.ImportedModel`), its MuJoCo
    model ``sim`` (the renderer's geometry), ``geoms`` (the visible links as meshes), ``sliders`` (one per
    actuated coordinate), ``space`` (of the CGK count), and the scene ``scale`` and ``centre``.
    :meth:`snapshot` is called from one thread at a time (it reuses one ``MjData``)."""

    def __init__(self, model: Any, label: str, space: str = "spatial") -> None:
        from storm_sim.model import build_sim

        self.model = model
        self.label = label
        self.space = space
        self.mechanism = model.mechanism
        visuals = getattr(model, "visuals", None) or None
        #: Why the file's meshes are not drawn ("" when they are, or there are none): capsules instead.
        self.note = ""
        try:
            self.sim = build_sim(self.mechanism, visuals=visuals)
        except (ValueError, OSError) as error:  # a mesh the model compiler refuses: the capsules instead
            if visuals is None:
                raise
            self.note = f"meshes not drawn ({' '.join(str(error).split())}): capsules instead"
            self.sim = build_sim(self.mechanism)
        self.data = self.sim.make_data()
        scene = MechanismScene(self.sim, space=space)
        self.scale = scene.scale
        self.centre = scene.centre
        self.view = scene.view
        self.geoms: list[GeomMesh] = geom_meshes(self.sim.model)
        self.q0 = np.array(self.sim.q0, dtype=float)
        self.sliders = tuple(self._slider(int(i)) for i in self.mechanism.actuated_indices)
        self.style = OverlayStyle()
        self.options = SceneOptions(planes=False)

    @classmethod
    def open(cls, source: str, *, package_paths: Sequence[str] = (), allow_outside: bool = False) -> Design:
        """The design of ``source``: a registered model's name or a mechanism XML, URDF, SDF or MJCF file
        (a ``ValueError`` / ``OSError`` naming the file and the problem otherwise)."""
        from storm_core.io import registered_space
        from storm_sim.app._models import open_model

        args = argparse.Namespace(model=source, tip=None, base=None, package_paths=list(package_paths),
                                  allow_outside_paths=allow_outside)
        model = open_model(args)
        return cls(model, source, registered_space(source) or "spatial")

    def _slider(self, index: int) -> Slider:
        c = self.mechanism.coordinates[index]
        v = float(self.q0[index])
        half = ROTATION_RANGE if c.kind in ("R", "H") else TRANSLATION_RANGE * self.scale
        lo = max(float(c.lower), v - half)
        hi = min(float(c.upper), v + half)
        if not hi > lo:
            lo, hi = v - half, v + half
        return Slider(c.name, index, lo, hi, v, (hi - lo) / SLIDER_STEPS)

    @cached_property
    def xml(self) -> str:
        """The mechanism as mechanism XML text (what the editor changes and the export writes)."""
        from storm_core import save_mechanism

        with tempfile.TemporaryDirectory() as folder:
            return save_mechanism(self.mechanism, Path(folder, "mechanism.xml")).read_text(encoding="utf-8")

    # ---- one slider state -> what the page shows ------------------------------------------------
    def closed(self, values: Sequence[float], start: FloatArray | None = None) -> FloatArray:
        """The configuration with the actuated coordinates at ``values`` and the loops closed from
        ``start`` (default: the assembled configuration); a ``ValueError`` if they do not close."""
        mech = self.mechanism
        q = np.array(self.q0 if start is None else start, dtype=float)
        v = np.asarray(values, dtype=float)
        if v.shape != (len(self.sliders),) or not np.all(np.isfinite(v)):
            raise ValueError(f"slider values: expected {len(self.sliders)} finite numbers, got {v.tolist()}")
        q[mech.actuated_indices] = v
        if mech.program.closures.shape[0]:
            res = mech.close(q)
            if not bool(np.all(res.converged)):
                shown = ", ".join(f"{s.name}={x:.4g}" for s, x in zip(self.sliders, v, strict=True))
                raise ValueError(f"{self.label}: the loops do not close at {shown} "
                                 f"(error {float(np.max(res.error)):.1e}): a singular or unreachable pose")
            q = np.array(res.q, dtype=float)
        return q

    def snapshot(self, values: Sequence[float], start: FloatArray | None = None,
                 shown: frozenset[str] | None = None, patterns: bool = True) -> Snapshot:
        """The page at the slider ``values``, the loops closed from ``start``; ``shown``: the systems to
        draw (default all of :data:`SYSTEMS`); ``patterns``: the leg constraints and platform freedoms as
        their Table III patterns where they have one (as :meth:`system`). A ``ValueError`` when the pose
        does not close or cannot be analysed."""
        t0 = time.perf_counter()
        q = self.closed(values, start)
        a = analyze(self.model.mechanism_at(q), q, space=self.space)  # type: ignore[arg-type]
        systems = {k: self.system(a, k, patterns) for k in (shown if shown is not None else SYSTEMS)}
        self.data.qpos[:] = self.sim.qpos(q)
        mujoco.mj_kinematics(self.sim.model, self.data)
        pos, quat = geom_poses(self.sim.model, self.data, [g.geom for g in self.geoms])
        act = a.actuation
        return Snapshot(np.asarray(values, dtype=float), q, a.dof, a.motion_type, a.mobility,
                        float(a.platform_decision.smallest_kept), float(a.platform_decision.largest_dropped),
                        float(act.decision.smallest_kept),
                        bool(act.singular), bool(a.near_singular), float(a.closure_error), systems, pos, quat,
                        time.perf_counter() - t0, a)

    def system(self, a: Analysis, key: str, patterns: bool = True) -> Drawing:
        """The drawing of screw system ``key`` (of :data:`SYSTEMS`) of the analysis ``a``: the leg
        constraints and platform twists as the renderer draws them (clipped to the view,
        :func:`storm_sim.render.analysis_overlays`; with ``patterns`` a classified 2- or 3-system as its
        Table III pattern, a fan of lines in its plane, a star through its point ..., else its basis), the
        others as :class:`storm_sim.render.ScrewOverlay` near their legs."""
        s = self.scale
        wrench = self.options.line_length * s
        if key == "leg_constraints":
            overlays: list[Any] = analysis_overlays(a, s, SceneOptions(planes=False, twists=False,
                                                                       patterns=patterns), self.view)
        elif key == "platform_twists":
            overlays = analysis_overlays(a, s, SceneOptions(planes=False, constraints=False,
                                                            patterns=patterns), self.view)
        elif key == "platform_constraints":
            overlays = [(_rows(a.platform_constraint_descriptions), a.ref)]
        elif key == "actuation":
            overlays = [(_rows(leg.actuation_descriptions), leg.ref) for leg in a.legs]
        elif key == "joints":
            rows = self.mechanism.joint_screws(a.q).reshape(-1, 6)
            overlays = [ScrewOverlay(rows, "screw", anchor=a.ref, length=self.options.twist_line_length * s)]
        else:
            raise ValueError(f"system: expected one of {', '.join(SYSTEMS)}, got {key!r}")
        if key in ("platform_constraints", "actuation"):
            overlays = [ScrewOverlay(rows, "wrench", anchor=ref, length=wrench) for rows, ref in overlays
                        if rows.shape[0]]
        if not overlays:
            return Drawing((), ())
        return drawing(build_primitives(overlays, self.style, s, self.centre), LINE_SCALE)
