"""Singular poses said out loud: the DOF at a pose against the DOF nearby (:func:`pose_check`).

At a pose ``q`` the end effector's twist system has some order (its DOF here); at almost every pose
near ``q`` it has the *generic* order. :func:`pose_check` analyses a few nearby random poses (seeded, so
deterministic: ``q + step · N(0, 1)`` per coordinate, closed again when the mechanism has loops) and
takes the order most of them give (ties: the larger). When the two differ the pose is singular; the
*lost directions* are the twists of a nearby generic pose with their part in the pose's own twist system
removed (lengths scaled by the mechanism's size), described as screws about the analysis' reference
point; at a constraint singularity (more DOF here than nearby) the *gained directions* likewise. With a
point fixed in the tip frame the same is done for the rank of that point's velocity ``v + ω × p`` over
the twist system: a straight planar 2R arm keeps two independent twists, but its fingertip can move in
one direction only.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from storm_core._validate import FloatArray
from storm_core.analysis._analysis import (
    NEARBY_SAMPLES,
    NEARBY_SEED,
    NEARBY_STEP,
    Analysis,
    most_common,
    nearby_analyses,
)
from storm_core.io._model import ImportedModel
from storm_core.screws._convention import cross
from storm_core.screws._describe import ScrewDescription, describe_system


@dataclass(frozen=True)
class PoseCheck:
    """The singularity check of one analysed pose (see the module doc).

    ``dof``: end-effector DOF at the pose; ``generic_dof``: the DOF most nearby poses give (``None`` when
    no nearby pose closes the loops, as for a mechanism mobile to first order only); ``nearby``:
    the DOF at each nearby pose; ``lost``: the lost twist directions (empty when regular); ``point``:
    the point in the tip frame (``None`` if none was asked), ``point_world`` at the pose, its velocity
    rank here and nearby (``point_rank``, ``point_generic``); ``whole_body``: freedoms of all the
    file's joints and the whole-body mobility (joints off the analysed mechanism included).
    """

    dof: int
    generic_dof: int | None
    nearby: tuple[int, ...]
    lost: tuple[ScrewDescription, ...]
    point: FloatArray | None = None
    point_world: FloatArray | None = None
    point_rank: int | None = None
    point_generic: int | None = None
    whole_body: tuple[int, int] | None = None
    lost_point: tuple[FloatArray, ...] = field(default=())
    gained: tuple[ScrewDescription, ...] = field(default=())

    @property
    def singular(self) -> bool:
        """The DOF (or the point's velocity rank) here is not the generic one."""
        regular = self.generic_dof is None or self.dof == self.generic_dof
        return not regular or self.point_rank != self.point_generic

    def lines(self) -> list[str]:
        """The report lines."""
        if self.generic_dof is None:
            out = [f"DOF at this pose {self.dof}, generic DOF not known (no nearby pose closes the loops)"]
        else:
            out = [f"DOF at this pose {self.dof}, generic DOF {self.generic_dof} (nearby poses: "
                   f"{', '.join(str(d) for d in self.nearby)})"]
        if self.generic_dof is not None and self.dof < self.generic_dof:
            out.append(f"singular: rank {self.dof} of {self.generic_dof}"
                       + (f"; lost directions ({len(self.lost)}):" if self.lost else ""))
            out.extend(f"  {d.text}" for d in self.lost)
        elif self.generic_dof is not None and self.dof > self.generic_dof:
            out.append(f"singular: DOF {self.dof} here, {self.generic_dof} nearby (a constraint singularity)"
                       + (f"; gained directions ({len(self.gained)}):" if self.gained else ""))
            out.extend(f"  {d.text}" for d in self.gained)
        if self.point is not None and self.point_world is not None:
            where = ", ".join(f"{x:.4g}" for x in self.point)
            world = ", ".join(f"{x:.4g}" for x in self.point_world)
            state = ("singular" if self.point_rank != self.point_generic else "regular")
            out.append(f"point ({where}) in the tip frame, at ({world}) in the world: velocity rank "
                       f"{self.point_rank} of {self.point_generic} ({state})")
            out.extend("  lost point direction (" + ", ".join(f"{x:.4g}" for x in d) + ")"
                       for d in self.lost_point)
        if self.whole_body is not None:
            out.append(f"whole body: {self.whole_body[0]} joint freedoms, mobility {self.whole_body[1]}")
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready data."""
        out: dict[str, Any] = {
            "dof": self.dof, "generic_dof": self.generic_dof, "nearby_dof": list(self.nearby),
            "singular": self.singular,
            "lost_directions": [{"kind": d.kind, "text": d.text, "coords": [float(x) for x in d.coords]}
                                for d in self.lost],
            "gained_directions": [{"kind": d.kind, "text": d.text, "coords": [float(x) for x in d.coords]}
                                  for d in self.gained],
        }
        if self.point is not None and self.point_world is not None:
            out["point"] = {"local": [float(x) for x in self.point],
                            "world": [float(x) for x in self.point_world],
                            "rank": self.point_rank, "generic_rank": self.point_generic,
                            "lost_directions": [[float(x) for x in d] for d in self.lost_point]}
        if self.whole_body is not None:
            out["whole_body"] = {"freedoms": self.whole_body[0], "mobility": self.whole_body[1]}
        return out


def _rank(rows: FloatArray, tol: float) -> int:
    if rows.size == 0:
        return 0
    s = np.linalg.svd(rows, compute_uv=False)
    return int(np.sum(s > tol * max(float(s[0]), 1e-300)))


def _point_rows(twists: FloatArray, p: FloatArray) -> FloatArray:
    """Velocities ``(k, 3)`` of the world point ``p`` under each twist ``[ω; v]``."""
    out: FloatArray = twists[:, 3:] + cross(twists[:, :3], p)
    return out


def _lost(here: FloatArray, there: FloatArray, count: int, tol: float) -> FloatArray:
    """``count`` unit directions of the rows ``there`` outside the span of ``here``."""
    if count <= 0 or there.size == 0:
        return np.zeros((0, there.shape[1] if there.ndim == 2 else 0))
    if here.size:
        _, s, vt = np.linalg.svd(here, full_matrices=False)
        basis = vt[s > tol * max(float(s[0]), 1e-300)]
        there = there - there @ basis.T @ basis
    _, _, vt2 = np.linalg.svd(there, full_matrices=False)
    out: FloatArray = vt2[:count]
    return out


def pose_check(analysis: Analysis, model: ImportedModel | None = None, *, point: FloatArray | None = None,
               samples: int = NEARBY_SAMPLES, step: float = NEARBY_STEP,
               seed: int = NEARBY_SEED) -> PoseCheck:
    """The singularity check of ``analysis`` (module doc). ``model``: the imported file (its tip frame for
    ``point`` and its joints for the whole-body count; default: the mechanism alone, the tip frame the
    world at the reference); ``point (3,)``: a point in the tip frame."""
    mech, tol = analysis.mechanism, analysis.tol
    size = _size(analysis)
    scale = np.array([size] * 3 + [1.0] * 3)  # twists [ω; v] with ω in metres per second, like v
    here = analysis.ee_rows * scale
    default = (samples, step, seed) == (NEARBY_SAMPLES, NEARBY_STEP, NEARBY_SEED)
    others = analysis.nearby if default else nearby_analyses(analysis, samples, step, seed)
    nearby = tuple(a.end_effector_dof for a in others)
    generic = most_common(nearby, analysis.end_effector_dof) if nearby else None
    lost: tuple[ScrewDescription, ...] = ()
    if generic is not None and generic > analysis.end_effector_dof:
        there = next(a for a in others if a.end_effector_dof == generic).ee_rows * scale
        dirs = _lost(here, there, generic - analysis.end_effector_dof, tol) / scale
        lost = describe_system(dirs, "twist", analysis.ref) if dirs.size else ()
    gained: tuple[ScrewDescription, ...] = ()
    if generic is not None and generic < analysis.end_effector_dof:
        there = next(a for a in others if a.end_effector_dof == generic).ee_rows * scale
        dirs = _lost(there, here, analysis.end_effector_dof - generic, tol) / scale
        gained = describe_system(dirs, "twist", analysis.ref) if dirs.size else ()
    whole = None
    if model is not None:
        whole = (model.whole_body_freedoms, analysis.mobility + model.off_mechanism_freedoms - model.locked)
    if point is None:
        return PoseCheck(analysis.end_effector_dof, generic, nearby, lost, whole_body=whole, gained=gained)
    local = np.asarray(point, dtype=float).reshape(3)

    def world(a: Analysis) -> FloatArray:
        if model is not None:
            return model.point(a.q, local)
        p0 = np.append(local, 1.0)
        out: FloatArray = (mech.end_displacement(a.q) @ p0)[:3]
        return out

    pw = world(analysis)
    rows_here = _point_rows(analysis.ee_rows, pw)
    prank = _rank(rows_here, tol)
    ranks = [(_rank(_point_rows(a.ee_rows, world(a)), tol), a) for a in others]
    pgen = most_common(tuple(r for r, _ in ranks), prank)
    lost_point: tuple[FloatArray, ...] = ()
    if pgen > prank:
        a = next(a for r, a in ranks if r == pgen)
        lost_point = tuple(_lost(rows_here, _point_rows(a.ee_rows, world(a)), pgen - prank, tol))
    return PoseCheck(analysis.end_effector_dof, generic, nearby, lost, local, pw, prank, pgen, whole,
                     lost_point, gained)


def _size(analysis: Analysis) -> float:
    pts = analysis.points
    if pts.size == 0:
        return 1.0
    spread = float(np.max(np.linalg.norm(pts - pts.mean(axis=0), axis=1)))
    return spread if spread > 0 else 1.0


__all__ = ["NEARBY_SAMPLES", "NEARBY_SEED", "NEARBY_STEP", "PoseCheck", "most_common", "nearby_analyses",
           "pose_check"]
