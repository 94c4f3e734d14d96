"""Reading a vehicle table (``trackforce vehicle new my.toml``) into a ``mj.design.Design``.

The table is a scenario file's ``[vehicle]``, ``[vehicle.right]``, ``[vehicle.left]``,
``[terrain]``, ``[run] timestep`` and ``[output] sensor`` (SCENARIO.md, the same keys and units)
without a base model, plus the shapes and the 3-D mode's numerics (docs/SCENARIO.md, "Your own
vehicle"). Every problem is a ScenarioError naming the file and the dotted key, one line.
Imports the standard library, numpy and the physics parameters only (no mujoco).
"""

from __future__ import annotations

import difflib
import math
import os
import re

from trackforce.physics.params import SLIP_MODELS, Terrain, Track, Vehicle
from trackforce.physics.stability import default_slip_speed_eps, slip_speed_floor, stability_speed
from trackforce.scenario.messages import describe, show
from trackforce.scenario.reader import Reader
from trackforce.scenario.tables import read_track

__all__ = ["TABLE_KEYS", "TIMESTEPS", "design_from_table", "load_vehicle_table"]

SHAPE_KEYS = ("name", "roll_inertia", "pitch_inertia", "hull_size", "hull_x", "hull_bottom", "wheel_radius",
              "sprocket", "idler", "idler_radius", "track_thickness", "suspension_stiffness",
              "suspension_damping", "suspension_travel", "wheel_mass", "suspension", "wheel")
TABLE_KEYS: dict[str, tuple[str, ...]] = {
    "": ("run", "vehicle", "terrain", "model", "output"),
    "run": ("timestep",),
    "model": ("slip",),
    "output": ("sensor",),
    "vehicle": ("mass", "yaw_inertia", "cog_height", "pretension", "shoe_length", "shoe_width", "cells",
                "sprocket_radius", "right", "left") + SHAPE_KEYS,
    "vehicle.right": ("y", "wheel_x", "approach_angle_deg", "departure_angle_deg"),
    "vehicle.left": ("y", "wheel_x", "approach_angle_deg", "departure_angle_deg"),
    "terrain": ("friction", "shear_modulus", "motion_resistance"),
}
"""Every table of a vehicle table and the keys it may hold ("" is the top level)."""
_ELSEWHERE = {
    "model": "a vehicle table describes a new vehicle: it has no base model",
    "drivetrain": "the drivetrain is chosen per run: a scenario's [vehicle] drivetrain or add_vehicle(drivetrain=...)",
    "sprocket_inertia": "a drivetrain key: it goes in a scenario's [vehicle] or add_vehicle(...)",
    "servo_gain": "a drivetrain key: it goes in a scenario's [vehicle] or add_vehicle(...)",
    "torque_limit": "a drivetrain key: it goes in a scenario's [vehicle] or add_vehicle(...)",
}
_TABLES_ELSEWHERE = ("initial", "input", "expect", "sweep")

TIMESTEPS = (1e-3, 5e-4, 2.5e-4, 2e-4, 1e-4, 5e-5)
"""[s] the scene's time step when the table gives none: the longest of these at which the default
v_eps is the vehicle's floor (``physics.stability.slip_speed_floor``), else the shortest."""
NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")


class _TableReader(Reader):
    """A scenario Reader over the vehicle table's own keys."""

    def check_keys(self, tbl: dict, dotted: str) -> None:
        allowed = TABLE_KEYS[dotted]
        for key, value in tbl.items():
            if key in allowed:
                continue
            where = f"{dotted}.{key}" if dotted else key
            if dotted == "vehicle" and key in _ELSEWHERE:
                raise self.error(where, _ELSEWHERE[key])
            if dotted == "" and key in _TABLES_ELSEWHERE:
                raise self.error(where, f"a scenario table: a vehicle table holds {', '.join(TABLE_KEYS[''])}")
            if dotted in ("run", "output", "model"):
                raise self.error(where, f"a vehicle table's [{dotted}] holds only {', '.join(allowed)}")
            close = difflib.get_close_matches(key, allowed, n=1)
            hint = f"did you mean '{close[0]}'?" if close else f"the keys here are {', '.join(allowed)}"
            raise self.error(where, f"unknown {'table' if isinstance(value, dict) else 'key'} '{key}'; {hint}")

    def table(self, parent: dict, name: str, dotted: str | None = None) -> dict:
        dotted = dotted or name
        value = parent.get(name, {})
        if not isinstance(value, dict):
            raise self.error(dotted, f"must be a table, got {describe(value)}")
        self.check_keys(value, dotted)
        return value

    def pair(self, tbl: dict, key: str, size: int, what: str) -> tuple[float, ...]:
        values = self.array(tbl, key)
        if len(values) != size:
            raise self.error(key, f"must be {what}, got {show(tbl[key.rsplit('.', 1)[-1]])}")
        return tuple(values)



def load_vehicle_table(path: str | os.PathLike, name: str | None = None):
    """Read and validate the vehicle table at ``path`` into a ``mj.design.Design`` (``name``: the
    folder's, when the table names none). Raises ScenarioError naming the file and key."""
    from trackforce.scenario.load import read_toml

    data = read_toml(path, "the vehicle table")
    return design_from_table(data, path, name)


def design_from_table(data: dict, path=None, name: str | None = None):
    """The Design of a parsed vehicle table (see ``load_vehicle_table``)."""
    from trackforce.mj.design import Circle, Design, default_inertias, track_angles

    r = _TableReader(path)
    r.check_keys(data, "")
    veh = r.table(data, "vehicle")
    req = dict(required=True)
    mass = r.number(veh, "vehicle.mass", gt=0.0, **req)
    iz = r.number(veh, "vehicle.yaw_inertia", gt=0.0, **req)
    h = r.number(veh, "vehicle.cog_height", ge=0.0, **req)
    tp = r.number(veh, "vehicle.pretension", ge=0.0, default=0.0)
    pl = r.number(veh, "vehicle.shoe_length", gt=0.0, **req)
    pw = r.number(veh, "vehicle.shoe_width", gt=0.0, **req)
    r_s = r.number(veh, "vehicle.sprocket_radius", gt=0.0, **req)
    cells = (2, 2)
    if "cells" in veh:
        cells = tuple(r.int_array(veh, "vehicle.cells", ge=1))
        if len(cells) != 2:
            raise r.error("vehicle.cells", f"must be two integers [kx, ky], got {show(veh['cells'])}")
    tracks = {}
    for side in ("right", "left"):
        key = f"vehicle.{side}"
        if side not in veh:
            raise r.error(key, "required: the track's y and wheel_x")
        sub = r.table(veh, side, key)
        for k in ("y", "wheel_x"):
            if k not in sub:
                raise r.error(f"{key}.{k}", "required")
        tracks[side] = read_track(r, sub, key)
    size = r.pair(veh, "vehicle.hull_size", 3, "[length, width, height] in m") if "hull_size" in veh else None
    if size is None:
        raise r.error("vehicle.hull_size", "required ([length, width, height] of the hull box, m)")
    for i, v in enumerate(size):
        if not v > 0.0:
            raise r.error("vehicle.hull_size", f"value {i + 1} of 3: must be > 0, got {show(v)}")
    wheel = _array_form(r, veh, "wheel", ("wheel_radius", "wheel_mass"), "[r_w m, m_w kg]", (0.0, 0.0))
    r_w = wheel[0] if wheel else r.number(veh, "vehicle.wheel_radius", gt=0.0, **req,
                                          hint="the road wheels' axle height above the ground, m")
    ends = {}
    for k in ("sprocket", "idler"):
        if k not in veh:
            raise r.error(f"vehicle.{k}", "required ([x, z] of its axle in the hull frame, m)")
        ends[k] = r.pair(veh, f"vehicle.{k}", 2, "[x, z] of the axle in the hull frame, m")
    r_i = r.number(veh, "vehicle.idler_radius", gt=0.0, default=r_s)
    t = r.number(veh, "vehicle.track_thickness", gt=0.0, default=min(0.05, 0.2 * r_w))
    if t >= r_w:
        raise r.error("vehicle.track_thickness", f"must be below wheel_radius ({show(r_w)} m), got {show(t)}")
    terr = r.table(data, "terrain")
    terrain_values = {k: r.number(terr, f"terrain.{k}", ge=0.0) for k in ("friction", "shear_modulus", "motion_resistance")}
    if terrain_values["shear_modulus"] is not None and not terrain_values["shear_modulus"] > 0.0:
        raise r.error("terrain.shear_modulus", f"must be > 0, got {show(terr['shear_modulus'])}")
    terrain = Terrain(**{k: v for k, v in terrain_values.items() if v is not None})
    out = r.table(data, "output")
    sensor = r.pair(out, "output.sensor", 2, "[x, y] on the hull, m") if "sensor" in out else (0.0, 0.0)

    n_shoes = len(tracks["right"].wheel_x or ()) + len(tracks["left"].wheel_x or ())
    sprocket_front = ends["sprocket"][0] > ends["idler"][0]
    front = Circle(*ends["sprocket"], r_s) if sprocket_front else Circle(*ends["idler"], r_i)
    rear = Circle(*ends["idler"], r_i) if sprocket_front else Circle(*ends["sprocket"], r_s)
    if ends["sprocket"][0] == ends["idler"][0]:
        raise r.error("vehicle.idler", "must lie ahead of or behind the sprocket (a different x)")
    for side, tr in tracks.items():
        if not front.x > tr.wheel_x[0] or not rear.x < tr.wheel_x[-1]:
            which = "sprocket" if sprocket_front else "idler"
            raise r.error(f"vehicle.{which}", f"the track loop's end wheels must lie ahead of the first road wheel and "
                                              f"behind the last of each track ({side}: {show(tr.wheel_x[0])} ... "
                                              f"{show(tr.wheel_x[-1])} m), got front x = {show(front.x)}, rear x = "
                                              f"{show(rear.x)}")
    box = default_inertias(iz, size)
    ixx = r.number(veh, "vehicle.roll_inertia", gt=0.0, default=box[0])
    iyy = r.number(veh, "vehicle.pitch_inertia", gt=0.0, default=box[1])
    susp = _array_form(r, veh, "suspension", ("suspension_stiffness", "suspension_damping", "suspension_travel"),
                       "[k_s N/m, c_s N s/m, travel m]", (0.0, None, 0.0))
    if susp:
        k_s, c_s, travel = susp
    else:
        k_s = r.number(veh, "vehicle.suspension_stiffness", gt=0.0, default=mass * 9.81 / n_shoes / (r_w / 8.0))
        c_s = r.number(veh, "vehicle.suspension_damping", ge=0.0, default=1.4 * math.sqrt(k_s * mass / n_shoes))
        travel = r.number(veh, "vehicle.suspension_travel", gt=0.0, default=0.5 * r_w)
    m_w = wheel[1] if wheel else r.number(veh, "vehicle.wheel_mass", gt=0.0, default=0.05 * mass / n_shoes)
    name = _name(r, veh, name)
    hull_x = r.number(veh, "vehicle.hull_x", default=0.0)
    bottom = r.number(veh, "vehicle.hull_bottom", ge=0.0, default=1.5 * r_w)

    def track(side, angles=(0.0, 0.0)):
        tr = tracks[side]
        return Track(y=tr.y, wheel_x=tr.wheel_x, approach_deg=angles[0] if tr.approach_deg is None else tr.approach_deg,
                     departure_deg=angles[1] if tr.departure_deg is None else tr.departure_deg, name=side)

    slip = r.choice(r.table(data, "model"), "model.slip", SLIP_MODELS)

    def build(vehicle, dt=1e-3):
        return Design(name=name, slip=slip, vehicle=vehicle, terrain=terrain, roll_inertia=ixx, pitch_inertia=iyy,
                      hull_size=size, hull_x=hull_x, hull_bottom=bottom, wheel_radius=r_w, front=front, rear=rear,
                      sprocket_front=sprocket_front, track_thickness=t, suspension=(k_s, c_s, travel), wheel_mass=m_w,
                      timestep=dt)

    try:
        vehicle = Vehicle(mass=mass, yaw_inertia=iz, cog_height=h, pretension=tp, shoe_length=pl, shoe_width=pw,
                          cells=cells, right=track("right"), left=track("left"), sensor=sensor, sprocket_radius=r_s)
        draft = build(vehicle)
        angles = {side: track_angles(draft, side) for side in ("right", "left")}
        vehicle = vehicle.replace(right=track("right", angles["right"]), left=track("left", angles["left"]))
    except ValueError as e:
        raise r.error(_key_of(str(e)), str(e)) from None
    dt = r.number(r.table(data, "run"), "run.timestep", gt=0.0)
    if dt is None:
        dt = default_timestep(vehicle, terrain)
    try:
        return build(vehicle, dt)
    except ValueError as e:
        raise r.error(_key_of(str(e)), str(e)) from None


def _array_form(r, veh: dict, key: str, names: tuple[str, ...], what: str, floors) -> tuple[float, ...] | None:
    """``key = [...]``, the numbers of the tf_* numeric of that name at once (``suspension``:
    k_s, c_s, travel; ``wheel``: r_w, m_w), instead of the keys ``names``; None when absent.
    ``floors``: each value must be > it (None: >= 0)."""
    if key not in veh:
        return None
    both = [n for n in names if n in veh]
    if both:
        raise r.error(f"vehicle.{key}", f"give either {key} = {what} or {', '.join(names)}, not both (found {both[0]})")
    values = r.pair(veh, f"vehicle.{key}", len(names), what)
    for i, (v, low) in enumerate(zip(values, floors)):
        if not (v >= 0.0 if low is None else v > low):
            raise r.error(f"vehicle.{key}", f"value {i + 1} of {len(names)}: must be {'>= 0' if low is None else '> 0'}, "
                                            f"got {show(v)}")
    return values


def default_timestep(vehicle, terrain) -> float:
    """The longest of TIMESTEPS at which the default v_eps is the vehicle's floor [s]."""
    floor = slip_speed_floor(vehicle)
    for dt in TIMESTEPS:
        if 1.5 * stability_speed(vehicle, terrain, dt) <= floor * (1.0 + 1e-12):
            return dt
    return TIMESTEPS[-1]


def step_note(design) -> str | None:
    """A note when the design's time step lifts its default v_eps above the vehicle's floor (its
    mild turns then biased by more than 0.5 %, MODEL.md section 6 notes), with the step that
    keeps the floor; None when it does not."""
    from trackforce.physics.stability import EPS_SHARE, safe_time_step

    floor = slip_speed_floor(design.vehicle)
    eps = default_eps(design)
    if eps <= floor * (1.0 + 1e-9):
        return None
    length = floor / (EPS_SHARE * 0.1) if floor < 0.01 else None
    slowest = f"{eps / (EPS_SHARE * length):.2g} rad/s" if length else "its mild turns"
    step = safe_time_step(design.vehicle, design.terrain, floor, design.timestep)
    return (f"[run] timestep = {design.timestep:g} s makes the default v_eps {eps:.3g} m/s (1.5 v_min), above the "
            f"vehicle's floor {floor:.3g} m/s: turns slower than {slowest} are biased by more than 0.5 %; "
            f"a time step of {step:.3g} s or less keeps the floor")


def default_eps(design) -> float:
    """The default v_eps [m/s] of a design at its own time step (kinematic tracks)."""
    return default_slip_speed_eps(design.vehicle, design.terrain, design.timestep)


def _name(r: _TableReader, veh: dict, name: str | None) -> str:
    if "name" in veh:
        name = r.string(veh, "vehicle.name")
    if name is None or not NAME.fullmatch(name):
        raise r.error("vehicle.name", f"must be a file name of letters, digits, '_', '-' or '.', got "
                                      f"{show(name) if name is not None else 'none'}")
    return name


_KEY_WORDS = (("triangle", "vehicle.roll_inertia"), ("overlap", "vehicle.sprocket"), ("Track(right)", "vehicle.right"),
              ("Track(left)", "vehicle.left"), ("right track", "vehicle.right.y"), ("sensor", "output.sensor"),
              ("front wheel", "vehicle.sprocket"))


def _key_of(message: str) -> str:
    """The table key a parameter class's ValueError is about (its message names the field)."""
    for word, key in _KEY_WORDS:
        if word in message:
            return key
    m = re.search(r"\.(\w+) must", message)
    return f"vehicle.{m.group(1)}" if m else "vehicle"
