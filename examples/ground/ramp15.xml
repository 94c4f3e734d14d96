<!-- A 15 deg ramp up to a plateau 2 m high, for examples/ramp_climb.toml (MODEL.md section 13).
     The world geoms of this file are the ground: a floor, the ramp (a box turned about y, its top
     face rising from x = 6 m to x = 6 + 2/tan(15 deg) = 13.46 m) and the plateau beyond it. -->
<mujoco model="ramp 15 deg">
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.3 0.32 0.3 1"/>
    <geom name="ramp" type="box" size="3.8637 4 0.5" pos="9.86146 0 0.517037" euler="0 -15 0"
          rgba="0.45 0.42 0.35 1"/>
    <geom name="plateau" type="box" size="10 4 1" pos="23.4641 0 1" rgba="0.45 0.42 0.35 1"/>
  </worldbody>
</mujoco>
