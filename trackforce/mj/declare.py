"""The vehicle as the MJCF declares it, read from the compiled model (``edit`` changes the spec).

A trackforce vehicle in an MJCF model (see ``mjcf/paper/paper.xml``) is a hull body ``<p>hull``
with joints ``<p>slide_x``, ``<p>slide_y`` (slides along world X, Y) and ``<p>yaw`` (hinge
about world Z), or, the 3-D vehicle of MODEL.md section 13 (``body3d``), a free joint
``<p>free`` and sprung road wheels (read by ``declare3d``); box sites ``<p>shoe_right_<i>`` and ``<p>shoe_left_<i>`` (i = 1 front ... n
rear) at the loaded shoe centres with half-sizes (pl/2, pw/2, -); an optional site
``<p>sensor``; actuators ``<p>track_right``, ``<p>track_left`` whose ctrl is the commanded
track speed [m/s]; and custom numerics (units in ``NUMERICS``). ``<p>`` is the attachment
prefix ("" for a vehicle included directly). The compiled model is the single source of truth:
mass and yaw inertia come from the hull's subtree, gravity from ``opt.gravity``. The vehicle
frame's origin is the hull's centre of mass (planar) or the hull body's frame origin, the whole
vehicle's CoG at rest (3-D).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from ..physics.named import Fields
from ..physics import outputs
from ..physics.params import SLIP_MODELS, Terrain, Track, Vehicle
from .declare3d import Body3D, hull_inertia, is_3d, read_body3d

MARKER = "tf_vehicle"
AXIS_TOLERANCE = 1e-5
"""How far [-] a slide or yaw axis may point from its world axis: MJCF written with 6 significant
digits (``mj_saveLastXML``, ``MjSpec.to_xml``) turns a hull axis by up to about 1e-6."""
_terrain = Fields()
TERRAIN_FRICTION = _terrain.add()           # mu [-]
TERRAIN_SHEAR_MODULUS = _terrain.add()      # K [m]
TERRAIN_MOTION_RESISTANCE = _terrain.add()  # f_r [-]
TERRAIN_SIZE = _terrain.size
"""The values of ``<p>tf_terrain``, in order (MODEL.md sections 6-7)."""


def terrain_values(friction, shear_modulus, motion_resistance) -> tuple:
    """(mu, K, f_r) in ``<p>tf_terrain``'s order (None: keep what is there)."""
    values = [None] * TERRAIN_SIZE
    values[TERRAIN_FRICTION], values[TERRAIN_SHEAR_MODULUS] = friction, shear_modulus
    values[TERRAIN_MOTION_RESISTANCE] = motion_resistance
    return tuple(values)


NUMERICS = {
    # name: (size, meaning [unit])
    "tf_vehicle": (1, "declaration format version (marks the hull as a trackforce vehicle)"),
    "tf_cog_height": (1, "H, CoG height above the ground [m]"),
    "tf_pretension": (1, "Tp, track pretension [N]"),
    "tf_cells": (2, "kx, ky, cells per shoe along x and y [-]"),
    "tf_approach_deg": (2, "theta_f, approach angle, right then left [deg]"),
    "tf_departure_deg": (2, "theta_r, departure angle, right then left [deg]"),
    "tf_sprocket_radius": (1, "r_s, sprocket pitch radius [m]"),
    "tf_terrain": (TERRAIN_SIZE, "mu [-], K [m], f_r [-] of the ground under this vehicle"),
    # The 3-D vehicle's (body3d; optional, MODEL.md section 13's defaults where absent):
    "tf_suspension": (3, "k_s [N/m], c_s [N s/m], travel [m] of each road wheel's suspension"),
    "tf_wheel": (2, "r_w [m], m_w [kg]: road-wheel radius and the mass that moves with it"),
    "tf_track_ends": (6, "x_front z_front r_front x_rear z_rear r_rear [m, hull frame] of the track loop's end "
                         "wheels, both tracks (or 12: right then left)"),
}
TEXTS = {
    # name: meaning (optional <custom><text> entries)
    "tf_slip": "the vehicle's slip model when the options name none: 'paper' or 'material' (MODEL.md section 5)",
}


class DeclarationError(ValueError):
    """The MJCF model lacks, or has a bad, trackforce declaration (the message names it)."""


@dataclass(frozen=True)
class Declared:
    """One vehicle found in a compiled model: its parameters and where its state lives."""

    prefix: str
    vehicle: Vehicle
    terrain: Terrain
    hull: int                 # body id
    origin: tuple[float, float]  # ground (X, Y) of the CoG at qpos = 0 [m]
    yaw0: float                # ground yaw of the hull at qpos = 0 [rad]
    qpos: tuple[int, int, int]  # qpos addresses of slide_x, slide_y, yaw
    dof: tuple[int, int, int]   # dof addresses of the same joints
    actuators: tuple[int, int]  # actuator ids of track_right, track_left
    sprockets: tuple[int, int]  # dof addresses of the sprocket joints (-1, -1: kinematic tracks)
    body: str = "planar"       # "planar" (qpos, dof: the three planar joints) or "3d" (qpos, dof: -1; see body3d)
    body3d: Body3D | None = None  # the 3-D vehicle's free joint, wheels, noses and suspension (None: planar)
    slip: str | None = None     # the declared slip model (``tf_slip``), None: the options' default

    def columns(self) -> list[str]:
        """The vehicle's output columns (SCENARIO.md; the 3-D hull's after the planar ones)."""
        return outputs.column_names(self.vehicle.right.n, self.vehicle.left.n, self.body3d is not None)


def find_prefixes(model: mujoco.MjModel) -> list[str]:
    """Prefixes of every trackforce vehicle in the model, in declaration order."""
    out = []
    for i in range(model.nnumeric):
        name = model.numeric(i).name
        if name.endswith(MARKER):
            out.append(name[: -len(MARKER)])
    return out


def _numeric(model, prefix, name):
    size = NUMERICS[name][0]
    try:
        num = model.numeric(prefix + name)
    except KeyError:
        raise DeclarationError(f"vehicle {prefix or '(no prefix)'}: missing <numeric name=\"{prefix + name}\"> "
                               f"({NUMERICS[name][1]})") from None
    data = np.asarray(num.data, float)
    if data.size != size:
        raise DeclarationError(f"numeric {prefix + name} must have {size} value(s), has {data.size}")
    if not np.all(np.isfinite(data)):
        raise DeclarationError(f"numeric {prefix + name} must be finite")
    return data


def declared_slip(model: mujoco.MjModel, prefix: str = "") -> str | None:
    """The slip model the vehicle under ``prefix`` declares (``<text name="<p>tf_slip">``), or None."""
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, prefix + "tf_slip")
    if i < 0:
        return None
    start = int(model.text_adr[i])
    value = bytes(model.text_data[start:start + int(model.text_size[i])]).split(b"\0")[0].decode()
    if value not in SLIP_MODELS:
        raise DeclarationError(f"text {prefix}tf_slip must be one of {', '.join(SLIP_MODELS)}, got {value!r}")
    return value


def _id(model, objtype, name, what):
    i = mujoco.mj_name2id(model, objtype, name)
    if i < 0:
        raise DeclarationError(f"vehicle declaration: missing {what} {name!r}")
    return i


def yaw_inertia(model: mujoco.MjModel, data: mujoco.MjData, body: int) -> float:
    """Iz [kg m^2] of the body's subtree about the vertical axis through the body's CoM."""
    c = data.xipos[body]
    total = 0.0
    for b in range(model.nbody):
        a = b
        while a != 0 and a != body:
            a = model.body_parentid[a]
        if a != body:
            continue
        r = data.ximat[b].reshape(3, 3)
        inertia = r @ np.diag(model.body_inertia[b]) @ r.T
        d = data.xipos[b] - c
        total += inertia[2, 2] + model.body_mass[b] * (d[0] ** 2 + d[1] ** 2)
    return float(total)


def signature(model: mujoco.MjModel, prefix: str = "") -> tuple:
    """Where the vehicle under ``prefix`` lives in a compiled model: hull body id, qpos and dof
    addresses of slide_x, slide_y, yaw, actuator ids of track_right, track_left and the sprocket
    dofs (-1 for anything missing). Two models with the same signature, sizes and time step
    run the same kernel on the same slots (``Tracks`` checks an MjData's model with it)."""
    def jid(name):
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, prefix + name)

    joints = [jid(n) for n in ("slide_x", "slide_y", "yaw")]
    sprockets = [jid(f"sprocket_{n}") for n in ("right", "left")]
    return (mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, prefix + "hull"),
            tuple(int(model.jnt_qposadr[j]) if j >= 0 else -1 for j in joints),
            tuple(int(model.jnt_dofadr[j]) if j >= 0 else -1 for j in joints),
            tuple(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{prefix}track_{n}") for n in ("right", "left")),
            tuple(int(model.jnt_dofadr[j]) if j >= 0 else -1 for j in sprockets))


@dataclass(frozen=True)
class Drivetrain:
    """What the MuJoCo model makes of the sprockets (MODEL.md section 9a; ``scene.set_drivetrain``)."""

    mode: str                 # "kinematic", "servo" or "torque"
    sprocket_inertia: float | None = None  # I_s [kg m^2]: the sprocket dof's armature
    servo_gain: float = 0.0   # d(joint torque)/d(omega_s) of the actuator [N m s/rad] (the larger side)


def drivetrain(model: mujoco.MjModel, decl: "Declared") -> Drivetrain:
    """The drivetrain of a declared vehicle, read from the compiled model: a track actuator on a
    sprocket joint with transmission gear g and velocity bias b (biasprm[2]) damps the sprocket
    with -g^2 b (a velocity servo: servo_gain)."""
    if decl.sprockets[0] < 0:
        return Drivetrain("kinematic")
    i_s = float(model.dof_armature[decl.sprockets[0]])
    gain = 0.0
    for a, dof in zip(decl.actuators, decl.sprockets):
        if (model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT
                and model.actuator_biastype[a] == mujoco.mjtBias.mjBIAS_AFFINE):
            j = model.actuator_trnid[a, 0]
            if model.jnt_dofadr[j] == dof:
                gain = max(gain, -float(model.actuator_gear[a, 0]) ** 2 * float(model.actuator_biasprm[a, 2]))
    return Drivetrain("servo" if gain > 0.0 else "torque", i_s, gain)


def _planar_joints(model, data, prefix, hull) -> list[int]:
    """The planar hull's slide_x, slide_y, yaw joint ids, checked (MODEL.md section 9)."""
    joints = []
    for jn, jt, axis in (("slide_x", mujoco.mjtJoint.mjJNT_SLIDE, (1, 0, 0)),
                         ("slide_y", mujoco.mjtJoint.mjJNT_SLIDE, (0, 1, 0)),
                         ("yaw", mujoco.mjtJoint.mjJNT_HINGE, (0, 0, 1))):
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, prefix + jn)
        if jid < 0:
            raise DeclarationError(f"vehicle declaration: missing joint {prefix + jn!r} (a planar hull has joints "
                                   f"{prefix}slide_x, {prefix}slide_y, {prefix}yaw; a 3-D hull the free joint {prefix}free)")
        if model.jnt_type[jid] != jt or model.jnt_bodyid[jid] != hull:
            raise DeclarationError(f"joint {prefix + jn} must be a {'slide' if jn != 'yaw' else 'hinge'} of {prefix}hull")
        if not np.allclose(data.xaxis[jid], axis, atol=AXIS_TOLERANCE):
            got = ", ".join(f"{v:.7g}" for v in data.xaxis[jid])
            raise DeclarationError(f"joint {prefix + jn} must point along world {axis}, points along ({got}): turn the "
                                   f"vehicle with add_vehicle(..., yaw_deg=...), which turns the hull and its slide "
                                   f"axes back, not by rotating the attachment frame or the hull alone")
        joints.append(jid)
    # The vehicle frame: origin at the hull's CoM, axes the hull body's (z up by the joints).
    ipos = model.body_ipos[hull]
    if abs(ipos[0]) > 1e-9 or abs(ipos[1]) > 1e-9 or np.any(np.abs(model.jnt_pos[joints[2]][:2]) > 1e-9):
        raise DeclarationError(f"{prefix}hull: its centre of mass and its yaw joint must lie on the body's z axis "
                               f"(inertial pos and joint pos with x = y = 0)")
    return joints


def read_vehicle(model: mujoco.MjModel, prefix: str = "") -> Declared:
    """The vehicle declared under ``prefix`` in a compiled model, planar or 3-D; raises
    DeclarationError."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    hull = _id(model, mujoco.mjtObj.mjOBJ_BODY, prefix + "hull", "body")
    three_d = is_3d(model, prefix)
    if three_d:
        for jn in ("slide_x", "slide_y", "yaw"):
            if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, prefix + jn) >= 0:
                raise DeclarationError(f"vehicle {prefix or '(no prefix)'}: a 3-D hull ({prefix}free) has no planar "
                                       f"joint {prefix + jn}")
        joints = []
        ipos = np.zeros(3)                 # the vehicle frame is the hull body's own frame
    else:
        joints = _planar_joints(model, data, prefix, hull)
        ipos = model.body_ipos[hull]
    tracks = []
    angles_f = _numeric(model, prefix, "tf_approach_deg")
    angles_r = _numeric(model, prefix, "tf_departure_deg")
    shoe_sizes = set()
    for side, name in enumerate(("right", "left")):
        xs, ys = [], []
        i = 1
        while (sid := mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{prefix}shoe_{name}_{i}")) >= 0:
            if model.site_bodyid[sid] != hull:
                raise DeclarationError(f"site {prefix}shoe_{name}_{i} must belong to {prefix}hull")
            p = model.site_pos[sid] - ipos
            xs.append(float(p[0]))
            ys.append(float(p[1]))
            shoe_sizes.add((round(float(model.site_size[sid][0]), 12), round(float(model.site_size[sid][1]), 12)))
            i += 1
        if len(xs) < 2:
            raise DeclarationError(f"vehicle {prefix or '(no prefix)'}: needs sites {prefix}shoe_{name}_1, "
                                   f"{prefix}shoe_{name}_2, ... (at least two shoes per track), found {len(xs)}")
        if max(ys) - min(ys) > 1e-9:
            raise DeclarationError(f"sites {prefix}shoe_{name}_*: all shoes of a track must share one y")
        try:
            tracks.append(Track(y=ys[0], wheel_x=tuple(xs), approach_deg=float(angles_f[side]),
                                departure_deg=float(angles_r[side]), name=name))
        except ValueError as e:
            raise DeclarationError(f"{prefix}shoe_{name}_*: {e}") from None
    if len(shoe_sizes) != 1:
        raise DeclarationError(f"vehicle {prefix or '(no prefix)'}: all shoe sites must have the same size")
    (hl, hw), = shoe_sizes
    sensor = (0.0, 0.0)
    sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, prefix + "sensor")
    if sid >= 0:
        p = model.site_pos[sid] - ipos
        sensor = (float(p[0]), float(p[1]))
    cells = _numeric(model, prefix, "tf_cells")
    terr = _numeric(model, prefix, "tf_terrain")
    body3d = None
    if three_d:
        try:
            body3d = read_body3d(model, prefix, hull, (len(tracks[0].wheel_x), len(tracks[1].wheel_x)))
        except ValueError as e:
            raise DeclarationError(str(e)) from None
    iz = float(hull_inertia(model, data, hull)[2, 2]) if three_d else yaw_inertia(model, data, hull)
    try:
        vehicle = Vehicle(
            mass=float(model.body_subtreemass[hull]),
            yaw_inertia=iz,
            cog_height=float(_numeric(model, prefix, "tf_cog_height")[0]),
            pretension=float(_numeric(model, prefix, "tf_pretension")[0]),
            shoe_length=2.0 * hl, shoe_width=2.0 * hw,
            cells=(int(round(cells[0])), int(round(cells[1]))),
            right=tracks[0], left=tracks[1],
            gravity=float(np.linalg.norm(model.opt.gravity)),
            sensor=sensor,
            sprocket_radius=float(_numeric(model, prefix, "tf_sprocket_radius")[0]))
        terrain = Terrain(friction=float(terr[TERRAIN_FRICTION]), shear_modulus=float(terr[TERRAIN_SHEAR_MODULUS]),
                          motion_resistance=float(terr[TERRAIN_MOTION_RESISTANCE]))
    except ValueError as e:
        raise DeclarationError(f"vehicle {prefix or '(no prefix)'}: {e}") from None
    acts = tuple(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{prefix}track_{n}") for n in ("right", "left"))
    for a, n in zip(acts, ("right", "left")):
        if a < 0:
            raise DeclarationError(f"vehicle {prefix or '(no prefix)'}: missing actuator {prefix}track_{n} "
                                   f"(its ctrl is the commanded track speed)")
    sprockets = []
    for n in ("right", "left"):
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{prefix}sprocket_{n}")
        if jid >= 0 and model.jnt_type[jid] != mujoco.mjtJoint.mjJNT_HINGE:
            raise DeclarationError(f"joint {prefix}sprocket_{n} must be a hinge")
        sprockets.append(int(model.jnt_dofadr[jid]) if jid >= 0 else -1)
    if (sprockets[0] < 0) != (sprockets[1] < 0):
        raise DeclarationError(f"vehicle {prefix or '(no prefix)'}: declare both sprocket joints or neither")
    xm = data.xmat[hull].reshape(3, 3)
    origin = data.xpos[hull] if three_d else data.xipos[hull]
    return Declared(prefix=prefix, vehicle=vehicle, terrain=terrain, hull=hull,
                    origin=(float(origin[0]), float(origin[1])),
                    yaw0=float(math.atan2(xm[1, 0], xm[0, 0])), sprockets=tuple(sprockets),
                    qpos=tuple(int(model.jnt_qposadr[j]) for j in joints) if joints else (-1, -1, -1),
                    dof=tuple(int(model.jnt_dofadr[j]) for j in joints) if joints else (-1, -1, -1),
                    actuators=acts, body="3d" if three_d else "planar", body3d=body3d,
                    slip=declared_slip(model, prefix))


def check_data(model: mujoco.MjModel, data, prefixes: list[str]) -> None:
    """Refuse an MjData that is not of ``model`` or a copy of it (sizes, structure, time step,
    where each vehicle of ``prefixes`` lives): ValueError (TypeError for what is not an MjData).
    The force stage reads an MjData through the model's addresses."""
    if not isinstance(data, mujoco.MjData):
        raise TypeError(f"trackforce: expected a mujoco.MjData, got {type(data).__name__}")
    m = model
    for what, arr, size in (("nq", data.qpos, m.nq), ("nv", data.qvel, m.nv), ("nu", data.ctrl, m.nu),
                            ("nuserdata", data.userdata, m.nuserdata), ("npluginstate", data.plugin_state,
                                                                        m.npluginstate)):
        if arr.shape[0] != size:
            raise ValueError(f"trackforce: this MjData belongs to another model ({what} {arr.shape[0]}, expected "
                             f"{size}): build Tracks(model) for that model")
    if data.signature != m.signature:
        raise ValueError("trackforce: this MjData belongs to another model (another structure: its signature "
                         "differs): build Tracks(model) for that model")
    dm = data.model
    if dm is m:
        return
    if dm.opt.timestep != m.opt.timestep:
        raise ValueError(f"trackforce: this MjData belongs to another model (time step {dm.opt.timestep:g} s, "
                         f"expected {m.opt.timestep:g} s): build Tracks(model) for that model")
    for p in prefixes:
        if signature(dm, p) != signature(m, p):
            raise ValueError(f"trackforce: this MjData belongs to another model (vehicle {p or '(no prefix)'} "
                             f"has other bodies, joints or actuators): build Tracks(model) for that model")
