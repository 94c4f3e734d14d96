"""Rerun recordings of runs: ``write_rrd(result, "out.rrd")``, or ``Recording`` for your own loop,
``SceneRecording`` for several vehicles (and boxes) of one scene.

The package by job: ``rerun_log`` (the API), ``scene`` (several vehicles, boxes), ``stream``
(writing the file as rows come), ``drawing`` (what is logged where, colours, arrow scales),
``shapes`` (the running gear to scale), ``blueprint`` (the layout the file opens on), ``checks``
and ``rows``; for the 3-D vehicle (MODEL.md section 13) ``drawing3d`` (its hull posed in 3-D,
wheels at their deflections, noses, arrows at the contacts), ``shapes3d`` (its running gear),
``pose`` (orientation from yaw, pitch, roll), ``ground`` (the ground it runs on) and ``contact``
(where its wheels touch that ground). None of them imports MuJoCo: the ground comes as data
(``trackforce.mj.ground_shapes.Ground``, in the geometry of a 3-D run). Open a recording with ``rerun out.rrd``; ``tools/screenshot_rrd.py`` renders one
to PNG without a display.

Recording is an optional extra (``pip install 'trackforce[rerun]'``: rerun-sdk and pyarrow, about
660 MB). Importing this package imports neither rerun nor ``rerun_log``; the names load on first
use. Without rerun-sdk, ``write_rrd``, ``write_columns``, ``Recording`` and ``SceneRecording``
are still there, and calling one raises ``RecordingUnavailable`` (an ``ImportError``) with the
one-line message ``MESSAGE``; ``require()`` raises it up front (the CLI calls it before any run
when ``--rrd`` is given).
"""

MESSAGE = "recording needs rerun-sdk: pip install 'trackforce[rerun]'"

_WRITERS = ("write_rrd", "write_columns", "Recording", "SceneRecording")
_HELPERS = ("geometries_of", "vehicle_segment", "DEFAULT_LOG_RATE", "SHEAR_SCALE", "LOAD_SCALE",
            "TIMELINE")

__all__ = [*_WRITERS, *_HELPERS, "RecordingUnavailable", "require", "MESSAGE"]


class RecordingUnavailable(ImportError):
    """rerun-sdk is not installed (or does not import): no recording can be written."""


def require() -> None:
    """Import rerun, or raise ``RecordingUnavailable`` with ``MESSAGE`` (``trackforce.extras``).

    When rerun is installed but fails to import (a missing dependency such as pyarrow), the
    message also names what failed, since reinstalling the extra is then not the whole answer.
    """
    from ..extras import missing

    why = missing("rerun")
    if why is not None:
        raise RecordingUnavailable(why)


def _unavailable(name: str, err: RecordingUnavailable):
    """A stand-in for the writer ``name`` that raises ``err``'s message when called."""
    def unavailable(*args, **kwargs):
        raise RecordingUnavailable(str(err)) from err.__cause__
    unavailable.__name__ = unavailable.__qualname__ = name
    unavailable.__doc__ = f"Unavailable: {err}."
    return unavailable


def __getattr__(name):
    if name in _WRITERS:
        try:
            require()
        except RecordingUnavailable as err:
            return _unavailable(name, err)
    elif name not in _HELPERS:
        raise AttributeError(f"module 'trackforce.record' has no attribute {name!r}")
    from . import rerun_log
    return getattr(rerun_log, name)


def __dir__():
    return sorted([*globals(), *_WRITERS, *_HELPERS])
