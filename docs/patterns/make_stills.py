"""Write the stills of docs/patterns/: every screw system of STORM Table III (and the cylindroid and planar
field of Sec. II-D) classified by storm_core.screws.classify_system and drawn as its pattern
(storm_sim.render._overlay_patterns.pattern_still), off-screen, with the README table listing each type's
sentence. Run: ``MUJOCO_GL=egl python docs/patterns/make_stills.py``."""

from __future__ import annotations

import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent.parent))  # the source tree this script sits in

from storm_core.screws import ScrewSystem, classify_system  # noqa: E402
from storm_sim.render._overlay_patterns import pattern_still  # noqa: E402

X, Y, Z = np.eye(3)
ORIGIN = np.zeros(3)


def line(p: np.ndarray, d: np.ndarray) -> np.ndarray:
    """A zero-pitch screw ``[d; p × d]`` (eq. 1)."""
    return np.concatenate([d, np.cross(p, d)])


def couple(d: np.ndarray) -> np.ndarray:
    """An infinite-pitch screw ``[0; d]``."""
    return np.concatenate([np.zeros(3), d])


#: (file name, Table III row, screws, role, camera (azimuth, elevation)).
STILLS = (
    ("1-zero-pitch", "1-system: a zero-pitch screw", [line(ORIGIN, X)], "wrench", (120.0, -25.0)),
    ("1-infinite-pitch", "1-system: an infinite-pitch screw", [couple(Z)], "wrench", (120.0, -25.0)),
    ("2-planar-concurrent-pencil", "2-system: planar concurrent pencil of zero-pitch screws",
     [line(ORIGIN, X), line(ORIGIN, Z)], "wrench", (90.0, -10.0)),
    ("2-planar-parallel-pencil", "2-system: planar parallel pencil of zero-pitch screws",
     [line(ORIGIN, Z), line(0.3 * X, Z)], "wrench", (90.0, -10.0)),
    ("2-planar-pencil-infinite", "2-system: planar concurrent pencil of infinite-pitch screws",
     [couple(X), couple(Y)], "twist", (120.0, -35.0)),
    ("2-cylindroid", "2-system: the general cylindroid (two skew lines)", [line(ORIGIN, X), line(0.4 * Z, Y)],
     "wrench", (135.0, -10.0)),
    ("3-three-infinite-pitch", "3-system: three orthogonal infinite-pitch screws",
     [couple(X), couple(Y), couple(Z)], "twist", (120.0, -25.0)),
    ("3-bundle", "3-system: spatial concurrent pencil (bundle) of zero-pitch screws",
     [line(ORIGIN, X), line(ORIGIN, Y), line(ORIGIN, Z)], "wrench", (120.0, -25.0)),
    ("3-planar-field", "3-system: planar field of zero-pitch screws",
     [line(ORIGIN, X), line(ORIGIN, Y), line(0.3 * Y, X)], "wrench", (120.0, -35.0)),
    ("4-schoenflies", "4-system: three infinite-pitch screws and a zero-pitch screw (Schoenflies, 3T1R)",
     [couple(X), couple(Y), couple(Z), line(ORIGIN, Z)], "twist", (120.0, -25.0)),
)


def main() -> int:
    rows = ["| still | Table III | named type (`classify_system`) |", "|---|---|---|"]
    for name, table, screws, role, (azimuth, elevation) in STILLS:
        system = ScrewSystem(np.array(screws), role)
        kind = classify_system(system)
        pattern_still(system, str(HERE / f"{name}.png"), size=(480, 360), azimuth=azimuth,
                      elevation=elevation)
        rows.append(f"| ![{name}]({name}.png) | {table} | `{kind.kind}`: {kind.text} |")
        print(f"{name}.png: {kind.text}")
    readme = HERE / "README.md"
    head = readme.read_text(encoding="utf-8").split("<!-- table -->")[0] if readme.exists() else ""
    readme.write_text(head + "<!-- table -->\n" + "\n".join(rows) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
