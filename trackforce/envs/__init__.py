"""Gymnasium environments of tracked vehicles (the extra ``trackforce[gym]``).

    import gymnasium, trackforce.envs                  # importing registers the ids
    env = gymnasium.make("trackforce/Waypoints-v0")    # or "trackforce/Terrain-v0"
    envs = gymnasium.make_vec("trackforce/Waypoints-v0", num_envs=64)   # one compiled step for all 64

**Waypoints-v0**: drive the vehicle (default ``paper``, the 13.2 t vehicle of Table 1) through
``waypoints`` (4) waypoints in order on flat ground, reaching each within ``reach`` B (0.75 of the
tread B = 2.24 m: 1.68 m), the last one ending the episode. Per ``reset(seed=...)`` the start
heading is uniform and each leg is 4-7 B long (9-16 m), turned from the one before by up to
+-90 deg; every waypoint lies within 30 B (67 m) of the start, where the vehicle starts at rest.
**Terrain-v0**: the same task for the 3-D hull (MODEL.md section 13) on a heightfield drawn per
episode, 26 B square (58 m): four Gaussian hills or hollows of up to +-0.6 B (1.3 m) and 3-5 B
wide, under egg-crate bumps of up to 0.04 B (9 cm) at 1.5-3 B; three waypoints of 3-5 B legs
within 9 B of the centre; leaving the field (2 B from its edge) ends the episode.

**Options** (``gymnasium.make(id, **options)``; ``config.OPTIONS``): ``vehicle`` ("paper",
"m113", "ugv" or an MJCF path with ``max_speed``), ``drivetrain`` ("kinematic": track speeds,
"servo": sprocket velocity servos, "torque": sprocket torques), ``frame_skip`` (physics steps per
action; default 0.1 s of the vehicle's time step: 100 at 1 ms), ``terrain`` (mu, K, f_r: a
``trackforce.Terrain``, or a dict whose values are numbers or (low, high) ranges drawn per
episode, for domain randomisation; default: the vehicle's own), ``waypoints``, ``leg``,
``turn_deg``, ``area``, ``reach``, ``max_speed`` [m/s], ``time_limit`` [s] (default: the longest
route at a quarter of ``max_speed``; paper: 42 s), ``rewards`` (a dict of ``config.Rewards``'
weights) and, for Terrain-v0, ``ground`` (a dict of ``config.Ground``'s fields). The vector
environment (``make_vec``) also takes ``autoreset_mode``, ``backend`` ("cpu", the default: each
vehicle in its own MjData stepped by MuJoCo's C ``mj_step`` on ``threads`` threads; "warp": all of
them as the worlds of one ``trackforce.warp.Batch`` on the Warp ``device``, float32, Waypoints-v0
only: ``warp_batch``) and ``threads`` (cpu) or ``device`` (warp).

**Action**: ``Box(-1, 1, (2,), float32)``, (right, left): x ``max_speed`` (6 m/s for paper and
m113, 0.6 m/s for ugv) of commanded track speed, or with ``drivetrain="torque"`` x r_s m g / 2 of
sprocket torque [N m]. Values outside [-1, 1] are clipped.

**Observation**: ``Box`` of float32 (``task.OBSERVATION``, ``task.OBSERVATION_3D``): vx, vy
[m/s] (hull frame), omega [rad/s], vt_right, vt_left [m/s] (track speeds), the target waypoint
and the one after it in the hull frame [m] (x ahead, y to the left), the distance to the target
[m], the share of waypoints still to reach and of time left [-]; Terrain-v0 adds roll, pitch
[rad], vz [m/s] and the ground's height at the target over the ground under the CoG [m].

**Reward** per step (``config.Rewards``; each term in ``info`` as ``reward_<term>``): progress,
the distance to the target closed in the step over B; waypoint, +1 per waypoint reached; effort,
-0.01 (a_right^2 + a_left^2); slip, -E_slip / (m g B), the energy the shoes dissipate slipping
over the step; failure, -10 on a rollover, a divergence or leaving the ground. **Ends**:
terminated on reaching the last waypoint (``info["is_success"]``) or a failure
(``info["stop"]``: "rollover", "diverged", "off_ground"), truncated at the time limit.

Also here: ``PurePursuit`` (a scripted controller: ``baseline``), ``RecordEpisodes`` (a rerun
recording per episode: ``recorder``), rendering (``render_mode="rgb_array"``: ``render``), and
``sb3`` (Stable-Baselines3's view of the vector environment).
"""

from __future__ import annotations

try:
    import gymnasium
except ImportError as err:   # the extra is missing: one line that says what to install
    raise ImportError("trackforce.envs needs gymnasium: pip install 'trackforce[gym]'") from err

from .baseline import PurePursuit
from .env import TerrainEnv, TrackedEnv, WaypointsEnv
from .recorder import RecordEpisodes
from .vector import TerrainVectorEnv, TrackedVectorEnv, WaypointsVectorEnv

IDS = {
    "trackforce/Waypoints-v0": ("trackforce.envs.env:WaypointsEnv", "trackforce.envs.vector:WaypointsVectorEnv"),
    "trackforce/Terrain-v0": ("trackforce.envs.env:TerrainEnv", "trackforce.envs.vector:TerrainVectorEnv"),
}
"""The registered ids: id -> (entry point, vector entry point)."""


def register() -> None:
    """Register ``IDS`` with Gymnasium (done on import; again only if an id is missing)."""
    for env_id, (entry, vector) in IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=entry, vector_entry_point=vector)


register()

__all__ = ["IDS", "PurePursuit", "RecordEpisodes", "TerrainEnv", "TerrainVectorEnv", "TrackedEnv",
           "TrackedVectorEnv", "WaypointsEnv", "WaypointsVectorEnv", "register"]
