"""The ground of a compiled model as plain data, for recordings of the 3-D vehicle (MODEL.md
section 13): ``Ground`` and ``ground_of``.

The ground is what the 3-D vehicle's wheel spheres can stand on: the geoms of the world body and
of the bodies welded to it (no joint on the way to the world: a ramp body, a kerb), of the kinds
MuJoCo draws (plane, heightfield, box, mesh, sphere, capsule, cylinder, ellipsoid). Each is a
``GroundGeom`` in the world frame (numpy arrays, no MuJoCo object), so ``trackforce.record`` can
draw the ground and find where the wheels touch it without importing MuJoCo. Free bodies (a
crate, another vehicle) are not ground.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

KINDS = {mujoco.mjtGeom.mjGEOM_PLANE: "plane", mujoco.mjtGeom.mjGEOM_HFIELD: "hfield",
         mujoco.mjtGeom.mjGEOM_BOX: "box", mujoco.mjtGeom.mjGEOM_MESH: "mesh",
         mujoco.mjtGeom.mjGEOM_SPHERE: "sphere", mujoco.mjtGeom.mjGEOM_CAPSULE: "capsule",
         mujoco.mjtGeom.mjGEOM_CYLINDER: "cylinder", mujoco.mjtGeom.mjGEOM_ELLIPSOID: "ellipsoid"}
"""MuJoCo geom type -> ``GroundGeom.kind``."""
SHOWN_GROUPS = 3
"""Geom groups below this are drawn (those MuJoCo's viewer shows by default, 0-2)."""


@dataclass(frozen=True, eq=False)
class GroundGeom:
    """One ground geom, world frame [m].

    ``size`` is MuJoCo's ``geom_size`` (plane: half sizes x, y, 0 meaning infinite; box: half
    sizes; sphere: radius; capsule, cylinder: radius, half-length; ellipsoid: semi-axes), for a
    heightfield its ``hfield_size`` (rx, ry, top, base: the field spans x in [-rx, rx], y in
    [-ry, ry] of its frame). ``heights`` (heightfield) are the surface heights above the geom's
    frame on the grid, (nrow, ncol) float32, row 0 at y = -ry, column 0 at x = -rx.
    ``vertices`` (world frame, float32) and ``faces`` (int32 vertex indices) are a mesh's.
    """

    name: str                 # MuJoCo's name, or "geom_<id>"
    kind: str                 # one of KINDS' values
    pos: np.ndarray           # (3,) the geom frame's origin
    rot: np.ndarray           # (3, 3) its axes as columns
    size: np.ndarray          # see above
    rgba: tuple               # (r, g, b, a) 0-255: the geom's colour, or its material's
    touches: bool             # whether the wheel spheres collide with it (contype / conaffinity)
    drawn: bool               # in a group MuJoCo's viewer shows, and not transparent
    heights: np.ndarray | None = None
    vertices: np.ndarray | None = None
    faces: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class Ground:
    """The ground geoms of a model (``ground_of``)."""

    geoms: tuple[GroundGeom, ...]


def ground_of(model: mujoco.MjModel, contype: int = 2, conaffinity: int = 1) -> Ground:
    """The ground of ``model`` (module docstring). ``contype``, ``conaffinity``: the wheel
    spheres' contact bits (``body3d``'s), which say which ground geoms they meet."""
    geoms = []
    for g in range(model.ngeom):
        kind = KINDS.get(int(model.geom_type[g]))
        if kind is None or model.body_weldid[model.geom_bodyid[g]] != 0:
            continue
        pos, rot = _geom_pose(model, g)
        rgba = _color(model, g)
        touches = bool((int(model.geom_contype[g]) & conaffinity) or (contype & int(model.geom_conaffinity[g])))
        extra = {}
        if kind == "hfield":
            h = int(model.geom_dataid[g])
            size = np.array(model.hfield_size[h], dtype=np.float64)
            adr, nrow, ncol = int(model.hfield_adr[h]), int(model.hfield_nrow[h]), int(model.hfield_ncol[h])
            data = np.asarray(model.hfield_data[adr:adr + nrow * ncol], dtype=np.float32)
            extra["heights"] = (data * np.float32(size[2])).reshape(nrow, ncol)
        else:
            size = np.array(model.geom_size[g], dtype=np.float64)
        if kind == "mesh":
            m = int(model.geom_dataid[g])
            va, vn = int(model.mesh_vertadr[m]), int(model.mesh_vertnum[m])
            fa, fn = int(model.mesh_faceadr[m]), int(model.mesh_facenum[m])
            extra["vertices"] = (pos + model.mesh_vert[va:va + vn] @ rot.T).astype(np.float32)
            extra["faces"] = np.asarray(model.mesh_face[fa:fa + fn], dtype=np.int32)
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or f"geom_{g}"
        geoms.append(GroundGeom(name, kind, pos, rot, size, rgba, touches,
                                int(model.geom_group[g]) < SHOWN_GROUPS and rgba[3] > 0, **extra))
    return Ground(tuple(geoms))


def _geom_pose(model: mujoco.MjModel, g: int) -> tuple[np.ndarray, np.ndarray]:
    """World position and axes of geom ``g`` of a body welded to the world, from the model alone
    (the chain of fixed body frames; no MjData needed)."""
    chain, b = [], int(model.geom_bodyid[g])
    while b != 0:
        chain.append(b)
        b = int(model.body_parentid[b])
    pos, quat = np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0])
    for b in reversed(chain):
        pos, quat = _compose(pos, quat, model.body_pos[b], model.body_quat[b])
    pos, quat = _compose(pos, quat, model.geom_pos[g], model.geom_quat[g])
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, quat)
    return pos, rot.reshape(3, 3)


def _compose(pos, quat, local_pos, local_quat):
    """The frame (local_pos, local_quat) given in the frame (pos, quat), in the world."""
    moved = np.zeros(3)
    mujoco.mju_rotVecQuat(moved, np.asarray(local_pos, dtype=np.float64), quat)
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, quat, np.asarray(local_quat, dtype=np.float64))
    return pos + moved, out


def _color(model: mujoco.MjModel, g: int) -> tuple[int, int, int, int]:
    """0-255 RGBA of geom ``g`` as MuJoCo's viewer roughly shows it: its material's colour times
    the mean of the material's texture (a checker floor's average grey), else the geom's rgba."""
    rgba = np.array(model.geom_rgba[g], dtype=np.float64)
    mat = int(model.geom_matid[g])
    if mat >= 0:
        rgba = np.array(model.mat_rgba[mat], dtype=np.float64)
        tex = int(model.mat_texid[mat, int(mujoco.mjtTextureRole.mjTEXROLE_RGB)])
        if tex >= 0 and model.tex_nchannel[tex] >= 3:
            adr, n = int(model.tex_adr[tex]), int(model.tex_width[tex] * model.tex_height[tex])
            pixels = model.tex_data[adr:adr + n * int(model.tex_nchannel[tex])].reshape(n, -1)
            rgba[:3] *= pixels[:, :3].mean(axis=0) / 255.0
    return tuple(int(round(255.0 * min(max(v, 0.0), 1.0))) for v in rgba)
