"""Parameters of the track-terrain model as frozen dataclasses, and their flat float64 layout.

Units are SI throughout: m, s, kg, N, rad (angles given in degrees say so in their name).
Frames (MODEL.md section 1): vehicle frame x forward, y left, z up, origin at the CoG. Track 1
is the RIGHT track (y < 0), track 2 the LEFT track (y > 0).

Each dataclass validates itself on construction and raises ``ValueError`` naming the field, so
a bad value is caught where it enters (a scenario, an MJCF file, a user's script), never inside a
kernel. ``pack`` turns them into the one flat float64 array the kernels read; the slot names
below (``P_*``) are module constants, which numba folds into the compiled code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

SLIP_MODELS = ("paper", "material")
"""Slip-displacement models of MODEL.md section 5."""

RIGHT, LEFT = 0, 1
TRACK_NAMES = ("right", "left")


def _finite(owner: str, name: str, value: float) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{owner}.{name} must be a number, got {value!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{owner}.{name} must be finite, got {value!r}")
    return value


def _positive(owner: str, name: str, value: float) -> float:
    value = _finite(owner, name, value)
    if value <= 0.0:
        raise ValueError(f"{owner}.{name} must be > 0, got {value:g}")
    return value


def _non_negative(owner: str, name: str, value: float) -> float:
    value = _finite(owner, name, value)
    if value < 0.0:
        raise ValueError(f"{owner}.{name} must be >= 0, got {value:g}")
    return value


@dataclass(frozen=True)
class Track:
    """One track: its line and the shoes under its road wheels.

    Attributes:
      y: lateral position of the track centre line from the CoG [m]; right track < 0 < left.
      wheel_x: x of each loaded shoe centre (one per road wheel) from the CoG [m], front to rear.
      approach_deg: approach angle theta_f of the track at the front wheel [deg] (Eqs. 40-41).
      departure_deg: departure angle theta_r of the track at the rear wheel [deg] (Eqs. 42-43).
    """

    y: float
    wheel_x: tuple[float, ...]
    approach_deg: float = 0.0
    departure_deg: float = 0.0
    name: str = field(default="track", compare=False)

    def __post_init__(self):
        owner = f"Track({self.name})"
        object.__setattr__(self, "y", _finite(owner, "y", self.y))
        xs = tuple(_finite(owner, "wheel_x", x) for x in self.wheel_x)
        if len(xs) < 2:
            raise ValueError(f"{owner}.wheel_x needs at least two wheels, got {len(xs)}")
        for a, b in zip(xs, xs[1:]):
            if not a > b:
                raise ValueError(f"{owner}.wheel_x must run front to rear (strictly decreasing), got {list(xs)}")
        object.__setattr__(self, "wheel_x", xs)
        for name in ("approach_deg", "departure_deg"):
            v = _finite(owner, name, getattr(self, name))
            if not 0.0 <= v < 90.0:
                raise ValueError(f"{owner}.{name} must be in [0, 90) degrees, got {v:g}")
            object.__setattr__(self, name, v)

    @property
    def n(self) -> int:
        """Number of loaded shoes (road wheels)."""
        return len(self.wheel_x)


@dataclass(frozen=True)
class Vehicle:
    """The vehicle: mass properties, track geometry and shoes (MODEL.md sections 1, 3, 8).

    Attributes:
      mass: m, mass of the hull's whole subtree [kg].
      yaw_inertia: Iz about the CoG [kg m^2].
      cog_height: H, CoG height above the ground [m].
      pretension: Tp, static track tension [N].
      shoe_length: pl, shoe length along x [m].
      shoe_width: pw, shoe width along y [m].
      cells: (kx, ky), cells per shoe along x and y.
      right, left: the two tracks (track 1 and track 2).
      gravity: g [m/s^2].
      sensor: (x, y) of the reported sensor point on the hull [m].
      sprocket_radius: r_s [m], turns sprocket speeds into track speeds.
    """

    mass: float
    yaw_inertia: float
    cog_height: float
    pretension: float
    shoe_length: float
    shoe_width: float
    cells: tuple[int, int]
    right: Track
    left: Track
    gravity: float = 9.81
    sensor: tuple[float, float] = (0.0, 0.0)
    sprocket_radius: float = 0.25

    def __post_init__(self):
        o = "Vehicle"
        for name in ("mass", "yaw_inertia", "cog_height", "shoe_length", "shoe_width", "gravity",
                     "sprocket_radius"):
            object.__setattr__(self, name, _positive(o, name, getattr(self, name)))
        object.__setattr__(self, "pretension", _non_negative(o, "pretension", self.pretension))
        cells = tuple(self.cells)
        if len(cells) != 2 or any(isinstance(c, bool) or int(c) != c or int(c) < 1 for c in cells):
            raise ValueError(f"{o}.cells must be two integers >= 1 (kx, ky), got {list(self.cells)}")
        object.__setattr__(self, "cells", (int(cells[0]), int(cells[1])))
        sensor = tuple(_finite(o, "sensor", v) for v in self.sensor)
        if len(sensor) != 2:
            raise ValueError(f"{o}.sensor must be (x, y), got {list(self.sensor)}")
        object.__setattr__(self, "sensor", sensor)
        if not self.right.y < 0.0 < self.left.y:
            raise ValueError(f"{o}: the right track must be at y < 0 and the left at y > 0, "
                             f"got right.y = {self.right.y:g}, left.y = {self.left.y:g}")

    @property
    def tracks(self) -> tuple[Track, Track]:
        return (self.right, self.left)

    @property
    def tread(self) -> float:
        """B = L1 + L2 [m]."""
        return self.left.y - self.right.y

    def contact_span(self, j: int) -> tuple[float, float]:
        """(x_lead, x_trail) of track j [m]: leading edge of shoe 1, trailing edge of shoe n (section 5)."""
        xs = self.tracks[j].wheel_x
        return xs[0] + 0.5 * self.shoe_length, xs[-1] - 0.5 * self.shoe_length

    def replace(self, **changes) -> "Vehicle":
        return replace(self, **changes)


@dataclass(frozen=True)
class Terrain:
    """Firm ground (MODEL.md sections 6-7).

    Attributes:
      friction: mu, the shear-stress ceiling over the normal pressure [-].
      shear_modulus: K, shear deformation modulus [m].
      motion_resistance: f_r, rolling-resistance coefficient [-].
    """

    friction: float = 0.9
    shear_modulus: float = 0.075
    motion_resistance: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "friction", _non_negative("Terrain", "friction", self.friction))
        object.__setattr__(self, "shear_modulus", _positive("Terrain", "shear_modulus", self.shear_modulus))
        object.__setattr__(self, "motion_resistance",
                           _non_negative("Terrain", "motion_resistance", self.motion_resistance))


@dataclass(frozen=True)
class Options:
    """Model options (MODEL.md sections 5, 6, 8).

    Attributes:
      slip: "paper" (Eqs. 13-14 as printed) or "material" (Wong-Chiang, transient).
      slip_speed_eps: v_eps [m/s] regularising the slip direction; None: the default
        max(0.01, 1.5 v_min) for the time step (see ``default_slip_speed_eps``).
      history: T_h, the longest contact window [s].
      load_iterations: extra load/force passes within a step (0: previous step's accelerations).
    """

    slip: str = "paper"
    slip_speed_eps: float | None = None
    history: float = 30.0
    load_iterations: int = 0

    def __post_init__(self):
        if self.slip not in SLIP_MODELS:
            raise ValueError(f"Options.slip must be one of {', '.join(SLIP_MODELS)}, got {self.slip!r}")
        if self.slip_speed_eps is not None:
            object.__setattr__(self, "slip_speed_eps",
                               _non_negative("Options", "slip_speed_eps", self.slip_speed_eps))
        object.__setattr__(self, "history", _positive("Options", "history", self.history))
        li = self.load_iterations
        if isinstance(li, bool) or int(li) != li or int(li) < 0:
            raise ValueError(f"Options.load_iterations must be an integer >= 0, got {li!r}")
        object.__setattr__(self, "load_iterations", int(li))


def cell_geometry(vehicle: Vehicle):
    """Cell centres of every loaded shoe in the vehicle frame (Fig. 2b, MODEL.md section 3).

    Returns (track, shoe, xc, yc): arrays of length ncell = (n1 + n2)·kx·ky, ordered by track,
    then shoe front to rear, then k (along x, rear to front as k grows), then m (along y).
    """
    kx, ky = vehicle.cells
    pl, pw = vehicle.shoe_length, vehicle.shoe_width
    xp = -pl / 2 + (np.arange(kx) + 0.5) * pl / kx
    yp = -pw / 2 + (np.arange(ky) + 0.5) * pw / ky
    track, shoe, xc, yc = [], [], [], []
    for j, tr in enumerate(vehicle.tracks):
        for i, xw in enumerate(tr.wheel_x):
            for k in range(kx):
                for m in range(ky):
                    track.append(j)
                    shoe.append(i)
                    xc.append(xw + xp[k])
                    yc.append(tr.y + yp[m])
    return (np.array(track, np.int64), np.array(shoe, np.int64), np.array(xc), np.array(yc))


def shear_damping(vehicle: Vehicle, terrain: Terrain, sprocket_inertia: float | None = None):
    """Mass matrix M and near-zero-slip damping C1 of the planar vehicle (``stability_speed``).

    Generalised velocities qdot = (vx, vy, omega) [m/s, m/s, rad/s], and with a drivetrain also
    (vt_1, vt_2) [m/s]. M = diag(m, m, Iz[, I_s/r_s^2, I_s/r_s^2]) [kg, kg m^2]. At zero slip
    each cell's regularised force (section 6) is the damper -(mu P_c / v_eps) Vs_c with
    Vs_c = J_c qdot (section 4: rows (1, 0, -yc, -[j=1], -[j=2]) and (0, 1, xc, 0, 0)), and the
    motion resistance (section 7) the damper -(f_r P_j / v_eps)(vx - y_j omega); the track's
    reaction -F_j acts on vt_j through the sprocket (section 9a). Both are symmetric:
    C1 = sum_c mu P_c J_c^T J_c + sum_j f_r P_j a_j^T a_j, so the damping is C1 / v_eps [N s/m].
    P_c are the static cell loads.
    """
    from .loads import static_cell_loads  # local: loads imports this module

    track, _, xc, yc = cell_geometry(vehicle)
    pc = static_cell_loads(vehicle)
    driven = sprocket_inertia is not None
    n = 5 if driven else 3
    m = np.diag([vehicle.mass, vehicle.mass, vehicle.yaw_inertia] +
                ([sprocket_inertia / vehicle.sprocket_radius**2] * 2 if driven else []))
    c1 = np.zeros((n, n))
    for j, tr in enumerate(vehicle.tracks):
        on = track == j
        jx = np.zeros((int(on.sum()), n))          # d Vsx_c / d qdot
        jx[:, 0], jx[:, 2] = 1.0, -yc[on]
        jy = np.zeros_like(jx)                     # d Vsy_c / d qdot
        jy[:, 1], jy[:, 2] = 1.0, xc[on]
        a = np.zeros(n)                            # d (vx - y_j omega) / d qdot
        a[0], a[2] = 1.0, -tr.y
        if driven:
            jx[:, 3 + j] = -1.0
        w = terrain.friction * pc[on]
        c1 += jx.T @ (w[:, None] * jx) + jy.T @ (w[:, None] * jy)
        c1 += terrain.motion_resistance * float(pc[on].sum()) * np.outer(a, a)
    return m, c1


def stability_speed(vehicle: Vehicle, terrain: Terrain, dt: float, sprocket_inertia: float | None = None,
                    servo_gain: float = 0.0, servo_implicit: bool = False) -> float:
    """v_min [m/s]: the smallest v_eps an explicit step of dt keeps stable near zero slip
    (``math.inf`` when no v_eps can: the servo alone is unstable, ``servo_stable``).

    MODEL.md section 6 bounds translation and yaw separately; this is the bound of the coupled
    system, which goes beyond it. Near zero slip the track forces are the damper C1 / v_eps
    (``shear_damping``); a velocity servo (``set_drivetrain``: joint torque
    (servo_gain / r_s)(ctrl - r_s omega_s)) adds the damper K = servo_gain / r_s^2 [N s/m] on
    each vt_j, whose "mass" is I_s / r_s^2. MuJoCo applies xfrc_applied and qfrc_applied
    explicitly, so one step maps qdot to (1 - dt M^-1 (K + C1/v_eps)) qdot (Euler; RK4's real
    stability interval is longer, so the bound is safe for it): stable iff
    lambda_max(M^-1 (K + C1/v_eps)) dt < 2, i.e. iff D - C1/v_eps is positive definite with
    D = (2/dt) M - K. With the implicit integrators the servo's velocity derivative is implicit,
    the step is (M + dt K)^-1 (M - dt C1/v_eps), and D = (2/dt) M + K. So D must be positive
    definite (for the explicit servo: servo_gain dt / I_s < 2), and then
    v_min = lambda_max(D^-1/2 C1 D^-1/2), the largest generalised eigenvalue of (C1, D):
    lambda_max falls monotonically as v_eps grows. Without a drivetrain (or for a torque
    drivetrain, K = 0) this reduces to (dt/2) lambda_max(M^-1 C1), which is MODEL.md's
    (mu dt/2) max(g, sum P_c r_c^2 / Iz) when the translation and yaw modes do not couple.
    """
    dt = _positive("timestep", "dt", dt)
    m, c1 = shear_damping(vehicle, terrain, sprocket_inertia)
    d = (2.0 / dt) * m
    if sprocket_inertia is not None:
        k = servo_gain / vehicle.sprocket_radius**2
        d[3, 3] += k if servo_implicit else -k
        d[4, 4] += k if servo_implicit else -k
    if not servo_stable(sprocket_inertia, servo_gain, dt, servo_implicit):
        return math.inf
    s = 1.0 / np.sqrt(np.diag(d))                 # D is diagonal: D^-1/2 C1 D^-1/2 is symmetric
    return float(np.linalg.eigvalsh(s[:, None] * c1 * s[None, :])[-1])


def servo_stable(sprocket_inertia: float | None, servo_gain: float, dt: float, servo_implicit: bool = False) -> bool:
    """Whether the sprocket with its velocity servo alone is stable under MuJoCo's step:
    servo_gain dt / I_s < 2 when the servo is explicit (Euler, RK4), always when implicit."""
    return sprocket_inertia is None or servo_implicit or servo_gain * dt / sprocket_inertia < 2.0


V_MIN_LIMIT = 0.5
"""[m/s] the largest v_min a default v_eps follows. Beyond it the regularised shear force
(section 6) would be smeared over slip speeds that manoeuvres reach (a pivot turn slips at about
1 m/s), so ``check_stability`` asks for a smaller time step instead."""


def check_stability(vehicle: Vehicle, terrain: Terrain, dt: float, sprocket_inertia: float | None = None,
                    servo_gain: float = 0.0, servo_implicit: bool = False, user_eps: bool = False) -> float:
    """v_min of ``stability_speed``, or ValueError naming the setting to change: when the servo
    alone is unstable (no v_eps helps), or, for a default v_eps (``user_eps`` False), when v_min
    exceeds ``V_MIN_LIMIT``."""
    if not servo_stable(sprocket_inertia, servo_gain, dt, servo_implicit):
        raise ValueError(f"the servo drivetrain is unstable at time step {dt:g} s: servo_gain*dt/sprocket_inertia = "
                         f"{servo_gain:g}*{dt:g}/{sprocket_inertia:g} = {servo_gain * dt / sprocket_inertia:.3g} >= 2 "
                         f"(MuJoCo's Euler and RK4 steps apply the servo explicitly); use a smaller timestep, a "
                         f"larger sprocket_inertia or a smaller servo_gain (or the implicitfast integrator)")
    vmin = stability_speed(vehicle, terrain, dt, sprocket_inertia, servo_gain, servo_implicit)
    if not user_eps and vmin > V_MIN_LIMIT:
        knobs = "a smaller timestep"
        if sprocket_inertia is not None:
            knobs += ", a larger sprocket_inertia" + (" or a smaller servo_gain" if servo_gain > 0 else "")
        raise ValueError(f"at time step {dt:g} s the track forces need slip_speed_eps >= {vmin:.3g} m/s to stay stable, "
                         f"beyond the {V_MIN_LIMIT:g} m/s a slip model can smear and still be friction; use {knobs}")
    return vmin


def default_slip_speed_eps(vehicle: Vehicle, terrain: Terrain, dt: float, sprocket_inertia: float | None = None,
                           servo_gain: float = 0.0, servo_implicit: bool = False) -> float:
    """The default v_eps = max(0.01 m/s, 1.5 v_min) for time step dt (MODEL.md section 6;
    v_min of ``stability_speed``)."""
    return max(0.01, 1.5 * stability_speed(vehicle, terrain, dt, sprocket_inertia, servo_gain, servo_implicit))


# --------------------------------------------------------------------------------------------
# Flat layout. The kernels read one float64 array ``par``: fixed scalar slots, then per-track
# wheel x positions, then per-cell geometry. Offsets of the variable parts sit in the header.
# --------------------------------------------------------------------------------------------
P_MASS, P_IZ, P_H, P_G, P_TP, P_MU, P_K, P_FR, P_VEPS, P_DT = range(10)
P_PL, P_PW, P_KX, P_KY, P_N1, P_N2, P_SLIP, P_NH, P_ITER, P_NCELL = range(10, 20)
P_Y1, P_Y2, P_SINF1, P_SINF2, P_SINR1, P_SINR2 = range(20, 26)
P_LEAD1, P_LEAD2, P_TRAIL1, P_TRAIL2 = range(26, 30)
P_OFF_WX, P_OFF_CELL, P_NCOL, P_OFF_COL, P_SX, P_SY, P_LG = range(30, 37)
P_X0, P_Y0 = 37, 38   # ground position of the CoG at qpos = 0 (set by the MuJoCo layer) [m]
P_YAW0 = 39           # ground yaw of the hull at qpos = 0 (set by the MuJoCo layer) [rad]
P_RS = 40             # sprocket radius r_s [m]
P_OFF_LOAD = 41       # offset of the load table (loads.load_table: n1 + n2 rows of LOAD_TERMS)
LOAD_TERMS = 7
"""Columns of the load table: 1, a_x, a_y, and the vertical tension pulls V_11, V_n1, V_12, V_n2."""
P_KNOT_CAP = 42       # knots the history holds per track (history_knots)
P_KNOT_DT = 43        # dt_max [s]: a knot at least this often, moving or not
P_KNOT_DS1, P_KNOT_DS2 = 44, 45   # delta_j [m]: a knot each time track j has travelled this far
P_HEADER = 46
CELL_X, CELL_Y, CELL_TRACK = range(3)
CELL_BLOCKS = 3
"""Per-cell geometry, one block of ncell values each (structure of arrays, so that the kernel's
per-cell passes read contiguous values and vectorise): xc, yc [m] and the track (0.0 right, 1.0
left), in ``cell_geometry`` order: cell cc is cell m = cc % ky of column cc // ky, and of shoe
cc // (kx ky) (shoes numbered over both tracks, right first)."""
COL_TRACK, COL_X, COL_A, COL_B = range(4)
COL_STRIDE = 4
"""Per-column block: track, xc, a = x_lead - xc, b = xc - x_trail [m]. A column is the ky cells
of one shoe that share xc (section 5: they share their contact window); cell columns of two
overlapping shoes that happen to share xc are two columns with the same window."""


HISTORY_SPAN_KNOTS = 300
"""Knots per contact span: the history stores a knot each time track j has travelled
delta_j = (x_lead - x_trail)/300 since its last knot (1.03 cm for Table 1; MODEL.md section 5,
Decision 5). The trade-off of this choice is measured by tools/history_tradeoff.py."""
HISTORY_TIME_KNOTS = 120
"""Knots per horizon at standstill: a knot also when dt_max = N·dt/120 has passed since the
last one (0.25 s at T_h = 30 s), for the T_h cap and slow creep."""
HISTORY_SPARE = 0.5
"""Room for back-and-forth travel, as a share of the span's knots (see ``history_knots``)."""


def history_samples(history: float, dt: float) -> int:
    """Time steps in the horizon, N = floor(T_h/dt): the window is never longer than N·dt <= T_h
    (MODEL.md section 5, Decision 4; a T_h within 1e-9 of a multiple of dt counts as one)."""
    return max(2, int(math.floor(history / dt + 1e-9)))


def history_knots(history: float, dt: float) -> int:
    """Knots the history holds per track: a contact span's worth (HISTORY_SPAN_KNOTS, plus the
    knot beyond each end and HISTORY_SPARE for travel back and forth), the sparse ones in time
    over the horizon (HISTORY_TIME_KNOTS), and never more than the N + 2 that N steps can make.
    It depends on neither the vehicle nor (beyond that last bound) the time step."""
    per_span = HISTORY_SPAN_KNOTS + math.ceil(HISTORY_SPARE * HISTORY_SPAN_KNOTS) + 4
    return min(history_samples(history, dt) + 2, per_span + HISTORY_TIME_KNOTS + 2)


def pack(vehicle: Vehicle, terrain: Terrain, options: Options, dt: float, lever_origin: float = 0.0,
         sprocket_inertia: float | None = None) -> np.ndarray:
    """Flat float64 parameter array for the kernels (layout: the ``P_*`` slots above).

    ``lever_origin`` is L_G of Eqs. 44-54 [m]; the loads do not depend on it (a test checks).
    """
    dt = _positive("timestep", "dt", dt)
    kx, ky = vehicle.cells
    n1, n2 = vehicle.right.n, vehicle.left.n
    track, _, xc, yc = cell_geometry(vehicle)
    ncell = len(xc)
    # Columns: the ky cells of a shoe that share xc share their contact window (section 5).
    cols = [(int(track[c]), float(xc[c])) for c in range(0, ncell, ky)]
    eps = options.slip_speed_eps
    if eps is None:
        eps = default_slip_speed_eps(vehicle, terrain, dt, sprocket_inertia)

    off_wx = P_HEADER
    off_cell = off_wx + n1 + n2
    off_col = off_cell + CELL_BLOCKS * ncell
    off_load = off_col + COL_STRIDE * len(cols)
    par = np.zeros(off_load + LOAD_TERMS * (n1 + n2))
    par[P_MASS], par[P_IZ], par[P_H], par[P_G] = vehicle.mass, vehicle.yaw_inertia, vehicle.cog_height, vehicle.gravity
    par[P_TP], par[P_MU], par[P_K], par[P_FR] = vehicle.pretension, terrain.friction, terrain.shear_modulus, terrain.motion_resistance
    par[P_VEPS], par[P_DT] = eps, dt
    par[P_PL], par[P_PW], par[P_KX], par[P_KY] = vehicle.shoe_length, vehicle.shoe_width, kx, ky
    par[P_N1], par[P_N2] = n1, n2
    par[P_SLIP] = SLIP_MODELS.index(options.slip)
    par[P_NH] = history_samples(options.history, dt)
    par[P_KNOT_CAP] = history_knots(options.history, dt)
    par[P_KNOT_DT] = par[P_NH] * dt / HISTORY_TIME_KNOTS
    par[P_ITER] = options.load_iterations
    par[P_NCELL] = ncell
    par[P_Y1], par[P_Y2] = vehicle.right.y, vehicle.left.y
    par[P_SINF1] = math.sin(math.radians(vehicle.right.approach_deg))
    par[P_SINF2] = math.sin(math.radians(vehicle.left.approach_deg))
    par[P_SINR1] = math.sin(math.radians(vehicle.right.departure_deg))
    par[P_SINR2] = math.sin(math.radians(vehicle.left.departure_deg))
    (par[P_LEAD1], par[P_TRAIL1]), (par[P_LEAD2], par[P_TRAIL2]) = vehicle.contact_span(0), vehicle.contact_span(1)
    par[P_KNOT_DS1] = (par[P_LEAD1] - par[P_TRAIL1]) / HISTORY_SPAN_KNOTS
    par[P_KNOT_DS2] = (par[P_LEAD2] - par[P_TRAIL2]) / HISTORY_SPAN_KNOTS
    par[P_OFF_WX], par[P_OFF_CELL], par[P_NCOL], par[P_OFF_COL] = off_wx, off_cell, len(cols), off_col
    par[P_SX], par[P_SY] = vehicle.sensor
    par[P_LG] = lever_origin
    par[P_RS] = vehicle.sprocket_radius
    par[off_wx:off_wx + n1] = vehicle.right.wheel_x
    par[off_wx + n1:off_cell] = vehicle.left.wheel_x
    cell = par[off_cell:off_col].reshape(CELL_BLOCKS, ncell)
    cell[CELL_X] = xc
    cell[CELL_Y] = yc
    cell[CELL_TRACK] = track
    col = par[off_col:off_load].reshape(len(cols), COL_STRIDE)
    for c, (j, x) in enumerate(cols):
        lead, trail = vehicle.contact_span(j)
        col[c] = (j, x, lead - x, x - trail)
    from .loads import load_table  # local: loads imports this module
    par[P_OFF_LOAD] = off_load
    par[off_load:] = load_table(par).ravel()
    return par
