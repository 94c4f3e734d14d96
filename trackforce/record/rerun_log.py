"""A rerun recording (``.rrd``) of a run: the vehicle in 3-D and every output column as a plot.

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
  sensor path magenta, sensor point magenta, CoG point yellow.

The geometry object needs: ``wheel_x_right``, ``wheel_x_left`` (shoe centres, front to rear,
m), ``y_right``, ``y_left`` (m), ``shoe_length``, ``shoe_width`` (m), ``cells`` (kx, ky),
``cog_height`` (m), ``sensor`` (x, y), ``hull_size`` (length, width, height, m); ``mass`` and
``gravity`` are not used. The road-wheel radius is not part of it: wheels are drawn with radius
0.4 × the closest wheel spacing, at most 0.3 m and at most half the CoG height.

Writing: the file is written to a temporary name in the target folder and renamed when complete
(``os.replace``); on any exception the temporary file is removed and ``path`` is left as it was
(absent, or the older file). The application id is ``trackforce`` and the recording is named
after the scenario. rerun is imported only when a recording is written (``import rerun`` takes
about half a second); the writing itself takes about 0.1 s for 60 000 rows of 81 columns at the
defaults (6 MB), about 1 s with ``plots_every_step`` (100 MB).
"""

from __future__ import annotations

import math
import os
import uuid
from pathlib import Path

import numpy as np

__all__ = ["write_rrd", "write_columns", "Recording", "SHEAR_SCALE", "LOAD_SCALE",
           "DEFAULT_LOG_RATE", "TIMELINE"]

APPLICATION_ID = "trackforce"
TIMELINE = "sim_time"
DEFAULT_LOG_RATE = 50.0
"""Hz: rate of the 3-D data (and of the plots unless ``plots_every_step``) when none is given."""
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


# --------------------------------------------------------------------------------------------
# public API


def write_rrd(result, path, log_rate: float | None = None, plots_every_step: bool = False, *,
              recording_id: str | None = None) -> Path:
    """Write the rerun recording of a run to ``path`` (see the module docstring for the content).

    Args:
      result: a run result with ``columns`` (name -> 1-D float64 array of the output rows, t
        first; SCENARIO.md names), ``geometry`` (see the module docstring) and ``scenario.name``
        (the recording's name).
      path: the ``.rrd`` file to write; replaced atomically when complete.
      log_rate: Hz, rate of the 3-D data and of the plots; None means ``DEFAULT_LOG_RATE``.
        A rate at or above the row rate logs every row.
      plots_every_step: log every row to ``plots/*`` (the 3-D data stays at ``log_rate``).
      recording_id: rerun's recording id; a fresh UUID by default.

    Returns the path written. Raises ``ValueError`` naming the bad argument or column.
    """
    return write_columns(result.columns, result.geometry, path, name=result.scenario.name,
                         log_rate=log_rate, plots_every_step=plots_every_step,
                         recording_id=recording_id)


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
    name (the recording's name), plots_every_step, recording_id (as for ``write_rrd``).
    """

    def __init__(self, path, geometry, log_rate: float | None = DEFAULT_LOG_RATE, *,
                 name: str = APPLICATION_ID, plots_every_step: bool = False,
                 recording_id: str | None = None):
        _check_log_rate(log_rate)
        _check_geometry(geometry)
        self.path = Path(path)
        self.geometry = geometry
        self.log_rate = log_rate
        self.name = str(name)
        self.plots_every_step = bool(plots_every_step)
        self.recording_id = recording_id
        self._names: tuple[str, ...] | None = None
        self._buf = np.empty((0, 0))
        self._n = 0
        self._closed = False

    def __len__(self) -> int:
        return self._n

    @property
    def columns(self) -> dict[str, np.ndarray]:
        """The rows buffered so far, as name -> 1-D float64 array (copies)."""
        if self._names is None:
            return {}
        return {k: self._buf[: self._n, j].copy() for j, k in enumerate(self._names)}

    def append(self, row) -> None:
        """Buffer one output row: a mapping column name -> float (the same columns every row)."""
        if self._closed:
            raise RuntimeError(f"Recording({str(self.path)!r}) is closed")
        if self._names is None:
            names = tuple(row)
            missing = [k for k in ("t", "x", "y", "yaw") if k not in names]
            if missing:
                raise ValueError(f"Recording.append: the first row lacks columns {missing}")
            self._names = names
            self._buf = np.empty((1024, len(names)))
        names = self._names
        try:
            values = [row[k] for k in names]
        except KeyError as err:
            raise ValueError(f"Recording.append: row {self._n} has no column {err.args[0]!r}") from None
        if len(row) != len(names):
            extra = sorted(set(row) - set(names))
            raise ValueError(f"Recording.append: row {self._n} has columns the first row did not: {extra}")
        if self._n == self._buf.shape[0]:
            self._buf = np.concatenate([self._buf, np.empty_like(self._buf)])
        try:
            self._buf[self._n] = values
        except (TypeError, ValueError):
            bad = [k for k, v in zip(names, values) if not isinstance(v, (int, float, np.number))]
            raise ValueError(f"Recording.append: row {self._n}: columns {bad} are not numbers") from None
        self._n += 1

    def close(self) -> Path:
        """Write the file (once) and return its path; later calls return the path again."""
        if self._closed:
            return self.path
        if self._n == 0:
            raise ValueError(f"Recording({str(self.path)!r}): no rows were appended")
        columns = self.columns
        self._closed = True
        self._buf = np.empty((0, 0))
        return write_columns(columns, self.geometry, self.path, name=self.name,
                             log_rate=self.log_rate, plots_every_step=self.plots_every_step,
                             recording_id=self.recording_id)

    def __enter__(self) -> Recording:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self._closed = True
            self._buf = np.empty((0, 0))


def write_columns(columns, geometry, path, *, name: str = APPLICATION_ID,
                  log_rate: float | None = None, plots_every_step: bool = False,
                  recording_id: str | None = None) -> Path:
    """``write_rrd`` from its parts: a columns mapping, a geometry and a recording name."""
    import rerun as rr

    _check_log_rate(log_rate)
    _check_geometry(geometry)
    cols = _check_columns(columns)
    t = cols["t"]
    rows3d = _subsample(t, DEFAULT_LOG_RATE if log_rate is None else float(log_rate))
    rows_plot = np.arange(t.size) if plots_every_step else rows3d
    # exact nanoseconds: rerun 0.41 reads float durations as seconds truncated to ns, and plain
    # int64 durations as whole seconds; timedelta64[ns] is taken as it is
    ns = np.round(t * 1e9).astype(np.int64).astype("timedelta64[ns]")

    path = Path(path)
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:12]}.tmp")  # same folder: os.replace
    rec = None
    try:
        rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id or str(uuid.uuid4()))
        if not rec.is_enabled():
            raise RuntimeError("rerun logging is disabled (is the environment variable RERUN set to off?)")
        rec.save(tmp, default_blueprint=_blueprint(cols))
        rec.send_recording_name(str(name))
        _log_geometry(rec, geometry)
        _log_paths(rec, cols, rows3d)
        _log_vehicle(rec, cols, geometry, rows3d, ns[rows3d])
        _log_plots(rec, cols, rows_plot, ns[rows_plot])
        rec.flush()
        rec.disconnect()
        os.replace(tmp, path)
    except BaseException:
        try:
            if rec is not None:
                rec.disconnect()
        finally:
            tmp.unlink(missing_ok=True)
        raise
    return path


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
    if n == 0:
        raise ValueError("columns have no rows")
    bad = [k for k, a in cols.items() if a.size != n]
    if bad:
        raise ValueError(f"columns {bad} do not have the {n} rows of column 't'")
    t = cols["t"]
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0.0):
        raise ValueError("column 't' must be finite and strictly increasing")
    return cols


def _subsample(t: np.ndarray, log_rate: float) -> np.ndarray:
    """Row indices logged at log_rate: multiples of round(row_rate / log_rate), plus the last."""
    if t.size == 1:
        return np.zeros(1, np.int64)
    row_rate = 1.0 / (t[1] - t[0])
    every = max(1, int(round(row_rate / log_rate)))
    rows = np.arange(0, t.size, every, dtype=np.int64)
    if rows[-1] != t.size - 1:
        rows = np.append(rows, t.size - 1)
    return rows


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


def _log_geometry(rec, geometry) -> None:
    import rerun as rr

    H = float(geometry.cog_height)
    ground = -H
    r = _wheel_radius(geometry)
    length, width, height = (float(v) for v in geometry.hull_size)
    zc = max(0.0, ground + r + 0.5 * height)
    pl, pw = float(geometry.shoe_length), float(geometry.shoe_width)
    kx, ky = (int(c) for c in geometry.cells)

    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log("world/vehicle/hull", rr.Boxes3D(half_sizes=[[length / 2, width / 2, height / 2]],
                                             centers=[[0.0, 0.0, zc]], colors=[_HULL_COLOR]),
            static=True)
    xp = -pl / 2 + (np.arange(kx) + 0.5) * pl / kx
    yp = -pw / 2 + (np.arange(ky) + 0.5) * pw / ky
    for side in SIDES:
        xs = np.asarray(getattr(geometry, f"wheel_x_{side}"), dtype=np.float64)
        y = float(getattr(geometry, f"y_{side}"))
        rec.log(f"world/vehicle/track_{side}",
                rr.LineStrips3D([_track_outline(xs, y, ground, r)], colors=[_TRACK_COLOR]),
                static=True)
        rec.log(f"world/vehicle/wheels_{side}",
                rr.Cylinders3D(lengths=np.full(xs.size, max(pw, 0.05)), radii=np.full(xs.size, r),
                               centers=np.column_stack([xs, np.full(xs.size, y), np.full(xs.size, ground + r)]),
                               rotation_axis_angles=[rr.RotationAxisAngle(axis=[1, 0, 0], degrees=90.0)] * xs.size,
                               colors=[_WHEEL_COLOR]),
                static=True)
        shape = (xs.size, kx, ky)  # shoe, then along x, then along y
        cx = np.broadcast_to(xs[:, None, None] + xp[None, :, None], shape).ravel()
        cy = np.broadcast_to(y + yp[None, None, :], shape).ravel()
        rec.log(f"world/vehicle/shoes_{side}",
                rr.Boxes3D(centers=np.column_stack([cx, cy, np.full(cx.size, ground + 0.005)]),
                           half_sizes=[[pl / kx / 2, pw / ky / 2, 0.005]], colors=[_TRACK_COLOR]),
                static=True)
    rec.log("world/vehicle/cog", rr.Points3D([[0.0, 0.0, 0.0]], colors=[_COG_COLOR], radii=[0.05]),
            static=True)
    sx, sy = (float(v) for v in geometry.sensor)
    rec.log("world/vehicle/sensor", rr.Points3D([[sx, sy, ground + PATH_Z]], colors=[_SENSOR_COLOR],
                                                radii=[0.05]), static=True)


def _log_paths(rec, cols, rows) -> None:
    import rerun as rr

    for what, xk, yk, color in (("cog", "x", "y", _COG_COLOR),
                                ("sensor", "sensor_x", "sensor_y", _SENSOR_COLOR)):
        if xk in cols and yk in cols:
            strip = np.column_stack([cols[xk][rows], cols[yk][rows], np.full(rows.size, PATH_Z)])
            rec.log(f"world/path/{what}", rr.LineStrips3D([strip], colors=[color], radii=[0.02]),
                    static=True)


# --------------------------------------------------------------------------------------------
# temporal data


def _log_vehicle(rec, cols, geometry, rows, times) -> None:
    import rerun as rr

    index = [rr.TimeColumn(TIMELINE, duration=times)]
    N = rows.size
    H = float(geometry.cog_height)
    yaw = cols["yaw"][rows]
    quat = np.zeros((N, 4))
    quat[:, 2] = np.sin(0.5 * yaw)
    quat[:, 3] = np.cos(0.5 * yaw)
    translation = np.column_stack([cols["x"][rows], cols["y"][rows], np.full(N, H)])
    rec.send_columns("world/vehicle", indexes=index,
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
            rec.log(f"world/vehicle/shear/{side}", rr.Arrows3D.from_fields(
                origins=origins, colors=[_SHEAR_COLOR[side]]), static=True)
            rec.send_columns(f"world/vehicle/shear/{side}", indexes=index,
                             columns=rr.Arrows3D.columns(vectors=vec.reshape(N * n, 3)).partition([n] * N))
        load_keys = [f"load_{side}_{i}" for i in range(1, n + 1)]
        if all(k in cols for k in load_keys):
            vec = np.zeros((N, n, 3))
            vec[:, :, 2] = np.column_stack([cols[k][rows] for k in load_keys]) * LOAD_SCALE
            rec.log(f"world/vehicle/load/{side}", rr.Arrows3D.from_fields(
                origins=origins, colors=[_LOAD_COLOR[side]]), static=True)
            rec.send_columns(f"world/vehicle/load/{side}", indexes=index,
                             columns=rr.Arrows3D.columns(vectors=vec.reshape(N * n, 3)).partition([n] * N))


def _log_plots(rec, cols, rows, times) -> None:
    import rerun as rr

    index = [rr.TimeColumn(TIMELINE, duration=times)]
    for k, a in cols.items():
        if k == "t":
            continue
        rec.send_columns(f"plots/{k}", indexes=index, columns=rr.Scalars.columns(scalars=a[rows]))


# --------------------------------------------------------------------------------------------
# blueprint


def _blueprint(cols):
    """The default layout: the 3-D view beside time-series panels of the columns present."""
    import rerun.blueprint as rrb

    def present(names):
        return [f"/plots/{k}" for k in names if k in cols]

    def numbered(prefix):
        return sorted((k for k in cols if k.startswith(prefix) and k[len(prefix):].isdigit()),
                      key=lambda k: int(k[len(prefix):]))

    panels = [
        ("speeds [m/s]", present(["vx", "vy", "speed", "vt_right", "vt_left"])),
        ("yaw rate [rad/s], side-slip [rad]", present(["omega", "beta"])),
        ("loads, right track [N]", present(numbered("load_right_"))),
        ("loads, left track [N]", present(numbered("load_left_"))),
        ("track tensions [N]", present(["tension_front_right", "tension_rear_right",
                                        "tension_front_left", "tension_rear_left"])),
        ("track forces [N]", present(["force_right", "force_left",
                                      "resistance_right", "resistance_left"])),
    ]
    views = [rrb.TimeSeriesView(name=title, origin="/plots", contents=contents)
             for title, contents in panels if contents]
    spatial = rrb.Spatial3DView(name="vehicle", origin="/world", line_grid=rrb.LineGrid3D(visible=True))
    layout = rrb.Horizontal(spatial, rrb.Vertical(*views), column_shares=[3, 2]) if views else spatial
    return rrb.Blueprint(layout, rrb.TimePanel(timeline=TIMELINE), collapse_panels=False)
