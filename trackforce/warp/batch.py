"""``Batch``: N worlds of one MuJoCo scene with trackforce vehicles, stepped by MuJoCo Warp.

    batch = trackforce.warp.Batch(spec, nworld=1024)      # spec: add_vehicle's scene
    batch.set_parameters(friction=np.linspace(0.3, 0.9, 1024))
    batch.set_ctrl(np.full((1024, 2), 3.0))              # track speeds [m/s], per world
    batch.step(1000)
    cols = batch.outputs()                                # column -> (nworld,) array, SCENARIO.md

MuJoCo Warp cannot run C engine plugins, so the scene is put on the device without the
vehicles' plugin instances and sensors (``mj.plugin.without_plugin``), and the force stage runs
as Warp kernels (``kernels.force_stage``) from MuJoCo Warp's physics callbacks: kinematic tracks
in the control callback (after ``ctrl`` is final, before the actuation stage), drivetrains in
the passive callback (the sprocket reactions go into ``qfrc_passive``), the world-frame wrench
into the ``xfrc_applied`` row of each vehicle's force body, as the plugin does. A 3-D hull
(MODEL.md section 13) reads its wheels' loads after each step from MuJoCo Warp's contacts and
constraint forces (``contacts``, the plugin's ``advance``) and its force stage
(``kernels3d.force_stage_3d``) also adds each suspension slide's part to ``qfrc_passive``. Every vehicle's
history, parameters, outputs and status are arrays of the batch (``arrays``), so a batch can be
a sweep or a randomised RL batch (``set_parameters``). The history commits once per step on each
world's integer step counter, which ``step`` advances; RK4's stages and ``outputs`` do not
advance it. Nothing is allocated and nothing waits for the host inside ``step``: ``capture``
records it as a graph (a CUDA graph on a GPU, Warp's API capture on the CPU).
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..mj.declare import read_vehicle
from ..physics import history, layout
from ..physics.params import Options
from ..physics.window import cache_size
from . import contacts
from . import kernels as K
from . import kernels3d as K3
from .device import mjw, resolve, wp
from .inputs import Inputs
from .loads import MAX_WHEELS
from .params import WorldVehicle, pack_row
from .scene import bare_model

GRAPH_STEPS = 16
"""Steps per recorded graph of ``step`` (recording costs about three plain steps per step, once)."""
SHADOW_INTEGRATORS = (mujoco.mjtIntegrator.mjINT_EULER, mujoco.mjtIntegrator.mjINT_IMPLICIT,
                      mujoco.mjtIntegrator.mjINT_IMPLICITFAST)
"""Integrators whose position update is qpos += dt qvel, for which the pose is kept in float64."""


def _check_stages(model: mujoco.MjModel, decls) -> None:
    """The callbacks the vehicles need are called: MuJoCo Warp skips the control callback with
    actuation disabled, and the passive one with both spring and damper disabled (ValueError)."""
    flags, bit = int(model.opt.disableflags), mujoco.mjtDisableBit
    for d in decls:
        if d.sprockets[0] < 0 and flags & bit.mjDSBL_ACTUATION:
            raise ValueError(f"Batch: vehicle {d.prefix!r} (kinematic tracks) gets its forces in MuJoCo Warp's control "
                             f"callback, which <option><flag actuation=\"disable\"/> skips: enable actuation")
        if d.sprockets[0] >= 0 and flags & bit.mjDSBL_SPRING and flags & bit.mjDSBL_DAMPER:
            raise ValueError(f"Batch: vehicle {d.prefix!r} (a drivetrain) gets its forces in MuJoCo Warp's passive "
                             f"callback, which <option><flag spring=\"disable\" damper=\"disable\"/> skips: enable one")


class Batch(Inputs):
    """``nworld`` copies of a scene with trackforce vehicles, stepped together by MuJoCo Warp.

    Args:
      spec_or_model: the scene as ``add_vehicle`` built it (an ``MjSpec``: its vehicles' plugin
        instances and sensors are removed, their options kept), or a compiled model without them.
      nworld: worlds in the batch.
      device: a Warp device ("cpu", "cuda:0"); None: Warp's default.
      options: the vehicles' model options (``physics.Options``), replacing the spec's.
      graphs: step by replaying recorded graphs (``step``); False: from Python, step by step.

    Attributes: ``model`` (the host MjModel put on the device), ``mjw_model``, ``data`` (MuJoCo
    Warp's), ``prefixes`` (the vehicles), ``nworld``, ``device``, ``state_bytes_per_vehicle``,
    ``bytes_per_vehicle``.

    Step with ``step`` (or ``record_steps``, ``replay``): they advance each world's step counter,
    on which the histories commit; MuJoCo Warp's own ``mujoco_warp.step`` on ``data`` does not
    (its force evaluations then all count as the same instant). Reset worlds with ``reset``.
    """

    def __init__(self, spec_or_model, nworld: int, device=None, *, options: Options | None = None,
                 graphs: bool = True):
        if int(nworld) != nworld or nworld < 1:
            raise ValueError(f"Batch: nworld must be an integer >= 1, got {nworld!r}")
        self.nworld = int(nworld)
        self.model, opts = bare_model(spec_or_model, options)
        self.prefixes = list(opts)
        if not self.prefixes:
            raise ValueError("Batch: the scene has no trackforce vehicle (add one with trackforce.add_vehicle)")
        self._base = [read_vehicle(self.model, p) for p in self.prefixes]
        for d in self._base:
            if max(d.vehicle.right.n, d.vehicle.left.n) > MAX_WHEELS:
                raise ValueError(f"Batch: vehicle {d.prefix!r} has more than {MAX_WHEELS} road wheels per track")
        self.nveh = len(self.prefixes)
        self.dt = float(self.model.opt.timestep)
        first = [pack_row(self.model, WorldVehicle(d, d.terrain, opts[d.prefix]))
                 for d in self._base]
        self._three_d = [int(p[layout.P_BODY]) == layout.BODY_3D for p in first]
        self._npar = max(p.size for p in first)
        self._worlds = [[WorldVehicle(d, d.terrain, opts[d.prefix]) for d in self._base] for _ in range(self.nworld)]
        self._par = np.zeros((self.nworld * self.nveh, self._npar))
        for w in range(self.nworld):
            for v, p in enumerate(first):
                self._par[w * self.nveh + v, :p.size] = p
        self._columns = [d.columns() for d in self._base]
        self.device = resolve(device)
        with wp.ScopedDevice(self.device):
            self._allocate(first)
        self._calls = {"control": 0, "passive": 0}
        self.graphs = bool(graphs)
        """Whether ``step`` replays recorded graphs (False: launches every step from Python)."""
        self._graphs: dict = {}
        self._record: dict = {}
        self._rk4 = self.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
        self._shadow = int(self.model.opt.integrator in SHADOW_INTEGRATORS)
        self._target = (self._rows, 0)
        driven = [d.sprockets[0] >= 0 for d in self._base]
        _check_stages(self.model, self._base)
        if not all(driven):
            self.mjw_model.callback.control = self._on_control
        if any(driven):
            self.mjw_model.callback.passive = self._on_passive
        self.reset()

    # --------------------------------------------------------------------------------------
    def _allocate(self, first: list[np.ndarray]) -> None:
        rows = self.nworld * self.nveh
        batched = {name: self.nworld for name in ("body_mass", "body_inertia", "body_subtreemass")}
        self.mjw_model = mjw.put_model(self.model, batch_sizes=batched)
        self.data = mjw.make_data(self.model, nworld=self.nworld)
        nstate = max(history.state_size(p) for p in first)
        nhint = max(cache_size(p) for p in first)
        ndiag = max(layout.diag_size(p) for p in first)
        ncol = max(len(c) for c in self._columns)
        f64, i32 = wp.float64, wp.int32
        self._par_wp = wp.array(self._par, dtype=f64)
        self._st = wp.zeros((rows, nstate), dtype=f64)
        self._dq = wp.zeros((rows, max(nhint, 1)), dtype=i32)
        self._diag = wp.zeros((rows, ndiag), dtype=f64)
        self._rows = wp.zeros((1, rows, ncol), dtype=f64)
        self._steps = wp.zeros(self.nworld, dtype=i32)
        self._clock = wp.zeros(self.nworld, dtype=f64)
        self._heads = wp.full(rows, -2, dtype=i32)
        self._pose = wp.zeros((rows, 4), dtype=f64)
        adr = np.array([[*d.qpos, *d.dof, *d.actuators, *d.sprockets,
                         mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, d.prefix + "tf_force")]
                        for d in self._base], dtype=np.int32)
        if np.any(adr[:, K.A_BODY] < 0):
            raise ValueError("Batch: a vehicle has no force body <p>tf_force (build the scene with add_vehicle)")
        self._adr = wp.array(adr, dtype=i32)
        if any(self._three_d):
            self._allocate_3d(adr[:, K.A_BODY])
        self._prof = [wp.zeros((rows, 1), dtype=f64) for _ in range(3)]
        self._plen = wp.zeros(rows, dtype=i32)
        self._cmd = wp.zeros((self.nworld, 2), dtype=wp.float32)
        self._mask = wp.zeros(self.nworld, dtype=wp.bool)
        self.state_bytes_per_vehicle = 8 * nstate + 4 * nhint
        """The history's float64 state and int32 search hints of one vehicle [bytes] (Table 1 at
        the default 30 s: 64 208 + 160; the plugin's 65 040 add its status and output row)."""
        self.bytes_per_vehicle = self.state_bytes_per_vehicle + 8 * (self._npar + ndiag + ncol + 4)
        """Everything the batch keeps per vehicle on the device [bytes]: the state, the parameters,
        the scratch and outputs, the row, the pose (Table 1: 71 896 B; 4 096 vehicles in 294 MB);
        with a 3-D hull also the contact rows and their accumulator (``contacts.Arrays``)."""
        if any(self._three_d):
            self.bytes_per_vehicle += self._contact.bytes_per_vehicle

    def _allocate_3d(self, force_bodies) -> None:
        """The 3-D hulls' arrays: addresses, contact rows and their accumulator (``contacts``)."""
        f64, i32 = wp.float64, wp.int32
        self._adr3 = wp.array(K3.table(self._base, force_bodies), dtype=i32)
        sensor_z = [0.0] * self.nveh
        for v, d in enumerate(self._base):
            sid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, d.prefix + "sensor")
            if sid >= 0 and d.body3d is not None:           # the hull frame's origin is the CoG
                sensor_z[v] = float(self.model.site_pos[sid][2])
        self._sensor_z = wp.array(sensor_z, dtype=f64)
        self._contact = contacts.Arrays(self.model, self._base, self.nworld, self._par_wp)

    # -------------------------------------------------------------------------------------- callbacks
    def _stage(self, kind: str) -> int:
        k = self._calls[kind]
        self._calls[kind] = k + 1
        if not self._rk4 or k == 0:
            return K.STAGE_FIRST
        return K.STAGE_RK4_LAST if k == 3 else K.STAGE_RK4_MID

    def _on_control(self, m, d) -> None:
        self._launch(self._stage("control"), K.APPLY_KINEMATIC)

    def _on_passive(self, m, d) -> None:
        self._launch(self._stage("passive"), K.APPLY_DRIVETRAIN)

    def _launch(self, stage: int, apply: int) -> None:
        d = self.data
        rows, slot = self._target
        if not all(self._three_d):
            wp.launch(K.force_stage, dim=(self.nworld, self.nveh),
                      inputs=[self._par_wp, self._st, self._dq, self._diag, rows, slot, self._steps, self._heads,
                              self._pose, self._adr, d.qpos, d.qvel, d.ctrl, d.xfrc_applied, d.qfrc_passive, stage,
                              apply, self._shadow])
        if any(self._three_d):
            contacts.seed(d, self._contact, apply != K.APPLY_NONE)      # before the first constraint solve
            wp.launch(K3.force_stage_3d, dim=(self.nworld, self.nveh),
                      inputs=[self._par_wp, self._st, self._dq, self._diag, rows, slot, self._steps, self._heads,
                              self._adr3, self._sensor_z, self._contact.contacts, self._contact.terrain, d.xpos,
                              d.xmat, d.xipos, d.qpos, d.qvel, d.ctrl, d.xfrc_applied, d.qfrc_passive, stage, apply])

    def _end_step(self, advance: int) -> None:
        wp.launch(K.end_step, dim=self.nworld,
                  inputs=[self._steps, self._clock, wp.float64(self.dt), self._adr, *self._prof, self._plen,
                          self.data.ctrl, advance])

    # -------------------------------------------------------------------------------------- stepping
    def _step_plain(self, n: int, record=None) -> None:
        """n steps launched from Python (what a graph records): MuJoCo Warp's step, whose callbacks
        launch the force stage, then the end of the step; ``record``: rows into record[k]."""
        for k in range(int(n)):
            self._target = (self._rows, 0) if record is None else (record, k)
            self._calls["control"] = self._calls["passive"] = 0
            mjw.step(self.mjw_model, self.data)
            if any(self._three_d):             # the 3-D hulls' loads of this step's solve (C: advance)
                contacts.read(self.data, self._contact)
            self._end_step(1)
        self._target = (self._rows, 0)
        self._calls["control"] = self._calls["passive"] = 0

    def _graph(self, n: int, record=None):
        """The cached graph of ``_step_plain(n, record)`` (None: this device cannot record one)."""
        key = (n, None if record is None else id(record))
        if key not in self._graphs:
            try:
                with wp.ScopedCapture() as cap:
                    self._step_plain(n, record)
                self._graphs[key] = cap.graph
            except Exception:              # a device that cannot record an allocation inside a step
                self.graphs = False        # (MuJoCo Warp's RK4 clones arrays; the CPU records it)
                self._graphs.clear()
                return None
        return self._graphs[key]

    def _run(self, n: int, record=None) -> None:
        graph = self._graph(n, record) if self.graphs else None
        if graph is None:
            self._step_plain(n, record)
        else:
            wp.capture_launch(graph)

    def step(self, n: int = 1) -> None:
        """Advance every world by ``n`` steps: replays of recorded graphs of GRAPH_STEPS steps and
        of one step (``graphs``; launching a step from Python costs more than the step on the CPU)."""
        with wp.ScopedDevice(self.device):
            full, rest = divmod(int(n), GRAPH_STEPS)
            for _ in range(full):
                self._run(GRAPH_STEPS)
            for _ in range(rest):
                self._run(1)

    def record_steps(self, n: int) -> np.ndarray:
        """``step(n)`` with every step's rows: a (n, nworld, nvehicle, columns) numpy array (the
        state before each step and the forces applied over it, as ``mujoco.rollout``'s sensordata
        rows; copied to the host every GRAPH_STEPS steps)."""
        out = np.empty((int(n), self.nworld, self.nveh, self._rows.shape[2]))
        k = 0
        with wp.ScopedDevice(self.device):
            while k < n:
                size = GRAPH_STEPS if n - k >= GRAPH_STEPS else 1
                if size not in self._record:
                    self._record[size] = wp.zeros((size, *self._rows.shape[1:]), dtype=wp.float64)
                buf = self._record[size]
                self._run(size, buf)
                out[k:k + size] = buf.numpy().reshape(size, self.nworld, self.nveh, -1)
                k += size
        return out

    def forward(self) -> None:
        """MuJoCo Warp's ``forward`` (the force evaluation does not advance the history)."""
        with wp.ScopedDevice(self.device):
            self._calls["control"] = self._calls["passive"] = 0
            mjw.forward(self.mjw_model, self.data)

    def capture(self, n: int = 1):
        """Record ``n`` steps as a graph to ``replay`` (each replay steps every world n times)."""
        with wp.ScopedDevice(self.device):
            with wp.ScopedCapture() as cap:
                self._step_plain(n)
        return cap.graph

    def replay(self, graph) -> None:
        """Run a graph from ``capture``."""
        with wp.ScopedDevice(self.device):
            wp.capture_launch(graph)

    # -------------------------------------------------------------------------------------- outputs
    def columns(self, prefix: str | None = None) -> list[str]:
        """The SCENARIO.md columns of a vehicle (``outputs``' keys)."""
        return list(self._columns[self._vehicle(prefix)])

    def outputs(self, prefix: str | None = None, *, as_warp: bool = False):
        """The SCENARIO.md columns of vehicle ``prefix`` (None: the only one) at the current state of
        every world: column -> (nworld,) numpy array. ``as_warp``: the device array of every
        vehicle's row instead, (nworld * nvehicle, columns), row w * nvehicle + v (no copy)."""
        v = self._vehicle(prefix)
        with wp.ScopedDevice(self.device):
            self._target = (self._rows, 0)
            if any(self._three_d):        # the 3-D hulls' pose: after a step, d.xpos is the step's start's
                mjw.kinematics(self.mjw_model, self.data)
            self._launch(K.STAGE_FIRST, K.APPLY_NONE)
        if as_warp:
            return self._rows[0]
        rows = self._rows.numpy()[0].reshape(self.nworld, self.nveh, -1)[:, v]
        return {name: rows[:, k].copy() for k, name in enumerate(self._columns[v])}

    def steps(self) -> np.ndarray:
        """Steps each world has made since its reset (int32 array)."""
        return self._steps.numpy()

    def _vehicle(self, prefix: str | None) -> int:
        if prefix is None:
            if self.nveh != 1:
                raise ValueError(f"Batch: the scene has {self.nveh} vehicles: name one ({', '.join(self.prefixes)})")
            return 0
        if prefix not in self.prefixes:
            raise ValueError(f"Batch: no vehicle {prefix!r}; vehicles: {', '.join(map(repr, self.prefixes))}")
        return self.prefixes.index(prefix)

    def _world_list(self, worlds) -> np.ndarray:
        idx = np.arange(self.nworld) if worlds is None else np.atleast_1d(np.asarray(worlds, dtype=np.int64))
        if idx.size and (idx.min() < 0 or idx.max() >= self.nworld):
            raise ValueError(f"Batch: worlds must be in [0, {self.nworld}), got {idx.min()}..{idx.max()}")
        return idx

    def _upload_mask(self, idx: np.ndarray):
        mask = np.zeros(self.nworld, dtype=bool)
        mask[idx] = True
        self._mask.assign(mask)
        return self._mask

    def reset(self, worlds=None) -> None:
        """MuJoCo Warp's ``reset_data`` for ``worlds`` (None: all): step 0, qpos0, zero velocities,
        and each vehicle's history rebuilt at the next evaluation (the steady pre-history of
        MODEL.md section 5 at the state then); input profiles start again at t = 0."""
        idx = self._world_list(worlds)
        with wp.ScopedDevice(self.device):
            mask = self._upload_mask(idx)
            mjw.reset_data(self.mjw_model, self.data, reset=mask)
            wp.launch(K.reset_worlds, dim=self.nworld,
                      inputs=[mask, self._steps, self._clock, self._st, self._heads, self._pose, self.nveh])
            if any(self._three_d):
                contacts.forget_worlds(mask, self._contact)
            self._end_step(0)
