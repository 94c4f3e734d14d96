"""Shared data of the recording tests: a paper-like geometry, synthetic columns of every
SCENARIO.md kind, and readers of an .rrd file back into entity -> record batches."""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import rerun as rr

N_WHEELS = 5


@dataclass(frozen=True)
class Geometry:
    wheel_x_right: tuple = (1.355, 0.688, 0.022, -0.645, -1.313)
    wheel_x_left: tuple = (1.355, 0.688, 0.022, -0.645, -1.313)
    y_right: float = -1.12
    y_left: float = 1.12
    shoe_length: float = 0.414
    shoe_width: float = 0.056
    cells: tuple = (2, 2)
    cog_height: float = 1.028
    sensor: tuple = (-0.931, -0.625)
    hull_size: tuple = (5.0, 2.2, 1.6)
    mass: float = 13200.0
    gravity: float = 9.81


def synthetic_columns(rows: int = 2001, dt: float = 1e-3, n: int = N_WHEELS) -> dict[str, np.ndarray]:
    """A vehicle driving a circle of radius 10 m at 5 m/s, every SCENARIO.md column present."""
    t = np.arange(rows) * dt
    v, w = 5.0, 0.5
    yaw = w * t
    c = {"t": t, "x": v / w * np.sin(yaw), "y": v / w * (1.0 - np.cos(yaw)), "yaw": yaw,
         "vx": np.full(rows, v) + 0.01 * np.sin(7.0 * t), "vy": 0.05 * np.sin(3.0 * t),
         "omega": w + 0.001 * np.cos(5.0 * t), "ax": np.zeros(rows), "ay": np.full(rows, v * w),
         "omega_dot": np.zeros(rows)}
    c["speed"] = np.hypot(c["vx"], c["vy"])
    c["beta"] = np.arctan2(c["vy"], c["vx"])
    c["kappa"] = c["omega"] / c["speed"]
    c["vt_right"] = np.full(rows, v + 1.12 * w)
    c["vt_left"] = np.full(rows, v - 1.12 * w)
    c["force_right"] = 1.0e4 * np.sin(t) + 1.0 / 3.0
    c["force_left"] = -1.0e4 * np.sin(t) - 1.0 / 7.0
    for k in ("tension_front_right", "tension_rear_right", "tension_front_left", "tension_rear_left"):
        c[k] = 7770.0 + 100.0 * np.cos(t + len(k))
    for side, s in (("right", 1.0), ("left", -1.0)):
        for i in range(1, n + 1):
            c[f"load_{side}_{i}"] = 12950.0 + s * 1000.0 * (i - 3) * np.sin(t) + np.pi * i
    sx, sy = Geometry().sensor
    c["sensor_x"] = c["x"] + sx * np.cos(yaw) - sy * np.sin(yaw)
    c["sensor_y"] = c["y"] + sx * np.sin(yaw) + sy * np.cos(yaw)
    for side in ("right", "left"):
        c[f"resistance_{side}"] = np.full(rows, 100.0)
        c[f"liftoff_{side}"] = np.zeros(rows)
    for side, s in (("right", 1.0), ("left", -1.0)):
        for i in range(1, n + 1):
            c[f"qx_{side}_{i}"] = s * 2000.0 * np.sin(t + i)
            c[f"qy_{side}_{i}"] = -s * 1500.0 * np.cos(t + i) + 1e-3 * i
            c[f"mz_{side}_{i}"] = 10.0 * np.sin(t * i)
            c[f"slip_{side}_{i}"] = 0.01 * t * i
    for side in ("right", "left"):
        c[f"sprocket_torque_{side}"] = 0.25 * c[f"force_{side}"]
        c[f"power_{side}"] = c[f"force_{side}"] * c[f"vt_{side}"]
    return c


def synthetic_result(rows: int = 2001, dt: float = 1e-3):
    return SimpleNamespace(columns=synthetic_columns(rows, dt), geometry=Geometry(),
                           scenario=SimpleNamespace(name="circle"))


def read_rrd(path) -> dict[str, list]:
    """Entity path -> the record batches of its chunks (recording store only)."""
    out: dict[str, list] = {}
    for chunk in rr.chunk.RrdReader(str(path)).stream():
        out.setdefault(str(chunk.entity_path), []).append(chunk.to_record_batch())
    return out


def temporal(batches, component: str):
    """(times int64 ns, list of per-row values) of a component over an entity's temporal chunks."""
    times, values = [], []
    for b in batches:
        if "sim_time" not in b.schema.names or component not in b.schema.names:
            continue
        assert str(b.schema.field("sim_time").type) == "duration[ns]"
        times.append(b.column("sim_time").cast("int64").to_numpy())
        values.extend(b.column(component).to_pylist())
    times = np.concatenate(times)
    order = np.argsort(times, kind="stable")
    return times[order], [values[i] for i in order]


def scalars(batches):
    times, values = temporal(batches, "Scalars:scalars")
    assert all(len(v) == 1 for v in values)
    return times, np.array([v[0] for v in values], dtype=np.float64)
