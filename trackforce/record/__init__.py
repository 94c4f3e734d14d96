"""Rerun recordings of runs: ``write_rrd(result, "out.rrd")``, or ``Recording`` for your own loop.

See ``trackforce.record.rerun_log`` for what is logged where, the arrow scales and colours.
Open a recording with ``rerun out.rrd``. Importing this package does not import rerun.
"""

from .rerun_log import (DEFAULT_LOG_RATE, LOAD_SCALE, SHEAR_SCALE, TIMELINE, Recording,
                        write_columns, write_rrd)

__all__ = ["write_rrd", "write_columns", "Recording", "DEFAULT_LOG_RATE", "SHEAR_SCALE",
           "LOAD_SCALE", "TIMELINE"]
