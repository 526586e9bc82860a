<!-- Inverted pendulum of the HAC benchmark (PendulumHAC-v1), self-contained.
     q = 0 is upright, q = pi hangs down; a 2 N*m motor cannot lift the 1 kg mass directly. -->
<mujoco model="pendulum_hac">
  <compiler angle="radian" inertiafromgeom="auto"/>
  <option timestep="0.002" integrator="Euler" gravity="0 0 -9.81">
    <flag contact="disable" energy="enable"/>
  </option>

  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.8 0.8 0.8" specular="0.1 0.1 0.1"/>
    <map znear="0.01"/>
    <quality shadowsize="2048"/>
  </visual>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.4 0.6 0.8" rgb2="0 0 0"
             width="256" height="256"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.1 0.2 0.3" rgb2="0.2 0.3 0.4"
             width="300" height="300" mark="edge" markrgb="0.2 0.3 0.4"/>
    <material name="grid" texture="grid" texrepeat="1 1" texuniform="true" reflectance="0.2"/>
    <material name="self" rgba="0.7 0.5 0.3 1"/>
    <material name="effector" rgba="0.7 0.4 0.2 1"/>
    <material name="decoration" rgba="0.3 0.5 0.7 1"/>
  </asset>

  <worldbody>
    <light name="light" pos="0 0 6" dir="0 0 -1"/>
    <camera name="fixed" pos="0 -1.5 2" xyaxes="1 0 0 0 1 1"/>
    <camera name="side" pos="0 -2.4 0.6" xyaxes="1 0 0 0 0 1"/>
    <geom name="floor" type="plane" size="2 2 0.2" material="grid"/>

    <body name="pole" pos="0 0 0.6">
      <camera name="lookat" mode="targetbodycom" target="pole" pos="0 -2 1"/>
      <joint name="hinge" type="hinge" axis="0 1 0" pos="0 0 0" damping="0.1"/>
      <inertial pos="0 0 0.5" mass="1" diaginertia="0.001 0.001 0.001"/>
      <geom name="base" type="cylinder" fromto="0 -0.03 0 0 0.03 0" size="0.021" mass="0"
            material="decoration"/>
      <geom name="pole" type="capsule" fromto="0 0 0 0 0 0.5" size="0.02" mass="0" material="self"/>
      <geom name="mass" type="sphere" pos="0 0 0.5" size="0.05" mass="1" material="effector"/>
    </body>

    <body name="end_goal" mocap="true" pos="0 0 1.1">
      <site name="end_goal" type="box" size="0.14 0.04 0.04" rgba="1 1 0 1"/>
    </body>
    <body name="subgoal_1" mocap="true" pos="0 0 1.1">
      <site name="subgoal_1" type="box" size="0.08 0.08 0.08" rgba="1 0 1 0"/>
    </body>
  </worldbody>

  <actuator>
    <motor name="torque" joint="hinge" gear="1" ctrllimited="true" ctrlrange="-2 2"/>
  </actuator>
</mujoco>
