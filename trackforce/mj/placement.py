"""Placing the 3-D vehicle (MODEL.md section 13) on the ground of its scene: ``place``.

The free joint gets the initial pose and velocity of a scenario's ``[initial]`` (x, y of the CoG
and the heading yaw in the world; vx, vy, omega in the hull frame), the hull set on the ground
under it: the ground's height is sampled under each road wheel (``ground.height``), a plane is
fitted through those points and the hull aligned with it (a tilted plane exactly), then raised
until no geom of the vehicle is in the ground (by MuJoCo's collision) but touching it. x and y stay as given. The suspension slides are at 0 (their
rest), every other joint keeps its qpos0.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from . import ground
from .declare import Declared


class PlacementError(ValueError):
    """There is no ground under the vehicle's wheels (the message says where)."""


def _frame(yaw: float, slope) -> np.ndarray:
    """The hull's axes (columns) for heading ``yaw`` [rad] on a plane z = a + b x + c y: x the
    heading projected vertically onto the plane, z the plane's upward normal."""
    _, b, c = slope
    h = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    h[2] = b * h[0] + c * h[1]
    x = h / np.linalg.norm(h)
    z = np.array([-b, -c, 1.0]) / math.sqrt(1.0 + b * b + c * c)
    return np.column_stack([x, np.cross(z, x), z])


def _wheel_ground(model, data, decl: Declared, centre, axes) -> np.ndarray:
    """(n, 3): world points of the ground under each wheel's contact point at rest."""
    body = decl.body3d
    out = []
    for rest in body.wheel_rest:
        foot = centre + axes @ (np.asarray(rest) - [0.0, 0.0, body.wheel_radius])
        z = ground.height(model, data, foot[0], foot[1])
        if z is None:
            raise PlacementError(f"no ground under the vehicle's wheel at x = {foot[0]:.3f} m, y = {foot[1]:.3f} m")
        out.append((foot[0], foot[1], z))
    return np.array(out)


def _sunk(model, data, wheel, radius: float) -> float:
    """How far [m] the sphere of ``radius`` centred at world point ``wheel`` must rise to clear the
    ground: the ground sampled under its centre and on rings at 0.5 and 0.9 of its radius."""
    worst = -math.inf
    for rho in (0.0, 0.5 * radius, 0.9 * radius):
        for k in range(8 if rho else 1):
            a = k * math.pi / 4
            z = ground.height(model, data, wheel[0] + rho * math.cos(a), wheel[1] + rho * math.sin(a))
            if z is not None:
                worst = max(worst, z + math.sqrt(radius**2 - rho**2) - wheel[2])
    return worst


def place(model: mujoco.MjModel, data: mujoco.MjData, decl: Declared, x: float, y: float, yaw: float,
          vx: float = 0.0, vy: float = 0.0, omega: float = 0.0) -> None:
    """Set the 3-D vehicle ``decl`` in ``data`` at CoG (x, y) [m], heading ``yaw`` [rad], on the
    ground (module docstring), moving at hull-frame (vx, vy) [m/s] and turning at ``omega``
    [rad/s] about its z axis. PlacementError where the wheels have no ground under them."""
    body = decl.body3d
    h = decl.vehicle.cog_height
    mujoco.mj_kinematics(model, data)
    slope = np.zeros(3)                       # the ground plane z = a + b x + c y under the wheels
    centre = np.array([x, y, 0.0])
    for _ in range(3):                        # the wheels' x, y move a little as the hull tilts
        pts = _wheel_ground(model, data, decl, centre, _frame(yaw, slope))
        a = np.column_stack([np.ones(len(pts)), pts[:, 0], pts[:, 1]])
        slope = np.linalg.lstsq(a, pts[:, 2], rcond=None)[0]
    axes = _frame(yaw, slope)
    normal = axes[:, 2]
    foot = np.array([x, y]) - h * normal[:2]  # the CoG is H above its foot on the plane, along the normal
    centre = np.array([x, y, slope[0] + slope[1] * foot[0] + slope[2] * foot[1] + h * normal[2]])
    lift = max(_sunk(model, data, centre + axes @ np.asarray(rest), body.wheel_radius) for rest in body.wheel_rest)
    centre[2] += max(0.0, lift)                            # no wheel sphere in the ground
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, axes.flatten())
    adr, vadr = body.free_qpos[0], body.free_dof[0]
    data.qpos[adr:adr + 3] = centre
    data.qpos[adr + 3:adr + 7] = quat
    data.qpos[list(body.wheel_qpos)] = 0.0
    _clear(model, data, decl)
    data.qvel[vadr:vadr + 3] = axes @ np.array([vx, vy, 0.0])
    data.qvel[vadr + 3:vadr + 6] = (0.0, 0.0, omega)     # a free joint's angular velocity is in its body's frame
    data.qvel[list(body.wheel_dof)] = 0.0
    mujoco.mj_kinematics(model, data)


def _clear(model, data, decl: Declared, tolerance: float = 1e-5) -> None:
    """Raise the placed vehicle until none of its geoms penetrates a world geom by more than
    ``tolerance`` [m], by MuJoCo's own collision (the rays only sample the ground). It is left
    touching (half the tolerance in), so MuJoCo finds the wheels' contacts from the first step on
    (the force stage's loads before the first constraint solve: ``plugin.contacts``)."""
    adr = decl.body3d.free_qpos[0]
    ours = set(range(model.nbody)) - {0}
    ours = {b for b in ours if _under(model, b, decl.hull)}
    for _ in range(8):
        mujoco.mj_fwdPosition(model, data)
        need = 0.0
        for c in data.contact[:data.ncon]:
            bodies = {int(model.geom_bodyid[c.geom1]), int(model.geom_bodyid[c.geom2])}
            if 0 in bodies and bodies & ours and c.dist < -tolerance:
                need = max(need, -c.dist / max(0.2, abs(float(c.frame[2]))))
        if need == 0.0:
            break
        data.qpos[adr + 2] += need - 0.5 * tolerance
    _touch(model, data, decl, tolerance)


_REACH = 0.05
"""[m] how far ``_touch`` looks for the ground below a wheel (``mj_geomDistance``'s distmax, which
it also returns for a pair it cannot measure)."""


def _touch(model, data, decl: Declared, tolerance: float) -> None:
    """Lower a vehicle that floats (the rays overshoot on a tilted or uneven ground) until its
    lowest wheel sphere is ``tolerance``/2 into the ground (``mj_geomDistance``, where MuJoCo
    measures it: planes, boxes, meshes; a heightfield it does not measure is left as placed)."""
    adr = decl.body3d.free_qpos[0]
    world = [g for g in range(model.ngeom) if model.geom_bodyid[g] == 0]
    fromto = np.zeros(6)
    for _ in range(4):
        mujoco.mj_kinematics(model, data)
        gap, vertical = math.inf, 1.0
        for w in decl.body3d.wheel_geom:
            for g in world:
                dist = mujoco.mj_geomDistance(model, data, int(w), int(g), _REACH, fromto)
                if dist < min(gap, _REACH):
                    gap = dist
                    step = fromto[3:] - fromto[:3]
                    norm = float(np.linalg.norm(step))
                    vertical = abs(step[2]) / norm if norm > 0.0 else 1.0
        if not math.isfinite(gap) or -tolerance < gap <= -0.25 * tolerance:
            return
        data.qpos[adr + 2] -= (gap + 0.5 * tolerance) / max(0.2, vertical)


def _under(model, body: int, root: int) -> bool:
    while body not in (0, root):
        body = model.body_parentid[body]
    return body == root
