"""Off-screen OpenGL backend for MuJoCo rendering: EGL, else OSMesa; never a display.

MuJoCo reads ``MUJOCO_GL`` once, when ``mujoco`` is first imported, and PyOpenGL binds its platform
at the same moment, so the backend cannot change afterwards in the same process. :func:`select_backend`
therefore runs before the rendering modules import ``mujoco``: it keeps a ``MUJOCO_GL`` the user set,
and otherwise tries EGL, then OSMesa, each in a short child process, and sets ``MUJOCO_GL`` to the
first that can make a context. When neither works, or ``mujoco`` was imported earlier without
``MUJOCO_GL`` (so it chose GLFW, which needs a display), the first render raises
:class:`RenderBackendError` naming what to install and what to set.
"""

from __future__ import annotations

import os
import subprocess
import sys

#: Off-screen backends, in the order they are tried.
BACKENDS: tuple[str, ...] = ("egl", "osmesa")

#: What to install for each backend (Debian 12 package names).
INSTALL_HINT = (
    "install EGL (Debian: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri libopengl0) "
    "or OSMesa (Debian: apt-get install libosmesa6), and set MUJOCO_GL=egl or MUJOCO_GL=osmesa "
    "in the environment before mujoco is imported"
)

_PROBE = "import mujoco; c = mujoco.GLContext(8, 8); c.make_current(); c.free()"
_PROBE_TIMEOUT_S = 120.0

#: Why each probed backend failed (backend -> last line of its error), for the error message.
_probe_failures: dict[str, str] = {}


class RenderBackendError(RuntimeError):
    """No off-screen OpenGL context could be made (missing libraries or a display-only backend)."""


def _probe(backend: str) -> str | None:
    """``None`` if a child process can make a ``backend`` context, else the last line of its error."""
    env = dict(os.environ, MUJOCO_GL=backend)
    env.pop("PYOPENGL_PLATFORM", None)
    try:
        done = subprocess.run(
            [sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, timeout=_PROBE_TIMEOUT_S
        )
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"{type(exc).__name__}: {exc}"
    if done.returncode == 0:
        return None
    lines = [ln.strip() for ln in done.stderr.splitlines() if ln.strip()]
    return lines[-1] if lines else f"exit code {done.returncode}"


def select_backend() -> str:
    """Choose ``MUJOCO_GL`` before the first ``import mujoco``; return the backend name.

    A ``MUJOCO_GL`` already in the environment is kept. After ``mujoco`` has been imported this only
    reports the backend it uses.
    """
    if "mujoco" in sys.modules:
        return active_backend()
    chosen = os.environ.get("MUJOCO_GL", "").strip().lower()
    if chosen:
        return chosen
    for backend in BACKENDS:
        failure = _probe(backend)
        if failure is None:
            os.environ["MUJOCO_GL"] = backend
            return backend
        _probe_failures[backend] = failure
    os.environ["MUJOCO_GL"] = BACKENDS[0]  # Neither works: the first render explains why.
    return BACKENDS[0]


def active_backend() -> str:
    """The backend of the imported ``mujoco`` module: "egl", "osmesa", "glfw", ... or "none"."""
    mujoco = sys.modules.get("mujoco")
    if mujoco is None:
        return os.environ.get("MUJOCO_GL", "").strip().lower() or "glfw"
    context = getattr(mujoco, "GLContext", None)
    if context is None:
        return "none"
    module = str(getattr(context, "__module__", ""))
    return module.rsplit(".", 1)[-1] if module.startswith("mujoco.") else "none"


def backend_error(exc: BaseException | None = None) -> RenderBackendError:
    """A one-line :class:`RenderBackendError` explaining why no off-screen context could be made."""
    backend = active_backend()
    if backend not in BACKENDS:
        parts = [
            f"off-screen rendering is not available: mujoco was imported with backend {backend!r} "
            "(MUJOCO_GL unset, or not egl/osmesa), which needs a display; set MUJOCO_GL=egl "
            "(or MUJOCO_GL=osmesa) in the environment before mujoco is imported"
        ]
    else:
        parts = [f"off-screen rendering with MUJOCO_GL={backend} failed"]
    if exc is not None:
        lines = str(exc).strip().splitlines()
        parts.append(f"{type(exc).__name__}: {lines[0]}" if lines else type(exc).__name__)
    parts.extend(f"{name} probe failed: {failure}" for name, failure in _probe_failures.items())
    if backend in BACKENDS or _probe_failures:
        parts.append(INSTALL_HINT)
    return RenderBackendError("; ".join(parts))


def check_offscreen() -> None:
    """Raise :class:`RenderBackendError` early when the active backend cannot render off-screen."""
    backend = active_backend()
    if backend == "none" or (backend not in BACKENDS and not os.environ.get("DISPLAY")):
        raise backend_error()
