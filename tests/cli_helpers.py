"""Running the ``storm`` command in a subprocess, and what a bad-input error must look like (shared by the
CLI tests; imported as ``cli_helpers``, see ``conftest.py``)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path


def storm(*args: str, cwd: Path | None = None,
          env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    """``python -m storm_sim.app.cli ARGS`` with this interpreter, output captured (``env``: variables set on
    top of this process's environment)."""
    import os

    environ = None if env is None else {**os.environ, **env}
    return subprocess.run([sys.executable, "-m", "storm_sim.app.cli", *args], capture_output=True, text=True,
                          timeout=300, check=False, cwd=cwd, env=environ)


def assert_one_line_error(result: subprocess.CompletedProcess[str], *needles: str) -> None:
    """Exit status 2, no traceback, one ``storm: error: …`` line on stderr holding every needle."""
    assert result.returncode == 2, (result.stdout, result.stderr)
    assert "Traceback" not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("storm: error: "), result.stderr
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])


_BATCH = r"""
import contextlib, io, json, os, sys, traceback
from storm_sim.app.cli import main
out = []
for argv, env in json.load(sys.stdin):
    os.environ.update(env)
    o, e = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(o), contextlib.redirect_stderr(e):
        try:
            code = main(argv)
        except SystemExit as stop:
            code = stop.code if isinstance(stop.code, int) else 2
        except BaseException:
            traceback.print_exc()
            code = 1
    out.append([code, o.getvalue(), e.getvalue()])
json.dump(out, sys.stdout)
"""


def storm_batch(argvs: list[list[str]], cwd: Path | None = None,
                envs: list[dict[str, str]] | None = None) -> list[subprocess.CompletedProcess[str]]:
    """Each ``argvs[i]`` through ``storm_sim.app.cli.main`` (the command's entry point), all in one subprocess
    of this interpreter (one start-up for a table of cases); a result per command, as :func:`storm` gives.
    ``envs[i]``: environment variables set before command ``i`` (they stay set for the later ones)."""
    import json

    cases = list(zip(argvs, envs if envs is not None else [{}] * len(argvs), strict=True))
    done = subprocess.run([sys.executable, "-c", _BATCH], input=json.dumps(cases), capture_output=True,
                          text=True, timeout=600, check=True, cwd=cwd)
    return [subprocess.CompletedProcess(["storm", *argv], code, out, err)
            for argv, (code, out, err) in zip(argvs, json.loads(done.stdout), strict=True)]
