"""Mass properties of rigid bodies: combining, removing and shifting them (parallel-axis theorem).

A ``MassProperties`` is a mass m [kg], its centre of mass c [m] and its inertia tensor I [kg m^2]
about c, all in one frame. The 3-D vehicle (MODEL.md section 13) declares the whole vehicle's
mass properties on the hull; its own are the composite's minus the road wheels' (``remove``),
and ``subtree`` reads a compiled model's back for the tests and ``declare3d``.

    I_about_p = I_c + m (|d|^2 1 - d d^T),   d = c - p        (parallel axes)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True)
class MassProperties:
    """m [kg], centre of mass ``com`` (3,) [m] and ``inertia`` (3, 3) [kg m^2] about it, in one frame."""

    mass: float
    com: np.ndarray
    inertia: np.ndarray

    def about(self, point) -> np.ndarray:
        """The inertia tensor [kg m^2] about ``point`` (same frame), by the parallel-axis theorem."""
        return self.inertia + steiner(self.mass, self.com - np.asarray(point, float))

    def rotated(self, r: np.ndarray) -> "MassProperties":
        """The same body seen in a frame whose axes are the columns of ``r`` in this one."""
        r = np.asarray(r, float)
        return MassProperties(self.mass, r.T @ self.com, r.T @ self.inertia @ r)


def steiner(mass: float, d) -> np.ndarray:
    """m (|d|^2 1 - d d^T) [kg m^2]: what a point mass at offset d [m] adds to an inertia."""
    d = np.asarray(d, float)
    return mass * (float(d @ d) * np.eye(3) - np.outer(d, d))


def combine(parts) -> MassProperties:
    """The composite of ``parts`` (MassProperties in one frame)."""
    parts = list(parts)
    mass = sum(p.mass for p in parts)
    com = sum(p.mass * p.com for p in parts) / mass
    inertia = sum(p.about(com) for p in parts)
    return MassProperties(mass, com, inertia)


def remove(total: MassProperties, parts) -> MassProperties:
    """What is left of ``total`` without ``parts``: the body whose composite with them is ``total``.
    ValueError if no mass is left."""
    parts = list(parts)
    mass = total.mass - sum(p.mass for p in parts)
    if not mass > 0.0:
        raise ValueError(f"the parts weigh {total.mass - mass:.6g} kg, no less than the whole ({total.mass:.6g} kg)")
    com = (total.mass * total.com - sum(p.mass * p.com for p in parts)) / mass
    inertia = total.about(com) - sum(p.about(com) for p in parts)
    return MassProperties(mass, com, inertia)


def cylinder(mass: float, radius: float, half_length: float, axis: int = 1, com=(0.0, 0.0, 0.0)) -> MassProperties:
    """A solid cylinder of ``mass`` [kg], ``radius`` and ``half_length`` [m] along frame axis ``axis``."""
    side = mass * (3.0 * radius**2 + (2.0 * half_length) ** 2) / 12.0
    diag = [side, side, side]
    diag[axis] = 0.5 * mass * radius**2
    return MassProperties(float(mass), np.asarray(com, float), np.diag(diag))


def physical(inertia: np.ndarray) -> bool:
    """Whether a symmetric tensor is a rigid body's inertia: principal moments > 0 satisfying the
    triangle inequality (A + B >= C for every ordering), which MuJoCo's compiler demands."""
    a, b, c = np.linalg.eigvalsh(0.5 * (inertia + inertia.T))
    return a > 0.0 and a + b >= c * (1.0 - 1e-12)


def body_spec(body: mujoco.MjsBody) -> MassProperties:
    """The explicit ``<inertial>`` of a spec body, in the body frame (``fullinertia`` if set,
    else ``diaginertia`` turned by ``iquat``)."""
    full = np.asarray(body.fullinertia, float)
    if np.all(np.isfinite(full)):
        xx, yy, zz, xy, xz, yz = full
        tensor = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    else:
        r = np.zeros(9)
        q = np.asarray(body.iquat, float)
        mujoco.mju_quat2Mat(r, q / np.linalg.norm(q))
        r = r.reshape(3, 3)
        tensor = r @ np.diag(np.asarray(body.inertia, float)) @ r.T
    return MassProperties(float(body.mass), np.asarray(body.ipos, float).copy(), tensor)


def principal(inertia: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(diagonal [kg m^2], quaternion w x y z) of a tensor: I = R diag R^T with R the quaternion's
    rotation, the quaternion and moments rounded to what MJCF saves and reloads exactly."""
    moments, axes = np.linalg.eigh(0.5 * (inertia + inertia.T))
    if np.linalg.det(axes) < 0.0:
        axes[:, 2] = -axes[:, 2]
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, axes.flatten())
    if q[0] < 0.0:
        q = -q
    return np.array([six_digits(v) for v in moments]), saved_quaternion(q)


def six_digits(v: float) -> float:
    """``v`` as MJCF writes it (6 significant digits; within 1e-12 of a whole number, that
    number): a value that a saved model reloads exactly."""
    v = float(v)
    if abs(v - round(v)) < 1e-12:
        return float(round(v))
    return float(f"{v:.6g}")


def saved_quaternion(q) -> np.ndarray:
    """A unit quaternion near ``q`` (within about 1e-6) that MJCF saves and reloads bit for bit.

    MuJoCo normalises quaternions when it compiles and writes them normalised with 6 significant
    digits, so a 6-digit quaternion is a fixed point of save and reload only when its normalised
    value prints as itself: the largest component is stepped by its last digit until it is
    (scene._saved_exactly does the same for a heading)."""
    q = np.array([six_digits(v) for v in np.asarray(q, float) / np.linalg.norm(q)])
    big = int(np.argmax(np.abs(q)))
    ulp = 10.0 ** (math.floor(math.log10(abs(q[big]))) - 5)
    for k in sorted(range(-30, 31), key=abs):
        cand = q.copy()
        cand[big] = six_digits(q[big] + k * ulp)
        unit = cand / math.sqrt(float(cand @ cand))
        if all(six_digits(u) == c for u, c in zip(unit, cand)):
            return cand
    return q


def subtree(model: mujoco.MjModel, data: mujoco.MjData, body: int) -> MassProperties:
    """The mass properties of ``body``'s whole subtree in the world frame, at the state in ``data``
    (after ``mj_kinematics``)."""
    parts = []
    for b in range(model.nbody):
        a = b
        while a != 0 and a != body:
            a = model.body_parentid[a]
        if a != body or model.body_mass[b] == 0.0:
            continue
        r = data.ximat[b].reshape(3, 3)
        parts.append(MassProperties(float(model.body_mass[b]), data.xipos[b].copy(),
                                    r @ np.diag(model.body_inertia[b]) @ r.T))
    return combine(parts)
