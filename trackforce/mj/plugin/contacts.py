"""The 3-D hull's normal loads from MuJoCo's contacts (MODEL.md section 13), once per step.

``read_contacts(m, d, p, st)`` runs in the plugin's ``advance`` callback, which MuJoCo calls
exactly once per ``mj_step`` (``mj_advance``, after the integration, whatever the integrator;
never in ``mj_forward`` or its RK4 stages), when ``d->contact`` and ``d->efc_force`` still hold
the step's contacts and constraint forces, and ``d->xpos``/``d->xmat`` the pose they were found
at. For each road wheel and each track nose of the vehicle it sums the normal force of its
contacts, P = sum f, and keeps the force-weighted mean contact point and normal (out of the
ground), in hull coordinates so that they move with the hull during the one-step lag, and the
other geom of its strongest contact and that geom's own terrain (the numeric
``tf_ground_<geom>``, looked up when the geom changes): the state's CONTACT rows
(``layout.CR_*``), read by the next step's force stage. No contact: P = 0.

Before the first step's constraint solve (a new MjData, a reset) the rows hold nothing yet:
``seed_contacts`` fills them from the contacts MuJoCo has just found (their points and normals)
with each touching wheel's load at rest (MODEL.md section 8, the load its spring was set for), so
the first step is not one without track forces, and its row not one of ten lifted wheels.

The wheels' and noses' geoms are frictionless (condim 1): a contact's normal force is its one
constraint row. Should a ground geom's priority give a contact more dimensions, the normal force
is read as MuJoCo's ``mj_contactForce`` reads it (elliptic: the first row; pyramidal: the sum of
the pyramid's rows).
"""

from __future__ import annotations

import math

from numba import njit

from ...physics.ptr import f64_ptr, i32_ptr
from . import fields
from .fields import CONTACT, CONTACT_SIZE, DATA, MODEL, OPTION
from ...physics.layout import LOAD_REST, LOAD_TERMS, P_LOAD_ADR
from .layout import (CONTACT_ROW, CR_C, CR_GEOM, CR_LOAD, CR_N, CR_TERRAIN, PAR_CONTACT_ADR, PAR_CONTACT_NUM, PAR_HULL,
                     PAR_NOSE_GEOM, PAR_WHEEL_ADR, ST_CONTACTS, WHEEL_GEOM, WHEEL_ROW)
from .raw import int_elem, mj_freeStack, mj_markStack, mj_stackAllocNum, pointer_at, size_at, u8_ptr

fields.require("mjData", {"ncon": "int", "contact": "mjContact*", "efc_force": "mjtNum*", "xpos": "mjtNum*",
                          "xmat": "mjtNum*"})
fields.require("mjModel", {"names": "char*", "name_geomadr": "int*", "name_numericadr": "int*",
                           "nnumeric": "mjtSize", "numeric_size": "int*", "numeric_adr": "int*",
                           "numeric_data": "mjtNum*"})
fields.require("mjContact", {"pos": "mjtNum[3]", "frame": "mjtNum[9]", "dim": "int", "geom1": "int", "geom2": "int",
                             "exclude": "int", "efc_address": "int"})

_D_NCON, _D_CONTACT, _D_EFC_FORCE = DATA["ncon"], DATA["contact"], DATA["efc_force"]
_D_XPOS, _D_XMAT = DATA["xpos"], DATA["xmat"]
_C_POS, _C_FRAME, _C_DIM = CONTACT["pos"], CONTACT["frame"], CONTACT["dim"]
_C_GEOM1, _C_GEOM2, _C_EXCLUDE, _C_EFC = CONTACT["geom1"], CONTACT["geom2"], CONTACT["exclude"], CONTACT["efc_address"]
_M_CONE = MODEL["opt"] + OPTION["cone"]
_M_NAMES, _M_NAME_GEOM, _M_NAME_NUMERIC = MODEL["names"], MODEL["name_geomadr"], MODEL["name_numericadr"]
_M_NNUMERIC, _M_NUMSIZE = MODEL["nnumeric"], MODEL["numeric_size"]
_ELLIPTIC = 1                       # mjCONE_ELLIPTIC
_NOSES = 4


_TERRAIN = tuple("tf_ground_".encode())
"""A ground geom's own terrain: the custom numeric ``tf_ground_<geom name>`` (``mj.ground``)."""


@njit(cache=True)
def ground_terrain(m, geom):
    """Id of the numeric ``tf_ground_<name of geom>`` (3 values), or -1 (the vehicle's terrain)."""
    names = pointer_at(m, _M_NAMES)
    gname = u8_ptr(names + int_elem(m, _M_NAME_GEOM, geom))
    if gname[0] == 0:
        return -1
    for k in range(size_at(m, _M_NNUMERIC)):
        if int_elem(m, _M_NUMSIZE, k) != 3:
            continue
        nm = u8_ptr(names + int_elem(m, _M_NAME_NUMERIC, k))
        same = True
        for i in range(len(_TERRAIN)):
            if nm[i] != _TERRAIN[i]:
                same = False
                break
        if not same:
            continue
        i = 0
        while gname[i] != 0 and nm[len(_TERRAIN) + i] == gname[i]:
            i += 1
        if gname[i] == 0 and nm[len(_TERRAIN) + i] == 0:
            return k
    return -1


@njit(cache=True, inline="always")
def _row_of(p, nwheel, g):
    """The CONTACT row of geom ``g`` (a wheel's sphere, then a nose), or -1."""
    wheels = int(p[PAR_WHEEL_ADR])
    for k in range(nwheel):
        if int(p[wheels + WHEEL_ROW * k + WHEEL_GEOM]) == g:
            return k
    for k in range(_NOSES):
        if int(p[PAR_NOSE_GEOM + k]) == g:
            return nwheel + k
    return -1


@njit(cache=True)
def _accumulate(m, d, p, st, weights, rest):
    """Sum the wheels' and noses' contacts into the CONTACT rows: each contact's weight is its
    normal force of the last constraint solve, or (``rest``) the rest load ``weights[row]``."""
    rows = int(p[PAR_CONTACT_ADR])
    nrow = int(p[PAR_CONTACT_NUM])
    nwheel = nrow - _NOSES
    mj_markStack(d)
    strongest = f64_ptr(mj_stackAllocNum(d, nrow))        # per row: its strongest contact's weight
    known = f64_ptr(mj_stackAllocNum(d, 2 * nrow))        # the last step's (geom, terrain) per row
    for r in range(nrow):
        row = rows + CONTACT_ROW * r
        known[2 * r], known[2 * r + 1] = -1.0, -1.0       # a seed starts from rows that hold nothing yet
        if not rest:
            known[2 * r], known[2 * r + 1] = st[row + CR_GEOM], st[row + CR_TERRAIN]
        for k in range(CONTACT_ROW):
            st[row + k] = 0.0
        st[row + CR_GEOM] = -1.0
        st[row + CR_TERRAIN] = -1.0
        strongest[r] = 0.0
    elliptic = i32_ptr(m + _M_CONE)[0] == _ELLIPTIC
    efc = f64_ptr(pointer_at(d, _D_EFC_FORCE))
    base = pointer_at(d, _D_CONTACT)
    ncon = i32_ptr(d + _D_NCON)[0]
    for i in range(ncon):
        c = base + CONTACT_SIZE * i
        ints = i32_ptr(c)
        adr = ints[_C_EFC // 4]
        if ints[_C_EXCLUDE // 4] != 0 or adr < 0:
            continue
        g1, g2 = ints[_C_GEOM1 // 4], ints[_C_GEOM2 // 4]
        r, other, sign = _row_of(p, nwheel, g2), g1, 1.0        # the frame's normal points from geom1 to geom2
        if r < 0:
            r, other, sign = _row_of(p, nwheel, g1), g2, -1.0
            if r < 0:
                continue
        if rest:
            f = weights[r]
        else:
            dim = ints[_C_DIM // 4]
            f = efc[adr]
            if dim > 1 and not elliptic:
                for k in range(1, 2 * (dim - 1)):
                    f += efc[adr + k]
        if not f > 0.0:
            continue
        pos = f64_ptr(c + _C_POS)
        frame = f64_ptr(c + _C_FRAME)
        row = rows + CONTACT_ROW * r
        st[row + CR_LOAD] += f
        for k in range(3):
            st[row + CR_C + k] += f * pos[k]
            st[row + CR_N + k] += f * sign * frame[k]
        if f > strongest[r]:
            st[row + CR_GEOM] = other
            strongest[r] = f
    for r in range(nrow):                                 # each row's ground terrain, looked up once
        row = rows + CONTACT_ROW * r
        geom = st[row + CR_GEOM]
        if geom >= 0.0:
            st[row + CR_TERRAIN] = known[2 * r + 1] if geom == known[2 * r] else ground_terrain(m, int(geom))
    mj_freeStack(d)
    hull = int(p[PAR_HULL])
    o = f64_ptr(pointer_at(d, _D_XPOS) + 8 * 3 * hull)
    rm = f64_ptr(pointer_at(d, _D_XMAT) + 8 * 9 * hull)
    for r in range(nrow):
        row = rows + CONTACT_ROW * r
        load = st[row + CR_LOAD]
        if not load > 0.0:
            continue
        cx, cy, cz = st[row + CR_C] / load - o[0], st[row + CR_C + 1] / load - o[1], st[row + CR_C + 2] / load - o[2]
        nx, ny, nz = st[row + CR_N], st[row + CR_N + 1], st[row + CR_N + 2]
        norm = math.sqrt(nx * nx + ny * ny + nz * nz)
        nx, ny, nz = nx / norm, ny / norm, nz / norm
        for k in range(3):                                    # world -> hull: R^T
            st[row + CR_C + k] = rm[k] * cx + rm[3 + k] * cy + rm[6 + k] * cz
            st[row + CR_N + k] = rm[k] * nx + rm[3 + k] * ny + rm[6 + k] * nz
        if rest:
            st[row + CR_LOAD] = weights[r]                    # each touching wheel's own load, once


@njit(cache=True)
def seed_contacts(m, d, p, par, st):
    """The rows before any constraint solve (module docstring): the rest loads of section 8 (the
    kernel's load table) on the wheels that touch, at the contacts MuJoCo found."""
    nrow = int(p[PAR_CONTACT_NUM])
    mj_markStack(d)
    rest = f64_ptr(mj_stackAllocNum(d, nrow))
    table = int(par[P_LOAD_ADR])
    for r in range(nrow):
        rest[r] = par[table + LOAD_TERMS * r + LOAD_REST] if r < nrow - _NOSES else 0.0
    _accumulate(m, d, p, st, rest, True)
    mj_freeStack(d)


@njit(cache=True)
def read_contacts(m, d, p, st):
    """The wheels' and noses' loads of the step's last constraint solve into the state's CONTACT
    rows (see the module docstring). ``p``: the vehicle's tf_par block, ``st``: its state."""
    _accumulate(m, d, p, st, st, False)
    st[ST_CONTACTS] = 1.0
