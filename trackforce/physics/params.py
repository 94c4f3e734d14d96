"""Parameters of the track-terrain model as frozen dataclasses, and the history's sizes.

Units are SI throughout: m, s, kg, N, rad (angles given in degrees say so in their name).
Frames (MODEL.md section 1): vehicle frame x forward, y left, z up, origin at the CoG. Track 1
is the RIGHT track (y < 0), track 2 the LEFT track (y > 0).

Each dataclass validates itself on construction and raises ``ValueError`` naming the field, so
a bad value is caught where it enters (a scenario, an MJCF file, a user's script), never inside a
kernel. ``packing.pack`` turns them into the one flat float64 array the kernels read (its layout:
``layout``); ``stability`` holds the time-step bound and the default v_eps. The history's
resolution (knots per contact span, per horizon) and the sizes it gives are at the end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

SLIP_MODELS = ("paper", "material")
"""Slip-displacement models of MODEL.md section 5."""

RIGHT, LEFT = 0, 1
TRACK_NAMES = ("right", "left")


def finite(owner: str, name: str, value: float) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{owner}.{name} must be a number, got {value!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{owner}.{name} must be finite, got {value!r}")
    return value


def positive(owner: str, name: str, value: float) -> float:
    value = finite(owner, name, value)
    if value <= 0.0:
        raise ValueError(f"{owner}.{name} must be > 0, got {value:g}")
    return value


def non_negative(owner: str, name: str, value: float) -> float:
    value = finite(owner, name, value)
    if value < 0.0:
        raise ValueError(f"{owner}.{name} must be >= 0, got {value:g}")
    return value


@dataclass(frozen=True)
class Track:
    """One track: its line and the shoes under its road wheels.

    Attributes:
      y: lateral position of the track centre line from the CoG [m]; right track < 0 < left.
      wheel_x: x of each loaded shoe centre (one per road wheel) from the CoG [m], front to rear.
      approach_deg: approach angle theta_f of the track at the front wheel [deg] (Eqs. 40-41).
      departure_deg: departure angle theta_r of the track at the rear wheel [deg] (Eqs. 42-43).
    """

    y: float
    wheel_x: tuple[float, ...]
    approach_deg: float = 0.0
    departure_deg: float = 0.0
    name: str = field(default="track", compare=False)

    def __post_init__(self):
        owner = f"Track({self.name})"
        object.__setattr__(self, "y", finite(owner, "y", self.y))
        xs = tuple(finite(owner, "wheel_x", x) for x in self.wheel_x)
        if len(xs) < 2:
            raise ValueError(f"{owner}.wheel_x needs at least two wheels, got {len(xs)}")
        for a, b in zip(xs, xs[1:]):
            if not a > b:
                raise ValueError(f"{owner}.wheel_x must run front to rear (strictly decreasing), got {list(xs)}")
        object.__setattr__(self, "wheel_x", xs)
        for name in ("approach_deg", "departure_deg"):
            v = finite(owner, name, getattr(self, name))
            if not 0.0 <= v < 90.0:
                raise ValueError(f"{owner}.{name} must be in [0, 90) degrees, got {v:g}")
            object.__setattr__(self, name, v)

    @property
    def n(self) -> int:
        """Number of loaded shoes (road wheels)."""
        return len(self.wheel_x)


@dataclass(frozen=True)
class Vehicle:
    """The vehicle: mass properties, track geometry and shoes (MODEL.md sections 1, 3, 8).

    Attributes:
      mass: m, mass of the hull's whole subtree [kg].
      yaw_inertia: Iz about the CoG [kg m^2].
      cog_height: H, CoG height above the ground [m]; 0 is allowed (no load transfer, Eqs. 23-27:
        a model without it, such as a robot simulator with uniform track pressure).
      pretension: Tp, static track tension [N].
      shoe_length: pl, shoe length along x [m].
      shoe_width: pw, shoe width along y [m].
      cells: (kx, ky), cells per shoe along x and y.
      right, left: the two tracks (track 1 and track 2).
      gravity: g [m/s^2].
      sensor: (x, y) of the reported sensor point on the hull [m].
      sprocket_radius: r_s [m], turns sprocket speeds into track speeds.
    """

    mass: float
    yaw_inertia: float
    cog_height: float
    pretension: float
    shoe_length: float
    shoe_width: float
    cells: tuple[int, int]
    right: Track
    left: Track
    gravity: float = 9.81
    sensor: tuple[float, float] = (0.0, 0.0)
    sprocket_radius: float = 0.25

    def __post_init__(self):
        o = "Vehicle"
        for name in ("mass", "yaw_inertia", "shoe_length", "shoe_width", "gravity", "sprocket_radius"):
            object.__setattr__(self, name, positive(o, name, getattr(self, name)))
        for name in ("cog_height", "pretension"):
            object.__setattr__(self, name, non_negative(o, name, getattr(self, name)))
        cells = tuple(self.cells)
        if len(cells) != 2 or any(isinstance(c, bool) or int(c) != c or int(c) < 1 for c in cells):
            raise ValueError(f"{o}.cells must be two integers >= 1 (kx, ky), got {list(self.cells)}")
        object.__setattr__(self, "cells", (int(cells[0]), int(cells[1])))
        sensor = tuple(finite(o, "sensor", v) for v in self.sensor)
        if len(sensor) != 2:
            raise ValueError(f"{o}.sensor must be (x, y), got {list(self.sensor)}")
        object.__setattr__(self, "sensor", sensor)
        if not self.right.y < 0.0 < self.left.y:
            raise ValueError(f"{o}: the right track must be at y < 0 and the left at y > 0, "
                             f"got right.y = {self.right.y:g}, left.y = {self.left.y:g}")

    @property
    def tracks(self) -> tuple[Track, Track]:
        return (self.right, self.left)

    @property
    def tread(self) -> float:
        """B = L1 + L2 [m]."""
        return self.left.y - self.right.y

    def contact_span(self, j: int) -> tuple[float, float]:
        """(x_lead, x_trail) of track j [m]: leading edge of shoe 1, trailing edge of shoe n (section 5)."""
        xs = self.tracks[j].wheel_x
        return xs[0] + 0.5 * self.shoe_length, xs[-1] - 0.5 * self.shoe_length

    def replace(self, **changes) -> "Vehicle":
        return replace(self, **changes)


@dataclass(frozen=True)
class Terrain:
    """Firm ground (MODEL.md sections 6-7).

    Attributes:
      friction: mu, the shear-stress ceiling over the normal pressure [-].
      shear_modulus: K, shear deformation modulus [m].
      motion_resistance: f_r, rolling-resistance coefficient [-].
    """

    friction: float = 0.9
    shear_modulus: float = 0.075
    motion_resistance: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "friction", non_negative("Terrain", "friction", self.friction))
        object.__setattr__(self, "shear_modulus", positive("Terrain", "shear_modulus", self.shear_modulus))
        object.__setattr__(self, "motion_resistance",
                           non_negative("Terrain", "motion_resistance", self.motion_resistance))


@dataclass(frozen=True)
class Options:
    """Model options (MODEL.md sections 5, 6, 8).

    Attributes:
      slip: "paper" (Eqs. 13-14 as printed) or "material" (Wong-Chiang, transient).
      slip_speed_eps: v_eps [m/s] regularising the slip direction; None: the default
        max(0.01, 1.5 v_min) for the time step (``stability.default_slip_speed_eps``).
      history: T_h, the longest contact window [s].
      load_iterations: extra load/force passes within a step (0: previous step's accelerations).
    """

    slip: str = "paper"
    slip_speed_eps: float | None = None
    history: float = 30.0
    load_iterations: int = 0

    def __post_init__(self):
        if self.slip not in SLIP_MODELS:
            raise ValueError(f"Options.slip must be one of {', '.join(SLIP_MODELS)}, got {self.slip!r}")
        if self.slip_speed_eps is not None:
            object.__setattr__(self, "slip_speed_eps",
                               non_negative("Options", "slip_speed_eps", self.slip_speed_eps))
        object.__setattr__(self, "history", positive("Options", "history", self.history))
        li = self.load_iterations
        if isinstance(li, bool) or int(li) != li or int(li) < 0:
            raise ValueError(f"Options.load_iterations must be an integer >= 0, got {li!r}")
        object.__setattr__(self, "load_iterations", int(li))


NOSE_NAMES = ("right_front", "right_rear", "left_front", "left_rear")
"""The 3-D hull's track noses, in the kernels' order (MODEL.md section 13)."""


@dataclass(frozen=True)
class Noses:
    """The 3-D hull's track noses (MODEL.md section 13), in ``NOSE_NAMES`` order.

    Attributes:
      directions: per nose, the unit vector [-] (hull frame) along which the track's material
        runs over the nose when its track speed is positive: backwards, down the approach run
        (front) and up the departure run (rear).
    """

    directions: tuple[tuple[float, float, float], ...]

    def __post_init__(self):
        dirs = tuple(tuple(float(v) for v in d) for d in self.directions)
        if len(dirs) != len(NOSE_NAMES) or any(len(d) != 3 for d in dirs):
            raise ValueError(f"Noses.directions must hold {len(NOSE_NAMES)} 3-vectors ({', '.join(NOSE_NAMES)})")
        for name, d in zip(NOSE_NAMES, dirs):
            if not all(math.isfinite(v) for v in d) or abs(math.sqrt(sum(v * v for v in d)) - 1.0) > 1e-9:
                raise ValueError(f"Noses.directions: the {name} nose's direction must be a unit vector, got {d}")
        object.__setattr__(self, "directions", dirs)


def cell_geometry(vehicle: Vehicle):
    """Cell centres of every loaded shoe in the vehicle frame (Fig. 2b, MODEL.md section 3).

    Returns (track, shoe, xc, yc): arrays of length ncell = (n1 + n2)·kx·ky, ordered by track,
    then shoe front to rear, then k (along x, rear to front as k grows), then m (along y).
    """
    kx, ky = vehicle.cells
    pl, pw = vehicle.shoe_length, vehicle.shoe_width
    xp = -pl / 2 + (np.arange(kx) + 0.5) * pl / kx
    yp = -pw / 2 + (np.arange(ky) + 0.5) * pw / ky
    track, shoe, xc, yc = [], [], [], []
    for j, tr in enumerate(vehicle.tracks):
        for i, xw in enumerate(tr.wheel_x):
            for k in range(kx):
                for m in range(ky):
                    track.append(j)
                    shoe.append(i)
                    xc.append(xw + xp[k])
                    yc.append(tr.y + yp[m])
    return (np.array(track, np.int64), np.array(shoe, np.int64), np.array(xc), np.array(yc))


HISTORY_SPAN_KNOTS = 300
"""Knots per contact span: the history stores a knot each time track j has travelled
delta_j = (x_lead - x_trail)/300 since its last knot (1.03 cm for Table 1; MODEL.md section 5,
Decision 5). The trade-off of this choice is measured by tools/history_tradeoff.py."""
HISTORY_TIME_KNOTS = 120
"""Knots per horizon at standstill: a knot also when dt_max = N·dt/120 has passed since the
last one (0.25 s at T_h = 30 s), for the T_h cap and slow creep."""
HISTORY_SPARE = 0.48
"""Room for back-and-forth travel, as a share of the span's knots (see ``history_knots``): with
the engine plugin's own slots (its status, the sensor's row, the search hints) a vehicle's state
is then 65 040 bytes, within MuJoCo-state budget of 64 kB (65 536 B) of issue 12."""


def history_samples(history: float, dt: float) -> int:
    """Time steps in the horizon, N = floor(T_h/dt): the window is never longer than N·dt <= T_h
    (MODEL.md section 5, Decision 4; a T_h within 1e-9 of a multiple of dt counts as one)."""
    return max(2, int(math.floor(history / dt + 1e-9)))


def history_knots(history: float, dt: float, body_3d: bool = False) -> int:
    """Knots the history holds per track: a contact span's worth (HISTORY_SPAN_KNOTS, plus the
    knot beyond each end and HISTORY_SPARE for travel back and forth), the sparse ones in time
    over the horizon (HISTORY_TIME_KNOTS), and never more than the N + 2 that N steps can make.
    It depends on neither the vehicle nor (beyond that last bound) the time step.

    The 3-D hull (``body_3d``, MODEL.md section 13) has no horizon and makes knots by travel
    only, so N does not bound its knots: it holds the same number whatever T_h (at T_h = 0.5 s
    and dt = 2 ms, N + 2 = 252 knots filled in 2.6 m of travel and capped the rear cells' windows)."""
    per_span = HISTORY_SPAN_KNOTS + math.ceil(HISTORY_SPARE * HISTORY_SPAN_KNOTS) + 4
    if body_3d:
        return per_span + HISTORY_TIME_KNOTS + 2
    return min(history_samples(history, dt) + 2, per_span + HISTORY_TIME_KNOTS + 2)




def knot_travel(vehicle: Vehicle, j: int) -> float:
    """delta_j [m]: track j stores a knot each time it has travelled this far since its last one
    (its contact span over HISTORY_SPAN_KNOTS; MODEL.md section 5, Decision 5)."""
    lead, trail = vehicle.contact_span(j)
    return (lead - trail) / HISTORY_SPAN_KNOTS


def knot_interval(history: float, dt: float) -> float:
    """dt_max [s]: a knot at least this often, moving or not (N dt over HISTORY_TIME_KNOTS)."""
    return history_samples(history, dt) * dt / HISTORY_TIME_KNOTS
