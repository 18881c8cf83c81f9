"""Classified screw systems drawn as their patterns (storm_sim.render._overlay_patterns), with real off-screen
MuJoCo rendering: the pixels of a planar pencil lie in its plane and show its whole fan; the basis setting
draws two lines instead; an analysed Delta's leg constraints are drawn as fans of couples.

Camera (MuJoCo free camera, as tests/test_scenes.py): looking along ``f = (cos el cos az, cos el sin az,
sin el)`` at the pattern's point from ``distance``; image right ``f × z``; pinhole focal length
``(H/2) / tan(fovy/2)`` with MuJoCo's default fovy of 45°."""

from __future__ import annotations

import math

import numpy as np
import pytest
from strategies import line

from storm_core import analyze, load
from storm_core.screws import ScrewSystem
from storm_sim.render import OverlayStyle, PencilOverlay, SceneOptions, analysis_overlays
from storm_sim.render._overlay_patterns import pattern_still

pytestmark = [pytest.mark.mujoco, pytest.mark.render]

W, H = 240, 180
X, Y, Z = np.eye(3)
ORIGIN = np.zeros(3)
DIST = 1.8
FOCAL = (H / 2) / math.tan(math.radians(45.0) / 2)
THICK = OverlayStyle(line_width=6.0)
PENCIL = ScrewSystem(np.array([line(ORIGIN, X), line(ORIGIN, Z)]), "wrench")  # the plane y = 0


def red(img: np.ndarray) -> np.ndarray:
    c = img.astype(int)
    out: np.ndarray = (c[..., 0] > 150) & (c[..., 0] - c[..., 1] > 80) & (c[..., 0] - c[..., 2] > 80)
    return out


def red_runs_on_circle(img: np.ndarray, radius: float) -> int:
    """Red runs met going once round the circle of ``radius`` metres about the point, face-on (az 90)."""
    mask = red(img)
    angles = np.linspace(0.0, 2.0 * math.pi, 1440, endpoint=False)
    u = np.round(W / 2 + FOCAL * radius * np.cos(angles) / DIST).astype(int)
    v = np.round(H / 2 - FOCAL * radius * np.sin(angles) / DIST).astype(int)
    hits = mask[v, u] | mask[v, np.minimum(u + 1, W - 1)] | mask[np.minimum(v + 1, H - 1), u]
    return int(np.sum(hits & ~np.roll(hits, 1)))


def test_planar_pencil_is_a_fan_of_lines_in_its_plane() -> None:
    face = pattern_still(PENCIL, size=(W, H), azimuth=90.0, elevation=0.0, distance=DIST, style=THICK)
    # the default fan holds 7 lines through the point: 14 crossings of a circle about it
    assert red_runs_on_circle(face, 0.3) == 14
    # edge-on (looking along x, the plane y = 0 seen as the image's middle column): every red pixel there
    edge = pattern_still(PENCIL, size=(W, H), azimuth=0.0, elevation=0.0, distance=DIST, style=THICK)
    rows, cols = np.nonzero(red(edge))
    assert rows.size > 50 and rows.max() - rows.min() > 100  # the fan spans the plane's height
    assert np.all(np.abs(cols - W / 2) <= 4)


def test_basis_setting_draws_the_two_basis_lines() -> None:
    face = pattern_still(PENCIL, size=(W, H), azimuth=90.0, elevation=0.0, distance=DIST, patterns=False,
                         style=THICK)
    assert red_runs_on_circle(face, 0.3) == 4  # two lines (x and z) through the point


def test_delta_constraints_drawn_as_fans_of_couples_or_as_basis() -> None:
    a = analyze(load("delta"))
    patterned = analysis_overlays(a, 0.5)
    fans = [o for o in patterned if isinstance(o, PencilOverlay)]
    # three legs' planar pencils of couples and the platform's translations (all infinite pitch): 4 fans
    assert len(fans) == 4
    assert {f.role for f in fans} == {"wrench", "twist"}
    for fan in fans:
        assert np.all(fan.screws[:, :3] == 0.0)  # couples / translations: arrows
    basis = analysis_overlays(a, 0.5, SceneOptions(patterns=False))
    assert not any(isinstance(o, PencilOverlay) for o in basis)
