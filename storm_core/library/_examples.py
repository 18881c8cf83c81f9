"""The paper's worked examples as screw systems, and the report that the main job prints."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from storm_core.screws._screw import Screw
from storm_core.screws._system import Method, ScrewSystem


@dataclass(frozen=True)
class WorkedExample:
    """A named twist system from the paper, with what its reciprocal should be."""

    name: str
    source: str
    twists: ScrewSystem
    expected: str


def worked_examples() -> list[WorkedExample]:
    """Spherical joint, planar 2R and 3R chains (Fig. 9a, b), three prismatic joints, eqs. 9-14."""
    z = [0.0, 0.0, 1.0]
    sph = [Screw.revolute([0.3, 0.2, 0.1], a) for a in np.eye(3)]
    two_r = [Screw.revolute([0, 0, 0], z), Screw.revolute([1, 0, 0], z)]
    three_r = [*two_r, Screw.revolute([1.8, 0.5, 0], z)]
    prism = [Screw.prismatic(a) for a in np.eye(3)]
    four = [
        Screw.revolute([0, 0, 0], z),
        Screw.revolute([0.5, 0, 0], [0, 1, 0]),
        Screw.helical([0, 0.4, 0.2], [1, 0, 0], 0.1),
        Screw.prismatic([1, 1, 1]),
    ]
    return [
        WorkedExample("spherical joint at (0.3, 0.2, 0.1)", "Table III, spatial concurrent pencil",
                      ScrewSystem.from_screws(sph), "3 forces through the centre"),
        WorkedExample("planar 2R chain", "Fig. 9a", ScrewSystem.from_screws(two_r),
                      "force along the link, two in-plane couples, the force normal to the plane (4-system)"),
        WorkedExample("planar 3R chain", "Fig. 9b", ScrewSystem.from_screws(three_r),
                      "two couples in the plane and the force normal to it (3-system)"),
        WorkedExample("three prismatic joints", "Table III, three infinite pitches",
                      ScrewSystem.from_screws(prism), "three couples"),
        WorkedExample("four-screw system", "eqs. 9-14", ScrewSystem.from_screws(four), "a 2-system"),
    ]


def worked_examples_report() -> str:
    """A readable report of each example's twist system and its reciprocal by all three methods."""
    out = ["STORM-Sim: reciprocal screw systems of the paper's worked examples", ""]
    for ex in worked_examples():
        out.append(f"== {ex.name} ({ex.source}) ==")
        out.append(str(ex.twists))
        methods: tuple[Method, ...] = ("svd", "cofactor", "exact")
        for method in methods:
            rec = ex.twists.reciprocal(method)
            out.append(f"reciprocal ({method}):")
            out.extend("  " + line for line in _describe(rec))
        out.append(f"expected: {ex.expected}")
        out.append("")
    return "\n".join(out)


def _describe(system: ScrewSystem) -> list[str]:
    lines = [f"{system.order}-system of {dict(twist='twists', wrench='wrenches').get(system.role, 'screws')}"]
    batch = system.screws()
    for i in range(system.order):
        w = batch[i]
        c = ", ".join(f"{x:+.4f}" for x in w.coords)
        kind = w.kind.value
        where = "" if w.kind.name == "INFINITE" else " through (" + _fmt(w.point, ".3f") + ")"
        lines.append(f"  [{c}]  {kind}{where} along (" + _fmt(w.direction, "+.3f") + ")")
    return lines


def _fmt(values: npt.ArrayLike, spec: str) -> str:
    return ", ".join(format(float(x), spec) for x in np.asarray(values, dtype=float).ravel())
