"""The M113's whole-vehicle mass properties from Project Chrono's parts (mjcf/m113/README.md).

    python tools/m113_mass_properties.py          # the parts table, the composite, the hull-frame numbers

Every number is Chrono's (projectchrono/chrono at 7689fbc02d12c5419fa6acad8791100fd89979dd,
src/chrono_models/vehicle/m113/, file:line beside each), in Chrono's chassis frame: x forward,
y left, z up, origin at the sprocket centre. The track shoes are spread evenly along their
loop: the outline round sprocket, road wheels and idler at the shoes' mid-thickness (Chrono
builds the same loop and lets the upper run sag, which this ignores: a few mm on the CoG).
"""

from __future__ import annotations

import math

import numpy as np

TRACK_Y = 1.0795                                            # M113_Vehicle.cpp:329
CHASSIS = (7819.24, (-2.006, 0.0, 0.406), (13983.08, 27287.61, 28805.57))   # M113_Chassis.cpp:35-38
ROAD_WHEEL = (35.56, (1.14, 2.16, 1.14), 0.305)             # M113_RoadWheel.cpp:35-37
WHEEL_X = {"left": (-0.655, -1.322, -1.989, -2.656, -3.322),   # M113_TrackAssemblySinglePin.cpp:38-40
           "right": (-0.740, -1.407, -2.074, -2.740, -3.407)}  # M113_TrackAssemblySinglePin.cpp:41-43
WHEEL_Z = -0.215                                            # M113_TrackAssemblySinglePin.cpp:39
ARM = (75.26, (0.37, 0.77, 0.77), (0.144, -0.12, 0.067))    # M113_Suspension.cpp:29-30, 114 (y inward)
IDLER = ((-3.95, -0.12), 0.255)                             # M113_TrackAssemblySinglePin.cpp:37; M113_IdlerWheel.cpp:37
IDLER_WHEEL = (25.76, (0.618, 1.12, 0.618))                 # M113_IdlerWheel.cpp:35-36
IDLER_CARRIER = (10.0, (0.04, 0.04, 0.04), (0.0, -0.1, 0.0))  # M113_Idler.cpp:34-35, 81 (y inward)
SPROCKET = (27.68, (0.646, 0.883, 0.646), 0.245)            # M113_SprocketSinglePin.cpp:38-39, 46 (RA)
SHOE = (18.02, (0.22, 0.04, 0.25), 0.06, 0.0375)            # M113_TrackShoeSinglePin.cpp:35-36, 33, 42
SHOES = {"left": 63, "right": 64}                           # M113_TrackAssemblySinglePin.cpp:64, 73
PIVOT = (0.288, 0.134)                                      # ARM_CHASSIS - ARM_WHEEL (x, z), M113_Suspension.cpp:120
TORSION = (2.5e4, -1e4)                                     # k [N m/rad], preload t [N m], M113_Suspension.cpp:34, 36
G = 9.81


def droop(load: float) -> tuple[float, float, float]:
    """The arm's angle theta [rad] (0: Chrono's design position, > 0 wheel up) at which the torsion
    spring t - k theta (M113_Suspension.cpp:48) balances the ground's push ``load`` [N] on the
    wheel, and the wheel centre's (dx, dz) [m] from the design position (the pivot fixed)."""
    rx, rz = -PIVOT[0], -PIVOT[1]                           # pivot -> wheel
    theta = 0.0
    for _ in range(100):
        c, s_ = math.cos(theta), math.sin(theta)
        lever = -(rx * c - rz * s_)                          # the wheel's horizontal distance behind the pivot
        theta = (TORSION[1] + load * lever) / TORSION[0]
    c, s_ = math.cos(theta), math.sin(theta)
    # a rotation by theta about +y takes (x, z) to (x cos + z sin, -x sin + z cos)
    return theta, rx * c + rz * s_ - rx, -rx * s_ + rz * c - rz


def _cross(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def _loop(side: str, dx: float = 0.0, dz: float = 0.0, points: int = 4000):
    """Points (x, z) evenly spaced along the shoes' loop (their mid-thickness) of one track, the
    road wheels moved by (dx, dz) from the design position, and the loop's length [m]."""
    half = SHOE[2] / 2
    circles = [(0.0, 0.0, SPROCKET[2] + SHOE[3])]          # the pins on the sprocket's pitch circle
    circles += [(x + dx, WHEEL_Z + dz, ROAD_WHEEL[2] + half) for x in WHEEL_X[side]]
    circles.append((*IDLER[0], IDLER[1] + half))
    a = np.linspace(0.0, 2 * np.pi, 720, endpoint=False)
    pts = np.vstack([np.column_stack([x + r * np.cos(a), z + r * np.sin(a)]) for x, z, r in circles])
    pts = pts[np.lexsort((pts[:, 1], pts[:, 0]))]

    def half_hull(p):
        out = []
        for q in p:
            while len(out) >= 2 and _cross(out[-1] - out[-2], q - out[-2]) <= 0:
                out.pop()
            out.append(q)
        return out

    hull = np.array(half_hull(pts)[:-1] + half_hull(pts[::-1])[:-1])
    hull = np.vstack([hull, hull[:1]])
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(hull, axis=0).T))])
    at = (np.arange(points) + 0.5) * s[-1] / points
    return np.column_stack([np.interp(at, s, hull[:, 0]), np.interp(at, s, hull[:, 1])]), s[-1]


def parts(rest: bool = True):
    """(name, count, mass each, CoM (x, y, z), principal inertia each) of every part; ``rest``:
    the road wheels where the torsion springs hold them under an even share of the weight
    (``droop``), else at Chrono's design position."""
    wx, wz = droop(total_mass() * G / 10 - ROAD_WHEEL[0] * G)[1:] if rest else (0.0, 0.0)
    out = [("chassis", 1, CHASSIS[0], CHASSIS[1], CHASSIS[2])]
    for side, sign in (("left", 1.0), ("right", -1.0)):
        y = sign * TRACK_Y
        for x in WHEEL_X[side]:
            out.append((f"road wheel {side}", 1, ROAD_WHEEL[0], (x + wx, y, WHEEL_Z + wz), ROAD_WHEEL[1]))
            dx, dy, dz = ARM[2]            # the arm's CoM, halfway along the arm: it moves by half the wheel's
            out.append((f"arm {side}", 1, ARM[0], (x + dx + wx / 2, y + sign * dy, WHEEL_Z + dz + wz / 2), ARM[1]))
        out.append((f"idler wheel {side}", 1, IDLER_WHEEL[0], (IDLER[0][0], y, IDLER[0][1]), IDLER_WHEEL[1]))
        out.append((f"idler carrier {side}", 1, IDLER_CARRIER[0],
                    (IDLER[0][0], y + sign * IDLER_CARRIER[2][1], IDLER[0][1]), IDLER_CARRIER[1]))
        out.append((f"sprocket {side}", 1, SPROCKET[0], (0.0, y, 0.0), SPROCKET[1]))
        loop, _ = _loop(side, wx, wz)
        idx = np.linspace(0, len(loop), SHOES[side], endpoint=False).astype(int)
        for x, z in loop[idx]:
            out.append((f"shoe {side}", 1, SHOE[0], (float(x), y, float(z)), SHOE[1]))
    return out


def total_mass() -> float:
    """[kg] the parts' masses, summed."""
    per_side = 5 * (ROAD_WHEEL[0] + ARM[0]) + IDLER_WHEEL[0] + IDLER_CARRIER[0] + SPROCKET[0]
    return CHASSIS[0] + 2 * per_side + (SHOES["left"] + SHOES["right"]) * SHOE[0]


def composite(rest: bool = True):
    """Total mass [kg], CoM (x, y, z) [m, Chrono frame] and inertia about it [kg m^2] (3x3)."""
    ps = parts(rest)
    m = np.array([p[2] for p in ps])
    r = np.array([p[3] for p in ps])
    total = m.sum()
    com = (m[:, None] * r).sum(axis=0) / total
    inertia = np.zeros((3, 3))
    for (_, _, mi, ri, ii), d in zip(ps, r - com):
        inertia += np.diag(ii) + mi * (d @ d * np.eye(3) - np.outer(d, d))
    return total, com, inertia


def main() -> None:
    groups: dict[str, list] = {}
    for name, _, m, r, _ in parts():
        key = name.replace(" left", "").replace(" right", "")
        groups.setdefault(key, []).append((m, r))
    print("| part | count | mass each [kg] | total [kg] | mean z at rest [m] |")
    print("|---|---:|---:|---:|---:|")
    for key, items in groups.items():
        ms = np.array([m for m, _ in items])
        zs = np.array([r[2] for _, r in items])
        print(f"| {key} | {len(items)} | {ms[0]:g} | {ms.sum():.2f} | {np.average(zs, weights=ms):.3f} |")
    load = total_mass() * G / 10 - ROAD_WHEEL[0] * G
    theta, wx, wz = droop(load)
    print(f"\nper wheel {load:.0f} N: arm at {theta:.3f} rad, wheel moved ({wx:.4f}, {wz:.4f}) m from the design position")
    for rest in (False, True):
        total, com, inertia = composite(rest)
        ground = WHEEL_Z + (wz if rest else 0.0) - ROAD_WHEEL[2] - SHOE[2]
        print(f"{'at rest' if rest else 'design position'}: total {total:.2f} kg; CoM ({com[0]:.4f}, {com[1]:.4f}, "
              f"{com[2]:.4f}) m; ground z = {ground:.4f} m; H = {com[2] - ground:.4f} m")
        print("  inertia about the CoM [kg m^2]:", np.array2string(inertia, precision=1, suppress_small=True).replace("\n", ""))
    for side in ("left", "right"):
        length = _loop(side, wx, wz)[1]
        print(f"{side} shoe loop at rest {length:.3f} m against {SHOES[side]} x 0.154 = {SHOES[side] * 0.154:.3f} m")
    print("hull frame (origin at the CoM at rest):")
    for side in ("right", "left"):
        print(f"  wheel_x {side}", [round(x + wx - com[0], 4) for x in WHEEL_X[side]],
              f"y {(TRACK_Y if side == 'left' else -TRACK_Y) - com[1]:.4f}")
    print(f"  sprocket (x, z) = ({-com[0]:.4f}, {-com[2]:.4f}); idler ({IDLER[0][0] - com[0]:.4f}, "
          f"{IDLER[0][1] - com[2]:.4f}); driver (x, y) = ({-com[0]:.4f}, {0.5 - com[1]:.4f})")


if __name__ == "__main__":
    main()
