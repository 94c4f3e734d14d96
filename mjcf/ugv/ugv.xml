<!--
  ugv: a tracked vehicle for trackforce (the `tf_*` declarations of mjcf/paper/paper.xml).
  Written by `trackforce vehicle new` from ugv.toml.

  Frames: the hull body's origin is the vehicle's centre of gravity (CoG), x forward, y left,
  z up; it stands H = 0.25 m above the ground and moves in the plane on three joints (slide X,
  slide Y, hinge Z). Track 1 is the RIGHT track (y < 0), track 2 the LEFT (y > 0).
  The hull's <inertial> is the whole vehicle's (mass, Ixx, Iyy, Iz about the CoG). One box site
  per loaded shoe, `shoe_<side>_<i>` (i = 1 front ... n rear), half-sizes (pl/2, pw/2, -); the
  site `sensor` is the reported point. The hull box is the only collision geometry (its bottom
  0.1 m above the ground); wheels and tracks are visual only. No <option>: the
  scene that includes or attaches this file sets the time step.
-->
<mujoco model="ugv">
  <compiler angle="radian"/>

  <default>
    <default class="tf_visual">
      <geom contype="0" conaffinity="0" group="1" density="0"/>
    </default>
    <default class="tf_shoe">
      <site type="box" size="0.05 0.05 0.005" group="3" rgba="0.9 0.6 0.1 1"/>
    </default>
  </default>

  <asset>
    <material name="tf_hull" rgba="0.42 0.45 0.33 1"/>
    <material name="tf_track" rgba="0.15 0.15 0.15 1"/>
    <material name="tf_wheel" rgba="0.3 0.3 0.3 1"/>
  </asset>

  <worldbody>
    <!-- z = H: the CoG height above the ground plane z = 0. -->
    <body name="hull" pos="0 0 0.25">
      <joint name="slide_x" type="slide" axis="1 0 0" damping="0"/>
      <joint name="slide_y" type="slide" axis="0 1 0" damping="0"/>
      <joint name="yaw" type="hinge" axis="0 0 1" damping="0"/>
      <!-- The whole vehicle: m = 61.05 kg; Ixx, Iyy, Iz about the CoG [kg m^2]. -->
      <inertial pos="0 0 0" mass="61.05" diaginertia="4.5 4.5 4.5"/>

      <!-- Hull box 0.7 x 0.5 x 0.25 m; wheels, sprockets, idlers, tracks. -->
      <geom name="hull_collision" type="box" pos="0 0 -0.025" size="0.35 0.25 0.125" material="tf_hull" density="0" friction="0.5 0.005 0.0001"/>
      <geom class="tf_visual" name="wheel_right_1" type="cylinder" pos="0.2 -0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="wheel_right_2" type="cylinder" pos="0.1 -0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="wheel_right_3" type="cylinder" pos="0 -0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="wheel_right_4" type="cylinder" pos="-0.1 -0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="wheel_right_5" type="cylinder" pos="-0.2 -0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="drive_right" type="cylinder" pos="0.25 -0.303 -0.1544" size="0.0856 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="idler_right" type="cylinder" pos="-0.25 -0.303 -0.1544" size="0.0856 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="track_right_upper" type="box" pos="0 -0.303 -0.0638" size="0.25 0.05 0.005" material="tf_track"/>
      <geom class="tf_visual" name="track_right_front" type="box" pos="0.225 -0.303 -0.245" size="0.025 0.05 0.005" euler="0 -3.141592654 0" material="tf_track"/>
      <geom class="tf_visual" name="track_right_lower" type="box" pos="0 -0.303 -0.245" size="0.2 0.05 0.005" euler="0 -3.141592654 0" material="tf_track"/>
      <geom class="tf_visual" name="track_right_rear" type="box" pos="-0.225 -0.303 -0.245" size="0.025 0.05 0.005" euler="0 -3.141592654 0" material="tf_track"/>
      <geom class="tf_visual" name="wheel_left_1" type="cylinder" pos="0.2 0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="wheel_left_2" type="cylinder" pos="0.1 0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="wheel_left_3" type="cylinder" pos="0 0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="wheel_left_4" type="cylinder" pos="-0.1 0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="wheel_left_5" type="cylinder" pos="-0.2 0.303 -0.205" size="0.035 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="drive_left" type="cylinder" pos="0.25 0.303 -0.1544" size="0.0856 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="idler_left" type="cylinder" pos="-0.25 0.303 -0.1544" size="0.0856 0.04" euler="1.5707963 0 0" material="tf_wheel"/>
      <geom class="tf_visual" name="track_left_upper" type="box" pos="0 0.303 -0.0638" size="0.25 0.05 0.005" material="tf_track"/>
      <geom class="tf_visual" name="track_left_front" type="box" pos="0.225 0.303 -0.245" size="0.025 0.05 0.005" euler="0 -3.141592654 0" material="tf_track"/>
      <geom class="tf_visual" name="track_left_lower" type="box" pos="0 0.303 -0.245" size="0.2 0.05 0.005" euler="0 -3.141592654 0" material="tf_track"/>
      <geom class="tf_visual" name="track_left_rear" type="box" pos="-0.225 0.303 -0.245" size="0.025 0.05 0.005" euler="0 -3.141592654 0" material="tf_track"/>

      <!-- Loaded track shoes, one under each road wheel, on the ground (z = -H). -->
      <site class="tf_shoe" name="shoe_right_1" pos="0.2 -0.303 -0.25"/>
      <site class="tf_shoe" name="shoe_right_2" pos="0.1 -0.303 -0.25"/>
      <site class="tf_shoe" name="shoe_right_3" pos="0 -0.303 -0.25"/>
      <site class="tf_shoe" name="shoe_right_4" pos="-0.1 -0.303 -0.25"/>
      <site class="tf_shoe" name="shoe_right_5" pos="-0.2 -0.303 -0.25"/>
      <site class="tf_shoe" name="shoe_left_1" pos="0.2 0.303 -0.25"/>
      <site class="tf_shoe" name="shoe_left_2" pos="0.1 0.303 -0.25"/>
      <site class="tf_shoe" name="shoe_left_3" pos="0 0.303 -0.25"/>
      <site class="tf_shoe" name="shoe_left_4" pos="-0.1 0.303 -0.25"/>
      <site class="tf_shoe" name="shoe_left_5" pos="-0.2 0.303 -0.25"/>

      <!-- The reported sensor point (x, y) = (0, 0) m, on the hull's top. -->
      <site name="sensor" pos="0 0 0.1" size="0.014" rgba="1 0 0 1"/>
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
    <numeric name="tf_cog_height" data="0.25"/>
    <!-- Tp, N: static track pretension (Eqs. 28-39). -->
    <numeric name="tf_pretension" data="0"/>
    <!-- kx, ky: cells per shoe along x and along y (Fig. 2b). -->
    <numeric name="tf_cells" data="4 4"/>
    <!-- theta_f, deg, right then left: track approach angle at the front wheel (Eqs. 40-41). -->
    <numeric name="tf_approach_deg" data="0 0"/>
    <!-- theta_r, deg, right then left: track departure angle at the rear wheel (Eqs. 42-43). -->
    <numeric name="tf_departure_deg" data="0 0"/>
    <!-- r_s, m: sprocket pitch radius (turns sprocket speeds into track speeds). -->
    <numeric name="tf_sprocket_radius" data="0.0856"/>
    <!-- Terrain under this vehicle: mu (-), K (m), f_r (-) (Eqs. 55-65); a scene may override. -->
    <numeric name="tf_terrain" data="0.4 0.001 0"/>
    <!-- 3-D mode (MODEL.md section 13): k_s N/m, c_s N s/m, +- travel m of each road wheel. -->
    <numeric name="tf_suspension" data="10000 500 0.02"/>
    <!-- 3-D mode: r_w m (axle height above the ground), m_w kg (a road wheel and its share of the arm). -->
    <numeric name="tf_wheel" data="0.045 0.5"/>
    <!-- 3-D mode: the track loop's front and rear wheels (sprocket, idler) in the hull frame:
         x_front z_front r_front x_rear z_rear r_rear, m. -->
    <numeric name="tf_track_ends" data="0.25 -0.1544 0.0856 -0.25 -0.1544 0.0856"/>
    <!-- The slip model (MODEL.md section 5) this vehicle runs when the options name none. -->
    <text name="tf_slip" data="material"/>
  </custom>
</mujoco>
