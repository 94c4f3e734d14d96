"""A rerun recording (``.rrd``) of a run: the vehicle in 3-D and every output column as a plot.

One vehicle: ``write_rrd``, ``write_columns``, ``ColumnStream`` (rows as a run produces them)
or ``Recording`` (your own loop). Several vehicles of one scene, and boxes: ``SceneRecording``
(``scene``). Open a file with ``rerun out.rrd`` (the viewer installed with rerun-sdk); it opens
on the layout of ``blueprint``: the 3-D view following the vehicle, a map of the ground paths,
tabs of time series. What is drawn where, in which colours and at which arrow scales:
``drawing``; the running gear's shapes: ``shapes``. All temporal data is on the timeline
``sim_time``, a duration whose values are the run's ``t`` in exact integer nanoseconds
(``round(t·1e9)``); every column ``c`` but ``t`` is the series ``plots/c``, value for value.

Rows "3-D" are logged at ``log_rate`` (default 50 Hz); rows "plots" at the same rate, or every
row with ``plots_every_step=True``. Rows are picked by index: every ``round(row_rate /
log_rate)``-th row from the first, and always the last one.

The geometry object needs: ``wheel_x_right``, ``wheel_x_left`` (shoe centres, front to rear,
m), ``y_right``, ``y_left`` (m), ``shoe_length``, ``shoe_width`` (m), ``cells`` (kx, ky),
``cog_height`` (m), ``sensor`` (x, y), ``hull_size`` (length, width, height, m); optional
``wheel_radius`` and ``sprocket_radius`` (m, the declared ones; else the wheels are drawn 0.4
× the closest wheel spacing, at most 0.3 m and at most half the CoG height, the sprockets 0.8 of
that), ``mass`` and ``gravity`` (shading of the loaded shoes). A 3-D vehicle's geometry also has
``gear3d`` (``trackforce.mj.geometry.Gear3D``: wheel rest positions, track ends, noses) and
``ground`` (``trackforce.mj.ground_shapes.Ground`` or None); its columns must then hold ``z``,
``roll``, ``pitch`` (``drawing3d``), and the ground is drawn when the file is complete
(``ground``, round the run's paths).

Writing: a regular file (or a new path) is written to a temporary name in the target folder and
renamed when complete; on any exception the temporary file is removed and ``path`` is left as it
was (absent, or the older file). A symlink is followed to its target (written the same way); a
FIFO, a character device or ``-`` (standard output) is written directly (``trackforce.outfile``).
Rows are sent to the file as they come (``ColumnStream``), so a long run is never held in memory.
The application id is ``trackforce`` and the recording is named after the scenario. ``entity``
and ``plots_prefix`` (``write_rrd``, ``write_columns``, ``Recording``) move ``world/vehicle`` to
``world/<entity>`` and ``plots`` to ``<plots_prefix>`` (the ground paths stay ``world/path``).
rerun is imported only when a recording is written (``import rerun`` takes about half a
second); the writing itself takes about 0.1 s for 60 000 rows of 81 columns at the defaults
(6 MB), about 1 s with ``plots_every_step`` (100 MB).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ..outfile import KeptOnSuccess
from . import map_view
from .blueprint import blueprint
from .checks import (RESERVED_WORLD, SIDES, check_columns, check_entity, check_geometry,
                     check_log_rate, numbered, vehicle_segment)
from .defaults import DEFAULT_LOG_RATE
from .drawing import LOAD_SCALE, SHEAR_SCALE, TIMELINE
from .rows import Rows
from .scene import SceneRecording, geometries_of
from .stream import APPLICATION_ID, Part, PartStream, Session, log_ground

__all__ = ["write_rrd", "write_columns", "ColumnStream", "columns_geometry", "Recording",
           "SceneRecording", "geometries_of",
           "vehicle_segment", "SHEAR_SCALE", "LOAD_SCALE", "DEFAULT_LOG_RATE", "TIMELINE"]


def write_rrd(result, path, log_rate: float | None = None, plots_every_step: bool = False, *,
              recording_id: str | None = None, entity: str = "vehicle",
              plots_prefix: str = "plots", geometry=None) -> Path:
    """Write the rerun recording of a run to ``path`` (see the module docstring for the content).

    Args:
      result: a run result with ``columns`` (name -> 1-D float64 array of the output rows, t
        first; SCENARIO.md names), ``geometry`` (see the module docstring) and ``scenario.name``
        (the recording's name); or the columns mapping itself, as ``trackforce.run`` returns
        it: the geometry is then ``geometry`` if given, else ``columns_geometry(columns)`` (the
        paper vehicle's, with the wheel count and sensor point the columns show).
      path: the ``.rrd`` file to write (``trackforce.outfile``: a regular file is replaced
        atomically when complete, a FIFO, device or ``-`` written directly).
      log_rate: Hz, rate of the 3-D data and of the plots; None means ``DEFAULT_LOG_RATE``.
        A rate at or above the row rate logs every row.
      plots_every_step: log every row to ``plots/*`` (the 3-D data stays at ``log_rate``).
      recording_id: rerun's recording id; a fresh UUID by default.
      entity: the vehicle's entity under ``world`` (``world/<entity>``; default ``vehicle``).
      plots_prefix: the entity under which the columns are plotted (default ``plots``).
      geometry: overrides the result's geometry.

    Returns the path written. Raises ``ValueError`` naming the bad argument or column.
    """
    if isinstance(result, Mapping):
        columns, name = result, APPLICATION_ID
        geometry = columns_geometry(columns) if geometry is None else geometry
    else:
        columns, name = result.columns, result.scenario.name
        geometry = result.geometry if geometry is None else geometry
    return write_columns(columns, geometry, path, name=name,
                         log_rate=log_rate, plots_every_step=plots_every_step,
                         recording_id=recording_id, entity=entity, plots_prefix=plots_prefix)


def write_columns(columns, geometry, path, *, name: str = APPLICATION_ID,
                  log_rate: float | None = None, plots_every_step: bool = False,
                  recording_id: str | None = None, entity: str = "vehicle",
                  plots_prefix: str = "plots") -> Path:
    """``write_rrd`` from its parts: a columns mapping, a geometry and a recording name."""
    cols = check_columns(columns)
    if cols["t"].size == 0:
        raise ValueError("columns have no rows")
    stream = ColumnStream(path, geometry, name=name, log_rate=log_rate,
                          plots_every_step=plots_every_step, recording_id=recording_id,
                          entity=entity, plots_prefix=plots_prefix)
    try:
        stream.write_columns(cols)
    except BaseException:
        stream.discard()
        raise
    return stream.close()


def columns_geometry(columns):
    """A drawing geometry for output columns that came without one (``trackforce.run``): the
    paper vehicle's (``mjcf/paper``), with as many wheels per track as the columns have
    ``load_<side>_i`` (spread evenly over the paper's wheel span when that differs) and the
    sensor point where ``sensor_x, sensor_y`` put it in the first row. Columns of a 3-D run
    (``deflection_<side>_<i>``) get the 3-D paper vehicle's (``mj.body3d``) without a ground
    (the ground is not in the columns: the wheels' contacts are drawn in the hull's plane)."""
    from dataclasses import replace

    import mujoco

    from ..mj.tracks import Tracks
    from ..mj.vehicles import bare_scene_path

    if "deflection_right_1" in columns:
        from ..mj.body3d import make_3d
        from ..mj.declare import read_vehicle
        from ..mj.geometry import vehicle_geometry

        spec = mujoco.MjSpec.from_file(str(bare_scene_path("paper")))
        make_3d(spec)
        model = spec.compile()
        paper = replace(vehicle_geometry(model, read_vehicle(model, "")), ground=None)
    else:
        paper = Tracks(mujoco.MjModel.from_xml_path(str(bare_scene_path("paper")))).geometry("")
    changes = {}
    for side in SIDES:
        n = len(numbered(columns, f"load_{side}_"))
        xs = getattr(paper, f"wheel_x_{side}")
        if n and n != len(xs):
            changes[f"wheel_x_{side}"] = tuple(np.linspace(max(xs), min(xs), n).tolist())
    if all(k in columns for k in ("x", "y", "yaw", "sensor_x", "sensor_y")):
        x, y, yaw, sx, sy = (float(np.asarray(columns[k])[0]) for k in ("x", "y", "yaw", "sensor_x", "sensor_y"))
        c, s = math.cos(yaw), math.sin(yaw)
        changes["sensor"] = (c * (sx - x) + s * (sy - y), -s * (sx - x) + c * (sy - y))
    if paper.gear3d is not None and any(k.startswith("wheel_x_") for k in changes):
        z = paper.gear3d.wheel_rest[0][2]
        rest = tuple((float(x), float(getattr(paper, f"y_{side}")), z) for side in SIDES
                     for x in changes.get(f"wheel_x_{side}", getattr(paper, f"wheel_x_{side}")))
        changes["gear3d"] = replace(paper.gear3d, wheel_rest=rest)
    return replace(paper, **changes)


def _checked(geometry, log_rate, entity: str, plots_prefix: str) -> tuple[str, str]:
    """The recording options checked (ValueError naming the bad one): the entity and plots prefix."""
    check_log_rate(log_rate)
    check_geometry(geometry)
    return (check_entity(entity, "entity", reserved=RESERVED_WORLD),
            check_entity(plots_prefix, "plots_prefix", reserved=("world",)))


class ColumnStream:
    """One vehicle's recording written as a run produces its rows (``trackforce run --rrd``):
    only the rows picked for logging wait in memory, a few thousand at most, so a long run
    records in flat memory.

    >>> stream = ColumnStream("out.rrd", geometry)          # doctest: +SKIP
    >>> stream.write(rows, names)   # per chunk: 2-D array of rows, columns in ``names`` order
    >>> stream.close()              # complete the file (and put it in place)

    The file is the one ``write_columns`` writes from the same rows. ``path`` is a file name
    (put in place by ``close``) or a ``trackforce.outfile.OutputFile`` (then ``close`` leaves
    its ``commit`` to the caller); ``discard()`` stops and leaves no file. Other arguments as
    for ``write_columns``.
    """

    def __init__(self, path, geometry, *, name: str = APPLICATION_ID,
                 log_rate: float | None = None, plots_every_step: bool = False,
                 recording_id: str | None = None, entity: str = "vehicle",
                 plots_prefix: str = "plots"):
        self.entity, self.plots_prefix = _checked(geometry, log_rate, entity, plots_prefix)
        self.path, self.geometry, self.name = path, geometry, str(name)
        self.log_rate, self.plots_every_step = log_rate, bool(plots_every_step)
        self.recording_id = recording_id
        self._session = self._part = None

    def write(self, rows, names) -> None:
        """Log a chunk: ``rows`` a 2-D array (rows x len(names)), ``t`` among ``names`` (the
        argument order of ``CsvStream.write``)."""
        rows = np.asarray(rows, dtype=np.float64)
        if rows.ndim != 2 or rows.shape[1] != len(names):
            raise ValueError(f"ColumnStream.write: rows of shape {rows.shape} do not fit {len(names)} columns")
        self.write_columns({str(k): rows[:, j] for j, k in enumerate(names)})

    def write_columns(self, cols) -> None:
        """Log a chunk given as a mapping column -> 1-D array."""
        if self._part is None:
            self._session = Session(self.path, name=self.name, recording_id=self.recording_id)
            part = Part(root=f"world/{self.entity}", path_root="world/path",
                        plots_root=self.plots_prefix, label=None, cols={}, geometry=self.geometry)
            self._part = PartStream(self._session.rec, part, self.log_rate, self.plots_every_step)
        self._part.write(cols)

    def close(self) -> Path:
        """Complete the file; returns its path. Raises ValueError if no rows were written."""
        if self._part is None:
            raise ValueError("columns have no rows")
        try:
            self._part.finish()
            view = self._part.view()
            map_view.log_axes(self._session.rec, view.bounds)
            log_ground(self._session.rec, [self._part.part], [view])
            layout = blueprint([view])
        except BaseException:
            self.discard()
            raise
        return self._session.close(layout)

    def discard(self) -> None:
        if self._session is not None:
            self._session.discard()


class Recording(KeptOnSuccess):
    """Record a simulation loop of your own: rows in, one ``.rrd`` file out on ``close``.

    >>> with Recording("out.rrd", geometry, log_rate=50.0) as rec:   # doctest: +SKIP
    ...     for step in range(n):
    ...         ...  # your mj_step and trackforce force call
    ...         rec.append(tracks.outputs(data))                    # dict column -> float

    ``append`` buffers one row (a mapping column name -> number, SCENARIO.md names, ``t``, ``x``,
    ``y``, ``yaw`` required); every row must carry the same columns as the first. ``close``
    writes the file exactly as ``write_rrd`` does. Leaving the ``with`` block through an
    exception writes nothing (call ``close()`` yourself, e.g. in a ``finally``, to keep what was
    recorded up to a failure).

    Args: path, geometry (see the module docstring), log_rate [Hz] (None: ``DEFAULT_LOG_RATE``),
    name (the recording's name), plots_every_step, recording_id, entity, plots_prefix (as for
    ``write_rrd``). For several vehicles in one file use ``SceneRecording``.
    """

    def __init__(self, path, geometry, log_rate: float | None = DEFAULT_LOG_RATE, *,
                 name: str = APPLICATION_ID, plots_every_step: bool = False,
                 recording_id: str | None = None, entity: str = "vehicle",
                 plots_prefix: str = "plots"):
        self.entity, self.plots_prefix = _checked(geometry, log_rate, entity, plots_prefix)
        self.path = Path(path)
        self.geometry = geometry
        self.log_rate = log_rate
        self.name = str(name)
        self.plots_every_step = bool(plots_every_step)
        self.recording_id = recording_id
        self._rows = Rows("Recording.append")
        self._closed = False

    def __len__(self) -> int:
        return len(self._rows)

    @property
    def columns(self) -> dict[str, np.ndarray]:
        """The rows buffered so far, as name -> 1-D float64 array (copies)."""
        return self._rows.columns()

    def append(self, row) -> None:
        """Buffer one output row: a mapping column name -> float (the same columns every row)."""
        if self._closed:
            raise RuntimeError(f"Recording({str(self.path)!r}) is closed")
        self._rows.append(row)

    def close(self) -> Path:
        """Write the file (once) and return its path; later calls return the path again."""
        if self._closed:
            return self.path
        if len(self._rows) == 0:
            raise ValueError(f"Recording({str(self.path)!r}): no rows were appended")
        columns = self.columns
        self._closed = True
        self._rows.clear()
        return write_columns(columns, self.geometry, self.path, name=self.name,
                             log_rate=self.log_rate, plots_every_step=self.plots_every_step,
                             recording_id=self.recording_id, entity=self.entity,
                             plots_prefix=self.plots_prefix)

    def discard(self) -> None:
        """Drop the rows and write nothing (what leaving the ``with`` block through an exception does)."""
        self._closed = True
        self._rows.clear()
