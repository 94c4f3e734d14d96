"""The vector environment's Warp backend: N vehicles as the N worlds of one ``trackforce.warp.Batch``
(MuJoCo Warp, the force stage as Warp kernels), behind the interface of the CPU ``batch.Batch``.

``WarpBatch.advance`` sets every world's ctrl, steps all of them ``frame_skip`` times through the
batch's recorded graphs (``Batch.record_steps``: every physics step's row, copied to the host
every 16 steps), and reads the final state once (``Batch.outputs``); the slip energy and the stop
come from every step's row exactly as the CPU kernel sums them (``kernel.summarise``). Resets are
per world: ``Batch.reset`` and ``set_state`` (the pose), ``set_parameters`` (an episode's terrain).

What differs from the CPU backend (``tests/test_envs_warp.py``):
- MuJoCo Warp integrates in float32: trajectories agree to float32's rounding, not bit for bit.
- Every world steps all ``frame_skip`` steps: a world that stops (rollover, divergence) in the
  middle of a step goes on to its end (the CPU stops there), so the terminal observation is that
  of the step's end; the slip energy and ``valid_rows`` stop at the stop as on the CPU. Worlds
  that are about to be reset (NEXT_STEP) are stepped too, and then reset.
- The Warp batch has no engine plugin (its row's ``plugin_status`` is reported as OK) and no
  MuJoCo warnings: a divergence is the force stage's status (the row's ``status`` 2) alone.
"""

from __future__ import annotations

import numpy as np

from . import kernel
from .batch import Outputs
from .world import World

_FEATURES = ((kernel.F_X, "x"), (kernel.F_Y, "y"), (kernel.F_YAW, "yaw"), (kernel.F_VX, "vx"), (kernel.F_VY, "vy"),
             (kernel.F_OMEGA, "omega"), (kernel.F_VT_RIGHT, "vt_right"), (kernel.F_VT_LEFT, "vt_left"))
"""The planar features that are columns of the row (F_COS, F_SIN from yaw; F_Z, roll, pitch, vz 0)."""


class WarpBatch(Outputs):
    """``n`` environments of ``world`` as the worlds of one ``trackforce.warp.Batch`` on ``device``
    (a Warp device name, None: Warp's default): ``batch.Batch``'s attributes and methods
    (``valid_rows``: up to each world's stop).

    ValueError (naming the option) for what one MuJoCo Warp model of N worlds cannot run:
    Terrain-v0's heightfield drawn per episode per environment.
    """

    def __init__(self, world: World, n: int, device=None):
        if world.ground is not None:
            raise ValueError("option backend='warp' does not run Terrain-v0: its heightfield is drawn per episode "
                             "per environment, and the worlds of one MuJoCo Warp model share one (use backend='cpu')")
        from .. import warp        # the extra warp: WarpUnavailable (an ImportError) says how to install it

        self.world = world
        self.n = n
        try:
            self.sim = warp.Batch(world.spec, n, device)
        except ValueError as e:
            raise ValueError(f"option backend='warp': {e}") from None
        if self.sim.columns() != list(world.columns[:-1]):
            raise ValueError("option backend='warp': the Warp batch's row differs from the plugin's")
        self.device = self.sim.device
        self.threads = 1
        Outputs.__init__(self, world, n)

    # -- per episode ---------------------------------------------------------------------------------
    def set_terrain(self, i: int, terrain) -> None:
        """World i's terrain (mu, K, f_r: a ``Terrain``) from its next step on."""
        self.sim.set_parameters(worlds=[i], terrain=terrain)

    def set_ground(self, i: int, surface: np.ndarray) -> None:
        raise ValueError("option backend='warp' has no heightfield per environment")

    def place(self, i: int, x: float, y: float, yaw: float) -> None:
        """Reset world i and put its vehicle's CoG at rest at (x, y) [m], heading ``yaw`` [rad]."""
        self.sim.reset([i])
        self.sim.set_state([i], x=x, y=y, yaw=yaw)

    def observe(self, i: int) -> None:
        """Fill ``features[i]`` from world i's current state without stepping it: from its float32
        qpos, qvel and ctrl on the host as the CPU kernel computes them (an evaluation of the force
        stage here would build the track's history at this ctrl, not at the first step's)."""
        d = self.sim.data
        state = [np.asarray(a.numpy()[i], float) for a in (d.qpos, d.qvel, d.ctrl)]
        kernel.state_features(*state, self.world.index, self.world.real, self.features[i])
        self.nrows[i] = 0

    # -- stepping ------------------------------------------------------------------------------------
    def advance(self, ctrl: np.ndarray, active: np.ndarray) -> None:
        """Step every world ``frame_skip`` times, the active ones with ctrl (n, 2) [track actuators'
        units]; the outputs of the active ones (``batch.Batch.advance``)."""
        idx = np.flatnonzero(active)
        if idx.size == 0:
            return
        self.sim.set_ctrl(np.asarray(ctrl, float)[idx], worlds=idx)
        rec = self.sim.record_steps(self.world.frame_skip)[:, :, 0]        # (steps, n, columns)
        rows = np.zeros((self.n, self.world.frame_skip, self.rows.shape[2]))
        rows[:, :, :-1] = rec.transpose(1, 0, 2)                             # plugin_status: 0, OK
        nrows, energy, stop = np.zeros(self.n, np.int64), np.zeros(self.n), np.zeros(self.n, np.int64)
        w = self.world
        kernel.summarise(rows, w.index, w.shoe_x, w.shoe_y, w.timestep, nrows, energy, stop)
        self.rows[idx], self.nrows[idx], self.slip_energy[idx], self.stop[idx] = \
            rows[idx], nrows[idx], energy[idx], stop[idx]
        self._read_features(idx)

    def _read_features(self, idx: np.ndarray) -> None:
        """``features[idx]`` from the batch's row of the current state (its float64 pose)."""
        cols = self.sim.outputs()
        f = self.features
        for k, name in _FEATURES:
            f[idx, k] = cols[name][idx]
        f[idx, kernel.F_COS], f[idx, kernel.F_SIN] = np.cos(f[idx, kernel.F_YAW]), np.sin(f[idx, kernel.F_YAW])
        f[idx, kernel.F_YAW] = np.arctan2(f[idx, kernel.F_SIN], f[idx, kernel.F_COS])
        f[idx, kernel.F_Z] = f[idx, kernel.F_ROLL] = f[idx, kernel.F_PITCH] = f[idx, kernel.F_VZ] = 0.0

    def close(self) -> None:
        """Nothing to stop (the batch's arrays go with it)."""

