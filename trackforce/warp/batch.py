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
into the ``xfrc_applied`` row of each vehicle's force body, as the plugin does. Every vehicle's
history, parameters, outputs and status are arrays of the batch (``arrays``), so a batch can be
a sweep or a randomised RL batch (``set_parameters``). The history commits once per step on each
world's integer step counter, which ``step`` advances; RK4's stages and ``outputs`` do not
advance it. Nothing is allocated and nothing waits for the host inside ``step``: ``capture``
records it as a graph (a CUDA graph on a GPU, Warp's API capture on the CPU).
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..mj import plugin
from ..mj.declare import find_prefixes, read_vehicle
from ..mj.plugin.layout import INSTANCE_SUFFIX, PLUGIN_NAME
from ..mj.plugin.params import instance_name
from ..physics import history, layout, outputs
from ..physics.params import Options
from ..physics.window import cache_size
from . import kernels as K
from .device import mjw, resolve, wp
from .loads import MAX_WHEELS
from .params import WorldVehicle, changed, hull_mass_properties, pack_row

GRAPH_STEPS = 64
"""Steps per recorded graph of ``step`` (recording costs about three plain steps per step, once)."""
SHADOW_INTEGRATORS = (mujoco.mjtIntegrator.mjINT_EULER, mujoco.mjtIntegrator.mjINT_IMPLICIT,
                      mujoco.mjtIntegrator.mjINT_IMPLICITFAST)
"""Integrators whose position update is qpos += dt qvel, for which the pose is kept in float64."""


def _options(config: dict) -> Options:
    kw = {k: config[k] for k in ("history", "slip", "slip_speed_eps", "load_iterations") if k in config}
    for k in ("history", "slip_speed_eps"):
        if k in kw:
            kw[k] = float(kw[k])
    if "load_iterations" in kw:
        kw["load_iterations"] = int(kw["load_iterations"])
    return Options(**kw)


def bare_model(source, options: Options | None = None) -> tuple[mujoco.MjModel, dict[str, Options]]:
    """The compiled scene without the trackforce plugin, and each vehicle's options (the
    plugin's config of a spec, else ``options``, else the defaults). A compiled model must not
    have the plugin any more: MuJoCo Warp cannot run it."""
    if isinstance(source, mujoco.MjSpec):
        config = {p.name[:-len(INSTANCE_SUFFIX)]: dict(p.config) for p in source.plugins
                  if p.plugin_name == PLUGIN_NAME}
        plugin.register()                 # the spec still activates the plugin's extension
        bare = plugin.without_plugin(source)
        bare.nuserdata = int(source.nuserdata)   # no room for Tracks.apply's histories: not used
        model = bare.compile()
        prefixes = find_prefixes(model)
        return model, {p: options or (_options(config[p]) if p in config else Options()) for p in prefixes}
    if not isinstance(source, mujoco.MjModel):
        raise TypeError(f"Batch: expected a mujoco.MjSpec or MjModel, got {type(source).__name__}")
    names = [instance_name(source, i) for i in range(source.nplugin)]
    ours = [n for n in names if n.endswith(INSTANCE_SUFFIX)]
    if ours or np.any(source.sensor_plugin >= 0) or np.any(source.body_plugin >= 0):
        raise ValueError(f"Batch: the model still has engine plugin instances ({', '.join(ours or names)}) or "
                         f"their sensors, which MuJoCo Warp cannot run: pass the MjSpec (the batch removes them) "
                         f"or compile trackforce.mj.plugin.without_plugin(spec)")
    return source, {p: options or Options() for p in find_prefixes(source)}


class Batch:
    """``nworld`` copies of a scene with trackforce vehicles, stepped together by MuJoCo Warp.

    Args:
      spec_or_model: the scene as ``add_vehicle`` built it (an ``MjSpec``: its vehicles' plugin
        instances and sensors are removed, their options kept), or a compiled model without them.
      nworld: worlds in the batch.
      device: a Warp device ("cpu", "cuda:0"); None: Warp's default.
      options: the vehicles' model options (``physics.Options``), replacing the spec's.
      graphs: step by replaying recorded graphs (``step``); False: from Python, step by step.

    Attributes: ``model`` (the host MjModel put on the device), ``mjw_model``, ``data`` (MuJoCo
    Warp's), ``prefixes`` (the vehicles), ``nworld``, ``device``.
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
        self._npar = max(p.size for p in first)
        self._worlds = [[WorldVehicle(d, d.terrain, opts[d.prefix]) for d in self._base] for _ in range(self.nworld)]
        self._par = np.zeros((self.nworld * self.nveh, self._npar))
        for w in range(self.nworld):
            for v, p in enumerate(first):
                self._par[w * self.nveh + v, :p.size] = p
        self._columns = [outputs.column_names(d.vehicle.right.n, d.vehicle.left.n) for d in self._base]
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
        self._prof = [wp.zeros((rows, 1), dtype=f64) for _ in range(3)]
        self._plen = wp.zeros(rows, dtype=i32)
        self._cmd = wp.zeros((self.nworld, 2), dtype=wp.float32)
        self._mask = wp.zeros(self.nworld, dtype=wp.bool)
        self.state_bytes_per_vehicle = 8 * nstate + 4 * nhint
        """The history's float64 state and int32 search hints of one vehicle [bytes] (Table 1 at
        the default 30 s: 64 208 + 160; the plugin's 65 040 add its status and output row)."""
        self.bytes_per_vehicle = self.state_bytes_per_vehicle + 8 * (self._npar + ndiag + ncol + 4)
        """Everything the batch keeps per vehicle on the device [bytes]: the state, the parameters,
        the scratch and outputs, the row, the pose (Table 1: 71 896 B; 4 096 vehicles in 294 MB)."""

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
        wp.launch(K.force_stage, dim=(self.nworld, self.nveh),
                  inputs=[self._par_wp, self._st, self._dq, self._diag, rows, slot, self._steps, self._heads,
                          self._pose, self._adr, d.qpos, d.qvel, d.ctrl, d.xfrc_applied, d.qfrc_passive, stage, apply,
                          self._shadow])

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

    # -------------------------------------------------------------------------------------- inputs
    def set_ctrl(self, ctrl, worlds=None, prefix: str | None = None) -> None:
        """The track actuators' ctrl of vehicle ``prefix`` in ``worlds`` (None: all): ``ctrl`` of
        shape (len(worlds), 2) (right, left) in the actuators' units (track speeds [m/s], or a torque
        drivetrain's sprocket torques [N m]), a numpy array or a float32 Warp array on the device
        (of all worlds, then ``worlds`` is None)."""
        v = self._vehicle(prefix)
        idx = self._world_list(worlds)
        with wp.ScopedDevice(self.device):
            if isinstance(ctrl, wp.array):
                cmd = ctrl
            else:
                values = np.broadcast_to(np.asarray(ctrl, dtype=np.float32), (len(idx), 2))
                full = np.zeros((self.nworld, 2), dtype=np.float32)
                full[idx] = values
                self._cmd.assign(full)
                cmd = self._cmd
            wp.launch(K.set_commands, dim=self.nworld, inputs=[cmd, self._upload_mask(idx), v, self._adr,
                                                                self.data.ctrl])

    def set_profile(self, profile, worlds=None, prefix: str | None = None) -> None:
        """Drive vehicle ``prefix`` in ``worlds`` through an input profile: a (3, k) array of rows
        time [s], right, left (the actuators' units; ``scenario.build.track_speeds``), the same for
        all or a list with one per world; applied before every step at the world's time (None: stop)."""
        v = self._vehicle(prefix)
        idx = self._world_list(worlds)
        profs = [profile] * len(idx) if profile is None or np.ndim(profile) == 2 else list(profile)
        host = [a.numpy() for a in self._prof]
        plen = self._plen.numpy()
        width = max([host[0].shape[1]] + [np.shape(p)[1] for p in profs if p is not None])
        host = [np.pad(h, ((0, 0), (0, width - h.shape[1]))) for h in host]
        for w, p in zip(idx, profs):
            r = w * self.nveh + v
            if p is None:
                plen[r] = 0
                continue
            p = np.asarray(p, dtype=np.float64)
            for k in range(3):
                host[k][r, :p.shape[1]] = p[k]
            plen[r] = p.shape[1]
        with wp.ScopedDevice(self.device):
            if width > self._prof[0].shape[1]:     # new arrays: the recorded graphs used the old
                self._prof = [wp.array(h, dtype=wp.float64) for h in host]
                self._graphs.clear()
            else:
                for a, h in zip(self._prof, host):
                    a.assign(h)
            self._plen.assign(plen)
            self._end_step(0)

    def set_state(self, worlds=None, prefix: str | None = None, *, x=None, y=None, yaw=None, vx=None, vy=None,
                  omega=None, track_speeds=None) -> None:
        """The hull state of vehicle ``prefix`` in ``worlds`` (SCENARIO.md's [initial]: ground-frame
        CoG position x, y [m], yaw [rad], body-frame velocity vx, vy [m/s], yaw rate [rad/s];
        scalars or one per world; None keeps the value), and with a drivetrain the sprockets'
        speeds from ``track_speeds`` (right, left) [m/s]. Call after ``reset``: the history is
        rebuilt at this state at the next evaluation."""
        v = self._vehicle(prefix)
        d = self._base[v]
        idx = self._world_list(worlds)
        qpos, qvel = self.data.qpos.numpy(), self.data.qvel.numpy()
        pose = self._pose.numpy()
        rows = idx * self.nveh + v
        qx, qy, qyaw = d.qpos
        dx, dy, dyaw = d.dof

        def coordinate(value, q, offset):
            if value is None:
                return qpos[idx, q].astype(np.float64)
            return np.broadcast_to(np.asarray(value, float), idx.shape) - offset

        gx, gy = coordinate(x, qx, d.origin[0]), coordinate(y, qy, d.origin[1])
        gyaw = coordinate(yaw, qyaw, d.yaw0)
        pose[rows, 0], pose[rows, 1], pose[rows, 2], pose[rows, K.POSE_VALID] = gx, gy, gyaw, 1.0
        qpos[idx, qx], qpos[idx, qy], qpos[idx, qyaw] = gx, gy, gyaw
        psi = gyaw + d.yaw0
        bvx = np.broadcast_to(np.asarray(0.0 if vx is None else vx, float), idx.shape)
        bvy = np.broadcast_to(np.asarray(0.0 if vy is None else vy, float), idx.shape)
        c, s = np.cos(psi), np.sin(psi)
        if vx is not None or vy is not None:
            qvel[idx, dx] = c * bvx - s * bvy
            qvel[idx, dy] = s * bvx + c * bvy
        if omega is not None:
            qvel[idx, dyaw] = omega
        if track_speeds is not None and d.sprockets[0] >= 0:
            vt = np.broadcast_to(np.asarray(track_speeds, float), (len(idx), 2))
            r_s = self._par[rows, layout.P_RS]
            qvel[idx, d.sprockets[0]] = vt[:, 0] / r_s
            qvel[idx, d.sprockets[1]] = vt[:, 1] / r_s
        with wp.ScopedDevice(self.device):
            self.data.qpos.assign(qpos)
            self.data.qvel.assign(qvel)
            self._pose.assign(pose)

    def set_parameters(self, worlds=None, prefix: str | None = None, **fields) -> None:
        """Per-world parameters of vehicle ``prefix`` in ``worlds`` (None: all), each a scalar for all
        or one value per world: the terrain (``friction``, ``shear_modulus``, ``motion_resistance``,
        or ``terrain=`` a ``Terrain``), the vehicle (``mass``, ``yaw_inertia``, ``cog_height``,
        ``pretension``, ``shoe_length``, ``shoe_width``, ``sensor``, ``sprocket_radius``, or
        ``vehicle=`` a ``physics.Vehicle`` of the same wheels and cells). Mass and yaw inertia go to
        MuJoCo Warp's hull too. v_eps follows each world's default unless the options set it."""
        v = self._vehicle(prefix)
        idx = self._world_list(worlds)
        new = changed([self._worlds[w][v] for w in idx], fields)
        base = self._base[v]
        m = self.mjw_model
        mass, inertia, subtree = m.body_mass.numpy(), m.body_inertia.numpy(), m.body_subtreemass.numpy()
        for w, wv in zip(idx, new):
            self._worlds[w][v] = wv
            self._par[w * self.nveh + v] = pack_row(self.model, wv, self._npar)
            hm, hiz = hull_mass_properties(self.model, base, wv)
            delta = hm - mass[w, base.hull]
            mass[w, base.hull], inertia[w, base.hull, 2] = hm, hiz
            body = base.hull
            while True:                    # the subtree masses of the hull and its ancestors
                subtree[w, body] += delta
                if body == 0:
                    break
                body = int(self.model.body_parentid[body])
        with wp.ScopedDevice(self.device):
            self._par_wp.assign(self._par)
            m.body_mass.assign(mass)
            m.body_inertia.assign(inertia)
            m.body_subtreemass.assign(subtree)

    def parameters(self, prefix: str | None = None) -> np.ndarray:
        """Each world's packed parameters of vehicle ``prefix`` (``physics.layout``'s par; a copy)."""
        v = self._vehicle(prefix)
        return self._par.reshape(self.nworld, self.nveh, -1)[:, v].copy()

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
            self._end_step(0)
