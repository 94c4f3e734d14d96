"""The planar hull out of its depth: a contact of its hull with a slope or a step (issue 24, item 6).

The planar model (MODEL.md sections 8-9) assumes flat, level ground: its hull moves in the plane
on its three joints, and nothing of the ground but the track-terrain forces reaches it. In a
MuJoCo scene with a ramp or a step, its hull box meets the ground that rises in front of it and
stops there as at a wall (a 10 deg ramp stopped the paper vehicle at x = 7.90 m with its tracks
spinning at 57 kN). ``uneven_contact`` finds such a contact among MuJoCo's contacts of the step,
between a geom of the hull's subtree and a geom outside it:

- a slope: its contact normal is closer to vertical than ``UNEVEN_NORMAL_DEG`` (the ground
  rises under the hull's edge);
- a step: the normal is not, but the other geom's top (the highest point of its bounding box,
  ``geom_aabb``, in the world: a box face against the hull's front gives horizontal normals
  whatever its height) lies below the hull's CoG height above the ground plane (z of the CoG
  minus H): an obstacle low enough that a tracked vehicle meets it with its tracks, not with a
  wall of its hull. A wall, or a crate, that reaches above the CoG is something a planar hull may
  meet or push, and is not reported. (The geom's top, not its highest contact with the hull: a
  1.5 m crate shoved by the hull's lower edge touches it only below the CoG.)

The force stage then reports ``Status.UNEVEN`` (forces still applied, as the planar model
computes them) and MuJoCo's log says once that the planar model assumes flat ground and points
to ``body="3d"`` (MODEL.md section 13), which climbs what its noses reach and stops at the rest.

The contacts are those of the step being evaluated (``mj_collision`` runs before either force
stage), so the check costs one pass over ``d->ncon`` contacts (two for the hull's own): nothing
on a flat scene, where the hull touches nothing.
"""

from __future__ import annotations

import math

from numba import njit

from ...physics.ptr import f64_ptr, i32_ptr
from . import fields
from .fields import CONTACT, CONTACT_SIZE, DATA, MODEL
from .raw import int_elem, pointer_at

fields.require("mjData", {"ncon": "int", "contact": "mjContact*", "geom_xpos": "mjtNum*", "geom_xmat": "mjtNum*"})
fields.require("mjModel", {"geom_bodyid": "int*", "body_parentid": "int*", "geom_aabb": "mjtNum*"})
fields.require("mjContact", {"frame": "mjtNum[9]", "geom1": "int", "geom2": "int",
                             "exclude": "int"})

_D_NCON, _D_CONTACT = DATA["ncon"], DATA["contact"]
_M_GEOM_BODY, _M_PARENT, _M_AABB = MODEL["geom_bodyid"], MODEL["body_parentid"], MODEL["geom_aabb"]
_D_GEOM_XPOS, _D_GEOM_XMAT = DATA["geom_xpos"], DATA["geom_xmat"]
_C_FRAME = CONTACT["frame"]
_C_GEOM1, _C_GEOM2, _C_EXCLUDE = CONTACT["geom1"], CONTACT["geom2"], CONTACT["exclude"]

UNEVEN_NORMAL_DEG = 45.0
"""deg: a hull contact whose normal is closer to vertical than this is ground the hull would have
to climb (a slope, a step's edge), not a wall."""
_COS_UNEVEN = math.cos(math.radians(UNEVEN_NORMAL_DEG))


@njit(cache=True, inline="always")
def in_subtree(m, body, root):
    """Whether ``body`` is ``root`` or one of its descendants."""
    while body > 0 and body != root:
        body = int_elem(m, _M_PARENT, body)
    return body == root


@njit(cache=True, inline="always")
def _hull_contact(m, c, hull):
    """(the other geom, or -1 if contact ``c`` is not between the hull's subtree and another geom)."""
    ints = i32_ptr(c)
    if ints[_C_EXCLUDE // 4] != 0:
        return -1                                 # in the margin's gap: the solver ignores it
    g1, g2 = ints[_C_GEOM1 // 4], ints[_C_GEOM2 // 4]
    ours1 = in_subtree(m, int_elem(m, _M_GEOM_BODY, g1), hull)
    ours2 = in_subtree(m, int_elem(m, _M_GEOM_BODY, g2), hull)
    if ours1 == ours2:
        return -1                                 # not the hull's, or the hull with itself
    return g2 if ours1 else g1


@njit(cache=True, inline="always")
def geom_top(m, d, g):
    """The height [m] of the highest point of geom g's bounding box (``geom_aabb``: centre and
    half-sizes in the geom's frame) at its pose of the step (``geom_xpos``, ``geom_xmat``)."""
    aabb = f64_ptr(pointer_at(m, _M_AABB))
    rot = f64_ptr(pointer_at(d, _D_GEOM_XMAT))
    top = f64_ptr(pointer_at(d, _D_GEOM_XPOS))[3 * g + 2]
    for k in range(3):
        r = rot[9 * g + 6 + k]                     # row z of the geom's rotation
        top += r * aabb[6 * g + k] + abs(r) * aabb[6 * g + 3 + k]
    return top


@njit(cache=True)
def uneven_contact(m, d, hull, ground_z, cog_height):
    """The geom (outside the hull's subtree) of the first active contact of the step between the
    subtree of body ``hull`` and a slope or a step (the module docstring), or -1. ``ground_z``
    [m]: the ground plane's height under the planar hull; ``cog_height`` [m]: H."""
    ncon = i32_ptr(d + _D_NCON)[0]
    base = pointer_at(d, _D_CONTACT)
    for i in range(ncon):
        c = base + CONTACT_SIZE * i
        other = _hull_contact(m, c, hull)
        if other < 0:
            continue
        if abs(f64_ptr(c + _C_FRAME)[2]) > _COS_UNEVEN:    # the frame's first row is the normal
            return other
        if geom_top(m, d, other) - ground_z < cog_height:
            return other
    return -1
