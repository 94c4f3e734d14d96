"""The 3-D vehicle's bodies (mj.body3d, MODEL.md section 13), without trackforce's forces: its
mass properties, its rest on the ground under section 8's loads, its noses, its saved XML."""

from __future__ import annotations

import math
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from conftest import LEFT_X, RIGHT_X
from trackforce.mj import body3d, declare, declare3d, ground, inertia, placement
from trackforce.mj.declare import DeclarationError
from trackforce.mj.scene import add_vehicle
from trackforce.mj.vehicles import vehicle_path
from trackforce.physics.reference.loads import normal_loads

TABLE1_REST = (9946.8, 13540.6, 14285.7, 15031.8, 11941.1)   # N, MODEL.md section 8, front to rear
H, M, G = 1.028, 13200.0, 9.81


def scene(*, grade=0.0, cross=0.0, **kwargs):
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    if grade or cross:
        ground.tilt(spec, grade, cross)
    add_vehicle(spec, "paper", prefix="a/", body="3d", plugin=False, **kwargs)
    return spec


@pytest.fixture(scope="module")
def flat():
    model = scene().compile()
    return model, declare.read_vehicle(model, "a/")


def wheel_loads(model, data, decl):
    """Normal force [N] of each wheel sphere's contacts, right 1..n then left 1..n."""
    out = np.zeros(decl.body3d.wheels)
    f = np.zeros(6)
    index = {g: k for k, g in enumerate(decl.body3d.wheel_geom)}
    for c in range(data.ncon):
        con = data.contact[c]
        mujoco.mj_contactForce(model, data, c, f)
        for g in (con.geom1, con.geom2):
            if g in index:
                out[index[g]] += f[0]
    return out


def settle(model, decl, data=None, seconds=2.0, hold=None):
    """Step without trackforce's forces: the tension pulls at rest on the first and last wheel's
    slides (qfrc_applied, as the force stage will apply them) and ``hold`` [N, world] on the hull."""
    data = mujoco.MjData(model) if data is None else data
    pulls = normal_loads(decl.vehicle, 0.0, 0.0, (0.0, 0.0)).pulls
    dofs = decl.body3d.wheel_dof
    n = decl.vehicle.right.n
    for _ in range(int(round(seconds / model.opt.timestep))):
        data.qfrc_applied[:] = 0.0
        data.qfrc_applied[[dofs[0], dofs[n - 1], dofs[n], dofs[-1]]] = pulls
        if hold is not None:
            data.xfrc_applied[decl.hull, :3] = hold
        mujoco.mj_step(model, data)
    return data


def pitch_roll_deg(data, hull):
    r = data.xmat[hull].reshape(3, 3)
    return math.degrees(math.asin(-r[2, 0])), math.degrees(math.atan2(r[2, 1], r[2, 2]))


def test_the_3d_vehicle_is_a_free_hull_on_sprung_spheres(flat):
    model, decl = flat
    p = "a/"
    assert decl.body == "3d" and decl.qpos == (-1, -1, -1) and decl.dof == (-1, -1, -1)
    for planar in ("slide_x", "slide_y", "yaw"):
        assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, p + planar) < 0
    b = decl.body3d
    free = model.joint(p + "free")
    assert free.type[0] == mujoco.mjtJoint.mjJNT_FREE and b.free_qpos == tuple(range(free.qposadr[0], free.qposadr[0] + 7))
    assert b.free_dof == tuple(range(free.dofadr[0], free.dofadr[0] + 6))
    assert (b.wheel_radius, b.wheel_mass, b.stiffness, b.damping, b.travel) == (0.3, 120.0, 3.6e5, 3.0e4, 0.15)
    names = [f"{s}_{i}" for s, xs in (("right", RIGHT_X), ("left", LEFT_X)) for i in range(1, 6)]
    rest = [(x, y, -H + 0.3) for y, xs in ((-1.12, RIGHT_X), (1.12, LEFT_X)) for x in xs]
    for k, name in enumerate(names):
        body, joint, sphere = model.body(p + "wheel_" + name), model.joint(p + "suspension_" + name), model.geom(p + "wheel_" + name)
        assert (b.wheel_body[k], b.wheel_geom[k]) == (body.id, sphere.id)
        assert (b.wheel_qpos[k], b.wheel_dof[k]) == (joint.qposadr[0], joint.dofadr[0])
        assert body.parentid[0] == decl.hull and np.allclose(b.wheel_rest[k], rest[k], atol=1e-12)
        assert joint.type[0] == mujoco.mjtJoint.mjJNT_SLIDE and np.array_equal(joint.axis, [0, 0, 1])
        assert tuple(joint.range) == (-0.15, 0.15) and joint.limited[0]
        assert sphere.type[0] == mujoco.mjtGeom.mjGEOM_SPHERE and sphere.size[0] == 0.3
        assert (sphere.condim[0], sphere.priority[0], sphere.contype[0], sphere.conaffinity[0]) == (1, 1, 2, 1)
        cyl = model.geom(p + "wheel_" + name + "_visual")
        assert cyl.type[0] == mujoco.mjtGeom.mjGEOM_CYLINDER and (cyl.contype[0], cyl.conaffinity[0], cyl.group[0]) == (0, 0, 1)
    for k, name in enumerate(declare3d.NOSES):
        g = model.geom(p + name)
        assert b.noses[k] == g.id and g.bodyid[0] == decl.hull and g.type[0] == mujoco.mjtGeom.mjGEOM_CAPSULE
        assert (g.condim[0], g.priority[0], g.contype[0], g.conaffinity[0]) == (1, 1, 2, 1)


def test_the_planar_vehicle_reads_as_before():
    model = mujoco.MjModel.from_xml_path(str(vehicle_path("paper").with_name("scene.xml")))
    decl = declare.read_vehicle(model)
    assert decl.body == "planar" and decl.body3d is None
    assert decl.qpos == tuple(model.joint(n).qposadr[0] for n in ("slide_x", "slide_y", "yaw"))


def test_composite_mass_properties_are_the_declared(flat):
    """The hull's own inertial is the composite minus the wheels', so MuJoCo's subtree values
    (mj_setConst) and the tensor summed body by body give the declared m, CoG and Ixx, Iyy, Izz."""
    model, decl = flat
    data = mujoco.MjData(model)
    mujoco.mj_setConst(model, data)
    mujoco.mj_resetData(model, data)         # mj_setConst leaves the springs' qpos in data
    mujoco.mj_forward(model, data)
    hull = decl.hull
    assert model.body_subtreemass[hull] == pytest.approx(M, rel=1e-12)
    assert np.allclose(data.subtree_com[hull], data.xpos[hull], atol=1e-9)       # CoG at the hull origin
    assert data.xpos[hull][2] == pytest.approx(H, abs=1e-12)
    tensor = declare3d.hull_inertia(model, data, hull)
    assert np.allclose(tensor, np.diag([9000.0, 20000.0, 22325.0]), rtol=0, atol=0.05)   # 6 digits as saved
    # (the plugin's force body adds its 1e-9 kg: plugin.declare.FORCE_BODY_MASS)
    assert decl.vehicle.mass == pytest.approx(M, rel=1e-12) and decl.vehicle.yaw_inertia == pytest.approx(22325.0, rel=3e-6)
    # By hand: 10 wheels of 120 kg at the shoes, r_w = 0.3 m below the CoG by H - r_w.
    xs = np.array(RIGHT_X + LEFT_X)
    ys = np.array([-1.12] * 5 + [1.12] * 5)
    z = -H + 0.3
    m_h = M - 10 * 120.0
    com = -120.0 * np.array([xs.sum(), ys.sum(), 10 * z]) / m_h
    assert model.body_mass[hull] == m_h and np.allclose(model.body_ipos[hull], com, atol=1e-12)
    i_xx_w = 120.0 * (3 * 0.3**2 + 0.18**2) / 12      # solid cylinder, axle along y, half-width 0.3 r_w
    i_xx = 9000.0 - 10 * i_xx_w - 120.0 * np.sum(ys**2 + z**2) - m_h * (com[1] ** 2 + com[2] ** 2)
    r = np.zeros(9)
    mujoco.mju_quat2Mat(r, model.body_iquat[hull])
    r = r.reshape(3, 3)
    own = r @ np.diag(model.body_inertia[hull]) @ r.T
    assert own[0, 0] == pytest.approx(i_xx, rel=1e-5)


def test_at_rest_on_flat_ground_the_wheels_carry_section_8s_loads(flat):
    model, decl = flat
    data = settle(model, decl)
    assert np.max(np.abs(data.qvel)) < 1e-5
    loads = wheel_loads(model, data, decl)
    want = np.array(TABLE1_REST * 2)
    assert np.max(np.abs(loads / want - 1.0)) < 0.005, loads
    assert loads.sum() == pytest.approx(M * G, rel=1e-6)
    pitch, roll = pitch_roll_deg(data, decl.hull)
    assert abs(pitch) < 0.05 and abs(roll) < 0.05
    assert data.ncon == 10          # only the spheres touch: the noses and the hull stay clear


@pytest.mark.parametrize("grade, cross", [(15.0, 0.0), (8.0, 12.0)])
def test_on_a_tilted_plane_the_normal_loads_sum_to_m_g_cos(grade, cross):
    """Frictionless wheels: the hull is held by a force along the plane (no normal part), so the
    ground's normal forces carry m g cos(tilt) exactly."""
    model = scene(grade=grade, cross=cross).compile()
    decl = declare.read_vehicle(model, "a/")
    data = mujoco.MjData(model)
    placement.place(model, data, decl, 2.0, -1.0, math.radians(25.0))
    n = ground.slope_frame(grade, cross)[:, 2]
    g = model.opt.gravity
    along = g - (g @ n) * n
    data = settle(model, decl, data, seconds=2.0, hold=-M * along)
    cos_tilt = n[2]
    assert wheel_loads(model, data, decl).sum() == pytest.approx(M * G * cos_tilt, rel=1e-5)
    assert np.allclose(data.qpos[:2], (2.0, -1.0), atol=2e-3)


def test_the_saved_xml_reloads_bit_for_bit(tmp_path):
    spec = scene(pos=(3.3, 1.7), yaw_deg=-117.3)
    model = spec.compile()
    path = tmp_path / "vehicle3d.xml"
    path.write_text(spec.to_xml())
    again = mujoco.MjModel.from_xml_path(str(path))
    differ = [n for n in dir(model) if not n.startswith("_") and isinstance(getattr(model, n, None), np.ndarray)
              and not np.array_equal(getattr(model, n), getattr(again, n), equal_nan=True)]
    assert differ == []
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, nstep=300)
    code = (f"import mujoco; m = mujoco.MjModel.from_xml_path({str(path)!r}); d = mujoco.MjData(m); "
            f"mujoco.mj_step(m, d, nstep=300); print(d.qpos.tobytes().hex())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == data.qpos.tobytes().hex()


def test_beside_a_planar_vehicle_with_its_plugin():
    from trackforce.mj import plugin

    plugin.register()
    spec = scene(pos=(0.0, 6.0))
    add_vehicle(spec, "paper", prefix="b/", pos=(0.0, -6.0))
    model = spec.compile()
    data = mujoco.MjData(model)
    data.ctrl[model.actuator("b/track_right").id] = 2.0
    data.ctrl[model.actuator("b/track_left").id] = 2.0
    mujoco.mj_step(model, data, nstep=500)
    assert plugin.status(model, data, "b/").endswith("ok")
    assert declare.read_vehicle(model, "b/").body == "planar" and declare.read_vehicle(model, "a/").body == "3d"
    assert data.qpos[model.joint("b/slide_x").qposadr[0]] > 0.5
    assert all(w.number == 0 for w in data.warning)


def test_an_unknown_body_is_named():
    spec = mujoco.MjSpec()
    with pytest.raises(ValueError, match="body must be one of"):
        add_vehicle(spec, "paper", prefix="a/", body="2d")


def test_a_drivetrain_on_the_3d_hull():
    model = scene(drivetrain="servo").compile()
    decl = declare.read_vehicle(model, "a/")
    assert min(decl.sprockets) >= 0 and declare.drivetrain(model, decl).mode == "servo"
    assert model.body_subtreemass[decl.hull] == pytest.approx(M, rel=1e-12)
    data = mujoco.MjData(model)
    data.ctrl[:] = 2.0
    mujoco.mj_step(model, data, nstep=200)
    assert np.allclose(data.qvel[list(decl.sprockets)], 2.0 / decl.vehicle.sprocket_radius, rtol=1e-3)


def test_the_noses_clear_flat_ground_and_meet_a_kerb_first(flat):
    model, decl = flat
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    for g in decl.body3d.noses:       # lowest point of each capsule: its lower end's centre minus its radius
        axis = data.geom_xmat[g].reshape(3, 3)[:, 2]
        ends = data.geom_xpos[g] + np.outer((-1, 1), model.geom_size[g][1] * axis)
        assert min(ends[:, 2]) - model.geom_size[g][0] == pytest.approx(body3d.NOSE_CLEARANCE * decl.body3d.wheel_radius, abs=1e-5)
    for height in (0.12, 0.2, 0.3):
        spec = scene()
        spec.worldbody.add_geom(name="kerb", type=mujoco.mjtGeom.mjGEOM_BOX, size=[1, 3, height / 2],
                                pos=[4.0, 0, height / 2])
        model = spec.compile()
        data = mujoco.MjData(model)
        kerb = model.geom("kerb").id
        adr = model.joint("a/free").qposadr[0]
        for step in range(3000):                    # creep forward 1 mm at a time, no dynamics
            data.qpos[adr] = 1e-3 * step
            mujoco.mj_fwdPosition(model, data)
            touching = [c.geom2 if c.geom1 == kerb else c.geom1 for c in data.contact[:data.ncon] if kerb in (c.geom1, c.geom2)]
            if touching:
                break
        assert touching and all(model.geom(g).name.startswith("a/nose_") for g in touching), (height, touching)


def test_running_gear_numerics_and_bad_values():
    spec = mujoco.MjSpec.from_file(str(vehicle_path("paper")))
    spec.numeric("tf_suspension").data = [2.0e5, 1.0e4, 0.1]
    body3d.make_3d(spec)
    model = spec.compile()
    b = declare.read_vehicle(model).body3d
    assert (b.stiffness, b.damping, b.travel) == (2.0e5, 1.0e4, 0.1)
    for name, data, match in (("tf_wheel", [0.3, 1400.0], "wheels' masses"),
                              ("tf_wheel", [0.3, 900.0], "not physical"),
                              ("tf_suspension", [-1.0, 0.0, 0.1], "stiffness must be > 0"),
                              ("tf_wheel", [1.2, 100.0], "below the CoG height")):
        spec = mujoco.MjSpec.from_file(str(vehicle_path("paper")))
        spec.numeric(name).data = data
        with pytest.raises(DeclarationError, match=match):
            body3d.make_3d(spec)


def test_a_hull_whose_centre_of_mass_is_off_its_origin_is_recentred():
    spec = mujoco.MjSpec.from_file(str(vehicle_path("paper")))
    spec.body("hull").ipos = [0.0, 0.0, 0.2]
    site = spec.site("sensor")
    before = np.array(site.pos)
    body3d.make_3d(spec)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    hull = model.body("hull").id
    assert np.allclose(data.subtree_com[hull], data.xpos[hull], atol=1e-9)
    assert np.allclose(model.site("sensor").pos, before - [0, 0, 0.2], atol=1e-12)
    assert np.allclose(model.site("shoe_right_1").pos, [1.355, -1.12, -H], atol=1e-12)


def test_inertia_helpers_are_the_parallel_axis_theorem():
    rng = np.random.default_rng(3)
    parts = [inertia.cylinder(m, 0.3, 0.1, axis=1, com=rng.normal(size=3)) for m in (5.0, 7.0, 11.0)]
    whole = inertia.combine(parts)
    left = inertia.remove(whole, parts[1:])
    assert left.mass == pytest.approx(5.0) and np.allclose(left.com, parts[0].com)
    assert np.allclose(left.inertia, parts[0].inertia, atol=1e-12)
    point = rng.normal(size=3)
    d = parts[0].com - point
    assert np.allclose(parts[0].about(point), parts[0].inertia + 5.0 * (d @ d * np.eye(3) - np.outer(d, d)))
    moments, quat = inertia.principal(whole.inertia)
    r = np.zeros(9)
    mujoco.mju_quat2Mat(r, quat)
    r = r.reshape(3, 3)
    assert np.allclose(r @ np.diag(moments) @ r.T, whole.inertia, rtol=1e-5)
    assert all(inertia.six_digits(v) == v for v in quat)


def test_across_a_slope_the_tracks_split_the_weight_as_section_13_says():
    """Held at the ground under the CoG by a force along the plane (what the tracks' shear will
    do), the track totals are W cos(phi)/2 +- W H sin(phi)/B within 3 % (MODEL.md section 13)."""
    phi = 15.0
    model = scene(cross=phi).compile()
    decl = declare.read_vehicle(model, "a/")
    data = mujoco.MjData(model)
    placement.place(model, data, decl, 0.0, 0.0, 0.0)
    n = ground.slope_frame(0.0, phi)[:, 2]
    g = model.opt.gravity
    hold = -M * (g - (g @ n) * n)
    pulls = normal_loads(decl.vehicle, 0.0, 0.0, (0.0, 0.0)).pulls
    dofs = decl.body3d.wheel_dof
    for _ in range(3000):
        data.qfrc_applied[:] = 0.0
        data.qfrc_applied[[dofs[0], dofs[4], dofs[5], dofs[9]]] = pulls
        mujoco.mj_kinematics(model, data)
        foot = data.xpos[decl.hull] - H * data.xmat[decl.hull].reshape(3, 3)[:, 2]
        mujoco.mj_applyFT(model, data, hold, np.zeros(3), foot, decl.hull, data.qfrc_applied)
        mujoco.mj_step(model, data)
    loads = wheel_loads(model, data, decl)
    w, s = M * G, math.sin(math.radians(phi))
    downhill, uphill = w * math.cos(math.radians(phi)) / 2 + w * H * s / 2.24, w * math.cos(math.radians(phi)) / 2 - w * H * s / 2.24
    assert loads[:5].sum() == pytest.approx(downhill, rel=0.03)     # the right track is downhill (+y rises)
    assert loads[5:].sum() == pytest.approx(uphill, rel=0.03)
