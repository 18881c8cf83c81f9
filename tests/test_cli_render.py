"""`storm render`, `storm video` and `storm demo` (storm_sim.app.cli), run in-process through ``cli.main``."""

from __future__ import annotations

from pathlib import Path

import mediapy
import pytest

from storm_sim.app import cli
from storm_sim.render._video import _ensure_ffmpeg

pytestmark = [pytest.mark.mujoco, pytest.mark.render]


def one_line_error(capsys: pytest.CaptureFixture[str], *words: str) -> str:
    err = capsys.readouterr().err
    assert err.startswith("storm: error: ") and err.endswith("\n") and err.count("\n") == 1, err
    for w in words:
        assert w in err, err
    return err


def test_render_writes_a_png(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "four-bar.png"
    assert cli.main(["render", "four-bar", "-o", str(out), "--size", "200x150", "--camera", "120,-60"]) == 0
    image = mediapy.read_image(out)
    assert image.shape == (150, 200, 3)
    assert image.min() < 100 and image.max() == 255  # something drawn on the white backdrop
    assert "wrote" in capsys.readouterr().out


def test_render_default_size_is_960x720(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cable.png"
    assert cli.main(["render", "cable-2r", "-o", str(out)]) == 0
    assert mediapy.read_image(out).shape == (720, 960, 3)
    assert "960x720" in capsys.readouterr().out


def test_render_a_file(tmp_path: Path) -> None:
    model = Path(__file__).parent / "data" / "planar_2r.urdf"
    out = tmp_path / "urdf.png"
    assert cli.main(["render", str(model), "-o", str(out), "--size", "120x90"]) == 0
    assert mediapy.read_image(out).shape == (90, 120, 3)


def test_video_writes_an_mp4(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cable.mp4"
    assert cli.main(["video", "cable-2r", "-o", str(out), "--seconds", "0.5", "--fps", "10",
                     "--size", "160x120"]) == 0
    _ensure_ffmpeg()
    assert mediapy.read_video(out).shape == (5, 120, 160, 3)
    assert "5 frames" in capsys.readouterr().out


@pytest.mark.parametrize(("args", "words"), [
    (["render", "no-such-model", "-o", "{tmp}/x.png"], ("no-such-model", "registered models")),
    (["render", "four-bar", "-o", "{tmp}/x.png", "--size", "10by3"], ("size", "10by3")),
    (["render", "four-bar", "-o", "{tmp}/x.png", "--size", "0x100"], ("size",)),
    (["render", "four-bar", "-o", "{tmp}/x.jpg"], ("x.jpg", ".png")),
    (["render", "four-bar", "-o", "{tmp}/missing/x.png"], ("missing",)),
    (["render", "four-bar", "-o", "{tmp}/x.png", "--camera", "1,2,3,4"], ("camera",)),
    (["render", "four-bar", "-o", "{tmp}/x.png", "--camera", "nocam"], ("nocam", "overview")),
    (["video", "no-such-model", "-o", "{tmp}/x.mp4"], ("no-such-model",)),
    (["video", "four-bar", "-o", "{tmp}/x.mp4", "--size", "161x120"], ("even",)),
    (["video", "four-bar", "-o", "{tmp}/x.mp4", "--seconds", "-1"], ("seconds",)),
    (["video", "four-bar", "-o", "{tmp}/x.png"], (".mp4",)),
    (["demo", "--out", "{tmp}/a-file"], ("out", "not a folder")),
])
def test_errors_exit_2_with_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str],
                                     words: tuple[str, ...]) -> None:
    (tmp_path / "a-file").write_text("x")
    argv = [a.replace("{tmp}", str(tmp_path)) for a in args]
    assert cli.main(argv) == 2
    one_line_error(capsys, *words)
    assert not (tmp_path / "x.png").exists() and not (tmp_path / "x.mp4").exists()


def test_subcommands_are_registered() -> None:
    assert {"render", "video", "demo"} <= set(cli.SUBCOMMANDS)
    help_text = cli.build_parser().format_help()
    for name in ("render", "video", "demo"):
        assert name in help_text
