"""A scripted controller for the waypoint tasks: ``PurePursuit``, the baseline a policy is held to.

Pure pursuit of the target waypoint (Coulter 1992) steered through the track-speed difference of
a skid-steered vehicle: the arc through the target tangent to the heading has curvature
kappa = 2 y / (x^2 + y^2) (x, y: the target in the hull frame); the vehicle drives it at a speed
that falls with the heading error (cos of it, at least ``slow``, and turns on the spot when the
target is behind it), yaw rate omega = kappa v, tracks at v -+ omega B / 2 x ``slip_gain`` (a
skid-steered vehicle needs more track-speed difference than the kinematic one: its tracks slip).
With ``drivetrain="torque"`` a proportional loop on the observed track speeds turns those speeds
into torques. It reads only the observation.
"""

from __future__ import annotations

import numpy as np

from .task import OBSERVATION

_COL = {name: k for k, (name, _, _) in enumerate(OBSERVATION)}


class PurePursuit:
    """``policy(obs) -> action`` for one observation (n_obs,) or a batch (N, n_obs).

    Args:
      env: the environment (single or vector, wrapped or not) whose vehicle it drives.
      cruise: the speed on a straight [share of max_speed].
      slow: the least speed while turning [share of cruise].
      slip_gain: the track-speed difference over the kinematic one [-].
      torque_gain: the torque drivetrain's loop gain [share of the torque limit per share of max_speed].
    """

    def __init__(self, env, cruise: float = 0.7, slow: float = 0.25, slip_gain: float = 1.5,
                 torque_gain: float = 4.0):
        world = env.unwrapped.world if hasattr(env, "unwrapped") else env.world
        self.tread = world.tread
        self.max_speed = world.config.speed
        self.torque = world.config.drivetrain == "torque"
        self.cruise, self.slow, self.slip_gain, self.torque_gain = cruise, slow, slip_gain, torque_gain

    def __call__(self, obs) -> np.ndarray:
        obs = np.asarray(obs, dtype=np.float64)
        one = obs.ndim == 1
        o = obs[None, :] if one else obs
        x, y = o[:, _COL["target_x"]], o[:, _COL["target_y"]]
        r2 = np.maximum(x * x + y * y, 1e-9)
        cos_err = x / np.sqrt(r2)
        v = self.cruise * self.max_speed * np.maximum(cos_err, self.slow)
        kappa = 2.0 * y / r2
        omega = kappa * v
        behind = cos_err < 0.0
        spin = 0.5 * self.cruise * self.max_speed / (0.5 * self.tread)
        v = np.where(behind, 0.0, v)
        omega = np.where(behind, np.sign(y + 1e-12) * spin, omega)
        half = 0.5 * self.tread * self.slip_gain * omega
        speeds = np.stack([v + half, v - half], axis=1)
        biggest = np.maximum(np.abs(speeds).max(axis=1, keepdims=True) / self.max_speed, 1.0)
        speeds = speeds / biggest                     # keep the ratio of the two tracks at the limit
        if self.torque:
            vt = np.stack([o[:, _COL["vt_right"]], o[:, _COL["vt_left"]]], axis=1)
            action = self.torque_gain * (speeds - vt) / self.max_speed
        else:
            action = speeds / self.max_speed
        action = np.clip(action, -1.0, 1.0).astype(np.float32)
        return action[0] if one else action
