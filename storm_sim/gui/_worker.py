"""One background thread that runs the latest request only: a slider drag sends many states, the page
needs the last one, so a request that arrives while another runs replaces the one waiting (the stale
ones are dropped, never queued). The UI thread only hands requests over; it never waits."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Generic, TypeVar

Request = TypeVar("Request")


class LatestWorker(Generic[Request]):
    """Runs ``handle(request)`` on its own thread for the most recent :meth:`submit` only.

    ``handled``: requests run; ``dropped``: requests replaced before they ran. An exception from
    ``handle`` goes to ``on_error(request, error)`` and the thread goes on.
    """

    def __init__(self, handle: Callable[[Request], None],
                 on_error: Callable[[Request, BaseException], None], name: str = "storm-gui-worker") -> None:
        self._handle = handle
        self._on_error = on_error
        self._cond = threading.Condition()
        self._pending: list[Request] = []
        self._busy = False
        self._stopped = False
        self.handled = 0
        self.dropped = 0
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._thread.start()

    def submit(self, request: Request) -> None:
        """Hand ``request`` over; a request still waiting is dropped."""
        with self._cond:
            if self._pending:
                self.dropped += 1
            self._pending[:] = [request]
            self._cond.notify()

    def idle(self, timeout: float | None = None) -> bool:
        """Wait until nothing is waiting or running; whether that happened within ``timeout`` seconds."""
        with self._cond:
            return self._cond.wait_for(lambda: not self._pending and not self._busy, timeout)

    def stop(self) -> None:
        """Stop the thread after the request running (the one waiting is dropped)."""
        with self._cond:
            self._stopped = True
            self._pending.clear()
            self._cond.notify_all()
        if threading.current_thread() is not self._thread:
            self._thread.join(timeout=5.0)

    def _run(self) -> None:
        while True:
            with self._cond:
                self._cond.wait_for(lambda: self._pending or self._stopped)
                if self._stopped:
                    return
                request = self._pending.pop()
                self._busy = True
            try:
                self._handle(request)
            except Exception as error:  # a bad state is the page's message, never a dead thread
                self._on_error(request, error)
            finally:
                with self._cond:
                    self.handled += 1
                    self._busy = False
                    self._cond.notify_all()
