<!-- +-0.1 m egg-crate bumps at 1 m wavelength, 60 x 20 m (bumps.png, made by make_bumps.py), for
     examples/bumps.toml: the heightfield check of MODEL.md section 13. The hfield spans
     z = -0.1 ... +0.1 m around the ground plane z = 0; its base goes 0.1 m below. -->
<mujoco model="bumps">
  <asset>
    <hfield name="bumps" file="bumps.png" size="30 10 0.2 0.1"/>
  </asset>
  <worldbody>
    <geom name="bumps" type="hfield" hfield="bumps" pos="0 0 -0.1" rgba="0.35 0.4 0.3 1"/>
  </worldbody>
</mujoco>
