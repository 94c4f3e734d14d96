<!--
  The usual MuJoCo workaround for a tracked vehicle, kept as the peer of trackforce's benchmark:
  the paper's hull (Ozdemir, Kilic and Unlusoy, ISTVS 2016, Table 1; mjcf/paper/paper.xml) on a
  free joint, riding on 2 x 5 driven road wheels with frictional point contact on a plane.
  MuJoCo has no track-terrain model, so each track is replaced by its road wheels. README.md
  beside this file says what that costs in fidelity.

  Frames: the hull body's origin is the whole vehicle's centre of gravity, x forward, y left,
  z up, 1.028 m above the ground. Wheel axles sit 0.3 m above the ground at paper.xml's x and y
  (right track y = -1.12, left y = +1.12); wheel radius 0.3 m, so the wheels touch at z = 0.

  Mass properties (whole vehicle, about its CoG = the hull origin):
    * mass 13 200 kg = hull 12 700 kg + 10 wheels x 50 kg;
    * Iz = 22 325 kg m^2 (the paper's); Ix = 9 000, Iy = 20 000 (paper.xml's placeholders);
    * so the hull's own inertial sits at -(sum of the wheels' first moments)/12 700 =
      (-0.00222, 0, 0.02866) m, and its diagonal inertia is the target less the wheels' (own +
      parallel-axis) and less the hull's own parallel-axis term: 8084.775, 19255.054, 21238.179.
      The wheels leave a product of inertia Ixz of about 21 kg m^2 (0.2 % of Ix), neglected.
    * each wheel: a solid cylinder, 50 kg, r = 0.3 m, half-width 0.09 m: Iyy = m r^2 / 2 = 2.25
      (spin), Ixx = Izz = m (3 r^2 + (2 h)^2) / 12 = 1.26.

  Drive: one velocity actuator per wheel with gear = r = 0.3 m, so the actuator length is the rim
  travel, its velocity the rim speed r w and ctrl the commanded rim (= track) speed in m/s. The
  force at the rim is kv (ctrl - r w), clamped to +-12 kN (about mu m g / 10, the traction one
  wheel can transmit at its static load: an unlimited servo demands MN at a speed step, and the
  rigid contacts answer with normal forces of many times the weight that throw the hull up).
  Group 1 = right track (wheel_right_1..5, front to rear), group 2 = left (wheel_left_1..5).

  Integrator: Euler, chosen for stability. kv = 2e4 N s/m gives kv r^2 dt / Iyy = 0.8 < 1: a
  lifted wheel converges to its command without overshoot even though Euler treats the
  actuator's velocity gain explicitly (the bound is 2). implicitfast would allow any kv, but it
  linearises the unclamped force: with the force clamp, a lifted wheel then rings step to step
  by +-0.3 m/s, so it is not used.

  Contact: cylinder wheels on the plane, condim 3 (normal + two-axis sliding friction; no
  torsional or rolling friction), friction 0.9 on both the wheels and the floor (MuJoCo combines
  by max), MuJoCo's default pyramidal cone and soft-contact parameters (solref 0.02 1). The
  elliptic cone costs about 4x more per step when the wheels skid and turns no better.
  The hull box (paper.xml's collision body) is 0.45 m above the ground and stays clear of it.
-->
<mujoco model="wheel_workaround">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81"/>

  <default>
    <default class="wheel">
      <joint type="hinge" axis="0 1 0" damping="0"/>
      <geom type="cylinder" size="0.3 0.09" zaxis="0 1 0" condim="3" friction="0.9 0.005 0.0001"
            density="0" material="wheel"/>
      <velocity gear="0.3" kv="20000" forcerange="-12000 12000"/>
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.35 0.4 0.3" rgb2="0.3 0.35 0.25"
             width="512" height="512"/>
    <material name="floor" texture="grid" texrepeat="20 20" texuniform="true"/>
    <material name="hull" rgba="0.42 0.45 0.33 1"/>
    <material name="wheel" rgba="0.3 0.3 0.3 1"/>
  </asset>

  <worldbody>
    <light pos="0 0 20" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 1" material="floor" condim="3"
          friction="0.9 0.005 0.0001"/>

    <body name="hull" pos="0 0 1.028">
      <freejoint name="hull"/>
      <inertial pos="-0.00222047 0 0.02866142" mass="12700"
                diaginertia="8084.775 19255.054 21238.179"/>
      <!-- paper.xml's collision box, 0.45 m above the ground. -->
      <geom name="hull_collision" type="box" pos="0 0 0.197" size="2.6 1.35 0.775"
            material="hull" density="0" friction="0.5 0.005 0.0001"/>
      <site name="sensor" pos="-0.931 -0.625 0.97" size="0.05" rgba="1 0 0 1"/>

      <body name="wheel_right_1" pos="1.355 -1.12 -0.728">
        <inertial pos="0 0 0" mass="50" diaginertia="1.26 2.25 1.26"/>
        <joint name="wheel_right_1" class="wheel"/>
        <geom name="wheel_right_1" class="wheel"/>
      </body>
      <body name="wheel_right_2" pos="0.688 -1.12 -0.728">
        <inertial pos="0 0 0" mass="50" diaginertia="1.26 2.25 1.26"/>
        <joint name="wheel_right_2" class="wheel"/>
        <geom name="wheel_right_2" class="wheel"/>
      </body>
      <body name="wheel_right_3" pos="0.022 -1.12 -0.728">
        <inertial pos="0 0 0" mass="50" diaginertia="1.26 2.25 1.26"/>
        <joint name="wheel_right_3" class="wheel"/>
        <geom name="wheel_right_3" class="wheel"/>
      </body>
      <body name="wheel_right_4" pos="-0.645 -1.12 -0.728">
        <inertial pos="0 0 0" mass="50" diaginertia="1.26 2.25 1.26"/>
        <joint name="wheel_right_4" class="wheel"/>
        <geom name="wheel_right_4" class="wheel"/>
      </body>
      <body name="wheel_right_5" pos="-1.313 -1.12 -0.728">
        <inertial pos="0 0 0" mass="50" diaginertia="1.26 2.25 1.26"/>
        <joint name="wheel_right_5" class="wheel"/>
        <geom name="wheel_right_5" class="wheel"/>
      </body>
      <body name="wheel_left_1" pos="1.425 1.12 -0.728">
        <inertial pos="0 0 0" mass="50" diaginertia="1.26 2.25 1.26"/>
        <joint name="wheel_left_1" class="wheel"/>
        <geom name="wheel_left_1" class="wheel"/>
      </body>
      <body name="wheel_left_2" pos="0.758 1.12 -0.728">
        <inertial pos="0 0 0" mass="50" diaginertia="1.26 2.25 1.26"/>
        <joint name="wheel_left_2" class="wheel"/>
        <geom name="wheel_left_2" class="wheel"/>
      </body>
      <body name="wheel_left_3" pos="0.092 1.12 -0.728">
        <inertial pos="0 0 0" mass="50" diaginertia="1.26 2.25 1.26"/>
        <joint name="wheel_left_3" class="wheel"/>
        <geom name="wheel_left_3" class="wheel"/>
      </body>
      <body name="wheel_left_4" pos="-0.575 1.12 -0.728">
        <inertial pos="0 0 0" mass="50" diaginertia="1.26 2.25 1.26"/>
        <joint name="wheel_left_4" class="wheel"/>
        <geom name="wheel_left_4" class="wheel"/>
      </body>
      <body name="wheel_left_5" pos="-1.243 1.12 -0.728">
        <inertial pos="0 0 0" mass="50" diaginertia="1.26 2.25 1.26"/>
        <joint name="wheel_left_5" class="wheel"/>
        <geom name="wheel_left_5" class="wheel"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- ctrl = rim speed, m/s. Right track (group 1): -->
    <velocity name="wheel_right_1" class="wheel" group="1" joint="wheel_right_1"/>
    <velocity name="wheel_right_2" class="wheel" group="1" joint="wheel_right_2"/>
    <velocity name="wheel_right_3" class="wheel" group="1" joint="wheel_right_3"/>
    <velocity name="wheel_right_4" class="wheel" group="1" joint="wheel_right_4"/>
    <velocity name="wheel_right_5" class="wheel" group="1" joint="wheel_right_5"/>
    <!-- Left track (group 2): -->
    <velocity name="wheel_left_1" class="wheel" group="2" joint="wheel_left_1"/>
    <velocity name="wheel_left_2" class="wheel" group="2" joint="wheel_left_2"/>
    <velocity name="wheel_left_3" class="wheel" group="2" joint="wheel_left_3"/>
    <velocity name="wheel_left_4" class="wheel" group="2" joint="wheel_left_4"/>
    <velocity name="wheel_left_5" class="wheel" group="2" joint="wheel_left_5"/>
  </actuator>
</mujoco>
