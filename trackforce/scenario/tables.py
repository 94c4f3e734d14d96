"""Reading each table of a scenario file (SCENARIO.md) into its part of :class:`~.spec.Scenario`.

One function per table (``read_vehicle``, ``read_terrain``, ``read_ground``, ``read_model``,
``read_initial``, ``read_input``, ``read_output``, ``read_expect``), each given a :class:`~.reader.Reader` and the
table; ``load.parse_scenario`` calls them in file order. Column names in ``[expect]`` are known
only once the vehicle is set up (one ``load_*`` column per road wheel), so they are checked
separately by :func:`check_expect_columns`.
"""

from __future__ import annotations

import difflib
import math
import os
import stat
from typing import Any

import numpy as np

from trackforce.scenario.bounds import BOUNDS, CELLS_PER_SHOE_LIMIT, INPUT_BOUNDS, violation, within
from trackforce.scenario.files import file_kind, os_reason
from trackforce.scenario.input_csv import read_input_csv
from trackforce.scenario.keys import (BODIES, DRIVETRAINS, INPUT_COLUMNS, INPUT_UNITS, KEYS,
                                      SLIP_MODELS, SPEED_UNITS, SUSPENSION_KEYS, TORQUE_UNIT,
                                      unknown_key)
from trackforce.scenario.messages import count, show
from trackforce.scenario.reader import Reader
from trackforce.scenario.spec import (Expectations, GroundSpec, InitialState, InputProfile,
                                      ModelSpec, OutputSpec, Scenario, ScenarioError, TerrainSpec,
                                      TrackOverrides, VehicleSpec)

__all__ = ["builtin_vehicle_names", "check_expect_columns", "read_expect", "read_ground",
           "read_initial", "read_input", "read_model", "read_output", "read_terrain", "read_track",
           "read_vehicle"]

_FALLBACK_BUILTINS = ("paper",)
"""The built-in vehicles named when ``trackforce.mj`` cannot be imported."""


def check_expect_columns(scn: Scenario, columns: list[str]) -> None:
    """Raise ScenarioError if an [expect] entry names a column the run does not have.

    ``columns`` are the run's output columns (known once the vehicle is set up). The message
    names the file and key, e.g. ``[expect.final] xx: unknown column 'xx'; did you mean 'x'?``.
    """
    names = list(columns)
    known = set(names)
    for kind in ("final", "max", "min"):
        for col in getattr(scn.expect, kind):
            if col in known:
                continue
            close = difflib.get_close_matches(col, names, n=1)
            hint = f"; did you mean '{close[0]}'?" if close else " (see SCENARIO.md, Outputs)"
            raise ScenarioError(f"unknown column '{col}'{hint}", file=scn.path,
                                key=f"expect.{kind}.{col}")


def builtin_vehicle_names() -> tuple[str, ...]:
    """Names of the built-in vehicles (``trackforce.mj.vehicles.builtin_names()``)."""
    try:
        from trackforce.mj.vehicles import builtin_names
    except ImportError:
        return _FALLBACK_BUILTINS
    return tuple(builtin_names())


def read_vehicle(r: Reader, tbl: dict) -> VehicleSpec:
    """[vehicle]: the model, the overrides of its parameters and of each track (right, left)."""
    model = _model_ref(r, tbl)
    values: dict[str, Any] = {}
    for key in ("mass", "yaw_inertia", "shoe_length", "shoe_width",
                "sprocket_radius", "sprocket_inertia", "servo_gain", "torque_limit"):
        values[key] = r.number(tbl, f"vehicle.{key}", gt=0.0)
    for key in ("cog_height", "pretension"):       # cog_height = 0: no load transfer
        values[key] = r.number(tbl, f"vehicle.{key}", ge=0.0)
    if "cells" in tbl:
        cells = r.int_array(tbl, "vehicle.cells", ge=1)
        if len(cells) != 2:
            raise r.error("vehicle.cells", f"must be two integers [kx, ky], got {show(tbl['cells'])}")
        if cells[0] * cells[1] > CELLS_PER_SHOE_LIMIT:
            raise r.error("vehicle.cells", f"kx*ky must be <= {CELLS_PER_SHOE_LIMIT} cells per shoe "
                                           f"(the forces converge by 4 x 4), got {cells[0] * cells[1]}")
        values["cells"] = (cells[0], cells[1])
    values["drivetrain"] = r.choice(tbl, "vehicle.drivetrain", DRIVETRAINS) or VehicleSpec.drivetrain
    values["body"] = r.choice(tbl, "vehicle.body", BODIES) or VehicleSpec.body
    for key in SUSPENSION_KEYS:
        values[key] = r.number(tbl, f"vehicle.{key}", **({"ge": 0.0} if key == "suspension_damping" else {"gt": 0.0}))
        if values[key] is not None and values["body"] != "3d":
            raise r.error(f"vehicle.{key}", 'applies to body = "3d" only (the planar hull has no suspension)')
    right = read_track(r, r.table(tbl, "right", "vehicle.right"), "vehicle.right")
    left = read_track(r, r.table(tbl, "left", "vehicle.left"), "vehicle.left")
    return VehicleSpec(model=model, right=right, left=left, **values)


def _model_ref(r: Reader, tbl: dict) -> str:
    """[vehicle] model: a built-in name as is, or an MJCF path made absolute."""
    key = "vehicle.model"
    if "model" not in tbl:
        return VehicleSpec.model
    value = r.string(tbl, key)
    if not value.strip():
        raise r.error(key, "must name a built-in vehicle or an MJCF file, got ''")
    looks_like_path = ("/" in value or "\\" in value or value.lower().endswith((".xml", ".mjcf")))
    names: tuple[str, ...] = ()
    if not looks_like_path:
        names = builtin_vehicle_names()
        if value in names:
            return value
    target = r.resolve(value)
    try:
        mode = os.stat(target).st_mode
    except FileNotFoundError:
        mode = None
    except OSError as err:  # a symbolic link loop, a file used as a folder, no permission
        raise r.error(key, f"cannot read {target}: {os_reason(err)}") from None
    if mode is not None:
        if stat.S_ISREG(mode):
            return str(target)
        raise r.error(key, f"is {file_kind(mode)}, not an MJCF file: {target}")
    if looks_like_path:
        raise r.error(key, f"no such file: {target}")
    close = difflib.get_close_matches(value, names, n=1)
    hint = f"did you mean '{close[0]}'? " if close else ""
    raise r.error(key, f"unknown vehicle '{value}'; {hint}(built-in: {', '.join(names)}; "
                       "or give the path of an MJCF file)")


def read_track(r: Reader, tbl: dict, dotted: str) -> TrackOverrides:
    """[vehicle.right] or [vehicle.left] (``dotted``): y, wheel_x and the track angles, None when absent."""
    y = r.number(tbl, f"{dotted}.y")
    if y is not None:
        side = dotted.rsplit(".", 1)[1]
        if side == "right" and not y < 0.0:
            raise r.error(f"{dotted}.y", f"the right track must be at y < 0, got {show(tbl['y'])}")
        if side == "left" and not y > 0.0:
            raise r.error(f"{dotted}.y", f"the left track must be at y > 0, got {show(tbl['y'])}")
    wheel_x = None
    if "wheel_x" in tbl:
        key = f"{dotted}.wheel_x"
        xs = r.array(tbl, key)
        if len(xs) < 2:
            raise r.error(key, f"needs at least two wheels, got {count(len(xs), 'value')}")
        for i in range(len(xs) - 1):
            if not xs[i] > xs[i + 1]:
                raise r.error(key, "must run front to rear (strictly decreasing): value "
                                   f"{i + 2} ({show(xs[i + 1])}) is not below value {i + 1} "
                                   f"({show(xs[i])})")
        wheel_x = tuple(xs)
    angles = [r.number(tbl, f"{dotted}.{k}", ge=0.0, lt=90.0)
              for k in ("approach_angle_deg", "departure_angle_deg")]
    return TrackOverrides(y=y, wheel_x=wheel_x, approach_deg=angles[0], departure_deg=angles[1])


def read_terrain(r: Reader, tbl: dict) -> TerrainSpec:
    """[terrain]: mu, K [m] and f_r (MODEL.md sections 6-7); None keeps the model's."""
    return TerrainSpec(friction=r.number(tbl, "terrain.friction", ge=0.0),
                       shear_modulus=r.number(tbl, "terrain.shear_modulus", gt=0.0),
                       motion_resistance=r.number(tbl, "terrain.motion_resistance", ge=0.0))


def read_ground(r: Reader, tbl: dict, vehicle: VehicleSpec) -> GroundSpec:
    """[ground]: a tilted plane or an MJCF file's world, and per-geom terrains (3-D body only)."""
    if vehicle.body != "3d":
        raise r.error("ground", 'needs [vehicle] body = "3d": the planar mode assumes flat, level '
                                "ground (MODEL.md section 13)")
    grade = r.number(tbl, "ground.grade_deg")
    cross = r.number(tbl, "ground.cross_slope_deg")
    mjcf = None
    if "mjcf" in tbl:
        if grade is not None or cross is not None:
            raise r.error("ground.mjcf", "give either mjcf or grade_deg / cross_slope_deg, not both "
                                         "(tilt the file's ground in the file)")
        mjcf = _mjcf_file(r, r.string(tbl, "ground.mjcf"))
    terrains = {}
    sub = r.table(tbl, "terrain", "ground.terrain")
    for name in sub:
        dotted = f"ground.terrain.{name}"
        geom = r.table(sub, name, dotted)
        for key, value in geom.items():
            if key not in KEYS["terrain"]:
                raise r.error(f"{dotted}.{key}", unknown_key(key, value, "terrain"))
        values = {}
        for key, sign in (("friction", {"ge": 0.0}), ("shear_modulus", {"gt": 0.0}),
                          ("motion_resistance", {"ge": 0.0})):
            values[key] = r.number(geom, f"{dotted}.{key}", **sign)
            bound = BOUNDS[f"terrain.{key}"]
            if values[key] is not None and not within(bound, values[key]):
                raise r.error(f"{dotted}.{key}", violation(bound, values[key], geom[key]))
        terrains[name] = TerrainSpec(**values)
    return GroundSpec(grade_deg=grade or 0.0, cross_slope_deg=cross or 0.0, mjcf=mjcf, terrain=terrains)


def _mjcf_file(r: Reader, value: str) -> str:
    """An MJCF file named in the scenario (relative to its folder), made absolute; it must exist."""
    key = "ground.mjcf"
    if not value.strip():
        raise r.error(key, "must name an MJCF file, got ''")
    target = r.resolve(value)
    try:
        mode = os.stat(target).st_mode
    except FileNotFoundError:
        raise r.error(key, f"no such file: {target}") from None
    except OSError as err:
        raise r.error(key, f"cannot read {target}: {os_reason(err)}") from None
    if not stat.S_ISREG(mode):
        raise r.error(key, f"is {file_kind(mode)}, not an MJCF file: {target}")
    return str(target)


def read_model(r: Reader, tbl: dict) -> ModelSpec:
    """[model]: the options of MODEL.md sections 5, 6 and 8, ``ModelSpec``'s defaults when absent."""
    default = ModelSpec()
    slip = r.choice(tbl, "model.slip", SLIP_MODELS)
    history = r.number(tbl, "model.history", gt=0.0)
    iterations = r.integer(tbl, "model.load_iterations", ge=0)
    return ModelSpec(slip=slip,
                     slip_speed_eps=r.number(tbl, "model.slip_speed_eps", ge=0.0),
                     history=default.history if history is None else history,
                     load_iterations=default.load_iterations if iterations is None else iterations)


def read_initial(r: Reader, tbl: dict) -> InitialState:
    """[initial]: pose [m, deg] and body-frame velocity [m/s, rad/s], 0 when absent."""
    v = {k: r.number(tbl, f"initial.{k}", default=0.0)
         for k in ("x", "y", "yaw_deg", "vx", "vy", "omega")}
    return InitialState(x=v["x"], y=v["y"], yaw=math.radians(v["yaw_deg"]), vx=v["vx"],
                        vy=v["vy"], omega=v["omega"])


def read_input(r: Reader, tbl: dict, drivetrain: str) -> InputProfile:
    """[input]: the time, right and left arrays (or an [input] csv) in the unit the
    ``drivetrain`` takes: speeds, or sprocket torques [N m] for "torque"."""
    unit = r.choice(tbl, "input.unit", INPUT_UNITS)
    if unit is None:
        unit = TORQUE_UNIT if drivetrain == "torque" else "m/s"
    elif drivetrain == "torque" and unit != TORQUE_UNIT:
        raise r.error("input.unit", f"[vehicle] drivetrain = \"torque\" takes sprocket torques: "
                                    f"the unit must be '{TORQUE_UNIT}', got '{unit}'")
    elif drivetrain != "torque" and unit == TORQUE_UNIT:
        raise r.error("input.unit", f"'{TORQUE_UNIT}' needs [vehicle] drivetrain = \"torque\" "
                                    f"(it is \"{drivetrain}\"); speeds are in {', '.join(SPEED_UNITS)}")

    arrays = [k for k in INPUT_COLUMNS if k in tbl]
    if "csv" in tbl:
        if arrays:
            raise r.error("input.csv", f"give either csv or time/right/left arrays, not both "
                                       f"(found [input] {arrays[0]})")
        time, right, left, source = read_input_csv(r, r.string(tbl, "input.csv"), unit)
        return InputProfile(time=time, right=right, left=left, unit=unit, source=source)

    if not arrays:
        raise r.error("input", 'needs time, right and left arrays, or csv = "file.csv"')
    for k in INPUT_COLUMNS:
        if k not in tbl:
            raise r.error(f"input.{k}", "required (time, right and left go together)")
    values = {k: r.array(tbl, f"input.{k}") for k in INPUT_COLUMNS}
    n = len(values["time"])
    if n == 0:
        raise r.error("input.time", "needs at least one value")
    for k in ("right", "left"):
        if len(values[k]) != n:
            raise r.error(f"input.{k}", f"has {count(len(values[k]), 'value')} but time has {n}; "
                                        "they must have the same length")
    bound = INPUT_BOUNDS[unit]
    for k in ("right", "left"):
        for i, v in enumerate(values[k]):
            if not within(bound, v):
                raise r.error(f"input.{k}", f"value {i + 1} of {n}: "
                                            + violation(bound, v, tbl[k][i]))
    time = values["time"]
    for i in range(n - 1):
        if time[i + 1] < time[i]:
            raise r.error("input.time", f"must be non-decreasing: value {i + 2} "
                                        f"({show(time[i + 1])}) is below value {i + 1} "
                                        f"({show(time[i])})")
    return InputProfile(time=np.array(time, dtype=np.float64),
                        right=np.array(values["right"], dtype=np.float64),
                        left=np.array(values["left"], dtype=np.float64), unit=unit)


def read_output(r: Reader, tbl: dict, duration: float) -> OutputSpec:
    """[output]: the sensor point [m] on the hull and the row rate [Hz], at least 1/duration."""
    sensor = None
    if "sensor" in tbl:
        xs = r.array(tbl, "output.sensor")
        if len(xs) != 2:
            raise r.error("output.sensor", f"must be [x, y], got {show(tbl['sensor'])}")
        sensor = (xs[0], xs[1])
    rate = r.number(tbl, "output.rate", gt=0.0)
    if rate is not None and rate * duration < 1.0 - 1e-9:
        raise r.error("output.rate", f"must be >= 1/duration = {1.0 / duration:.4g} Hz (the first "
                                     f"and last rows are always written; a lower rate adds none), "
                                     f"got {show(rate)}")
    return OutputSpec(sensor=sensor, rate=rate)


def read_expect(r: Reader, tbl: dict) -> Expectations:
    """[expect.final|max|min]: bounds on output columns, whose names are checked later
    (:func:`check_expect_columns`)."""
    final: dict[str, tuple[float, float]] = {}
    upper: dict[str, float] = {}
    lower: dict[str, float] = {}
    sub = r.table(tbl, "final", "expect.final")
    for col in sub:
        key = f"expect.final.{col}"
        pair = r.array(sub, key)
        if len(pair) != 2:
            raise r.error(key, f"must be [low, high], got {show(sub[col])}")
        if pair[0] > pair[1]:
            raise r.error(key, f"low must not exceed high, got [{show(pair[0])}, {show(pair[1])}]")
        final[col] = (pair[0], pair[1])
    for kind, out in (("max", upper), ("min", lower)):
        sub = r.table(tbl, kind, f"expect.{kind}")
        for col in sub:
            out[col] = r.number(sub, f"expect.{kind}.{col}")
    return Expectations(final=final, max=upper, min=lower)
