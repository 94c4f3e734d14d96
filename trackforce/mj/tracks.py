"""``Tracks``: the track-terrain model of every tracked vehicle in a compiled model, from Python.

    tracks = Tracks(model)          # finds every vehicle declared in the model
    tracks.outputs(data, "a/")      # the SCENARIO.md columns of vehicle "a/" now
    tracks.apply(data)              # a vehicle without the engine plugin: before each mj_step

A vehicle added with ``add_vehicle`` has the engine plugin (``mj.plugin``): its forces act
inside ``mj_step``, its history is the plugin's state, and ``Tracks`` only reads it.

Without the plugin (``add_vehicle(..., plugin=False)``; the debug path ``mj.debug``), each
step, for each vehicle, one compiled call (``_apply``) reads the hull's qpos and qvel and the
commanded track speeds (ctrl of ``<p>track_right``/``<p>track_left``, m/s), evaluates the model
(``physics.step.evaluate``) and writes the wrench at the hull's CoM into
``data.xfrc_applied[hull] = [F_X, F_Y, 0, 0, 0, M_z]`` (world frame, MODEL.md section 9). The
track history is then float64 state in ``data.userdata`` when the model has room for it
(``add_vehicle(plugin=False)`` makes room), so ``mj_copyData`` and ``mj_getState``/
``mj_setState`` carry it (``mujoco.rollout`` does not restore userdata: use the plugin there);
the history advances only when ``data.time`` has moved on by exactly one time step, and is
rebuilt from the current state (the steady pre-history of MODEL.md section 5) on any other jump.
Only the contact-window search hints (int32, any contents give the same results) are kept per
MjData outside it. Trackforce owns ``userdata[0:Tracks.userdata_size]``.
"""

from __future__ import annotations

import copy
import warnings
import weakref

import mujoco
import numpy as np

from ..physics import history, layout, outputs
from ..physics.params import Options, Terrain
from .binding import Bound, apply_all, apply_io, weakrefable, write_row_io
from .declare import DeclarationError, Declared, find_prefixes, read_vehicle, signature
from .geometry import vehicle_geometry
from .parameters import implicit_integrator, vehicle_parameters
from .plugin.layout import INSTANCE_SUFFIX, SENSOR_SUFFIX
from .plugin.params import options_of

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


class Tracks:
    """The track-terrain model of every trackforce vehicle in a compiled model, from Python.

    A vehicle added with ``add_vehicle`` has the engine plugin, which applies its forces inside
    ``mj_step`` itself; for it, ``Tracks`` reads: ``outputs`` (the SCENARIO.md columns at the
    current state), ``columns``, ``geometry``, ``info``. Its options are the plugin's (given to
    ``add_vehicle``), so none may be passed here. A vehicle without the plugin
    (``add_vehicle(..., plugin=False)``, or ``NUMBA_DISABLE_JIT=1``) gets its forces from
    ``apply(data)`` before each step (the debug path, ``mj.debug``), its history in ``userdata``.

    Args:
      model: the compiled MjModel; every vehicle declared in it (``declare`` module) is found.
      slip: slip-displacement model, "paper" or "material" (MODEL.md section 5).
      slip_speed_eps: v_eps [m/s]; None: max(0.01, 1.5 v_min) for the model's time step and
        drivetrain (``physics.stability.stability_speed``; ``info`` tells the value). A value below
        v_min warns; settings that no v_eps makes stable raise ValueError.
      history: T_h [s], the longest contact window.
      load_iterations: extra load passes within a step (MODEL.md section 8, Decision 1).
      terrain: a ``Terrain`` for every vehicle; None: each vehicle's ``tf_terrain`` numeric.
      (Each None: ``physics.Options``' default; for a vehicle with the plugin, its own options.)

    Every method that takes an MjData checks, when it first sees that MjData, that it belongs to
    ``model`` or a copy of it (sizes, structure, time step and where each vehicle lives), since
    the kernels write through raw pointers; another model's data raises ValueError. If
    ``model.opt.timestep`` is changed afterwards, the parameters are packed again for the new
    step at the next call (the histories restart), or ValueError says what to do.
    """

    def __init__(self, model: mujoco.MjModel, *, slip: str | None = None, slip_speed_eps: float | None = None,
                 history: float | None = None, load_iterations: int | None = None, terrain: Terrain | None = None):
        self.model = model
        prefixes = find_prefixes(model)
        if not prefixes:
            raise DeclarationError("the model has no trackforce vehicle (no <numeric name=\"...tf_vehicle\">)")
        given = {"slip": slip, "slip_speed_eps": slip_speed_eps, "history": history,
                 "load_iterations": load_iterations}
        given = {k: v for k, v in given.items() if v is not None}
        self._instances = {p: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_PLUGIN, p + INSTANCE_SUFFIX)
                           for p in prefixes}
        self._plugin = any(i >= 0 for i in self._instances.values())
        if self._plugin and (given or terrain is not None):
            names = ", ".join(sorted(given) + (["terrain"] if terrain is not None else []))
            raise ValueError(f"Tracks: the model's vehicles have the engine plugin, whose options are the model's: "
                             f"pass {names} to add_vehicle (or trackforce.mj.plugin.attach), not to Tracks")
        self.options = Options(**given)
        self._given = given
        self._terrain = terrain
        self._decls = [read_vehicle(model, p) for p in prefixes]
        self._bound: dict[int, list[Bound]] = {}
        self._last_data = None     # apply()'s shortcut for the MjData it saw last
        self._last_ios = None
        self._warned_status: set[str] = set()
        self.in_userdata = None
        self._opt = model.opt      # held: each model.opt makes a new wrapper (about 1 us)
        self._pack(float(model.opt.timestep))

    def _options(self, decl) -> Options:
        instance = self._instances[decl.prefix]
        if instance >= 0:
            return options_of(self.model, instance)
        if decl.slip is not None and "slip" not in self._given:   # the vehicle's declared slip model
            return Options(**{**self._given, "slip": decl.slip})
        return self.options

    def _pack(self, dt: float) -> None:
        """Pack every vehicle's parameters for time step dt and lay out their histories."""
        slots: dict[str, _Slot] = {}
        offset = 0
        implicit = implicit_integrator(self.model)
        for decl in self._decls:
            terr = self._terrain if self._terrain is not None else decl.terrain
            par, info = vehicle_parameters(self.model, decl, terr, self._options(decl), dt, implicit)
            slot = _Slot(decl, par, offset, info)
            slots[decl.prefix] = slot
            if self._instances[decl.prefix] < 0:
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
    def plugin(self) -> bool:
        """Whether the model's vehicles have the engine plugin (their forces act inside mj_step;
        ``apply`` is then refused)."""
        return self._plugin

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
                f"{', engine plugin' if self._plugin else ''})")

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

    def _bind(self, data: mujoco.MjData) -> list[Bound]:
        self._follow_timestep()
        key = id(data)
        bound = self._bound.get(key)
        if bound is not None and bound[0].data_ref() is data:
            return bound
        self._check_data(data)
        if not self.in_userdata and not getattr(self, "_warned_userdata", False):
            warnings.warn(f"trackforce: the model has nuserdata = {self.model.nuserdata} < {self.userdata_size}; the "
                          f"track history is kept outside MjData (copies and restored states will not carry it): "
                          f"make room with add_vehicle(..., plugin=False) or mj.edit.ensure_userdata", stacklevel=3)
            self._warned_userdata = True
        bound = [Bound(s, self.model, data, self.in_userdata) for s in self.slots.values()]
        self._bound[key] = bound
        if weakrefable(data):
            weakref.finalize(data, self._bound.pop, key, None)
        return bound

    def _slot_index(self, prefix: str) -> int:
        if prefix not in self.slots:
            raise KeyError(f"no tracked vehicle with prefix {prefix!r}; vehicles: {', '.join(map(repr, self.slots))}")
        return list(self.slots).index(prefix)

    # -- the per-step API --------------------------------------------------------------------
    def apply(self, data: mujoco.MjData) -> None:
        """Compute the track forces of every vehicle and write them into ``data.xfrc_applied``
        (the hull's row): for a model whose vehicles have no engine plugin (the debug path)."""
        if self._plugin:
            raise RuntimeError("Tracks.apply: the model's vehicles have the engine plugin, which applies the track "
                               "forces inside mj_step (applying them here too would double them); just step the "
                               "model, or build it with add_vehicle(..., plugin=False) to apply them yourself")
        if data is not self._last_data or self._opt.timestep != self._dt:
            ios = np.ascontiguousarray(np.stack([b.io for b in self._bind(data)]))
            self._last_ios, self._last_data = ios, data
        apply_all(self._last_ios, data.time)

    def reset(self, data: mujoco.MjData) -> None:
        """Forget the history: the next evaluation rebuilds the steady pre-history from the state
        (for the plugin's vehicles, as ``mj_resetData`` does)."""
        if self._plugin:
            self._check_data(data)
            for instance in self._instances.values():
                if instance >= 0:
                    adr, num = self.model.plugin_stateadr[instance], self.model.plugin_statenum[instance]
                    data.plugin_state[adr:adr + num] = 0.0
            return
        for b in self._bind(data):
            b.st[layout.S_VALID] = 0.0

    def outputs(self, data: mujoco.MjData, prefix: str = "") -> dict[str, float]:
        """The SCENARIO.md columns of one vehicle at the current state (row semantics: the forces
        that are applied over the coming step). Evaluates the model if needed (for the plugin's
        vehicles: ``mj_forward`` of a copy of ``data``, so ``data`` is untouched). Warns once per
        vehicle when its ``status`` column reports a rollover or a non-finite state."""
        self._follow_timestep()
        i = self._slot_index(prefix)
        s = list(self.slots.values())[i]
        if self._instances[prefix] >= 0:
            row = self._plugin_row(data, prefix, len(s.columns))
        else:
            b = self._bind(data)[i]
            apply_io(b.io, data.time)
            row = np.empty(len(s.columns))
            write_row_io(s.par, b.diag, b.io, row, data.time, s.decl.vehicle.sprocket_radius)
        out = dict(zip(s.columns, row.tolist()))
        if "status" in out and out["status"] != 0 and prefix not in self._warned_status:
            self._warned_status.add(prefix)
            warnings.warn(_status_message(prefix, out), stacklevel=2)
        return out

    def _plugin_row(self, data: mujoco.MjData, prefix: str, ncol: int) -> np.ndarray:
        self._check_data(data)
        sid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SENSOR, prefix + SENSOR_SUFFIX)
        if sid < 0:
            raise ValueError(f"Tracks.outputs: vehicle {prefix or '(no prefix)'} has no plugin sensor "
                             f"{prefix + SENSOR_SUFFIX!r} (attached with sensor=False)")
        probe = copy.copy(data)
        mujoco.mj_forward(self.model, probe)
        adr = int(self.model.sensor_adr[sid])
        return probe.sensordata[adr:adr + ncol].copy()

    def columns(self, prefix: str = "") -> list[str]:
        return list(self.slots[list(self.slots)[self._slot_index(prefix)]].columns)

    def geometry(self, prefix: str = ""):
        """The drawing geometry of a vehicle (``mj.geometry.Geometry``) for recordings."""
        decl = self.slots[list(self.slots)[self._slot_index(prefix)]].decl
        return vehicle_geometry(self.model, decl)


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
