"""Reading a 3-D vehicle (``body3d.make_3d``, MODEL.md section 13) from a compiled model: ``Body3D``.

What the 3-D force stage needs, by name: the free joint's addresses, each road wheel's body,
slide and sphere, the track noses, and the suspension's and wheels' parameters as MuJoCo has
them (joint stiffness and damping, range, geom size, body mass: the compiled model is the single
source of truth; ``tf_suspension`` and ``tf_wheel`` are what ``make_3d`` built them from).
Wheels are ordered right 1 ... n, then left 1 ... n (front to rear), like the shoes.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

SIDES = ("right", "left")
NOSES = ("nose_right_front", "nose_right_rear", "nose_left_front", "nose_left_rear")


class _Error(ValueError):
    pass


@dataclass(frozen=True)
class Body3D:
    """Where a 3-D vehicle lives in a compiled model, and its running gear (SI units).

    Per-wheel tuples run right 1 ... n_right, then left 1 ... n_left.
    """

    free_qpos: tuple[int, ...]        # the 7 qpos addresses of <p>free (x y z, quaternion w x y z)
    free_dof: tuple[int, ...]         # its 6 dof addresses (linear world frame, angular body frame)
    wheel_body: tuple[int, ...]       # body ids of <p>wheel_<side>_<i>
    wheel_qpos: tuple[int, ...]       # qpos address of each <p>suspension_<side>_<i>
    wheel_dof: tuple[int, ...]        # dof address of each suspension slide
    wheel_geom: tuple[int, ...]       # geom id of each wheel sphere <p>wheel_<side>_<i>
    wheel_rest: tuple[tuple[float, float, float], ...]   # wheel centre at slide 0, hull frame [m]
    wheel_springref: tuple[float, ...]   # slide position of zero spring force [m]
    noses: tuple[int, int, int, int]  # geom ids: right front, right rear, left front, left rear
    wheel_radius: float               # r_w [m]
    wheel_mass: float                 # m_w [kg]
    stiffness: float                  # k_s [N/m]
    damping: float                    # c_s [N s/m]
    travel: float                     # +- slide range [m]
    track_ends: tuple[tuple[float, ...], tuple[float, ...]]
    """Per side (right, left): x_front, z_front, r_front, x_rear, z_rear, r_rear [m, hull frame]."""

    @property
    def wheels(self) -> int:
        return len(self.wheel_body)


def is_3d(model: mujoco.MjModel, prefix: str = "") -> bool:
    """Whether the vehicle under ``prefix`` has a free joint ``<p>free`` (the 3-D body)."""
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, prefix + "free") >= 0


def read_body3d(model: mujoco.MjModel, prefix: str, hull: int, counts: tuple[int, int]) -> Body3D:
    """The 3-D running gear of the vehicle under ``prefix`` (hull body id ``hull``, ``counts`` road
    wheels per side from its shoe sites); ValueError naming what is missing or wrong."""
    def find(objtype, name, what):
        i = mujoco.mj_name2id(model, objtype, prefix + name)
        if i < 0:
            raise _Error(f"3-D vehicle {prefix or '(no prefix)'}: missing {what} {prefix + name!r}")
        return i

    free = find(mujoco.mjtObj.mjOBJ_JOINT, "free", "joint")
    if model.jnt_type[free] != mujoco.mjtJoint.mjJNT_FREE or model.jnt_bodyid[free] != hull:
        raise _Error(f"joint {prefix}free must be a free joint of {prefix}hull")
    bodies, qpos, dofs, geoms, rest, refs, gear = [], [], [], [], [], [], set()
    for side, n in zip(SIDES, counts):
        for i in range(1, n + 1):
            b = find(mujoco.mjtObj.mjOBJ_BODY, f"wheel_{side}_{i}", "body")
            j = find(mujoco.mjtObj.mjOBJ_JOINT, f"suspension_{side}_{i}", "joint")
            g = find(mujoco.mjtObj.mjOBJ_GEOM, f"wheel_{side}_{i}", "geom")
            if (model.body_parentid[b] != hull or model.jnt_bodyid[j] != b or model.body_jntnum[b] != 1
                    or model.geom_bodyid[g] != b):
                raise _Error(f"{prefix}wheel_{side}_{i}: the wheel body must be a child of {prefix}hull holding its "
                             f"slide {prefix}suspension_{side}_{i} (its only joint) and its sphere")
            if model.jnt_type[j] != mujoco.mjtJoint.mjJNT_SLIDE or model.geom_type[g] != mujoco.mjtGeom.mjGEOM_SPHERE:
                raise _Error(f"{prefix}suspension_{side}_{i} must be a slide and {prefix}wheel_{side}_{i} a sphere")
            if not np.allclose(model.jnt_axis[j], (0.0, 0.0, 1.0), atol=1e-6) or np.any(model.body_quat[b] != (1, 0, 0, 0)):
                raise _Error(f"{prefix}suspension_{side}_{i} must slide along the hull's z axis")
            dof = int(model.jnt_dofadr[j])
            bodies.append(b), qpos.append(int(model.jnt_qposadr[j])), dofs.append(dof), geoms.append(g)
            rest.append(tuple(float(v) for v in model.body_pos[b]))
            refs.append(float(model.qpos_spring[model.jnt_qposadr[j]]))
            low, high = model.jnt_range[j]
            gear.add((round(float(model.geom_size[g][0]), 12), round(float(model.body_mass[b]), 9),
                      float(model.jnt_stiffness[j]), float(model.dof_damping[dof]),
                      round(float(high), 12) if model.jnt_limited[j] and low == -high else None))
    if len(gear) != 1:
        raise _Error(f"3-D vehicle {prefix or '(no prefix)'}: every road wheel must have the same radius, mass, "
                     f"stiffness, damping and symmetric travel limits")
    (radius, mass, stiffness, damping, travel), = gear
    if travel is None:
        raise _Error(f"3-D vehicle {prefix or '(no prefix)'}: the suspension slides need symmetric limits (range -t t)")
    noses = tuple(find(mujoco.mjtObj.mjOBJ_GEOM, name, "geom") for name in NOSES)
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, prefix + "tf_track_ends")
    ends = np.zeros(12)
    if k >= 0:
        data = np.asarray(model.numeric(k).data, float)
        if data.size not in (6, 12):
            raise _Error(f"numeric {prefix}tf_track_ends must hold 6 or 12 values, has {data.size}")
        ends = np.tile(data, 2) if data.size == 6 else data
    adr, vadr = int(model.jnt_qposadr[free]), int(model.jnt_dofadr[free])
    return Body3D(free_qpos=tuple(range(adr, adr + 7)), free_dof=tuple(range(vadr, vadr + 6)),
                  wheel_body=tuple(bodies), wheel_qpos=tuple(qpos), wheel_dof=tuple(dofs), wheel_geom=tuple(geoms),
                  wheel_rest=tuple(rest), wheel_springref=tuple(refs), noses=noses,
                  wheel_radius=radius, wheel_mass=mass, stiffness=stiffness, damping=damping, travel=travel,
                  track_ends=(tuple(float(v) for v in ends[:6]), tuple(float(v) for v in ends[6:])))


def hull_inertia(model: mujoco.MjModel, data: mujoco.MjData, hull: int) -> np.ndarray:
    """The inertia tensor [kg m^2] of the hull's whole subtree about the hull frame's origin, in
    the hull's axes, at the state in ``data`` (after ``mj_kinematics``): for the 3-D vehicle at
    rest, the declared composite's (Iz = [2, 2] about the vertical through the CoG)."""
    from .inertia import subtree

    r = data.xmat[hull].reshape(3, 3)
    whole = subtree(model, data, hull).rotated(r)
    return whole.about(r.T @ data.xpos[hull])
