"""SIGINT/SIGTERM as a request to stop at the next safe point (a record boundary with
a checkpoint), for the run loop and the sweep: the handler only records the signal."""
from __future__ import annotations

import signal
import threading


class StopRequest:
    """Installed, SIGINT and SIGTERM set `signum` instead of raising; `restore` puts the
    previous handlers back. Outside the main thread (where Python cannot install signal
    handlers) it installs nothing and `signum` stays None."""

    def __init__(self) -> None:
        self.signum: int | None = None
        self._previous: dict[int, object] = {}

    def __call__(self, signum: int, frame) -> None:
        self.signum = signum

    def install(self) -> None:
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._previous[sig] = signal.signal(sig, self)

    def restore(self) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous.clear()
