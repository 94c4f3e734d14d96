"""The 3-D vehicle's running gear as drawn (MODEL.md section 13), in the hull frame [m]: pure
geometry, like ``shapes`` for the planar one.

The hull frame is the model's: origin at the CoG at rest, x forward, y left, z up; the road
wheels' centres are their rest positions (``geometry.gear3d.wheel_rest``) moved up by their
deflection (the ``deflection_<side>_<i>`` columns, + up towards the hull). Each track's belt is
the loop round its road wheels and its two end wheels (``gear3d.track_ends``: the track loop's
front and rear wheels, between which the noses run), its outer face on the wheels' rims: its
pitch line at r - t/2 round every wheel of radius r (t the belt's thickness, as ``shapes``), so
under a wheel its ground face is where the wheel sphere meets the ground.
"""

from __future__ import annotations

import numpy as np

from .checks import SIDES

LOOP_POINTS = 360
"""Directions in which the belt's loop is traced (``belt_loops``): 1 degree apart."""


def wheel_count(geometry, side: str) -> int:
    return len(getattr(geometry, f"wheel_x_{side}"))


def wheel_rest(geometry, side: str) -> np.ndarray:
    """(n, 3): the road wheels' centres of track ``side`` at zero deflection."""
    rest = np.asarray(geometry.gear3d.wheel_rest, dtype=np.float64)
    n_right = wheel_count(geometry, "right")
    return rest[:n_right] if side == "right" else rest[n_right:]


def wheel_centres(geometry, side: str, deflection: np.ndarray) -> np.ndarray:
    """(N, n, 3): the road wheels' centres for deflections (N, n) [m]."""
    rest = wheel_rest(geometry, side)
    out = np.repeat(rest[None, :, :], deflection.shape[0], axis=0)
    out[:, :, 2] += deflection
    return out


def belt_thickness(geometry) -> float:
    """t [m], as ``shapes.gear`` draws it: min(0.05, 0.2 r_w)."""
    return min(0.05, 0.2 * float(geometry.gear3d.wheel_radius))


def end_wheels(geometry, side: str) -> np.ndarray:
    """(2, 3): (x, z, r) of the track's front and rear end wheels."""
    e = geometry.gear3d.track_ends[SIDES.index(side)]
    return np.array([e[:3], e[3:]], dtype=np.float64)


def belt_loops(geometry, side: str, wheel_z: np.ndarray) -> np.ndarray:
    """(N, LOOP_POINTS + 1, 2): closed pitch lines in x-z, counter-clockwise, of the belt round
    the road wheels (axles at x = ``wheel_x_<side>``, z = ``wheel_z`` (N, n)) and the end wheels.

    The loop is the convex hull of the wheels' pitch circles, traced by its support points: in
    each of ``LOOP_POINTS`` directions u the farthest point c + r u of any circle. Where the
    farthest circle changes, the line jumps straight from one to the next: the belt's free run
    along their common tangent (within r (1 - cos(half a step)), 0.01 mm for r = 0.3 m)."""
    t = belt_thickness(geometry)
    r_w = float(geometry.gear3d.wheel_radius)
    ends = end_wheels(geometry, side)
    n = wheel_z.shape[1]
    x = np.concatenate([wheel_rest(geometry, side)[:, 0], ends[:, 0]])
    r = np.concatenate([np.full(n, r_w), ends[:, 2]]) - 0.5 * t
    z = np.concatenate([wheel_z, np.broadcast_to(ends[:, 1], (wheel_z.shape[0], 2))], axis=1)
    a = np.linspace(0.0, 2.0 * np.pi, LOOP_POINTS, endpoint=False)
    ca, sa = np.cos(a), np.sin(a)
    reach = x[None, :, None] * ca + z[:, :, None] * sa + r[None, :, None]     # (N, circles, directions)
    far = np.argmax(reach, axis=1)
    loop = np.stack([x[far] + r[far] * ca, np.take_along_axis(z, far, axis=1) + r[far] * sa], axis=-1)
    return np.concatenate([loop, loop[:, :1]], axis=1)


def belt_links(geometry, side: str, wheel_z: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Centres (N, count, 3) and pitch angles (N, count) [rad about y] of ``count`` belt links
    spaced evenly along the loop round the wheels at heights ``wheel_z`` (N, n), each at the
    middle of its share of the loop's length, turned along the loop there."""
    loop = belt_loops(geometry, side, wheel_z)
    seg = np.diff(loop, axis=1)
    s = np.concatenate([np.zeros((loop.shape[0], 1)), np.cumsum(np.hypot(seg[..., 0], seg[..., 1]), axis=1)], axis=1)
    at = (np.arange(count) + 0.5)[None, :] * s[:, -1:] / count
    i = np.clip((s[:, None, :] <= at[:, :, None]).sum(axis=-1) - 1, 0, seg.shape[1] - 1)
    s0 = np.take_along_axis(s, i, axis=1)
    d = np.take_along_axis(seg, i[..., None], axis=1)
    f = (at - s0) / np.maximum(np.hypot(d[..., 0], d[..., 1]), 1e-12)
    xz = np.take_along_axis(loop, i[..., None], axis=1) + f[..., None] * d
    centres = np.stack([xz[..., 0], np.full_like(f, float(getattr(geometry, f"y_{side}"))), xz[..., 1]], axis=-1)
    return centres, np.arctan2(-d[..., 1], d[..., 0])


def belt_length(geometry, side: str) -> float:
    """m: the belt's pitch line at rest."""
    loop = belt_loops(geometry, side, wheel_rest(geometry, side)[None, :, 2])[0]
    return float(np.sum(np.hypot(*np.diff(loop, axis=0).T)))


def link_count(geometry, side: str) -> int:
    """The number of belt links: about half a shoe length apart round the loop at rest."""
    return max(8, int(round(belt_length(geometry, side) / (0.5 * float(geometry.shoe_length)))))


def noses(geometry) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The nose capsules as rerun draws capsules: (translations (4, 3): one end's centre,
    quaternions (4, 4) x y z w, lengths (4,) between the ends' centres, radii (4,))."""
    start, quats, lengths, radii = [], [], [], []
    for centre, (w, x, y, z), half, radius in geometry.gear3d.noses:
        axis = rotate(np.array([w, x, y, z]), np.array([0.0, 0.0, 1.0]))
        start.append(np.asarray(centre) - half * axis)
        quats.append([x, y, z, w])
        lengths.append(2.0 * half)
        radii.append(radius)
    return np.array(start), np.array(quats), np.array(lengths), np.array(radii)


def rotate(q_wxyz: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``v`` (3,) turned by the unit quaternion ``q`` (w, x, y, z)."""
    w, u = q_wxyz[0], q_wxyz[1:]
    return v + 2.0 * np.cross(u, np.cross(u, v) + w * v)
