"""The example experiment (examples/track_tuning.py) in a tiny configuration: it writes a learning curve
(a PNG of the size matplotlib was asked for), a video with one frame per step plus the first, and the
returns table."""

from __future__ import annotations

import csv
import importlib.util
from pathlib import Path

import numpy as np
import pytest

pytestmark = [pytest.mark.mujoco, pytest.mark.render, pytest.mark.slow]

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "track_tuning.py"


def test_example_writes_curve_video_and_returns(tmp_path: Path) -> None:
    spec = importlib.util.spec_from_file_location("track_tuning", EXAMPLE)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.main(["--iterations", "3", "--steps", "6", "--size", "96x64", "--out", str(tmp_path)]) == 0
    png = (tmp_path / "learning_curve.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert int.from_bytes(png[16:20], "big") == 500 and int.from_bytes(png[20:24], "big") == 320  # 5 x 3.2 in
    rows = list(csv.DictReader(open(tmp_path / "returns.csv")))
    assert [int(r["iteration"]) for r in rows] == [0, 1, 2]
    best = [float(r["best_return"]) for r in rows]
    assert all(np.isfinite(best)) and best == sorted(best)  # the best so far never gets worse
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(str(tmp_path / "tracking.mp4"))
    meta = next(reader)
    frames = [np.frombuffer(f, np.uint8).reshape(64, 96, 3) for f in reader]
    assert meta["size"] == (96, 64) and len(frames) == 7  # the reset frame and one per step
    assert frames[-1].std() > 5.0  # not blank
