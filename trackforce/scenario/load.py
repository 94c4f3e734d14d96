"""Reading and validating scenario files (SCENARIO.md) into :class:`~.spec.Scenario` data.

``load_scenario(path)`` reads a TOML file, ``parse_scenario(data, path)`` validates an already
parsed table. Every problem raises :class:`~.spec.ScenarioError` with a one-line message that
names the file and the dotted key, e.g. ``x.toml: [vehicle] mass: must be > 0, got -5``.

This module is the front of the scenario package's reading side, each job in its own module:
``files`` (opening regular files only), ``tables`` (one reader per table), ``reader`` (typed
values), ``keys`` (the tables and their keys), ``bounds`` (the limits of the model on every
number, ``check_timestep``, ``output_notes``), ``input_csv`` ([input] csv) and ``messages``
(how values are written in messages). It is on the path of ``trackforce check``, which must stay
fast: it imports only the standard library, numpy, ``spec`` and ``physics.params`` (never
mujoco, numba or rerun). The list of built-in vehicle names is asked of
``trackforce.mj.vehicles`` only when a ``[vehicle] model`` value is not obviously a file path.
"""

from __future__ import annotations

import os
import tomllib
from pathlib import Path

from trackforce.scenario.bounds import BOUNDS, INPUT_BOUNDS, Bound, check_timestep, output_notes
from trackforce.scenario.files import decode_utf8, open_regular, os_reason
from trackforce.scenario.keys import (DRIVETRAINS, INPUT_UNITS, SLIP_MODELS, SPEED_UNITS,
                                      TORQUE_UNIT)
from trackforce.scenario.messages import describe, shorten, show
from trackforce.scenario.reader import Reader
from trackforce.scenario.spec import GroundSpec, Scenario, ScenarioError
from trackforce.scenario.tables import (builtin_vehicle_names, check_expect_columns, read_expect,
                                        read_ground, read_initial, read_input, read_model,
                                        read_output, read_terrain, read_vehicle)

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
    "read_toml",
]


def load_scenario(path: str | os.PathLike) -> Scenario:
    """Read and validate one scenario file.

    Relative paths inside the file ([vehicle] model, [input] csv) are taken from the file's
    folder. Raises ScenarioError (file and key named) for any problem, including a missing or
    unreadable file, one that is not a regular file (a FIFO or device is never read), and text
    that is not TOML. A UTF-8 byte-order mark at the start is accepted.
    """
    return parse_scenario(read_toml(path, "the scenario"), path)


def read_toml(path: str | os.PathLike, what: str = "the scenario") -> dict:
    """The parsed TOML of the regular file ``path``, or ScenarioError naming it: ``what`` it is
    for the message when it cannot be read (``load_scenario``, ``vehicle_table``)."""
    shown = os.fspath(path)
    try:
        with open_regular(path) as fh:
            raw = fh.read()
    except OSError as err:
        raise ScenarioError(f"cannot read {what}: {os_reason(err)}", file=shown) from None
    try:
        text = decode_utf8(raw)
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
        raise ScenarioError(f"not valid TOML: {shorten(str(err), 100)}", file=shown) from None
    return data


def parse_scenario(data: dict, path: str | os.PathLike | None = None) -> Scenario:
    """Validate a parsed scenario table (what ``tomllib`` returns) into a Scenario.

    ``path`` names the file in messages and is the base of relative paths; None: messages name
    no file and relative paths are taken from the current folder.
    """
    r = Reader(path)
    if not isinstance(data, dict):
        raise r.error(None, f"a scenario must be a table, got {describe(data)}")
    if "sweep" in data:
        raise r.error("sweep", "a sweep file: run it with 'trackforce sweep FILE --out-dir DIR'")
    r.check_keys(data, "")

    run = r.table(data, "run")
    duration = r.number(run, "run.duration", required=True, gt=0.0,
                        hint="the run's length in seconds")
    timestep = r.number(run, "run.timestep", gt=0.0)
    if timestep is not None and timestep > duration:
        raise r.error("run.timestep", f"must not exceed [run] duration ({show(duration)} s), "
                                      f"got {show(timestep)}")

    vehicle = read_vehicle(r, r.table(data, "vehicle"))
    terrain = read_terrain(r, r.table(data, "terrain"))
    ground = read_ground(r, r.table(data, "ground"), vehicle) if "ground" in data else GroundSpec()
    model = read_model(r, r.table(data, "model"))
    initial = read_initial(r, r.table(data, "initial"))
    if "input" not in data:
        raise r.error("input", 'the [input] table is required: time, right and left arrays, '
                               'or csv = "file.csv"')
    inp = read_input(r, r.table(data, "input"), vehicle.drivetrain)
    output = read_output(r, r.table(data, "output"), duration)
    expect = read_expect(r, r.table(data, "expect"))
    scn = Scenario(duration=duration, input=inp, timestep=timestep, vehicle=vehicle,
                   terrain=terrain, ground=ground, model=model, initial=initial, output=output, expect=expect,
                   path=None if path is None else Path(path))
    if timestep is not None:
        check_timestep(scn, timestep)
    return scn
