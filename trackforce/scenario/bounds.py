"""The limits of the model on every number of a scenario file, in one table.

``BOUNDS`` holds, for each dotted key, a :class:`Bound` (low, high, unit, reason); a value
outside it is rejected with a message that names the limit and why (:func:`violation`). Bounds
that tie two keys together (run length in steps, the output rate against the step) need the
time step, which may come from the vehicle model: :func:`check_timestep` checks them once it is
known, and :func:`output_notes` words what a run at that step would write.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from trackforce.scenario.keys import TORQUE_UNIT
from trackforce.scenario.messages import data_size, limit, show
from trackforce.scenario.spec import (DEFAULT_OUTPUT_RATE, Scenario, ScenarioError, output_stride,
                                      rate_note)

__all__ = ["BOUNDS", "CELLS_PER_SHOE_LIMIT", "CSV_BYTES_PER_VALUE", "CSV_NOTE_BYTES",
           "INPUT_BOUNDS", "STEP_LIMIT", "TIMESTEP_RANGE", "Bound", "check_timestep",
           "output_notes", "violation", "within"]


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
_SLOPE = "steeper than any tracked vehicle climbs, parks or crosses"

BOUNDS: dict[str, Bound] = {
    "run.duration": Bound(None, STEP_LIMIT * TIMESTEP_RANGE[1], "s",
                          f"{limit(STEP_LIMIT)} steps of the longest timestep, "
                          f"{limit(TIMESTEP_RANGE[1])} s"),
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
    "vehicle.suspension_stiffness": Bound(None, 1e9, "N/m", _FAR),
    "vehicle.suspension_damping": Bound(None, 1e8, "N s/m", _FAR),
    "vehicle.suspension_travel": Bound(None, 2.0, "m", "no road wheel travels metres"),
    "vehicle.wheel_radius": Bound(None, 5.0, "m", _FAR),
    "vehicle.wheel_mass": Bound(None, 1e5, "kg", _FAR),
    "ground.grade_deg": Bound(-60.0, 60.0, "deg", _SLOPE),
    "ground.cross_slope_deg": Bound(-60.0, 60.0, "deg", _SLOPE),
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
    "input.time": Bound(-1e9, 1e9, "s", "31 years; a run lasts at most "
                                   f"{limit(STEP_LIMIT * TIMESTEP_RANGE[1])} s"),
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


def within(bound: Bound, value: float) -> bool:
    """Whether ``value`` lies inside ``bound`` (the limits themselves included)."""
    return (bound.low is None or value >= bound.low) and (bound.high is None or value <= bound.high)


def violation(bound: Bound, value: float, raw: Any) -> str:
    """``must be <= 0.02 s (why), got 0.05`` for a value outside ``bound`` (``raw``: the value
    as the file wrote it)."""
    unit = f" {bound.unit}" if bound.unit else ""
    if bound.low is not None and bound.high is not None and bound.low == -bound.high:
        limits, reason = f"between {limit(bound.low)} and {limit(bound.high)}{unit}", bound.reason
    elif bound.low is not None and value < bound.low:
        limits, reason = f">= {limit(bound.low)}{unit}", bound.low_reason or bound.reason
    else:
        limits, reason = f"<= {limit(bound.high)}{unit}", bound.reason
    return f"must be {limits} ({reason}), got {show(raw)}"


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
    def error(key: str, message: str) -> ScenarioError:
        return ScenarioError(message, file=scn.path, key=key)

    from_model = "" if scn.timestep is not None else "the vehicle model's timestep: "
    if not (math.isfinite(dt) and dt > 0.0):
        raise error("run.timestep", f"{from_model}must be a finite time > 0, got {show(dt)}")
    bound = BOUNDS["run.timestep"]
    if not within(bound, dt):
        hint = "; set [run] timestep" if from_model else ""
        raise error("run.timestep", from_model + violation(bound, dt, dt) + hint)
    at = f"[run] timestep = {show(dt)} s" if not from_model else f"the model's timestep, {show(dt)} s"
    steps = round(scn.duration / dt)
    if steps > STEP_LIMIT:
        raise error("run.duration", f"{show(scn.duration)} s is {limit(steps)} steps at {at}: at "
                                    f"most {limit(STEP_LIMIT)} steps (about 15 min of computing); "
                                    "shorten the run or lengthen the step")
    rate = scn.output.rate
    if rate is not None and rate * dt > 1.0 + 1e-9:
        raise error("output.rate", f"must not exceed the step rate, one row per step "
                                   f"({show(1.0 / dt)} Hz at {at}), got {show(rate)}")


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
        notes.append(f"{where} rate: a CSV of this run would take about {data_size(size)} "
                     f"({rows:,} rows x {columns} columns at {shown}): lower [output] rate to "
                     "write less")
    return notes
