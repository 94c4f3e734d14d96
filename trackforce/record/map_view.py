"""The map view's own drawing: level, with axes, every vehicle named (``blueprint`` shows it).

The map looks straight down on the ground through a perspective camera, so anything tall would
lean away from its middle; it shows only what lies flat on the ground:

- ``world/<vehicle>/footprint``: the hull's outline on the ground, in the vehicle's colour
  (body frame: it moves with the vehicle), instead of the 3-D hull, belts and wheels;
- ``world/path/...``: the ground paths (``drawing.log_paths``), and, in a scene, each vehicle's
  name at the end of its CoG path (``world/path/<segment>/name``);
- ``world/map_axes``: the X and Y axes along the bottom and left edges of the paths' box, with a
  tick and its value every 1, 2 or 5 times a power of ten metres (about six along the longer side).

Colours: ``PALETTE`` (matplotlib's tab10), the series of a plot in order (``series_colors``) and
the vehicles of a scene in order.
"""

from __future__ import annotations

import math

import numpy as np

from . import shapes
from .drawing import PATH_Z

PALETTE = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189), (140, 86, 75),
           (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207))
"""Distinct colours in order (matplotlib's tab10): the series of one plot, the vehicles of a scene."""
AXES_COLOR = (200, 200, 200)
AXES_ENTITY = "world/map_axes"
TICKS = 6
"""About this many ticks along the longer side (``tick_step``)."""


def palette(k: int) -> tuple:
    return PALETTE[k % len(PALETTE)]


def series_colors(panels, names) -> dict:
    """column -> colour: in each panel (``blueprint.panels``' (title, columns) pairs, a tuple of
    names or the prefix of numbered ones) its columns present in ``names`` take ``PALETTE`` in order."""
    out = {}
    for _, columns in panels:
        present = [n for n in names if n.startswith(columns)] if isinstance(columns, str) else \
            [n for n in columns if n in names]
        for k, name in enumerate(present):
            out.setdefault(name, palette(k))
    return out


def log_footprint(rec, geometry, root: str, color) -> None:
    """The hull's outline on the ground under ``root`` (body frame), in ``color``."""
    import rerun as rr

    center, half = shapes.hull_box(geometry)
    x0, x1 = center[0] - half[0], center[0] + half[0]
    y0, y1 = center[1] - half[1], center[1] + half[1]
    z = -float(geometry.cog_height) + 2 * PATH_Z
    outline = [[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z], [x0, y0, z]]
    nose = [[x1, y0, z], [x1 + 0.15 * (x1 - x0), 0.5 * (y0 + y1), z], [x1, y1, z]]
    rec.log(f"{root}/footprint", rr.LineStrips3D([outline, nose], colors=[color], radii=[0.06]), static=True)


def log_name(rec, path_root: str, x: float, y: float, name: str, color) -> None:
    """``name`` at (x, y) on the ground: where a vehicle's CoG path ends."""
    import rerun as rr

    rec.log(f"{path_root}/name", rr.Points3D([[x, y, PATH_Z]], colors=[color], radii=[0.15], labels=[name],
                                             show_labels=True), static=True)


def tick_step(span: float) -> float:
    """The tick spacing of 1, 2 or 5 times a power of ten nearest to ``span`` / ``TICKS`` [m]."""
    target = max(span, 1e-9) / TICKS
    base = 10.0 ** math.floor(math.log10(target))
    return min((f * base for f in (1.0, 2.0, 5.0, 10.0)), key=lambda step: abs(math.log(step / target)))


def axes_box(bounds) -> tuple[float, float, float, float, float]:
    """(x0, x1, y0, y1, step): the axes' extent round ``bounds`` (x0, x1, y0, y1) [m], on whole
    ticks, and the tick spacing."""
    x0, x1, y0, y1 = bounds
    step = tick_step(max(x1 - x0, y1 - y0, 1.0))
    pad = 0.5 * step
    return (math.floor((x0 - pad) / step) * step, math.ceil((x1 + pad) / step) * step,
            math.floor((y0 - pad) / step) * step, math.ceil((y1 + pad) / step) * step, step)


def framed(bounds) -> tuple[float, float, float, float]:
    """The box the map is framed on: the axes and their labels round ``bounds``."""
    ax, bx, ay, by, step = axes_box(bounds)
    return ax - 0.8 * step, bx + 0.8 * step, ay - 0.8 * step, by + 0.5 * step


def log_axes(rec, bounds) -> None:
    """The X and Y axes [m] along the bottom and left edges of ``bounds`` (x0, x1, y0, y1)."""
    import rerun as rr

    ax, bx, ay, by, step = axes_box(bounds)
    xs, ys = np.arange(ax, bx + 0.5 * step, step), np.arange(ay, by + 0.5 * step, step)
    tick = 0.12 * step
    strips = [[[ax, ay, PATH_Z], [bx, ay, PATH_Z]], [[ax, ay, PATH_Z], [ax, by, PATH_Z]]]
    strips += [[[x, ay, PATH_Z], [x, ay - tick, PATH_Z]] for x in xs]
    strips += [[[ax, y, PATH_Z], [ax - tick, y, PATH_Z]] for y in ys]
    rec.log(f"{AXES_ENTITY}/lines", rr.LineStrips3D(strips, colors=[AXES_COLOR], radii=[0.02 * step]), static=True)
    points = [[x, ay - 2.5 * tick, PATH_Z] for x in xs] + [[ax - 3.0 * tick, y, PATH_Z] for y in ys]
    labels = [f"{x:g}" for x in xs] + [f"{y:g}" for y in ys]
    points += [[bx + 2.0 * tick, ay, PATH_Z], [ax, by + 2.0 * tick, PATH_Z]]
    labels += ["X [m]", "Y [m]"]
    rec.log(f"{AXES_ENTITY}/labels", rr.Points3D(points, colors=[AXES_COLOR], radii=[0.01], labels=labels,
                                                 show_labels=True), static=True)
