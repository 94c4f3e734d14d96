"""N vehicles, each in its own MjModel copy and MjData, stepped together: ``Batch``.

The single environment is a batch of one and the vector environment a batch of N: both step
through the same compiled ``kernel.advance``, so their trajectories are the same bit for bit.
Each environment keeps its MjData from step to step (the track history in the plugin state,
the contact solver's warm start, everything MuJoCo keeps), so an episode steps exactly as
``mujoco.mj_step`` would step it; nothing is copied in or out per call but the ctrl, the rows
of the plugin sensor and the final state's features.

Why not ``mujoco.rollout``: its MjData are per-thread scratch, so each call would copy every
vehicle's 65 kB state in and its final state out (``state`` records every step: 6.5 MB per
vehicle for a control period of 100 steps), and the warm start of a continuing episode would be
lost between calls.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

import mujoco
import numpy as np

from ..mj.plugin import fields
from ..mj.plugin.report import status
from . import kernel
from .world import PREFIX, World

_NWARNING = int(mujoco.mjtWarning.mjNWARNING)


class PluginInactive(RuntimeError):
    """The engine plugin applied no force to a vehicle (its status says why): not a task outcome."""


class Outputs:
    """What a step of ``n`` environments of ``world`` reports (``Batch``'s attributes, the Warp
    backend's too): ``rows`` (n, frame_skip, ncol), ``nrows``, ``features``, ``slip_energy`` [J],
    ``stop``."""

    def __init__(self, world: World, n: int):
        self.rows = np.zeros((n, world.frame_skip, len(world.columns)))
        self.nrows = np.zeros(n, np.int64)
        self.features = np.zeros((n, kernel.FEATURES))
        self.slip_energy = np.zeros(n)
        self.stop = np.zeros(n, np.int64)

    def valid_rows(self, i: int) -> np.ndarray:
        """Environment i's rows of its last step (a view): one per physics step that ran."""
        return self.rows[i, :self.nrows[i]]


class Batch(Outputs):
    """``n`` environments of ``world``: their models, data, and the outputs of the last step.

    ``threads`` (None: one per core this process may use) threads step a contiguous share of
    the environments each, every one in one call of the compiled ``kernel.advance`` that
    releases the GIL (Python threads, not numba's: on a busy machine a spinning thread pool lost
    half the throughput).

    Attributes after ``advance``: ``rows`` (n, frame_skip, ncol) every physics step's plugin row
    (valid up to ``nrows``), ``features`` (n, kernel.FEATURES) of the final states,
    ``slip_energy`` (n,) [J] and ``stop`` (n,) (``kernel.NO_STOP`` ...).
    """

    def __init__(self, world: World, n: int, threads: int | None = None):
        self.world = world
        self.n = n
        cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
        self.threads = max(1, min(n, cores if threads is None else int(threads)))
        bounds = np.linspace(0, n, self.threads + 1).round().astype(int)
        self._shares = [slice(int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:])]
        self._pool = ThreadPoolExecutor(self.threads - 1) if self.threads > 1 else None
        self.models = [world.copy() for _ in range(n)]
        self.datas = [mujoco.MjData(m) for m in self.models]
        addr = lambda xs: np.array(xs, dtype=np.int64)          # noqa: E731
        self._models = addr([m._address for m in self.models])
        self._datas = addr([d._address for d in self.datas])
        self._ctrl = addr([d.ctrl.ctypes.data for d in self.datas])
        self._sens = addr([d.sensordata.ctypes.data for d in self.datas])
        self._qpos = addr([d.qpos.ctypes.data for d in self.datas])
        self._qvel = addr([d.qvel.ctypes.data for d in self.datas])
        self._warn = addr([d._address + fields.DATA["warning"] for d in self.datas])
        Outputs.__init__(self, world, n)

    def set_terrain(self, i: int, terrain) -> None:
        """Environment i's terrain (mu, K, f_r: a ``Terrain``) from its next step on."""
        self.world.set_terrain(self.models[i], terrain)

    def set_ground(self, i: int, surface: np.ndarray) -> None:
        """Environment i's heightfield (``World.draw_ground``'s surface; Terrain-v0)."""
        self.world.set_ground(self.models[i], surface)

    def place(self, i: int, x: float, y: float, yaw: float) -> None:
        """Reset environment i and put its vehicle's CoG at rest at (x, y) [m], heading ``yaw`` [rad]."""
        self.world.place(self.models[i], self.datas[i], x, y, yaw)

    def observe(self, i: int) -> None:
        """Fill ``features[i]`` from environment i's current state without stepping it."""
        active = np.zeros(self.n, bool)
        active[i] = True
        self._call(active, np.zeros((self.n, 2)), 0)
        self.nrows[i] = 0

    def advance(self, ctrl: np.ndarray, active: np.ndarray) -> None:
        """Step the active environments ``frame_skip`` times with ctrl (n, 2) [track actuators'
        units]; PluginInactive if a vehicle got no force from the plugin."""
        self._call(active, ctrl, self.world.frame_skip)
        bad = np.flatnonzero(self.stop < 0)
        if bad.size:
            i = int(bad[0])
            raise PluginInactive(f"environment {i}: the engine plugin applied no force: "
                                 f"{status(self.models[i], self.datas[i], PREFIX)}")

    def _call(self, active, ctrl, nstep) -> None:
        w = self.world
        if nstep == 0:       # the final-state features alone: keep the actuators' ctrl as they are
            ctrl = np.array([[d.ctrl[w.decl.actuators[0]], d.ctrl[w.decl.actuators[1]]] for d in self.datas])
        active = np.ascontiguousarray(active, bool)
        ctrl = np.ascontiguousarray(ctrl, float)

        def share(s: slice) -> None:
            kernel.advance(self._models[s], self._datas[s], self._ctrl[s], self._sens[s], self._qpos[s],
                           self._qvel[s], self._warn[s], _NWARNING, active[s], ctrl[s], nstep, w.row_adr, w.index,
                           w.real, w.shoe_x, w.shoe_y, self.rows[s], self.nrows[s], self.features[s],
                           self.slip_energy[s], self.stop[s])

        shares = [s for s in self._shares if active[s].any()]
        if self._pool is None or len(shares) <= 1:
            for s in shares:
                share(s)
            return
        futures = [self._pool.submit(share, s) for s in shares[1:]]
        share(shares[0])
        for f in futures:
            f.result()

    def close(self) -> None:
        """Stop the threads (the environments stay usable on the calling thread)."""
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None
