"""Reading and validating scenario files (SCENARIO.md) into :class:`~.spec.Scenario` data.

``load_scenario(path)`` reads a TOML file, ``parse_scenario(data, path)`` validates an already
parsed table. Every problem raises :class:`~.spec.ScenarioError` with a one-line message that
names the file and the dotted key, e.g. ``x.toml: [vehicle] mass: must be > 0, got -5``.

This module is on the path of ``trackforce check``, which must stay fast: it imports only the
standard library, numpy and ``spec`` (never mujoco, numba or rerun). The list of built-in vehicle
names is asked of ``trackforce.mj.vehicles`` only when a ``[vehicle] model`` value is not
obviously a file path.

Every number is held to the limits of the model in one table, ``BOUNDS`` (key, low, high, unit,
reason); the message names the key, the limit and why. Bounds that tie two keys together (run
length in steps, history memory, the output rate against the step) need the time step, which
may come from the vehicle model: :func:`check_timestep` checks them once it is known.

Column names in ``[expect]`` are known only once the vehicle is set up (one ``load_*`` column per
road wheel), so they are checked separately by :func:`check_expect_columns`.
"""

from __future__ import annotations

import csv
import datetime
import difflib
import io
import math
import os
import stat
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from trackforce.scenario.spec import (
    DEFAULT_OUTPUT_RATE,
    Expectations,
    InitialState,
    InputProfile,
    ModelSpec,
    OutputSpec,
    Scenario,
    ScenarioError,
    TerrainSpec,
    TrackOverrides,
    VehicleSpec,
    output_stride,
    rate_note,
)

__all__ = [
    "BOUNDS",
    "DRIVETRAINS",
    "INPUT_BOUNDS",
    "Bound",
    "INPUT_UNITS",
    "SLIP_MODELS",
    "SPEED_UNITS",
    "TORQUE_UNIT",
    "builtin_vehicle_names",
    "check_expect_columns",
    "check_timestep",
    "output_notes",
    "load_scenario",
    "parse_scenario",
]

DRIVETRAINS = ("kinematic", "servo", "torque")
"""[vehicle] drivetrain values (MODEL.md section 9a)."""
SLIP_MODELS = ("paper", "material")
"""[model] slip values (MODEL.md section 5); the same as ``physics.params.SLIP_MODELS``."""
SPEED_UNITS = ("m/s", "km/h", "rad/s", "rpm")
"""[input] units of the kinematic and servo drivetrains (track or sprocket speeds)."""
TORQUE_UNIT = "N m"
"""[input] unit of the torque drivetrain (sprocket torque)."""
INPUT_UNITS = SPEED_UNITS + (TORQUE_UNIT,)

_FALLBACK_BUILTINS = ("paper",)
_INPUT_COLUMNS = ("time", "right", "left")
_TRACK_KEYS = ("y", "wheel_x", "approach_angle_deg", "departure_angle_deg")


@dataclass(frozen=True)
class Bound:
    """A limit of the model on one key: low <= value <= high [unit] (None: no limit on that
    side), with the physical reason the message gives (``low_reason`` when only the floor has
    its own reason)."""

    low: float | None
    high: float | None
    unit: str
    reason: str
    low_reason: str | None = None


TIMESTEP_RANGE = (1e-5, 0.02)
"""Time steps [s] the model is run at: see BOUNDS["run.timestep"] for why."""
STEP_LIMIT = 10**8
"""Most steps in one run: about 15 min of computing at 10 us per step (a typed 1e20 s duration
would never end)."""
CSV_NOTE_BYTES = 1e9
"""A scenario whose CSV would exceed this many bytes gets a note from ``trackforce check``."""
CSV_BYTES_PER_VALUE = 20
"""About what one number takes in the CSV (shortest round-trip form and a comma)."""
CELLS_PER_SHOE_LIMIT = 1024
"""Most cells kx*ky per shoe: the forces converge by 4 x 4 (0.3 mm over a 5 s turn against
32 x 32), and 32 x 32 already costs about 9 times the 2 x 2 step."""

_FAR = "beyond any tracked vehicle"
_TRACK_SPEED = "360 km/h, faster than any tracked vehicle"

BOUNDS: dict[str, Bound] = {
    "run.duration": Bound(None, STEP_LIMIT * TIMESTEP_RANGE[1], "s",
                          "1e8 steps of the longest timestep, 0.02 s"),
    "run.timestep": Bound(*TIMESTEP_RANGE, "s",
                          "above it the explicit shear damper (MODEL.md section 6) needs v_eps > "
                          "0.1 m/s, blurring slip at walking pace",
                          low_reason="below it a run takes over 1e5 steps per simulated second"),
    "vehicle.mass": Bound(None, 1e8, "kg", "above the heaviest tracked machine, 1.4e7 kg"),
    "vehicle.yaw_inertia": Bound(None, 1e11, "kg m^2", _FAR),
    "vehicle.cog_height": Bound(None, 100.0, "m", _FAR),
    "vehicle.pretension": Bound(None, 1e9, "N", _FAR),
    "vehicle.shoe_length": Bound(None, 10.0, "m", _FAR),
    "vehicle.shoe_width": Bound(None, 10.0, "m", _FAR),
    "vehicle.cells": Bound(None, 64, "cells", "the forces converge by 4 x 4 cells per shoe, and "
                                              "each cell costs step time"),
    "vehicle.sprocket_radius": Bound(None, 10.0, "m", _FAR),
    "vehicle.sprocket_inertia": Bound(None, 1e9, "kg m^2", _FAR),
    "vehicle.servo_gain": Bound(None, 1e10, "N m s/rad", _FAR),
    "vehicle.torque_limit": Bound(None, 1e9, "N m", _FAR),
    **{f"vehicle.{side}.{key}": Bound(-100.0, 100.0, "m", _FAR)
       for side in ("right", "left") for key in ("y", "wheel_x")},
    "terrain.friction": Bound(None, 5.0, "", "no ground grips like that: rubber on dry "
                                             "concrete is about 1"),
    "terrain.shear_modulus": Bound(None, 10.0, "m", "K is centimetres: 0.075 m on paved ground"),
    "terrain.motion_resistance": Bound(None, 1.0, "", "f_r is a fraction of the load: 0 to 0.3 "
                                                      "on soils"),
    "model.slip_speed_eps": Bound(None, 10.0, "m/s", "a regularisation speed near the vehicle's "
                                                     "own speed makes every contact force viscous"),
    "model.history": Bound(1.0, 3600.0, "s",
                           "an hour is a 3 m contact span crawling at 1 mm/s, and the ring holds "
                           "40 bytes per step of horizon",
                           low_reason="a shorter horizon cuts the contact windows (MODEL.md "
                                      "section 5) of a 3 m track at every speed below 3 m/s"),
    "model.load_iterations": Bound(None, 100, "", "the iteration has converged or diverged long "
                                                  "before"),
    "initial.x": Bound(-1e6, 1e6, "m", "1000 km from the origin is a long drive"),
    "initial.y": Bound(-1e6, 1e6, "m", "1000 km from the origin is a long drive"),
    "initial.yaw_deg": Bound(-1e6, 1e6, "deg", "2778 turns"),
    "initial.vx": Bound(-100.0, 100.0, "m/s", _TRACK_SPEED),
    "initial.vy": Bound(-100.0, 100.0, "m/s", _TRACK_SPEED),
    "initial.omega": Bound(-100.0, 100.0, "rad/s", "16 turns per second"),
    "input.time": Bound(-1e9, 1e9, "s", "31 years; a run lasts at most 2e6 s"),
    "output.sensor": Bound(-100.0, 100.0, "m", "a point on the hull"),
}
"""The limits of the model on each key (array keys: on every value). Signs and open bounds
(> 0, y < 0 on the right) are checked where the key is read."""

INPUT_BOUNDS: dict[str, Bound] = {
    "m/s": Bound(-100.0, 100.0, "m/s", _TRACK_SPEED),
    "km/h": Bound(-360.0, 360.0, "km/h", "faster than any tracked vehicle"),
    "rad/s": Bound(-1e4, 1e4, "rad/s", "2500 m/s of track on the paper vehicle's 0.25 m sprocket"),
    "rpm": Bound(-1e5, 1e5, "rpm", "2600 m/s of track on the paper vehicle's 0.25 m sprocket"),
    TORQUE_UNIT: Bound(-1e7, 1e7, "N m", "700 times the paper vehicle's servo torque limit"),
}
"""[input] right and left, per unit. Sprocket speeds are bounded loosely on the value: the
sprocket radius that turns them into track speeds is known only with the vehicle."""

# Every table and the keys it may hold; "" is the top level. [expect.final|max|min] hold column
# names, which are not known here.
_KEYS: dict[str, tuple[str, ...]] = {
    "": ("run", "vehicle", "terrain", "model", "initial", "input", "output", "expect"),
    "run": ("duration", "timestep"),
    "vehicle": ("model", "mass", "yaw_inertia", "cog_height", "pretension", "shoe_length",
                "shoe_width", "cells", "sprocket_radius", "drivetrain", "sprocket_inertia",
                "servo_gain", "torque_limit", "right", "left"),
    "vehicle.right": _TRACK_KEYS,
    "vehicle.left": _TRACK_KEYS,
    "terrain": ("friction", "shear_modulus", "motion_resistance"),
    "model": ("slip", "slip_speed_eps", "history", "load_iterations"),
    "initial": ("x", "y", "yaw_deg", "vx", "vy", "omega"),
    "input": ("time", "right", "left", "unit", "csv"),
    "output": ("sensor", "rate"),
    "expect": ("final", "max", "min"),
}


# ------------------------------------------------------------------------------------------
# Public functions
# ------------------------------------------------------------------------------------------

def load_scenario(path: str | os.PathLike) -> Scenario:
    """Read and validate one scenario file.

    Relative paths inside the file ([vehicle] model, [input] csv) are taken from the file's
    folder. Raises ScenarioError (file and key named) for any problem, including a missing or
    unreadable file, one that is not a regular file (a FIFO or device is never read), and text
    that is not TOML. A UTF-8 byte-order mark at the start is accepted.
    """
    shown = os.fspath(path)
    try:
        with _open_regular(path) as fh:
            raw = fh.read()
    except OSError as err:
        raise ScenarioError(f"cannot read the scenario: {_os_reason(err)}", file=shown) from None
    try:
        text = _utf8(raw)
    except ValueError as err:
        raise ScenarioError(str(err), file=shown) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ScenarioError(f"not valid TOML: {err}", file=shown) from None
    except RecursionError:
        raise ScenarioError("not valid TOML: arrays or inline tables nested too deep (hundreds "
                            "of levels)", file=shown) from None
    except ValueError as err:  # e.g. an integer of more than 4300 digits
        raise ScenarioError(f"not valid TOML: {_shorten(str(err), 100)}", file=shown) from None
    return parse_scenario(data, path)


def parse_scenario(data: dict, path: str | os.PathLike | None = None) -> Scenario:
    """Validate a parsed scenario table (what ``tomllib`` returns) into a Scenario.

    ``path`` names the file in messages and is the base of relative paths; None: messages name
    no file and relative paths are taken from the current folder.
    """
    r = _Reader(path)
    if not isinstance(data, dict):
        raise r.error(None, f"a scenario must be a table, got {_describe(data)}")
    r.check_keys(data, "")

    run = r.table(data, "run")
    duration = r.number(run, "run.duration", required=True, gt=0.0,
                        hint="the run's length in seconds")
    timestep = r.number(run, "run.timestep", gt=0.0)
    if timestep is not None and timestep > duration:
        raise r.error("run.timestep", f"must not exceed [run] duration ({_show(duration)} s), "
                                      f"got {_show(timestep)}")

    vehicle = _vehicle(r, r.table(data, "vehicle"))
    terrain = _terrain(r, r.table(data, "terrain"))
    model = _model(r, r.table(data, "model"))
    initial = _initial(r, r.table(data, "initial"))
    if "input" not in data:
        raise r.error("input", 'the [input] table is required: time, right and left arrays, '
                               'or csv = "file.csv"')
    inp = _input(r, r.table(data, "input"), vehicle.drivetrain)
    output = _output(r, r.table(data, "output"), duration)
    expect = _expect(r, r.table(data, "expect"))
    scn = Scenario(duration=duration, input=inp, timestep=timestep, vehicle=vehicle,
                   terrain=terrain, model=model, initial=initial, output=output, expect=expect,
                   path=None if path is None else Path(path))
    if timestep is not None:
        check_timestep(scn, timestep)
    return scn


def check_timestep(scn: Scenario, dt: float) -> None:
    """Raise ScenarioError if the scenario cannot run at time step ``dt`` [s].

    The bounds that tie keys to the step: dt itself (BOUNDS["run.timestep"]), the run's
    round(duration/dt) steps (at most STEP_LIMIT) and [output] rate (at most the step rate). The
    history's memory needs no bound: it holds knots per increment of track travel and sparse
    ones in time (``physics.history``), at most ``params.history_knots`` per track whatever
    the horizon and the step (64 kB per vehicle at the defaults). ``load_scenario`` calls it when the file sets [run] timestep;
    otherwise the step is the vehicle model's, and the caller passes it once the model is read
    and before anything is allocated for it (``runner.build_spec(scn).option.timestep``).
    """
    r = _Reader(scn.path)
    from_model = "" if scn.timestep is not None else "the vehicle model's timestep: "
    if not (math.isfinite(dt) and dt > 0.0):
        raise r.error("run.timestep", f"{from_model}must be a finite time > 0, got {_show(dt)}")
    bound = BOUNDS["run.timestep"]
    if not _within(bound, dt):
        hint = "; set [run] timestep" if from_model else ""
        raise r.error("run.timestep", from_model + _violation(bound, dt, dt) + hint)
    at = f"[run] timestep = {_show(dt)} s" if not from_model else f"the model's timestep, {_show(dt)} s"
    steps = round(scn.duration / dt)
    if steps > STEP_LIMIT:
        raise r.error("run.duration", f"{_show(scn.duration)} s is {_num(steps)} steps at {at}: at "
                                      f"most {_num(STEP_LIMIT)} steps (about 15 min of computing); "
                                      "shorten the run or lengthen the step")
    rate = scn.output.rate
    if rate is not None and rate * dt > 1.0 + 1e-9:
        raise r.error("output.rate", f"must not exceed the step rate, one row per step "
                                     f"({_show(1.0 / dt)} Hz at {at}), got {_show(rate)}")


def output_notes(scn: Scenario, dt: float, columns: int) -> list[str]:
    """One-line notes (not errors) on what a run of ``scn`` at step ``dt`` [s] would write to a
    CSV of ``columns`` columns: that [output] rate is rounded to a whole number of steps
    (``spec.rate_note``), and that the CSV would exceed CSV_NOTE_BYTES at its row rate (about
    CSV_BYTES_PER_VALUE per value). Each note starts with the file and the key.
    """
    rate = scn.output.rate
    where = f"{scn.path}: [output]" if scn.path is not None else "[output]"
    notes = []
    if rate is not None:
        note = rate_note(rate, dt)
        if note is not None:
            notes.append(f"{where} {note}")
    shown = f"{rate:.6g} Hz" if rate is not None else f"the default {DEFAULT_OUTPUT_RATE:g} Hz"
    steps = max(1, round(scn.duration / dt))
    stride = output_stride(DEFAULT_OUTPUT_RATE if rate is None else rate, dt)
    rows = steps // stride + 1 + (steps % stride != 0)
    size = rows * columns * CSV_BYTES_PER_VALUE
    if size > CSV_NOTE_BYTES:
        notes.append(f"{where} rate: a CSV of this run would take about {_bytes(size)} ({rows:,} "
                     f"rows x {columns} columns at {shown}): lower [output] rate to write less")
    return notes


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


# ------------------------------------------------------------------------------------------
# Tables
# ------------------------------------------------------------------------------------------

def _vehicle(r: _Reader, tbl: dict) -> VehicleSpec:
    model = _model_ref(r, tbl)
    values: dict[str, Any] = {}
    for key in ("mass", "yaw_inertia", "cog_height", "shoe_length", "shoe_width",
                "sprocket_radius", "sprocket_inertia", "servo_gain", "torque_limit"):
        values[key] = r.number(tbl, f"vehicle.{key}", gt=0.0)
    values["pretension"] = r.number(tbl, "vehicle.pretension", ge=0.0)
    if "cells" in tbl:
        cells = r.int_array(tbl, "vehicle.cells", ge=1)
        if len(cells) != 2:
            raise r.error("vehicle.cells", f"must be two integers [kx, ky], got {_show(tbl['cells'])}")
        if cells[0] * cells[1] > CELLS_PER_SHOE_LIMIT:
            raise r.error("vehicle.cells", f"kx*ky must be <= {CELLS_PER_SHOE_LIMIT} cells per shoe "
                                           f"(the forces converge by 4 x 4), got {cells[0] * cells[1]}")
        values["cells"] = (cells[0], cells[1])
    values["drivetrain"] = r.choice(tbl, "vehicle.drivetrain", DRIVETRAINS) or "kinematic"
    right = _track(r, r.table(tbl, "right", "vehicle.right"), "vehicle.right")
    left = _track(r, r.table(tbl, "left", "vehicle.left"), "vehicle.left")
    return VehicleSpec(model=model, right=right, left=left, **values)


def _model_ref(r: _Reader, tbl: dict) -> str:
    """[vehicle] model: a built-in name as is, or an MJCF path made absolute."""
    key = "vehicle.model"
    if "model" not in tbl:
        return "paper"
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
        raise r.error(key, f"cannot read {target}: {_os_reason(err)}") from None
    if mode is not None:
        if stat.S_ISREG(mode):
            return str(target)
        raise r.error(key, f"is {_file_kind(mode)}, not an MJCF file: {target}")
    if looks_like_path:
        raise r.error(key, f"no such file: {target}")
    close = difflib.get_close_matches(value, names, n=1)
    hint = f"did you mean '{close[0]}'? " if close else ""
    raise r.error(key, f"unknown vehicle '{value}'; {hint}(built-in: {', '.join(names)}; "
                       "or give the path of an MJCF file)")


def _track(r: _Reader, tbl: dict, dotted: str) -> TrackOverrides:
    y = r.number(tbl, f"{dotted}.y")
    if y is not None:
        side = dotted.rsplit(".", 1)[1]
        if side == "right" and not y < 0.0:
            raise r.error(f"{dotted}.y", f"the right track must be at y < 0, got {_show(tbl['y'])}")
        if side == "left" and not y > 0.0:
            raise r.error(f"{dotted}.y", f"the left track must be at y > 0, got {_show(tbl['y'])}")
    wheel_x = None
    if "wheel_x" in tbl:
        key = f"{dotted}.wheel_x"
        xs = r.array(tbl, key)
        if len(xs) < 2:
            raise r.error(key, f"needs at least two wheels, got {_count(len(xs), 'value')}")
        for i in range(len(xs) - 1):
            if not xs[i] > xs[i + 1]:
                raise r.error(key, "must run front to rear (strictly decreasing): value "
                                   f"{i + 2} ({_show(xs[i + 1])}) is not below value {i + 1} "
                                   f"({_show(xs[i])})")
        wheel_x = tuple(xs)
    angles = [r.number(tbl, f"{dotted}.{k}", ge=0.0, lt=90.0)
              for k in ("approach_angle_deg", "departure_angle_deg")]
    return TrackOverrides(y=y, wheel_x=wheel_x, approach_deg=angles[0], departure_deg=angles[1])


def _terrain(r: _Reader, tbl: dict) -> TerrainSpec:
    return TerrainSpec(friction=r.number(tbl, "terrain.friction", ge=0.0),
                       shear_modulus=r.number(tbl, "terrain.shear_modulus", gt=0.0),
                       motion_resistance=r.number(tbl, "terrain.motion_resistance", ge=0.0))


def _model(r: _Reader, tbl: dict) -> ModelSpec:
    default = ModelSpec()
    slip = r.choice(tbl, "model.slip", SLIP_MODELS)
    history = r.number(tbl, "model.history", gt=0.0)
    iterations = r.integer(tbl, "model.load_iterations", ge=0)
    return ModelSpec(slip=default.slip if slip is None else slip,
                     slip_speed_eps=r.number(tbl, "model.slip_speed_eps", ge=0.0),
                     history=default.history if history is None else history,
                     load_iterations=default.load_iterations if iterations is None else iterations)


def _initial(r: _Reader, tbl: dict) -> InitialState:
    v = {k: r.number(tbl, f"initial.{k}", default=0.0)
         for k in ("x", "y", "yaw_deg", "vx", "vy", "omega")}
    return InitialState(x=v["x"], y=v["y"], yaw=math.radians(v["yaw_deg"]), vx=v["vx"],
                        vy=v["vy"], omega=v["omega"])


def _input(r: _Reader, tbl: dict, drivetrain: str) -> InputProfile:
    unit = r.choice(tbl, "input.unit", INPUT_UNITS)
    if unit is None:
        unit = TORQUE_UNIT if drivetrain == "torque" else "m/s"
    elif drivetrain == "torque" and unit != TORQUE_UNIT:
        raise r.error("input.unit", f"[vehicle] drivetrain = \"torque\" takes sprocket torques: "
                                    f"the unit must be '{TORQUE_UNIT}', got '{unit}'")
    elif drivetrain != "torque" and unit == TORQUE_UNIT:
        raise r.error("input.unit", f"'{TORQUE_UNIT}' needs [vehicle] drivetrain = \"torque\" "
                                    f"(it is \"{drivetrain}\"); speeds are in {', '.join(SPEED_UNITS)}")

    arrays = [k for k in _INPUT_COLUMNS if k in tbl]
    if "csv" in tbl:
        if arrays:
            raise r.error("input.csv", f"give either csv or time/right/left arrays, not both "
                                       f"(found [input] {arrays[0]})")
        time, right, left, source = _read_input_csv(r, r.string(tbl, "input.csv"), unit)
        return InputProfile(time=time, right=right, left=left, unit=unit, source=source)

    if not arrays:
        raise r.error("input", 'needs time, right and left arrays, or csv = "file.csv"')
    for k in _INPUT_COLUMNS:
        if k not in tbl:
            raise r.error(f"input.{k}", "required (time, right and left go together)")
    values = {k: r.array(tbl, f"input.{k}") for k in _INPUT_COLUMNS}
    n = len(values["time"])
    if n == 0:
        raise r.error("input.time", "needs at least one value")
    for k in ("right", "left"):
        if len(values[k]) != n:
            raise r.error(f"input.{k}", f"has {_count(len(values[k]), 'value')} but time has {n}; "
                                        "they must have the same length")
    bound = INPUT_BOUNDS[unit]
    for k in ("right", "left"):
        for i, v in enumerate(values[k]):
            if not _within(bound, v):
                raise r.error(f"input.{k}", f"value {i + 1} of {n}: "
                                            + _violation(bound, v, tbl[k][i]))
    time = values["time"]
    for i in range(n - 1):
        if time[i + 1] < time[i]:
            raise r.error("input.time", f"must be non-decreasing: value {i + 2} "
                                        f"({_show(time[i + 1])}) is below value {i + 1} "
                                        f"({_show(time[i])})")
    return InputProfile(time=np.array(time, dtype=np.float64),
                        right=np.array(values["right"], dtype=np.float64),
                        left=np.array(values["left"], dtype=np.float64), unit=unit)


def _read_input_csv(r: _Reader, value: str, unit: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    """[input] csv: the time, right and left columns of a CSV file (other columns ignored), each
    value held to BOUNDS["input.time"] or INPUT_BOUNDS[unit]."""
    key = "input.csv"
    if not value.strip():
        raise r.error(key, "must name a CSV file, got ''")
    target = r.resolve(value)
    shown = r.shown(value)
    rows: dict[str, list[float]] = {k: [] for k in _INPUT_COLUMNS}
    bounds = {"time": BOUNDS["input.time"], "right": INPUT_BOUNDS[unit], "left": INPUT_BOUNDS[unit]}
    try:
        with _open_regular(target) as fh:
            text = _utf8(fh.read())
    except OSError as err:
        raise r.error(key, f"cannot read {shown}: {_os_reason(err)}") from None
    except ValueError as err:
        raise r.error(key, f"{shown}: {err}") from None
    try:
        reader = csv.reader(io.StringIO(text, newline=""))
        header = next(reader, None)
        while header is not None and not any(c.strip() for c in header):
            header = next(reader, None)
        if header is None:
            raise r.error(key, f"{shown} is empty (expected the header time,right,left)")
        names = [c.strip() for c in header]
        index = {}
        for k in _INPUT_COLUMNS:
            if k not in names:
                close = difflib.get_close_matches(k, names, n=1)
                hint = f"; did you mean '{close[0]}'?" if close else \
                    f" (header: {_shorten(','.join(names))})"
                raise r.error(key, f"{shown} has no column '{k}'{hint}")
            if names.count(k) > 1:
                raise r.error(key, f"{shown} has more than one column '{k}'")
            index[k] = names.index(k)
        width = max(index.values()) + 1
        prev_t = prev_line = None
        for row in reader:
            if not any(c.strip() for c in row):
                continue
            line = reader.line_num
            if len(row) < width:
                raise r.error(key, f"{shown} line {line}: {len(row)} fields, the header has "
                                   f"{len(names)}")
            for k, j in index.items():
                field = row[j].strip()
                try:
                    v = float(field)
                except ValueError:
                    raise r.error(key, f"{shown} line {line}, column {k}: not a number: "
                                       f"'{_shorten(field)}'") from None
                if not math.isfinite(v):
                    raise r.error(key, f"{shown} line {line}, column {k}: must be finite, "
                                       f"got '{field}'")
                if not _within(bounds[k], v):
                    raise r.error(key, f"{shown} line {line}, column {k}: "
                                       + _violation(bounds[k], v, v))
                rows[k].append(v)
            t = rows["time"][-1]
            if prev_t is not None and t < prev_t:
                raise r.error(key, f"{shown} line {line}: time must be non-decreasing, got "
                                   f"{_show(t)} after {_show(prev_t)} (line {prev_line})")
            prev_t, prev_line = t, line
    except csv.Error as err:
        raise r.error(key, f"{shown}: not valid CSV: {err}") from None
    if not rows["time"]:
        raise r.error(key, f"{shown} has a header but no data rows")
    arrays = tuple(np.array(rows[k], dtype=np.float64) for k in _INPUT_COLUMNS)
    return arrays[0], arrays[1], arrays[2], shown


def _output(r: _Reader, tbl: dict, duration: float) -> OutputSpec:
    sensor = None
    if "sensor" in tbl:
        xs = r.array(tbl, "output.sensor")
        if len(xs) != 2:
            raise r.error("output.sensor", f"must be [x, y], got {_show(tbl['sensor'])}")
        sensor = (xs[0], xs[1])
    rate = r.number(tbl, "output.rate", gt=0.0)
    if rate is not None and rate * duration < 1.0 - 1e-9:
        raise r.error("output.rate", f"must be >= 1/duration = {1.0 / duration:.4g} Hz (the first "
                                     f"and last rows are always written; a lower rate adds none), "
                                     f"got {_show(rate)}")
    return OutputSpec(sensor=sensor, rate=rate)


def _expect(r: _Reader, tbl: dict) -> Expectations:
    final: dict[str, tuple[float, float]] = {}
    upper: dict[str, float] = {}
    lower: dict[str, float] = {}
    sub = r.table(tbl, "final", "expect.final")
    for col in sub:
        key = f"expect.final.{col}"
        pair = r.array(sub, key)
        if len(pair) != 2:
            raise r.error(key, f"must be [low, high], got {_show(sub[col])}")
        if pair[0] > pair[1]:
            raise r.error(key, f"low must not exceed high, got [{_show(pair[0])}, {_show(pair[1])}]")
        final[col] = (pair[0], pair[1])
    for kind, out in (("max", upper), ("min", lower)):
        sub = r.table(tbl, kind, f"expect.{kind}")
        for col in sub:
            out[col] = r.number(sub, f"expect.{kind}.{col}")
    return Expectations(final=final, max=upper, min=lower)


# ------------------------------------------------------------------------------------------
# Reading typed values
# ------------------------------------------------------------------------------------------

class _Reader:
    """Typed access to the parsed TOML, raising ScenarioError keyed by the dotted name."""

    def __init__(self, path: str | os.PathLike | None):
        self.file = None if path is None else os.fspath(path)
        self.base = Path(self.file).parent if self.file is not None else Path.cwd()

    def error(self, key: str | None, message: str) -> ScenarioError:
        return ScenarioError(message, file=self.file, key=key)

    def resolve(self, value: str) -> Path:
        """An absolute path for a path written in the file (relative to the file's folder)."""
        return Path(os.path.realpath(self.base / Path(value).expanduser()))

    def shown(self, value: str) -> str:
        """The path as the user would type it from the current folder (for messages)."""
        p = Path(value).expanduser()
        return os.path.normpath(p if p.is_absolute() or self.file is None else self.base / p)

    def check_keys(self, tbl: dict, dotted: str) -> None:
        allowed = _KEYS[dotted]
        for key, value in tbl.items():
            if key not in allowed:
                raise self.error(f"{dotted}.{key}" if dotted else key,
                                 _unknown(key, value, dotted))

    def table(self, parent: dict, name: str, dotted: str | None = None) -> dict:
        """A sub-table ({} when absent), its keys checked unless it holds column names."""
        dotted = dotted or name
        value = parent.get(name, {})
        if not isinstance(value, dict):
            raise self.error(dotted, f"must be a table, got {_describe(value)}")
        if dotted in _KEYS:
            self.check_keys(value, dotted)
        return value

    def number(self, tbl: dict, key: str, *, required: bool = False, default: float | None = None,
               gt: float | None = None, ge: float | None = None, lt: float | None = None,
               hint: str = "") -> float | None:
        name = key.rsplit(".", 1)[-1]
        if name not in tbl:
            if required:
                raise self.error(key, "required" + (f" ({hint})" if hint else ""))
            return default
        return self._number(key, tbl[name], gt=gt, ge=ge, lt=lt)

    def _number(self, key: str, value: Any, *, where: str = "", gt=None, ge=None, lt=None) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(key, f"{where}must be a number, got {_describe(value)}")
        try:
            f = float(value)
        except OverflowError:
            f = math.inf
        if not math.isfinite(f):
            raise self.error(key, f"{where}must be finite, got {_show(value)}")
        _check_range(self, key, value, f, where, gt=gt, ge=ge, lt=lt)
        self.check_bound(key, f, value, where)
        return f

    def integer(self, tbl: dict, key: str, *, ge: int | None = None) -> int | None:
        name = key.rsplit(".", 1)[-1]
        if name not in tbl:
            return None
        return self._integer(key, tbl[name], ge=ge)

    def _integer(self, key: str, value: Any, *, where: str = "", ge: int | None = None) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(key, f"{where}must be an integer, got {_describe(value)}")
        _check_range(self, key, value, value, where, ge=ge)
        self.check_bound(key, value, value, where)
        return value

    def check_bound(self, key: str, value: float, raw: Any = None, where: str = "") -> None:
        """Raise if ``value`` lies outside BOUNDS[key] (no entry: no limit)."""
        bound = BOUNDS.get(key)
        if bound is not None and not _within(bound, value):
            raise self.error(key, where + _violation(bound, value, value if raw is None else raw))

    def _list(self, tbl: dict, key: str) -> list:
        value = tbl[key.rsplit(".", 1)[-1]]
        if not isinstance(value, list):
            raise self.error(key, f"must be an array, got {_describe(value)}")
        return value

    def array(self, tbl: dict, key: str) -> list[float]:
        """An array of finite numbers (present in tbl)."""
        items = self._list(tbl, key)
        n = len(items)
        return [self._number(key, v, where=f"value {i + 1} of {n}: ") for i, v in enumerate(items)]

    def int_array(self, tbl: dict, key: str, *, ge: int | None = None) -> list[int]:
        items = self._list(tbl, key)
        n = len(items)
        return [self._integer(key, v, where=f"value {i + 1} of {n}: ", ge=ge)
                for i, v in enumerate(items)]

    def string(self, tbl: dict, key: str) -> str:
        value = tbl[key.rsplit(".", 1)[-1]]
        if not isinstance(value, str):
            raise self.error(key, f"must be a string, got {_describe(value)}")
        return value

    def choice(self, tbl: dict, key: str, choices: tuple[str, ...]) -> str | None:
        if key.rsplit(".", 1)[-1] not in tbl:
            return None
        value = self.string(tbl, key)
        if value in choices:
            return value
        close = difflib.get_close_matches(value, choices, n=1, cutoff=0.5)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        options = ", ".join(f"'{c}'" for c in choices)
        raise self.error(key, f"must be one of {options}, got '{_shorten(value)}'{hint}")


def _check_range(r: _Reader, key: str, raw: Any, value: float, where: str, *, gt=None, ge=None,
                 lt=None) -> None:
    ok = ((gt is None or value > gt) and (ge is None or value >= ge)
          and (lt is None or value < lt))
    if ok:
        return
    parts = []
    if gt is not None:
        parts.append(f"> {gt:g}")
    if ge is not None:
        parts.append(f">= {ge:g}")
    if lt is not None:
        parts.append(f"< {lt:g}")
    raise r.error(key, f"{where}must be {' and '.join(parts)}, got {_show(raw)}")


def _unknown(key: str, value: Any, dotted: str) -> str:
    allowed = _KEYS[dotted]
    kind = "table" if isinstance(value, dict) else "key"
    close = difflib.get_close_matches(key, allowed, n=1)
    if close:
        return f"unknown {kind} '{key}'; did you mean '{close[0]}'?"
    if dotted == "expect":
        return (f"unknown key '{key}'; columns go in [expect.final], [expect.max] or "
                "[expect.min]")
    homes = [t for t, keys in _KEYS.items() if t and t != dotted and key in keys]
    if homes:
        return f"unknown {kind} '{key}'; it belongs in " + " or ".join(f"[{t}]" for t in homes)
    if isinstance(value, dict):
        tables = [k for k in allowed
                  if (f"{dotted}.{k}" if dotted else k) in _KEYS or dotted == "expect"]
        if tables:
            full = [f"[{dotted}.{k}]" if dotted else f"[{k}]" for k in tables]
            return f"unknown table '{key}'; the tables here are {', '.join(full)}"
    return f"unknown {kind} '{key}'; the keys here are {', '.join(allowed)}"


def _describe(value: Any) -> str:
    """What a TOML value is, for 'must be a number, got …'."""
    if isinstance(value, bool):
        return f"a boolean ({'true' if value else 'false'})"
    if isinstance(value, str):
        return f"a string ('{_shorten(value)}')"
    if isinstance(value, int):
        return f"an integer ({value})"
    if isinstance(value, float):
        return f"a float ({_show(value)})"
    if isinstance(value, list):
        return "an array"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, (datetime.date, datetime.time)):
        return "a date or time"
    return type(value).__name__


def _show(value: Any, depth: int = 0) -> str:
    """A value as written in TOML, short (arrays: the first few values, nested a few deep)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):
        return f"'{_shorten(value)}'"
    if isinstance(value, list):
        if depth >= 3:
            return "[...]"
        items = [_show(v, depth + 1) for v in value[:8]] + (["..."] if len(value) > 8 else [])
        return _shorten("[" + ", ".join(items) + "]")
    if isinstance(value, dict):
        return "{...}"
    return _shorten(str(value))


def _within(bound: Bound, value: float) -> bool:
    return (bound.low is None or value >= bound.low) and (bound.high is None or value <= bound.high)


def _violation(bound: Bound, value: float, raw: Any) -> str:
    """``must be <= 0.02 s (why), got 0.05`` for a value outside ``bound``."""
    unit = f" {bound.unit}" if bound.unit else ""
    if bound.low is not None and bound.high is not None and bound.low == -bound.high:
        limit, reason = f"between {_num(bound.low)} and {_num(bound.high)}{unit}", bound.reason
    elif bound.low is not None and value < bound.low:
        limit, reason = f">= {_num(bound.low)}{unit}", bound.low_reason or bound.reason
    else:
        limit, reason = f"<= {_num(bound.high)}{unit}", bound.reason
    return f"must be {limit} ({reason}), got {_show(raw)}"


def _num(x: float) -> str:
    """A limit as a person writes it: 0.02, 3600, 1e-5, 1e5, 2e6."""
    if x != 0 and not 1e-4 <= abs(x) < 1e4:
        mantissa, exponent = f"{x:e}".split("e")
        return f"{mantissa.rstrip('0').rstrip('.')}e{int(exponent)}"
    return f"{x:g}"


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def _shorten(text: str, limit: int = 60) -> str:
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _utf8(raw: bytes) -> str:
    """The text of a file's bytes (a UTF-8 byte-order mark dropped); ValueError naming the line
    and column of the first byte that is not UTF-8."""
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = raw.count(b"\n", 0, err.start) + 1
        column = err.start - (raw.rfind(b"\n", 0, err.start) + 1) + 1
        raise ValueError(f"not UTF-8 text: byte 0x{raw[err.start]:02x} at line {line}, column "
                         f"{column} (save the file as UTF-8)") from None


def _bytes(n: float) -> str:
    return f"{n / 2**30:.3g} GB" if n >= 2**30 else f"{n / 2**20:.3g} MB"


def _os_reason(err: OSError) -> str:
    return err.strerror or str(err)


class _NotRegular(OSError):
    """The path names a folder, FIFO, device or socket: never read (a FIFO would block)."""


def _file_kind(mode: int) -> str:
    for test, kind in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return kind
    return "a special file"


def _open_regular(path: str | os.PathLike) -> io.BufferedReader:
    """A regular file opened for reading in binary. Anything else raises _NotRegular before a
    byte is read: the path is checked with stat, then opened non-blocking (a FIFO swapped in
    meanwhile cannot block) and checked again on the open descriptor."""
    mode = os.stat(path).st_mode
    if not stat.S_ISREG(mode):
        raise _NotRegular(f"{_file_kind(mode)}, not a regular file")
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise _NotRegular(f"{_file_kind(mode)}, not a regular file")
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise
