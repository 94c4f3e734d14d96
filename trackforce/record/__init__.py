"""Rerun recordings of runs: ``write_rrd(result, "out.rrd")``, or ``Recording`` for your own loop,
``SceneRecording`` for several vehicles (and boxes) of one scene.

See ``trackforce.record.rerun_log`` for what is logged where, the arrow scales and colours.
Open a recording with ``rerun out.rrd``. Importing this package does not import rerun.
"""

from .rerun_log import (DEFAULT_LOG_RATE, LOAD_SCALE, SHEAR_SCALE, TIMELINE, Recording,
                        SceneRecording, geometries_of, vehicle_segment, write_columns, write_rrd)

__all__ = ["write_rrd", "write_columns", "Recording", "SceneRecording", "geometries_of",
           "vehicle_segment", "DEFAULT_LOG_RATE", "SHEAR_SCALE", "LOAD_SCALE", "TIMELINE"]
