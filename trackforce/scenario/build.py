"""Building a scenario's model: the vehicle's MJCF with the scenario's overrides, its engine
plugin with the scenario's model options, and an MjData at the initial state.

The overrides edit the vehicle's MJCF (an ``MjSpec``) before it is compiled, so the compiled
model stays the single source of truth for mass properties and geometry. With ``[vehicle]
body = "3d"`` the vehicle becomes the 3-D hull of MODEL.md section 13 (``mj.body3d``) on the
scenario's ``[ground]`` (``ground3d``), placed on it at the initial state (``mj.placement``),
with the same engine plugin as the planar hull.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import threading
import warnings
from pathlib import Path
from typing import NamedTuple

import mujoco
import numpy as np

from ..mj import body3d, declare, edit, placement, plugin, refit
from ..mj.declare import DeclarationError
from ..mj.plugin import layout as plugin_layout
from ..mj.plugin.registration import new_data
from ..mj.scene import set_drivetrain
from ..mj.vehicles import bare_scene_path, builtin_names
from . import ground3d, resize
from .spec import InputProfile, Scenario, ScenarioError, TerrainSpec


def _err(scn: Scenario, key: str, msg: str) -> ScenarioError:
    return ScenarioError(msg, file=scn.path, key=key)


def _model_path(scn: Scenario) -> Path:
    """The MJCF file of the scenario's vehicle: a built-in scene, or a path (relative to the
    scenario file's folder)."""
    vs = scn.vehicle
    if vs.model in builtin_names():
        return bare_scene_path(vs.model)
    path = Path(vs.model)
    if scn.path is not None and not path.is_absolute():
        path = Path(scn.path).parent / path
    return path


def build_spec(scn: Scenario) -> mujoco.MjSpec:
    """The scenario's model as an MjSpec, with every [vehicle] and [terrain] override applied."""
    vs = scn.vehicle
    path = _model_path(scn)
    if not path.is_file():
        raise _err(scn, "vehicle.model", f"no built-in vehicle or MJCF file {vs.model!r} "
                   f"(built-in: {', '.join(builtin_names())})")
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except Exception as e:  # MuJoCo raises ValueError with the parser's message
        raise _err(scn, "vehicle.model", f"cannot load MJCF {str(path)!r}: {mujoco_message(e)}") from None
    prefixes = _vehicle_prefixes(spec)
    if len(prefixes) != 1:
        raise _err(scn, "vehicle.model", f"{str(path)!r} must declare exactly one trackforce vehicle "
                   f"(a <numeric name=\"tf_vehicle\">), found {len(prefixes)}")
    p = prefixes[0]
    if spec.joint(p + "free") is not None:
        _saved_3d(scn, path, p)
    overridden = resize.set_keys(vs)
    try:
        moved = any(k in resize.GEOMETRY_KEYS for k in overridden)
        before = refit.gear(spec, p) if moved else None
        note = (resize.kept_note(_model_name(scn), resize.base_values(spec, p), overridden)
                if any(k in resize.SIZE_KEYS for k in overridden) else None)
        if vs.mass is not None:
            edit.set_mass(spec, p, vs.mass)
        if vs.yaw_inertia is not None:
            edit.set_yaw_inertia(spec, p, vs.yaw_inertia)
        if vs.cog_height is not None:
            edit.set_cog_height(spec, p, vs.cog_height)
        if vs.pretension is not None:
            edit.set_numeric(spec, p, "tf_pretension", vs.pretension)
        if vs.shoe_length is not None or vs.shoe_width is not None:
            edit.set_shoe_size(spec, p, vs.shoe_length, vs.shoe_width)
        if vs.cells is not None:
            edit.set_numeric(spec, p, "tf_cells", list(vs.cells))
        if vs.sprocket_radius is not None:
            edit.set_numeric(spec, p, "tf_sprocket_radius", vs.sprocket_radius)
        for side, tr in (("right", vs.right), ("left", vs.left)):
            if tr.y is not None or tr.wheel_x is not None:
                edit.set_track(spec, p, side, tr.y, tr.wheel_x)
            if tr.approach_deg is not None:
                edit.set_angle(spec, p, "tf_approach_deg", side, tr.approach_deg)
            if tr.departure_deg is not None:
                edit.set_angle(spec, p, "tf_departure_deg", side, tr.departure_deg)
        t = scn.terrain
        edit.set_terrain(spec, p, t.friction, t.shear_modulus, t.motion_resistance)
        if moved:
            refit.refit_shapes(spec, p, before, refit.gear(spec, p), move_sensor=scn.output.sensor is None)
        if scn.output.sensor is not None:
            edit.set_sensor(spec, p, scn.output.sensor)
        if vs.body == "3d" and spec.joint(p + "free") is None:
            edit.set_running_gear(spec, p, vs.suspension_stiffness, vs.suspension_damping, vs.suspension_travel,
                                  vs.wheel_radius, vs.wheel_mass)
            body3d.make_3d(spec, p)
    except (DeclarationError, ValueError) as e:
        raise _err(scn, "vehicle.model", str(e)) from None
    if vs.body == "3d":
        ground3d.build(scn, spec)
    try:
        given = {"sprocket_inertia": vs.sprocket_inertia, "servo_gain": vs.servo_gain,
                 "torque_limit": vs.torque_limit}   # the rest: set_drivetrain's defaults
        set_drivetrain(spec, p, vs.drivetrain, **{k: v for k, v in given.items() if v is not None})
    except (DeclarationError, ValueError) as e:
        raise _err(scn, "vehicle.model", str(e)) from None
    if scn.timestep is not None:
        spec.option.timestep = scn.timestep
    if note is not None:
        warnings.warn(note, stacklevel=2)
    return spec


def _model_name(scn: Scenario) -> str:
    """How notes name the scenario's vehicle: 'paper', or the MJCF file's name."""
    model = scn.vehicle.model
    return f"'{model}'" if model in builtin_names() else f"'{Path(model).name}'"


_BUILT_FROM = ("mass", "yaw_inertia", "cog_height", "pretension", "shoe_length", "shoe_width",
               "suspension_stiffness", "suspension_damping", "suspension_travel", "wheel_radius", "wheel_mass")
"""[vehicle] keys that the 3-D body is built from (its inertia split, wheel stations, springs)."""


def _saved_3d(scn: Scenario, path: Path, prefix: str) -> None:
    """A model file holding a 3-D vehicle already (a saved model): it runs as saved, with
    ``body = "3d"``; the keys it was built from cannot change it (edit its planar declaration)."""
    vs = scn.vehicle
    if vs.body != "3d":
        raise _err(scn, "vehicle.body", f"{str(path)!r} holds a 3-D vehicle (the free joint {prefix}free): "
                   f'set body = "3d"')
    given = [k for k in _BUILT_FROM if getattr(vs, k) is not None]
    given += [f"{side}.{k}" for side in ("right", "left") for k, v in vars(getattr(vs, side)).items() if v is not None]
    if given:
        raise _err(scn, f"vehicle.{given[0]}", f"{str(path)!r} holds a 3-D vehicle already built: the keys it was "
                   f"built from cannot change it (override its planar declaration instead)")


def mujoco_message(err: Exception) -> str:
    """MuJoCo's whole message on one line: its parser puts the element and line on the lines
    after the first ("XML parse error 14:\nError=... Line=3 ..."), so none is dropped."""
    text = " ".join(line.strip() for line in str(err).splitlines() if line.strip())
    return text or type(err).__name__


def track_speeds(scn: Scenario, prof: InputProfile, r_s: float) -> np.ndarray:
    """The input profile in the track actuators' ctrl units: track speeds [m/s] (kinematic and
    servo drivetrains) or sprocket torques [N m] (torque drivetrain). Rows: time, right, left."""
    torque = scn.vehicle.drivetrain == "torque"
    scales = {"N m": 1.0} if torque else {"m/s": 1.0, "km/h": 1.0 / 3.6, "rad/s": r_s, "rpm": r_s * 2.0 * math.pi / 60.0}
    scale = scales.get(prof.unit)
    if scale is None:
        raise _err(scn, "input.unit", f"unit {prof.unit!r} does not fit drivetrain {scn.vehicle.drivetrain!r}; "
                   f"use {', '.join(scales)}")
    return np.ascontiguousarray(np.vstack([np.asarray(prof.time, float), scale * np.asarray(prof.right, float),
                                           scale * np.asarray(prof.left, float)]))


class Prepared(NamedTuple):
    """A scenario's compiled model and its MjData at the initial state (nothing stepped)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    decl: declare.Declared
    columns: list[str]
    """The output columns (SCENARIO.md), in the rows' order."""


def prepare(scn: Scenario) -> Prepared:
    """The scenario's model with the vehicle's engine plugin, and its data at the initial state."""
    from .load import check_expect_columns

    model, prefix = _compiled(scn)
    data = new_data(model)                    # packed in _compiled: the plugin's init finds them fit
    decl = declare.read_vehicle(model, prefix)
    columns = decl.columns()
    check_expect_columns(scn, columns)
    ini = scn.initial
    if decl.body == "3d":
        try:
            placement.place(model, data, decl, ini.x, ini.y, ini.yaw, ini.vx, ini.vy, ini.omega)
        except placement.PlacementError as e:
            raise _err(scn, "initial.x", f"{e} (the vehicle must start on the [ground])") from None
    else:
        qx, qy, qyaw = decl.qpos
        dx, dy, dyaw = decl.dof
        data.qpos[qx] = ini.x - decl.origin[0]
        data.qpos[qy] = ini.y - decl.origin[1]
        data.qpos[qyaw] = ini.yaw - decl.yaw0
        c, s = math.cos(ini.yaw), math.sin(ini.yaw)
        data.qvel[dx] = c * ini.vx - s * ini.vy
        data.qvel[dy] = s * ini.vx + c * ini.vy
        data.qvel[dyaw] = ini.omega
    if decl.sprockets[0] >= 0:
        # Sprockets start turning with their tracks: at the commanded speed (servo) or rolling
        # without slip (torque).
        r_s = decl.vehicle.sprocket_radius
        if scn.vehicle.drivetrain == "servo":
            v0 = track_speeds(scn, scn.input, r_s)[1:, 0]
        else:
            v0 = (ini.vx - decl.vehicle.right.y * ini.omega, ini.vx - decl.vehicle.left.y * ini.omega)
        data.qvel[decl.sprockets[0]] = v0[0] / r_s
        data.qvel[decl.sprockets[1]] = v0[1] / r_s
    return Prepared(model, data, decl, columns)


def _compiled(scn: Scenario) -> tuple[mujoco.MjModel, str]:
    """The scenario's compiled model (a copy of one compiled before for a scenario that differs
    only in what the compiled model holds as values: the terrain; the initial state, input, run
    length and expectations do not enter the model), with the scenario's terrain written into the
    vehicle's ``tf_terrain`` and the plugin's parameters packed for it; and the vehicle's prefix.
    A sweep or a fit compiles once per vehicle layout (MuJoCo's compile is most of a short run's
    cost; issue 16)."""
    from .load import check_timestep

    key = _model_key(scn)
    with _MODELS_LOCK:
        hit = _MODELS.get(key)
    if hit is None:
        spec = build_spec(dataclasses.replace(scn, terrain=TerrainSpec()))
        # The step may be the vehicle model's: bound the run length and the history at it before
        # anything is allocated for them.
        check_timestep(scn, float(spec.option.timestep))
        hit = _compile(scn, spec)
        with _MODELS_LOCK:
            _MODELS[key] = hit
            while len(_MODELS) > MODEL_CACHE:
                _MODELS.pop(next(iter(_MODELS)))
    else:
        check_timestep(scn, float(hit[0].opt.timestep))
    compiled, prefix = hit
    model = copy.copy(compiled)               # mj_copyModel: each run its own model
    t = scn.terrain
    terrain = model.numeric(prefix + "tf_terrain").data
    for k, v in enumerate(declare.terrain_values(t.friction, t.shear_modulus, t.motion_resistance)):
        if v is not None:
            terrain[k] = float(v)
    if scn.vehicle.body == "3d":
        ground3d.fill_terrains(model, prefix)
    try:
        plugin.pack(model, prefix)     # the parameters for this terrain
    except ValueError as e:
        raise _err(scn, "vehicle.model", str(e)) from None
    return model, prefix


def _compile(scn: Scenario, spec: mujoco.MjSpec) -> tuple[mujoco.MjModel, str]:
    """``spec`` with the vehicle's engine plugin (the scenario's model options), compiled. The
    plugin's sizes are those of a vehicle of the same layout compiled before (``_SIZES``) when
    there is one; a wrong guess is measured again."""
    prefix = _vehicle_prefixes(spec)[0]
    m = scn.model
    if spec.numeric(prefix + plugin_layout.PAR_SUFFIX) is not None:
        plugin.detach(spec, prefix)           # a saved scene with the plugin: the scenario's options win
    options = dict(history=m.history, slip=m.slip, slip_speed_eps=m.slip_speed_eps,
                   load_iterations=m.load_iterations)
    size_key = _size_key(spec, prefix, options)
    sizes = _SIZES.get(size_key)
    target = spec if sizes is None else spec.copy()   # a guess keeps ``spec`` for a second try
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")       # packed here for the file's terrain: the run's packing warns
        try:
            plugin.attach(target, prefix, sizes=sizes, **options)
            if scn.vehicle.body != "3d":
                model = target.compile()
        except (DeclarationError, ValueError) as e:
            raise _err(scn, "vehicle.model", mujoco_message(e)) from None
        if scn.vehicle.body == "3d":
            model = ground3d.compile_checked(scn, target, prefix)
        if sizes is not None:
            try:
                plugin.pack(model, prefix)
            except ValueError as e:           # the scenario's own terrain decides the rest (_compiled)
                if "the vehicle needs" in str(e):
                    _SIZES.pop(size_key, None)
                    return _compile(scn, spec)
    _SIZES[size_key] = plugin.plugin_sizes(target, prefix)
    return model, prefix


def _model_key(scn: Scenario) -> tuple:
    """What a compiled model of the scenario depends on: everything but the terrain (written into
    the compiled model), the initial state, the input, the run length and the expectations; with
    the vehicle file's time of change, so an edited file is compiled again (as text: a scenario
    built in code may hold lists; ``repr`` writes floats exactly)."""
    path = _model_path(scn)
    stamp = path.stat().st_mtime_ns if path.is_file() else None
    ground = scn.ground.mjcf
    ground_stamp = Path(ground).stat().st_mtime_ns if ground and Path(ground).is_file() else None
    return (str(path), stamp, repr(scn.vehicle), repr(scn.model), repr(scn.timestep), repr(scn.output.sensor),
            repr(scn.ground), ground_stamp)


MODEL_CACHE = 8
"""Compiled models kept (``_compiled``), the oldest dropped first."""


def clear_model_cache() -> None:
    """Forget the compiled models and plugin sizes kept for later runs (the next run compiles)."""
    with _MODELS_LOCK:
        _MODELS.clear()
        _SIZES.clear()
_MODELS: dict[tuple, tuple[mujoco.MjModel, str]] = {}
_MODELS_LOCK = threading.Lock()


_SIZES: dict[tuple, tuple[int, int, int]] = {}
"""The plugin sizes (``plugin.plugin_sizes``) of the vehicles prepared so far, by ``_size_key``:
a sweep or a fit prepares one vehicle layout many times, and measuring the sizes costs a
compile."""


def _size_key(spec: mujoco.MjSpec, prefix: str, options: dict) -> tuple:
    """What the plugin's sizes depend on: the shoes of each track, the cells per shoe, whether
    it has sprockets (their bodies and joints are in the watch list), the model options and the
    time step (a wrong guess is caught: ``prepare`` measures again)."""
    shoes = tuple(sum(1 for site in spec.sites if site.name.startswith(f"{prefix}shoe_{side}_"))
                  for side in ("right", "left"))
    cells = tuple(spec.numeric(prefix + "tf_cells").data)
    sprockets = spec.joint(prefix + "sprocket_right") is not None
    return shoes, cells, sprockets, tuple(sorted(options.items())), float(spec.option.timestep)


def _vehicle_prefixes(spec: mujoco.MjSpec) -> list[str]:
    return [n.name[: -len(declare.MARKER)] for n in spec.numerics if n.name.endswith(declare.MARKER)]
