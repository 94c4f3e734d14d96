"""MuJoCo's own warnings, recorded instead of printed.

By default MuJoCo prints ``WARNING: ...`` on standard output and appends it to ``MUJOCO_LOG.TXT``
in the working folder. ``recording()`` installs a handler (``mujoco.set_mju_user_warning``) that
appends each message to ``messages`` instead, and puts the previous handler back on exit:

    with mujoco_warnings.recording() as seen:
        ...                       # compile, step
    if seen: ...                  # the messages MuJoCo gave meanwhile (strings)

The handler is process-global (as MuJoCo's is) and is called from whichever thread steps, also
from compiled loops without the GIL (the binding takes it), so ``messages`` collects the
warnings of every run in the process; ``len(messages)`` before and after a chunk tells whether
that chunk warned (runs on several threads share the list).
"""

from __future__ import annotations

import contextlib
import threading

import mujoco

__all__ = ["messages", "recording"]

messages: list[str] = []
"""Every MuJoCo warning recorded since the outermost ``recording()`` began."""

_lock = threading.Lock()
_depth = 0          # nested recording() blocks
_previous = None    # the handler to put back when the outermost ends


def _record(message: str) -> None:
    messages.append(str(message).strip())


@contextlib.contextmanager
def recording():
    """Record MuJoCo's warnings in ``messages`` (cleared on entering the outermost one) instead
    of printing them and writing ``MUJOCO_LOG.TXT``; yields ``messages``."""
    global _depth, _previous
    with _lock:
        if _depth == 0:
            messages.clear()
            _previous = mujoco.get_mju_user_warning()
            mujoco.set_mju_user_warning(_record)
        _depth += 1
    try:
        yield messages
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0:
                mujoco.set_mju_user_warning(_previous)
                _previous = None
