"""The recorder's defaults, in a module light enough for ``trackforce run --help`` (no rerun)."""

DEFAULT_LOG_RATE = 50.0
"""Hz: rate of the 3-D data (and of the plots unless ``plots_every_step``) when none is given."""
