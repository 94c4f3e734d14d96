"""The one error type of ``trackforce fit``: bad fit input, exit status 2."""

from __future__ import annotations


class FitError(ValueError):
    """Bad input to a fit (a measured log, a ``--free`` or ``--sigma`` item, a run that cannot be
    fitted): ``str(err)`` is the one-to-three-line message for the user, naming the file, line
    and column or the option and key. ``trackforce fit`` exits with status 2 on it."""
