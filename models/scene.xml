<!-- What the pictures of the world need (humanoid_walk.world.mujoco_world): the floor's
     material, lights and cameras that follow the robot. The floor geom itself, and any other
     world geom, is built in code from the world description; simulation options too. -->
<mujoco model="humanoid-walk scene">
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
    <global offwidth="1280" offheight="720" azimuth="150" elevation="-15"/>
    <quality shadowsize="2048"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.86" rgb2="0.70 0.72 0.75"
             width="512" height="512" mark="edge" markrgb="0.55 0.57 0.6"/>
    <material name="floor" texture="grid" texrepeat="1 1" texuniform="true" reflectance="0.05"/>
    <!-- Terrain solids (stairs, slopes, boxes) alternate between these two warm greys, so that
         one tread reads apart from the next against the bluish floor. -->
    <material name="terrain" rgba="0.66 0.62 0.56 1" reflectance="0.02"/>
    <material name="terrain_alt" rgba="0.56 0.53 0.48 1" reflectance="0.02"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.62 0.74 0.88" rgb2="0.95 0.96 0.98"
             width="256" height="256"/>
  </asset>
  <worldbody>
    <light name="sun" pos="2 -2 6" dir="-0.3 0.3 -1" directional="true" castshadow="true"
           diffuse="0.6 0.6 0.6" specular="0.2 0.2 0.2"/>
    <light name="fill" pos="-3 3 4" dir="0.5 -0.5 -1" directional="true" castshadow="false"
           diffuse="0.25 0.25 0.25"/>
    <!-- trackcom in the world body follows the whole model's centre of mass: the robot. -->
    <camera name="follow" mode="trackcom" pos="2.6 -2.6 1.5" xyaxes="0.707 0.707 0 -0.23 0.23 0.945" fovy="45"/>
    <camera name="side" mode="trackcom" pos="0 -3.4 0.9" xyaxes="1 0 0 0 0 1" fovy="45"/>
  </worldbody>
</mujoco>
