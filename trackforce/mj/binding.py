"""Applying the track forces from Python (the debug path of ``Tracks.apply``): one vehicle's
arrays bound to one MjData (``Bound``), and the compiled call that evaluates the vehicle and
writes its wrench into the hull's ``xfrc_applied`` row through the addresses in ``io``, an int64
array laid out by the ``IO_*`` slots declared here.
"""

from __future__ import annotations

import math
import weakref

import numba
import numpy as np
from numba import njit

from ..physics import history, layout, outputs, step
from ..physics.layout import P_KNOT_CAP, P_RS, P_YAW0, Fields
from ..physics.ptr import f64_ptr, i32_ptr

_io = Fields()
IO_QPOS = _io.add()      # addresses of the MjData arrays
IO_QVEL = _io.add()
IO_XFRC = _io.add()
IO_CTRL = _io.add()
IO_QFRC = _io.add()      # qfrc_applied (a drivetrain's sprocket reactions)
IO_QX = _io.add()        # qpos addresses of slide_x, slide_y, yaw
IO_QY = _io.add()
IO_QYAW = _io.add()
IO_DX = _io.add()        # dof addresses of the same joints
IO_DY = _io.add()
IO_DYAW = _io.add()
IO_HULL = _io.add()      # the hull's body id
IO_ACT1 = _io.add()      # actuator ids of track_right, track_left
IO_ACT2 = _io.add()
IO_SPR1 = _io.add()      # dof addresses of the sprockets (-1: kinematic tracks)
IO_SPR2 = _io.add()
IO_NQ = _io.add()        # the model's sizes (the arrays' lengths)
IO_NV = _io.add()
IO_NU = _io.add()
IO_NBODY = _io.add()
IO_PAR = _io.add()       # addresses of the vehicle's own arrays: parameters, history, hints, outputs
IO_ST = _io.add()
IO_DQ = _io.add()
IO_DIAG = _io.add()
IO_SIZE = _io.size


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
def write_row_io(par, diag, io, row, t, r_s):
    """The SCENARIO.md row of the last evaluation, at the state of the MjData in ``io``."""
    qpos = numba.carray(f64_ptr(io[IO_QPOS]), io[IO_NQ])
    qvel = numba.carray(f64_ptr(io[IO_QVEL]), io[IO_NV])
    psi = qpos[io[IO_QYAW]] + par[P_YAW0]
    c, s = math.cos(psi), math.sin(psi)
    vxw, vyw = qvel[io[IO_DX]], qvel[io[IO_DY]]
    outputs.write_row(par, diag, row, t, qpos[io[IO_QX]], qpos[io[IO_QY]], psi,
                      c * vxw + s * vyw, -s * vxw + c * vyw, qvel[io[IO_DYAW]], r_s)


class Bound:
    """The arrays of one vehicle bound to one MjData: its history (in ``userdata`` when the model
    has room), search hints and outputs, and the ``io`` addresses the kernels write through."""

    def __init__(self, slot, model, data, in_userdata: bool):
        """``slot``: the vehicle in ``Tracks`` (its decl, par, offset in userdata and size)."""
        self.data_ref = weakref.ref(data) if weakrefable(data) else (lambda d=data: d)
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
        self.io = io
        # Keep the MjData arrays alive as long as their addresses are in use.
        self._keep = (data.qpos, data.qvel, data.xfrc_applied, data.ctrl, data.qfrc_applied)


def weakrefable(obj) -> bool:
    """Whether ``obj`` takes weak references (an MjData does)."""
    try:
        weakref.ref(obj)
        return True
    except TypeError:
        return False
