"""trackforce.mj.ground_shapes and the 3-D part of mj.geometry: the ground of a compiled model as
plain data, against MuJoCo's own kinematics, and a 3-D vehicle's drawing geometry."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

import trackforce
from trackforce.mj import ground
from trackforce.mj.declare import read_vehicle
from trackforce.mj.geometry import vehicle_geometry
from trackforce.mj.ground_shapes import ground_of

WEDGE = [0, -1, 0, 2, -1, 0, 2, -1, 0.5, 0, 1, 0, 2, 1, 0, 2, 1, 0.5]


def scene(vehicle: str | None = "3d") -> mujoco.MjSpec:
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.add_texture(name="checker", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
                     rgb1=[0.8, 0.2, 0.2], rgb2=[0.2, 0.2, 0.6], width=64, height=64)
    mat = spec.add_material(name="floor")
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "checker"
    mat.rgba = [1.0, 1.0, 0.5, 1.0]
    w = spec.worldbody
    w.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05], material="floor")
    kerb = w.add_body(name="kerb", pos=[15, 2, 0], euler=[0, 0, 0.3])
    kerb.add_geom(name="kerb", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.5, 3, 0.1], pos=[0, 0, 0.1],
                  euler=[0.05, 0, 0], rgba=[0.6, 0.5, 0.4, 1])
    spec.add_mesh(name="wedge", uservert=WEDGE)
    w.add_geom(name="wedge", type=mujoco.mjtGeom.mjGEOM_MESH, meshname="wedge", pos=[25, -3, 0], euler=[0, 0, 0.7])
    w.add_geom(name="ghost", type=mujoco.mjtGeom.mjGEOM_BOX, size=[1, 1, 1], pos=[0, 30, 1], contype=0,
               conaffinity=0, group=3)
    w.add_geom(name="glass", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[1, 0, 0], pos=[0, -30, 1], rgba=[1, 1, 1, 0])
    ground.bumps(spec, length=6.0, width=4.0, centre=(40.0, 0.0))
    crate = w.add_body(name="crate", pos=[8, 0, 0.5])
    crate.add_freejoint()
    crate.add_geom(name="crate", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.5, 0.5, 0.5])
    if vehicle is not None:
        trackforce.add_vehicle(spec, "paper", prefix="a/", body=vehicle)
    return spec


@pytest.fixture(scope="module")
def model():
    return scene().compile()


def test_the_ground_is_the_worlds_geoms_where_mujoco_has_them(model):
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    desc = ground_of(model)
    assert [g.name for g in desc.geoms] == ["floor", "wedge", "ghost", "glass", "bumps", "kerb"]   # no crate, no vehicle
    for g in desc.geoms:
        gid = model.geom(g.name).id
        np.testing.assert_allclose(g.pos, data.geom_xpos[gid], atol=1e-12)
        np.testing.assert_allclose(g.rot, data.geom_xmat[gid].reshape(3, 3), atol=1e-12)
    kinds = {g.name: g.kind for g in desc.geoms}
    assert kinds == {"floor": "plane", "wedge": "mesh", "ghost": "box", "glass": "sphere", "bumps": "hfield",
                     "kerb": "box"}
    seen = {g.name: (g.touches, g.drawn) for g in desc.geoms}
    assert seen["ghost"] == (False, False) and seen["glass"] == (True, False) and seen["kerb"] == (True, True)


def test_heightfield_and_mesh_data_are_in_the_world(model):
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    desc = {g.name: g for g in ground_of(model).geoms}
    bumps = desc["bumps"]
    nrow, ncol = bumps.heights.shape
    rx, ry = bumps.size[:2]
    for i, j in ((3, 7), (40, 100), (nrow - 1, ncol - 1)):
        x = bumps.pos[0] - rx + 2 * rx * j / (ncol - 1)
        y = bumps.pos[1] - ry + 2 * ry * i / (nrow - 1)
        assert bumps.pos[2] + bumps.heights[i, j] == pytest.approx(ground.height(model, data, x, y), abs=1e-5)
    wedge = desc["wedge"]
    gid = model.geom("wedge").id
    m = model.geom_dataid[gid]
    adr, n = model.mesh_vertadr[m], model.mesh_vertnum[m]
    world = data.geom_xpos[gid] + model.mesh_vert[adr:adr + n] @ data.geom_xmat[gid].reshape(3, 3).T
    np.testing.assert_allclose(wedge.vertices, world, atol=1e-5)
    assert wedge.faces.shape == (model.mesh_facenum[m], 3)
    top = wedge.vertices[:, 2].max()
    assert top == pytest.approx(0.5, abs=1e-6)                   # the wedge as written, turned about z


def test_a_textured_floor_is_its_materials_colour_times_the_textures_mean(model):
    floor = ground_of(model).geoms[0]
    mean = (np.array([0.8, 0.2, 0.2]) + np.array([0.2, 0.2, 0.6])) / 2     # a checker: half each
    want = np.round(255 * np.array([1.0, 1.0, 0.5]) * mean).astype(int)
    assert np.abs(np.array(floor.rgba[:3]) - want).max() <= 2 and floor.rgba[3] == 255


def test_a_3d_vehicles_geometry_has_its_running_gear_and_ground(model):
    decl = read_vehicle(model, "a/")
    geometry = vehicle_geometry(model, decl)
    body = decl.body3d
    gear = geometry.gear3d
    assert gear.wheel_rest == body.wheel_rest and gear.wheel_radius == body.wheel_radius == geometry.wheel_radius
    assert gear.track_ends == body.track_ends and gear.travel == body.travel
    for (centre, quat, half, radius), g in zip(gear.noses, body.noses):
        np.testing.assert_allclose(centre, model.geom_pos[g])
        np.testing.assert_allclose(quat, model.geom_quat[g])
        assert (half, radius) == (model.geom_size[g][1], model.geom_size[g][0])
    assert [g.name for g in geometry.ground.geoms][0] == "floor"
    assert geometry == vehicle_geometry(model, decl)               # the ground is left out of ==


def test_a_planar_vehicles_geometry_is_unchanged():
    model = scene(vehicle="planar").compile()
    geometry = vehicle_geometry(model, read_vehicle(model, "a/"))
    assert geometry.gear3d is None and geometry.ground is None
    assert geometry.wheel_radius == pytest.approx(float(model.geom("a/wheel_right_1").size[0]))
