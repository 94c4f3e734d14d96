"""Every flat layout the kernels share, declared once: the parameters ``par``, the outputs and
scratch ``diag``, and the track history's state.

Every slot is declared here, in order, with its size; offsets are derived by ``Fields`` and never
typed by hand. All three are float64 arrays, so they can live wherever MuJoCo keeps float64
(a custom numeric, ``userdata``, a plugin's ``plugin_state``): integers in them (counts, ring
positions, addresses) are exact integers, far below 2**53, read with the accessors below
(``wheels_num``, ``cells_num``, ...; ``step.evaluate_p`` reads the sizes once and passes them
on to its per-shoe passes), as MuJoCo keeps integers in its float64 state. A variable
block is addressed as MuJoCo addresses its arrays: an ``*_ADR`` slot with its offset and a
``*_NUM`` slot with its count.

par (``packing.pack``)
    header         the scalar slots P_* (per-track pairs at P_X + j, j = 0 right, 1 left)
    wheels         wheel x [m] of both tracks, right first: wheels_num(par, 0) + wheels_num(par, 1)
                   values at P_WHEEL_ADR
    cells          the GEOM_* blocks of cells_num(par) values each at P_CELL_ADR
    columns        columns_num(par) rows of COL_SIZE at P_COL_ADR
    load table     shoes_num(par) rows of LOAD_TERMS at P_LOAD_ADR (``loads.load_table``)

diag (``step.evaluate``)
    header         the scalar outputs G_*
    shoes          the SHOE_* blocks of shoes_num(par) values each, at shoe_adr(par, block)
    cells          the CELL_* blocks of cells_num(par) values each, at cell_adr(par, block)
    windows        per column the NSIG signals at its window start, at window_adr(par, col)
    head           the NSIG signals now, at head_adr(par)

history state (``history``)
    header         the fixed slots S_*
    knots          per track j, knots_num(par) knots of KNOT_SIZE fields at knots_adr(par, j)
    deques         4 deques (min S_1, max S_1, min S_2, max S_2) of knots_num(par) ring
                   positions each, deque d at deque_adr(par, d)

The signal vectors (the head, the last step, a window start) hold NSIG signals (SIG_*).
"""

from __future__ import annotations

from numba import njit

from .named import Fields


# ------------------------------------------------------------------------------------------
# par: the parameters (MODEL.md symbols; SI units)
# ------------------------------------------------------------------------------------------
_par = Fields()
P_MASS = _par.add()          # m [kg]
P_IZ = _par.add()            # Iz [kg m^2]
P_H = _par.add()             # H, CoG height [m]
P_G = _par.add()             # g [m/s^2]
P_TP = _par.add()            # Tp, pretension [N]
P_MU = _par.add()            # mu [-]
P_K = _par.add()             # K, shear modulus [m]
P_FR = _par.add()            # f_r [-]
P_VEPS = _par.add()          # v_eps [m/s]
P_DT = _par.add()            # time step [s]
P_PL = _par.add()            # shoe length pl [m]
P_PW = _par.add()            # shoe width pw [m]
P_KX = _par.add()            # cells per shoe along x (an integer)
P_KY = _par.add()            # cells per shoe along y (an integer)
P_SLIP = _par.add()          # slip model (slip.SLIP_PAPER, slip.SLIP_MATERIAL)
P_NH = _par.add()            # N, time steps in the horizon T_h (an integer)
P_ITER = _par.add()          # load iterations within a step (an integer)
P_Y = _par.add(2)            # y_j of the track centre lines [m]
P_SIN_APPROACH = _par.add(2)    # sin theta_f of track j (Eqs. 40-41)
P_SIN_DEPARTURE = _par.add(2)   # sin theta_r of track j (Eqs. 42-43)
P_LEAD = _par.add(2)         # x_lead of track j [m] (section 5)
P_TRAIL = _par.add(2)        # x_trail of track j [m]
P_SENSOR = _par.add(2)       # (x, y) of the sensor point on the hull [m]
P_LG = _par.add()            # L_G of Eqs. 44-54 [m]
P_X0 = _par.add()            # ground x of the CoG at qpos = 0 [m] (set by the MuJoCo layer)
P_Y0 = _par.add()            # ground y of the CoG at qpos = 0 [m] (set by the MuJoCo layer)
P_YAW0 = _par.add()          # ground yaw of the hull at qpos = 0 [rad] (set by the MuJoCo layer)
P_RS = _par.add()            # sprocket radius r_s [m]
P_KNOT_CAP = _par.add()      # knots the history holds per track (params.history_knots; an integer)
P_KNOT_DT = _par.add()       # dt_max [s]: a knot at least this often, moving or not
P_KNOT_DS = _par.add(2)      # delta_j [m]: a knot each time track j has travelled this far
P_WHEEL_ADR = _par.add()     # offset of the wheel x block
P_WHEEL_NUM = _par.add(2)    # n_j, loaded shoes (road wheels) of track j
P_CELL_ADR = _par.add()      # offset of the cell geometry (GEOM_* blocks)
P_CELL_NUM = _par.add()      # cells of both tracks, (n_1 + n_2) kx ky
P_COL_ADR = _par.add()       # offset of the column rows (COL_*)
P_COL_NUM = _par.add()       # columns: the ky cells of a shoe that share xc
P_LOAD_ADR = _par.add()      # offset of the load table (shoes_num rows of LOAD_TERMS)
P_BODY = _par.add()          # the hull: BODY_PLANAR (section 9) or BODY_3D (MODEL.md section 13)
P_NOSE_ADR = _par.add()      # offset of the nose rows (NOSES rows of NOSE_ROW; the 3-D hull's)
P_HEADER = _par.size

BODY_PLANAR, BODY_3D = 0, 1
"""P_BODY: the planar hull of sections 8-9, or the 3-D hull on MuJoCo's contacts of section 13."""
NOSES = 4
"""Track noses of a 3-D hull: right front, right rear, left front, left rear (MODEL.md section 13)."""

_nose = Fields()
NOSE_TRACK = _nose.add()     # the nose's track j
NOSE_DIR = _nose.add(3)      # unit direction [-] (hull frame) the track's material runs along the nose at Vt_j > 0
NOSE_ROW = _nose.size

_geom = Fields()
GEOM_XC = _geom.add()        # xc [m]
GEOM_YC = _geom.add()        # yc [m]
GEOM_TRACK = _geom.add()     # the cell's track j (0.0 right, 1.0 left)
GEOM_BLOCKS = _geom.size
"""Per-cell geometry, one block of cells_num values each (structure of arrays, so that the
kernel's per-cell passes read contiguous values and vectorise), in ``params.cell_geometry``
order: cell cc is cell m = cc % ky of column cc // ky, and of shoe cc // (kx ky) (shoes
numbered over both tracks, right first)."""

_col = Fields()
COL_TRACK = _col.add()       # the column's track j
COL_X = _col.add()           # xc [m]
COL_A = _col.add()           # a = x_lead - xc [m]
COL_B = _col.add()           # b = xc - x_trail [m]
COL_SIZE = _col.size
"""A column is the ky cells of one shoe that share xc (section 5: they share their contact
window); cell columns of two overlapping shoes that happen to share xc are two columns."""

_load = Fields()
LOAD_REST = _load.add()      # the load at rest [N]
LOAD_AX = _load.add()        # per unit a_x [N s^2/m]
LOAD_AY = _load.add()        # per unit a_y [N s^2/m]
LOAD_V = _load.add(4)        # per unit vertical pull V_11, V_n1, V_12, V_n2 [-]
LOAD_TERMS = _load.size
"""Columns of a load table row (``loads.load_table``)."""


@njit(cache=True, inline="always")
def wheels_num(par, j):
    """n_j, the loaded shoes of track j."""
    return int(par[P_WHEEL_NUM + j])


@njit(cache=True, inline="always")
def shoes_num(par):
    """n_1 + n_2, the loaded shoes of both tracks."""
    return int(par[P_WHEEL_NUM]) + int(par[P_WHEEL_NUM + 1])


@njit(cache=True, inline="always")
def cells_num(par):
    """Cells of both tracks."""
    return int(par[P_CELL_NUM])


@njit(cache=True, inline="always")
def columns_num(par):
    """Cell columns of both tracks."""
    return int(par[P_COL_NUM])



_sig = Fields()
SIG_A = _sig.add()       # paper model: integral of body-frame Vx [m]; material model: ground X [m]
SIG_B = _sig.add()       # paper model: integral of body-frame Vy [m]; material model: ground Y [m]
SIG_PSI = _sig.add()     # yaw psi [rad], continuous
SIG_S1 = _sig.add(2)     # track travel S_1, S_2 = integral of Vt_j [m] (SIG_S1 + j)
NSIG = _sig.size


# ------------------------------------------------------------------------------------------
# diag: the outputs of one evaluation, then its scratch
# ------------------------------------------------------------------------------------------
_g = Fields()
G_FX = _g.add()              # world-frame wrench at the CoG: F_X [N]
G_FY = _g.add()              # F_Y [N]
G_MZ = _g.add()              # M_z [N m]
G_FXB = _g.add()             # body-frame force F_x [N]
G_FYB = _g.add()             # F_y [N]
G_F1 = _g.add()              # tractive force F_1 = sum_i Qx_i1 [N]
G_F2 = _g.add()              # F_2 [N]
G_R1 = _g.add()              # motion resistance R_1 [N]
G_R2 = _g.add()              # R_2 [N]
G_T = _g.add(4)              # tensions T_11, T_n1, T_12, T_n2 [N]
G_LIFT1 = _g.add()           # shoes of track 1 clamped at zero load
G_LIFT2 = _g.add()           # the same for track 2
G_AX = _g.add()              # body-frame acceleration the loads used [m/s^2]
G_AY = _g.add()
G_VX = _g.add()              # body-frame velocity [m/s]
G_VY = _g.add()
G_SYNC = _g.add()            # what history.sync did (SYNC_*)
G_VT1 = _g.add()             # track speeds used [m/s]
G_VT2 = _g.add()
G_STATUS = _g.add()          # step.STATUS_* of this evaluation
G_UNLOADED = _g.add()        # how long a track has carried no load [s] (Decision 2)
G_FZB = _g.add()             # the 3-D hull: body-frame force F_z [N]
G_MXB = _g.add()             # the 3-D hull: body-frame moments about the CoG M_x, M_y [N m] (M_z: G_MZ)
G_MYB = _g.add()
G_PULL = _g.add(4)           # the 3-D hull: vertical pulls t_11, t_n1, t_12, t_n2 of the tensions on the end wheels [N]
G_HEADER = _g.size

_shoe = Fields()
SHOE_LOAD = _shoe.add()      # P_ij [N] (outputs: the SCENARIO.md columns' order)
SHOE_QX = _shoe.add()        # Qx_ij [N]
SHOE_QY = _shoe.add()        # Qy_ij [N]
SHOE_MZ = _shoe.add()        # Mz_ij [N m]
SHOE_SLIP = _shoe.add()      # mean slip displacement of its cells [m]
SHOE_UX = _shoe.add()        # scratch: sum of its cells' unit forces ux [-]
SHOE_UY = _shoe.add()        # scratch: the same for uy
SHOE_UMZ = _shoe.add()       # scratch: the same for the unit moments xc uy - yc ux [m]
SHOE_BLOCKS = _shoe.size

_cell = Fields()
CELL_SLIP = _cell.add()      # slip displacement j = |(jx, jy)| [m] (outputs first)
CELL_VSX = _cell.add()       # slip velocity Vsx [m/s]
CELL_VSY = _cell.add()       # Vsy [m/s]
CELL_SHEAR = _cell.add()     # shear factor s = tau / (mu p) = 1 - exp(-j/K) [-] (Eq. 56)
CELL_JX = _cell.add()        # scratch: slip displacement vector jx [m]
CELL_JY = _cell.add()        # scratch: jy [m]
CELL_UX = _cell.add()        # scratch: unit force ux = -w Vsx (the force is mu P_cell times it)
CELL_UY = _cell.add()        # scratch: uy = -w Vsy
CELL_UMZ = _cell.add()       # scratch: unit moment xc uy - yc ux [m]
CELL_BLOCKS = _cell.size


@njit(cache=True, inline="always")
def shoe_adr(par, block):
    """Offset in diag of the SHOE_* ``block`` (shoes_num values: right track front to rear, then left)."""
    return G_HEADER + block * shoes_num(par)


@njit(cache=True, inline="always")
def cell_adr(par, block):
    """Offset in diag of the CELL_* ``block`` (cells_num values, ``params.cell_geometry`` order)."""
    return G_HEADER + SHOE_BLOCKS * shoes_num(par) + block * cells_num(par)


@njit(cache=True, inline="always")
def window_adr(par, col):
    """Offset in diag of the NSIG signals at the window start of column ``col``."""
    return cell_adr(par, CELL_BLOCKS) + NSIG * col


@njit(cache=True, inline="always")
def head_adr(par):
    """Offset in diag of the NSIG signals now (the head)."""
    return window_adr(par, columns_num(par))


_contact = Fields()
CONTACT_C = _contact.add(3)      # the shoe's contact point c_ij, hull frame [m] (3 blocks: x, y, z)
CONTACT_N = _contact.add(3)      # the contact normal n_ij, out of the ground, hull frame (3 blocks: x, y, z)
CONTACT_MU = _contact.add()      # the terrain under the shoe: mu [-]
CONTACT_INVK = _contact.add()    # 1/K [1/m]
CONTACT_FR = _contact.add()      # f_r [-]
CONTACT_RES = _contact.add()     # motion resistance R_ij of the shoe [N] (Eq. 65 per shoe)
CONTACT_F = _contact.add(3)      # the shoe's force in the contact's tangent plane, hull frame [N] (x, y, z)
CONTACT_MN = _contact.add()      # the shoe's moment about n_ij at its contact point [N m]
CONTACT_BLOCKS = _contact.size
"""The 3-D hull's per-shoe blocks (MODEL.md section 13): each shoes_num values at contact_adr."""

_nosec = Fields()
NOSEC_LOAD = _nosec.add()        # the nose contact's normal force N [N]
NOSEC_C = _nosec.add(3)          # its contact point, hull frame [m] (x, y, z)
NOSEC_N = _nosec.add(3)          # its normal out of the ground, hull frame (x, y, z)
NOSEC_MU = _nosec.add()          # mu of the ground there [-]
NOSEC_F = _nosec.add(3)          # the saturated shear force, hull frame [N] (x, y, z)
NOSEC_BLOCKS = _nosec.size
"""The 3-D hull's per-nose blocks: each NOSES values at nose_adr."""


@njit(cache=True, inline="always")
def contact_adr(par, block):
    """Offset in diag of the CONTACT_* ``block`` (shoes_num values; the 3-D hull only)."""
    return head_adr(par) + NSIG + block * shoes_num(par)


@njit(cache=True, inline="always")
def nose_adr(par, block):
    """Offset in diag of the NOSEC_* ``block`` (NOSES values; the 3-D hull only)."""
    return contact_adr(par, CONTACT_BLOCKS) + block * NOSES


def diag_size(par) -> int:
    """Length of the ``diag`` array for parameters ``par`` (the 3-D hull's blocks after the head)."""
    if int(par[P_BODY]) == BODY_3D:
        return nose_adr(par, NOSEC_BLOCKS)
    return head_adr(par) + NSIG


_knot = Fields()
K_T = _knot.add()        # time of the knot [s]
K_S = _knot.add()        # the track's travel S_j [m]
K_A = _knot.add()        # SIG_A at the knot
K_B = _knot.add()        # SIG_B at the knot
K_PSI = _knot.add()      # SIG_PSI at the knot
KNOT_SIZE = _knot.size

_st = Fields()
S_VALID = _st.add()      # 1.0 while the history holds a run; anything else: rebuild at the next call
S_COUNT = _st.add()      # steps committed since the last rebuild
S_TIME = _st.add()       # time of the head [s]
S_FRESH = _st.add()      # 1.0 until the first step after a rebuild is committed
S_HEAD = _st.add(NSIG)   # the signals now (the head: recomputed, not yet committed)
S_LAST = _st.add(NSIG)   # the signals one step before the head (the last committed step)
S_HEADV = _st.add(4)     # vx, vy, vt1, vt2 at the head [m/s]
S_PREVV = _st.add(4)     # vx, vy, vt1, vt2 at the last committed step [m/s]
S_HEADF = _st.add(2)     # F1, F2 computed at the head [N]
S_PREVF = _st.add(2)     # F1, F2 computed at the last committed step [N]
S_HEADA = _st.add(2)     # ax, ay (body frame) the loads used at the head [m/s^2]
S_HEADCS = _st.add(2)    # cos, sin of the head's yaw
S_PREVCS = _st.add(2)    # cos, sin of the last committed step's yaw (the loads' previous frame)
S_HEADU = _st.add()      # how long a track has carried no load, up to and including the head's step [s]
S_PREVU = _st.add()      # the same at the last committed step [s]
S_HEADW = _st.add()      # the 3-D hull: yaw rate omega (hull-frame z) at the head [rad/s]
S_PREVW = _st.add()      # the same at the last committed step [rad/s]
S_KNOT_LO = _st.add(2)   # per track: ring position of its oldest knot
S_KNOT_NUM = _st.add(2)  # per track: knots held
S_DEQUE_LO = _st.add(4)  # per deque: slot of its front (its oldest entry)
S_DEQUE_NUM = _st.add(4)  # per deque: entries held
S_HEADER = _st.size
DEQUES = 4               # deque d = 2 j + side: side 0 the suffix minima of S_j, side 1 the maxima


def state_doubles(knots: int) -> int:
    """Length of the state for ``knots`` knots per track (``params.history_knots``)."""
    return S_HEADER + 2 * KNOT_SIZE * knots + DEQUES * knots


@njit(cache=True, inline="always")
def knots_num(par):
    """Knots per track (the capacity of each ring and each deque)."""
    return int(par[P_KNOT_CAP])


@njit(cache=True, inline="always")
def knots_adr(par, j):
    """Offset of track j's knot ring: knot at ring position p is at knots_adr + KNOT_SIZE p."""
    return S_HEADER + j * KNOT_SIZE * int(par[P_KNOT_CAP])


@njit(cache=True, inline="always")
def deque_adr(par, d):
    """Offset of deque d's ring of knots_num slots (each a ring position of track d // 2)."""
    m = int(par[P_KNOT_CAP])
    return S_HEADER + 2 * KNOT_SIZE * m + d * m


@njit(cache=True, error_model="numpy", inline="always")
def wrap(k, c):
    """k mod c for 0 <= k < 2c: a ring position (a conditional subtraction: an integer modulo
    costs tens of cycles)."""
    return k - c if k >= c else k
