"""The text of a vehicle folder (``mjcf/<name>/``) for a ``design.Design``: the vehicle's MJCF,
its scene and its README, laid out like mjcf/paper/ (MuJoCo Menagerie's layout).

The vehicle file declares what ``declare.read_vehicle`` reads (hull with its planar joints, shoe
sites, sensor site, the ``tf_*`` numerics, the track actuators) and the 3-D mode's numerics
(``tf_suspension``, ``tf_wheel``, ``tf_track_ends``; MODEL.md section 13); it has no
``<option>``: the scene sets the time step.
"""

from __future__ import annotations

import math

from .design import SIDES, Design, hull_geoms


def num(v: float) -> str:
    """A number as the files write it: at most 10 significant digits, no trailing zeros."""
    text = f"{float(v):.10g}"
    return "0" if text == "-0" else text


def nums(values) -> str:
    return " ".join(num(v) for v in values)


def _geom_xml(g) -> str:
    attrs = [f'name="{g.name}"', f'type="{g.type}"', f'pos="{nums(g.pos)}"', f'size="{nums(g.size)}"']
    if g.axle:
        attrs.append('euler="1.5707963 0 0"')
    elif g.pitch:
        attrs.append(f'euler="0 {num(g.pitch)} 0"')
    attrs.append(f'material="{g.material}"')
    if g.visual:
        return f'      <geom class="tf_visual" {" ".join(attrs)}/>'
    return f'      <geom {" ".join(attrs)} density="0" friction="0.5 0.005 0.0001"/>'


def vehicle_xml(d: Design, source: str = "") -> str:
    """The vehicle's MJCF text (attachable: no ``<option>``)."""
    v = d.vehicle
    h = v.cog_height
    pl, pw = v.shoe_length, v.shoe_width
    length, width, height = d.hull_size
    made = f"\n  Written by `trackforce vehicle new` from {source}." if source else ""
    lines = [f"""<!--
  {d.name}: a tracked vehicle for trackforce (the `tf_*` declarations of mjcf/paper/paper.xml).{made}

  Frames: the hull body's origin is the vehicle's centre of gravity (CoG), x forward, y left,
  z up; it stands H = {num(h)} m above the ground and moves in the plane on three joints (slide X,
  slide Y, hinge Z). Track 1 is the RIGHT track (y < 0), track 2 the LEFT (y > 0).
  The hull's <inertial> is the whole vehicle's (mass, Ixx, Iyy, Iz about the CoG). One box site
  per loaded shoe, `shoe_<side>_<i>` (i = 1 front ... n rear), half-sizes (pl/2, pw/2, -); the
  site `sensor` is the reported point. The hull box is the only collision geometry (its bottom
  {num(d.hull_bottom)} m above the ground); wheels and tracks are visual only. No <option>: the
  scene that includes or attaches this file sets the time step.
-->
<mujoco model="{d.name}">
  <compiler angle="radian"/>

  <default>
    <default class="tf_visual">
      <geom contype="0" conaffinity="0" group="1" density="0"/>
    </default>
    <default class="tf_shoe">
      <site type="box" size="{nums((pl / 2, pw / 2, 0.005))}" group="3" rgba="0.9 0.6 0.1 1"/>
    </default>
  </default>

  <asset>
    <material name="tf_hull" rgba="0.42 0.45 0.33 1"/>
    <material name="tf_track" rgba="0.15 0.15 0.15 1"/>
    <material name="tf_wheel" rgba="0.3 0.3 0.3 1"/>
  </asset>

  <worldbody>
    <!-- z = H: the CoG height above the ground plane z = 0. -->
    <body name="hull" pos="0 0 {num(h)}">
      <joint name="slide_x" type="slide" axis="1 0 0" damping="0"/>
      <joint name="slide_y" type="slide" axis="0 1 0" damping="0"/>
      <joint name="yaw" type="hinge" axis="0 0 1" damping="0"/>
      <!-- The whole vehicle: m = {num(v.mass)} kg; Ixx, Iyy, Iz about the CoG [kg m^2]. -->
      <inertial pos="0 0 0" mass="{num(v.mass)}" diaginertia="{nums((d.roll_inertia, d.pitch_inertia, v.yaw_inertia))}"/>

      <!-- Hull box {num(length)} x {num(width)} x {num(height)} m; wheels, sprockets, idlers, tracks. -->"""]
    lines += [_geom_xml(g) for g in hull_geoms(d)]
    lines.append("\n      <!-- Loaded track shoes, one under each road wheel, on the ground (z = -H). -->")
    for side in SIDES:
        tr = v.right if side == "right" else v.left
        for i, x in enumerate(tr.wheel_x, start=1):
            lines.append(f'      <site class="tf_shoe" name="shoe_{side}_{i}" pos="{nums((x, tr.y, -h))}"/>')
    sx, sy = v.sensor
    top = d.ground + d.hull_bottom + height
    lines.append(f"""
      <!-- The reported sensor point (x, y) = ({num(sx)}, {num(sy)}) m, on the hull's top. -->
      <site name="sensor" pos="{nums((sx, sy, top))}" size="{num(0.02 * max(length, 0.5))}" rgba="1 0 0 1"/>
    </body>
  </worldbody>

  <actuator>
    <!-- Commanded track speeds Vt, m/s (kinematic input): no force (gain 0), trackforce reads
         their ctrl. Right = track 1, left = track 2. -->
    <general name="track_right" joint="yaw" gainprm="0" biastype="none"/>
    <general name="track_left" joint="yaw" gainprm="0" biastype="none"/>
  </actuator>

  <custom>
    <!-- Marks the hull as a trackforce vehicle; the value is the declaration format version. -->
    <numeric name="tf_vehicle" data="1"/>
    <!-- H, m: CoG height above the ground (load transfer, Eqs. 23-27; 0: none). -->
    <numeric name="tf_cog_height" data="{num(h)}"/>
    <!-- Tp, N: static track pretension (Eqs. 28-39). -->
    <numeric name="tf_pretension" data="{num(v.pretension)}"/>
    <!-- kx, ky: cells per shoe along x and along y (Fig. 2b). -->
    <numeric name="tf_cells" data="{v.cells[0]} {v.cells[1]}"/>
    <!-- theta_f, deg, right then left: track approach angle at the front wheel (Eqs. 40-41). -->
    <numeric name="tf_approach_deg" data="{nums((v.right.approach_deg, v.left.approach_deg))}"/>
    <!-- theta_r, deg, right then left: track departure angle at the rear wheel (Eqs. 42-43). -->
    <numeric name="tf_departure_deg" data="{nums((v.right.departure_deg, v.left.departure_deg))}"/>
    <!-- r_s, m: sprocket pitch radius (turns sprocket speeds into track speeds). -->
    <numeric name="tf_sprocket_radius" data="{num(v.sprocket_radius)}"/>
    <!-- Terrain under this vehicle: mu (-), K (m), f_r (-) (Eqs. 55-65); a scene may override. -->
    <numeric name="tf_terrain" data="{nums((d.terrain.friction, d.terrain.shear_modulus, d.terrain.motion_resistance))}"/>
    <!-- 3-D mode (MODEL.md section 13): k_s N/m, c_s N s/m, +- travel m of each road wheel. -->
    <numeric name="tf_suspension" data="{nums(d.suspension)}"/>
    <!-- 3-D mode: r_w m (axle height above the ground), m_w kg (a road wheel and its share of the arm). -->
    <numeric name="tf_wheel" data="{nums((d.wheel_radius, d.wheel_mass))}"/>
    <!-- 3-D mode: the track loop's front and rear wheels (sprocket, idler) in the hull frame:
         x_front z_front r_front x_rear z_rear r_rear, m. -->
    <numeric name="tf_track_ends" data="{nums(d.track_ends)}"/>{_slip_xml(d)}
  </custom>
</mujoco>
""")
    return "\n".join(lines)


def _slip_xml(d: Design) -> str:
    if d.slip is None:
        return ""
    return (f"\n    <!-- The slip model (MODEL.md section 5) this vehicle runs when the options name none. -->"
            f"\n    <text name=\"tf_slip\" data=\"{d.slip}\"/>")


def scene_xml(d: Design) -> str:
    """The vehicle on a floor with a light and the scene's time step (Euler)."""
    length = max(d.hull_size[0], 0.5)
    return f"""<!-- {d.name} on flat, firm ground. trackforce replaces the track-ground contact, so the
     floor only shows where the ground is: the hull never touches it. -->
<mujoco model="{d.name} scene">
  <include file="{d.name}.xml"/>

  <option timestep="{num(d.timestep)}" integrator="Euler"/>

  <statistic center="0 0 {num(d.vehicle.cog_height)}" extent="{num(1.6 * length)}"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="120" elevation="-25" offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.25 0.26 0.25"
             rgb2="0.2 0.21 0.2" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light pos="0 0 {num(10 * length / 5)}" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="groundplane"/>
  </worldbody>
</mujoco>
"""


def readme(d: Design, source: str, v_eps: float, step_note: str | None = None) -> str:
    """The folder's README: what it holds, the parameters with units and where each is declared."""
    v = d.vehicle
    r, l = v.right, v.left
    rows = [
        ("n (road wheels per track)", f"{r.n}, {l.n}", "sites `shoe_right_1..`, `shoe_left_1..`"),
        ("m", f"{num(v.mass)} kg", "`<inertial mass>` of `hull`"),
        ("Ixx, Iyy, Iz (about the CoG)", f"{num(d.roll_inertia)}, {num(d.pitch_inertia)}, {num(v.yaw_inertia)} kg m²",
         "`<inertial diaginertia>` of `hull`"),
        ("H", f"{num(v.cog_height)} m", "`tf_cog_height` [m]; also the hull's height above the floor"),
        ("Tp", f"{num(v.pretension)} N", "`tf_pretension` [N]"),
        ("B (L1, L2)", f"{num(v.tread)} m ({num(-r.y)}, {num(l.y)})", "y of the shoe sites [m]"),
        ("xw (right)", ", ".join(num(x) for x in r.wheel_x) + " m", "x of `shoe_right_i`"),
        ("xw (left)", ", ".join(num(x) for x in l.wheel_x) + " m", "x of `shoe_left_i`"),
        ("pl, pw", f"{num(v.shoe_length)} m, {num(v.shoe_width)} m", "shoe site half-sizes [m]"),
        ("kx × ky", f"{v.cells[0]} × {v.cells[1]}", "`tf_cells`"),
        ("θf (right, left)", f"{r.approach_deg:.4g}°, {l.approach_deg:.4g}°", "`tf_approach_deg` [deg]"),
        ("θr (right, left)", f"{r.departure_deg:.4g}°, {l.departure_deg:.4g}°", "`tf_departure_deg` [deg]"),
        ("r_s", f"{num(v.sprocket_radius)} m", "`tf_sprocket_radius` [m]"),
        ("μ, K, f_r", f"{num(d.terrain.friction)}, {num(d.terrain.shear_modulus)} m, {num(d.terrain.motion_resistance)}",
         "`tf_terrain` [-, m, -]"),
        ("sensor (x, y)", f"({num(v.sensor[0])}, {num(v.sensor[1])}) m", "site `sensor`"),
        ("k_s, c_s, travel (3-D)", f"{num(d.suspension[0])} N/m, {num(d.suspension[1])} N s/m, ±{num(d.suspension[2])} m",
         "`tf_suspension`"),
        ("r_w, m_w (3-D)", f"{num(d.wheel_radius)} m, {num(d.wheel_mass)} kg", "`tf_wheel`"),
        ("track ends (3-D)", "front (" + ", ".join(num(x) for x in d.front) + "), rear ("
         + ", ".join(num(x) for x in d.rear) + ") m", "`tf_track_ends` (x, z, r, hull frame)"),
        ("time step", f"{num(d.timestep)} s", "`scene.xml` `<option timestep>`"),
    ]
    if d.slip is not None:
        rows.append(("slip model", d.slip, "`<text name=\"tf_slip\">` (when the options name none)"))
    table = "\n".join(f"| {a} | {b} | {c} |" for a, b, c in rows)
    notes = "".join(f"- {n}\n" for n in d.notes + ((step_note,) if step_note else ()) + _angle_notes(d))
    return f"""# `{d.name}`: a tracked vehicle for trackforce

Written by `trackforce vehicle new {source}`. Laid out like a MuJoCo Menagerie model:

| file | what |
|---|---|
| `{d.name}.xml` | the vehicle: hull body with its three planar joints, visuals, shoe sites, sensor site, track actuators and the `tf_*` declarations. No `<option>`: attach it to any scene (`trackforce.add_vehicle(spec, "{d.name}.xml")`). |
| `scene.xml` | the vehicle on a floor, with a light and its time step ({num(d.timestep)} s, Euler). |

## Parameters, and where each is declared

| parameter | value | declared as |
|---|---|---|
{table}

Positions are in the hull frame, whose origin is the CoG (the hull's centre of mass). At the
scene's time step the default v_ε is {v_eps:.3g} m/s (MODEL.md §6 and its notes).

{notes}"""


def _angle_notes(d: Design) -> tuple[str, ...]:
    """A README line on the track angles, as ``design.track_angles`` finds them from the shapes."""
    from .design import track_angles

    shapes = [track_angles(d, side) for side in SIDES]
    declared = [(tr.approach_deg, tr.departure_deg) for tr in (d.vehicle.right, d.vehicle.left)]
    if all(math.isclose(a, b) for s, t in zip(shapes, declared) for a, b in zip(s, t)):
        return ("θf and θr are the angles of the track's runs from the first and last road wheels to the "
                "front and rear wheels of its loop (its outer tangents).",)
    return ()
