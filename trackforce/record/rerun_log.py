"""A rerun recording (``.rrd``) of a run: the vehicle in 3-D and every output column as a plot.

One vehicle: ``write_rrd``, ``write_columns`` or ``Recording`` (described below). Several
vehicles of one scene, and boxes (walls, crates): ``SceneRecording`` (see its docstring); each
vehicle is laid out exactly as the single one below with ``world/vehicle`` replaced by
``world/<segment>`` (``"a/"`` -> ``world/a``), ``world/path`` by ``world/path/<segment>`` and
``plots`` by ``plots/<segment>``.

Open one with ``rerun out.rrd`` (the viewer installed with rerun-sdk). It opens on the default
blueprint declared in ``_blueprint``: the 3-D view of ``world`` on the left, time-series panels
on the right (speeds; yaw rate and side-slip; loads of the right track; loads of the left
track; track tensions; track forces). All temporal data is on the timeline ``sim_time``, a
duration whose values are the run's ``t`` in exact integer nanoseconds (``round(t·1e9)``).

What is logged where (frames as in MODEL.md section 1: body x forward, y left, z up, origin at
the CoG; world z up, the ground is the plane z = 0):

Static entities (logged once, ``static=True``; under ``world/vehicle`` in the body frame, so the
one transform on ``world/vehicle`` moves them all):

- ``world``: ``ViewCoordinates.RIGHT_HAND_Z_UP``.
- ``world/vehicle/hull``: the hull box (``hull_size``), wireframe, centred on the CoG (raised if
  it would reach below the road-wheel axles).
- ``world/vehicle/track_<side>``: the track outline, a loop round the front and rear road wheels
  whose bottom run lies on the ground (body z = -cog_height).
- ``world/vehicle/wheels_<side>``: the road wheels, cylinders about the body y axis.
- ``world/vehicle/shoes_<side>``: the kx x ky cells of every loaded shoe, on the ground.
- ``world/vehicle/cog``, ``world/vehicle/sensor``: the CoG, and the sensor point on the ground.
- ``world/path/cog``, ``world/path/sensor``: ``LineStrips3D`` of the whole ground path of the CoG
  (x, y) and of the sensor (sensor_x, sensor_y), world frame, z = 0.01 m, at the 3-D rows.

Temporal entities (``send_columns``, timeline ``sim_time``):

- ``world/vehicle`` (3-D rows): ``Transform3D`` with translation (x, y, cog_height) and the
  rotation yaw about z, as the quaternion (0, 0, sin(yaw/2), cos(yaw/2)) (the same rotation as
  ``RotationAxisAngle(axis=[0, 0, 1], radians=yaw)``, computed in float64, bounded for any yaw).
- ``world/vehicle/shear/<side>`` (3-D rows): ``Arrows3D``, the shear force (qx_<side>_i,
  qy_<side>_i) of each shoe in the body frame, from the shoe centre on the ground; only when all
  those columns are present.
- ``world/vehicle/load/<side>`` (3-D rows): ``Arrows3D``, the normal load load_<side>_i of each
  shoe, pointing up from the shoe centre (the ground's push on the track).
- ``plots/<column>`` (plot rows): ``Scalars``, every column except ``t``, the exact float64
  values of the run (``plots/vx``, ``plots/load_right_3``, ...).

``<side>`` is ``right`` (track 1, y < 0) or ``left`` (track 2). Rows "3-D" are logged at
``log_rate`` (default 50 Hz); rows "plots" at the same rate, or every row with
``plots_every_step=True``. Rows are picked by index: every ``round(row_rate / log_rate)``-th
row from the first, and always the last one. The input track speeds are ``plots/vt_right`` and
``plots/vt_left``.

Scales and colours:

- shear arrows: 1 m per 10 kN (``SHEAR_SCALE``); right track red, left track blue;
- load arrows: 1 m per 10 kN (``LOAD_SCALE``, the same scale, so a shoe at full friction has a
  shear arrow as long as μ times its load arrow); right track orange, left track cyan; a wheel
  that lifted off has a zero-length load arrow;
- hull grey; track outlines and shoe cells dark grey; road wheels light grey; CoG path yellow;
  sensor path magenta, sensor point magenta, CoG point yellow.; boxes (``SceneRecording``) brown
  unless given a colour.

The geometry object needs: ``wheel_x_right``, ``wheel_x_left`` (shoe centres, front to rear,
m), ``y_right``, ``y_left`` (m), ``shoe_length``, ``shoe_width`` (m), ``cells`` (kx, ky),
``cog_height`` (m), ``sensor`` (x, y), ``hull_size`` (length, width, height, m); ``mass`` and
``gravity`` are not used. The road-wheel radius is not part of it: wheels are drawn with radius
0.4 × the closest wheel spacing, at most 0.3 m and at most half the CoG height.

Writing: a regular file (or a new path) is written to a temporary name in the target folder and
renamed when complete; on any exception the temporary file is removed and ``path`` is left as it
was (absent, or the older file). A symlink is followed to its target (written the same way); a
FIFO, a character device or ``-`` (standard output) is written directly (``trackforce.outfile``).
Rows are sent to the file as they come (``ColumnStream``), so a long run is never held in memory.
The application id is ``trackforce`` and the recording is named
after the scenario. ``entity`` and ``plots_prefix`` (``write_rrd``, ``write_columns``,
``Recording``) move ``world/vehicle`` to ``world/<entity>`` and ``plots`` to ``<plots_prefix>``
(the ground paths stay ``world/path``). rerun is imported only when a recording is written (``import rerun`` takes
about half a second); the writing itself takes about 0.1 s for 60 000 rows of 81 columns at the
defaults (6 MB), about 1 s with ``plots_every_step`` (100 MB).
"""

from __future__ import annotations

import math
import re
import uuid
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..outfile import OutputFile
from .defaults import DEFAULT_LOG_RATE

__all__ = ["write_rrd", "write_columns", "ColumnStream", "columns_geometry", "Recording",
           "SceneRecording", "geometries_of",
           "vehicle_segment", "SHEAR_SCALE", "LOAD_SCALE", "DEFAULT_LOG_RATE", "TIMELINE"]

APPLICATION_ID = "trackforce"
TIMELINE = "sim_time"
SHEAR_SCALE = 1.0e-4
"""m per N: shear arrows are 1 m long per 10 kN."""
LOAD_SCALE = 1.0e-4
"""m per N: load arrows are 1 m long per 10 kN."""
PATH_Z = 0.01
"""m: height of the ground paths above the ground plane."""

SIDES = ("right", "left")
_SHEAR_COLOR = {"right": (230, 60, 60), "left": (60, 110, 230)}
_LOAD_COLOR = {"right": (255, 165, 40), "left": (40, 200, 220)}
_HULL_COLOR = (170, 170, 170)
_TRACK_COLOR = (80, 80, 80)
_WHEEL_COLOR = (200, 200, 200)
_COG_COLOR = (240, 220, 40)
_SENSOR_COLOR = (220, 60, 220)
_BOX_COLOR = (150, 110, 70)


# --------------------------------------------------------------------------------------------
# public API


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
    cols = _check_columns(columns)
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
    sensor point where ``sensor_x, sensor_y`` put it in the first row."""
    from dataclasses import replace

    import mujoco

    from ..mj.tracks import Tracks
    from ..mj.vehicles import scene_path

    paper = Tracks(mujoco.MjModel.from_xml_path(str(scene_path("paper")))).geometry("")
    changes = {}
    for side in SIDES:
        n = len(_numbered(columns, f"load_{side}_"))
        xs = getattr(paper, f"wheel_x_{side}")
        if n and n != len(xs):
            changes[f"wheel_x_{side}"] = tuple(np.linspace(max(xs), min(xs), n).tolist())
    if all(k in columns for k in ("x", "y", "yaw", "sensor_x", "sensor_y")):
        x, y, yaw, sx, sy = (float(np.asarray(columns[k])[0]) for k in ("x", "y", "yaw", "sensor_x", "sensor_y"))
        c, s = math.cos(yaw), math.sin(yaw)
        changes["sensor"] = (c * (sx - x) + s * (sy - y), -s * (sx - x) + c * (sy - y))
    return replace(paper, **changes)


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
        _check_log_rate(log_rate)
        _check_geometry(geometry)
        self.entity = _check_entity(entity, "entity", reserved=_RESERVED_WORLD)
        self.plots_prefix = _check_entity(plots_prefix, "plots_prefix", reserved=("world",))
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
            cols = _check_columns(cols)
            blueprint = _blueprint(_vehicle_panels(cols, self.plots_prefix), self.plots_prefix, "vehicle")
            self._session = _Session(self.path, name=self.name, recording_id=self.recording_id,
                                     blueprint=blueprint)
            part = _Part(root=f"world/{self.entity}", path_root="world/path",
                         plots_root=self.plots_prefix, label=None, cols={}, geometry=self.geometry)
            self._part = _PartStream(self._session.rec, part, self.log_rate, self.plots_every_step)
        self._part.write(cols)

    def close(self) -> Path:
        """Complete the file; returns its path. Raises ValueError if no rows were written."""
        if self._part is None:
            raise ValueError("columns have no rows")
        try:
            self._part.finish()
        except BaseException:
            self.discard()
            raise
        return self._session.close()

    def discard(self) -> None:
        if self._session is not None:
            self._session.discard()


class Recording:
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
        _check_log_rate(log_rate)
        _check_geometry(geometry)
        self.entity = _check_entity(entity, "entity", reserved=_RESERVED_WORLD)
        self.plots_prefix = _check_entity(plots_prefix, "plots_prefix", reserved=("world",))
        self.path = Path(path)
        self.geometry = geometry
        self.log_rate = log_rate
        self.name = str(name)
        self.plots_every_step = bool(plots_every_step)
        self.recording_id = recording_id
        self._rows = _Rows("Recording.append")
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

    def __enter__(self) -> Recording:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self._closed = True
            self._rows.clear()


class SceneRecording:
    """Record several vehicles (and optional boxes) of one scene into one ``.rrd`` file.

    >>> tracks = trackforce.Tracks(model)                                # doctest: +SKIP
    >>> with SceneRecording("scene.rrd", geometries_of(tracks)) as rec:
    ...     rec.log_static_box("wall", center=[20, 0, 1], half_sizes=[0.2, 10, 1])
    ...     for step in range(n):
    ...         ...  # mj_step with the track forces
    ...         rec.append_all(data.time, {p: tracks.outputs(data, p) for p in tracks.prefixes})

    ``vehicles`` maps each vehicle's prefix (``"a/"``, ``"b/"``, ... as in ``Tracks.prefixes``) to
    its geometry (see the module docstring; ``geometries_of(tracks)`` builds them). The vehicle
    with prefix ``"a/"`` is drawn exactly as a single vehicle is, under ``world/a`` instead of
    ``world/vehicle`` (its segment is the prefix without the trailing "/", the empty prefix is
    ``vehicle``); its ground paths are ``world/path/a/cog`` and ``world/path/a/sensor`` (world
    frame, so not under the moving ``world/a``), and its columns are ``plots/a/<column>``, each
    series named "a <column>" in the legend. Boxes are ``world/obstacles/<name>``.

    Each vehicle's rows are buffered and checked as for ``Recording`` (its own ``t``, the same
    columns every row) and picked for logging on their own (``log_rate``, ``plots_every_step``).
    ``close`` writes the file once, atomically; leaving the ``with`` block through an exception
    writes nothing. The default blueprint shows ``world`` in one 3-D view and time-series
    panels per quantity with every vehicle in each (forward speed, yaw rate, side-slip, track
    speeds, track forces).

    Segments must be made of letters, digits, ``_``, ``-``, ``.``; ``path`` and ``obstacles``
    are reserved, and two prefixes may not map to the same segment.
    """

    def __init__(self, path, vehicles, log_rate: float | None = DEFAULT_LOG_RATE, *,
                 name: str = APPLICATION_ID, plots_every_step: bool = False,
                 recording_id: str | None = None):
        _check_log_rate(log_rate)
        if not hasattr(vehicles, "items") or len(vehicles) == 0:
            raise ValueError("vehicles must be a non-empty mapping prefix -> geometry")
        self.path = Path(path)
        self.log_rate = log_rate
        self.name = str(name)
        self.plots_every_step = bool(plots_every_step)
        self.recording_id = recording_id
        self.geometries: dict[str, object] = {}
        self.segments: dict[str, str] = {}
        seen: dict[str, str] = {}
        for prefix, geometry in vehicles.items():
            prefix = str(prefix)
            try:
                _check_geometry(geometry)
            except ValueError as err:
                raise ValueError(f"vehicle {prefix!r}: {err}") from None
            seg = vehicle_segment(prefix)
            if seg in seen:
                raise ValueError(f"vehicles {seen[seg]!r} and {prefix!r} both map to the entity "
                                 f"world/{seg}")
            seen[seg] = prefix
            self.geometries[prefix] = geometry
            self.segments[prefix] = seg
        self._rows = {p: _Rows(f"SceneRecording.append({p!r})") for p in self.geometries}
        self._boxes: dict[str, _Box] = {}
        self._closed = False

    @property
    def prefixes(self) -> list[str]:
        return list(self.geometries)

    def __len__(self) -> int:
        """The most rows buffered for any vehicle."""
        return max(len(r) for r in self._rows.values())

    def columns(self, prefix: str) -> dict[str, np.ndarray]:
        """The rows buffered so far for one vehicle, as name -> 1-D float64 array (copies)."""
        return self._buffer(prefix).columns()

    def append(self, prefix: str, row) -> None:
        """Buffer one output row of the vehicle ``prefix`` (``Tracks.outputs(data, prefix)``)."""
        self._check_open()
        self._buffer(prefix).append(row)

    def append_all(self, t, rows) -> None:
        """Buffer one row per vehicle: ``rows`` maps prefix -> row (any subset of the vehicles).

        ``t`` [s] is written as the rows' ``t`` where they lack one; a row whose own ``t`` differs
        from it is refused. ``t=None`` takes every row as it is.
        """
        self._check_open()
        for prefix in rows:
            self._buffer(prefix)  # every prefix known before anything is buffered
        for prefix, row in rows.items():
            if t is not None:
                if "t" in row:
                    if row["t"] != t:
                        raise ValueError(f"SceneRecording.append_all: the row of {prefix!r} has "
                                         f"t = {row['t']!r}, not {t!r}")
                else:
                    row = {"t": t, **row}
            self._buffer(prefix).append(row)

    def log_static_box(self, name: str, center, half_sizes, yaw: float = 0.0, color=None) -> None:
        """A box that never moves (a wall, a crate at rest): ``world/obstacles/<name>``.

        center (x, y, z) [m] in the world frame, half_sizes (hx, hy, hz) [m], yaw [rad] about
        world z, color (r, g, b) or (r, g, b, a) in 0-255 (default brown).
        """
        self._check_open()
        name = _check_entity(name, "box name", reserved=())
        if name in self._boxes:
            raise ValueError(f"box {name!r} is already logged")
        c = _vector(center, 3, f"box {name!r}: center")
        h = _vector(half_sizes, 3, f"box {name!r}: half_sizes")
        if np.any(h < 0.0):
            raise ValueError(f"box {name!r}: half_sizes must be >= 0, got {h.tolist()}")
        yaw = float(yaw)
        if not math.isfinite(yaw):
            raise ValueError(f"box {name!r}: yaw must be finite, got {yaw!r}")
        self._boxes[name] = _Box(name, h, _check_color(color, name), center=c,
                                 quat=np.array([0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw)]))

    def log_box_poses(self, name: str, times, centers, quats=None, *, half_sizes=None,
                      color=None, quat_order: str = "wxyz") -> None:
        """Poses of a moving box (e.g. a free crate): ``world/obstacles/<name>`` at ``times``.

        times (N,) [s]; centers (N, 3) [m], world frame; quats (N, 4), the box's orientation in
        the world frame, **w first** by default as MuJoCo stores them (``data.xquat[body]``, a
        free joint's ``qpos[3:7]``); ``quat_order="xyzw"`` for rerun's order; None: no rotation.
        Quaternions are normalised. half_sizes and color as for ``log_static_box``; without
        half_sizes, those of a box of the same name logged with ``log_static_box`` are taken,
        and the poses replace its fixed placement. Calling again for the same name adds poses
        (so it can be called once per step); they are logged sorted by time.
        """
        self._check_open()
        name = _check_entity(name, "box name", reserved=())
        if quat_order not in ("wxyz", "xyzw"):
            raise ValueError(f"quat_order must be 'wxyz' or 'xyzw', got {quat_order!r}")
        t = np.atleast_1d(np.asarray(times, dtype=np.float64))
        if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)):
            raise ValueError(f"box {name!r}: times must be a non-empty 1-D array of finite seconds")
        n = t.size
        c = _array(centers, (n, 3))
        if c is None:
            raise ValueError(f"box {name!r}: centers must be ({n}, 3) finite numbers, got {_shape(centers)}")
        if quats is None:
            q = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
        else:
            q = _array(quats, (n, 4))
            if q is None:
                raise ValueError(f"box {name!r}: quats must be ({n}, 4) finite numbers, got {_shape(quats)}")
            if quat_order == "wxyz":
                q = q[:, [1, 2, 3, 0]]
            norm = np.linalg.norm(q, axis=1)
            if np.any(norm < 1e-12):
                raise ValueError(f"box {name!r}: quats of zero length at rows {np.flatnonzero(norm < 1e-12)[:5].tolist()}")
            q = q / norm[:, None]
        box = self._boxes.get(name)
        if box is None or box.times is None:
            if half_sizes is None and box is None:
                raise ValueError(f"box {name!r}: give half_sizes (or log_static_box it first)")
            h = box.half_sizes if half_sizes is None else _vector(half_sizes, 3, f"box {name!r}: half_sizes")
            if np.any(h < 0.0):
                raise ValueError(f"box {name!r}: half_sizes must be >= 0, got {h.tolist()}")
            col = box.color if (color is None and box is not None) else _check_color(color, name)
            box = self._boxes[name] = _Box(name, h, col, times=[], centers=[], quats=[])
        elif half_sizes is not None or color is not None:
            h = _vector(half_sizes, 3, f"box {name!r}: half_sizes") if half_sizes is not None else box.half_sizes
            if not np.array_equal(h, box.half_sizes) or (color is not None and _check_color(color, name) != box.color):
                raise ValueError(f"box {name!r}: half_sizes and color cannot change between calls")
        box.times.append(t)
        box.centers.append(c)
        box.quats.append(q)

    def close(self) -> Path:
        """Write the file (once) and return its path; later calls return the path again."""
        if self._closed:
            return self.path
        empty = [p for p, r in self._rows.items() if len(r) == 0]
        if empty:
            raise ValueError(f"SceneRecording({str(self.path)!r}): no rows were appended for vehicles {empty}")
        parts = []
        for prefix, rows in self._rows.items():
            seg = self.segments[prefix]
            try:
                cols = _check_columns(rows.columns())
            except ValueError as err:
                raise ValueError(f"vehicle {prefix!r}: {err}") from None
            parts.append(_Part(root=f"world/{seg}", path_root=f"world/path/{seg}",
                               plots_root=f"plots/{seg}", label=seg, cols=cols,
                               geometry=self.geometries[prefix]))
        boxes = list(self._boxes.values())
        self._closed = True
        for rows in self._rows.values():
            rows.clear()
        self._boxes = {}
        return _write(self.path, parts, boxes, name=self.name, log_rate=self.log_rate,
                      plots_every_step=self.plots_every_step, recording_id=self.recording_id,
                      blueprint=_blueprint(_scene_panels(parts), "plots", "scene"))

    def __enter__(self) -> SceneRecording:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self._closed = True
            for rows in self._rows.values():
                rows.clear()
            self._boxes = {}

    def _check_open(self) -> None:
        if self._closed:
            raise RuntimeError(f"SceneRecording({str(self.path)!r}) is closed")

    def _buffer(self, prefix) -> _Rows:
        try:
            return self._rows[prefix]
        except (KeyError, TypeError):
            raise ValueError(f"SceneRecording: no vehicle with prefix {prefix!r}; vehicles: "
                             f"{', '.join(map(repr, self._rows))}") from None


def vehicle_segment(prefix: str) -> str:
    """The entity segment of a vehicle prefix: ``"a/"`` -> ``"a"``, ``""`` -> ``"vehicle"``."""
    p = str(prefix)
    seg = p[:-1] if p.endswith("/") else p
    if seg == "":
        return "vehicle"
    if not _SEGMENT.fullmatch(seg) or seg in _RESERVED_WORLD:
        raise ValueError(f"vehicle prefix {prefix!r}: the entity segment {seg!r} must be letters, "
                         f"digits, '_', '-', '.' and not one of {list(_RESERVED_WORLD)}")
    return seg


def geometries_of(tracks) -> dict[str, object]:
    """prefix -> recording geometry of every vehicle of a ``trackforce.Tracks``.

    The hull box is the vehicle's ``<prefix>hull_collision`` geom when the model has one (as
    ``trackforce.run`` draws it), else a box round the road wheels.
    """
    return {prefix: tracks.geometry(prefix) for prefix in tracks.prefixes}


# --------------------------------------------------------------------------------------------
# the writer shared by the single- and multi-vehicle recordings


@dataclass
class _Part:
    """One vehicle of a recording and where it goes."""

    root: str          # entity of the moving body frame, "world/vehicle"
    path_root: str     # parent of the ground paths (world frame), "world/path"
    plots_root: str    # parent of the plotted columns, "plots"
    label: str | None  # series names "<label> <column>", or None for the viewer's default
    cols: dict
    geometry: object


@dataclass
class _Box:
    name: str
    half_sizes: np.ndarray
    color: tuple
    center: np.ndarray | None = None  # static placement
    quat: np.ndarray | None = None    # xyzw
    times: list | None = None         # moving: lists of arrays, one per log_box_poses call
    centers: list | None = None
    quats: list | None = None


def _nanoseconds(t: np.ndarray) -> np.ndarray:
    # exact nanoseconds: rerun 0.41 reads float durations as seconds truncated to ns, and plain
    # int64 durations as whole seconds; timedelta64[ns] is taken as it is
    return np.round(t * 1e9).astype(np.int64).astype("timedelta64[ns]")


def _write(path, parts, boxes, *, name, log_rate, plots_every_step, recording_id, blueprint) -> Path:
    """A whole recording at once: each part's columns streamed in one piece, then the boxes."""
    session = _Session(path, name=name, recording_id=recording_id, blueprint=blueprint)
    try:
        for part in parts:
            stream = _PartStream(session.rec, part, log_rate, plots_every_step)
            stream.write(part.cols)
            stream.finish()
        for box in boxes:
            _log_box(session.rec, box)
    except BaseException:
        session.discard()
        raise
    return session.close()


class _Session:
    """A rerun recording stream saving into one output file (``trackforce.outfile``): a temporary
    file renamed into place by ``close`` (or a special file / standard output written directly);
    ``discard`` leaves no file. ``path`` may be an ``OutputFile`` whose commit the caller keeps."""

    def __init__(self, path, *, name, recording_id, blueprint):
        import rerun as rr

        self.owned = not isinstance(path, OutputFile)
        self.output = OutputFile(path) if self.owned else path
        self.rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id or str(uuid.uuid4()))
        if not self.rec.is_enabled():
            raise RuntimeError("rerun logging is disabled (is the environment variable RERUN set to off?)")
        try:
            target = self.output.stage()
            if target is None:
                self.rec.stdout(default_blueprint=blueprint)
            else:
                self.rec.save(target, default_blueprint=blueprint)
            self.rec.send_recording_name(str(name))
            self.rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        except BaseException:
            self.discard()
            raise

    def close(self) -> Path:
        try:
            self.rec.flush()
            self.rec.disconnect()
        except RuntimeError as err:   # rerun's file writer died: a full disk, most likely
            error = _write_error(self.output, err)   # before the discard frees the space
            self.discard()
            raise error from None
        except BaseException:
            self.discard()
            raise
        if self.owned:
            self.output.commit()
        return Path(self.output.name)

    def discard(self) -> None:
        try:
            self.rec.disconnect()
        finally:
            self.output.discard()


_PATH_COLUMNS = ("x", "y", "sensor_x", "sensor_y")


def _write_error(output: OutputFile, err: RuntimeError) -> OSError:
    """rerun reports a failed file write as a RuntimeError without its cause (and logs the OS
    error itself): an OSError naming the file, ENOSPC when its folder has no space left."""
    import errno
    import os

    folder = output.target.parent if output.target is not None else None
    try:
        full = folder is not None and os.statvfs(folder).f_bavail == 0
    except OSError:
        full = False
    if full:
        return OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), output.name)
    return OSError(errno.EIO, f"rerun could not write the recording ({err})", output.name)


class _PartStream:
    """One vehicle's rows logged as they arrive, chunk by chunk, so a long run is never kept.

    Rows are picked by their index in the whole run: every ``round(row_rate / log_rate)``-th row
    from the first (the row rate from the first two rows' times), and the last row, which is known only at ``finish``. Picked rows wait in a buffer of
    at most ``FLUSH_ROWS`` rows before they are sent (``send_columns``); the ground paths keep
    (x, y) of the 3-D rows until ``finish`` logs them.
    """

    FLUSH_ROWS = 4096

    def __init__(self, rec, part: _Part, log_rate, plots_every_step: bool):
        self.rec, self.part = rec, part
        self.rate = DEFAULT_LOG_RATE if log_rate is None else float(log_rate)
        self.plots_every_step = plots_every_step
        self.n = 0                  # rows seen
        self.t_first = None         # t of row 0 [s]
        self.t_prev = None          # t of the last row seen [s]
        self.every = None           # log every `every`-th row
        self.tail = None            # the last row seen, if it was not picked: {column: (1,)}
        self.buf3d, self.bufplot = [], []
        self.path = {k: [] for k in _PATH_COLUMNS}   # the ground-path columns at the 3-D rows
        self.names = None
        _log_geometry(rec, part.geometry, part.root)

    def write(self, cols: dict) -> None:
        """Log a chunk of rows: ``cols`` maps column -> 1-D float64 array (same length, t first
        among ``t, x, y, yaw``), the same columns every chunk, times going on increasing."""
        cols = _check_columns(cols)
        if self.names is None:
            self.names = tuple(cols)
        elif tuple(cols) != self.names:
            raise ValueError("columns changed between chunks of the recording")
        t = cols["t"]
        if t.size == 0:
            return
        if self.t_prev is not None and not t[0] > self.t_prev:
            raise ValueError("column 't' must be finite and strictly increasing")
        index = np.arange(self.n, self.n + t.size)
        if self.t_first is None:
            self.t_first = float(t[0])
        if self.every is None and self.n + t.size >= 2:
            t1 = t[1] if self.n == 0 else t[0]
            self.every = max(1, int(round(1.0 / ((t1 - self.t_first) * self.rate))))
        every = self.every or 1
        picked = index % every == 0
        self._keep(self.buf3d, cols, picked)
        self._keep(self.bufplot, cols, np.ones(t.size, bool) if self.plots_every_step else picked)
        self.tail = None if picked[-1] else {k: a[-1:] for k, a in cols.items()}
        self.n += t.size
        self.t_prev = float(t[-1])
        if sum(len(c["t"]) for c in self.bufplot) >= self.FLUSH_ROWS:
            self._flush()

    def finish(self) -> None:
        """Log the last row (if not picked yet), what is buffered, and the ground paths."""
        if self.n == 0:
            raise ValueError("columns have no rows")
        if self.tail is not None:
            self._keep(self.buf3d, self.tail)
            if not self.plots_every_step:      # with it, the tail is among the plot rows already
                self._keep(self.bufplot, self.tail)
            self.tail = None
        self._flush()
        _log_paths(self.rec, {k: np.concatenate(v) for k, v in self.path.items() if v},
                   self.part.path_root)

    def _keep(self, buffer: list, cols: dict, rows=None) -> None:
        picked = cols if rows is None else {k: a[rows] for k, a in cols.items()}
        if picked["t"].size == 0:
            return
        buffer.append(picked)
        if buffer is self.buf3d:
            for k, v in self.path.items():
                if k in picked:
                    v.append(picked[k])

    def _flush(self) -> None:
        for buffer, log in ((self.buf3d, self._log_3d), (self.bufplot, self._log_plot)):
            if buffer:
                cols = {k: np.concatenate([c[k] for c in buffer]) for k in buffer[0]}
                log(cols, _nanoseconds(cols["t"]))
                buffer.clear()

    def _log_3d(self, cols, ns) -> None:
        _log_vehicle(self.rec, cols, self.part.geometry, np.arange(ns.size), ns, self.part.root)

    def _log_plot(self, cols, ns) -> None:
        _log_plots(self.rec, cols, np.arange(ns.size), ns, self.part.plots_root, self.part.label)


class _Rows:
    """Rows of one vehicle: the same columns every row, growing float64 buffer."""

    def __init__(self, label: str):
        self.label = label
        self._names: tuple[str, ...] | None = None
        self._buf = np.empty((0, 0))
        self._n = 0

    def __len__(self) -> int:
        return self._n

    def clear(self) -> None:
        self._buf = np.empty((0, 0))

    def columns(self) -> dict[str, np.ndarray]:
        if self._names is None or self._buf.size == 0:
            return {}
        return {k: self._buf[: self._n, j].copy() for j, k in enumerate(self._names)}

    def append(self, row) -> None:
        label = self.label
        if self._names is None:
            names = tuple(row)
            missing = [k for k in ("t", "x", "y", "yaw") if k not in names]
            if missing:
                raise ValueError(f"{label}: the first row lacks columns {missing}")
            self._names = names
            self._buf = np.empty((1024, len(names)))
        names = self._names
        try:
            values = [row[k] for k in names]
        except KeyError as err:
            raise ValueError(f"{label}: row {self._n} has no column {err.args[0]!r}") from None
        if len(row) != len(names):
            extra = sorted(set(row) - set(names))
            raise ValueError(f"{label}: row {self._n} has columns the first row did not: {extra}")
        if self._n == self._buf.shape[0]:
            self._buf = np.concatenate([self._buf, np.empty_like(self._buf)])
        try:
            self._buf[self._n] = values
        except (TypeError, ValueError):
            bad = [k for k, v in zip(names, values) if not isinstance(v, (int, float, np.number))]
            raise ValueError(f"{label}: row {self._n}: columns {bad} are not numbers") from None
        self._n += 1


# --------------------------------------------------------------------------------------------
# checks


def _check_log_rate(log_rate) -> None:
    if log_rate is None:
        return
    try:
        ok = math.isfinite(float(log_rate)) and float(log_rate) > 0.0
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ValueError(f"log_rate must be a number > 0 [Hz] or None, got {log_rate!r}")


_GEOMETRY_FIELDS = ("wheel_x_right", "wheel_x_left", "y_right", "y_left", "shoe_length",
                    "shoe_width", "cells", "cog_height", "sensor", "hull_size")


def _check_geometry(geometry) -> None:
    missing = [f for f in _GEOMETRY_FIELDS if not hasattr(geometry, f)]
    if missing:
        raise ValueError(f"geometry lacks {missing} (needs {list(_GEOMETRY_FIELDS)})")
    for side in SIDES:
        if len(getattr(geometry, f"wheel_x_{side}")) < 1:
            raise ValueError(f"geometry.wheel_x_{side} is empty")
    if len(geometry.cells) != 2 or min(int(c) for c in geometry.cells) < 1:
        raise ValueError(f"geometry.cells must be (kx, ky) >= 1, got {geometry.cells!r}")
    if len(geometry.hull_size) != 3 or len(geometry.sensor) != 2:
        raise ValueError("geometry.hull_size must be (length, width, height) and geometry.sensor (x, y)")


_SEGMENT = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\-]*")
_RESERVED_WORLD = ("path", "obstacles")
"""Entities directly under ``world`` that a vehicle cannot be: the ground paths, the boxes."""


def _check_entity(value, what: str, reserved=()) -> str:
    """An entity path of one or more '/'-separated segments (letters, digits, _ - .)."""
    s = str(value).strip("/")
    parts = s.split("/")
    if not s or not all(_SEGMENT.fullmatch(p) for p in parts) or parts[0] in reserved:
        extra = f", not starting with one of {list(reserved)}" if reserved else ""
        raise ValueError(f"{what} must be an entity path of letters, digits, '_', '-', '.' "
                         f"segments{extra}; got {value!r}")
    return s


def _vector(value, n: int, what: str) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        a = np.empty(0)
    if a.size != n or not np.all(np.isfinite(a)):
        raise ValueError(f"{what} must be {n} finite numbers, got {value!r}")
    return a


def _array(value, shape) -> np.ndarray | None:
    """value as finite float64 of ``shape`` (a flat (k,) for one row is accepted), else None."""
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        return None
    if a.size != shape[0] * shape[1] or a.ndim > 2 or not np.all(np.isfinite(a)):
        return None
    return a.reshape(shape)


def _shape(value) -> str:
    try:
        return f"shape {np.shape(value)}"
    except ValueError:
        return "a ragged sequence"


def _check_color(color, name: str) -> tuple:
    if color is None:
        return _BOX_COLOR
    try:
        c = tuple(int(v) for v in color)
    except (TypeError, ValueError):
        c = ()
    if len(c) not in (3, 4) or not all(0 <= v <= 255 for v in c):
        raise ValueError(f"box {name!r}: color must be (r, g, b) or (r, g, b, a) in 0-255, got {color!r}")
    return c


def _check_columns(columns) -> dict[str, np.ndarray]:
    cols = {}
    for k, v in columns.items():
        a = np.asarray(v, dtype=np.float64)
        if a.ndim != 1:
            raise ValueError(f"column {k!r} must be 1-D, got shape {a.shape}")
        cols[str(k)] = a
    missing = [k for k in ("t", "x", "y", "yaw") if k not in cols]
    if missing:
        raise ValueError(f"columns lack {missing}")
    n = cols["t"].size
    bad = [k for k, a in cols.items() if a.size != n]
    if bad:
        raise ValueError(f"columns {bad} do not have the {n} rows of column 't'")
    t = cols["t"]
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0.0):
        raise ValueError("column 't' must be finite and strictly increasing")
    return cols


# --------------------------------------------------------------------------------------------
# geometry in the body frame


def _wheel_radius(geometry) -> float:
    xs = sorted(float(x) for side in SIDES for x in getattr(geometry, f"wheel_x_{side}"))
    gaps = [b - a for a, b in zip(xs, xs[1:]) if b - a > 1e-9]
    r = 0.4 * min(gaps) if gaps else 0.3
    return min(r, 0.3, 0.5 * float(geometry.cog_height))


def _track_outline(xs, y: float, ground: float, r: float) -> np.ndarray:
    """Closed loop in the x-z plane at y: bottom run on the ground round front and rear wheels."""
    xf, xr = max(xs), min(xs)
    zc = ground + r
    a = np.linspace(-0.5 * np.pi, 0.5 * np.pi, 13)  # front half circle, bottom to top
    front = np.column_stack([xf + r * np.cos(a), np.full_like(a, y), zc + r * np.sin(a)])
    rear = np.column_stack([xr - r * np.cos(a), np.full_like(a, y), zc - r * np.sin(a)])
    return np.vstack([front, rear, front[:1]])


def _log_geometry(rec, geometry, root: str) -> None:
    import rerun as rr

    H = float(geometry.cog_height)
    ground = -H
    r = _wheel_radius(geometry)
    length, width, height = (float(v) for v in geometry.hull_size)
    zc = max(0.0, ground + r + 0.5 * height)
    pl, pw = float(geometry.shoe_length), float(geometry.shoe_width)
    kx, ky = (int(c) for c in geometry.cells)

    rec.log(f"{root}/hull", rr.Boxes3D(half_sizes=[[length / 2, width / 2, height / 2]],
                                       centers=[[0.0, 0.0, zc]], colors=[_HULL_COLOR]),
            static=True)
    xp = -pl / 2 + (np.arange(kx) + 0.5) * pl / kx
    yp = -pw / 2 + (np.arange(ky) + 0.5) * pw / ky
    for side in SIDES:
        xs = np.asarray(getattr(geometry, f"wheel_x_{side}"), dtype=np.float64)
        y = float(getattr(geometry, f"y_{side}"))
        rec.log(f"{root}/track_{side}",
                rr.LineStrips3D([_track_outline(xs, y, ground, r)], colors=[_TRACK_COLOR]),
                static=True)
        rec.log(f"{root}/wheels_{side}",
                rr.Cylinders3D(lengths=np.full(xs.size, max(pw, 0.05)), radii=np.full(xs.size, r),
                               centers=np.column_stack([xs, np.full(xs.size, y), np.full(xs.size, ground + r)]),
                               rotation_axis_angles=[rr.RotationAxisAngle(axis=[1, 0, 0], degrees=90.0)] * xs.size,
                               colors=[_WHEEL_COLOR]),
                static=True)
        shape = (xs.size, kx, ky)  # shoe, then along x, then along y
        cx = np.broadcast_to(xs[:, None, None] + xp[None, :, None], shape).ravel()
        cy = np.broadcast_to(y + yp[None, None, :], shape).ravel()
        rec.log(f"{root}/shoes_{side}",
                rr.Boxes3D(centers=np.column_stack([cx, cy, np.full(cx.size, ground + 0.005)]),
                           half_sizes=[[pl / kx / 2, pw / ky / 2, 0.005]], colors=[_TRACK_COLOR]),
                static=True)
    rec.log(f"{root}/cog", rr.Points3D([[0.0, 0.0, 0.0]], colors=[_COG_COLOR], radii=[0.05]),
            static=True)
    sx, sy = (float(v) for v in geometry.sensor)
    rec.log(f"{root}/sensor", rr.Points3D([[sx, sy, ground + PATH_Z]], colors=[_SENSOR_COLOR],
                                          radii=[0.05]), static=True)


def _log_paths(rec, cols, path_root: str) -> None:
    """The ground paths of the CoG and the sensor: ``cols`` holds x, y (and sensor_x, sensor_y)
    at the 3-D rows."""
    import rerun as rr

    for what, xk, yk, color in (("cog", "x", "y", _COG_COLOR),
                                ("sensor", "sensor_x", "sensor_y", _SENSOR_COLOR)):
        if xk in cols and yk in cols:
            strip = np.column_stack([cols[xk], cols[yk], np.full(cols[xk].size, PATH_Z)])
            rec.log(f"{path_root}/{what}", rr.LineStrips3D([strip], colors=[color], radii=[0.02]),
                    static=True)


# --------------------------------------------------------------------------------------------
# temporal data


def _log_vehicle(rec, cols, geometry, rows, times, root: str) -> None:
    import rerun as rr

    index = [rr.TimeColumn(TIMELINE, duration=times)]
    N = rows.size
    H = float(geometry.cog_height)
    yaw = cols["yaw"][rows]
    quat = np.zeros((N, 4))
    quat[:, 2] = np.sin(0.5 * yaw)
    quat[:, 3] = np.cos(0.5 * yaw)
    translation = np.column_stack([cols["x"][rows], cols["y"][rows], np.full(N, H)])
    rec.send_columns(root, indexes=index,
                     columns=rr.Transform3D.columns(translation=translation, quaternion=quat))

    for side in SIDES:
        xs = np.asarray(getattr(geometry, f"wheel_x_{side}"), dtype=np.float64)
        n = xs.size
        y = float(getattr(geometry, f"y_{side}"))
        origins = np.column_stack([xs, np.full(n, y), np.full(n, -H)])  # shoe centres, ground
        qx_keys = [f"qx_{side}_{i}" for i in range(1, n + 1)]
        qy_keys = [f"qy_{side}_{i}" for i in range(1, n + 1)]
        if all(k in cols for k in qx_keys + qy_keys):
            vec = np.zeros((N, n, 3))
            vec[:, :, 0] = np.column_stack([cols[k][rows] for k in qx_keys]) * SHEAR_SCALE
            vec[:, :, 1] = np.column_stack([cols[k][rows] for k in qy_keys]) * SHEAR_SCALE
            rec.log(f"{root}/shear/{side}", rr.Arrows3D.from_fields(
                origins=origins, colors=[_SHEAR_COLOR[side]]), static=True)
            rec.send_columns(f"{root}/shear/{side}", indexes=index,
                             columns=rr.Arrows3D.columns(vectors=vec.reshape(N * n, 3)).partition([n] * N))
        load_keys = [f"load_{side}_{i}" for i in range(1, n + 1)]
        if all(k in cols for k in load_keys):
            vec = np.zeros((N, n, 3))
            vec[:, :, 2] = np.column_stack([cols[k][rows] for k in load_keys]) * LOAD_SCALE
            rec.log(f"{root}/load/{side}", rr.Arrows3D.from_fields(
                origins=origins, colors=[_LOAD_COLOR[side]]), static=True)
            rec.send_columns(f"{root}/load/{side}", indexes=index,
                             columns=rr.Arrows3D.columns(vectors=vec.reshape(N * n, 3)).partition([n] * N))


def _log_plots(rec, cols, rows, times, plots_root: str, label: str | None = None) -> None:
    import rerun as rr

    index = [rr.TimeColumn(TIMELINE, duration=times)]
    for k, a in cols.items():
        if k == "t":
            continue
        if label is not None:
            rec.log(f"{plots_root}/{k}", rr.SeriesLines(names=[f"{label} {k}"]), static=True)
        rec.send_columns(f"{plots_root}/{k}", indexes=index, columns=rr.Scalars.columns(scalars=a[rows]))


def _log_box(rec, box) -> None:
    import rerun as rr

    entity = f"world/obstacles/{box.name}"
    if box.times is None:
        rec.log(entity, rr.Boxes3D(centers=[box.center], half_sizes=[box.half_sizes],
                                   quaternions=[rr.Quaternion(xyzw=box.quat)], colors=[box.color]),
                static=True)
        return
    t = np.concatenate(box.times)
    order = np.argsort(t, kind="stable")
    rec.log(entity, rr.Boxes3D(half_sizes=[box.half_sizes], colors=[box.color]), static=True)
    rec.send_columns(entity, indexes=[rr.TimeColumn(TIMELINE, duration=_nanoseconds(t[order]))],
                     columns=rr.Transform3D.columns(translation=np.concatenate(box.centers)[order],
                                                    quaternion=np.concatenate(box.quats)[order]))


# --------------------------------------------------------------------------------------------
# blueprint


def _numbered(cols, prefix):
    return sorted((k for k in cols if k.startswith(prefix) and k[len(prefix):].isdigit()),
                  key=lambda k: int(k[len(prefix):]))


def _vehicle_panels(cols, plots_root: str):
    """The panels of one vehicle: (title, entity paths)."""

    def present(names):
        return [f"/{plots_root}/{k}" for k in names if k in cols]

    return [
        ("speeds [m/s]", present(["vx", "vy", "speed", "vt_right", "vt_left"])),
        ("yaw rate [rad/s], side-slip [rad]", present(["omega", "beta"])),
        ("loads, right track [N]", present(_numbered(cols, "load_right_"))),
        ("loads, left track [N]", present(_numbered(cols, "load_left_"))),
        ("track tensions [N]", present(["tension_front_right", "tension_rear_right",
                                        "tension_front_left", "tension_rear_left"])),
        ("track forces [N]", present(["force_right", "force_left",
                                      "resistance_right", "resistance_left"])),
    ]


_SCENE_PANELS = (
    ("forward speed vx [m/s]", ("vx",)),
    ("yaw rate omega [rad/s]", ("omega",)),
    ("side-slip beta [rad]", ("beta",)),
    ("track speeds [m/s]", ("vt_right", "vt_left")),
    ("track forces [N]", ("force_right", "force_left")),
)


def _scene_panels(parts):
    """One panel per quantity, every vehicle in it."""
    return [(title, [f"/{p.plots_root}/{k}" for k in names for p in parts if k in p.cols])
            for title, names in _SCENE_PANELS]


def _blueprint(panels, plots_origin: str, spatial_name: str):
    """The default layout: the 3-D view of ``world`` beside the non-empty time-series panels."""
    import rerun.blueprint as rrb

    views = [rrb.TimeSeriesView(name=title, origin=f"/{plots_origin}", contents=contents)
             for title, contents in panels if contents]
    spatial = rrb.Spatial3DView(name=spatial_name, origin="/world", line_grid=rrb.LineGrid3D(visible=True))
    layout = rrb.Horizontal(spatial, rrb.Vertical(*views), column_shares=[3, 2]) if views else spatial
    return rrb.Blueprint(layout, rrb.TimePanel(timeline=TIMELINE), collapse_panels=False)
