"""trackforce.record.contact and pose: where a wheel sphere touches the ground, against MuJoCo's own
contacts for every ground kind, and the hull's orientation from its Z-Y-X angles."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from trackforce.mj import ground
from trackforce.mj.ground_shapes import ground_of
from trackforce.record import contact, pose

R = 0.3
"""The paper's road-wheel radius [m]."""
WEDGE = np.array([[0, -2, 0], [4, -2, 0], [4, -2, 1], [0, 2, 0], [4, 2, 0], [4, 2, 1]], dtype=float)


def scene() -> mujoco.MjSpec:
    """One ground geom of every kind the tests probe, far apart, and a free wheel sphere."""
    spec = mujoco.MjSpec()
    w = spec.worldbody
    w.add_geom(name="plane", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[5, 5, 0.1], pos=[0, 0, 0],
               euler=[0.2, -0.3, 0.0])
    ramp = w.add_body(name="ramp", pos=[20, 0, 0.5], euler=[0.0, 0.0, 0.4])   # a static body: ground too
    ramp.add_geom(name="box", type=mujoco.mjtGeom.mjGEOM_BOX, size=[2, 1, 0.5], euler=[0.0, -0.25, 0.1])
    w.add_geom(name="rock", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.8, 0, 0], pos=[40, 0, 0])
    w.add_geom(name="log", type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[0.3, 1.5, 0], pos=[60, 0, 0.3],
               euler=[math.pi / 2, 0, 0.3])
    w.add_geom(name="drum", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.6, 0.8, 0], pos=[80, 0, 0],
               euler=[0.3, 0.0, 0.0])
    spec.add_mesh(name="wedge", uservert=WEDGE.ravel().tolist())
    w.add_geom(name="wedge", type=mujoco.mjtGeom.mjGEOM_MESH, meshname="wedge", pos=[100, 0, 0])
    ground.bumps(spec, length=8.0, width=8.0, centre=(120.0, 0.0))
    wheel = w.add_body(name="wheel", pos=[0, 0, 5])
    wheel.add_freejoint()
    wheel.add_geom(name="sphere", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[R, 0, 0], contype=2, conaffinity=1)
    return spec


@pytest.fixture(scope="module")
def model():
    return scene().compile()


def mujoco_contacts(model, centre, geom):
    """[(ground surface point, normal out of the ground)] of MuJoCo's contacts between the wheel
    sphere at ``centre`` and ``geom`` (a heightfield gives one per triangle prism it meets)."""
    data = mujoco.MjData(model)
    data.qpos[:3] = centre
    mujoco.mj_forward(model, data)
    sphere, target = model.geom("sphere").id, model.geom(geom).id
    found = []
    for c in data.contact[:data.ncon]:
        if {c.geom1, c.geom2} == {sphere, target}:
            n = np.array(c.frame[:3]) * (1.0 if c.geom2 == sphere else -1.0)   # frame[:3]: geom1 -> geom2
            found.append((np.array(c.pos) - 0.5 * c.dist * n, n))
    assert found, (geom, centre)
    return found


def probes(model, geom, n=8, seed=0):
    """Wheel centres touching ``geom`` (2 mm deep) from above, at random spots near its top."""
    rng = np.random.default_rng(seed)
    desc = ground_of(model)
    (g,) = [g for g in desc.geoms if g.name == geom]
    out = []
    for _ in range(n):
        spot = g.pos + g.rot[:, 0] * rng.uniform(-0.5, 0.5) + g.rot[:, 1] * rng.uniform(-0.5, 0.5)
        if geom == "wedge":
            spot = np.array([100.0 + rng.uniform(0.5, 3.5), rng.uniform(-1.5, 1.5), 0.0])
        # from above: the surface below (the nearest point is the radius's but for a heightfield)
        lift, radius = (R + 0.3, R) if geom == "bumps" else (3.0, 2.9)
        p, nrm, found = contact.touch_points(desc, (spot + [0.0, 0.0, lift])[None], radius)
        assert found[0]
        centre = p[0] + (R - 0.002) * nrm[0]
        out.append(centre)
    return desc, np.array(out)


@pytest.mark.parametrize("geom, point_tol, angle_tol", [
    ("plane", 1e-6, 1e-6), ("box", 1e-6, 1e-6), ("rock", 1e-6, 1e-6), ("log", 1e-6, 1e-6),
    ("drum", 2e-3, 2e-2), ("wedge", 1e-3, 1e-3), ("bumps", 1e-2, 0.05)])
def test_contacts_are_mujocos(model, geom, point_tol, angle_tol):
    """The contact point on the ground and the ground's normal under a wheel sphere are one of
    MuJoCo's contacts (exact kinds to rounding; MuJoCo's cylinder and heightfield contacts are its
    own approximations: its heightfield collides with the grid's triangles, ours is bilinear)."""
    desc, centres = probes(model, geom)
    points, normals, found = contact.touch_points(desc, centres, R)
    assert found.all()
    for c, p, n in zip(centres, points, normals):
        want_p, want_n = min(mujoco_contacts(model, c, geom), key=lambda pn: np.linalg.norm(pn[0] - p))
        assert np.linalg.norm(p - want_p) < point_tol, (geom, c)
        assert math.acos(min(1.0, float(n @ want_n))) < angle_tol, (geom, c)
        assert np.linalg.norm(c - p) == pytest.approx(R - 0.002, abs=point_tol)   # 2 mm deep


def test_the_nearest_ground_wins_and_off_the_ground_is_not_found(model):
    desc = ground_of(model)
    box = [g for g in desc.geoms if g.name == "box"][0]
    top = box.pos + box.rot @ [0.0, 0.0, 0.5]
    far = [0.0, 0.0, R + contact.MAX_GAP + 0.01]
    p, n, found = contact.touch_points(desc, [top + [0, 0, R], [500.0, 0.0, 1.0], [0.0, 0.0, 0.5], far], R)
    assert found.tolist() == [True, False, True, False]
    assert np.linalg.norm(p[0] - top) < 0.05                  # the box's top, not the floor under it
    plane = [g for g in desc.geoms if g.name == "plane"][0]
    assert abs((p[2] - plane.pos) @ plane.rot[:, 2]) < 1e-12 and np.allclose(n[2], plane.rot[:, 2])
    assert contact.touch_points(None, [[0.0, 0.0, 1.0]], R)[2].tolist() == [False]


def test_a_centre_inside_a_box_finds_the_nearest_face(model):
    desc = ground_of(model)
    box = [g for g in desc.geoms if g.name == "box"][0]
    inside = box.pos + box.rot @ [0.3, 0.2, 0.4]                # 0.1 m under the top face
    (p,), (n,), _ = contact.touch_points(type(desc)((box,)), [inside], R)
    np.testing.assert_allclose(box.rot.T @ (p - box.pos), [0.3, 0.2, 0.5], atol=1e-12)
    np.testing.assert_allclose(n, box.rot[:, 2], atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(x=st.floats(-3, 3), y=st.floats(-3, 3), lift=st.floats(-0.2, 0.4))
def test_a_heightfields_contact_is_its_nearest_point(model, x, y, lift):
    """On the bumps: p lies on the bilinear surface through the grid, as near to the centre as a
    dense search of that surface finds (2 mm spacing), on the true surface z = A sin(2 pi x / L)
    sin(2 pi y / L) to the grid's error, and n is the true normal there to the bilinear slopes'
    error (A (2 pi / L)^2 x cell / 2 = 0.1 at the crests)."""
    desc = ground_of(model)
    (g,) = [g for g in desc.geoms if g.name == "bumps"]
    c = np.array([120.0 + x, y, 0.1 + R + lift])
    (p,), (n,), (found,) = contact.touch_points(type(desc)((g,)), [c], R)
    assert found
    q = c - g.pos
    assert p[2] - g.pos[2] == pytest.approx(contact.surface(g, np.array([p[0] - g.pos[0]]), np.array([p[1]]))[0][0], abs=1e-9)
    u, v = np.meshgrid(np.arange(-0.35, 0.35, 0.002), np.arange(-0.35, 0.35, 0.002))
    xs, ys = (q[0] + u).ravel(), (q[1] + v).ravel()
    zs = contact.surface(g, xs, ys)[0]
    nearest = np.sqrt((xs - q[0]) ** 2 + (ys - q[1]) ** 2 + (zs - q[2]) ** 2).min()
    assert np.linalg.norm(c - p) == pytest.approx(nearest, abs=1e-3)
    a, b = p[0] - 120.0, p[1]
    k = 2 * math.pi
    slope = 0.1 * k * np.array([math.cos(k * a) * math.sin(k * b), math.sin(k * a) * math.cos(k * b)])
    want = np.array([-slope[0], -slope[1], 1.0]) / math.hypot(1.0, *slope)
    assert p[2] == pytest.approx(0.1 * math.sin(k * a) * math.sin(k * b), abs=2.5e-3)
    assert math.acos(min(1.0, float(n @ want))) < 0.1


@settings(max_examples=100, deadline=None)
@given(yaw=st.floats(-20, 20), pitch=st.floats(-1.5, 1.5), roll=st.floats(-3, 3))
def test_pose_is_mujocos_zyx_and_the_quaternion_its_rotation(yaw, pitch, roll):
    """The force stage writes yaw = atan2(R10, R00), pitch = asin(-R20), roll = atan2(R21, R22)
    of the hull's frame; the rotation rebuilt from them gives them back, and the quaternion
    (x, y, z, w) is the same rotation (MuJoCo's quat2Mat)."""
    r = pose.rotations(np.array([yaw]), np.array([pitch]), np.array([roll]))[0]
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
    assert math.atan2(r[2, 1], r[2, 2]) == pytest.approx(roll, abs=1e-9)
    assert math.asin(-r[2, 0]) == pytest.approx(pitch, abs=1e-9)
    wrapped = math.atan2(r[1, 0], r[0, 0]) - yaw
    assert math.remainder(wrapped, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    x, y, z, w = pose.quaternions(np.array([yaw]), np.array([pitch]), np.array([roll]))[0]
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, np.array([w, x, y, z]))
    np.testing.assert_allclose(m.reshape(3, 3), r, atol=1e-12)
    q = pose.quaternion_of(r)
    assert abs(abs(q @ [x, y, z, w]) - 1.0) < 1e-12
