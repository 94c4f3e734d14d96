"""Stepping a vehicle's model through its input profile with MuJoCo's own loop.

``Stepping`` drives one vehicle (its engine plugin applies the track forces inside ``mj_step``)
through ``mujoco.rollout``: a chunk of steps at a time, the track actuators' ctrl for every step
from the input profile, the SCENARIO.md row of every step from the plugin sensor
``<p>tf_outputs`` (``rollout``'s sensordata rows are those of the state before each step, which
is the row's meaning: the state at t_n and the forces applied over the step from t_n). No Python
runs per step, and the GIL is released while MuJoCo steps, so runs in threads use every core.

A chunk continues the previous one exactly: its initial state is the data's full physics state
(the track history is part of it, as the plugin's state) and its warm start the data's.
"""

from __future__ import annotations

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout
from numba import njit

from .declare import Declared, read_vehicle
from .plugin.layout import SENSOR_SUFFIX, Status, sensor_status

STOP_NONE, STOP_DIVERGED, STOP_ROLLOVER, STOP_MUJOCO_WARNING = range(4)
"""Why ``Stepping.advance`` stopped early: the state or the forces diverged (the kernel's
``step.STATUS_DIVERGED``), the vehicle rolled over (``step.STATUS_ROLLOVER``), or MuJoCo raised
a warning (a bad qpos, qvel or qacc makes it reset the data; a full contact or constraint buffer
drops forces)."""
_FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS


class PluginInactive(RuntimeError):
    """The vehicle's engine plugin applied no force (its ``status`` says why: a force stage the
    model's flags disable, parameters that do not fit the model, too small a state)."""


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
def fill_controls(prof, t, dt, act_right, act_left, out):
    """Rows of ``out`` (steps x nu, holding the other actuators' ctrl) get the profile ``prof``
    (rows: time, right, left) at the steps' times t, t + dt, ... in the two track actuators'
    columns. The times advance as MuJoCo advances ``data.time`` (one addition per step)."""
    for k in range(out.shape[0]):
        out[k, act_right] = profile_value(prof[0], prof[1], t)
        out[k, act_left] = profile_value(prof[0], prof[2], t)
        t = t + dt


def _warnings(data: mujoco.MjData) -> np.ndarray:
    """How many warnings of each kind MuJoCo has raised on ``data`` (a copy)."""
    return np.array(data.warning.number, dtype=np.int64)


class Stepping:
    """The steps of one vehicle's run: ``advance(steps)`` rolls ``data`` on through the profile.

    Args:
      model, data: a compiled model whose vehicle under ``prefix`` has the engine plugin and its
        sensor, and an MjData of it at the run's initial state.
      prof: (3, k) float64, rows time [s] (non-decreasing), right, left, in the track actuators'
        ctrl units.
      chunk: steps per ``mujoco.rollout`` call (the buffers' size).
      decl: the vehicle as ``declare.read_vehicle`` reads it from ``model``, if the caller has it.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, prefix: str, prof: np.ndarray, chunk: int,
                 decl: Declared | None = None):
        sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, prefix + SENSOR_SUFFIX)
        if sid < 0:
            raise ValueError(f"the vehicle {prefix or '(no prefix)'} has no plugin sensor {prefix + SENSOR_SUFFIX!r} "
                             f"(add it with trackforce.add_vehicle or trackforce.mj.plugin.attach)")
        if model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_SENSOR:
            raise ValueError('sensors are disabled in <option><flag> (sensor="disable"): the run reads its rows from '
                             f"the plugin sensor {prefix + SENSOR_SUFFIX!r}; enable them")
        self.model, self.data, self.prefix = model, data, prefix
        self.decl = read_vehicle(model, prefix) if decl is None else decl
        self.columns = self.decl.columns()
        self._adr = int(model.sensor_adr[sid])
        self._ncol = len(self.columns)
        self._status = self._adr + sensor_status(self._ncol)     # the plugin's Status, after the row
        self._acts = self.decl.actuators
        self._prof = np.ascontiguousarray(prof, dtype=np.float64)
        self._dt = float(model.opt.timestep)
        self._state = np.empty((1, mujoco.mj_stateSize(model, _FULL)))
        self._warm = np.empty((1, model.nv))
        self._ctrl = np.empty((1, chunk, model.nu))
        self._sens = np.empty((1, chunk, model.nsensordata))
        self.stopped = STOP_NONE
        self._rows = self._sens[0, :0, self._adr:self._adr + self._ncol]
        fill_controls(self._prof, 0.0, self._dt, 0, 0, self._ctrl[0, :0])   # load (or compile) it now

    def advance(self, steps: int) -> tuple[np.ndarray, int]:
        """Step ``steps`` times (at most the chunk size). Returns the rows of the steps that ran
        (a view, valid until the next call) and the index of the step at which the run stopped
        early, or -1 (``stopped`` then says why: STOP_*; the rows end before it)."""
        model, data = self.model, self.data
        ctrl = self._ctrl[:, :steps]
        sens = self._sens[:, :steps]
        ctrl[0, :] = data.ctrl
        if self._acts[0] >= 0:
            fill_controls(self._prof, data.time, self._dt, self._acts[0], self._acts[1], ctrl[0])
        mujoco.mj_getState(model, data, self._state[0], _FULL)
        self._warm[0] = data.qacc_warmstart
        warned = _warnings(data)
        mj_rollout.rollout([model], [data], self._state, ctrl, skip_checks=True, nstep=steps,
                           initial_warmstart=self._warm, sensordata=sens)
        rows = self._rows = sens[0, :, self._adr:self._adr + self._ncol]
        bad = self._first_bad(sens[0])
        if not np.array_equal(_warnings(data), warned):
            at = self._replay_to_warning(ctrl[0], warned)
            if bad < 0 or at <= bad:       # MuJoCo's check comes first (after the step before)
                self.stopped = STOP_MUJOCO_WARNING
                return rows[:at], at
        if bad >= 0:
            return rows[:bad], bad
        return rows, -1

    def final_row(self) -> tuple[np.ndarray, int]:
        """The row of the current state without stepping (``mj_forward``), and 0 if the kernel
        reports a stop there (``stopped`` says why), else -1."""
        mujoco.mj_forward(self.model, self.data)
        sens = self.data.sensordata[None, :].copy()
        self._rows = sens[:, self._adr:self._adr + self._ncol]
        return self._rows, self._first_bad(sens)

    def stopped_row(self, k: int) -> np.ndarray:
        """The row of step ``k`` of the last ``advance`` (or ``final_row``): that of the step at
        which the run stopped, which ``advance`` does not hand back."""
        return self._rows[k]

    def _first_bad(self, sens: np.ndarray) -> int:
        """Index of the first row whose evaluation reports a stop (sets ``stopped``), or -1."""
        plugin = sens[:, self._status]
        bad = np.flatnonzero((plugin != Status.OK) & (plugin != Status.UNEVEN))   # UNEVEN: forces applied
        if not len(bad):
            return -1
        k = int(bad[0])
        code = int(plugin[k])
        if code == Status.ROLLOVER:
            self.stopped = STOP_ROLLOVER
        elif code == Status.DIVERGED:
            self.stopped = STOP_DIVERGED
        else:
            from .plugin.report import status   # a model the plugin cannot serve: say why

            raise PluginInactive(f"the engine plugin applied no force: {status(self.model, self.data, self.prefix)}")
        return k

    def _replay_to_warning(self, ctrl: np.ndarray, warned: np.ndarray) -> int:
        """Step the chunk again one step at a time from its start: the index of the step after
        which MuJoCo's warning came (its row is kept: the warning is about the step from it)."""
        model, data = self.model, self.data
        after = [(w.number, w.lastinfo) for w in data.warning]
        mujoco.mj_setState(model, data, self._state[0], _FULL)
        data.qacc_warmstart[:] = self._warm[0]
        for k, w in enumerate(data.warning):
            w.number = int(warned[k])
        at = ctrl.shape[0] - 1
        for k in range(ctrl.shape[0]):
            data.ctrl[:] = ctrl[k]
            mujoco.mj_step(model, data)
            if not np.array_equal(_warnings(data), warned):
                at = k
                break
        for w, (number, info) in zip(data.warning, after):
            w.number, w.lastinfo = max(w.number, number), info
        return at + 1
