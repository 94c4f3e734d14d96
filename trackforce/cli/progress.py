"""What a run shows on a terminal while it goes: the compile notice and a progress bar."""

from __future__ import annotations

import math
import sys
import threading
import time

__all__ = ["PROGRESS_DELAY", "CompileNotice", "ProgressBar", "clock"]

PROGRESS_DELAY = 2.0
"""A progress bar appears once a run has taken this long [s] (and only on a terminal)."""

clock = time.monotonic
"""The progress bar's clock [s] (tests replace it)."""


class CompileNotice:
    """The one-time "compiling kernels" line (on a terminal), whichever run compiles first."""

    def __init__(self):
        self._lock = threading.Lock()
        self._shown = False

    def __call__(self) -> None:
        with self._lock:
            if not self._shown:
                self._shown = True
                print("trackforce: compiling kernels (first run only, about 10 s)...",
                      file=sys.stderr, flush=True)


class ProgressBar:
    """A one-line progress bar on a terminal, drawn once a run has taken PROGRESS_DELAY s.

    The runner calls it with the fraction done; ``close`` erases the line.
    """

    WIDTH = 30
    """Characters of the bar, and most characters of its label."""

    def __init__(self, label: str, stream):
        self.label = label if len(label) <= self.WIDTH else label[:self.WIDTH - 3] + "..."
        self.stream = stream
        self.start = clock()
        self.last = None
        self.drawn = 0

    def __call__(self, fraction: float) -> None:
        now = clock()
        elapsed = now - self.start
        if elapsed < PROGRESS_DELAY or (self.last is not None and now - self.last < 0.1):
            return
        self.last = now
        f = float(fraction)
        f = 0.0 if math.isnan(f) else min(max(f, 0.0), 1.0)
        filled = int(f * self.WIDTH + 0.5)
        line = (f"{self.label} [{'#' * filled}{'.' * (self.WIDTH - filled)}] {100 * f:3.0f}%"
                f"  {elapsed:.0f} s")
        if 0 < f < 1:
            line += f", about {elapsed * (1 - f) / f:.0f} s left"
        self.stream.write("\r" + line + " " * max(0, self.drawn - len(line)))
        self.stream.flush()
        self.drawn = len(line)

    def close(self) -> None:
        if self.drawn:
            self.stream.write("\r" + " " * self.drawn + "\r")
            self.stream.flush()
            self.drawn = 0
