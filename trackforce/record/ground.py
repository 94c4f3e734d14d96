"""The ground under a 3-D vehicle, drawn once (static) in the world frame: ``world/ground/<geom>``.

From the ground description (``trackforce.mj.ground_shapes.Ground``; its geoms MuJoCo's viewer
shows), logged when the recording is complete, since a plane without size and a large
heightfield are drawn round the run's paths (their bounds, ``GROUND_MARGIN`` beyond):

- a plane (tilted or not): a flat quad in the geom's colour with grid lines ``GRID_SPACING``
  apart in its own axes (the viewer's own grid lies at z = 0, so the follow view of a vehicle
  with a ground hides it);
- a heightfield: a triangle mesh through its grid points, shaded by its normals and coloured
  from ``HFIELD_LOW`` to ``HFIELD_HIGH`` by height, cropped to the paths' surroundings and
  thinned by a whole stride so that at most ``MAX_HFIELD_VERTICES`` points remain (a 60 x 20 m
  field at 5 cm cells, 480 000 points, is drawn at 10 cm round a 24 m run);
- boxes (as meshes with a normal per face, so a ramp's faces are shaded apart), meshes, spheres,
  capsules, cylinders and ellipsoids as they are, in their colours.
"""

from __future__ import annotations

import math
import re

import numpy as np

from .pose import quaternion_of

ROOT = "world/ground"
GROUND_MARGIN = 15.0
"""m: how far beyond the run's paths an infinite plane or a large heightfield is drawn."""
GRID_SPACING = 1.0
"""m: spacing of a plane's grid lines."""
GRID_LIFT = 0.01
"""m: the grid lines sit this far above their plane (no flicker against the quad)."""
MAX_HFIELD_VERTICES = 120_000
HFIELD_LOW = np.array([70.0, 78.0, 55.0])
HFIELD_HIGH = np.array([170.0, 160.0, 110.0])
"""RGB of a heightfield's lowest and highest points (olive to sand)."""


def log_ground(rec, ground, bounds) -> None:
    """Log every drawn geom of ``ground`` under ``world/ground``, the unbounded ones round
    ``bounds`` = (x_min, x_max, y_min, y_max) [m] of the run's paths."""
    import rerun as rr

    x0, x1, y0, y1 = bounds
    area = (x0 - GROUND_MARGIN, x1 + GROUND_MARGIN, y0 - GROUND_MARGIN, y1 + GROUND_MARGIN)
    seen: set[str] = set()
    for g in ground.geoms:
        if not g.drawn:
            continue
        name = _segment(g.name, seen)
        entity = f"{ROOT}/{name}"
        if g.kind == "plane":
            _plane(rec, entity, g, area)
        elif g.kind == "hfield":
            _hfield(rec, entity, g, area)
        elif g.kind == "mesh":
            rec.log(entity, rr.Mesh3D(vertex_positions=g.vertices, triangle_indices=g.faces,
                                      vertex_normals=vertex_normals(g.vertices, g.faces),
                                      albedo_factor=g.rgba), static=True)
        else:
            _primitive(rec, entity, g)


def _segment(name: str, seen: set[str]) -> str:
    """An entity segment for a geom name (letters, digits, _ - .), unique among ``seen``."""
    base = re.sub(r"[^A-Za-z0-9_.\-]", "_", name) or "geom"
    seg, k = base, 1
    while seg in seen:
        k += 1
        seg = f"{base}_{k}"
    seen.add(seg)
    return seg


def local_range(g, area, axis: int, half: float) -> tuple[float, float]:
    """The range of the geom's local coordinate ``axis`` over the corners of ``area`` (on the
    geom's own x-y plane, seen from above), within [-half, half] when ``half`` > 0."""
    x0, x1, y0, y1 = area
    corners = np.array([[x, y, 0.0] for x in (x0, x1) for y in (y0, y1)])
    n = g.rot[:, 2]
    if abs(n[2]) > 0.2:                      # on the plane: z from x, y
        corners[:, 2] = g.pos[2] - ((corners[:, 0] - g.pos[0]) * n[0] + (corners[:, 1] - g.pos[1]) * n[1]) / n[2]
    else:                                    # a wall: its width round the area, its height the margin
        corners[:, 2] = g.pos[2]
    u = (corners - g.pos) @ g.rot[:, axis]
    lo, hi = float(u.min()), float(u.max())
    if hi - lo < GROUND_MARGIN:
        mid = 0.5 * (lo + hi)
        lo, hi = mid - 0.5 * GROUND_MARGIN, mid + 0.5 * GROUND_MARGIN
    if half > 0.0:
        lo, hi = max(lo, -half), min(hi, half)
    return lo, hi


def _plane(rec, entity, g, area) -> None:
    import rerun as rr

    (u0, u1), (v0, v1) = (local_range(g, area, k, float(g.size[k])) for k in (0, 1))
    if g.size[0] <= 0.0:
        u0, u1 = GRID_SPACING * math.floor(u0 / GRID_SPACING), GRID_SPACING * math.ceil(u1 / GRID_SPACING)
    if g.size[1] <= 0.0:
        v0, v1 = GRID_SPACING * math.floor(v0 / GRID_SPACING), GRID_SPACING * math.ceil(v1 / GRID_SPACING)
    local = np.array([[u0, v0, 0.0], [u1, v0, 0.0], [u1, v1, 0.0], [u0, v1, 0.0]])
    n = g.rot[:, 2]
    rec.log(entity, rr.Mesh3D(vertex_positions=g.pos + local @ g.rot.T, triangle_indices=[[0, 1, 2], [0, 2, 3]],
                              vertex_normals=np.tile(n, (4, 1)), albedo_factor=g.rgba), static=True)
    lines = []
    for u in np.arange(math.ceil(u0 / GRID_SPACING), math.floor(u1 / GRID_SPACING) + 1) * GRID_SPACING:
        lines.append([[u, v0, GRID_LIFT], [u, v1, GRID_LIFT]])
    for v in np.arange(math.ceil(v0 / GRID_SPACING), math.floor(v1 / GRID_SPACING) + 1) * GRID_SPACING:
        lines.append([[u0, v, GRID_LIFT], [u1, v, GRID_LIFT]])
    strips = g.pos + np.array(lines).reshape(-1, 3) @ g.rot.T
    rec.log(f"{entity}/grid", rr.LineStrips3D(strips.reshape(-1, 2, 3), radii=[0.012],
                                              colors=[_lighter(g.rgba)]), static=True)


def _lighter(rgba) -> tuple[int, int, int]:
    """The colour of grid lines on a ground of colour ``rgba``: a little lighter."""
    return tuple(int(min(255, 0.6 * c + 0.4 * 200)) for c in rgba[:3])


def hfield_grid(g, area) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The heightfield as drawn: local x (ncol'), y (nrow') and heights (nrow', ncol') [m] of
    the grid points round ``area``, every s-th point (s the smallest stride leaving at most
    ``MAX_HFIELD_VERTICES``), the field's last row and column always kept."""
    h = g.heights
    nrow, ncol = h.shape
    rx, ry = float(g.size[0]), float(g.size[1])
    x = np.linspace(-rx, rx, ncol)
    y = np.linspace(-ry, ry, nrow)
    u0, u1 = local_range(g, area, 0, rx)
    v0, v1 = local_range(g, area, 1, ry)
    cols = np.flatnonzero((x >= u0 - 1e-9) & (x <= u1 + 1e-9))
    rows = np.flatnonzero((y >= v0 - 1e-9) & (y <= v1 + 1e-9))
    if cols.size < 2 or rows.size < 2:
        cols, rows = np.arange(ncol), np.arange(nrow)
    stride = max(1, math.ceil(math.sqrt(cols.size * rows.size / MAX_HFIELD_VERTICES)))
    cols = np.unique(np.append(cols[::stride], cols[-1]))
    rows = np.unique(np.append(rows[::stride], rows[-1]))
    return x[cols], y[rows], h[np.ix_(rows, cols)].astype(np.float64)


def _hfield(rec, entity, g, area) -> None:
    import rerun as rr

    x, y, z = hfield_grid(g, area)
    ny, nx = z.shape
    gx, gy = np.meshgrid(x, y)
    local = np.column_stack([gx.ravel(), gy.ravel(), z.ravel()])
    dzdy, dzdx = np.gradient(z, y, x)
    normals = np.column_stack([-dzdx.ravel(), -dzdy.ravel(), np.ones(z.size)])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    k = np.arange(ny * nx).reshape(ny, nx)[:-1, :-1].ravel()
    tris = np.concatenate([np.column_stack([k, k + 1, k + nx + 1]), np.column_stack([k, k + nx + 1, k + nx])])
    span = float(z.max() - z.min())
    f = ((z.ravel() - z.min()) / span if span > 0 else np.full(z.size, 0.5))[:, None]
    colors = np.round(HFIELD_LOW + f * (HFIELD_HIGH - HFIELD_LOW)).astype(np.uint8)
    rec.log(entity, rr.Mesh3D(vertex_positions=(g.pos + local @ g.rot.T).astype(np.float32),
                              triangle_indices=tris.astype(np.uint32),
                              vertex_normals=(normals @ g.rot.T).astype(np.float32), vertex_colors=colors),
            static=True)


def _primitive(rec, entity, g) -> None:
    import rerun as rr

    quat = [quaternion_of(g.rot)]
    s = g.size
    if g.kind == "box":
        vertices, faces, normals = box_mesh(g.pos, g.rot, s[:3])
        rec.log(entity, rr.Mesh3D(vertex_positions=vertices, triangle_indices=faces, vertex_normals=normals,
                                  albedo_factor=g.rgba), static=True)
    elif g.kind in ("sphere", "ellipsoid"):
        half = [s[0]] * 3 if g.kind == "sphere" else s[:3]
        rec.log(entity, rr.Ellipsoids3D(centers=[g.pos], half_sizes=[half], quaternions=quat, colors=[g.rgba],
                                        fill_mode="solid"), static=True)
    elif g.kind == "capsule":
        rec.log(entity, rr.Capsules3D(translations=[g.pos - s[1] * g.rot[:, 2]], quaternions=quat,
                                      lengths=[2.0 * s[1]], radii=[s[0]], colors=[g.rgba]), static=True)
    elif g.kind == "cylinder":
        rec.log(entity, rr.Cylinders3D(centers=[g.pos], quaternions=quat, lengths=[2.0 * s[1]], radii=[s[0]],
                                       colors=[g.rgba]), static=True)


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(nv, 3) float32: each vertex's normal, the area-weighted mean of its faces' (a vertex of
    no face gets +z)."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces)
    face = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    out = np.zeros_like(v)
    for k in range(3):
        np.add.at(out, f[:, k], face)
    norm = np.linalg.norm(out, axis=1, keepdims=True)
    out = np.where(norm > 0.0, out / np.where(norm > 0.0, norm, 1.0), [0.0, 0.0, 1.0])
    return out.astype(np.float32)


def box_mesh(pos, rot, half) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A box as a triangle mesh with flat faces: vertices (24, 3), triangles (12, 3), normals
    (24, 3), world frame, from its centre, axes (columns of ``rot``) and half sizes."""
    vertices, faces, normals = [], [], []
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3
        for sign in (1.0, -1.0):
            n = np.zeros(3)
            n[axis] = sign
            corners = []
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                c = n * half
                c[u], c[v] = a * half[u], sign * b * half[v]
                corners.append(c)
            k = len(vertices)
            vertices += corners
            normals += [n] * 4
            faces += [[k, k + 1, k + 2], [k, k + 2, k + 3]]
    local = np.array(vertices)
    return pos + local @ rot.T, np.array(faces, dtype=np.uint32), np.array(normals) @ rot.T
