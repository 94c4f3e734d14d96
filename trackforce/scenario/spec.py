"""A scenario as data: what ``load_scenario`` makes of a TOML file (SCENARIO.md).

Every field keeps the file's meaning and SI units; optional keys the file left out are ``None``
(the vehicle model's value, or the documented default, applies). Angles are converted to
radians and speeds to the input's own unit only where the field name says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from trackforce.physics.params import Options

DEFAULT_OUTPUT_RATE = 100.0
"""CSV rows per simulated second [Hz] when [output] rate is absent (SCENARIO.md). The output
rate thins the written rows only: [expect] and the summary statistics use every step."""


class ScenarioError(ValueError):
    """Bad input in a scenario: ``str(err)`` is the one-to-three-line message for the user.

    Attributes: file (path or None), key (dotted key such as ``vehicle.right.wheel_x`` or None).
    """

    def __init__(self, message: str, file: str | Path | None = None, key: str | None = None):
        self.file = None if file is None else str(file)
        self.key = key
        where = ""
        shown = None if key is None else _shown_key(key)
        if self.file and shown:
            table, _, name = shown.rpartition(".")
            where = f"{self.file}: [{table}] {name}: " if table else f"{self.file}: {shown}: "
        elif self.file:
            where = f"{self.file}: "
        elif shown:
            where = f"{shown}: "
        super().__init__(where + message)


def _shown_key(key: str) -> str:
    """A dotted key fit for a one-line message: quoted keys may hold newlines or run long."""
    text = key if key.isprintable() else repr(key)[1:-1]
    return text if len(text) <= 80 else text[:77] + "..."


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
    body: str = "planar"
    """"planar" (MODEL.md section 9) or "3d" (section 13: free hull on sprung road wheels)."""
    suspension_stiffness: float | None = None   # k_s [N/m] ("3d" only, like the four below)
    suspension_damping: float | None = None     # c_s [N s/m]
    suspension_travel: float | None = None      # [m] each way from rest
    wheel_radius: float | None = None           # r_w [m]
    wheel_mass: float | None = None             # m_w [kg]


@dataclass(frozen=True)
class TerrainSpec:
    """[terrain]: None keeps the vehicle model's terrain."""

    friction: float | None = None
    shear_modulus: float | None = None
    motion_resistance: float | None = None


@dataclass(frozen=True)
class GroundSpec:
    """[ground] (``vehicle.body = "3d"`` only): a tilted plane (grade and cross slope [deg]) or
    the world of an MJCF file (``mjcf``: an absolute path), and terrains of single ground geoms
    (``terrain``: geom name -> TerrainSpec; a value left out is the vehicle's)."""

    grade_deg: float = 0.0
    cross_slope_deg: float = 0.0
    mjcf: str | None = None
    terrain: dict = field(default_factory=dict)


@dataclass(frozen=True)
class ModelSpec:
    """[model]: options of MODEL.md; None for slip means the vehicle's declared slip model (``tf_slip``)
    or else ``Options.slip``, for slip_speed_eps the default for the time step."""

    slip: str | None = None
    slip_speed_eps: float | None = None
    history: float = Options.history
    load_iterations: int = Options.load_iterations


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
    """[output]: sensor point (None: the model's) and CSV row rate in Hz (None: the runner's
    DEFAULT_OUTPUT_RATE). Rows are written every ``output_stride(rate, dt)`` steps."""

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
    ground: GroundSpec = field(default_factory=GroundSpec)
    model: ModelSpec = field(default_factory=ModelSpec)
    initial: InitialState = field(default_factory=InitialState)
    output: OutputSpec = field(default_factory=OutputSpec)
    expect: Expectations = field(default_factory=Expectations)
    path: Path | None = None

    @property
    def name(self) -> str:
        return self.path.stem if self.path is not None else "scenario"


def output_stride(rate: float, dt: float) -> int:
    """Steps between CSV rows for a row rate [Hz] at time step dt [s]: the whole number of steps
    nearest 1/(rate·dt), at least 1 (a rate above the step rate gives a row every step).

    The loader bounds [output] rate so that the stride is at most the run's step count; a
    stride beyond 2**53 steps is refused here (ValueError) rather than rounded to garbage.
    """
    if not (rate > 0.0 and dt > 0.0):
        raise ValueError(f"output_stride: rate and dt must be > 0, got rate={rate!r}, dt={dt!r}")
    steps = 1.0 / (rate * dt)
    if not steps < 2.0**53:
        raise ValueError(f"output_stride: a rate of {rate!r} Hz at dt = {dt!r} s is a row every "
                         f"{steps:.3g} steps")
    return max(1, round(steps))


def effective_rate(rate: float, dt: float) -> float:
    """The row rate [Hz] a run really writes for ``rate`` at step dt: 1/(output_stride·dt).

    Equal to ``rate`` (within rounding) when 1/(rate·dt) is a whole number; the CLI prints
    :func:`rate_note` when it is not, e.g. 300 Hz at 1 ms is a row every 3 steps, 333.3 Hz.
    """
    return 1.0 / (output_stride(rate, dt) * dt)


def rate_note(rate: float, dt: float) -> str | None:
    """A one-line note when the row rate is rounded to a whole number of steps, else None:
    ``rate = 300 Hz at 1 ms gives a row every 3 steps: 333.3 Hz`` (no file or key prefix: the
    caller adds ``<file>: [output] rate``, or says that the rate is the default)."""
    stride = output_stride(rate, dt)
    real = 1.0 / (stride * dt)
    if math.isclose(real, rate, rel_tol=1e-9):
        return None
    every = "every step" if stride == 1 else f"every {stride} steps"
    return (f"rate = {rate:.6g} Hz at {_duration(dt)} gives a row {every}: {real:.4g} Hz")


def _duration(dt: float) -> str:
    """A time step as people write it: 1 ms, 2.5 ms, 20 us, 0.02 s."""
    if dt >= 1.0:
        return f"{dt:g} s"
    if dt >= 1e-3:
        return f"{dt * 1e3:.6g} ms"
    return f"{dt * 1e6:.6g} us"
