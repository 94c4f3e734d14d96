"""SIGTERM as an exception: ``timeout``, CI cancellation and ``docker stop`` clean up as Ctrl-C does."""

from __future__ import annotations

import contextlib
import signal
import threading

__all__ = ["Terminated", "sigterm_raises"]


class Terminated(BaseException):
    """SIGTERM, raised in the main thread like KeyboardInterrupt so that every cleanup runs."""


@contextlib.contextmanager
def sigterm_raises():
    """While the command runs, SIGTERM raises ``Terminated`` in the main thread (its cleanup
    then removes every temporary file, as for Ctrl-C); the previous handler is put back."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def terminate(signum, frame):
        raise Terminated()

    previous = signal.signal(signal.SIGTERM, terminate)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
