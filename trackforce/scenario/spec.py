"""A scenario as data: what ``load_scenario`` makes of a TOML file (SCENARIO.md).

Every field keeps the file's meaning and SI units; optional keys the file left out are ``None``
(the vehicle model's value, or the documented default, applies). Angles are converted to
radians and speeds to the input's own unit only where the field name says so.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


class ScenarioError(ValueError):
    """Bad input in a scenario: ``str(err)`` is the one-to-three-line message for the user.

    Attributes: file (path or None), key (dotted key such as ``vehicle.right.wheel_x`` or None).
    """

    def __init__(self, message: str, file: str | Path | None = None, key: str | None = None):
        self.file = None if file is None else str(file)
        self.key = key
        where = ""
        if self.file and key:
            where = f"{self.file}: [{key.rsplit('.', 1)[0]}] {key.rsplit('.', 1)[-1]}: " if "." in key else f"{self.file}: {key}: "
        elif self.file:
            where = f"{self.file}: "
        elif key:
            where = f"{key}: "
        super().__init__(where + message)


@dataclass(frozen=True)
class TrackOverrides:
    """[vehicle.right] / [vehicle.left]: None keeps the model's value."""

    y: float | None = None
    wheel_x: tuple[float, ...] | None = None
    approach_deg: float | None = None
    departure_deg: float | None = None


@dataclass(frozen=True)
class VehicleSpec:
    """[vehicle]: a built-in name or an MJCF path (resolved against the scenario's folder)."""

    model: str = "paper"
    mass: float | None = None
    yaw_inertia: float | None = None
    cog_height: float | None = None
    pretension: float | None = None
    shoe_length: float | None = None
    shoe_width: float | None = None
    cells: tuple[int, int] | None = None
    sprocket_radius: float | None = None
    drivetrain: str = "kinematic"
    sprocket_inertia: float | None = None
    servo_gain: float | None = None
    torque_limit: float | None = None
    right: TrackOverrides = field(default_factory=TrackOverrides)
    left: TrackOverrides = field(default_factory=TrackOverrides)


@dataclass(frozen=True)
class TerrainSpec:
    """[terrain]: None keeps the vehicle model's terrain."""

    friction: float | None = None
    shear_modulus: float | None = None
    motion_resistance: float | None = None


@dataclass(frozen=True)
class ModelSpec:
    """[model]: options of MODEL.md; None for slip_speed_eps means the default for the time step."""

    slip: str = "paper"
    slip_speed_eps: float | None = None
    history: float = 30.0
    load_iterations: int = 0


@dataclass(frozen=True)
class InitialState:
    """[initial]: pose and body-frame velocity at t = 0 (yaw in radians)."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0


@dataclass(frozen=True)
class InputProfile:
    """[input]: piecewise-linear right/left inputs over time, in ``unit``.

    ``time`` is non-decreasing; a repeated time is a step (the later value applies from that
    instant). Before the first time the first value holds, after the last the last.
    unit: "m/s" | "km/h" (track speeds) | "rad/s" | "rpm" (sprocket speeds) | "N m" (torque
    drivetrain). ``source`` names where the table came from (for messages).
    """

    time: np.ndarray
    right: np.ndarray
    left: np.ndarray
    unit: str = "m/s"
    source: str = "[input]"


@dataclass(frozen=True)
class OutputSpec:
    """[output]: sensor point (None: the model's) and CSV row rate in Hz (None: every step)."""

    sensor: tuple[float, float] | None = None
    rate: float | None = None


@dataclass(frozen=True)
class Expectations:
    """[expect]: final = {column: (low, high)}, max = {column: bound}, min = {column: bound}."""

    final: dict = field(default_factory=dict)
    max: dict = field(default_factory=dict)
    min: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Scenario:
    """One scenario file, validated. ``path`` is None for a scenario built in code."""

    duration: float
    input: InputProfile
    timestep: float | None = None
    vehicle: VehicleSpec = field(default_factory=VehicleSpec)
    terrain: TerrainSpec = field(default_factory=TerrainSpec)
    model: ModelSpec = field(default_factory=ModelSpec)
    initial: InitialState = field(default_factory=InitialState)
    output: OutputSpec = field(default_factory=OutputSpec)
    expect: Expectations = field(default_factory=Expectations)
    path: Path | None = None

    @property
    def name(self) -> str:
        return self.path.stem if self.path is not None else "scenario"
