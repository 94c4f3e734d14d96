"""What a batch's worlds are given: track commands, input profiles, initial states and per-world
parameters (``Batch``'s methods for them; the arrays are the batch's, see ``batch``)."""

from __future__ import annotations

import mujoco
import numpy as np

from ..mj import placement
from ..physics import layout
from . import kernels as K
from .device import wp
from .params import TERRAIN_FIELDS, changed, hull_mass_properties, pack_row

__all__ = ["Inputs"]


class Inputs:
    """The input methods of ``Batch`` (a mixin: it uses the batch's arrays and helpers)."""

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
        speeds from ``track_speeds`` (right, left) [m/s]. A 3-D hull (MODEL.md section 13) is set
        on the ground there as a scenario's initial state sets it (``mj.placement.place``: on the
        plane fitted under its wheels, its slides at rest; a value None keeps the world's x, y and
        heading and zeroes the velocities). Call after ``reset``: the history is rebuilt at this
        state at the next evaluation."""
        v = self._vehicle(prefix)
        d = self._base[v]
        idx = self._world_list(worlds)
        qpos, qvel = self.data.qpos.numpy(), self.data.qvel.numpy()
        if d.body3d is not None:
            self._place_3d(d, idx, qpos, qvel, x=x, y=y, yaw=yaw, vx=vx, vy=vy, omega=omega)
        else:
            self._set_planar(v, d, idx, qpos, qvel, x=x, y=y, yaw=yaw, vx=vx, vy=vy, omega=omega)
        if track_speeds is not None and d.sprockets[0] >= 0:
            vt = np.broadcast_to(np.asarray(track_speeds, float), (len(idx), 2))
            r_s = self._par[idx * self.nveh + v, layout.P_RS]
            qvel[idx, d.sprockets[0]] = vt[:, 0] / r_s
            qvel[idx, d.sprockets[1]] = vt[:, 1] / r_s
        with wp.ScopedDevice(self.device):
            self.data.qpos.assign(qpos)
            self.data.qvel.assign(qvel)

    def _place_3d(self, d, idx, qpos, qvel, **state) -> None:
        """The 3-D vehicle ``d`` set on the ground in ``worlds`` (``mj.placement.place``, as a
        scenario's initial state: the hull on the plane fitted under its wheels, the slides at 0),
        on the host, from each world's state (a value None keeps the world's: the CoG's x, y and
        heading, zero velocities)."""
        data = mujoco.MjData(self.model)
        adr = d.body3d.free_qpos[0]
        for k, w in enumerate(idx):
            data.qpos[:], data.qvel[:] = qpos[w], qvel[w]
            quat = qpos[w, adr + 3:adr + 7]
            now = {"x": qpos[w, adr], "y": qpos[w, adr + 1],
                   "yaw": 2.0 * np.arctan2(quat[3], quat[0]), "vx": 0.0, "vy": 0.0, "omega": 0.0}
            given = {key: now[key] if value is None else float(np.broadcast_to(value, idx.shape)[k])
                     for key, value in state.items()}
            placement.place(self.model, data, d, given["x"], given["y"], given["yaw"], given["vx"], given["vy"],
                            given["omega"])
            qpos[w], qvel[w] = data.qpos, data.qvel

    def _set_planar(self, v, d, idx, qpos, qvel, *, x, y, yaw, vx, vy, omega) -> None:
        """The planar hull's joints in ``worlds`` (``set_state``) and the batch's float64 pose."""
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
        with wp.ScopedDevice(self.device):
            self._pose.assign(pose)

    def set_parameters(self, worlds=None, prefix: str | None = None, **fields) -> None:
        """Per-world parameters of vehicle ``prefix`` in ``worlds`` (None: all), each a scalar for all
        or one value per world: the terrain (``friction``, ``shear_modulus``, ``motion_resistance``,
        or ``terrain=`` a ``Terrain``), the vehicle (``mass``, ``yaw_inertia``, ``cog_height``,
        ``pretension``, ``shoe_length``, ``shoe_width``, ``sensor``, ``sprocket_radius``, or
        ``vehicle=`` a ``physics.Vehicle`` of the same wheels and cells). Mass and yaw inertia go to
        MuJoCo Warp's hull too. v_eps follows each world's default unless the options set it. A 3-D
        hull takes the terrain only (its mass and running gear are the model's bodies: ValueError)."""
        v = self._vehicle(prefix)
        idx = self._world_list(worlds)
        if self._base[v].body3d is not None and set(fields) - set(TERRAIN_FIELDS) - {"terrain"}:
            raise ValueError(f"Batch.set_parameters: vehicle {self._base[v].prefix!r} has the 3-D hull (MODEL.md "
                             f"section 13), whose mass, geometry and running gear are the compiled model's bodies: "
                             f"per world it takes the terrain only ({', '.join(('terrain',) + TERRAIN_FIELDS)})")
        new = changed([self._worlds[w][v] for w in idx], fields)
        base = self._base[v]
        m = self.mjw_model
        mass, inertia, subtree = m.body_mass.numpy(), m.body_inertia.numpy(), m.body_subtreemass.numpy()
        packed: dict[str, np.ndarray] = {}         # worlds of the same parameters share one packing
        for w, wv in zip(idx, new):
            self._worlds[w][v] = wv
            key = repr((wv.decl.vehicle, wv.terrain, wv.options))
            if key not in packed:
                packed[key] = pack_row(self.model, wv, self._npar)
            self._par[w * self.nveh + v] = packed[key]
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
