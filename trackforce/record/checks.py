"""What enters a recording, checked where it enters: rates, geometries, entity names, columns.

Every error names the argument, column or field and what it must be.
"""

from __future__ import annotations

import math
import re

import numpy as np

SIDES = ("right", "left")
"""Track 1 (y < 0) and track 2 (MODEL.md section 1), as the column names spell them."""

GEOMETRY_FIELDS = ("wheel_x_right", "wheel_x_left", "y_right", "y_left", "shoe_length",
                   "shoe_width", "cells", "cog_height", "sensor", "hull_size")
"""What a drawing geometry must have (``trackforce.mj.geometry.Geometry`` has them all)."""

RESERVED_WORLD = ("path", "obstacles", "ground")
"""Entities directly under ``world`` that a vehicle cannot be: the ground paths, the boxes, the
ground (a 3-D vehicle's)."""

_SEGMENT = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\-]*")


def check_log_rate(log_rate) -> None:
    """None or a finite rate > 0 [Hz]."""
    if log_rate is None:
        return
    try:
        ok = math.isfinite(float(log_rate)) and float(log_rate) > 0.0
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ValueError(f"log_rate must be a number > 0 [Hz] or None, got {log_rate!r}")


def check_geometry(geometry) -> None:
    """The fields of ``GEOMETRY_FIELDS``, at least one wheel per track, (kx, ky) cells >= 1."""
    missing = [f for f in GEOMETRY_FIELDS if not hasattr(geometry, f)]
    if missing:
        raise ValueError(f"geometry lacks {missing} (needs {list(GEOMETRY_FIELDS)})")
    for side in SIDES:
        if len(getattr(geometry, f"wheel_x_{side}")) < 1:
            raise ValueError(f"geometry.wheel_x_{side} is empty")
    if len(geometry.cells) != 2 or min(int(c) for c in geometry.cells) < 1:
        raise ValueError(f"geometry.cells must be (kx, ky) >= 1, got {geometry.cells!r}")
    if len(geometry.hull_size) != 3 or len(geometry.sensor) != 2:
        raise ValueError("geometry.hull_size must be (length, width, height) and geometry.sensor (x, y)")
    for name in ("wheel_radius", "sprocket_radius"):
        value = getattr(geometry, name, None)
        try:
            ok = value is None or (math.isfinite(float(value)) and float(value) > 0.0)
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise ValueError(f"geometry.{name} must be > 0 [m] or None, got {value!r}")


def check_entity(value, what: str, reserved=()) -> str:
    """An entity path of one or more '/'-separated segments (letters, digits, _ - .)."""
    s = str(value).strip("/")
    parts = s.split("/")
    if not s or not all(_SEGMENT.fullmatch(p) for p in parts) or parts[0] in reserved:
        extra = f", not starting with one of {list(reserved)}" if reserved else ""
        raise ValueError(f"{what} must be an entity path of letters, digits, '_', '-', '.' "
                         f"segments{extra}; got {value!r}")
    return s


def vehicle_segment(prefix: str) -> str:
    """The entity segment of a vehicle prefix: ``"a/"`` -> ``"a"``, ``""`` -> ``"vehicle"``."""
    p = str(prefix)
    seg = p[:-1] if p.endswith("/") else p
    if seg == "":
        return "vehicle"
    if not _SEGMENT.fullmatch(seg) or seg in RESERVED_WORLD:
        raise ValueError(f"vehicle prefix {prefix!r}: the entity segment {seg!r} must be letters, "
                         f"digits, '_', '-', '.' and not one of {list(RESERVED_WORLD)}")
    return seg


def vector(value, n: int, what: str) -> np.ndarray:
    """``value`` as ``n`` finite float64 numbers."""
    try:
        a = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        a = np.empty(0)
    if a.size != n or not np.all(np.isfinite(a)):
        raise ValueError(f"{what} must be {n} finite numbers, got {value!r}")
    return a


def array(value, shape) -> np.ndarray | None:
    """value as finite float64 of ``shape`` (a flat (k,) for one row is accepted), else None."""
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        return None
    if a.size != shape[0] * shape[1] or a.ndim > 2 or not np.all(np.isfinite(a)):
        return None
    return a.reshape(shape)


def shape_of(value) -> str:
    """How an error message describes an array that did not fit."""
    try:
        return f"shape {np.shape(value)}"
    except ValueError:
        return "a ragged sequence"


def check_color(color, name: str, default: tuple) -> tuple:
    """(r, g, b) or (r, g, b, a) in 0-255 for the box ``name``; None gives ``default``."""
    if color is None:
        return default
    try:
        c = tuple(int(v) for v in color)
    except (TypeError, ValueError):
        c = ()
    if len(c) not in (3, 4) or not all(0 <= v <= 255 for v in c):
        raise ValueError(f"box {name!r}: color must be (r, g, b) or (r, g, b, a) in 0-255, got {color!r}")
    return c


def check_columns(columns) -> dict[str, np.ndarray]:
    """name -> 1-D float64 arrays of one length, with ``t`` (finite, increasing), x, y, yaw."""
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


def numbered(names, prefix: str) -> list[str]:
    """The names ``<prefix><i>`` among ``names``, in the order of i (``load_right_1``, ...)."""
    return sorted((k for k in names if k.startswith(prefix) and k[len(prefix):].isdigit()),
                  key=lambda k: int(k[len(prefix):]))
