"""Benchmark: off-screen frames per second at 640x480 with screw overlays against the plain render.

The model is a six-joint serial arm (five hinges and one slide, 14 geoms: capsules, cylinders,
boxes, a sphere) replaying a smooth joint trajectory. For the same frames, in the same run, it
times:

* ``plain``: ``OverlayRenderer.render(data)`` with the default :class:`storm_sim.RenderQuality`
  (no shadows, no reflections, the model's 4x multisampling) and the white backdrop;
* ``overlays``: the same call drawing, at every frame, screw overlays recomputed from the state:
  the 6 joint screws (``ScrewOverlay.from_axes`` of ``data.xanchor``/``xaxis``: 5 zero-pitch
  twists with curved arrows, 1 infinite-pitch twist with a pyramid; checked against
  ``Screw.from_axis`` before the timing), 2 translucent planes (through the first two hinge axes)
  and a planar pencil of 7 constraint lines through the tool point. Nothing geometric is cached
  between frames (only index patterns keyed on which screws are of which kind);
* ``overlays (fixed list)``: the overlays of the first frame drawn at every frame (built once,
  cached by the callback), to separate building from drawing.

At every frame of the trajectory the three kinds render the same state one after the other (which
goes first rotates), and each figure is the median over all timed frames, so that load from other
processes hits all three alike; the spread of the cost over the rounds is printed too. Targets
(issue text): overlays cost at most 15% over the plain render, and the default quality gives at
least 20 frames/s on CPU (Mesa llvmpipe). ``--strict`` exits 1 when a target is missed.

Usage: ``python bench/bench_render.py [--frames 60] [--rounds 5] [--quick] [--strict]``.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported

# Measure the source tree this script sits in, not whatever copy happens to be installed.
_REPO = Path(__file__).resolve().parent.parent
if (_REPO / "storm_sim" / "__init__.py").exists():
    sys.path.insert(0, str(_REPO))

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from storm_core import Screw  # noqa: E402
from storm_sim import (  # noqa: E402
    OverlayRenderer,
    PencilOverlay,
    PlaneOverlay,
    ScrewOverlay,
    ScrewOverlayCallback,
)
from storm_sim.render import active_backend, write_primitives  # noqa: E402

SIZE = (640, 480)
COST_TARGET = 0.15
FPS_TARGET = 20.0

ARM = """
<mujoco model="bench-arm">
  <worldbody>
    <light pos="0.5 -1 2" dir="-0.2 0.5 -1"/>
    <geom name="base" type="cylinder" size="0.12 0.03" pos="0 0 0.03" rgba="0.45 0.45 0.5 1"/>
    <body name="l1" pos="0 0 0.06">
      <joint name="j1" type="hinge" axis="0 0 1"/>
      <geom type="cylinder" size="0.05 0.06" pos="0 0 0.06" rgba="0.7 0.7 0.72 1"/>
      <geom type="capsule" fromto="0 0 0.06 0 0 0.3" size="0.035" rgba="0.8 0.6 0.3 1"/>
      <body name="l2" pos="0 0 0.3">
        <joint name="j2" type="hinge" axis="0 1 0"/>
        <geom type="cylinder" size="0.045 0.05" euler="90 0 0" rgba="0.7 0.7 0.72 1"/>
        <geom type="capsule" fromto="0 0 0 0.35 0 0" size="0.03" rgba="0.8 0.6 0.3 1"/>
        <body name="l3" pos="0.35 0 0">
          <joint name="j3" type="hinge" axis="0 1 0"/>
          <geom type="cylinder" size="0.04 0.045" euler="90 0 0" rgba="0.7 0.7 0.72 1"/>
          <geom type="box" size="0.04 0.025 0.025" pos="0.05 0 0" rgba="0.55 0.55 0.6 1"/>
          <geom type="capsule" fromto="0.05 0 0 0.32 0 0" size="0.012" rgba="0.55 0.55 0.6 1"/>
          <body name="l4" pos="0.1 0 0">
            <joint name="p4" type="slide" axis="1 0 0" range="0 0.2"/>
            <geom type="capsule" fromto="0 0 0 0.25 0 0" size="0.022" rgba="0.3 0.5 0.8 1"/>
            <body name="l5" pos="0.25 0 0">
              <joint name="j5" type="hinge" axis="1 0 0"/>
              <geom type="cylinder" size="0.03 0.03" euler="0 90 0" rgba="0.7 0.7 0.72 1"/>
              <body name="l6" pos="0.04 0 0">
                <joint name="j6" type="hinge" axis="0 0 1"/>
                <geom type="sphere" size="0.03" rgba="0.7 0.7 0.72 1"/>
                <geom type="box" size="0.012 0.05 0.01" pos="0.03 0 0" rgba="0.3 0.3 0.35 1"/>
                <geom type="box" size="0.03 0.008 0.01" pos="0.06 0.045 0" rgba="0.3 0.3 0.35 1"/>
                <geom type="box" size="0.03 0.008 0.01" pos="0.06 -0.045 0" rgba="0.3 0.3 0.35 1"/>
                <site name="tool" pos="0.09 0 0"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


def trajectory(model: Any, n: int) -> np.ndarray:
    """``(n, nq)`` smooth joint motion (radians; metres for the slide)."""
    t = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)[:, None]
    amp = np.array([0.9, 0.5, 0.6, 0.1, 1.2, 1.5])
    phase = np.array([0.0, 0.7, 1.3, 0.4, 2.1, 0.9])
    mid = np.array([0.0, -0.4, 0.7, 0.1, 0.0, 0.0])
    q: np.ndarray = mid + amp * np.sin(t + phase)
    return q


HINGE = int(mujoco.mjtJoint.mjJNT_HINGE)  # comparing with the enum itself costs ~15 µs


def joint_pitches(model: Any) -> np.ndarray:
    """Pitch of each joint's screw: 0 for hinges, infinite for slides (the arm has no others)."""
    return np.where(model.jnt_type == HINGE, 0.0, math.inf)


def arm_overlays(model: Any, data: Any) -> list[Any]:
    """The 6 joint twists, the base plane, the arm's plane of motion and a pencil of constraint
    lines through the tool point in that plane, all from the current state."""
    tool = np.array(data.site_xpos[0])
    a1, a2 = np.array(data.xaxis[0]), np.array(data.xaxis[1])
    p1, p2 = np.array(data.xanchor[0]), np.array(data.xanchor[1])
    return [
        # [u; r × u] for the hinges, [0; u] for the slide (eq. 1), batched from the joint axes
        ScrewOverlay.from_axes(data.xanchor, data.xaxis, joint_pitches(model), role="twist", anchor=tool,
                               length=0.5),
        PlaneOverlay(p1, a1, size=0.3),
        PlaneOverlay(p2, a2, size=0.3, rgba=(0.85, 0.75, 0.55, 0.35)),
        PencilOverlay.planar(tool, a2, role="wrench", count=7, length=0.35),
    ]


def time_interleaved(
    kinds: dict[str, Callable[[], Any]], set_state: Callable[[int], None], frames: int, rounds: int
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Wall-clock and process CPU seconds of every frame ``(rounds, frames)`` of each kind.

    At every frame the state is set once (not timed) and each kind renders it, the kind that goes
    first rotating from frame to frame: load from other processes then hits all kinds alike. The
    CPU time (all threads: llvmpipe rasterizes on several) is less sensitive to that load than the
    wall time, which is what a user waits for.
    """
    names = list(kinds)
    wall = {k: np.empty((rounds, frames)) for k in names}
    cpu = {k: np.empty((rounds, frames)) for k in names}
    for r in range(rounds):
        for i in range(frames):
            set_state(i)
            for j in range(len(names)):
                name = names[(i + r + j) % len(names)]
                t0, c0 = time.perf_counter(), time.process_time()
                kinds[name]()
                wall[name][r, i] = time.perf_counter() - t0
                cpu[name][r, i] = time.process_time() - c0
    return wall, cpu


def check_workload(model: Any, data: Any, set_state: Callable[[int], None], frames: int) -> tuple[int, float]:
    """Checks outside the timing. The batched joint screws of :func:`arm_overlays` equal
    ``storm_core``'s validated ``Screw.from_axis`` (hinges: zero pitch; the slide: infinite pitch);
    and the state moves: returns how many of the 6 joint screws change between every two
    consecutive frames and the smallest such change (largest coordinate difference)."""
    hinge = model.jnt_type == mujoco.mjtJoint.mjJNT_HINGE
    coords = []
    for i in range(frames):
        set_state(i)
        got = arm_overlays(model, data)[0].screws
        want = np.where(hinge[:, None], Screw.from_axis(data.xanchor, data.xaxis, 0.0).coords,
                        Screw.from_axis(data.xanchor, data.xaxis, math.inf).coords)
        if not np.allclose(got, want, rtol=0.0, atol=1e-12):
            raise AssertionError(f"frame {i}: the overlay screws differ from Screw.from_axis")
        coords.append(got)
    if frames < 2:
        return 0, 0.0
    step = np.abs(np.diff(np.stack(coords), axis=0)).max(axis=2)  # (frames - 1, 6)
    moving = step.min(axis=0) > 1e-9
    return int(np.count_nonzero(moving)), float(step[:, moving].min()) if moving.any() else 0.0


def gl_renderer_name(renderer: OverlayRenderer) -> str:
    try:
        from OpenGL import GL

        renderer._renderer._gl_context.make_current()  # noqa: SLF001 (read-only query)
        name = GL.glGetString(GL.GL_RENDERER)
        return name.decode() if isinstance(name, bytes) else str(name)
    except Exception as exc:  # The name is informative only.
        return f"unknown ({type(exc).__name__})"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=60, help="frames of the trajectory")
    parser.add_argument("--rounds", type=int, default=5, help="passes over the trajectory")
    parser.add_argument("--quick", action="store_true", help="smoke run: 2 rounds of 4 frames")
    parser.add_argument("--strict", action="store_true", help="exit 1 if a target is missed")
    args = parser.parse_args(argv)
    frames, rounds = (4, 2) if args.quick else (args.frames, args.rounds)
    if frames < 1 or rounds < 1:
        parser.error("--frames and --rounds must be positive")

    load_before = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    model = mujoco.MjModel.from_xml_string(ARM)
    data = mujoco.MjData(model)
    qs = trajectory(model, frames)

    def set_state(i: int) -> None:
        data.qpos[:] = qs[i]
        mujoco.mj_forward(model, data)

    moving, smallest_step = check_workload(model, data, set_state, frames)
    with OverlayRenderer(model, SIZE) as renderer:
        live = ScrewOverlayCallback(arm_overlays, pixel_scale=renderer.pixel_scale)
        set_state(0)
        fixed = ScrewOverlayCallback(arm_overlays(model, data), pixel_scale=renderer.pixel_scale)
        kinds: dict[str, Callable[[], Any]] = {
            "plain": lambda: renderer.render(data),
            "overlays": lambda: renderer.render(data, scene_callback=live),
            "overlays (fixed list)": lambda: renderer.render(data, scene_callback=fixed),
        }
        for render in kinds.values():  # warm-up: GL state, caches
            set_state(0)
            render()
        n_overlay = live.last_drawn
        # The overlays' own CPU work, per frame: build from the state (incl. turning the flat shapes
        # to the camera), then write into the scene.
        scene = renderer.scene
        eye = np.array(scene.camera[0].pos, dtype=float)
        base = int(scene.ngeom) - n_overlay
        t_build, t_write = [], []
        for _ in range(rounds):
            for i in range(frames):
                set_state(i)
                start = time.perf_counter()
                prims = live.primitives(model, data, eye)
                t_build.append(time.perf_counter() - start)
                scene.ngeom = base
                start = time.perf_counter()
                write_primitives(scene, prims, live.style)
                t_write.append(time.perf_counter() - start)
        wall, cpu = time_interleaved(kinds, set_state, frames, rounds)
        gl_name = gl_renderer_name(renderer)

    med = {k: float(np.median(v)) for k, v in wall.items()}
    cpu_med = {k: float(np.median(v)) for k, v in cpu.items()}
    fps = {k: 1.0 / v for k, v in med.items()}
    cost = med["overlays"] / med["plain"] - 1.0
    cost_fixed = med["overlays (fixed list)"] / med["plain"] - 1.0
    cost_cpu = cpu_med["overlays"] / cpu_med["plain"] - 1.0
    per_round = np.median(wall["overlays"], axis=1) / np.median(wall["plain"], axis=1) - 1.0

    print(f"bench_render: {SIZE[0]}x{SIZE[1]}, {rounds} rounds x {frames} frames, kinds interleaved frame by "
          "frame, median per frame")
    print(f"  MUJOCO_GL={active_backend()}, OpenGL renderer: {gl_name}, {os.cpu_count()} CPUs, "
          f"Python {platform.python_version()}, mujoco {mujoco.__version__}")
    print(f"  model: {model.ngeom} geoms; overlays: {n_overlay} scene geoms "
          "(6 joint screws, 2 planes, 7-line pencil), rebuilt from the state at every frame; "
          f"{moving} of 6 joint screws move at every frame (smallest step {smallest_step:.1e})")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"  load average before the run: {load_before:.1f}, after: {load:.1f}")
    for name in wall:
        print(f"  {name:<22} {fps[name]:7.1f} frames/s  ({1e3 * med[name]:6.2f} ms/frame wall, "
              f"{1e3 * cpu_med[name]:6.2f} ms CPU)")
    print(f"  overlay CPU work per frame: build from the state {1e3 * float(np.median(t_build)):.3f} ms, "
          f"write into the scene {1e3 * float(np.median(t_write)):.3f} ms")
    ok_cost = cost <= COST_TARGET
    ok_fps = fps["overlays"] >= FPS_TARGET and fps["plain"] >= FPS_TARGET
    print(f"  overlay cost: {100 * cost:+.1f}% wall (rounds {100 * per_round.min():+.1f}% .. "
          f"{100 * per_round.max():+.1f}%; {100 * cost_cpu:+.1f}% CPU; "
          f"fixed list {100 * cost_fixed:+.1f}% wall), "
          f"target <= {100 * COST_TARGET:.0f}%: {'PASS' if ok_cost else 'FAIL'}")
    print(f"  default quality: {fps['plain']:.1f} frames/s plain, {fps['overlays']:.1f} with overlays, "
          f"target >= {FPS_TARGET:.0f}: {'PASS' if ok_fps else 'FAIL'}")
    if args.quick:
        print("(--quick: few frames, the figures are not representative)")
    if args.strict and not (ok_cost and ok_fps):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
