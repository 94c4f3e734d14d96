<!-- Generated from scene_bare.xml and ugv.xml (in place of its include) with the engine
     plugin trackforce.tracks (tools/make_scenes.py; trackforce vehicle new for a vehicle of a
     table): do not edit by hand (edit ugv.xml or scene_bare.xml and generate it again). The
     vehicle's track forces are computed by the plugin, so load this file once it is registered:
         import trackforce, trackforce.mj.plugin; trackforce.mj.plugin.register()
     Without it MuJoCo refuses the file, naming the plugin it lacks. The numeric tf_par is
     filled by the plugin when the model is loaded. -->
<mujoco model="ugv scene">
  <extension>
    <plugin plugin="trackforce.tracks">
      <instance name="tf_plugin">
        <config key="nstate" value="8158" />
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
      <site type="box" size="0.05 0.05 0.005" group="3" rgba="0.9 0.6 0.1 1" />
    </default>
  </default>
  <asset>
    <material name="tf_hull" rgba="0.42 0.45 0.33 1" />
    <material name="tf_track" rgba="0.15 0.15 0.15 1" />
    <material name="tf_wheel" rgba="0.3 0.3 0.3 1" />
  </asset>
  <worldbody>
    <!-- z = H: the CoG height above the ground plane z = 0. -->
    <body name="hull" pos="0 0 0.25">
      <joint name="slide_x" type="slide" axis="1 0 0" damping="0" />
      <joint name="slide_y" type="slide" axis="0 1 0" damping="0" />
      <joint name="yaw" type="hinge" axis="0 0 1" damping="0" />
      <!-- The whole vehicle: m = 61.05 kg; Ixx, Iyy, Iz about the CoG [kg m^2]. -->
      <inertial pos="0 0 0" mass="61.05" diaginertia="4.5 4.5 4.5" />
      <!-- Hull box 0.7 x 0.5 x 0.25 m; wheels, sprockets, idlers, tracks. -->
      <geom name="hull_collision" type="box" pos="0 0 -0.025" size="0.35 0.25 0.125" material="tf_hull" density="0" friction="0.5 0.005 0.0001" />
      <geom class="tf_visual" name="wheel_right_1" type="cylinder" pos="0.2 -0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_right_2" type="cylinder" pos="0.1 -0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_right_3" type="cylinder" pos="0 -0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_right_4" type="cylinder" pos="-0.1 -0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_right_5" type="cylinder" pos="-0.2 -0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="drive_right" type="cylinder" pos="0.25 -0.303 -0.1544" size="0.0856 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="idler_right" type="cylinder" pos="-0.25 -0.303 -0.1544" size="0.0856 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="track_right_upper" type="box" pos="0 -0.303 -0.0638" size="0.25 0.05 0.005" material="tf_track" />
      <geom class="tf_visual" name="track_right_front" type="box" pos="0.225 -0.303 -0.245" size="0.025 0.05 0.005" euler="0 -3.141592654 0" material="tf_track" />
      <geom class="tf_visual" name="track_right_lower" type="box" pos="0 -0.303 -0.245" size="0.2 0.05 0.005" euler="0 -3.141592654 0" material="tf_track" />
      <geom class="tf_visual" name="track_right_rear" type="box" pos="-0.225 -0.303 -0.245" size="0.025 0.05 0.005" euler="0 -3.141592654 0" material="tf_track" />
      <geom class="tf_visual" name="wheel_left_1" type="cylinder" pos="0.2 0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_left_2" type="cylinder" pos="0.1 0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_left_3" type="cylinder" pos="0 0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_left_4" type="cylinder" pos="-0.1 0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_left_5" type="cylinder" pos="-0.2 0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="drive_left" type="cylinder" pos="0.25 0.303 -0.1544" size="0.0856 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="idler_left" type="cylinder" pos="-0.25 0.303 -0.1544" size="0.0856 0.04" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="track_left_upper" type="box" pos="0 0.303 -0.0638" size="0.25 0.05 0.005" material="tf_track" />
      <geom class="tf_visual" name="track_left_front" type="box" pos="0.225 0.303 -0.245" size="0.025 0.05 0.005" euler="0 -3.141592654 0" material="tf_track" />
      <geom class="tf_visual" name="track_left_lower" type="box" pos="0 0.303 -0.245" size="0.2 0.05 0.005" euler="0 -3.141592654 0" material="tf_track" />
      <geom class="tf_visual" name="track_left_rear" type="box" pos="-0.225 0.303 -0.245" size="0.025 0.05 0.005" euler="0 -3.141592654 0" material="tf_track" />
      <!-- Loaded track shoes, one under each road wheel, on the ground (z = -H). -->
      <site class="tf_shoe" name="shoe_right_1" pos="0.2 -0.303 -0.25" />
      <site class="tf_shoe" name="shoe_right_2" pos="0.1 -0.303 -0.25" />
      <site class="tf_shoe" name="shoe_right_3" pos="0 -0.303 -0.25" />
      <site class="tf_shoe" name="shoe_right_4" pos="-0.1 -0.303 -0.25" />
      <site class="tf_shoe" name="shoe_right_5" pos="-0.2 -0.303 -0.25" />
      <site class="tf_shoe" name="shoe_left_1" pos="0.2 0.303 -0.25" />
      <site class="tf_shoe" name="shoe_left_2" pos="0.1 0.303 -0.25" />
      <site class="tf_shoe" name="shoe_left_3" pos="0 0.303 -0.25" />
      <site class="tf_shoe" name="shoe_left_4" pos="-0.1 0.303 -0.25" />
      <site class="tf_shoe" name="shoe_left_5" pos="-0.2 0.303 -0.25" />
      <!-- The reported sensor point (x, y) = (0, 0) m, on the hull's top. -->
      <site name="sensor" pos="0 0 0.1" size="0.014" rgba="1 0 0 1" />
      <body name="tf_force" pos="0 0 0">
        <inertial pos="0 0 0" mass="1e-09" diaginertia="0 0 0" />
        <plugin instance="tf_plugin" />
      </body>
    </body>
  </worldbody>
  <actuator>
    <!-- Commanded track speeds Vt, m/s (kinematic input): no force (gain 0), trackforce reads
         their ctrl. Right = track 1, left = track 2. -->
    <general name="track_right" joint="yaw" gainprm="0" biastype="none" />
    <general name="track_left" joint="yaw" gainprm="0" biastype="none" />
  </actuator>
  <custom>
    <!-- Marks the hull as a trackforce vehicle; the value is the declaration format version. -->
    <numeric name="tf_vehicle" data="1" />
    <!-- H, m: CoG height above the ground (load transfer, Eqs. 23-27; 0: none). -->
    <numeric name="tf_cog_height" data="0.25" />
    <!-- Tp, N: static track pretension (Eqs. 28-39). -->
    <numeric name="tf_pretension" data="0" />
    <!-- kx, ky: cells per shoe along x and along y (Fig. 2b). -->
    <numeric name="tf_cells" data="4 4" />
    <!-- theta_f, deg, right then left: track approach angle at the front wheel (Eqs. 40-41). -->
    <numeric name="tf_approach_deg" data="0 0" />
    <!-- theta_r, deg, right then left: track departure angle at the rear wheel (Eqs. 42-43). -->
    <numeric name="tf_departure_deg" data="0 0" />
    <!-- r_s, m: sprocket pitch radius (turns sprocket speeds into track speeds). -->
    <numeric name="tf_sprocket_radius" data="0.0856" />
    <!-- Terrain under this vehicle: mu (-), K (m), f_r (-) (Eqs. 55-65); a scene may override. -->
    <numeric name="tf_terrain" data="0.4 0.001 0" />
    <!-- 3-D mode (MODEL.md section 13): k_s N/m, c_s N s/m, +- travel m of each road wheel. -->
    <numeric name="tf_suspension" data="10000 500 0.02" />
    <!-- 3-D mode: r_w m (axle height above the ground), m_w kg (a road wheel and its share of the arm). -->
    <numeric name="tf_wheel" data="0.045 0.5" />
    <!-- 3-D mode: the track loop's front and rear wheels (sprocket, idler) in the hull frame:
         x_front z_front r_front x_rear z_rear r_rear, m. -->
    <numeric name="tf_track_ends" data="0.25 -0.1544 0.0856 -0.25 -0.1544 0.0856" />
    <!-- The slip model (MODEL.md section 5) this vehicle runs when the options name none. -->
    <text name="tf_slip" data="material" />
  </custom>
  <option timestep="0.00025" integrator="Euler" />
  <statistic center="0 0 0.25" extent="1.12" />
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
    <light pos="0 0 1.4" dir="0 0 -1" directional="true" />
    <geom name="floor" type="plane" size="0 0 0.05" material="groundplane" />
  </worldbody>
  <sensor>
    <plugin instance="tf_plugin" name="tf_outputs" />
  </sensor>
  <custom>
    <numeric name="tf_par" size="1014" />
  </custom>
</mujoco>
