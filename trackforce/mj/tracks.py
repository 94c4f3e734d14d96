"""``Tracks``: what the vehicles of a compiled model report, from Python.

    tracks = Tracks(model)          # finds every vehicle declared in the model
    tracks.outputs(data, "a/")      # the SCENARIO.md columns of vehicle "a/" now
    tracks.info["a/"]               # time step, v_eps, drivetrain, ...

The forces themselves are the force stage's (``mj.plugin.force``): inside ``mj_step`` for a
vehicle with the engine plugin (``add_vehicle``'s default), or by ``mj.debug.Driver`` for one
added with ``plugin=False``. ``Tracks`` only reads what they leave in the model and the data.
"""

from __future__ import annotations

import warnings

import mujoco

from ..physics.step import ROLLOVER_TIME, STATUS_DIVERGED, STATUS_OK, STATUS_ROLLOVER
from .declare import DeclarationError, check_data, find_prefixes, read_vehicle
from .geometry import vehicle_geometry
from .parameters import implicit_integrator, vehicle_parameters
from .plugin.layout import PAR_SENSED, PAR_SUFFIX, REFUSALS, Status
from .plugin.report import status
from .plugin.params import options_of, pack
from .plugin.state import has_plugin, parameters, row, vehicle_state
from .probe import probe_copy


class Tracks:
    """What the trackforce vehicles of a compiled model report, from Python.

    ``outputs`` (the SCENARIO.md columns at the current state), ``columns``, ``geometry`` (what a
    recording draws), ``info`` (the time step, v_eps and drivetrain each vehicle was packed with),
    ``reset`` (forget the histories). A vehicle's options (``physics.Options``) are the model's,
    given to ``add_vehicle``.

    Args:
      model: the compiled MjModel; every vehicle declared in it (``declare`` module) is found.
    """

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        prefixes = find_prefixes(model)
        if not prefixes:
            raise DeclarationError("the model has no trackforce vehicle (no <numeric name=\"...tf_vehicle\">)")
        self._decls = {p: read_vehicle(model, p) for p in prefixes}
        self._plugin = {p: has_plugin(model, p) for p in prefixes}
        self._attached = {p: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, p + PAR_SUFFIX) >= 0
                          for p in prefixes}
        for p in prefixes:
            if self._attached[p] and not self._plugin[p]:
                pack(model, p)             # the debug path's vehicles: packed as Driver packs them
        self._columns = {p: d.columns() for p, d in self._decls.items()}
        self._warned_status: set[str] = set()
        self._driver = None

    # -- what was built ----------------------------------------------------------------------
    @property
    def plugin(self) -> bool:
        """Whether every vehicle of the model has the engine plugin (their forces act inside
        ``mj_step``; the others need ``mj.debug.Driver``)."""
        return all(self._plugin.values())

    @property
    def prefixes(self) -> list[str]:
        return list(self._decls)

    @property
    def info(self) -> dict[str, dict]:
        """Per vehicle: dt [s], v_eps and v_min [m/s], whether v_eps is the default, the
        drivetrain ("kinematic", "servo", "torque"), its sprocket_inertia [kg m^2] and
        servo_gain [N m s/rad], and whether it has the engine plugin."""
        out = {}
        dt = float(self.model.opt.timestep)
        implicit = implicit_integrator(self.model)
        for p, decl in self._decls.items():
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")           # add_vehicle has warned already
                _, info = vehicle_parameters(self.model, decl, decl.terrain, options_of(self.model, p), dt, implicit)
            out[p] = {**info, "plugin": self._plugin[p]}
        return out

    def __repr__(self) -> str:
        info = self.info
        vehicles = ", ".join(f"{p or '(no prefix)'}: {i['drivetrain']}, v_eps={i['v_eps']:.4g} m/s"
                             f"{' (default)' if i['v_eps_default'] else ''}{'' if i['plugin'] else ', debug path'}"
                             for p, i in info.items())
        return (f"Tracks({len(info)} vehicle{'s' if len(info) != 1 else ''} [{vehicles}], "
                f"dt={float(self.model.opt.timestep):g} s)")

    def _prefix(self, prefix: str) -> str:
        if prefix not in self._decls:
            raise KeyError(f"no tracked vehicle with prefix {prefix!r}; vehicles: {', '.join(map(repr, self._decls))}")
        return prefix

    def _check_data(self, data) -> None:
        check_data(self.model, data, list(self._decls))

    # -- reading -----------------------------------------------------------------------------
    def outputs(self, data: mujoco.MjData, prefix: str = "") -> dict[str, float]:
        """The SCENARIO.md columns of one vehicle at the current state (row semantics: the forces
        that are applied over the coming step): the force stage run on a copy of ``data``
        (``mj_forward``, and for a vehicle without the plugin ``mj.debug.Driver.apply``), so
        ``data`` is untouched. Warns once per vehicle when its ``status`` column reports
        anything but OK: a rollover, a non-finite state, a planar hull on a slope or a step
        (UNEVEN), a refusal."""
        self._prefix(prefix)
        self._check_data(data)
        if not self._attached[prefix]:
            raise ValueError(f"Tracks.outputs: vehicle {prefix or '(no prefix)'} is only declared: nothing computes its "
                             f"forces (add it to a scene with trackforce.add_vehicle)")
        if parameters(self.model, prefix)[PAR_SENSED] == 0.0:
            raise ValueError(f"Tracks.outputs: vehicle {prefix or '(no prefix)'} keeps no output row (its plugin "
                             f"was attached with sensor=False)")
        probe = probe_copy(data)               # a reader: packs nothing (the data's own status stands)
        mujoco.mj_forward(self.model, probe)
        if not self._plugin[prefix]:
            if self._driver is None:
                from .debug import Driver

                self._driver = Driver(self.model)
            self._driver.apply(probe)
        out = dict(zip(self._columns[prefix], row(self.model, probe, prefix).tolist()))
        if out["status"] != STATUS_OK and prefix not in self._warned_status:
            self._warned_status.add(prefix)
            if out["status"] in REFUSALS or out["status"] == Status.UNEVEN:   # the model and the state say why
                warnings.warn(f"trackforce: vehicle {prefix or '(no prefix)'}: {status(self.model, probe, prefix)} "
                              f"(warned once per vehicle)", stacklevel=2)
            else:
                warnings.warn(_status_message(prefix, out), stacklevel=2)
        return out

    def columns(self, prefix: str = "") -> list[str]:
        return list(self._columns[self._prefix(prefix)])

    def geometry(self, prefix: str = ""):
        """The drawing geometry of a vehicle (``mj.geometry.Geometry``) for recordings."""
        return vehicle_geometry(self.model, self._decls[self._prefix(prefix)])

    def reset(self, data: mujoco.MjData) -> None:
        """Forget every vehicle's history: the next evaluation rebuilds the steady pre-history from
        the state (what ``mj_resetData`` does to the plugin's vehicles)."""
        self._check_data(data)
        for p in self._decls:
            if self._attached[p]:
                vehicle_state(self.model, data, p)[:] = 0.0


_STATUS_TEXT = {
    STATUS_ROLLOVER: (f"a track has carried no load for {ROLLOVER_TIME:g} s: the vehicle is rolling over",
                      "check the manoeuvre (speed, turn rate), the CoG height and the track spacing"),
    STATUS_DIVERGED: ("the state or the track forces are not finite or beyond physical ranges: the simulation diverged",
        "check the time step, slip_speed_eps and the inputs for huge or NaN values"),
}


def _status_message(prefix: str, row_: dict) -> str:
    code = int(row_["status"])
    what, check = _STATUS_TEXT.get(code, (f"status {code}", "see the status column's meaning in SCENARIO.md"))
    return (f"trackforce: vehicle {prefix or '(no prefix)'} at t = {row_['t']:.6g} s: {what}; {check} "
            f"(warned once per vehicle)")
