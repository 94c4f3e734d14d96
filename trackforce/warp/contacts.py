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
(``filled`` NEW or RESET): ``seed`` (launched before each force evaluation; a no-op once filled)
fills them from the contacts MuJoCo Warp has just found with each touching wheel's load at rest
(section 8, the load its spring was set for), as ``mj.plugin.contacts.seed_contacts`` does;
after a reset only inside a step (until its collision the contacts are the old pose's).

A contact's normal force is its first constraint row (the wheels' and noses' geoms are
frictionless, condim 1), or, should a ground's priority give it more dimensions, as MuJoCo's
``mj_contactForce`` reads it (elliptic: the first row; pyramidal: the sum of the pyramid's rows).
The sums are atomic adds (their order, and so their last bits, may vary on a GPU). Each row
also keeps the other geom of its strongest contact (the first such contact: ``pick``) and, if that
ground has its own terrain (``tf_ground_<geom>``, ``ground_table``), that geom as CR_TERRAIN, whose
row of the table the force stage reads (the plugin keeps the numeric's id there instead).
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..mj import ground
from ..mj.plugin.layout import CONTACT_ROW, CR_C, CR_GEOM, CR_LOAD, CR_N, CR_TERRAIN
from ..physics.layout import BODY_3D, LOAD_REST, LOAD_TERMS, NOSES, P_BODY, P_LOAD_ADR
from ..physics.named import Fields
from .arrays import Rows, f64, shoes_num
from .device import wp
from .loads import MAX_WHEELS

wp.set_module_options({"enable_backward": False})

__all__ = ["ROWS_MAX", "geom_rows", "ground_table", "read", "seed"]

ROWS_MAX = 2 * MAX_WHEELS + NOSES
"""Contact rows a vehicle can have: a road wheel's sphere each, then the four noses."""

_acc = Fields()
ACC_LOAD = _acc.add()            # sum of the row's contacts' normal forces [N]
ACC_C = _acc.add(3)              # sum of force x contact point, world frame [N m]
ACC_N = _acc.add(3)              # sum of force x normal out of the ground, world frame [N]
ACC_STRONGEST = _acc.add()       # the largest of the row's contacts' forces [N]
ACC_ROW = _acc.size
"""A row of the accumulator ``finish`` consumes (and zeroes)."""
READ, SEED, SEED_IN_STEP = 0, 1, 2
"""What a pass over the contacts is (its ``rest``): the read after a step; a seed of the rest
loads from ``outputs`` (for vehicles new in the batch only: after a reset MuJoCo Warp's contacts
are the old pose's until the next step's collision), or inside a step (also for reset ones)."""
FILLED, NEW, RESET = 1, 0, -1
"""``filled``: the rows hold a solve's loads; not yet, in a new batch; not yet, since a reset."""
NO_CONTACT = 2 ** 31 - 1
"""``first``: no contact yet (the index of a row's first strongest contact is kept by atomic min)."""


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


def ground_table(model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """The grounds' own terrains (``mj.ground.terrains``): per geom its (mu, 1/K, f_r) (zeros for
    a geom without one) and whether it has one (1, else -1)."""
    table = np.zeros((model.ngeom, 3))
    has = np.full(model.ngeom, -1, dtype=np.int32)
    for g, t in ground.terrains(model).items():
        table[g] = t.friction, 1.0 / t.shear_modulus, t.motion_resistance
        has[g] = 1
    return table, has


@wp.func
def _rest_load(par: Rows, r: int, row: int) -> f64:
    """Wheel ``row``'s load at rest (section 8's load table), 0 for a nose."""
    if row >= shoes_num(par, r):
        return f64(0.0)
    return par[r, int(par[r, P_LOAD_ADR]) + LOAD_TERMS * row + LOAD_REST]


@wp.func
def seeding(filled: wp.array(dtype=wp.int32), r: int, rest: int) -> bool:
    """Whether a seed pass ``rest`` (SEED, SEED_IN_STEP) fills row r's contact rows."""
    return filled[r] == NEW or (filled[r] == RESET and rest == SEED_IN_STEP)


@wp.func
def weight(i: int, nacon: wp.array(dtype=wp.int32), worldid: wp.array(dtype=wp.int32),
           geom: wp.array(dtype=wp.vec2i), efc_address: wp.array2d(dtype=wp.int32), dim: wp.array(dtype=wp.int32),
           efc_force: wp.array2d(dtype=wp.float32), rows_of: wp.array(dtype=wp.int32), nveh: int, par: Rows,
           filled: wp.array(dtype=wp.int32), elliptic: int, rest: int):
    """Contact i's (batch row r, contact row, sign of its normal out of the ground, weight f): f its
    normal force of the last constraint solve, or (``rest``, for vehicles not ``filled`` yet) the
    wheel's rest load; f = 0 for a contact of no wheel or nose, or not a constraint."""
    r = int(-1)
    row = int(-1)
    sign = f64(1.0)                      # the frame's normal points from geom[0] to geom[1]
    f = f64(0.0)
    if i < nacon[0] and efc_address[i, 0] >= 0:
        g = geom[i]
        code = int(-1)
        if g[1] >= 0:
            code = rows_of[g[1]]
        if code < 0:
            sign = f64(-1.0)
            if g[0] >= 0:
                code = rows_of[g[0]]
        if code >= 0:
            w = worldid[i]
            r = w * nveh + code // ROWS_MAX
            row = code - ROWS_MAX * (code // ROWS_MAX)
            if rest != READ:
                if seeding(filled, r, rest):
                    f = _rest_load(par, r, row)
            else:
                adr = efc_address[i, 0]
                f = f64(efc_force[w, adr])
                n = dim[i]
                if n > 1 and elliptic == 0:
                    for k in range(1, 2 * (n - 1)):
                        f = f + f64(efc_force[w, efc_address[i, k]])
    return r, row, sign, f


@wp.kernel
def accumulate(nacon: wp.array(dtype=wp.int32), worldid: wp.array(dtype=wp.int32),
               geom: wp.array(dtype=wp.vec2i), efc_address: wp.array2d(dtype=wp.int32),
               dim: wp.array(dtype=wp.int32), pos: wp.array(dtype=wp.vec3), frame: wp.array(dtype=wp.mat33),
               efc_force: wp.array2d(dtype=wp.float32), rows_of: wp.array(dtype=wp.int32), nveh: int, par: Rows,
               filled: wp.array(dtype=wp.int32), elliptic: int, rest: int, acc: Rows):
    """Contact i into its wheel's or nose's accumulator row (``weight``): f, f c, f n, max f."""
    i = wp.tid()
    r, row, sign, f = weight(i, nacon, worldid, geom, efc_address, dim, efc_force, rows_of, nveh, par, filled,
                             elliptic, rest)
    if not f > f64(0.0):
        return
    o = ACC_ROW * row
    p = pos[i]
    fr = frame[i]
    wp.atomic_add(acc, r, o + ACC_LOAD, f)
    wp.atomic_max(acc, r, o + ACC_STRONGEST, f)
    for k in range(3):
        wp.atomic_add(acc, r, o + ACC_C + k, f * f64(p[k]))
        wp.atomic_add(acc, r, o + ACC_N + k, f * sign * f64(fr[0, k]))


@wp.kernel
def pick(nacon: wp.array(dtype=wp.int32), worldid: wp.array(dtype=wp.int32), geom: wp.array(dtype=wp.vec2i),
         efc_address: wp.array2d(dtype=wp.int32), dim: wp.array(dtype=wp.int32),
         efc_force: wp.array2d(dtype=wp.float32), rows_of: wp.array(dtype=wp.int32), nveh: int, par: Rows,
         filled: wp.array(dtype=wp.int32), elliptic: int, rest: int, acc: Rows, first: wp.array2d(dtype=wp.int32)):
    """Each row's first strongest contact (the plugin keeps the first of the largest weight)."""
    i = wp.tid()
    r, row, sign, f = weight(i, nacon, worldid, geom, efc_address, dim, efc_force, rows_of, nveh, par, filled,
                             elliptic, rest)
    if f > f64(0.0) and f == acc[r, ACC_ROW * row + ACC_STRONGEST]:
        wp.atomic_min(first, r, row, i)


@wp.kernel
def finish(par: Rows, hull: wp.array(dtype=wp.int32), xpos: wp.array2d(dtype=wp.vec3),
           xmat: wp.array2d(dtype=wp.mat33), geom: wp.array(dtype=wp.vec2i), rows_of: wp.array(dtype=wp.int32),
           has_terrain: wp.array(dtype=wp.int32), acc: Rows, first: wp.array2d(dtype=wp.int32), contacts: Rows,
           filled: wp.array(dtype=wp.int32), rest: int):
    """Vehicle v of world w: its accumulated rows into its contact rows (CR_*: load, mean point and
    normal in the hull frame of the pose the contacts were found at, the other geom of the first
    strongest contact and, if it has its own terrain, that geom again as CR_TERRAIN); the
    accumulator zeroed. A rest seed leaves a filled vehicle's rows alone and marks none filled; a
    read marks it filled."""
    w, v = wp.tid()
    nveh = hull.shape[0]
    r = w * nveh + v
    if int(par[r, P_BODY]) != BODY_3D:
        return
    if rest != READ and not seeding(filled, r, rest):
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
            if rest != READ:
                load = _rest_load(par, r, row)       # each touching wheel's own load, once
            contacts[r, c + CR_LOAD] = load
            for k in range(3):
                contacts[r, c + CR_C + k] = point[k]
                contacts[r, c + CR_N + k] = normal[k]
            g = wp.vec2i(-1, -1)
            if first[r, row] != NO_CONTACT:
                g = geom[first[r, row]]
            other = g[0]
            if other >= 0 and rows_of[other] == v * ROWS_MAX + row:
                other = g[1]
            contacts[r, c + CR_GEOM] = f64(other)
            if other >= 0 and has_terrain[other] > 0:
                contacts[r, c + CR_TERRAIN] = f64(other)
        for k in range(ACC_ROW):
            acc[r, a + k] = f64(0.0)
        first[r, row] = NO_CONTACT
    if rest == READ:
        filled[r] = FILLED


@wp.kernel
def forget(mask: wp.array(dtype=wp.bool), filled: wp.array(dtype=wp.int32), contacts: Rows, nveh: int):
    """Worlds in ``mask`` (a reset) have their vehicles' contact rows cleared, to be seeded again at
    the next step (as ``mj_resetData`` leaves the plugin no contacts to seed from before it)."""
    w = wp.tid()
    if mask[w]:
        for v in range(nveh):
            r = w * nveh + v
            filled[r] = RESET
            for k in range(contacts.shape[1]):
                contacts[r, k] = f64(0.0)


class Arrays:
    """A batch's contact arrays: ``par`` (the vehicles' parameters), ``hull`` (each vehicle's hull
    body), ``rows_of`` (``geom_rows``), ``has_terrain`` (``ground_table``), the accumulator, the
    first strongest contacts, the contact rows and ``filled`` (per batch row)."""

    def __init__(self, model: mujoco.MjModel, decls, nworld: int, par):
        rows = nworld * len(decls)
        self.par = par
        self.hull = wp.array([d.hull for d in decls], dtype=wp.int32)
        self.rows_of = wp.array(geom_rows(model, decls), dtype=wp.int32)
        table, has = ground_table(model)
        self.terrain = wp.array(table, dtype=wp.float64)
        self.has_terrain = wp.array(has, dtype=wp.int32)
        self.acc = wp.zeros((rows, ROWS_MAX * ACC_ROW), dtype=wp.float64)
        self.first = wp.full((rows, ROWS_MAX), NO_CONTACT, dtype=wp.int32)
        self.contacts = wp.zeros((rows, ROWS_MAX * CONTACT_ROW), dtype=wp.float64)
        self.filled = wp.zeros(rows, dtype=wp.int32)
        self.elliptic = int(model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC)
        self.bytes_per_vehicle = ROWS_MAX * (8 * (ACC_ROW + CONTACT_ROW) + 4) + 4
        """[bytes] the accumulator, first contacts, contact rows and ``filled`` of one vehicle."""


def _launch(d, a: Arrays, rest: int) -> None:
    nveh = a.hull.shape[0]
    c = d.contact
    weights = [d.nacon, c.worldid, c.geom, c.efc_address, c.dim]
    common = [d.efc.force, a.rows_of, nveh, a.par, a.filled, a.elliptic, rest, a.acc]
    wp.launch(accumulate, dim=d.naconmax, inputs=weights + [c.pos, c.frame] + common)
    wp.launch(pick, dim=d.naconmax, inputs=weights + common + [a.first])
    wp.launch(finish, dim=(d.nworld, nveh), inputs=[a.par, a.hull, d.xpos, d.xmat, c.geom, a.rows_of, a.has_terrain,
                                                    a.acc, a.first, a.contacts, a.filled, rest])


def read(d, arrays: Arrays) -> None:
    """The wheels' and noses' loads of the step just solved into the contact rows (the module
    docstring); ``d``: MuJoCo Warp's data."""
    _launch(d, arrays, READ)


def seed(d, arrays: Arrays, in_step: bool) -> None:
    """The rest loads at the contacts just found, for the vehicles not filled yet (``in_step``: an
    evaluation inside a step, after its collision; else ``outputs``', for new vehicles only)."""
    _launch(d, arrays, SEED_IN_STEP if in_step else SEED)


def forget_worlds(mask, arrays: Arrays) -> None:
    """``forget`` the worlds of ``mask``."""
    wp.launch(forget, dim=mask.shape[0], inputs=[mask, arrays.filled, arrays.contacts, arrays.hull.shape[0]])
