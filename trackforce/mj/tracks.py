"""``Tracks``: the track-terrain forces of every tracked vehicle in a compiled MuJoCo model.

    tracks = Tracks(model)          # finds every vehicle declared in the model
    tracks.apply(data)              # before each mj_step: writes xfrc_applied of each hull
    tracks.outputs(data, "a/")      # the SCENARIO.md columns of vehicle "a/" now

Each step, for each vehicle, one compiled call (``_apply``) reads the hull's qpos, qvel and qacc
and the commanded track speeds (ctrl of ``<p>track_right``/``<p>track_left``, m/s), evaluates
the model (``physics.step.evaluate``) and writes the wrench at the hull's CoM into
``data.xfrc_applied[hull] = [F_X, F_Y, 0, 0, 0, M_z]`` (world frame, MODEL.md section 9).

State. The track history of a vehicle is float64 state that lives in ``data.userdata`` when the
model has room for it (``add_vehicle`` and ``trackforce run`` make room), so ``mj_copyData``,
``mj_getState``/``mj_setState`` and rollouts carry it; the history advances only when
``data.time`` has moved on by exactly one time step, and is rebuilt from the current state (the
steady pre-history of MODEL.md section 5) on any other jump. The history is knots per
increment of track travel (``physics.history``: 64 kB per vehicle at the defaults); only the
contact-window search hints (int32, any contents give the same results) are kept per MjData
outside it. Trackforce owns ``userdata[0:Tracks.userdata_size]``.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
import weakref

import mujoco
import numba
import numpy as np
from numba import njit

from ..physics import history, layout, outputs, step
from ..physics.layout import P_KNOT_CAP, P_RS, P_VEPS, P_X0, P_Y0, P_YAW0
from ..physics.packing import pack
from ..physics.params import Options, Terrain
from ..physics.stability import check_stability, default_slip_speed_eps
from .declare import DeclarationError, Declared, drivetrain, find_prefixes, read_vehicle, signature
from ..physics.ptr import f64_ptr, fptr, i32_ptr, iptr
from .native import call_mj, function_address

# Layout of the int64 ``io`` array of one vehicle in one MjData.
IO_QPOS, IO_QVEL, IO_QACC, IO_XFRC, IO_CTRL = range(5)        # addresses of MjData arrays
IO_QX, IO_QY, IO_QYAW, IO_DX, IO_DY, IO_DYAW, IO_HULL, IO_ACT1, IO_ACT2, IO_NQ, IO_NV, IO_NU, IO_NBODY = range(5, 18)
IO_QFRC, IO_SPR1, IO_SPR2 = 18, 19, 20   # qfrc_applied address; sprocket dofs (-1: kinematic tracks)
IO_PAR, IO_ST, IO_DQ, IO_DIAG = 21, 22, 23, 24   # addresses of the vehicle's own arrays
IO_WARN, IO_NWARN = 25, 26   # address of data.warning[0].number (int32, stride 2) and mjNWARNING
IO_SIZE = 27

STOP_NONE, STOP_DIVERGED, STOP_ROLLOVER, STOP_MUJOCO_WARNING = range(4)
"""Why ``rollout`` stopped early: the state or forces diverged (``step.STATUS_DIVERGED``), the
vehicle rolled over (``step.STATUS_ROLLOVER``), or MuJoCo raised a warning (a bad qpos, qvel or
qacc makes it reset the data; a full contact or constraint buffer drops forces)."""


@njit(cache=True, error_model="numpy")
def apply_io(io, t):
    """``_apply`` for one vehicle in one MjData, everything addressed through ``io`` (one array
    to pass from Python: numba charges per array argument)."""
    _apply(f64_ptr(io[IO_PAR]), f64_ptr(io[IO_ST]), i32_ptr(io[IO_DQ]), f64_ptr(io[IO_DIAG]), io, t, 0)


@njit(cache=True, error_model="numpy")
def apply_all(ios, t):
    """``apply_io`` for every vehicle of one MjData: rows of ``ios``, one numba call in all."""
    for k in range(ios.shape[0]):
        apply_io(ios[k], t)


@njit(cache=True, error_model="numpy")
def _apply(par, st, dq, diag, io, t, epoch):
    """Evaluate one vehicle in one MjData (addresses in ``io``) and write its xfrc_applied."""
    qpos = numba.carray(f64_ptr(io[IO_QPOS]), io[IO_NQ])
    qvel = numba.carray(f64_ptr(io[IO_QVEL]), io[IO_NV])
    xfrc = numba.carray(f64_ptr(io[IO_XFRC]), 6 * io[IO_NBODY])
    ctrl = numba.carray(f64_ptr(io[IO_CTRL]), max(io[IO_NU], 1))
    dx, dy, dyaw = io[IO_DX], io[IO_DY], io[IO_DYAW]
    r_s = par[P_RS]
    if io[IO_SPR1] >= 0:
        # Drivetrain (MODEL.md section 9a): the track speed is r_s times the sprocket's speed.
        vt1 = r_s * qvel[io[IO_SPR1]]
        vt2 = r_s * qvel[io[IO_SPR2]]
    else:
        vt1 = ctrl[io[IO_ACT1]]
        vt2 = ctrl[io[IO_ACT2]]
    step.evaluate_p(par, st, dq, diag, t, qpos[io[IO_QX]], qpos[io[IO_QY]], qpos[io[IO_QYAW]] + par[P_YAW0],
                  qvel[dx], qvel[dy], qvel[dyaw], vt1, vt2, epoch)
    if io[IO_SPR1] >= 0:
        # The ground's tractive force reacts on each sprocket as the torque -r_s F_j.
        qfrc = numba.carray(f64_ptr(io[IO_QFRC]), io[IO_NV])
        qfrc[io[IO_SPR1]] = -r_s * diag[layout.G_F1]
        qfrc[io[IO_SPR2]] = -r_s * diag[layout.G_F2]
    b = 6 * io[IO_HULL]
    xfrc[b] = diag[layout.G_FX]
    xfrc[b + 1] = diag[layout.G_FY]
    xfrc[b + 2] = 0.0
    xfrc[b + 3] = 0.0
    xfrc[b + 4] = 0.0
    xfrc[b + 5] = diag[layout.G_MZ]


@njit(cache=True, error_model="numpy")
def _row(par, diag, io, row, t, r_s):
    qpos = numba.carray(f64_ptr(io[IO_QPOS]), io[IO_NQ])
    qvel = numba.carray(f64_ptr(io[IO_QVEL]), io[IO_NV])
    psi = qpos[io[IO_QYAW]] + par[P_YAW0]
    c, s = math.cos(psi), math.sin(psi)
    vxw, vyw = qvel[io[IO_DX]], qvel[io[IO_DY]]
    outputs.write_row(par, diag, row, t, qpos[io[IO_QX]], qpos[io[IO_QY]], psi,
                      c * vxw + s * vyw, -s * vxw + c * vyw, qvel[io[IO_DYAW]], r_s)


@njit(cache=True, error_model="numpy")
def profile_value(time, values, t):
    """Piecewise-linear input at t: a repeated time is a step (the later value applies from that
    instant); the first value holds before the first time, the last after the last."""
    n = time.shape[0]
    if t < time[0]:
        return values[0]
    lo = 0
    hi = n - 1
    if t >= time[hi]:
        return values[hi]
    while hi - lo > 1:                       # last index with time <= t
        mid = (lo + hi) // 2
        if time[mid] <= t:
            lo = mid
        else:
            hi = mid
    return values[lo] + (t - time[lo]) * (values[lo + 1] - values[lo]) / (time[lo + 1] - time[lo])


@njit(cache=True, error_model="numpy")
def _finite_state(io):
    qpos = numba.carray(f64_ptr(io[IO_QPOS]), io[IO_NQ])
    qvel = numba.carray(f64_ptr(io[IO_QVEL]), io[IO_NV])
    for a in (io[IO_QX], io[IO_QY], io[IO_QYAW]):
        if not math.isfinite(qpos[a]):
            return False
    for a in (io[IO_DX], io[IO_DY], io[IO_DYAW]):
        if not math.isfinite(qvel[a]):
            return False
    return True


@njit(cache=True, error_model="numpy", inline="always")
def warning_count(io):
    """How many warnings MuJoCo has raised on this MjData so far (all kinds)."""
    w = i32_ptr(io[IO_WARN])
    total = 0
    for k in range(io[IO_NWARN]):
        total += w[2 * k]
    return total


@njit(cache=True, error_model="numpy", nogil=True)
def rollout(par, st, dq, diag, io, epoch, fn_step, fn_forward, m_ptr, d_ptr, prof, t, dt, n0, n1, n_last,
            stride, out, r0, r_s):
    """Steps n0 .. n1-1 of a run in one compiled loop, and the final row when n1 == n_last + 1.

    Each step: the input profile ``prof`` (rows: time, right, left [m/s]) is written into the
    track actuators' ctrl, the forces are applied (``_apply``) and ``mj_step`` runs. Rows whose
    step index is a multiple of ``stride`` (and the last, n_last) go to ``out[r0:]``.
    ``t`` is data.time at step n0; it is advanced the way MuJoCo advances it.
    Returns (rows written, data.time after, the step at which the run stopped early or -1, why:
    STOP_*). A stopped step's row is not written.
    """
    ctrl = numba.carray(f64_ptr(io[IO_CTRL]), max(io[IO_NU], 1))
    pp, sp, qp, dp = fptr(par), fptr(st), iptr(dq), fptr(diag)   # no reference counting in the loop
    r = r0
    n_row = -(-n0 // stride) * stride          # the next step that writes a row (no modulo per step)
    p_t, p_1, p_2 = prof[0], prof[1], prof[2]  # views made once (each costs reference counting)
    warned = warning_count(io)
    for n in range(n0, n1):
        v1 = profile_value(p_t, p_1, t)
        v2 = profile_value(p_t, p_2, t)
        if io[IO_ACT1] >= 0:
            ctrl[io[IO_ACT1]] = v1
        if io[IO_ACT2] >= 0:
            ctrl[io[IO_ACT2]] = v2
        _apply(pp, sp, qp, dp, io, t, epoch)
        status = diag[layout.G_STATUS]
        if status == step.STATUS_DIVERGED:
            return r - r0, t, n, STOP_DIVERGED
        if status == step.STATUS_ROLLOVER:
            return r - r0, t, n, STOP_ROLLOVER
        if n == n_row or n == n_last:
            _row(pp, dp, io, out[r], n * dt, r_s)
            r += 1
            if n == n_row:
                n_row += stride
        if n == n_last:
            call_mj(fn_forward, m_ptr, d_ptr)
        else:
            call_mj(fn_step, m_ptr, d_ptr)
            t = t + dt
            if warning_count(io) != warned:
                return r - r0, t, n + 1, STOP_MUJOCO_WARNING
            if not _finite_state(io):
                return r - r0, t, n + 1, STOP_DIVERGED
    return r - r0, t, -1, STOP_NONE


_INSTALLED = None   # the Tracks whose callback is installed (MuJoCo's callback is process-global)


class _Slot:
    """One vehicle of the model: its declaration, flat parameters and place in userdata."""

    def __init__(self, decl: Declared, par: np.ndarray, offset: int, info: dict):
        self.decl = decl
        self.par = par
        self.offset = offset
        self.size = history.state_size(par)
        self.columns = outputs.column_names(decl.vehicle.right.n, decl.vehicle.left.n)
        self.info = info
        self.signature = (decl.hull, decl.qpos, decl.dof, decl.actuators, decl.sprockets)


class _Bound:
    """Arrays of one vehicle bound to one MjData (the per-data cache)."""

    def __init__(self, slot: _Slot, model, data, in_userdata: bool):
        self.data_ref = weakref.ref(data) if _weakrefable(data) else (lambda d=data: d)
        if in_userdata:
            self.st = data.userdata[slot.offset:slot.offset + slot.size]
            cap = slot.par[P_KNOT_CAP]
            held = self.st[layout.S_KNOT_LO:layout.S_KNOT_LO + 2].tolist() + \
                self.st[layout.S_KNOT_NUM:layout.S_KNOT_NUM + 2].tolist()
            if not all(0.0 <= v <= cap and v == int(v) for v in held):
                self.st[layout.S_VALID] = 0.0     # not a history of this layout (another time step)
        else:
            self.st = np.zeros(slot.size)
        self.dq = np.zeros(history.cache_size(slot.par), np.int32)
        self.diag = np.zeros(layout.diag_size(slot.par))
        d = slot.decl
        io = np.zeros(IO_SIZE, np.int64)
        io[IO_QPOS] = data.qpos.ctypes.data
        io[IO_QVEL] = data.qvel.ctypes.data
        io[IO_QACC] = data.qacc.ctypes.data
        io[IO_XFRC] = data.xfrc_applied.ctypes.data
        io[IO_CTRL] = data.ctrl.ctypes.data if model.nu else data.qpos.ctypes.data
        io[IO_QX], io[IO_QY], io[IO_QYAW] = d.qpos
        io[IO_DX], io[IO_DY], io[IO_DYAW] = d.dof
        io[IO_HULL] = d.hull
        io[IO_ACT1], io[IO_ACT2] = d.actuators
        io[IO_NQ], io[IO_NV], io[IO_NU], io[IO_NBODY] = model.nq, model.nv, model.nu, model.nbody
        io[IO_QFRC] = data.qfrc_applied.ctypes.data
        io[IO_SPR1], io[IO_SPR2] = d.sprockets
        io[IO_PAR], io[IO_ST] = slot.par.ctypes.data, self.st.ctypes.data
        io[IO_DQ], io[IO_DIAG] = self.dq.ctypes.data, self.diag.ctypes.data
        warn = data.warning.number             # a strided view into mjData's mjWarningStat array
        io[IO_WARN], io[IO_NWARN] = warn.ctypes.data, warn.shape[0]
        self.io = io
        # Keep the MjData arrays alive as long as their addresses are in use.
        self._keep = (data.qpos, data.qvel, data.qacc, data.xfrc_applied, data.ctrl, data.qfrc_applied, warn)


def _weakrefable(obj) -> bool:
    try:
        weakref.ref(obj)
        return True
    except TypeError:
        return False


def vehicle_parameters(model: mujoco.MjModel, decl: Declared, terrain: Terrain, options: Options, dt: float,
                       implicit: bool):
    """Flat parameters (``physics.packing.pack``) of one declared vehicle of ``model`` at time step
    dt [s], and what was chosen (``Tracks.info``): v_eps is the option's or the default of the
    vehicle's drivetrain, checked against its stability limit (``physics.stability.check_stability``;
    ``implicit``: MuJoCo integrates the servo implicitly). The one packing of a vehicle, for
    ``Tracks`` and the engine plugin alike."""
    name = decl.prefix or "(no prefix)"
    drive = drivetrain(model, decl)
    eps = options.slip_speed_eps
    try:
        vmin = check_stability(decl.vehicle, terrain, dt, drive.sprocket_inertia, drive.servo_gain, implicit,
                               user_eps=eps is not None)
    except ValueError as e:
        raise ValueError(f"trackforce: vehicle {name}: {e}") from None
    if eps is None:
        eps = default_slip_speed_eps(decl.vehicle, terrain, dt, drive.sprocket_inertia, drive.servo_gain, implicit)
    elif eps < vmin:
        warnings.warn(f"trackforce: vehicle {name}: slip_speed_eps = {eps:g} m/s is below the stability limit "
                      f"v_min = {vmin:.4g} m/s at time step {dt:g} s (drivetrain {drive.mode}): expect chatter "
                      f"or divergence near zero slip; set slip_speed_eps >= {1.5 * vmin:.3g} m/s, leave it unset "
                      f"for the default, or use a smaller time step", stacklevel=5)
    par = pack(decl.vehicle, terrain, dataclasses.replace(options, slip_speed_eps=eps), dt,
               sprocket_inertia=drive.sprocket_inertia)
    par[P_X0], par[P_Y0] = decl.origin
    par[P_YAW0] = decl.yaw0
    info = {"dt": dt, "v_eps": float(par[P_VEPS]), "v_min": vmin, "v_eps_default": options.slip_speed_eps is None,
            "drivetrain": drive.mode, "sprocket_inertia": drive.sprocket_inertia, "servo_gain": drive.servo_gain}
    return par, info


def implicit_integrator(model: mujoco.MjModel) -> bool:
    """Whether MuJoCo integrates velocity-dependent actuator forces (the servo) implicitly."""
    return model.opt.integrator in (mujoco.mjtIntegrator.mjINT_IMPLICIT, mujoco.mjtIntegrator.mjINT_IMPLICITFAST)


class Tracks:
    """Track-terrain forces for every trackforce vehicle in a compiled model.

    Args:
      model: the compiled MjModel; every vehicle declared in it (``declare`` module) is found.
      slip: slip-displacement model, "paper" or "material" (MODEL.md section 5).
      slip_speed_eps: v_eps [m/s]; None: max(0.01, 1.5 v_min) for the model's time step and
        drivetrain (``physics.stability.stability_speed``; ``info`` tells the value). A value below
        v_min warns; settings that no v_eps makes stable raise ValueError.
      history: T_h [s], the longest contact window.
      load_iterations: extra load passes within a step (MODEL.md section 8, Decision 1).
      terrain: a ``Terrain`` for every vehicle; None: each vehicle's ``tf_terrain`` numeric.

    Every method that takes an MjData checks, when it first sees that MjData, that it belongs to
    ``model`` or a copy of it (sizes, structure, time step and where each vehicle lives), since
    the kernels write through raw pointers; another model's data raises ValueError. If
    ``model.opt.timestep`` is changed afterwards, the parameters are packed again for the new
    step at the next call (the histories restart), or ValueError says what to do.
    """

    def __init__(self, model: mujoco.MjModel, *, slip: str = "paper", slip_speed_eps: float | None = None,
                 history: float = 30.0, load_iterations: int = 0, terrain: Terrain | None = None):
        self.model = model
        prefixes = find_prefixes(model)
        if not prefixes:
            raise DeclarationError("the model has no trackforce vehicle (no <numeric name=\"...tf_vehicle\">)")
        self.options = Options(slip=slip, slip_speed_eps=slip_speed_eps, history=history,
                               load_iterations=load_iterations)
        self._terrain = terrain
        self._decls = [read_vehicle(model, p) for p in prefixes]
        self._bound: dict[int, list[_Bound]] = {}
        self._callback_fn = None
        self._last_data = None     # apply()'s shortcut for the MjData it saw last
        self._last_ios = None
        self._warned_status: set[str] = set()
        self._fn_step = function_address("mj_step")
        self._fn_forward = function_address("mj_forward")
        self.in_userdata = None
        self._opt = model.opt      # held: each model.opt makes a new wrapper (about 1 us)
        self._pack(float(model.opt.timestep))

    def _pack(self, dt: float) -> None:
        """Pack every vehicle's parameters for time step dt and lay out their histories."""
        slots: dict[str, _Slot] = {}
        offset = 0
        implicit = implicit_integrator(self.model)
        for decl in self._decls:
            terr = self._terrain if self._terrain is not None else decl.terrain
            par, info = vehicle_parameters(self.model, decl, terr, self.options, dt, implicit)
            slot = _Slot(decl, par, offset, info)
            slots[decl.prefix] = slot
            offset += slot.size
        if self.in_userdata and offset > self.model.nuserdata:
            raise ValueError(f"trackforce: model.opt.timestep changed from {self._dt:g} s to {dt:g} s after Tracks(model): "
                             f"the track history then needs {offset} doubles of userdata and the model has "
                             f"{self.model.nuserdata}; set the time step before add_vehicle and compile again "
                             f"(or go back to {self._dt:g} s)")
        for bound in self._bound.values():
            for b in bound:
                b.st[layout.S_VALID] = 0.0      # the histories restart in the new layout
        self._bound.clear()
        self._last_data = self._last_ios = None
        self.slots = slots
        self.userdata_size = offset
        if self.in_userdata is None:
            self.in_userdata = self.model.nuserdata >= offset
        self._dt = dt

    def _follow_timestep(self) -> None:
        """O(1) per call: re-pack when model.opt.timestep is no longer the packed one."""
        if self._opt.timestep != self._dt:
            self._pack(float(self._opt.timestep))

    # -- what was built ----------------------------------------------------------------------
    @property
    def prefixes(self) -> list[str]:
        return list(self.slots)

    @property
    def info(self) -> dict[str, dict]:
        """Per vehicle: dt [s], v_eps and v_min [m/s], whether v_eps is the default, the
        drivetrain ("kinematic", "servo", "torque"), its sprocket_inertia [kg m^2] and
        servo_gain [N m s/rad]."""
        return {p: dict(s.info) for p, s in self.slots.items()}

    def __repr__(self) -> str:
        vehicles = ", ".join(f"{p or '(no prefix)'}: {s.info['drivetrain']}, v_eps={s.info['v_eps']:.4g} m/s"
                             f"{' (default)' if s.info['v_eps_default'] else ''}" for p, s in self.slots.items())
        return (f"Tracks({len(self.slots)} vehicle{'s' if len(self.slots) != 1 else ''} [{vehicles}], "
                f"slip={self.options.slip!r}, dt={self._dt:g} s, history={self.options.history:g} s"
                f"{', installed' if self.installed else ''})")

    # -- binding ---------------------------------------------------------------------------
    def _check_data(self, data) -> None:
        """Refuse an MjData the kernels cannot write through safely: not of ``model`` or a copy
        (sizes, structure, time step, vehicle slots). Runs once per MjData (``_bind``)."""
        if not isinstance(data, mujoco.MjData):
            raise TypeError(f"trackforce: expected a mujoco.MjData, got {type(data).__name__}")
        m = self.model
        for what, arr, shape in (("nq", data.qpos, (m.nq,)), ("nv", data.qvel, (m.nv,)), ("nv", data.qacc, (m.nv,)),
                                 ("nu", data.ctrl, (m.nu,)), ("nbody", data.xfrc_applied, (m.nbody, 6)),
                                 ("nv", data.qfrc_applied, (m.nv,)), ("nuserdata", data.userdata, (m.nuserdata,))):
            if arr.shape != shape or arr.dtype != np.float64 or not arr.flags.c_contiguous:
                raise ValueError(f"trackforce: this MjData belongs to another model ({what} {arr.shape[0]}, expected "
                                 f"{shape[0]}): build Tracks(model) for that model")
        if data.signature != m.signature:
            raise ValueError("trackforce: this MjData belongs to another model (another structure: its signature "
                             "differs): build Tracks(model) for that model")
        dm = data.model
        if dm is m:
            return
        if dm.opt.timestep != m.opt.timestep:
            raise ValueError(f"trackforce: this MjData belongs to another model (time step {dm.opt.timestep:g} s, "
                             f"expected {m.opt.timestep:g} s): build Tracks(model) for that model")
        for p, slot in self.slots.items():
            if signature(dm, p) != slot.signature:
                raise ValueError(f"trackforce: this MjData belongs to another model (vehicle {p or '(no prefix)'} "
                                 f"has other bodies, joints or actuators): build Tracks(model) for that model")

    def _bind(self, data: mujoco.MjData) -> list[_Bound]:
        self._follow_timestep()
        key = id(data)
        bound = self._bound.get(key)
        if bound is not None and bound[0].data_ref() is data:
            return bound
        self._check_data(data)
        if not self.in_userdata and not getattr(self, "_warned_userdata", False):
            warnings.warn(f"trackforce: the model has nuserdata = {self.model.nuserdata} < {self.userdata_size}; the "
                          f"track history is kept outside MjData (copies and restored states will not carry it): "
                          f"make room with add_vehicle or declare.ensure_userdata", stacklevel=3)
            self._warned_userdata = True
        bound = [_Bound(s, self.model, data, self.in_userdata) for s in self.slots.values()]
        self._bound[key] = bound
        if _weakrefable(data):
            weakref.finalize(data, self._bound.pop, key, None)
        return bound

    def _slot_index(self, prefix: str) -> int:
        if prefix not in self.slots:
            raise KeyError(f"no tracked vehicle with prefix {prefix!r}; vehicles: {', '.join(map(repr, self.slots))}")
        return list(self.slots).index(prefix)

    # -- the per-step API --------------------------------------------------------------------
    def apply(self, data: mujoco.MjData) -> None:
        """Compute the track forces of every vehicle and write them into ``data.xfrc_applied``."""
        if data is not self._last_data or self._opt.timestep != self._dt:
            ios = np.ascontiguousarray(np.stack([b.io for b in self._bind(data)]))
            self._last_ios, self._last_data = ios, data
        apply_all(self._last_ios, data.time)

    def reset(self, data: mujoco.MjData) -> None:
        """Forget the history: the next evaluation rebuilds the steady pre-history from the state."""
        for b in self._bind(data):
            b.st[layout.S_VALID] = 0.0

    def outputs(self, data: mujoco.MjData, prefix: str = "") -> dict[str, float]:
        """The SCENARIO.md columns of one vehicle at the current state (row semantics: the forces
        that are applied over the coming step). Evaluates the model if needed. Warns once per
        vehicle when its ``status`` column reports a rollover or a non-finite state."""
        i = self._slot_index(prefix)
        b = self._bind(data)[i]
        s = list(self.slots.values())[i]
        apply_io(b.io, data.time)
        row = np.empty(len(s.columns))
        _row(s.par, b.diag, b.io, row, data.time, s.decl.vehicle.sprocket_radius)
        out = dict(zip(s.columns, row.tolist()))
        if "status" in out and out["status"] != 0 and prefix not in self._warned_status:
            self._warned_status.add(prefix)
            warnings.warn(_status_message(prefix, out), stacklevel=2)
        return out

    def columns(self, prefix: str = "") -> list[str]:
        return list(self.slots[list(self.slots)[self._slot_index(prefix)]].columns)

    # -- the control callback ------------------------------------------------------------
    def install(self) -> None:
        """Apply the forces from MuJoCo's control callback, so plain ``mj_step``, ``mj_forward``,
        rollouts and the viewer use them. Only one ``Tracks`` can be installed at a time (a
        second ``install()`` of the same one does nothing; another one is refused).

        Limitation (MuJoCo, see NOTES): while a Python control callback is installed MuJoCo
        calls it during every model compile too, and the compile fails ("Python exception
        raised": the binding cannot wrap the compiler's temporary model, before the callback
        runs). Compile first, or ``uninstall()`` (or leave the ``with`` block) around a compile.
        The callback applies the forces only to data of this Tracks' model.
        """
        global _INSTALLED
        current = mujoco.get_mjcb_control()
        if _INSTALLED is self and current is self._callback_fn:
            return
        if current is not None:
            owner = "another trackforce.Tracks" if _INSTALLED is not None else "another control callback"
            raise RuntimeError(f"trackforce: cannot install: {owner} is installed (mujoco.set_mjcb_control); "
                               f"uninstall it first")
        model_address = self.model._address

        def _control(m, d):
            if m._address == model_address:
                self.apply(d)

        self._callback_fn = _control
        mujoco.set_mjcb_control(_control)
        _INSTALLED = self

    def uninstall(self) -> None:
        """Remove the control callback installed by ``install`` (no-op if it is not installed)."""
        global _INSTALLED
        if _INSTALLED is self:
            if mujoco.get_mjcb_control() is self._callback_fn:
                mujoco.set_mjcb_control(None)
            _INSTALLED = None
            self._callback_fn = None

    @property
    def installed(self) -> bool:
        return _INSTALLED is self

    def __enter__(self):
        self.install()
        return self

    def __exit__(self, *exc):
        self.uninstall()

    # -- the compiled loop -------------------------------------------------------------------
    def rollout_chunk(self, data, prefix, prof, n0, n1, n_last, stride, out, r0):
        """Run steps n0..n1-1 of a single-vehicle run compiled (see ``rollout``).

        prof: (3, k) float64, k >= 1, rows time [s] (non-decreasing), right, left (ctrl units).
        Rows go to ``out[r0:]``: 2-D C-contiguous float64 with ``len(columns(prefix))`` columns and
        a row for each step n0 <= n < n1 that is a multiple of ``stride`` or is ``n_last``.
        Returns (rows written, the step at which the run stopped early or -1, why: STOP_*)."""
        if mujoco.get_mjcb_control() is not None:
            raise RuntimeError("trackforce: a compiled rollout cannot run while a control callback is "
                               "installed (mj_step would call it); uninstall it first")
        if len(self.slots) != 1:
            raise RuntimeError("trackforce: the compiled rollout drives a model with exactly one vehicle")
        i = self._slot_index(prefix)
        b = self._bind(data)[i]
        s = list(self.slots.values())[i]
        _check_rollout_arguments(prof, n0, n1, n_last, stride, out, r0, len(s.columns))
        epoch = 0   # the kernel draws a fresh history tag when it rebuilds
        rows, t, bad, why = rollout(s.par, b.st, b.dq, b.diag, b.io, epoch, self._fn_step, self._fn_forward,
                                    self.model._address, data._address, prof, data.time,
                                    float(self.model.opt.timestep), n0, n1, n_last, stride, out, r0,
                                    s.decl.vehicle.sprocket_radius)
        return rows, bad, why

    def geometry(self, prefix: str = ""):
        """The drawing geometry of a vehicle (``mj.geometry.Geometry``) for recordings."""
        from .geometry import Geometry

        decl = self.slots[list(self.slots)[self._slot_index(prefix)]].decl
        gid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, prefix + "hull_collision")
        size = None if gid < 0 else tuple(float(v) for v in 2.0 * self.model.geom_size[gid])
        wid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, prefix + "wheel_right_1")
        radius = None if wid < 0 else float(self.model.geom_size[wid][0])
        return Geometry.of(decl.vehicle, size, radius)

    def diagnostics(self, data, prefix: str = "") -> np.ndarray:
        """The raw ``diag`` array of the last evaluation (slots: ``physics.layout.G_*``)."""
        i = self._slot_index(prefix)
        return self._bind(data)[i].diag


def _is_int(v) -> bool:
    return isinstance(v, (int, np.integer)) and not isinstance(v, bool)


def _check_rollout_arguments(prof, n0, n1, n_last, stride, out, r0, ncol) -> None:
    """``rollout`` writes through raw pointers: refuse what would take it out of its arrays."""
    for name, v in (("n0", n0), ("n1", n1), ("n_last", n_last), ("stride", stride), ("r0", r0)):
        if not _is_int(v):
            raise ValueError(f"rollout_chunk: {name} must be an integer, got {v!r}")
    if not (0 <= n0 <= n1 <= n_last + 1) or stride < 1 or r0 < 0:
        raise ValueError(f"rollout_chunk: needs 0 <= n0 <= n1 <= n_last + 1, stride >= 1, r0 >= 0; got n0={n0}, "
                         f"n1={n1}, n_last={n_last}, stride={stride}, r0={r0}")
    if not (isinstance(prof, np.ndarray) and prof.dtype == np.float64 and prof.ndim == 2 and prof.shape[0] == 3
            and prof.shape[1] >= 1 and prof.flags.c_contiguous):
        shape = getattr(prof, "shape", None)
        raise ValueError(f"rollout_chunk: prof must be a C-contiguous float64 array of shape (3, k), k >= 1 "
                         f"(rows: time, right, left), got {type(prof).__name__} of shape {shape}")
    times = prof[0]
    if not np.all(np.isfinite(times)) or np.any(np.diff(times) < 0.0):
        raise ValueError("rollout_chunk: prof[0] (times) must be finite and non-decreasing")
    if not (isinstance(out, np.ndarray) and out.dtype == np.float64 and out.ndim == 2 and out.flags.c_contiguous
            and out.shape[1] == ncol):
        shape = getattr(out, "shape", None)
        raise ValueError(f"rollout_chunk: out must be a C-contiguous float64 array with {ncol} columns, got "
                         f"{type(out).__name__} of shape {shape}")
    rows = (n1 - 1) // stride - (n0 - 1) // stride if n1 > n0 else 0     # multiples of stride in [n0, n1)
    if n0 <= n_last < n1 and n_last % stride != 0:
        rows += 1
    if r0 + rows > out.shape[0]:
        raise ValueError(f"rollout_chunk: out has {out.shape[0]} rows; steps {n0}..{n1 - 1} write {rows} from row {r0}")


_STATUS_TEXT = {
    1: ("a track has carried no load for 0.1 s: the vehicle is rolling over",
        "check the manoeuvre (speed, turn rate), the CoG height and the track spacing"),
    2: ("the state or the track forces are not finite or beyond physical ranges: the simulation diverged",
        "check the time step, slip_speed_eps and the inputs for huge or NaN values"),
}


def _status_message(prefix: str, row: dict) -> str:
    code = int(row["status"])
    what, check = _STATUS_TEXT.get(code, (f"status {code}", "see the status column's meaning in SCENARIO.md"))
    return (f"trackforce: vehicle {prefix or '(no prefix)'} at t = {row['t']:.6g} s: {what}; {check} "
            f"(warned once per vehicle)")
