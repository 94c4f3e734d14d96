"""Several vehicles of one scene, and boxes (walls, crates), in one recording: ``SceneRecording``.

Each vehicle is drawn as a single one is (``drawing``) under ``world/<segment>`` (``"a/"`` ->
``world/a``), its ground paths are ``world/path/<segment>`` and its columns ``plots/<segment>``;
boxes are ``world/obstacles/<name>``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..outfile import KeptOnSuccess
from .blueprint import blueprint
from .checks import (array, check_color, check_columns, check_entity, check_geometry,
                     check_log_rate, shape_of, vector, vehicle_segment)
from .defaults import DEFAULT_LOG_RATE
from .drawing import BOX_COLOR
from .map_view import palette
from .rows import Rows
from .stream import APPLICATION_ID, Part, write_parts


class SceneRecording(KeptOnSuccess):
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
    series named "a <column>" in the legend (``labels``: prefix -> another name, e.g. a sweep
    case's values; it also names the vehicle's path on the map). Each vehicle has its own
    colour (``map_view.PALETTE`` in order): its series, its CoG path and outline on the map.
    Boxes are ``world/obstacles/<name>``.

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
                 recording_id: str | None = None, labels=None):
        check_log_rate(log_rate)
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
                check_geometry(geometry)
            except ValueError as err:
                raise ValueError(f"vehicle {prefix!r}: {err}") from None
            seg = vehicle_segment(prefix)
            if seg in seen:
                raise ValueError(f"vehicles {seen[seg]!r} and {prefix!r} both map to the entity "
                                 f"world/{seg}")
            seen[seg] = prefix
            self.geometries[prefix] = geometry
            self.segments[prefix] = seg
        labels = {} if labels is None else {str(k): str(v) for k, v in dict(labels).items()}
        unknown = sorted(set(labels) - set(self.geometries))
        if unknown:
            raise ValueError(f"labels: no vehicle with prefix {unknown[0]!r}")
        self.labels = {p: labels.get(p, self.segments[p]) for p in self.geometries}
        self._rows = {p: Rows(f"SceneRecording.append({p!r})") for p in self.geometries}
        self._boxes: dict[str, Box] = {}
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
        name = check_entity(name, "box name", reserved=())
        if name in self._boxes:
            raise ValueError(f"box {name!r} is already logged")
        c = vector(center, 3, f"box {name!r}: center")
        h = vector(half_sizes, 3, f"box {name!r}: half_sizes")
        if np.any(h < 0.0):
            raise ValueError(f"box {name!r}: half_sizes must be >= 0, got {h.tolist()}")
        yaw = float(yaw)
        if not math.isfinite(yaw):
            raise ValueError(f"box {name!r}: yaw must be finite, got {yaw!r}")
        self._boxes[name] = Box(name, h, check_color(color, name, BOX_COLOR), center=c,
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
        name = check_entity(name, "box name", reserved=())
        if quat_order not in ("wxyz", "xyzw"):
            raise ValueError(f"quat_order must be 'wxyz' or 'xyzw', got {quat_order!r}")
        t = np.atleast_1d(np.asarray(times, dtype=np.float64))
        if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)):
            raise ValueError(f"box {name!r}: times must be a non-empty 1-D array of finite seconds")
        n = t.size
        c = array(centers, (n, 3))
        if c is None:
            raise ValueError(f"box {name!r}: centers must be ({n}, 3) finite numbers, got {shape_of(centers)}")
        if quats is None:
            q = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
        else:
            q = array(quats, (n, 4))
            if q is None:
                raise ValueError(f"box {name!r}: quats must be ({n}, 4) finite numbers, got {shape_of(quats)}")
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
            h = box.half_sizes if half_sizes is None else vector(half_sizes, 3, f"box {name!r}: half_sizes")
            if np.any(h < 0.0):
                raise ValueError(f"box {name!r}: half_sizes must be >= 0, got {h.tolist()}")
            col = box.color if (color is None and box is not None) else check_color(color, name, BOX_COLOR)
            box = self._boxes[name] = Box(name, h, col, times=[], centers=[], quats=[])
        elif half_sizes is not None or color is not None:
            h = vector(half_sizes, 3, f"box {name!r}: half_sizes") if half_sizes is not None else box.half_sizes
            if not np.array_equal(h, box.half_sizes) or (color is not None and check_color(color, name, BOX_COLOR) != box.color):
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
        for k, (prefix, rows) in enumerate(self._rows.items()):
            seg = self.segments[prefix]
            try:
                cols = check_columns(rows.columns())
            except ValueError as err:
                raise ValueError(f"vehicle {prefix!r}: {err}") from None
            parts.append(Part(root=f"world/{seg}", path_root=f"world/path/{seg}",
                               plots_root=f"plots/{seg}", label=self.labels[prefix], cols=cols,
                               geometry=self.geometries[prefix], color=palette(k)))
        boxes = list(self._boxes.values())
        self._closed = True
        for rows in self._rows.values():
            rows.clear()
        self._boxes = {}
        return write_parts(self.path, parts, boxes, name=self.name, log_rate=self.log_rate,
                           plots_every_step=self.plots_every_step, recording_id=self.recording_id,
                           layout=lambda views: blueprint(views, scene=True,
                                                          extra_bounds=[b.bounds() for b in boxes]))

    def discard(self) -> None:
        """Drop the rows and boxes and write nothing (what leaving the ``with`` block through an
        exception does)."""
        self._closed = True
        for rows in self._rows.values():
            rows.clear()
        self._boxes = {}

    def _check_open(self) -> None:
        if self._closed:
            raise RuntimeError(f"SceneRecording({str(self.path)!r}) is closed")

    def _buffer(self, prefix) -> Rows:
        try:
            return self._rows[prefix]
        except (KeyError, TypeError):
            raise ValueError(f"SceneRecording: no vehicle with prefix {prefix!r}; vehicles: "
                             f"{', '.join(map(repr, self._rows))}") from None


def geometries_of(tracks) -> dict[str, object]:
    """prefix -> recording geometry of every vehicle of a ``trackforce.Tracks``.

    The hull box is the vehicle's ``<prefix>hull_collision`` geom when the model has one (as
    ``trackforce.run`` draws it), else a box round the road wheels.
    """
    return {prefix: tracks.geometry(prefix) for prefix in tracks.prefixes}


@dataclass
class Box:
    """A box of a scene: static (center, quat) or moving (times, centers, quats)."""

    name: str
    half_sizes: np.ndarray
    color: tuple
    center: np.ndarray | None = None  # static placement
    quat: np.ndarray | None = None    # xyzw
    times: list | None = None         # moving: lists of arrays, one per log_box_poses call
    centers: list | None = None
    quats: list | None = None

    def bounds(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) [m] of the box's centre over its placements."""
        c = np.vstack(self.centers) if self.times is not None else self.center[None, :]
        return float(c[:, 0].min()), float(c[:, 0].max()), float(c[:, 1].min()), float(c[:, 1].max())
