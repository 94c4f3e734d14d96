<!-- Generated from scene_bare.xml and m113.xml (in place of its include) with the engine
     plugin trackforce.tracks (tools/make_scenes.py; trackforce vehicle new for a vehicle of a
     table): do not edit by hand (edit m113.xml or scene_bare.xml and generate it again). The
     vehicle's track forces are computed by the plugin, so load this file once it is registered:
         import trackforce, trackforce.mj.plugin; trackforce.mj.plugin.register()
     Without it MuJoCo refuses the file, naming the plugin it lacks. The numeric tf_par is
     filled by the plugin when the model is loaded. -->
<mujoco model="m113 scene">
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
      <site type="box" size="0.077 0.1895 0.005" group="3" rgba="0.9 0.6 0.1 1" />
    </default>
  </default>
  <asset>
    <material name="tf_hull" rgba="0.42 0.45 0.33 1" />
    <material name="tf_track" rgba="0.15 0.15 0.15 1" />
    <material name="tf_wheel" rgba="0.3 0.3 0.3 1" />
  </asset>
  <worldbody>
    <!-- z = H: the CoG height above the ground plane z = 0. -->
    <body name="hull" pos="0 0 0.876">
      <joint name="slide_x" type="slide" axis="1 0 0" damping="0" />
      <joint name="slide_y" type="slide" axis="0 1 0" damping="0" />
      <joint name="yaw" type="hinge" axis="0 0 1" damping="0" />
      <!-- The whole vehicle: m = 11342.86 kg; Ixx, Iyy, Iz about the CoG [kg m^2]. -->
      <inertial pos="0 0 0" mass="11342.86" diaginertia="18965.4 34243.2 38675.2" />
      <!-- Hull box 5.402 x 2.686 x 2.027 m; wheels, sprockets, idlers, tracks. -->
      <geom name="hull_collision" type="box" pos="-0.2089 0 0.598" size="2.701 1.343 1.0135" material="tf_hull" density="0" friction="0.5 0.005 0.0001" />
      <geom class="tf_visual" name="wheel_right_1" type="cylinder" pos="1.2544 -1.0778 -0.511" size="0.305 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_right_2" type="cylinder" pos="0.5874 -1.0778 -0.511" size="0.305 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_right_3" type="cylinder" pos="-0.0796 -1.0778 -0.511" size="0.305 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_right_4" type="cylinder" pos="-0.7456 -1.0778 -0.511" size="0.305 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_right_5" type="cylinder" pos="-1.4126 -1.0778 -0.511" size="0.305 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="drive_right" type="cylinder" pos="1.9944 -1.0778 -0.2355" size="0.245 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="idler_right" type="cylinder" pos="-1.9556 -1.0778 -0.3555" size="0.255 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="track_right_upper" type="box" pos="0.0116058279 -1.0778 -0.01560850159" size="1.975904856 0.1895 0.03" euler="0 -0.02783992508 0" material="tf_track" />
      <geom class="tf_visual" name="track_right_front" type="box" pos="1.752226728 -1.0778 -0.6501711576" size="0.3936687218 0.1895 0.03" euler="0 2.70913438 0" material="tf_track" />
      <geom class="tf_visual" name="track_right_lower" type="box" pos="-0.0791 -1.0778 -0.846" size="1.3335 0.1895 0.03" euler="0 -3.141592654 0" material="tf_track" />
      <geom class="tf_visual" name="track_right_rear" type="box" pos="-1.795491298 -1.0778 -0.7225456595" size="0.2813046614 0.1895 0.03" euler="0 -2.774046273 0" material="tf_track" />
      <geom class="tf_visual" name="wheel_left_1" type="cylinder" pos="1.3394 1.0812 -0.511" size="0.305 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_left_2" type="cylinder" pos="0.6724 1.0812 -0.511" size="0.305 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_left_3" type="cylinder" pos="0.0054 1.0812 -0.511" size="0.305 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_left_4" type="cylinder" pos="-0.6616 1.0812 -0.511" size="0.305 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="wheel_left_5" type="cylinder" pos="-1.3276 1.0812 -0.511" size="0.305 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="drive_left" type="cylinder" pos="1.9944 1.0812 -0.2355" size="0.245 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="idler_left" type="cylinder" pos="-1.9556 1.0812 -0.3555" size="0.255 0.1516" euler="1.5707963 0 0" material="tf_wheel" />
      <geom class="tf_visual" name="track_left_upper" type="box" pos="0.0116058279 1.0812 -0.01560850159" size="1.975904856 0.1895 0.03" euler="0 -0.02783992508 0" material="tf_track" />
      <geom class="tf_visual" name="track_left_front" type="box" pos="1.808468687 1.0812 -0.643404228" size="0.3540216272 0.1895 0.03" euler="0 2.658907045 0" material="tf_track" />
      <geom class="tf_visual" name="track_left_lower" type="box" pos="0.0059 1.0812 -0.846" size="1.3335 0.1895 0.03" euler="0 -3.141592654 0" material="tf_track" />
      <geom class="tf_visual" name="track_left_rear" type="box" pos="-1.739142233 1.0812 -0.7275041635" size="0.3225152128 0.1895 0.03" euler="0 -2.821502259 0" material="tf_track" />
      <!-- Loaded track shoes, one under each road wheel, on the ground (z = -H). -->
      <site class="tf_shoe" name="shoe_right_1" pos="1.2544 -1.0778 -0.876" />
      <site class="tf_shoe" name="shoe_right_2" pos="0.5874 -1.0778 -0.876" />
      <site class="tf_shoe" name="shoe_right_3" pos="-0.0796 -1.0778 -0.876" />
      <site class="tf_shoe" name="shoe_right_4" pos="-0.7456 -1.0778 -0.876" />
      <site class="tf_shoe" name="shoe_right_5" pos="-1.4126 -1.0778 -0.876" />
      <site class="tf_shoe" name="shoe_left_1" pos="1.3394 1.0812 -0.876" />
      <site class="tf_shoe" name="shoe_left_2" pos="0.6724 1.0812 -0.876" />
      <site class="tf_shoe" name="shoe_left_3" pos="0.0054 1.0812 -0.876" />
      <site class="tf_shoe" name="shoe_left_4" pos="-0.6616 1.0812 -0.876" />
      <site class="tf_shoe" name="shoe_left_5" pos="-1.3276 1.0812 -0.876" />
      <!-- The reported sensor point (x, y) = (1.9944, 0.5017) m, on the hull's top. -->
      <site name="sensor" pos="1.9944 0.5017 1.6115" size="0.10804" rgba="1 0 0 1" />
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
    <numeric name="tf_cog_height" data="0.876" />
    <!-- Tp, N: static track pretension (Eqs. 28-39). -->
    <numeric name="tf_pretension" data="10300" />
    <!-- kx, ky: cells per shoe along x and along y (Fig. 2b). -->
    <numeric name="tf_cells" data="2 2" />
    <!-- theta_f, deg, right then left: track approach angle at the front wheel (Eqs. 40-41). -->
    <numeric name="tf_approach_deg" data="24.7780339 27.65584821" />
    <!-- theta_r, deg, right then left: track departure angle at the rear wheel (Eqs. 42-43). -->
    <numeric name="tf_departure_deg" data="21.05885638 18.33982867" />
    <!-- r_s, m: sprocket pitch radius (turns sprocket speeds into track speeds). -->
    <numeric name="tf_sprocket_radius" data="0.245" />
    <!-- Terrain under this vehicle: mu (-), K (m), f_r (-) (Eqs. 55-65); a scene may override. -->
    <numeric name="tf_terrain" data="0.8 0.075 0" />
    <!-- 3-D mode (MODEL.md section 13): k_s N/m, c_s N s/m, +- travel m of each road wheel. -->
    <numeric name="tf_suspension" data="301400 6030 0.15" />
    <!-- 3-D mode: r_w m (axle height above the ground), m_w kg (a road wheel and its share of the arm). -->
    <numeric name="tf_wheel" data="0.365 73.19" />
    <!-- 3-D mode: the track loop's front and rear wheels (sprocket, idler) in the hull frame:
         x_front z_front r_front x_rear z_rear r_rear, m. -->
    <numeric name="tf_track_ends" data="1.9944 -0.2355 0.245 -1.9556 -0.3555 0.255" />
  </custom>
  <option timestep="0.001" integrator="Euler" />
  <statistic center="0 0 0.876" extent="8.6432" />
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
    <light pos="0 0 10.804" dir="0 0 -1" directional="true" />
    <geom name="floor" type="plane" size="0 0 0.05" material="groundplane" />
  </worldbody>
  <sensor>
    <plugin instance="tf_plugin" name="tf_outputs" />
  </sensor>
  <custom>
    <numeric name="tf_par" size="574" />
  </custom>
</mujoco>
