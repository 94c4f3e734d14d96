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

from . import shapes
from .checks import SIDES

CIRCLE_POINTS = 36
"""Points per wheel of the belt's outline: 10 degree steps, within 1.4 mm of the circle for
r = 0.3 m."""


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


def belt_loop(geometry, side: str, wheel_z: np.ndarray) -> np.ndarray:
    """(m, 2) closed pitch line in x-z of the belt round the road wheels (axles at x =
    ``wheel_x_<side>``, z = ``wheel_z`` (n,)) and the end wheels."""
    t = belt_thickness(geometry)
    r_w = float(geometry.gear3d.wheel_radius)
    xs = wheel_rest(geometry, side)[:, 0]
    circles = [(x, z, r_w - 0.5 * t) for x, z in zip(xs, wheel_z)]
    circles += [(x, z, r - 0.5 * t) for x, z, r in end_wheels(geometry, side)]
    return shapes.hull_of_circles(circles, CIRCLE_POINTS)


def belt_links(geometry, side: str, wheel_z: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Centres (N, count, 3) and pitch angles (N, count) [rad about y] of ``count`` belt links
    spaced evenly along the loop round the wheels at heights ``wheel_z`` (N, n)."""
    y = float(getattr(geometry, f"y_{side}"))
    centres = np.empty((wheel_z.shape[0], count, 3))
    angles = np.empty((wheel_z.shape[0], count))
    for k, z in enumerate(wheel_z):
        xz, a = shapes.spaced(belt_loop(geometry, side, z), count)
        centres[k, :, 0], centres[k, :, 1], centres[k, :, 2] = xz[:, 0], y, xz[:, 1]
        angles[k] = a
    return centres, angles


def link_count(geometry, side: str) -> int:
    """The number of belt links: about half a shoe length apart round the loop at rest."""
    loop = belt_loop(geometry, side, wheel_rest(geometry, side)[:, 2])
    length = float(np.sum(np.hypot(*np.diff(loop, axis=0).T)))
    return max(8, int(round(length / (0.5 * float(geometry.shoe_length)))))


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
