"""Writing a recording: the rerun stream saving into one output file, and each vehicle's rows
logged as they arrive (picked at the 3-D rate, sent in chunks), so a long run is never kept.

Rows are picked by their index in the whole run: every ``round(row_rate / log_rate)``-th row
from the first (the row rate from the first two rows' times) and always the last one. The
layout (``blueprint``) is sent when the file is complete, since the map and the follow view are
framed on the paths and the first pose.
"""

from __future__ import annotations

import uuid
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..outfile import OutputFile
from . import drawing, drawing3d, map_view
from .blueprint import EYE_3D, PANEL_TABS, VehicleView, union
from .checks import check_columns
from .defaults import DEFAULT_LOG_RATE

APPLICATION_ID = "trackforce"
PATH_COLUMNS = ("x", "y", "sensor_x", "sensor_y", "z", "yaw", "pitch", "roll")
"""The columns kept at the 3-D rows for the ground paths (the last four: a 3-D vehicle's)."""


@dataclass
class Part:
    """One vehicle of a recording and where it goes."""

    root: str          # entity of the moving body frame, "world/vehicle"
    path_root: str     # parent of the ground paths (world frame), "world/path"
    plots_root: str    # parent of the plotted columns, "plots"
    label: str | None  # series names "<label> <column>", or None for the viewer's default
    cols: dict
    geometry: object
    color: tuple | None = None   # a scene's vehicle: its series, CoG path, footprint; None: one vehicle

class Session:
    """A rerun recording stream saving into one output file (``trackforce.outfile``): a temporary
    file renamed into place by ``close`` (or a special file / standard output written directly);
    ``discard`` leaves no file. ``path`` may be an ``OutputFile`` whose commit the caller keeps."""

    def __init__(self, path, *, name, recording_id):
        import rerun as rr

        self.owned = not isinstance(path, OutputFile)
        self.output = OutputFile(path) if self.owned else path
        self.rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id or str(uuid.uuid4()))
        if not self.rec.is_enabled():
            raise RuntimeError("rerun logging is disabled (is the environment variable RERUN set to off?)")
        try:
            target = self.output.stage()
            if target is None:
                self.rec.stdout()
            else:
                self.rec.save(target)
            self.rec.send_recording_name(str(name))
            self.rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        except BaseException:
            self.discard()
            raise

    def close(self, blueprint) -> Path:
        """Send ``blueprint`` as the default layout, complete the file, put it in place."""
        try:
            self.rec.send_blueprint(blueprint, make_active=False, make_default=True)
            self.rec.flush()
            self.rec.disconnect()
        except RuntimeError as err:   # rerun's file writer died: a full disk, most likely
            error = write_error(self.output, err)   # before the discard frees the space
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


def write_error(output: OutputFile, err: RuntimeError) -> OSError:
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


class PartStream:
    """One vehicle's rows logged as they arrive, chunk by chunk.

    Picked rows wait in a buffer of at most ``FLUSH_ROWS`` rows before they are sent
    (``send_columns``); the ground paths keep (x, y) of the 3-D rows until ``finish`` logs them,
    and each column's range is kept for the layout (``view``).
    """

    FLUSH_ROWS = 4096

    def __init__(self, rec, part: Part, log_rate, plots_every_step: bool):
        self.rec, self.part = rec, part
        self.rate = DEFAULT_LOG_RATE if log_rate is None else float(log_rate)
        self.plots_every_step = plots_every_step
        self.n = 0                  # rows seen
        self.t_first = None         # t of row 0 [s]
        self.t_prev = None          # t of the last row seen [s]
        self.every = None           # log every `every`-th row
        self.tail = None            # the last row seen, if it was not picked: {column: (1,)}
        self.buf3d, self.bufplot = [], []
        self.path = {k: [] for k in PATH_COLUMNS}   # the ground-path columns at the 3-D rows
        self.names = None
        self.start = None           # (x, y, yaw) of row 0
        self.base = 0.0             # m: the ground's height under the start (3-D: z - H of row 0)
        self.ranges: dict[str, tuple[float, float]] = {}
        self.styled = False         # the series' names and colours are logged
        self.three_d = drawing3d.is_3d(part.geometry)
        (drawing3d.log_vehicle_shape_3d if self.three_d else drawing.log_vehicle_shape)(rec, part.geometry, part.root)
        map_view.log_footprint(rec, part.geometry, part.root, part.color or drawing.COG_COLOR)

    def write(self, cols: dict) -> None:
        """Log a chunk of rows: ``cols`` maps column -> 1-D float64 array (same length, t first
        among ``t, x, y, yaw``), the same columns every chunk, times going on increasing."""
        cols = check_columns(cols)
        if self.names is None:
            if self.three_d:
                drawing3d.check_columns_3d(cols)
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
            self.start = tuple(float(cols[k][0]) for k in ("x", "y", "yaw"))
            self.base = float(cols["z"][0]) - float(self.part.geometry.cog_height) if self.three_d else 0.0
        if self.every is None and self.n + t.size >= 2:
            t1 = t[1] if self.n == 0 else t[0]
            self.every = max(1, int(round(1.0 / ((t1 - self.t_first) * self.rate))))
        every = self.every or 1
        picked = index % every == 0
        self._keep(self.buf3d, cols, picked)
        self._keep(self.bufplot, cols, np.ones(t.size, bool) if self.plots_every_step else picked)
        self._widen_ranges(cols)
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
        self.path = {k: np.concatenate(v) for k, v in self.path.items() if v}
        color = self.part.color or drawing.COG_COLOR
        if self.three_d:
            drawing3d.log_paths_3d(self.rec, self.path, self.part.geometry, self.part.path_root, color)
        else:
            drawing.log_paths(self.rec, self.path, self.part.path_root, color)
        if self.part.label is not None:
            map_view.log_name(self.rec, self.part.path_root, float(self.path["x"][-1]), float(self.path["y"][-1]),
                              self.part.label, color)

    def view(self) -> VehicleView:
        """What the layout needs of this vehicle (after ``finish``)."""
        xs = [self.path[k] for k in ("x", "sensor_x") if k in self.path]
        ys = [self.path[k] for k in ("y", "sensor_y") if k in self.path]
        x, y = np.concatenate(xs), np.concatenate(ys)
        bounds = (float(x.min()), float(x.max()), float(y.min()), float(y.max()))
        return VehicleView(root=self.part.root, plots_root=self.part.plots_root, names=self.names,
                           start=self.start, length=float(self.part.geometry.hull_size[0]),
                           bounds=bounds, ranges=dict(self.ranges), label=self.part.label,
                           base=self.base, grid=getattr(self.part.geometry, "ground", None) is None,
                           **({"eye": EYE_3D} if self.three_d else {}))

    def _widen_ranges(self, cols: dict) -> None:
        for k, a in cols.items():
            a = a[np.isfinite(a)]
            if a.size:
                lo, hi = float(a.min()), float(a.max())
                old = self.ranges.get(k)
                self.ranges[k] = (lo, hi) if old is None else (min(old[0], lo), max(old[1], hi))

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
                log(cols, drawing.nanoseconds(cols["t"]))
                buffer.clear()

    def _log_3d(self, cols, ns) -> None:
        log = drawing3d.log_vehicle_motion_3d if self.three_d else drawing.log_vehicle_motion
        log(self.rec, cols, self.part.geometry, ns, self.part.root)

    def _log_plot(self, cols, ns) -> None:
        if not self.styled:
            colors = ({k: self.part.color for k in cols} if self.part.color is not None
                      else map_view.series_colors([p for _, tab in PANEL_TABS for p in tab], list(cols)))
            drawing.log_series(self.rec, list(cols), self.part.plots_root, colors, self.part.label)
            self.styled = True
        drawing.log_plots(self.rec, cols, ns, self.part.plots_root)


def write_parts(path, parts, boxes, *, name, log_rate, plots_every_step, recording_id,
                layout) -> Path:
    """A whole recording at once: each part's columns streamed in one piece, then the boxes;
    ``layout(views)`` makes the blueprint from the parts' ``VehicleView``s."""
    session = Session(path, name=name, recording_id=recording_id)
    try:
        views = []
        for part in parts:
            stream = PartStream(session.rec, part, log_rate, plots_every_step)
            stream.write(part.cols)
            stream.finish()
            views.append(stream.view())
        for box in boxes:
            drawing.log_box(session.rec, box)
        map_view.log_axes(session.rec, union([v.bounds for v in views] + [b.bounds() for b in boxes]))
        log_ground(session.rec, parts, views)
        bp = layout(views)
    except BaseException:
        session.discard()
        raise
    return session.close(bp)


def log_ground(rec, parts, views) -> None:
    """The ground of the first part whose geometry has one (a scene's vehicles share it), drawn
    round every part's paths (``ground``)."""
    from .ground import log_ground as draw

    ground = next((p.geometry.ground for p in parts if getattr(p.geometry, "ground", None) is not None), None)
    if ground is not None:
        draw(rec, ground, union([v.bounds for v in views]))
