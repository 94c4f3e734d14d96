"""The debug path: the force stage stepped by hand, for a debugger, a coverage tool or a twin.

    spec = mujoco.MjSpec(); ...
    trackforce.add_vehicle(spec, "paper", prefix="a/", plugin=False)   # no engine plugin
    model = spec.compile(); data = mujoco.MjData(model)
    driver = trackforce.mj.debug.Driver(model)
    driver.step(data, nstep=100)              # mj_step1, the force stage, mj_step2: one mj_step
    trackforce.Tracks(model).outputs(data, "a/")

A vehicle added with ``plugin=False`` has everything the engine plugin's vehicle has (its
``<p>tf_par`` address layout, its force body, its state, in ``userdata``) except the plugin
instance: nothing computes its forces inside ``mj_step``. ``Driver.apply`` runs the very force
stage the plugin runs (``plugin.force.force_stage``: inputs from qpos, qvel and ctrl or the
sprockets, outputs into the force body's ``xfrc_applied`` row, ``qfrc_passive`` and the state's
row) for every such vehicle, and ``step`` puts it where the plugin's actuator stage would be, between
``mj_step1`` (position, velocity, passive forces) and ``mj_step2`` (actuation, acceleration,
integration), and after it what the plugin's ``advance`` does (a 3-D hull's contact loads): the
same numbers as the plugin's ``mj_step``. Run with ``NUMBA_DISABLE_JIT=1`` and
the kernels are plain Python (``physics.ptr``): a breakpoint in ``physics/step.py`` stops there,
and the numbers are the compiled ones. (The engine plugin cannot run then: its callbacks are
compiled C functions, so models that name it do not load.)
"""

from __future__ import annotations

import mujoco

from .declare import check_data, find_prefixes
from .plugin.checks import mark_row_at, parameters_fit_at
from .plugin.force import force_stage_at, read_contacts_at
from .plugin.layout import PAR_BODY, PAR_STATE_NUM, REFUSALS, ST_STATUS
from .plugin.params import pack
from .plugin.state import has_plugin, parameters, vehicle_state


class Driver:
    """The debug path for every vehicle of ``model`` without the engine plugin (see the module
    docstring). Packs their parameters into the model (``plugin.pack``: ValueError says why it
    cannot) once, and again at the next step whenever the model changed in a value they depend
    on (its time step, gravity, terrain, a mass, the geometry: ``plugin.checks``' watch list), so
    the debug path honours every edit at once where the plugin refuses until refreshed."""

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self.prefixes = [p for p in find_prefixes(model) if not has_plugin(model, p)]
        if not self.prefixes:
            raise ValueError("trackforce.mj.debug.Driver: the model has no vehicle without the engine plugin "
                             "(add it with add_vehicle(..., plugin=False)); a plugin vehicle's forces act inside "
                             "mj_step already")
        for prefix in self.prefixes:
            pack(self.model, prefix)

    def apply(self, data: mujoco.MjData) -> None:
        """The force stage of every vehicle without the plugin, on ``data`` as it is now (after
        ``mj_step1``, or ``mj_forward``): its wrench into the force body's row, a drivetrain's
        sprocket reactions (and a 3-D hull's forces along its suspension slides) added to
        ``qfrc_passive``, its row and status into its state. Data of
        another model is refused (ValueError)."""
        check_data(self.model, data, self.prefixes)
        self._apply(data)

    def _apply(self, data: mujoco.MjData) -> None:
        for prefix in self.prefixes:
            p = parameters(self.model, prefix)
            if not parameters_fit_at(self.model._address, p.ctypes.data, p.size):
                pack(self.model, prefix)        # the model changed (terrain, step, mass...): honoured now
            st = vehicle_state(self.model, data, prefix)
            if st.shape[0] < p[PAR_STATE_NUM]:
                raise ValueError(f"trackforce.mj.debug.Driver: vehicle {prefix or '(no prefix)'}: userdata holds "
                                 f"{st.shape[0]} of the {int(p[PAR_STATE_NUM])} doubles its state needs")
            code = force_stage_at(self.model._address, data._address, p.ctypes.data, st.ctypes.data)
            if code in REFUSALS and 0 <= p[PAR_BODY] < self.model.nbody:
                data.xfrc_applied[int(p[PAR_BODY])] = 0.0     # no force, as the plugin refuses
            st[ST_STATUS] = code
            mark_row_at(data._address, st.ctypes.data, p.ctypes.data, code)

    def step(self, data: mujoco.MjData, nstep: int = 1) -> None:
        """Advance ``data`` by ``nstep`` time steps: ``mj_step1``, ``apply``, ``mj_step2``.

        Only MuJoCo's single-stage integrators split a step so (Euler, implicit, implicitfast);
        RK4 evaluates the forces four times per step and raises ValueError here.
        """
        if self.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4:
            raise ValueError("trackforce.mj.debug.Driver.step: model.opt.integrator is RK4, which mj_step1/mj_step2 "
                             "cannot split; set it to Euler or implicitfast to step through the kernels")
        if isinstance(nstep, bool) or int(nstep) != nstep or nstep < 1:
            raise ValueError(f"trackforce.mj.debug.Driver.step: nstep must be an integer >= 1, got {nstep!r}")
        check_data(self.model, data, self.prefixes)
        for _ in range(int(nstep)):
            mujoco.mj_step1(self.model, data)
            self._apply(data)
            mujoco.mj_step2(self.model, data)
            self._advance(data)

    def _advance(self, data: mujoco.MjData) -> None:
        """What the plugin's ``advance`` does after a step: a 3-D hull's contact loads."""
        for prefix in self.prefixes:
            read_contacts_at(self.model._address, data._address, parameters(self.model, prefix).ctypes.data,
                             vehicle_state(self.model, data, prefix).ctypes.data)
