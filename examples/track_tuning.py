"""Example experiment (issue 16): tune a tracking controller on ``storm/Track-v0`` by random search and
record the result.

The platform of the 3-RPS (STORM's running example) must follow a motion pattern inside its predicted
freedom space (1T2R). The controller is :meth:`storm_envs.track_v0.TrackEnv.tracking_action`: the reference
twist plus ``gain`` times the pose error, a commanded twist whose part outside the predicted freedoms the
environment does not execute and penalizes. A (1+1) random search in ``log(gain)`` improves the episode
return iteration by iteration; the script writes

* ``learning_curve.png``: the return of each candidate and the best so far, per iteration (matplotlib);
* ``tracking.mp4``: an episode of the best controller, rendered with the screw overlays (constraint
  wrenches and platform twists of the analysis at each frame, storm_sim's ``MechanismScene`` callback);
* ``returns.csv``: iteration, gain, return, best return.

Usage: ``python examples/track_tuning.py [--iterations 12] [--steps 200] [--size 480x360] [--out DIR]``
(the tests run it with 2 iterations of 8 steps at 96x64).
"""

from __future__ import annotations

import argparse
import csv
import math
import os
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402
import storm_envs  # noqa: E402, F401  (registers the ids)

ENV_ID = "storm/Track-v0"


def episode_return(gain: float, steps: int, seed: int) -> float:
    """The return of one episode of ``steps`` steps with the controller of ``gain``."""
    env = gym.make(ENV_ID, max_episode_steps=steps)
    env.reset(seed=seed)
    total = 0.0
    done = False
    while not done:
        _, reward, terminated, truncated, _ = env.step(env.unwrapped.tracking_action(gain))
        total += float(reward)
        done = terminated or truncated
    env.close()
    return total


def random_search(iterations: int, steps: int, seed: int) -> list[tuple[int, float, float, float]]:
    """(1+1) random search in ``log(gain)``: rows (iteration, gain, return, best return so far)."""
    rng = np.random.default_rng(seed)
    best_gain, best = 0.5, episode_return(0.5, steps, seed)
    rows = [(0, best_gain, best, best)]
    for it in range(1, iterations):
        gain = float(best_gain * math.exp(rng.normal(0.0, 0.7)))
        ret = episode_return(gain, steps, seed)
        if ret > best:
            best_gain, best = gain, ret
        rows.append((it, gain, ret, best))
    return rows


def write_curve(rows: list[tuple[int, float, float, float]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    it = [r[0] for r in rows]
    fig, ax = plt.subplots(figsize=(5.0, 3.2), dpi=100)
    ax.plot(it, [r[2] for r in rows], "o", color="0.6", label="candidate")
    ax.plot(it, [r[3] for r in rows], "-", color="C0", label="best so far")
    ax.set_xlabel("iteration")
    ax.set_ylabel("episode return")
    ax.set_title(f"{ENV_ID}: tracking controller, random search")
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def write_video(gain: float, steps: int, seed: int, size: tuple[int, int], path: Path) -> int:
    """An episode of the controller of ``gain`` with the screw overlays, as MP4 (imageio-ffmpeg); the
    number of frames written."""
    import imageio_ffmpeg  # type: ignore[import-untyped]

    width, height = size
    env = gym.make(ENV_ID, render_mode="rgb_array", width=width, height=height, max_episode_steps=steps)
    env.reset(seed=seed)
    fps = env.metadata["render_fps"]
    writer = imageio_ffmpeg.write_frames(str(path), (width, height), fps=fps, macro_block_size=1,
                                         quality=7, pix_fmt_out="yuv420p")
    writer.send(None)
    frames = 0
    done = False
    while True:
        writer.send(np.ascontiguousarray(env.render()))
        frames += 1
        if done:
            break
        _, _, terminated, truncated, _ = env.step(env.unwrapped.tracking_action(gain))
        done = terminated or truncated
    writer.close()
    env.close()
    return frames


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=12)
    parser.add_argument("--steps", type=int, default=200, help="steps per episode")
    parser.add_argument("--size", default="480x360", help="video size WIDTHxHEIGHT")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("example-output"))
    args = parser.parse_args(argv)
    width, height = (int(x) for x in args.size.lower().split("x"))
    args.out.mkdir(parents=True, exist_ok=True)
    rows = random_search(args.iterations, args.steps, args.seed)
    with open(args.out / "returns.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["iteration", "gain", "return", "best_return"])
        w.writerows(rows)
    write_curve(rows, args.out / "learning_curve.png")
    best_gain = max(rows, key=lambda r: r[2])[1]
    frames = write_video(best_gain, args.steps, args.seed, (width, height), args.out / "tracking.mp4")
    print(f"best gain {best_gain:.3g}: return {rows[-1][3]:.4g} (first {rows[0][2]:.4g}); "
          f"wrote {args.out / 'learning_curve.png'}, {args.out / 'tracking.mp4'} ({frames} frames), "
          f"{args.out / 'returns.csv'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
