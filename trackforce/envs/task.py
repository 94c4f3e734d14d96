"""The waypoint task of N environments: episodes drawn per seed, observations, rewards, ends.

``Episodes`` keeps every environment's episode (its waypoints, the target, the step count) and
turns a ``Batch``'s step into the Gymnasium step's results, for all N at once with NumPy's
elementwise arithmetic (the same bits for one environment as for many). The single and the
vector environment share it; only who owns the random generators differs.

An episode (``reset``): the terrain (mu, K, f_r) drawn if the ``terrain`` option has ranges,
then Terrain-v0's heightfield, then the start heading, uniform in [-pi, pi), then the waypoints:
leg by leg, each leg's length uniform in ``leg`` x B and its direction turned from the previous
one (the first: from the start heading) uniformly within +-``turn_deg``; a route leaving the
``area`` (a disc of ``area`` x B about the start) is drawn again. The vehicle starts at rest at
the origin. All draws come from the environment's generator, in this order.
"""

from __future__ import annotations

import math

import numpy as np

from . import kernel
from .batch import Batch
from .config import Rewards
from .world import World

OBSERVATION = (
    ("vx", "m/s", "forward velocity of the CoG in the hull frame"),
    ("vy", "m/s", "leftward velocity of the CoG in the hull frame"),
    ("omega", "rad/s", "yaw rate (counter-clockwise positive)"),
    ("vt_right", "m/s", "right track speed (the command, or r_s times the sprocket's speed)"),
    ("vt_left", "m/s", "left track speed"),
    ("target_x", "m", "the target waypoint ahead of the CoG, hull frame"),
    ("target_y", "m", "the target waypoint to the left of the CoG, hull frame"),
    ("next_x", "m", "the waypoint after the target, hull frame (the target again if it is the last)"),
    ("next_y", "m", "the waypoint after the target, hull frame"),
    ("distance", "m", "distance from the CoG to the target"),
    ("remaining", "-", "waypoints still to reach, the target included, over the route's count"),
    ("time_left", "-", "time left over the time limit"),
)
"""Waypoints-v0's observation, in order: (name, unit, meaning)."""
OBSERVATION_3D = OBSERVATION + (
    ("roll", "rad", "roll of the hull (positive: the left side up)"),
    ("pitch", "rad", "pitch of the hull (positive: the nose down)"),
    ("vz", "m/s", "vertical velocity of the hull"),
    ("target_dz", "m", "height of the ground at the target over the ground under the CoG"),
)
"""Terrain-v0's observation: Waypoints-v0's, then these."""
INFO = ("is_success", "waypoint", "distance", "stop", "slip_energy", "time",
        *(f"reward_{t}" for t in Rewards.TERMS))
"""The keys of every ``info`` (reset's too): whether the last waypoint was reached, the index of
the target, the distance to it [m], why the episode ended early ("" none, "rollover", "diverged",
"off_ground"), the step's slip energy [J], the simulated time [s], and each reward term."""
STOPS = ("", "rollover", "diverged", "off_ground")


class Episodes:
    """The episodes of ``batch``'s environments (state arrays over its n environments)."""

    def __init__(self, world: World, batch: Batch):
        self.world, self.batch = world, batch
        c, n = world.config, batch.n
        self.config = c
        self.n_obs = len(OBSERVATION_3D if world.body3d else OBSERVATION)
        self.max_steps = max(1, math.ceil(c.episode_time(world.tread) / world.period - 1e-9))
        self.waypoints = np.zeros((n, c.waypoints, 2))
        self.heights = np.zeros((n, c.waypoints))
        self.surfaces = [None] * n
        self.target = np.zeros(n, np.int64)
        self.steps = np.zeros(n, np.int64)
        self.distance = np.zeros(n)
        self.terrains = [world.base_terrain] * n
        self.low, self.high = self._bounds()

    def _bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The observation's bounds (float32; observations are clipped to them): speeds within
        4 ``max_speed`` (the yaw rate within 8 ``max_speed`` / B), positions within the area plus
        twice the distance ``max_speed`` covers in the time limit, the shares in [0, 1], roll and
        pitch in [-pi, pi], heights within twice the heightfield's range."""
        w, c = self.world, self.config
        v = 4.0 * c.speed
        far = c.area * w.tread + 2.0 * c.speed * c.episode_time(w.tread)
        high = [v, v, 2.0 * v / w.tread, v, v, far, far, far, far, far, 1.0, 1.0]
        low = [-h for h in high[:9]] + [0.0, 0.0, 0.0]
        if w.body3d:
            dz = 4.0 * w.zmax
            high += [math.pi, math.pi, v, dz]
            low += [-math.pi, -math.pi, -v, -dz]
        return np.array(low, np.float32), np.array(high, np.float32)

    # -- reset -------------------------------------------------------------------------------------
    def reset(self, i: int, rng) -> np.ndarray:
        """Draw environment i's next episode from ``rng`` and put its vehicle at the start; returns
        its first observation (the info is ``info(i)``)."""
        w, c, b = self.world, self.config, self.world.tread
        terrain = c.terrain.draw(rng, w.base_terrain)     # draws only for the ranges
        if terrain != self.terrains[i]:
            self.batch.set_terrain(i, terrain)
            self.terrains[i] = terrain
        if w.ground is not None:
            self.surfaces[i] = w.draw_ground(rng)
            self.batch.set_ground(i, self.surfaces[i])
        yaw = float(rng.uniform(-math.pi, math.pi))
        self.waypoints[i] = self._route(rng, yaw, b)
        if w.ground is not None:
            self.heights[i] = w.ground_height(self.surfaces[i], self.waypoints[i, :, 0], self.waypoints[i, :, 1])
        self.batch.place(i, 0.0, 0.0, yaw)
        self.target[i] = 0
        self.steps[i] = 0
        self.batch.observe(i)
        f = self.batch.features[i]
        self.distance[i] = math.sqrt((self.waypoints[i, 0, 0] - f[kernel.F_X]) ** 2
                                     + (self.waypoints[i, 0, 1] - f[kernel.F_Y]) ** 2)
        return self._observation(np.array([i]))[0]

    def _route(self, rng, yaw: float, b: float) -> np.ndarray:
        c = self.config
        turn = math.radians(c.turn_deg)
        for _ in range(1000):
            heading, p, out = yaw, np.zeros(2), []
            for _ in range(c.waypoints):
                heading += rng.uniform(-turn, turn)
                p = p + rng.uniform(*c.leg) * b * np.array([math.cos(heading), math.sin(heading)])
                out.append(p)
            route = np.array(out)
            if np.all(np.hypot(route[:, 0], route[:, 1]) <= c.area * b):
                return route
        raise ValueError(f"no route of {c.waypoints} legs of {c.leg[0]:g}-{c.leg[1]:g} B fits an area of {c.area:g} B")

    # -- step --------------------------------------------------------------------------------------
    def ctrl(self, actions: np.ndarray) -> np.ndarray:
        """The track actuators' ctrl (n, 2) of actions (n, 2) in [-1, 1] (clipped to it)."""
        return np.clip(np.asarray(actions, dtype=np.float64), -1.0, 1.0) * self.world.action_scale

    def step(self, actions: np.ndarray, idx: np.ndarray):
        """After ``batch.advance`` of the environments ``idx``: their (obs, reward, terminated,
        truncated) and the reward terms (dict of arrays), for those environments in order."""
        w, c, r = self.world, self.config, self.config.rewards
        f = self.batch.features[idx]
        a = np.clip(np.asarray(actions, dtype=np.float64)[idx], -1.0, 1.0)
        self.steps[idx] += 1
        wp = self.waypoints[idx, self.target[idx]]
        dx, dy = wp[:, 0] - f[:, kernel.F_X], wp[:, 1] - f[:, kernel.F_Y]
        dist = np.sqrt(dx * dx + dy * dy)
        progress = r.progress * (self.distance[idx] - dist) / w.tread
        reached = dist <= c.reach * w.tread
        last = self.target[idx] == c.waypoints - 1
        success = reached & last
        self.target[idx] = np.where(reached & ~last, self.target[idx] + 1, self.target[idx])
        stop = self.batch.stop[idx].copy()
        if w.ground is not None:
            edge = w.half_size - w.ground.margin * w.tread
            off = (np.abs(f[:, kernel.F_X]) > edge) | (np.abs(f[:, kernel.F_Y]) > edge)
            stop = np.where((stop == kernel.NO_STOP) & off, len(STOPS) - 1, stop)
        failed = stop != kernel.NO_STOP
        terms = {
            "progress": np.where(np.isfinite(progress), progress, 0.0),
            "waypoint": r.waypoint * reached,
            "effort": -r.effort * (a[:, 0] * a[:, 0] + a[:, 1] * a[:, 1]),
            "slip": -r.slip * self.batch.slip_energy[idx] / (w.mass * 9.81 * w.tread),
            "failure": -r.failure * failed,
        }
        terms["slip"] = np.where(np.isfinite(terms["slip"]), terms["slip"], 0.0)
        reward = terms["progress"] + terms["waypoint"] + terms["effort"] + terms["slip"] + terms["failure"]
        wp = self.waypoints[idx, self.target[idx]]
        self.distance[idx] = np.sqrt((wp[:, 0] - f[:, kernel.F_X]) ** 2 + (wp[:, 1] - f[:, kernel.F_Y]) ** 2)
        terminated = success | failed
        truncated = ~terminated & (self.steps[idx] >= self.max_steps)
        self._last = {"stop": stop, "success": success, "terms": terms, "idx": idx}
        return self._observation(idx), reward, terminated, truncated

    # -- what the agent sees -------------------------------------------------------------------------
    def _observation(self, idx: np.ndarray) -> np.ndarray:
        c = self.config
        f = self.batch.features[idx]
        x, y, cs, sn = f[:, kernel.F_X], f[:, kernel.F_Y], f[:, kernel.F_COS], f[:, kernel.F_SIN]
        t = self.target[idx]
        nxt = np.minimum(t + 1, c.waypoints - 1)

        def hull(points):
            dx, dy = points[:, 0] - x, points[:, 1] - y
            return cs * dx + sn * dy, -sn * dx + cs * dy

        tx, ty = hull(self.waypoints[idx, t])
        nx, ny = hull(self.waypoints[idx, nxt])
        cols = [f[:, kernel.F_VX], f[:, kernel.F_VY], f[:, kernel.F_OMEGA], f[:, kernel.F_VT_RIGHT],
                f[:, kernel.F_VT_LEFT], tx, ty, nx, ny, np.sqrt(tx * tx + ty * ty),
                (c.waypoints - t) / c.waypoints, 1.0 - self.steps[idx] / self.max_steps]
        if self.world.body3d:
            under = f[:, kernel.F_Z] - self.world.decl.vehicle.cog_height
            cols += [f[:, kernel.F_ROLL], f[:, kernel.F_PITCH], f[:, kernel.F_VZ], self.heights[idx, t] - under]
        obs = np.stack(cols, axis=1)
        obs = np.where(np.isfinite(obs), obs, 0.0)        # a diverged state ends the episode; its obs stay finite
        return np.clip(obs.astype(np.float32), self.low, self.high)

    def info(self, i: int, k: int | None = None) -> dict:
        """Environment i's info (INFO's keys, Python scalars); ``k``: its position in the last
        ``step``'s ``idx`` (None: a reset's info, every reward term 0)."""
        out = {"is_success": False, "waypoint": int(self.target[i]), "distance": float(self.distance[i]),
               "stop": "", "slip_energy": 0.0, "time": float(self.steps[i] * self.world.period)}
        if k is not None:
            last = self._last
            out["is_success"] = bool(last["success"][k])
            out["stop"] = STOPS[int(last["stop"][k])]
            out["slip_energy"] = float(self.batch.slip_energy[i])
        for term in Rewards.TERMS:
            out[f"reward_{term}"] = 0.0 if k is None else float(self._last["terms"][term][k])
        return out
