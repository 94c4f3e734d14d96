"""The 3-D vehicle's bodies (MODEL.md section 13), made from a planar vehicle declaration: ``make_3d``.

    spec = mujoco.MjSpec.from_file("mjcf/paper/paper.xml")
    make_3d(spec)                 # or add_vehicle(scene, "paper", body="3d")

turns the planar hull of a vehicle MJCF (``declare``: hull on slide_x, slide_y, yaw) into:

* ``<p>hull`` on a free joint ``<p>free`` (alignment off), its frame origin at the whole
  vehicle's CoG at rest, x forward, y left, z up, H above the ground z = 0 at qpos0; the shoe
  sites and ``sensor`` stay on it;
* per road wheel ij (side right/left, i = 1 front ... n) a body ``<p>wheel_<side>_<i>`` at the
  shoe centre's x, y and axle height r_w above the ground, on a slide ``<p>suspension_<side>_<i>``
  along the hull's z axis (positive: the wheel moves up towards the hull), limited to +-travel,
  with joint stiffness k_s, damping c_s and its own spring reference; its collision geom is the
  sphere ``<p>wheel_<side>_<i>`` (radius r_w, condim 1, priority 1, contype 2 / conaffinity 1:
  frictionless, winning over the ground's condim, never touching another wheel), drawn by the
  cylinder ``<p>wheel_<side>_<i>_visual`` (group 1, no collision);
* the track noses ``<p>nose_<side>_front`` and ``<p>nose_<side>_rear``: frictionless capsules on
  the hull along the approach and departure runs (``noses``), clear of flat ground at rest by
  NOSE_CLEARANCE road-wheel radii, so that a kerb or a step meets the track before the wheel;
* mass properties: the hull's declared ``<inertial>`` is the whole vehicle's (m, CoG, Ixx, Iyy,
  Izz); the hull keeps the composite minus the wheels (``inertia.remove``), so hull plus wheels
  have the declared values.

Spring references: at rest on flat level ground with every slide at 0, wheel ij carries the load
P_ij of MODEL.md section 8 (the tension pulls t_1j = Tp sin(theta_f), t_nj = Tp sin(theta_r) of
the force stage included, pulling the first and last wheel towards the hull), so its spring
force k_s q_ref along +z balances  P_ij - m_w g + t_ij + k_s q_ref = 0 (t_ij = 0 for the middle
wheels). The section 8 loads balance m g and its pitch and roll moments about the CoG, so the
hull is then in equilibrium too, level. The references are computed for the gravity given (the
scene's): change gravity afterwards and the hull rests pitched.

Every number written is rounded to what MJCF saves (6 significant digits), so a saved model
reloads bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from ..physics.reference.loads import normal_loads
from . import inertia
from .declare import DeclarationError, read_vehicle
from .inertia import six_digits

SUSPENSION_DEFAULT = (3.6e5, 3.0e4, 0.15)
"""k_s [N/m], c_s [N s/m], travel [m] per road wheel when ``tf_suspension`` is absent (MODEL.md
section 13: pitch damping ratio >= 0.5 for the Table 1 vehicle; 36 mm static deflection)."""
WHEEL_DEFAULT = (0.3, 120.0)
"""r_w [m], m_w [kg] when ``tf_wheel`` is absent: the paper's 0.6 m road wheels (its Table 1 has
no wheel mass); 120 kg is an estimate of what moves with one wheel station of a 13 t vehicle: a
dual road wheel with its hub (about 60 kg), half its road arm (25 kg) and the track shoes under it
(35 kg)."""
NOSE_CLEARANCE = 1.0 / 3.0
"""Height of a track nose's lowest point above flat ground at rest, in road-wheel radii (0.10 m
for the paper's 0.3 m wheels). The noses are rigid with the hull, so a wheel compressed by more
than this (about 36 kN above its static load with the Table 1 springs) lets its nose touch the
ground, where the nose's inclined run drags: at 0.05 m the rear noses touched down in the step
steer's 0.57 g run-up (the rear squats by the load transfer and by the tight track's pull on the
last wheel) and braked it, 4.4 % of the path behind the planar model after 1 s; at 0.10 m, 0.8 %.
Lower it and small kerbs meet the noses sooner, raise it and they meet the wheel spheres."""
WHEEL_CONTYPE, WHEEL_CONAFFINITY, WHEEL_PRIORITY = 2, 1, 1
"""Contact bits of the wheel spheres and noses: they meet ordinary geoms (contype 1 /
conaffinity 1: the ground, walls, other hulls) but never each other; priority 1 beats the
ground's default 0, so their condim 1 (frictionless) is the contact's."""
COLLISION_GROUP, VISUAL_GROUP = 3, 1
"""Geom groups: the spheres and noses (hidden in the viewer by default), the wheels' cylinders."""
SIDES = ("right", "left")


@dataclass(frozen=True)
class RunningGear:
    """The 3-D vehicle's numerics: suspension and road wheels (``tf_suspension``, ``tf_wheel``)."""

    stiffness: float      # k_s [N/m] per road wheel
    damping: float        # c_s [N s/m] per road wheel
    travel: float         # suspension travel each way from rest [m]
    wheel_radius: float   # r_w [m]
    wheel_mass: float     # m_w [kg]


def _numeric(spec, prefix, name, default):
    num = spec.numeric(prefix + name)
    if num is None:
        return None if default is None else list(default)
    return [float(v) for v in num.data]


def running_gear(spec: mujoco.MjSpec, prefix: str = "") -> RunningGear:
    """The vehicle's ``tf_suspension`` = "k_s c_s travel" and ``tf_wheel`` = "r_w m_w" (the
    defaults of MODEL.md section 13 where absent); DeclarationError for a bad value."""
    values = {}
    for name, default, keys in (("tf_suspension", SUSPENSION_DEFAULT, ("stiffness", "damping", "travel")),
                                ("tf_wheel", WHEEL_DEFAULT, ("wheel_radius", "wheel_mass"))):
        data = _numeric(spec, prefix, name, default)
        if len(data) != len(keys) or not all(math.isfinite(v) for v in data):
            raise DeclarationError(f"numeric {prefix + name} must hold {len(keys)} finite values "
                                   f"({', '.join(keys)}), has {data}")
        values.update(zip(keys, data))
    for key in ("stiffness", "travel", "wheel_radius", "wheel_mass"):
        if not values[key] > 0.0:
            raise DeclarationError(f"vehicle {prefix or '(no prefix)'}: {key} must be > 0, got {values[key]:g}")
    if values["damping"] < 0.0:
        raise DeclarationError(f"vehicle {prefix or '(no prefix)'}: damping must be >= 0, got {values['damping']:g}")
    return RunningGear(**values)


def make_3d(spec: mujoco.MjSpec, prefix: str = "", gravity: float | None = None) -> None:
    """Turn the planar vehicle under ``prefix`` in ``spec`` into the 3-D vehicle (module docstring).

    ``gravity`` [m/s^2]: the magnitude the spring references are computed for (None: the spec's
    ``option.gravity``; ``add_vehicle`` passes the scene's). Call it after any edit of the planar
    declaration (mass, tracks, CoG height: ``edit``) and before ``set_drivetrain`` and the plugin.
    Raises DeclarationError (the message names what is wrong) and leaves ``spec`` unchanged then.
    """
    hull = spec.body(prefix + "hull")
    if hull is None:
        raise DeclarationError(f"missing body {prefix + 'hull'!r}")
    if spec.joint(prefix + "free") is not None:
        raise DeclarationError(f"vehicle {prefix or '(no prefix)'} is a 3-D vehicle already (it has {prefix}free)")
    if not hull.explicitinertial or not hull.mass > 0.0:
        raise DeclarationError(f"{prefix}hull needs an explicit <inertial>: the whole vehicle's mass, CoG and inertia")
    probe = spec.copy()
    if gravity is not None:
        probe.option.gravity = [0.0, 0.0, -float(gravity)]
    try:
        decl = read_vehicle(probe.compile(), prefix)
    except ValueError as e:         # DeclarationError, or MuJoCo's compiler
        raise DeclarationError(str(e)) from None
    gear = running_gear(spec, prefix)
    vehicle = decl.vehicle
    h, r_w = vehicle.cog_height, gear.wheel_radius
    if not r_w < h:
        raise DeclarationError(f"vehicle {prefix or '(no prefix)'}: the wheel radius ({r_w:g} m) must be below the "
                               f"CoG height ({h:g} m)")
    wheels = _wheel_stations(vehicle, gear)
    ends = track_ends(spec, prefix, vehicle, gear, wheels)
    noses = [nose_capsule(wheels[side][k], ends[side][k], r_w, NOSE_CLEARANCE * r_w)
             for side in SIDES for k in (0, -1)]
    declared = inertia.body_spec(hull)       # the whole vehicle's, about its CoG (the new frame origin)
    own = _hull_own(inertia.MassProperties(declared.mass, np.zeros(3), declared.inertia), wheels, gear, prefix)

    _recentre(hull)
    hull.pos = [float(hull.pos[0]), float(hull.pos[1]), h]
    planar = [spec.joint(prefix + n) for n in ("slide_x", "slide_y", "yaw")]
    free = hull.add_freejoint(name=prefix + "free")
    free.align = mujoco.mjtAlignFree.mjALIGNFREE_FALSE
    for act in spec.actuators:      # the track actuators apply no force: any target will do
        if act.target in {j.name for j in planar}:
            act.target = prefix + "free"
    for j in planar:
        spec.delete(j)
    moments, quat = inertia.principal(own.inertia)
    hull.mass = six_digits(own.mass)
    hull.ipos = [six_digits(v) for v in own.com]
    hull.iquat = list(quat)
    hull.inertia = list(moments)
    hull.fullinertia = [math.nan, 0, 0, 0, 0, 0]
    for sid in range(1, 1 + max(vehicle.right.n, vehicle.left.n)):
        for side in SIDES:          # the shoes on the ground under the wheels
            site = spec.site(f"{prefix}shoe_{side}_{sid}")
            if site is not None:
                site.pos = [float(site.pos[0]), float(site.pos[1]), six_digits(-h)]
    for side in SIDES:
        for i, station in enumerate(wheels[side], start=1):
            _add_wheel(spec, hull, prefix, side, i, station, gear)
    for (side, end), (pos, quat, half, radius) in zip([(s, e) for s in SIDES for e in ("front", "rear")], noses):
        hull.add_geom(name=f"{prefix}nose_{side}_{end}", type=mujoco.mjtGeom.mjGEOM_CAPSULE, pos=pos, quat=quat,
                      size=[radius, half, 0], **_contact_bits(), rgba=[0.15, 0.15, 0.15, 0.4])
    for name, values in (("tf_suspension", (gear.stiffness, gear.damping, gear.travel)),
                         ("tf_wheel", (gear.wheel_radius, gear.wheel_mass)),
                         ("tf_track_ends", [v for side in SIDES for end in ends[side] for v in end])):
        if spec.numeric(prefix + name) is None:
            spec.add_numeric(name=prefix + name, data=[six_digits(v) for v in values])


@dataclass(frozen=True)
class _Station:
    rest: tuple[float, float, float]   # wheel centre in the hull frame [m]
    springref: float                   # slide position of zero spring force [m]


def _wheel_stations(vehicle, gear) -> dict[str, list[_Station]]:
    """Each wheel's rest position and spring reference (module docstring: MODEL.md section 8's
    loads at rest, the tension pulls of the force stage included)."""
    rest = normal_loads(vehicle, 0.0, 0.0, (0.0, 0.0))
    if any(rest.lifts):
        raise DeclarationError("the vehicle at rest lifts a wheel off (MODEL.md section 8): its CoG lies "
                               "outside its wheels")
    g, z = vehicle.gravity, -vehicle.cog_height + gear.wheel_radius
    out = {}
    for j, (side, track) in enumerate(zip(SIDES, vehicle.tracks)):
        pulls = np.zeros(track.n)
        pulls[0] += rest.pulls[2 * j]
        pulls[-1] += rest.pulls[2 * j + 1]
        out[side] = [_Station((float(x), float(track.y), six_digits(z)),
                              six_digits(-(float(p) - gear.wheel_mass * g + float(t)) / gear.stiffness))
                     for x, p, t in zip(track.wheel_x, rest.P[j], pulls)]
    return out


def _wheel_inertia(gear, half_width, com=(0.0, 0.0, 0.0)) -> inertia.MassProperties:
    return inertia.cylinder(gear.wheel_mass, gear.wheel_radius, half_width, axis=1, com=com)


def _hull_own(total, wheels, gear, prefix) -> inertia.MassProperties:
    """The hull's own mass properties: the declared composite minus every wheel's."""
    parts = [_wheel_inertia(gear, wheel_half_width(gear), s.rest) for side in SIDES for s in wheels[side]]
    try:
        own = inertia.remove(total, parts)
    except ValueError as e:
        raise DeclarationError(f"vehicle {prefix or '(no prefix)'}: the road wheels' masses: {e}") from None
    if not inertia.physical(own.inertia):
        raise DeclarationError(f"vehicle {prefix or '(no prefix)'}: without its wheels the hull's inertia is not "
                               f"physical (principal moments {np.round(np.linalg.eigvalsh(own.inertia), 3).tolist()} "
                               f"kg m^2): raise the declared Ixx, Iyy, Izz or lower the wheel mass (tf_wheel)")
    return own


def wheel_half_width(gear: RunningGear) -> float:
    """[m] half-width of the wheel's drawn cylinder and of its inertia: 0.3 r_w (0.09 m, paper.xml's)."""
    return 0.3 * gear.wheel_radius


def _contact_bits() -> dict:
    return dict(condim=1, priority=WHEEL_PRIORITY, contype=WHEEL_CONTYPE, conaffinity=WHEEL_CONAFFINITY,
                density=0.0, group=COLLISION_GROUP)


def _add_wheel(spec, hull, prefix, side, i, station: _Station, gear: RunningGear) -> None:
    name = f"{prefix}wheel_{side}_{i}"
    material = ""
    old = spec.geom(name)               # the planar file's drawn wheel, on the hull
    if old is not None:
        material = old.material
        spec.delete(old)
    body = hull.add_body(name=name, pos=list(station.rest))
    body.explicitinertial = True
    own = _wheel_inertia(gear, wheel_half_width(gear))
    body.mass = six_digits(own.mass)
    body.ipos = [0.0, 0.0, 0.0]
    body.inertia = [six_digits(v) for v in np.diag(own.inertia)]
    body.add_joint(name=f"{prefix}suspension_{side}_{i}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1],
                   limited=mujoco.mjtLimited.mjLIMITED_TRUE, range=[-gear.travel, gear.travel],
                   stiffness=[gear.stiffness, 0.0, 0.0], damping=[gear.damping, 0.0, 0.0],
                   springref=station.springref)
    body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[gear.wheel_radius, 0, 0], **_contact_bits(),
                  rgba=[0.3, 0.3, 0.3, 0.5])
    body.add_geom(name=name + "_visual", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                  size=[gear.wheel_radius, wheel_half_width(gear), 0], quat=[0.707107, 0.707107, 0, 0],
                  contype=0, conaffinity=0, group=VISUAL_GROUP, density=0.0, material=material,
                  rgba=[0.3, 0.3, 0.3, 1])


def track_ends(spec, prefix, vehicle, gear, wheels) -> dict[str, tuple[tuple[float, float, float], ...]]:
    """Per side, ((x, z, r) of the front track wheel, (x, z, r) of the rear) in the hull frame [m]:
    the idler and sprocket ends of the track loop, for the noses and the drawing.

    ``tf_track_ends`` = "x_front z_front r_front x_rear z_rear r_rear" gives both tracks' (6
    values) or the right's then the left's (12). Absent, each end wheel has radius r_w and its
    centre on the track's run from the first (last) road wheel's centre at theta_f (theta_r) up
    to the height of the hull's belly (the bottom of ``<p>hull_collision``; 1.5 r_w above the
    ground without one): for the paper vehicle 0.45 m above the ground, 0.41 m ahead of the first
    wheel and 0.30 m behind the last. A run flatter than 1 degree ends one wheel diameter away
    at axle height."""
    data = _numeric(spec, prefix, "tf_track_ends", None)
    if data is not None:
        if len(data) not in (6, 12) or not all(math.isfinite(v) for v in data):
            raise DeclarationError(f"numeric {prefix}tf_track_ends must hold 6 or 12 finite values (x_front z_front "
                                   f"r_front x_rear z_rear r_rear; for both tracks, or right then left), has {data}")
        both = data * 2 if len(data) == 6 else data
        out = {}
        for j, side in enumerate(SIDES):
            v = both[6 * j:6 * j + 6]
            if not (v[2] > 0.0 and v[5] > 0.0):
                raise DeclarationError(f"numeric {prefix}tf_track_ends: the end wheels' radii must be > 0, got {v}")
            out[side] = ((v[0], v[1], v[2]), (v[3], v[4], v[5]))
        return out
    h, r_w = vehicle.cog_height, gear.wheel_radius
    belly = -h + 1.5 * r_w
    box = spec.geom(prefix + "hull_collision")
    if box is not None and box.type == mujoco.mjtGeom.mjGEOM_BOX:
        bottom = float(box.pos[2] - box.size[2] - np.asarray(spec.body(prefix + "hull").ipos)[2])
        if bottom > -h + r_w:
            belly = bottom
    out = {}
    for side, track in zip(SIDES, vehicle.tracks):
        pair = []
        for station, deg, sign in ((wheels[side][0], track.approach_deg, 1.0),
                                   (wheels[side][-1], track.departure_deg, -1.0)):
            x, _, z = station.rest
            if deg < 1.0:
                pair.append((six_digits(x + sign * 2.0 * r_w), z, r_w))
            else:
                pair.append((six_digits(x + sign * (belly - z) / math.tan(math.radians(deg))), six_digits(belly), r_w))
        out[side] = tuple(pair)
    return out


def nose_capsule(station: _Station, end: tuple[float, float, float], r_w: float, clearance: float):
    """(pos [m], quat, half-length [m], radius [m]) in the hull frame of the capsule along a track's
    run from the road wheel
    ``station`` to the end wheel ``end`` = (x, z, r): radius r_w, its axis on the line between the
    two centres (for an end wheel of radius r_w its surface is the track's run) and starting where
    its lowest point is ``clearance`` above flat ground. A run too flat for that (it would start
    beyond the end wheel) gets radius r_w - clearance from the road wheel's centre instead."""
    x, y, z = station.rest
    dx, dz = end[0] - x, end[1] - z
    length = math.hypot(dx, dz)
    if length < 1e-6:
        raise DeclarationError("a track end wheel (tf_track_ends) sits on a road wheel's axle")
    ux, uz = dx / length, dz / length
    start, radius = 0.0, r_w - clearance
    if uz > 0.0 and clearance / uz < length:
        start, radius = clearance / uz, r_w
    half = 0.5 * (length - start)
    centre = [x + (start + half) * ux, y, z + (start + half) * uz]
    angle = math.atan2(ux, uz)              # the capsule's z axis turned about y onto the run
    quat = inertia.saved_quaternion([math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0])
    return [six_digits(v) for v in centre], list(quat), six_digits(half), six_digits(radius)


def _recentre(hull: mujoco.MjsBody) -> None:
    """Move the hull's frame origin to its centre of mass (the vehicle's CoG): its own elements
    move back by the offset, the body forward, so nothing moves in the world."""
    offset = np.asarray(hull.ipos, float)
    if not np.any(offset):
        return
    r = np.zeros(9)
    q = np.asarray(hull.quat, float)
    mujoco.mju_quat2Mat(r, q / np.linalg.norm(q))
    hull.pos = list(np.asarray(hull.pos, float) + r.reshape(3, 3) @ offset)
    for kind in ("geoms", "sites", "bodies", "cameras", "lights", "frames"):
        for element in getattr(hull, kind):
            if getattr(element, "frame", None) is None and element.parent is hull:
                element.pos = [six_digits(v) for v in np.asarray(element.pos, float) - offset]
    hull.ipos = [0.0, 0.0, 0.0]
