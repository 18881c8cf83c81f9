"""``storm gui``: serve the page on a local address until Ctrl-C (SIGINT) or SIGTERM, then stop the
server and return 0. The page's client ships inside the viser wheel: nothing is fetched from the internet."""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Callable, Sequence
from typing import Any

#: The address served by default: this machine only.
DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8080
#: The mechanism shown when none is named.
DEFAULT_MODEL = "3-rps"


class GuiServer:
    """A running page: the viser ``server``, the :class:`storm_sim.gui.GuiApp` ``app``, its ``url``.
    :meth:`stop` ends both (also on leaving a ``with`` block)."""

    def __init__(self, source: str = DEFAULT_MODEL, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT, *,
                 package_paths: Sequence[str] = (), allow_outside: bool = False) -> None:
        from storm_sim.gui._state import Design

        design = Design.open(source, package_paths=package_paths, allow_outside=allow_outside)
        import viser  # Lazy: a heavy optional dependency, only for the page.

        from storm_sim.gui._page import GuiApp

        self.server = viser.ViserServer(host=host, port=port, label="STORM-Sim", verbose=False)
        try:
            self.app = GuiApp(self.server, design, package_paths=tuple(package_paths),
                              allow_outside=allow_outside)
        except BaseException:
            self.server.stop()
            raise
        self.host = self.server.get_host()
        self.port = int(self.server.get_port())
        self.url = f"http://{self.host}:{self.port}/"

    def stop(self) -> None:
        self.app.close()
        self.server.stop()

    def __enter__(self) -> GuiServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


def serve(source: str = DEFAULT_MODEL, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT, *,
          package_paths: Sequence[str] = (), allow_outside: bool = False,
          ready: Callable[[GuiServer], Any] | None = None, restore_signals: bool = True) -> int:
    """Serve the page of ``source`` (a registered name or a file) at ``host:port`` (port 0: any free one),
    print the URL, and block until SIGINT or SIGTERM; then stop cleanly and return 0. ``ready`` is called
    with the running server (tests, benchmarks). ``restore_signals``: put the previous SIGINT and SIGTERM
    handlers back afterwards (else they are ignored from then on: the command line, which is ending, so
    that a late second Ctrl-C does not kill it on its way out)."""
    stop = threading.Event()
    # The handlers stay until the server has stopped: a second Ctrl-C (or a shell passing it on twice) must
    # not interrupt the stopping half-way, which would leave viser's threads running and the process alive.
    previous = {s: signal.signal(s, lambda *_: stop.set()) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        with GuiServer(source, host, port, package_paths=package_paths, allow_outside=allow_outside) as gui:
            print(f"storm gui: {source} at {gui.url} (Ctrl-C to stop)", flush=True)
            if ready is not None:
                ready(gui)
            while not stop.wait(0.2):
                pass
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler if restore_signals else signal.SIG_IGN)
    print("storm gui: stopped", file=sys.stderr, flush=True)
    return 0
