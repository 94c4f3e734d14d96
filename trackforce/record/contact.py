"""Where the 3-D vehicle's road wheels touch the ground, for drawing (MODEL.md section 13): the
contact point and the ground's normal under each wheel sphere, from the ground description
(``trackforce.mj.ground_shapes.Ground``: numpy only, no MuJoCo).

For a sphere of radius r at c and each ground geom the wheels meet (``touches``), the point p
of the geom's surface nearest to c and the outward normal n there (so c = p + (d + r) n, d the
gap: < 0 in contact); the geom with the smallest gap is the wheel's ground. Planes, boxes,
spheres, capsules and cylinders are exact; a heightfield's surface is the bilinear one through
its grid (MuJoCo collides with the grid's triangles: within a few millimetres for cells of a
few centimetres), its nearest point found by a narrowing pattern search; an ellipsoid's point is
the radial one (approximate); a mesh's is the nearest point of its triangles. The force
stage uses MuJoCo's own contacts; these points only place the arrows.
"""

from __future__ import annotations

import numpy as np

HFIELD_PATTERN = 9
HFIELD_STEPS = 3
"""A heightfield's nearest point: ``HFIELD_STEPS`` searches over ``HFIELD_PATTERN`` squared
surface points, each a quarter as wide as the last (``_hfield``): to about 1/300 of the wheel
radius."""
MAX_GAP = 0.5
"""m: a wheel farther than this from every ground geom has no contact point (its arrows are then
drawn in the hull's plane under it)."""
MESH_CHUNK = 64
"""Wheel centres per block of a mesh search (only the triangles near the block are tested)."""


def touch_points(ground, centres: np.ndarray, radius: float):
    """Contact points (M, 3), ground normals (M, 3) and found (M,) bool for wheel spheres of
    ``radius`` [m] at ``centres`` (M, 3), world frame [m]; ``found`` is False where no ground geom
    comes within ``MAX_GAP`` of a wheel (off a finite plane or heightfield, no ground at all)."""
    c = np.asarray(centres, dtype=np.float64).reshape(-1, 3)
    best = np.full(c.shape[0], np.inf)
    points, normals = np.zeros_like(c), np.zeros_like(c)
    for g in () if ground is None else ground.geoms:
        if not g.touches:
            continue
        if g.kind == "mesh":
            gap, p, n = _mesh(g, c, radius)
        else:
            q = (c - g.pos) @ g.rot                      # the centres in the geom's frame
            gap, p, n = _LOCAL[g.kind](g, q, radius)
            p, n = g.pos + p @ g.rot.T, n @ g.rot.T
        better = gap < best
        best[better], points[better], normals[better] = gap[better], p[better], n[better]
    return points, normals, best <= MAX_GAP


def _unit(v: np.ndarray) -> np.ndarray:
    norm = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(norm > 0.0, norm, 1.0)


def _away(q: np.ndarray, p: np.ndarray, inside_normal: np.ndarray, r: float):
    """(gap, p, n) for surface points p nearest to q, the normal from p to q (``inside_normal``
    where q lies on the surface or inside it)."""
    d = q - p
    dist = np.linalg.norm(d, axis=1)
    out = dist > 1e-12
    n = np.where(out[:, None], _unit(d), inside_normal)
    return np.where(out, dist, -dist) - r, p, n


def _plane(g, q, r):
    n = np.tile([0.0, 0.0, 1.0], (q.shape[0], 1))
    p = q * [1.0, 1.0, 0.0]
    gap = q[:, 2] - r
    for axis in (0, 1):
        if g.size[axis] > 0.0:
            gap = np.where(np.abs(q[:, axis]) <= g.size[axis], gap, np.inf)
    return gap, p, n


def surface(g, x: np.ndarray, y: np.ndarray):
    """A heightfield's bilinear surface at its local (x, y): height above its frame [m], the
    slopes dz/dx, dz/dy, and whether (x, y) lies on the field."""
    h = g.heights
    nrow, ncol = h.shape
    rx, ry = float(g.size[0]), float(g.size[1])
    dx, dy = 2.0 * rx / max(ncol - 1, 1), 2.0 * ry / max(nrow - 1, 1)
    inside = (np.abs(x) <= rx) & (np.abs(y) <= ry)
    u = np.clip((x + rx) / dx, 0.0, ncol - 1.000001)
    v = np.clip((y + ry) / dy, 0.0, nrow - 1.000001)
    j, i = np.floor(u).astype(int), np.floor(v).astype(int)
    j1, i1 = np.minimum(j + 1, ncol - 1), np.minimum(i + 1, nrow - 1)
    fu, fv = u - j, v - i
    h00, h01, h10, h11 = (h[i, j].astype(np.float64), h[i, j1].astype(np.float64),
                          h[i1, j].astype(np.float64), h[i1, j1].astype(np.float64))
    z = (h00 * (1 - fu) + h01 * fu) * (1 - fv) + (h10 * (1 - fu) + h11 * fu) * fv
    sx = ((h01 - h00) * (1 - fv) + (h11 - h10) * fv) / dx
    sy = ((h10 - h00) * (1 - fu) + (h11 - h01) * fu) / dy
    return z, sx, sy, inside


def hfield_normal(g, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """(M, 3): a heightfield's normal at local (x, y) from the central differences of its
    bilinear surface over one cell (smooth across the grid lines, where the bilinear slopes jump;
    second order in the cell size)."""
    nrow, ncol = g.heights.shape
    dx, dy = 2.0 * float(g.size[0]) / max(ncol - 1, 1), 2.0 * float(g.size[1]) / max(nrow - 1, 1)
    sx = (surface(g, x + 0.5 * dx, y)[0] - surface(g, x - 0.5 * dx, y)[0]) / dx
    sy = (surface(g, x, y + 0.5 * dy)[0] - surface(g, x, y - 0.5 * dy)[0]) / dy
    return _unit(np.column_stack([-sx, -sy, np.ones_like(sx)]))


def _hfield(g, q, r):
    """The nearest point of the bilinear surface: the best of a 9 x 9 pattern of surface points
    round the centre's foot (+- max(r, 2 cells)), then twice of a pattern a quarter as wide round
    the best (a sphere in a trough narrower than itself touches it twice: the nearer side wins)."""
    cell = 2.0 * float(g.size[0]) / max(g.heights.shape[1] - 1, 1)
    half = max(r, 2.0 * cell)
    offsets = np.linspace(-1.0, 1.0, HFIELD_PATTERN)
    du, dv = (a.ravel() for a in np.meshgrid(offsets, offsets))
    x, y = q[:, 0].copy(), q[:, 1].copy()
    for _ in range(HFIELD_STEPS):
        cx, cy = x[:, None] + half * du, y[:, None] + half * dv
        z, _, _, inside = surface(g, cx, cy)
        d2 = (cx - q[:, :1]) ** 2 + (cy - q[:, 1:2]) ** 2 + (z - q[:, 2:3]) ** 2
        best = np.argmin(np.where(inside, d2, np.inf), axis=1)
        rows = np.arange(q.shape[0])
        x, y = cx[rows, best], cy[rows, best]
        half *= 2.0 / (HFIELD_PATTERN - 1)
    z, _, _, inside = surface(g, x, y)
    n = hfield_normal(g, x, y)
    p = np.column_stack([x, y, z])
    below = (q[:, 2] < z)                                    # a centre under the surface
    gap = np.linalg.norm(q - p, axis=1) * np.where(below, -1.0, 1.0) - r
    return np.where(inside, gap, np.inf), p, n


def _box(g, q, r):
    s = g.size[:3]
    rows = np.arange(q.shape[0])
    depth = s - np.abs(q)                                 # inside: > 0 on every axis
    axis = np.argmin(depth, axis=1)                       # the nearest face's
    sign = np.where(q[rows, axis] < 0.0, -1.0, 1.0)
    face = np.zeros_like(q)
    face[rows, axis] = sign
    gap, p, n = _away(q, np.clip(q, -s, s), face, r)
    inside = np.all(depth > 0.0, axis=1)
    p[inside] = q[inside]
    p[inside, axis[inside]] = sign[inside] * s[axis[inside]]
    gap = np.where(inside, -depth.min(axis=1) - r, gap)
    return gap, p, n


def _round(q, centre, radius, r):
    """A sphere of ``radius`` about ``centre`` (M, 3)."""
    n = _unit(q - centre)
    n[np.linalg.norm(q - centre, axis=1) <= 1e-12] = (0.0, 0.0, 1.0)
    p = centre + radius * n
    return np.linalg.norm(q - centre, axis=1) - radius - r, p, n


def _sphere(g, q, r):
    return _round(q, np.zeros_like(q), float(g.size[0]), r)


def _capsule(g, q, r):
    axis = np.zeros_like(q)
    axis[:, 2] = np.clip(q[:, 2], -g.size[1], g.size[1])
    return _round(q, axis, float(g.size[0]), r)


def _cylinder(g, q, r):
    radius, half = float(g.size[0]), float(g.size[1])
    rho = np.hypot(q[:, 0], q[:, 1])
    scale = np.where(rho > radius, radius / np.where(rho > 0.0, rho, 1.0), 1.0)
    p = np.column_stack([q[:, 0] * scale, q[:, 1] * scale, np.clip(q[:, 2], -half, half)])
    radial = _unit(np.column_stack([q[:, 0], q[:, 1], np.zeros_like(rho)]))
    radial[rho <= 1e-12] = (1.0, 0.0, 0.0)
    lid = np.column_stack([np.zeros_like(rho), np.zeros_like(rho), np.where(q[:, 2] < 0.0, -1.0, 1.0)])
    to_side = radius - rho < half - np.abs(q[:, 2])        # inside: the side is nearer than a lid
    gap, p, n = _away(q, p, np.where(to_side[:, None], radial, lid), r)
    inside = (rho < radius) & (np.abs(q[:, 2]) < half)
    side = inside & to_side
    p[side, :2] = radius * radial[side, :2]
    top = inside & ~to_side
    p[top, 2] = half * lid[top, 2]
    return np.where(inside, -np.minimum(radius - rho, half - np.abs(q[:, 2])) - r, gap), p, n


def _ellipsoid(g, q, r):
    s = g.size[:3]
    scale = np.linalg.norm(q / s, axis=1)
    p = q / np.where(scale > 0.0, scale, 1.0)[:, None]
    n = _unit(p / s ** 2)
    return np.einsum("ij,ij->i", q - p, n) - r, p, n


_LOCAL = {"plane": _plane, "hfield": _hfield, "box": _box, "sphere": _sphere, "capsule": _capsule,
          "cylinder": _cylinder, "ellipsoid": _ellipsoid}


def _mesh(g, c, r):
    """Nearest points of a mesh's triangles (world frame), the centres in blocks along x, each
    block against the triangles whose boxes come within r + 1 m of it (all of them when none
    does: a centre far from the mesh)."""
    gap = np.full(c.shape[0], np.inf)
    points, normals = np.zeros_like(c), np.zeros_like(c)
    tri = np.asarray(g.vertices, dtype=np.float64)[g.faces]          # (F, 3, 3)
    lo, hi = tri.min(axis=1), tri.max(axis=1)
    order = np.argsort(c[:, 0], kind="stable")
    for start in range(0, c.shape[0], MESH_CHUNK):
        idx = order[start:start + MESH_CHUNK]
        block = c[idx]
        reach = r + 1.0
        near = np.all((hi >= block.min(axis=0) - reach) & (lo <= block.max(axis=0) + reach), axis=1)
        p = _nearest_on_triangles(block, tri[near] if near.any() else tri)
        gap[idx], points[idx], normals[idx] = _away(block, p, np.tile([0.0, 0.0, 1.0], (idx.size, 1)), r)
    return gap, points, normals


def _nearest_on_triangles(p: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """(m, 3): the nearest point to each of ``p`` (m, 3) on any of the triangles ``tri`` (F, 3, 3):
    the projection onto a triangle's plane where it falls inside, else the nearest point of its
    edges."""
    a, b, c = (tri[None, :, k, :] for k in range(3))
    q = p[:, None, :]
    normal = np.cross(b - a, c - a)
    nn = _dot(normal, normal)
    flat = nn <= 1e-24
    proj = q - (_dot(q - a, normal) / np.where(flat, 1.0, nn))[..., None] * normal
    inside = np.repeat(~flat, p.shape[0], axis=0)
    for u, v in ((a, b), (b, c), (c, a)):
        inside &= _dot(np.cross(v - u, proj - u), normal) >= 0.0
    best = np.where(inside[..., None], proj, np.inf)
    dist = np.where(inside, np.linalg.norm(q - proj, axis=-1), np.inf)
    for u, v in ((a, b), (b, c), (c, a)):
        e = v - u
        t = np.clip(_dot(q - u, e) / np.maximum(_dot(e, e), 1e-24), 0.0, 1.0)
        s = u + t[..., None] * e
        d = np.linalg.norm(q - s, axis=-1)
        closer = d < dist
        dist = np.where(closer, d, dist)
        best = np.where(closer[..., None], s, best)
    pick = np.argmin(dist, axis=1)
    return best[np.arange(p.shape[0]), pick]


def _dot(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return (u * v).sum(axis=-1)
