"""Editing a vehicle's declaration in an MjSpec before it is compiled: the overrides of a
scenario's [vehicle] and [terrain] tables, and room in userdata. The declaration's format is
``declare``'s; the compiled model read back by ``declare.read_vehicle`` stays the single source
of truth (e.g. ``set_mass`` scales the hull's mass so that the subtree has the given mass).
"""

from __future__ import annotations

import mujoco
import numpy as np

from . import declare
from .declare import DeclarationError


def set_numeric(spec: mujoco.MjSpec, prefix: str, name: str, values) -> None:
    num = spec.numeric(prefix + name)
    if num is None:
        raise DeclarationError(f"missing <numeric name=\"{prefix + name}\">")
    num.data = [float(v) for v in np.atleast_1d(values)]


def get_numeric(spec: mujoco.MjSpec, prefix: str, name: str) -> list[float]:
    num = spec.numeric(prefix + name)
    if num is None:
        raise DeclarationError(f"missing <numeric name=\"{prefix + name}\">")
    return list(num.data)


def _hull(spec, prefix):
    body = spec.body(prefix + "hull")
    if body is None:
        raise DeclarationError(f"missing body {prefix + 'hull'!r}")
    return body


def set_mass(spec, prefix, mass):
    _hull(spec, prefix).mass = float(mass)


def set_yaw_inertia(spec, prefix, iz):
    """Set the hull's Iz [kg m^2]. Ixx, Iyy take no part in the planar model; they are scaled with
    Iz, so a valid inertia (A + B >= C for every ordering) stays valid, or set to Iz when the hull
    has none that is valid."""
    body = _hull(spec, prefix)
    iz = float(iz)
    a, b, c = (float(v) for v in body.inertia)
    if min(a, b, c) > 0.0 and a + b >= c and a + c >= b and b + c >= a:
        body.inertia = [a * iz / c, b * iz / c, iz]
    else:
        body.inertia = [iz, iz, iz]


def set_cog_height(spec, prefix, h):
    set_numeric(spec, prefix, "tf_cog_height", h)


def _shoe_sites(spec, prefix, side):
    out = []
    i = 1
    while (s := spec.site(f"{prefix}shoe_{side}_{i}")) is not None:
        out.append(s)
        i += 1
    return out


def set_shoe_size(spec, prefix, length=None, width=None):
    for side in ("right", "left"):
        for s in _shoe_sites(spec, prefix, side):
            size = list(s.size)
            if length is not None:
                size[0] = 0.5 * float(length)
            if width is not None:
                size[1] = 0.5 * float(width)
            s.size = size


def set_track(spec, prefix, side, y=None, wheel_x=None):
    """Move the shoes of one track: a new lateral line ``y`` and/or new wheel positions [m,
    relative to the hull's CoM]. Sites are rebuilt when the wheel count changes."""
    body = _hull(spec, prefix)
    sites = _shoe_sites(spec, prefix, side)
    ipos = _frame_origin(spec, prefix, body)
    if not sites:
        raise DeclarationError(f"missing sites {prefix}shoe_{side}_*")
    z = float(sites[0].pos[2])
    size = list(sites[0].size)
    ys = [float(s.pos[1]) for s in sites]
    xs = [float(s.pos[0] - ipos[0]) for s in sites]
    new_y = ys[0] - ipos[1] if y is None else float(y)
    new_x = xs if wheel_x is None else [float(v) for v in wheel_x]
    for s in sites:
        spec.delete(s)
    for i, x in enumerate(new_x, start=1):
        body.add_site(name=f"{prefix}shoe_{side}_{i}", pos=[x + ipos[0], new_y + ipos[1], z], size=size,
                      type=mujoco.mjtGeom.mjGEOM_BOX, group=3, rgba=[0.9, 0.6, 0.1, 1])


def _frame_origin(spec, prefix, body) -> np.ndarray:
    """Where the vehicle frame's origin (the CoG) sits in the hull body's frame: the hull's centre
    of mass (planar), or its frame origin (the 3-D hull, whose own CoM is off the vehicle's)."""
    return np.zeros(3) if spec.joint(prefix + "free") is not None else np.array(body.ipos, float)


def set_sensor(spec, prefix, xy):
    body = _hull(spec, prefix)
    ipos = _frame_origin(spec, prefix, body)
    s = spec.site(prefix + "sensor")
    pos = [xy[0] + ipos[0], xy[1] + ipos[1], 0.0]
    if s is None:
        body.add_site(name=prefix + "sensor", pos=pos, size=[0.05])
    else:
        s.pos = [pos[0], pos[1], float(s.pos[2])]


def set_angle(spec, prefix, name, side, deg):
    vals = get_numeric(spec, prefix, name)
    vals[0 if side == "right" else 1] = float(deg)
    set_numeric(spec, prefix, name, vals)


def set_terrain(spec, prefix, friction=None, shear_modulus=None, motion_resistance=None):
    vals = get_numeric(spec, prefix, "tf_terrain")
    for k, v in enumerate(declare.terrain_values(friction, shear_modulus, motion_resistance)):
        if v is not None:
            vals[k] = float(v)
    set_numeric(spec, prefix, "tf_terrain", vals)


def set_running_gear(spec: mujoco.MjSpec, prefix: str, stiffness=None, damping=None, travel=None,
                     wheel_radius=None, wheel_mass=None) -> None:
    """Override the 3-D body's ``tf_suspension`` (k_s [N/m], c_s [N s/m], travel [m]) and
    ``tf_wheel`` (r_w [m], m_w [kg]) before ``body3d.make_3d``; a value left None keeps the
    file's (or the default of MODEL.md section 13 when the file has none)."""
    from .body3d import SUSPENSION_DEFAULT, WHEEL_DEFAULT

    for name, default, given in (("tf_suspension", SUSPENSION_DEFAULT, (stiffness, damping, travel)),
                                 ("tf_wheel", WHEEL_DEFAULT, (wheel_radius, wheel_mass))):
        if all(v is None for v in given):
            continue
        num = spec.numeric(prefix + name)
        values = list(default) if num is None else [float(v) for v in num.data]
        if len(values) != len(default):
            raise DeclarationError(f"numeric {prefix + name} must hold {len(default)} values, has {len(values)}")
        values = [old if new is None else float(new) for old, new in zip(values, given)]
        if num is None:
            spec.add_numeric(name=prefix + name, data=values)
        else:
            num.data = values
