<!-- Generated from scene_bare.xml and paper.xml (in place of its include) with the engine
     plugin trackforce.tracks (tools/make_scenes.py; trackforce vehicle new for a vehicle of a
     table): do not edit by hand (edit paper.xml or scene_bare.xml and generate it again). The
     vehicle's track forces are computed by the plugin, so load this file once it is registered:
         import trackforce, trackforce.mj.plugin; trackforce.mj.plugin.register()
     Without it MuJoCo refuses the file, naming the plugin it lacks. The numeric tf_par is
     filled by the plugin when the model is loaded. -->
<mujoco model="paper scene">
  <extension>
    <plugin plugin="trackforce.tracks">
      <instance name="tf_plugin">
        <config key="nstate" value="8138" />
        <config key="noutput" value="83" />
      </instance>
    </plugin>
  </extension>
  <compiler angle="radian" />
  <default>
    <default class="tf_visual">
      <geom contype="0" conaffinity="0" group="1" density="0" />
    </default>
    <default class="tf_shoe">
      <site type="box" size="0.207 0.028 0.005" group="3" rgba="0.9 0.6 0.1 1" />
    </default>
  </default>
  <asset>
    <material name="tf_hull" rgba="0.42 0.45 0.33 1" />
    <material name="tf_track" rgba="0.15 0.15 0.15 1" />
    <material name="tf_wheel" rgba="0.3 0.3 0.3 1" />
  </asset>
  <worldbody>
    <!-- z = H = 1.028 m: the CoG height above the ground plane z = 0. -->
    <body name="hull" pos="0 0 1.028">
      <joint name="slide_x" type="slide" axis="1 0 0" damping="0" />
      <joint name="slide_y" type="slide" axis="0 1 0" damping="0" />
      <joint name="yaw" type="hinge" axis="0 0 1" damping="0" />
      <!-- The whole vehicle's mass properties about its CoG. Ixx and Iyy take no part in planar
           motion; the 3-D vehicle rolls and pitches with them (estimates, not in the paper: a
           uniform box of the hull's size scaled to the paper's Iz). -->
      <inertial pos="0 0 0" mass="13200" diaginertia="9000 20000 22325" />
      <!-- Collision body: x -2.6..2.6, y -1.35..1.35, z 0.45..2.0 m above the ground. -->
      <geom name="hull_collision" type="box" pos="0 0 0.197" size="2.6 1.35 0.775" material="tf_hull" density="0" friction="0.5 0.005 0.0001" />
      <!-- Track outlines (visual): the upper run and the ground run of each track. -->
      <geom class="tf_visual" name="track_right_upper" type="box" pos="0.056 -1.12 -0.35" size="2.75 0.2 0.03" material="tf_track" />
      <geom class="tf_visual" name="track_right_lower" type="box" pos="0.021 -1.12 -1.013" size="1.55 0.2 0.015" material="tf_track" />
      <geom class="tf_visual" name="track_left_upper" type="box" pos="0.126 1.12 -0.35" size="2.75 0.2 0.03" material="tf_track" />
      <geom class="tf_visual" name="track_left_lower" type="box" pos="0.091 1.12 -1.013" size="1.55 0.2 0.015" material="tf_track" />
      <!-- Road wheels (visual), radius 0.3 m, axles 0.3 m above the ground. -->
      <geom class="tf_visual" name="wheel_right_1" type="cylinder" pos="1.355 -1.12 -0.728" euler="1.5708 0 0" size="0.3 0.09" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_right_2" type="cylinder" pos="0.688 -1.12 -0.728" euler="1.5708 0 0" size="0.3 0.09" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_right_3" type="cylinder" pos="0.022 -1.12 -0.728" euler="1.5708 0 0" size="0.3 0.09" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_right_4" type="cylinder" pos="-0.645 -1.12 -0.728" euler="1.5708 0 0" size="0.3 0.09" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_right_5" type="cylinder" pos="-1.313 -1.12 -0.728" euler="1.5708 0 0" size="0.3 0.09" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_left_1" type="cylinder" pos="1.425 1.12 -0.728" euler="1.5708 0 0" size="0.3 0.09" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_left_2" type="cylinder" pos="0.758 1.12 -0.728" euler="1.5708 0 0" size="0.3 0.09" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_left_3" type="cylinder" pos="0.092 1.12 -0.728" euler="1.5708 0 0" size="0.3 0.09" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_left_4" type="cylinder" pos="-0.575 1.12 -0.728" euler="1.5708 0 0" size="0.3 0.09" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_left_5" type="cylinder" pos="-1.243 1.12 -0.728" euler="1.5708 0 0" size="0.3 0.09" material="tf_wheel" />
      <!-- Loaded track shoes, one under each road wheel, on the ground (z = -H). -->
      <site class="tf_shoe" name="shoe_right_1" pos="1.355 -1.12 -1.028" />
      <site class="tf_shoe" name="shoe_right_2" pos="0.688 -1.12 -1.028" />
      <site class="tf_shoe" name="shoe_right_3" pos="0.022 -1.12 -1.028" />
      <site class="tf_shoe" name="shoe_right_4" pos="-0.645 -1.12 -1.028" />
      <site class="tf_shoe" name="shoe_right_5" pos="-1.313 -1.12 -1.028" />
      <site class="tf_shoe" name="shoe_left_1" pos="1.425 1.12 -1.028" />
      <site class="tf_shoe" name="shoe_left_2" pos="0.758 1.12 -1.028" />
      <site class="tf_shoe" name="shoe_left_3" pos="0.092 1.12 -1.028" />
      <site class="tf_shoe" name="shoe_left_4" pos="-0.575 1.12 -1.028" />
      <site class="tf_shoe" name="shoe_left_5" pos="-1.243 1.12 -1.028" />
      <!-- The paper's GPS antenna, (x, y) = (-0.931, -0.625) m. -->
      <site name="sensor" pos="-0.931 -0.625 0.97" size="0.05" rgba="1 0 0 1" />
      <body name="tf_force" pos="0 0 0">
        <inertial pos="0 0 0" mass="1e-09" diaginertia="0 0 0" />
        <plugin instance="tf_plugin" />
      </body>
    </body>
  </worldbody>
  <actuator>
    <!-- Commanded track speeds Vt, m/s (the paper's kinematic input). These actuators apply no
         force (gain 0); trackforce reads their ctrl. Right = track 1, left = track 2. -->
    <general name="track_right" joint="yaw" gainprm="0" biastype="none" />
    <general name="track_left" joint="yaw" gainprm="0" biastype="none" />
  </actuator>
  <custom>
    <!-- Marks the hull as a trackforce vehicle; the value is the declaration format version. -->
    <numeric name="tf_vehicle" data="1" />
    <!-- H, m: CoG height above the ground (load transfer, Eqs. 23-27). -->
    <numeric name="tf_cog_height" data="1.028" />
    <!-- Tp, N: static track pretension (Eqs. 28-39). -->
    <numeric name="tf_pretension" data="7770" />
    <!-- kx, ky: cells per shoe along x and along y (Fig. 2b). -->
    <numeric name="tf_cells" data="2 2" />
    <!-- theta_f, deg, right then left: track approach angle at the front wheel (Eqs. 40-41). -->
    <numeric name="tf_approach_deg" data="21.5 21.5" />
    <!-- theta_r, deg, right then left: track departure angle at the rear wheel (Eqs. 42-43). -->
    <numeric name="tf_departure_deg" data="29.6 29.6" />
    <!-- r_s, m: sprocket pitch radius (not in the paper; turns sprocket speeds into track speeds). -->
    <numeric name="tf_sprocket_radius" data="0.25" />
    <!-- Terrain under this vehicle: mu (-), K (m), f_r (-) (Eqs. 55-65); a scene may override. -->
    <numeric name="tf_terrain" data="0.9 0.075 0" />
    <!-- The 3-D vehicle only (MODEL.md section 13). Each road wheel's suspension: k_s (N/m),
         c_s (N s/m), travel (m, each way from rest): 36 mm static deflection, pitch damping
         ratio >= 0.5. -->
    <numeric name="tf_suspension" data="360000 30000 0.15" />
    <!-- r_w (m): road-wheel radius (the collision sphere's); m_w (kg): the mass that moves with
         each wheel, an estimate (not in the paper): a dual road wheel with its hub (about 60 kg),
         half its road arm (25 kg) and the track shoes under it (35 kg). -->
    <numeric name="tf_wheel" data="0.3 120" />
    <!-- tf_track_ends (optional): "x_front z_front r_front x_rear z_rear r_rear" (m, hull frame)
         of the track loop's end wheels (idler, sprocket), for the noses and the drawing; 6 values
         for both tracks or 12, right then left. Absent, as here: radius r_w, centres on the
         approach and departure runs at the hull's belly (0.45 m above the ground), that is
         x = 1.7358 / -1.57705 m (right) and 1.8058 / -1.50705 m (left), z = -0.578 m. -->
  </custom>
  <option timestep="0.001" integrator="Euler" />
  <statistic center="0 0 1" extent="8" />
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0" />
    <global azimuth="120" elevation="-25" offwidth="1280" offheight="720" />
  </visual>
  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072" />
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.25 0.26 0.25" rgb2="0.2 0.21 0.2" markrgb="0.8 0.8 0.8" width="300" height="300" />
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5" reflectance="0.1" />
  </asset>
  <worldbody>
    <light pos="0 0 10" dir="0 0 -1" directional="true" />
    <geom name="floor" type="plane" size="0 0 0.05" material="groundplane" />
  </worldbody>
  <sensor>
    <plugin instance="tf_plugin" name="tf_outputs" />
  </sensor>
  <custom>
    <numeric name="tf_par" size="568" />
  </custom>
</mujoco>
