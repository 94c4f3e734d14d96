"""The 3-D hull's normal loads from MuJoCo Warp's contacts (MODEL.md section 13), once per step:
``mj.plugin.contacts`` on a batch.

After each step (where the plugin's ``advance`` reads them) ``read`` launches ``accumulate`` over
MuJoCo Warp's contacts of all worlds (``d.contact.*``, ``d.nacon``; ``d.efc.force`` of the step's
constraint solve) and ``finish`` over the vehicles: for each road wheel's sphere and each track
nose the sum of its contacts' normal forces P = sum f, the force-weighted mean contact point and
normal (out of the ground), kept in hull coordinates (at the pose the contacts were found at:
``d.xpos``/``d.xmat`` before the integration), as the rows of the plugin's contact block
(``mj.plugin.layout.CR_*``; a row per wheel, then per nose). The next step's force stage reads
them (``kernels3d``): a one-step lag. No contact: P = 0.

Before the first constraint solve (a new batch, a reset) a vehicle's rows hold nothing yet
(``filled`` 0): ``seed`` (launched before each force evaluation; a no-op once filled) fills them
from the contacts MuJoCo Warp has just found with each touching wheel's load at rest (section 8,
the load its spring was set for), as ``mj.plugin.contacts.seed_contacts`` does.

A contact's normal force is its first constraint row (the wheels' and noses' geoms are
frictionless, condim 1), or, should a ground's priority give it more dimensions, as MuJoCo's
``mj_contactForce`` reads it (elliptic: the first row; pyramidal: the sum of the pyramid's rows).
The sums are atomic adds (their order, and so their last bits, may vary on a GPU). The ground's
own terrain (``tf_ground_<geom>``) is not read: the batch refuses models that have one.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..mj.plugin.layout import CONTACT_ROW, CR_C, CR_GEOM, CR_LOAD, CR_N, CR_TERRAIN
from ..physics.layout import BODY_3D, LOAD_REST, LOAD_TERMS, NOSES, P_BODY, P_LOAD_ADR
from ..physics.named import Fields
from .arrays import Rows, f64, shoes_num
from .device import wp
from .loads import MAX_WHEELS

wp.set_module_options({"enable_backward": False})

__all__ = ["ROWS_MAX", "geom_rows", "read", "seed"]

ROWS_MAX = 2 * MAX_WHEELS + NOSES
"""Contact rows a vehicle can have: a road wheel's sphere each, then the four noses."""

_acc = Fields()
ACC_LOAD = _acc.add()            # sum of the row's contacts' normal forces [N]
ACC_C = _acc.add(3)              # sum of force x contact point, world frame [N m]
ACC_N = _acc.add(3)              # sum of force x normal out of the ground, world frame [N]
ACC_ROW = _acc.size
"""A row of the accumulator ``finish`` consumes (and zeroes)."""


def geom_rows(model: mujoco.MjModel, decls) -> np.ndarray:
    """For each geom of ``model``, v * ROWS_MAX + its contact row in vehicle v (``decls``, the
    batch's vehicles: a 3-D vehicle's wheel spheres, right track first, then its noses), or -1."""
    out = np.full(model.ngeom, -1, dtype=np.int32)
    for v, d in enumerate(decls):
        if d.body3d is None:
            continue
        for k, g in enumerate(tuple(d.body3d.wheel_geom) + tuple(d.body3d.noses)):
            out[g] = v * ROWS_MAX + k
    return out


@wp.func
def _rest_load(par: Rows, r: int, row: int) -> f64:
    """Wheel ``row``'s load at rest (section 8's load table), 0 for a nose."""
    if row >= shoes_num(par, r):
        return f64(0.0)
    return par[r, int(par[r, P_LOAD_ADR]) + LOAD_TERMS * row + LOAD_REST]


@wp.kernel
def accumulate(nacon: wp.array(dtype=wp.int32), worldid: wp.array(dtype=wp.int32),
               geom: wp.array(dtype=wp.vec2i), efc_address: wp.array2d(dtype=wp.int32),
               dim: wp.array(dtype=wp.int32), pos: wp.array(dtype=wp.vec3), frame: wp.array(dtype=wp.mat33),
               efc_force: wp.array2d(dtype=wp.float32), rows_of: wp.array(dtype=wp.int32), nveh: int, par: Rows,
               filled: wp.array(dtype=wp.int32), elliptic: int, rest: int, acc: Rows):
    """Contact i into its wheel's or nose's accumulator row: weight f its normal force of the last
    constraint solve, or (``rest``, for vehicles not ``filled`` yet) the wheel's rest load."""
    i = wp.tid()
    if i >= nacon[0]:
        return
    adr = efc_address[i, 0]
    if adr < 0:
        return
    g = geom[i]
    code = int(-1)
    sign = f64(1.0)                      # the frame's normal points from geom[0] to geom[1]
    if g[1] >= 0:
        code = rows_of[g[1]]
    if code < 0:
        sign = f64(-1.0)
        if g[0] >= 0:
            code = rows_of[g[0]]
        if code < 0:
            return
    w = worldid[i]
    r = w * nveh + code // ROWS_MAX
    row = code - ROWS_MAX * (code // ROWS_MAX)
    f = f64(0.0)
    if rest != 0:
        if filled[r] != 0:
            return
        f = _rest_load(par, r, row)
    else:
        f = f64(efc_force[w, adr])
        n = dim[i]
        if n > 1 and elliptic == 0:
            for k in range(1, 2 * (n - 1)):
                f = f + f64(efc_force[w, efc_address[i, k]])
    if not f > f64(0.0):
        return
    o = ACC_ROW * row
    p = pos[i]
    fr = frame[i]
    wp.atomic_add(acc, r, o + ACC_LOAD, f)
    for k in range(3):
        wp.atomic_add(acc, r, o + ACC_C + k, f * f64(p[k]))
        wp.atomic_add(acc, r, o + ACC_N + k, f * sign * f64(fr[0, k]))


@wp.kernel
def finish(par: Rows, hull: wp.array(dtype=wp.int32), xpos: wp.array2d(dtype=wp.vec3),
           xmat: wp.array2d(dtype=wp.mat33), acc: Rows, contacts: Rows, filled: wp.array(dtype=wp.int32), rest: int):
    """Vehicle v of world w: its accumulated rows into its contact rows (CR_*: load, mean point and
    normal in the hull frame of the pose the contacts were found at); the accumulator zeroed. A
    rest seed leaves a filled vehicle's rows alone and marks none filled; a read marks it filled."""
    w, v = wp.tid()
    nveh = hull.shape[0]
    r = w * nveh + v
    if int(par[r, P_BODY]) != BODY_3D:
        return
    if rest != 0 and filled[r] != 0:
        return
    o = wp.vec3d(xpos[w, hull[v]])
    rt = wp.transpose(wp.mat33d(xmat[w, hull[v]]))          # world -> hull
    for row in range(shoes_num(par, r) + NOSES):
        a = ACC_ROW * row
        c = CONTACT_ROW * row
        load = acc[r, a + ACC_LOAD]
        for k in range(CONTACT_ROW):
            contacts[r, c + k] = f64(0.0)
        contacts[r, c + CR_GEOM] = f64(-1.0)
        contacts[r, c + CR_TERRAIN] = f64(-1.0)
        if load > f64(0.0):
            point = rt * (wp.vec3d(acc[r, a + ACC_C], acc[r, a + ACC_C + 1], acc[r, a + ACC_C + 2]) / load - o)
            normal = rt * wp.normalize(wp.vec3d(acc[r, a + ACC_N], acc[r, a + ACC_N + 1], acc[r, a + ACC_N + 2]))
            if rest != 0:
                load = _rest_load(par, r, row)       # each touching wheel's own load, once
            contacts[r, c + CR_LOAD] = load
            for k in range(3):
                contacts[r, c + CR_C + k] = point[k]
                contacts[r, c + CR_N + k] = normal[k]
        for k in range(ACC_ROW):
            acc[r, a + k] = f64(0.0)
    if rest == 0:
        filled[r] = 1


@wp.kernel
def forget(mask: wp.array(dtype=wp.bool), filled: wp.array(dtype=wp.int32), nveh: int):
    """Worlds in ``mask`` have their vehicles' contact rows seeded again (a reset)."""
    w = wp.tid()
    if mask[w]:
        for v in range(nveh):
            filled[w * nveh + v] = 0


def _launch(m, d, par, hull, rows_of, acc, contacts, filled, rest: int) -> None:
    nveh = hull.shape[0]
    c = d.contact
    elliptic = int(m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC)
    wp.launch(accumulate, dim=d.naconmax,
              inputs=[d.nacon, c.worldid, c.geom, c.efc_address, c.dim, c.pos, c.frame, d.efc.force, rows_of, nveh,
                      par, filled, elliptic, rest, acc])
    wp.launch(finish, dim=(d.nworld, nveh), inputs=[par, hull, d.xpos, d.xmat, acc, contacts, filled, rest])


def read(m, d, par, hull, rows_of, acc, contacts, filled) -> None:
    """The wheels' and noses' loads of the step just solved into ``contacts`` (the module
    docstring); ``m``: the host MjModel (its cone), ``d``: MuJoCo Warp's data."""
    _launch(m, d, par, hull, rows_of, acc, contacts, filled, 0)


def seed(m, d, par, hull, rows_of, acc, contacts, filled) -> None:
    """The rest loads at the contacts just found, for the vehicles not filled since their reset."""
    _launch(m, d, par, hull, rows_of, acc, contacts, filled, 1)
