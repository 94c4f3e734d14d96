"""What a task is made of: the vehicle and its limits, the terrain draws, the waypoints, the reward.

Every option of ``gymnasium.make("trackforce/Waypoints-v0", **options)`` (and of
``Terrain-v0``) lands in one frozen ``TaskConfig``; its checks name the option that is wrong.
Lengths scale with the vehicle's tread B (the track spacing, 2.24 m for ``paper``), speeds
with its top track speed ``max_speed``, so one task definition serves the 13 t vehicles and the
61 kg ``ugv`` alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..physics.params import Terrain

MAX_SPEED = {"paper": 6.0, "m113": 6.0, "ugv": 0.6}
"""[m/s] the track speed that an action of +-1 commands, per built-in vehicle (a vehicle given
as an MJCF path needs ``max_speed``): the paper's manoeuvres run at 5-6.5 m/s, the ugv's source
drives its tracks at 0.3-0.5 m/s."""
DRIVETRAINS = ("kinematic", "servo", "torque")
"""The ``drivetrain`` option: the action commands track speeds (``kinematic``: the tracks move
at the commanded speed; ``servo``: torque-limited velocity servos on the sprockets) or sprocket
torques (``torque``)."""
CONTROL_PERIOD = 0.1
"""[s] the default control period: ``frame_skip`` = round(0.1 s / the vehicle's time step)."""
TRACTION = 1.0
"""[-] the torque action's scale as a friction coefficient: +-1 is the sprocket torque
r_s m g TRACTION / 2 that would pull half the vehicle's weight (the ``torque_limit`` too)."""
PAPER_MASS = 13_200.0
"""[kg] the mass that the drivetrain defaults of ``add_vehicle`` (sprocket inertia 40 kg m^2, servo
gain 2e4 N m s/rad) were set for; other vehicles get them scaled by their mass."""


@dataclass(frozen=True)
class TerrainDraw:
    """The terrain (MODEL.md sections 6-7) of each episode: each of mu [-], K [m], f_r [-] fixed
    (a number), drawn uniformly per episode from ``(low, high)``, or None (the vehicle's own
    ``tf_terrain``). Built from the ``terrain`` option by ``parse``."""

    friction: float | tuple[float, float] | None = None
    shear_modulus: float | tuple[float, float] | None = None
    motion_resistance: float | tuple[float, float] | None = None

    NAMES = ("friction", "shear_modulus", "motion_resistance")

    @classmethod
    def parse(cls, value) -> "TerrainDraw":
        """None, a ``trackforce.Terrain``, or a dict of some of ``NAMES`` -> number or (low, high)."""
        if value is None:
            return cls()
        if isinstance(value, TerrainDraw):
            return value
        if isinstance(value, Terrain):
            return cls(value.friction, value.shear_modulus, value.motion_resistance)
        if not isinstance(value, dict):
            raise ValueError(f"option terrain must be None, a trackforce.Terrain or a dict of {', '.join(cls.NAMES)}, "
                             f"got {value!r}")
        unknown = sorted(set(value) - set(cls.NAMES))
        if unknown:
            raise ValueError(f"option terrain: unknown key {unknown[0]!r} (keys: {', '.join(cls.NAMES)})")
        out = {}
        for name, v in value.items():
            if isinstance(v, (tuple, list)):
                if len(v) != 2 or not all(_finite(x) for x in v) or not v[0] <= v[1]:
                    raise ValueError(f"option terrain: {name} must be a number or (low, high) with low <= high, got {v!r}")
                v = (float(v[0]), float(v[1]))
                Terrain(**{name: v[0]}), Terrain(**{name: v[1]})     # noqa: B018 (checks the range)
            elif v is not None:
                if not _finite(v):
                    raise ValueError(f"option terrain: {name} must be a finite number, got {v!r}")
                v = float(v)
                Terrain(**{name: v})                                  # noqa: B018
            out[name] = v
        return cls(**out)

    def draw(self, rng, base: Terrain) -> Terrain:
        """The episode's terrain: the ranges drawn from ``rng`` in ``NAMES`` order (one uniform
        draw per range, none for fixed values), the rest ``base``'s."""
        values = []
        for name in self.NAMES:
            v = getattr(self, name)
            if v is None:
                v = getattr(base, name)
            elif isinstance(v, tuple):
                v = float(rng.uniform(v[0], v[1]))
            values.append(v)
        return Terrain(*values)


@dataclass(frozen=True)
class Rewards:
    """The weights of the reward's terms (each term is in ``info`` as ``reward_<term>``):

    - progress: ``progress`` x (distance to the target waypoint before the step - after) / B;
    - waypoint: ``waypoint`` for each waypoint reached (the last one ends the episode);
    - effort: -``effort`` x (a_right^2 + a_left^2), the action's size;
    - slip: -``slip`` x E_slip / (m g B), the energy the shoes dissipate slipping over the ground
      during the step (E_slip [J]: the sum over shoes and physics steps of -(q . v_slip) dt);
    - failure: -``failure`` when the vehicle rolls over, the simulation diverges or (Terrain-v0)
      the vehicle leaves the ground.
    """

    progress: float = 1.0
    waypoint: float = 1.0
    effort: float = 0.01
    slip: float = 1.0
    failure: float = 10.0

    TERMS = ("progress", "waypoint", "effort", "slip", "failure")


@dataclass(frozen=True)
class Ground:
    """Terrain-v0's heightfield, drawn per episode (lengths in units of the tread B, drawn
    uniformly): ``hills`` Gaussian hills or hollows of height up to +-``hill_height`` and width
    (standard deviation) ``hill_width``, plus egg-crate bumps of amplitude up to ``bump_height``
    and wavelength ``bump_wavelength``, on a square of half-side ``half_size`` with cells of at
    most the road-wheel radius."""

    half_size: float = 13.0
    hills: int = 4
    hill_height: float = 0.6
    hill_width: tuple[float, float] = (3.0, 5.0)
    bump_height: float = 0.04
    bump_wavelength: tuple[float, float] = (1.5, 3.0)
    margin: float = 2.0
    """[B] a CoG closer than this to the field's edge ends the episode (off the ground)."""


@dataclass(frozen=True)
class TaskConfig:
    """One task: a vehicle, its drivetrain and control period, the terrain, the waypoints."""

    vehicle: str = "paper"
    drivetrain: str = "kinematic"
    frame_skip: int | None = None
    terrain: TerrainDraw = field(default_factory=TerrainDraw)
    waypoints: int = 4
    leg: tuple[float, float] = (4.0, 7.0)
    """[B] the length of each leg between waypoints (the first from the start)."""
    turn_deg: float = 90.0
    """[deg] each leg turns from the previous one (the first from the start heading) by at most this."""
    area: float = 30.0
    """[B] every waypoint lies within this distance of the start (the documented area)."""
    reach: float = 0.75
    """[B] a waypoint is reached when the CoG comes this close to it."""
    max_speed: float | None = None
    time_limit: float | None = None
    rewards: Rewards = field(default_factory=Rewards)
    ground: Ground | None = None
    """None: flat ground (Waypoints-v0); a ``Ground``: Terrain-v0's heightfield."""

    def __post_init__(self):
        if self.drivetrain not in DRIVETRAINS:
            raise ValueError(f"option drivetrain must be one of {', '.join(DRIVETRAINS)}, got {self.drivetrain!r}")
        if self.frame_skip is not None and not (isinstance(self.frame_skip, int) and self.frame_skip >= 1):
            raise ValueError(f"option frame_skip must be a whole number >= 1 (physics steps per action), "
                             f"got {self.frame_skip!r}")
        if not (isinstance(self.waypoints, int) and 1 <= self.waypoints <= 20):
            raise ValueError(f"option waypoints must be a whole number from 1 to 20, got {self.waypoints!r}")
        if self.max_speed is None and self.vehicle not in MAX_SPEED:
            raise ValueError(f"option max_speed [m/s] is needed for the vehicle {self.vehicle!r} "
                             f"(known: {', '.join(MAX_SPEED)})")
        for name in ("max_speed", "time_limit"):
            v = getattr(self, name)
            if v is not None and not (_finite(v) and v > 0):
                raise ValueError(f"option {name} must be > 0, got {v!r}")

    @property
    def speed(self) -> float:
        """[m/s] the track speed of an action of +-1."""
        return float(self.max_speed if self.max_speed is not None else MAX_SPEED[self.vehicle])

    def episode_time(self, tread: float) -> float:
        """[s] the time limit: ``time_limit``, or the longest route (tread B [m]) at a quarter of ``speed``."""
        if self.time_limit is not None:
            return float(self.time_limit)
        return self.waypoints * self.leg[1] * tread / (0.25 * self.speed)


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


WAYPOINTS = {}
"""Waypoints-v0's options beyond TaskConfig's defaults (none)."""
TERRAIN = {"waypoints": 3, "leg": (3.0, 5.0), "area": 9.0, "ground": Ground()}
"""Terrain-v0's: three waypoints within 9 B of the start, on the heightfield of ``Ground()``."""


OPTIONS = ("vehicle", "drivetrain", "frame_skip", "terrain", "waypoints", "leg", "turn_deg", "area", "reach",
           "max_speed", "time_limit", "rewards", "ground")
"""The keyword options of the environments (``gymnasium.make(id, **options)``): TaskConfig's fields."""


def make_config(defaults: dict, options: dict) -> TaskConfig:
    """The TaskConfig of an environment id's ``defaults`` updated by the user's ``options``;
    ValueError naming an unknown or bad option."""
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        raise ValueError(f"unknown option {unknown[0]!r}; options: {', '.join(OPTIONS)}")
    given = {**defaults, **options}
    given["terrain"] = TerrainDraw.parse(given.get("terrain"))
    if isinstance(given.get("rewards"), dict):
        given["rewards"] = Rewards(**given["rewards"])
    if isinstance(given.get("ground"), dict):
        given["ground"] = Ground(**{**vars(defaults.get("ground") or Ground()), **given["ground"]})
    if "frame_skip" in given and isinstance(given["frame_skip"], float) and given["frame_skip"].is_integer():
        given["frame_skip"] = int(given["frame_skip"])
    for name in ("leg",):
        if name in given:
            given[name] = tuple(float(v) for v in given[name])
    return TaskConfig(**given)
