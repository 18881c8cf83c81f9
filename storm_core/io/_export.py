"""Analysis results as CSV and JSON (STORM Sec. II: "the computed results are exported as Comma
Separated Values (CSV) files, which stores the parameters from kinematic analysis").

CSV: one row per screw of every exported system, with the columns of :data:`CSV_COLUMNS`:
``system`` (a name of :data:`SYSTEMS`), ``leg`` (leg name, empty for whole-mechanism systems),
``index`` (0-based within the system), ``kind`` (force, couple, wrench, rotation, translation,
twist), the six coordinates ``[s; s0]`` (eq. 1: twists ``[ω; v]``, wrenches ``[f; m]``), the unit
``direction``, a ``point`` of the axis (empty for couples and translations), the ``pitch``
(``inf`` for couples and translations) and the sentence ``text``. Floats are written with
``repr`` (they read back exactly). A text cell (``system``, ``leg``, ``kind``, ``text``) that begins with
``= + - @``, a tab or a carriage return is written with a leading ``'`` (:func:`csv_text`), so that a
spreadsheet shows it instead of running it as a formula; number cells (``-0.5``) stay numbers.

The systems are also named by type (:func:`storm_core.screws.classify_system`, STORM Sec. II-D and
Table III): the CSV's last columns ``system_type`` (a kind of :data:`storm_core.screws.KINDS`, or
``reciprocal_of_<kind>``) and ``system_text`` (the sentence) repeat the type of the row's system (empty for
the actuation wrenches and locked twists, which are not named); :func:`system_type_lines` gives the text
report's lines.

JSON: the whole analysis (:func:`analysis_dict`): counts, motion type, CGK comparison,
redundant constraints, every system with its description, its ``type`` (the named type and its data,
:meth:`storm_core.screws.SystemType.to_dict`, or null) and screws, and the rank margins.
JSON has no infinity: an infinite pitch and a missing point are written as ``null``.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from storm_core.analysis._analysis import Analysis
from storm_core.screws import ScrewSystem, SystemType, classify_system
from storm_core.screws._describe import ScrewDescription, describe_system
from storm_core.screws._rank import RankDecision

#: Format tag and version written into the JSON document.
JSON_FORMAT = "storm-analysis"
JSON_VERSION = 1

#: Exported systems, in the order they are written (per-leg systems once per leg).
SYSTEMS: tuple[str, ...] = (
    "leg_twists", "leg_constraints", "leg_actuation_wrenches",
    "platform_constraints", "platform_twists", "end_effector_twists", "locked_twists",
)

CSV_COLUMNS: tuple[str, ...] = (
    "system", "leg", "index", "kind", "s_x", "s_y", "s_z", "s0_x", "s0_y", "s0_z",
    "direction_x", "direction_y", "direction_z", "point_x", "point_y", "point_z", "pitch", "text",
    "system_type", "system_text",
)

PathLike = str | os.PathLike[str]


@dataclass(frozen=True)
class ExportedSystem:
    """One exported screw system: ``name`` (in :data:`SYSTEMS`), ``leg`` (name or ""), ``role``
    ("twist" / "wrench"), a one-line ``description``, its ``screws`` (readable basis) and the ``system``
    itself when it is named by type (:attr:`system_type`), else None."""

    name: str
    leg: str
    role: str
    description: str
    screws: tuple[ScrewDescription, ...]
    system: ScrewSystem | None = field(default=None, compare=False, repr=False)

    @property
    def order(self) -> int:
        """Number of screws (the order of the system)."""
        return len(self.screws)

    @cached_property
    def system_type(self) -> SystemType | None:
        """The system's named type and data (:func:`storm_core.screws.classify_system`), or None."""
        return None if self.system is None else classify_system(self.system, self.role)


def exported_systems(analysis: Analysis) -> tuple[ExportedSystem, ...]:
    """Every system of ``analysis`` that the CSV and JSON exports hold, in :data:`SYSTEMS` order."""
    if not isinstance(analysis, Analysis):
        got = type(analysis).__name__
        raise ValueError(f"analysis: expected an Analysis (from storm_core.analyze), got {got}")
    out: list[ExportedSystem] = []
    for leg in analysis.legs:
        n = leg.name
        out.append(ExportedSystem("leg_twists", n, "twist", f"twists of leg {n} (span of its joint screws)",
                                  leg.twist_descriptions, leg.twists))
        out.append(ExportedSystem("leg_constraints", n, "wrench",
                                  f"constraint wrenches of leg {n} (reciprocal to its twists)",
                                  leg.constraint_descriptions, leg.constraints))
        out.append(ExportedSystem("leg_actuation_wrenches", n, "wrench",
                                  f"actuation wrenches of leg {n} (reciprocal to its unactuated screws, "
                                  "modulo its constraints)", leg.actuation_descriptions))
    out.append(ExportedSystem("platform_constraints", "", "wrench",
                              "platform constraint wrenches (span of the leg constraints)",
                              analysis.platform_constraint_descriptions, analysis.platform_constraints))
    out.append(ExportedSystem("platform_twists", "", "twist",
                              "platform twists (reciprocal to the platform constraints)",
                              analysis.platform_twist_descriptions, analysis.platform_twists))
    if analysis.mechanism.carried:
        out.append(ExportedSystem("end_effector_twists", "", "twist",
                                  "end-effector twists (platform twists with the carried chain's)",
                                  describe_system(analysis.ee_rows, "twist", analysis.ref),
                                  analysis.end_effector_twists))
    out.append(ExportedSystem("locked_twists", "", "twist",
                              "twists left with the actuated joints locked (empty: rigid)",
                              describe_system(analysis.actuation.locked_rows, "twist", analysis.ref)))
    return tuple(out)


#: The systems the text report names by type (:func:`system_type_lines`), with their labels.
NAMED_IN_TEXT: dict[str, str] = {
    "leg_constraints": "constraints", "platform_constraints": "platform constraints",
    "platform_twists": "platform freedoms", "end_effector_twists": "end-effector freedoms",
}


def system_type_line(label: str, kind: SystemType) -> str:
    """``label: <the type's sentence>`` and, when the system is within NEAR_SINGULAR_FACTOR of the
    tolerance of a more special type, that type and the margin."""
    line = f"{label}: {kind.text}"
    if kind.margin.near_special:
        line += f" [NEAR a special type: {kind.margin}]"
    return line


def system_type_lines(analysis: Analysis) -> list[str]:
    """The text report's lines naming the systems by type: each leg's constraint system, the platform's
    constraint and freedom systems (and the end effector's freedoms when a chain is carried)."""
    lines = ["screw systems by type (STORM Sec. II-D, Table III):"]
    for system in exported_systems(analysis):
        kind = system.system_type if system.name in NAMED_IN_TEXT else None
        if kind is not None:
            owner = f"leg {system.leg} " if system.leg else ""
            lines.append("  " + system_type_line(owner + NAMED_IN_TEXT[system.name], kind))
    return lines


def _csv_num(x: float) -> str:
    x = float(x)
    return "" if math.isnan(x) else repr(x)


#: First characters that make a spreadsheet read a cell as a formula (OWASP "CSV injection").
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def csv_text(text: str) -> str:
    """A text cell for the CSV: a leading ``'`` when it begins like a formula (:data:`FORMULA_STARTS`)."""
    return "'" + text if text.startswith(FORMULA_STARTS) else text


def csv_rows(analysis: Analysis) -> list[dict[str, str]]:
    """The CSV rows (column name -> text), one per screw of every exported system."""
    rows: list[dict[str, str]] = []
    for system in exported_systems(analysis):
        kind = system.system_type if system.screws else None
        for i, d in enumerate(system.screws):
            row = {"system": csv_text(system.name), "leg": csv_text(system.leg), "index": str(i),
                   "kind": csv_text(d.kind)}
            for name, value in zip(CSV_COLUMNS[4:10], d.coords, strict=True):
                row[name] = _csv_num(value)
            for axis, dv, pv in zip("xyz", d.direction, d.point, strict=True):
                row[f"direction_{axis}"] = _csv_num(dv)
                row[f"point_{axis}"] = _csv_num(pv)
            row["pitch"] = _csv_num(d.pitch)
            row["text"] = csv_text(d.text)
            row["system_type"] = csv_text(kind.kind) if kind is not None else ""
            row["system_text"] = csv_text(kind.text) if kind is not None else ""
            rows.append(row)
    return rows


def analysis_csv(analysis: Analysis) -> str:
    """The analysis as CSV text (header + one row per screw; see the module doc)."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(CSV_COLUMNS), lineterminator="\n")
    writer.writeheader()
    writer.writerows(csv_rows(analysis))
    return buf.getvalue()


def _finite(x: float) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def _vector(v: Any) -> list[float] | None:
    arr = np.asarray(v, dtype=float)
    if not np.all(np.isfinite(arr)):
        return None
    return [float(x) for x in arr]


def _screw(d: ScrewDescription) -> dict[str, Any]:
    return {"kind": d.kind, "text": d.text, "coords": _vector(d.coords), "direction": _vector(d.direction),
            "point": _vector(d.point), "pitch": _finite(d.pitch)}


def _decision(d: RankDecision) -> dict[str, Any]:
    """A rank decision; ``smallest_kept`` null = nothing kept, ``largest_dropped`` 0 = nothing dropped."""
    return {"rank": d.rank, "method": d.method, "tol": d.tol, "smallest_kept": _finite(d.smallest_kept),
            "largest_dropped": _finite(d.largest_dropped), "near_singular": d.near_singular}


def _type(kind: SystemType | None) -> dict[str, Any] | None:
    return None if kind is None else kind.to_dict()


def analysis_dict(analysis: Analysis) -> dict[str, Any]:
    """The whole analysis as plain JSON-ready data (see the module doc and ``docs/mechanism-xml.md``)."""
    a = analysis
    m = a.mechanism
    systems = exported_systems(a)
    lam = 6 if a.space == "spatial" else 3
    return {
        "format": JSON_FORMAT,
        "version": JSON_VERSION,
        "mechanism": {"name": m.name, "topology": m.topology, "n_links": m.n_links, "n_joints": m.n_joints,
                      "coordinates": [c.name for c in m.coordinates],
                      "actuated": [c.name for c in m.coordinates if c.actuated]},
        "configuration": [float(x) for x in a.q],
        "method": a.method,
        "tol": a.tol,
        "space": a.space,
        "closure_error": float(a.closure_error),
        "dof": a.dof,
        "rotations": a.rotations,
        "translations": a.translations,
        "motion_type": a.motion_type,
        "mobility": a.mobility,
        "idle_dof": a.idle_dof,
        "redundant_constraints": a.redundant_constraints,
        "cgk": {"value": a.cgk, "lambda": lam, "mobility": a.mobility, "disagrees": a.cgk_disagrees,
                "formula": "lambda * (n_links - 1 - n_joints) + sum of joint freedoms"},
        "end_effector": {"dof": a.end_effector_dof, "motion_type": a.end_effector_motion_type},
        "actuation": {"n_actuated": a.actuation.n_actuated, "locked_dof": a.actuation.locked_dof,
                      "rigid": a.actuation.rigid, "singular": a.actuation.singular},
        "legs": [{"name": leg.name, "freedoms": leg.freedoms, "idle": leg.idle,
                  "twist_order": len(leg.twist_descriptions),
                  "constraint_order": len(leg.constraint_descriptions)} for leg in a.legs],
        "systems": [{"name": s.name, "leg": s.leg or None, "role": s.role, "order": s.order,
                     "description": s.description, "type": _type(s.system_type),
                     "screws": [_screw(d) for d in s.screws]} for s in systems],
        "rank_margins": {
            "platform_constraints": _decision(a.platform_decision),
            "legs": {leg.name: _decision(leg.decision) for leg in a.legs},
            "actuation": _decision(a.actuation.decision),
            "near_singular": a.near_singular,
        },
    }


def analysis_json(analysis: Analysis, *, indent: int | None = 2) -> str:
    """The analysis as a JSON document (strict JSON: no NaN or Infinity)."""
    return json.dumps(analysis_dict(analysis), indent=indent, allow_nan=False) + "\n"


def _write(path: PathLike, text: str) -> Path:
    """``text`` into ``path`` (UTF-8); a failure is an ``OSError`` naming the file."""
    p = Path(path)
    try:
        p.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise OSError(f"{p}: cannot write the file ({exc.strerror or exc})") from None
    return p


def write_csv(analysis: Analysis, path: PathLike) -> Path:
    """Write :func:`analysis_csv` to ``path``; returns the path."""
    return _write(path, analysis_csv(analysis))


def write_json(analysis: Analysis, path: PathLike) -> Path:
    """Write :func:`analysis_json` to ``path``; returns the path."""
    return _write(path, analysis_json(analysis))


__all__ = ["CSV_COLUMNS", "ExportedSystem", "FORMULA_STARTS", "JSON_FORMAT", "JSON_VERSION", "SYSTEMS",
           "NAMED_IN_TEXT", "analysis_csv", "analysis_dict", "analysis_json", "csv_rows", "csv_text",
           "exported_systems", "system_type_line", "system_type_lines", "write_csv", "write_json"]
