"""The running gear of a tracked vehicle as drawn in a recording, in the body frame [m].

Pure geometry (no rerun): what ``drawing`` logs and what the tests compare with the declared
geometry. Frames as in MODEL.md section 1 (x forward, y left, z up, origin at the CoG); the
ground is the plane z = -H (H = ``cog_height``).

Per track (``gear``): the road wheels of the declared radius (``geometry.wheel_radius``, else
``fallback_wheel_radius``) with their axles at x = ``wheel_x_<side>``, z = -H + r_w, so they
stand on the ground; a drive sprocket in front of the front wheel and an idler behind the rear
wheel, both of the declared sprocket radius r_s (``geometry.sprocket_radius``, else 0.8 r_w),
axles at z = -H + r_w + r_s/2; and the belt, the loop round all of them (the convex hull of the
wheels, MODEL.md section 3: the shoe under each road wheel is the loaded one), of thickness
``belt_thickness``: its pitch line runs at r_s round sprocket and idler and at r_w - t/2 under
the road wheels, so its ground run lies on the ground. The belt is drawn ``belt_width`` wide:
the declared shoe width pw, or 0.15 × the tread B when pw is narrower (the paper's pw = 56 mm is
the contact width of a 400 mm shoe, MODEL.md section 3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .checks import SIDES

SPROCKET_CLEARANCE = 0.05
"""m: gap between the drive sprocket (idler) and the front (rear) road wheel."""
FENDER_CLEARANCE = 0.05
"""m: gap between a belt and the hull's side."""


@dataclass(frozen=True)
class Gear:
    """One track's running gear as drawn (body frame, m)."""

    y: float                     # track centre line
    ground: float                # z of the ground, -H
    wheel_x: np.ndarray          # road-wheel axles, front to rear (the declared shoe centres)
    wheel_radius: float          # r_w, declared
    sprocket: tuple[float, float]  # (x, z) of the drive sprocket's axle (front)
    idler: tuple[float, float]     # (x, z) of the idler's axle (rear)
    sprocket_radius: float       # r_s, declared (pitch radius)
    belt_thickness: float        # t
    belt_width: float
    loop: np.ndarray             # (m, 2) closed pitch line of the belt in the x-z plane
    idler_radius: float | None = None   # the idler's pitch radius when it differs from r_s

    @property
    def wheel_z(self) -> float:
        """z of the road-wheel axles: -H + r_w."""
        return self.ground + self.wheel_radius

    @property
    def belt_length(self) -> float:
        """m: length of the belt's pitch line."""
        return float(np.sum(np.hypot(*np.diff(self.loop, axis=0).T)))



def fallback_wheel_radius(geometry) -> float:
    """m: road-wheel radius when the geometry declares none: 0.4 × the closest wheel spacing, at
    most 0.3 m and at most half the CoG height (when it is not 0: no load transfer)."""
    xs = sorted(float(x) for side in SIDES for x in getattr(geometry, f"wheel_x_{side}"))
    gaps = [b - a for a, b in zip(xs, xs[1:]) if b - a > 1e-9]
    r = 0.4 * min(gaps) if gaps else 0.3
    h = float(geometry.cog_height)
    return min(r, 0.3, 0.5 * h) if h > 0.0 else min(r, 0.3)


def wheel_radius(geometry) -> float:
    """m: the declared road-wheel radius (``geometry.wheel_radius``), else the fallback."""
    r = getattr(geometry, "wheel_radius", None)
    return fallback_wheel_radius(geometry) if r is None else float(r)


def sprocket_radius(geometry) -> float:
    """m: the declared sprocket radius r_s (``geometry.sprocket_radius``), else 0.8 r_w."""
    r = getattr(geometry, "sprocket_radius", None)
    return 0.8 * wheel_radius(geometry) if r is None else float(r)


def tread(geometry) -> float:
    """B = y_left - y_right [m]."""
    return float(geometry.y_left) - float(geometry.y_right)


def belt_width(geometry) -> float:
    """m: the drawn belt width, pw or 0.15 B when pw is narrower."""
    return max(float(geometry.shoe_width), 0.15 * tread(geometry))


def gear(geometry, side: str) -> Gear:
    """The running gear of track ``side`` ("right" or "left")."""
    xs = np.asarray(getattr(geometry, f"wheel_x_{side}"), dtype=np.float64)
    ground = -float(geometry.cog_height)
    r_w, r_s = wheel_radius(geometry), sprocket_radius(geometry)
    t = min(0.05, 0.2 * r_w)
    z_w = ground + r_w
    ends = getattr(geometry, "track_ends", None)
    if ends is not None:        # declared (tf_track_ends): the track runs outside those wheels
        sprocket, idler = (float(ends[0]), float(ends[1])), (float(ends[3]), float(ends[4]))
        r_s, r_i = float(ends[2]) + 0.5 * t, float(ends[5]) + 0.5 * t
    else:
        z_s = z_w + 0.5 * r_s
        dx = math.sqrt(max((r_w + r_s + SPROCKET_CLEARANCE) ** 2 - (z_s - z_w) ** 2, 0.0))
        sprocket, idler = (float(xs.max()) + dx, z_s), (float(xs.min()) - dx, z_s)
        r_i = r_s
    circles = [(x, z_w, r_w - 0.5 * t) for x in xs] + [(*sprocket, r_s), (*idler, r_i)]
    return Gear(float(getattr(geometry, f"y_{side}")), ground, xs, r_w, sprocket, idler, r_s, t,
                belt_width(geometry), _hull_of_circles(circles), r_i)


def _hull_of_circles(circles, points_per_circle: int = 72) -> np.ndarray:
    """Closed convex outline (m+1, 2) round circles (x, z, r), counter-clockwise in x-z
    (Andrew's monotone chain over points on the circles)."""
    a = np.linspace(0.0, 2.0 * np.pi, points_per_circle, endpoint=False)
    pts = np.vstack([np.column_stack([x + r * np.cos(a), z + r * np.sin(a)]) for x, z, r in circles])
    pts = sorted(map(tuple, pts.tolist()))

    def half(points):
        out = []
        for p in points:
            while len(out) >= 2 and _turn(out[-2], out[-1], p) <= 0.0:
                out.pop()
            out.append(p)
        return out

    loop = half(pts)[:-1] + half(pts[::-1])[:-1]
    return np.array(loop + loop[:1])


def _turn(o, a, b) -> float:
    """z of (a - o) x (b - o): > 0 when o, a, b turn counter-clockwise."""
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def links(g: Gear, pitch: float) -> tuple[np.ndarray, np.ndarray]:
    """Centres (k, 2) in x-z and pitch angles (k,) [rad, about body y] of the belt's links,
    spaced about ``pitch`` [m] apart along the pitch line."""
    seg = np.diff(g.loop, axis=0)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(seg[:, 0], seg[:, 1]))])
    k = max(8, int(round(s[-1] / pitch)))
    at = (np.arange(k) + 0.5) * s[-1] / k
    x = np.interp(at, s, g.loop[:, 0])
    z = np.interp(at, s, g.loop[:, 1])
    i = np.clip(np.searchsorted(s, at) - 1, 0, seg.shape[0] - 1)
    angle = np.arctan2(-seg[i, 1], seg[i, 0])   # a rotation by angle about y turns x onto the tangent
    return np.column_stack([x, z]), angle


def hull_box(geometry) -> tuple[np.ndarray, np.ndarray]:
    """Centre (3,) and half sizes (3,) of the hull as drawn: the declared ``hull_size`` length
    and height, from 1.5 r_w above the ground, between the belts (at most the declared width,
    so that both belts show from above and from the side)."""
    length, width, height = (float(v) for v in geometry.hull_size)
    g = gear(geometry, "right")
    bottom = g.ground + 1.5 * g.wheel_radius
    inner = min(width, tread(geometry) - g.belt_width - 2.0 * FENDER_CLEARANCE)
    y = 0.5 * (float(geometry.y_left) + float(geometry.y_right))
    return (np.array([0.0, y, bottom + 0.5 * height]),
            np.array([0.5 * length, 0.5 * inner, 0.5 * height]))
