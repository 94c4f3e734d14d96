"""Putting tracked vehicles into a user's MuJoCo scene: ``add_vehicle`` and the drivetrain.

    spec = mujoco.MjSpec.from_file("my_scene.xml")
    trackforce.add_vehicle(spec, "paper", prefix="a/", pos=(0.0, 0.0), yaw_deg=0.0)
    model = spec.compile()

``add_vehicle`` attaches a vehicle's MJCF (hull with its three planar joints, visuals, sites,
custom fields, actuators) under ``prefix``, placed at ``pos`` [m] and turned by ``yaw_deg``
without turning its slide joints away from world X and Y, and gives it the engine plugin
(``mj.plugin.attach``): the track forces then act inside plain ``mujoco.mj_step``, and the
track history is the plugin's state. Everything it adds is ordinary MJCF, so a model saved to
XML afterwards works the same (in a process that has imported trackforce).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import mujoco

from . import body3d, declare, edit, mujoco_warnings
from .vehicles import builtin_names, vehicle_path

DRIVETRAINS = ("kinematic", "servo", "torque")
BODIES = ("planar", "3d")
"""add_vehicle's ``body``: the paper's planar hull (MODEL.md section 9) or the 3-D hull on sprung
road wheels (section 13, ``body3d``)."""
_SPROCKET_MASS = 1e-3   # kg: a sprocket body needs a mass; it is taken off the hull's


def _load_vehicle(vehicle) -> mujoco.MjSpec:
    if isinstance(vehicle, mujoco.MjSpec):
        return vehicle.copy() if hasattr(vehicle, "copy") else vehicle
    name = str(vehicle)
    if name in builtin_names():
        return mujoco.MjSpec.from_file(str(vehicle_path(name)))
    path = Path(name)
    if not path.is_file():
        raise ValueError(f"add_vehicle: unknown vehicle {name!r}: not a built-in vehicle "
                         f"({', '.join(builtin_names())}) and no such MJCF file")
    return mujoco.MjSpec.from_file(str(path))


def _six_digits(v: float) -> float:
    return float(f"{v:.6g}")


def _saved_exactly(c: float, s: float) -> tuple[float, float]:
    """A direction (c, s) that MJCF saves and reloads bit for bit, within a few 1e-6 rad of it.

    MuJoCo normalises quaternions and axes when it compiles and writes them normalised with 6
    significant digits (``MjSpec.to_xml``, ``mj_saveLastXML``), so an arbitrary direction comes
    back turned by up to 1e-6 rad (issue 15, item 5). A pair of 6-digit decimals whose normalised
    value prints as the pair itself is a fixed point of save and reload: the nearest such pair
    is used, so a saved model steps exactly like the original.
    """
    def steps(v):
        if v == 0.0:
            return [0.0]
        base = _six_digits(v)
        ulp = 10.0 ** (math.floor(math.log10(abs(base))) - 5)
        return [_six_digits(base + k * ulp) for k in range(-4, 5)]

    best = None
    for a in steps(c):
        for b in steps(s):
            norm = math.sqrt(a * a + b * b)
            if norm == 0.0 or (_six_digits(a / norm), _six_digits(b / norm)) != (a, b):
                continue
            err = abs(math.atan2(b, a) - math.atan2(s, c))
            if best is None or err < best[0]:
                best = (err, a, b)
    if best is None:       # no fixed point nearby (not met for unit directions): the direction itself
        return c, s
    return best[1], best[2]


def load_model(path) -> mujoco.MjModel:
    """A compiled model from an MJCF file (e.g. one saved with trackforce vehicles in it), with
    the engine plugin registered first (``register``), so MuJoCo finds ``trackforce.tracks``."""
    from .plugin.registration import register

    register()
    return mujoco.MjModel.from_xml_path(str(path))


def set_drivetrain(spec: mujoco.MjSpec, prefix: str, mode: str, sprocket_inertia: float = 40.0,
                   servo_gain: float = 2.0e4, torque_limit: float | None = 1.5e4) -> None:
    """Give the vehicle under ``prefix`` sprockets driven by MuJoCo actuators (MODEL.md section 9a).

    mode: "kinematic" (ctrl of ``track_*`` is the track speed [m/s]; nothing changes), "servo"
    (a velocity servo on each sprocket: ctrl is the commanded track speed [m/s], the gain
    ``servo_gain`` [N m s/rad] acts on the sprocket speed and the torque is limited to
    ``torque_limit`` [N m]) or "torque" (ctrl is the sprocket torque [N m], limited to
    ``torque_limit`` if given). Each sprocket is a hinge ``<p>sprocket_<side>`` with the inertia
    ``sprocket_inertia`` [kg m^2] of sprocket, track and driveline reflected to it (armature).
    """
    if mode not in DRIVETRAINS:
        raise ValueError(f"drivetrain must be one of {', '.join(DRIVETRAINS)}, got {mode!r}")
    if mode == "kinematic":
        return
    for name, v in (("sprocket_inertia", sprocket_inertia), ("servo_gain", servo_gain)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be > 0, got {v!r}")
    if torque_limit is not None and not (math.isfinite(torque_limit) and torque_limit > 0):
        raise ValueError(f"torque_limit must be > 0, got {torque_limit!r}")
    hull = spec.body(prefix + "hull")
    if hull is None:
        raise declare.DeclarationError(f"missing body {prefix + 'hull'!r}")
    if spec.joint(prefix + "sprocket_right") is not None:
        raise ValueError(f"vehicle {prefix or '(no prefix)'} already has a drivetrain")
    r_s = edit.get_numeric(spec, prefix, "tf_sprocket_radius")[0]
    h = edit.get_numeric(spec, prefix, "tf_cog_height")[0]
    hull.mass = hull.mass - 2 * _SPROCKET_MASS
    for side in ("right", "left"):
        first = spec.site(f"{prefix}shoe_{side}_1")
        y = float(first.pos[1])
        x = float(first.pos[0]) + 0.45
        body = hull.add_body(name=f"{prefix}sprocket_{side}_body", pos=[x, y, -h + 0.55])
        body.mass = _SPROCKET_MASS
        body.ipos = [0.0, 0.0, 0.0]         # on the axle: no gravity torque on a parked sprocket
        body.iquat = [1.0, 0.0, 0.0, 0.0]
        body.inertia = [1e-4, 1e-4, 1e-4]
        body.explicitinertial = True
        body.add_joint(name=f"{prefix}sprocket_{side}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 1, 0],
                       armature=float(sprocket_inertia))
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[r_s, 0.1, 0], quat=[0.7071068, 0.7071068, 0, 0],
                      contype=0, conaffinity=0, group=1, density=0, rgba=[0.25, 0.25, 0.25, 1])
        old = spec.actuator(f"{prefix}track_{side}")
        if old is not None:
            spec.delete(old)
        act = spec.add_actuator(name=f"{prefix}track_{side}", target=f"{prefix}sprocket_{side}",
                                trntype=mujoco.mjtTrn.mjTRN_JOINT)
        if mode == "servo":
            # Actuator length = r_s * sprocket angle, so ctrl is a track speed [m/s]; the joint
            # torque is r_s * kv * (ctrl - r_s * omega_s): kv = servo_gain / r_s^2.
            act.set_to_velocity(kv=float(servo_gain) / r_s**2)
            act.gear = [r_s, 0, 0, 0, 0, 0]
            if torque_limit is not None:
                act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
                act.forcerange = [-torque_limit / r_s, torque_limit / r_s]
        else:
            act.set_to_motor()
            act.gear = [1, 0, 0, 0, 0, 0]
            if torque_limit is not None:
                act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
                act.forcerange = [-torque_limit, torque_limit]


def _plugin_sizes(vehicle: mujoco.MjSpec, scene: mujoco.MjSpec, prefix: str, options: dict,
                  plugin: bool) -> tuple[int, int, int]:
    """The engine plugin's sizes for the vehicle (``plugin.plugin_sizes``), measured on the
    vehicle alone with the scene's time step, gravity and integrator: it checks the vehicle's
    stability limits (ValueError) before the scene is changed, and compiles the vehicle rather
    than the whole scene."""
    from .plugin import attach, plugin_sizes

    probe = mujoco.MjSpec()
    for name in ("timestep", "gravity", "integrator"):
        setattr(probe.option, name, getattr(scene.option, name))
    with warnings.catch_warnings(), mujoco_warnings.recording():
        warnings.simplefilter("ignore")        # MuJoCo's empty-prefix note: the real attach gives it
        probe.attach(vehicle.copy(), frame=probe.worldbody.add_frame(), prefix=prefix)
    attach(probe, prefix, plugin=plugin, **options)
    return plugin_sizes(probe, prefix)


def add_vehicle(spec: mujoco.MjSpec, vehicle="paper", prefix: str = "", pos=(0.0, 0.0), yaw_deg: float = 0.0, *,
                drivetrain: str = "kinematic", sprocket_inertia: float = 40.0, servo_gain: float = 2.0e4,
                torque_limit: float | None = 1.5e4, history: float | None = None, slip: str | None = None,
                slip_speed_eps: float | None = None, load_iterations: int | None = None,
                plugin: bool = True, sensor: bool = True, body: str = "planar") -> str:
    """Attach a tracked vehicle to ``spec`` and return its prefix.

    Args:
      spec: the scene; set its time step before calling (the history's size depends on it).
      vehicle: a built-in vehicle name ("paper"), or a path to a vehicle MJCF file.
      prefix: prepended to every name of the vehicle ("a/" gives "a/hull", "a/track_right").
      pos: (x, y) of the CoG on the ground [m]. yaw_deg: initial heading [deg], counter-clockwise.
      drivetrain, sprocket_inertia, servo_gain, torque_limit: see ``set_drivetrain``.
      history, slip, slip_speed_eps, load_iterations: the model's options (``physics.Options``:
        T_h [s], "paper" or "material", v_eps [m/s], extra load passes; None: the default).
      plugin: give the vehicle the engine plugin (the default). False: no plugin, its state in
        ``userdata``: the debug path (``mj.debug.Driver`` steps it; no numba JIT needed).
      sensor: with the plugin, add its sensor ``<p>tf_outputs`` (the SCENARIO.md columns in
        ``sensordata``; ``Tracks.outputs`` and ``trackforce run`` read it). A large
        ``mujoco.rollout`` batch that records sensordata is lighter without it.
      body: "planar" (the default: the hull on slide X, slide Y and yaw joints, MODEL.md section 9)
        or "3d" (a free hull on sprung road wheels that meet the scene's ground through MuJoCo's
        contacts, section 13: ``body3d.make_3d``, with the spring references for the scene's
        gravity; its CoG H above the ground z = 0 at ``pos``), its track forces in each contact's
        tangent plane by the same engine plugin (or the debug path, ``plugin=False``).
    """
    if not isinstance(prefix, str):
        raise TypeError(f"add_vehicle: prefix must be a string, got {prefix!r}")
    if spec.numeric(prefix + declare.MARKER) is not None:
        raise ValueError(f"add_vehicle: the scene already has a vehicle with prefix {prefix!r}")
    if body not in BODIES:
        raise ValueError(f"add_vehicle: body must be one of {', '.join(BODIES)}, got {body!r}")
    child = _load_vehicle(vehicle)
    if child.numeric(declare.MARKER) is None:
        raise declare.DeclarationError(f"add_vehicle: {vehicle!r} declares no trackforce vehicle "
                                       f"(no <numeric name=\"tf_vehicle\">)")
    if body == "3d":
        body3d.make_3d(child, "", gravity=float(math.hypot(*spec.option.gravity)))
    set_drivetrain(child, "", drivetrain, sprocket_inertia, servo_gain, torque_limit)
    yaw = math.radians(float(yaw_deg))
    if yaw != 0.0 and body == "3d":
        qw, qz = _saved_exactly(math.cos(yaw / 2), math.sin(yaw / 2))
        child.body("hull").quat = [qw, 0, 0, qz]
    elif yaw != 0.0:
        # Turn the hull, and its slide axes back, so they still run along world X and Y.
        qw, qz = _saved_exactly(math.cos(yaw / 2), math.sin(yaw / 2))
        child.body("hull").quat = [qw, 0, 0, qz]
        turned = 2.0 * math.atan2(qz, qw)          # the yaw MuJoCo makes of that quaternion
        c, s = _saved_exactly(math.cos(turned), math.sin(turned))
        child.joint("slide_x").axis = [c, -s, 0]
        child.joint("slide_y").axis = [s, c, 0]
    options = dict(history=history, slip=slip, slip_speed_eps=slip_speed_eps, load_iterations=load_iterations)
    sizes = _plugin_sizes(child, spec, prefix, options, plugin)        # raises before the scene changes
    frame = spec.worldbody.add_frame(pos=[float(pos[0]), float(pos[1]), 0.0])
    with mujoco_warnings.recording():          # MuJoCo's notes as Python warnings only: no MUJOCO_LOG.TXT
        spec.attach(child, frame=frame, prefix=prefix)
    from .plugin import attach

    attach(spec, prefix, sensor=sensor, sizes=sizes, plugin=plugin, **options)
    return prefix
