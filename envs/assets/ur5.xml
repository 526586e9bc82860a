<!-- Three-joint UR5 arm of the HAC UR5Reacher-v1 benchmark, self-contained.
     Collision shapes are primitives (capsules/cylinders) fitted to the original convex mesh hulls;
     visual shapes are simple capsules/cylinders in geom group 1 that never collide.
     Collision geoms live in group 3, which the default renderer does not draw. -->
<mujoco model="ur5_reacher">
  <compiler angle="radian" inertiafromgeom="auto"/>
  <option timestep="0.002" integrator="Euler" gravity="0 0 -9.81" impratio="5" tolerance="1e-10"
          cone="elliptic"/>

  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1"/>
    <map znear="0.01"/>
    <quality shadowsize="2048"/>
  </visual>

  <!-- Root default: applies to every element, including the floor. -->
  <default>
    <joint damping="1"/>
    <geom condim="4" solref="0.01 1" solimp="0.99 0.99 0.01" friction="1 0.005 0.0001"/>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" mass="0"/>
    </default>
    <default class="collision">
      <geom group="3" rgba="0.8 0.2 0.2 0.5"/>
    </default>
    <default class="marker">
      <site type="box" size="0.06 0.06 0.06" group="2"/>
    </default>
  </default>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.4 0.6 0.8" rgb2="0 0 0"
             width="256" height="256"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.1 0.2 0.3" rgb2="0.2 0.3 0.4"
             width="300" height="300" mark="edge" markrgb="0.2 0.3 0.4"/>
    <material name="grid" texture="grid" texrepeat="4 4" texuniform="true" reflectance="0.05"/>
    <material name="link" rgba="0.75 0.75 0.78 1"/>
    <material name="joint" rgba="0.25 0.45 0.75 1"/>
  </asset>

  <worldbody>
    <light name="light_pos" pos="0 0.25 3" dir="0 0 -1" directional="true" diffuse="0.5 0.5 0.5"/>
    <light name="light_neg" pos="0 -0.25 3" dir="0 0 -1" directional="true" diffuse="0.5 0.5 0.5"/>
    <camera name="main" pos="0 1.5 1" quat="1.22206e-06 -5.16678e-07 0.389418 0.921061"/>
    <camera name="overview" mode="targetbody" target="shoulder_link" pos="0.9 -2.1 1.5"/>
    <geom name="bottom_plane" type="plane" size="5 5 0.1" material="grid"/>

    <body name="base_link" pos="0 0 0">
      <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="4" diaginertia="0.0072 0.00443333 0.00443333"/>
      <geom name="v_base_link" class="visual" type="cylinder" fromto="0 0 0 0 0 0.06" size="0.075"
            material="link"/>
      <geom name="c_base_link" class="collision" type="cylinder" fromto="0 0 -0.003 0 0 0.021" size="0.074"/>

      <body name="shoulder_link" pos="0 0 0.089159">
        <inertial pos="0 0 0" mass="3.7" diaginertia="0.0102675 0.0102675 0.00666"/>
        <joint name="shoulder_pan_joint" type="hinge" axis="0 0 1" pos="0 0 0" damping="10"/>
        <geom name="v_shoulder_link" class="visual" type="cylinder" fromto="0 0 -0.06 0 0 0.065"
              size="0.06" material="joint"/>
        <geom name="v_shoulder_link_2" class="visual" type="cylinder" fromto="0 -0.055 0 0 0.07 0"
              size="0.058" material="joint"/>
        <geom name="c_shoulder_link" class="collision" type="cylinder" fromto="0 0 -0.065 0 0 0.0685" size="0.06"/>
        <geom name="c_shoulder_link_2" class="collision" type="cylinder" fromto="0 -0.06 0 0 0.0705 0" size="0.06"/>

        <body name="upper_arm_link" pos="0 0.13585 0" quat="0.707107 0 0.707107 0">
          <inertial pos="0 0 0.28" mass="8.393" diaginertia="0.226891 0.226891 0.0151074"/>
          <joint name="shoulder_lift_joint" type="hinge" axis="0 1 0" pos="0 0 0" damping="10"/>
          <geom name="v_upper_arm_link" class="visual" type="capsule" fromto="0 0 0 0 0 0.425" size="0.055"
                material="link"/>
          <geom name="v_upper_arm_link_2" class="visual" type="cylinder" fromto="0 -0.065 0 0 0.069 0"
                size="0.06" material="joint"/>
          <geom name="v_upper_arm_link_3" class="visual" type="cylinder" fromto="0 -0.065 0.425 0 0.069 0.425"
                size="0.06" material="joint"/>
          <geom name="c_upper_arm_link" class="collision" type="capsule" fromto="0 0 0 0 0 0.425" size="0.06"/>
          <geom name="c_upper_arm_link_2" class="collision" type="cylinder" fromto="0 -0.065 0 0 0.069 0" size="0.06"/>
          <geom name="c_upper_arm_link_3" class="collision" type="cylinder" fromto="0 -0.065 0.425 0 0.069 0.425" size="0.06"/>

          <body name="forearm_link" pos="0 -0.1197 0.425">
            <inertial pos="0 0 0.25" mass="2.275" diaginertia="0.0494433 0.0494433 0.004095"/>
            <joint name="elbow_joint" type="hinge" axis="0 1 0" pos="0 0 0" damping="10"/>
            <geom name="v_forearm_link" class="visual" type="capsule" fromto="0 0 0 0 0 0.39225" size="0.038"
                  material="link"/>
            <geom name="v_forearm_link_2" class="visual" type="cylinder" fromto="0 -0.04 0 0 0.055 0"
                  size="0.056" material="joint"/>
            <geom name="v_forearm_link_3" class="visual" type="cylinder" fromto="0 -0.057 0.39225 0 0.047 0.39225"
                  size="0.039" material="joint"/>
            <geom name="c_forearm_link" class="collision" type="capsule" fromto="0 0 0 0 0 0.39225" size="0.04"/>
            <geom name="c_forearm_link_2" class="collision" type="cylinder" fromto="0 -0.04 0 0 0.055 0" size="0.058"/>
            <geom name="c_forearm_link_3" class="collision" type="cylinder" fromto="0 -0.057 0.39225 0 0.047 0.39225" size="0.039"/>
            <site name="wrist" pos="0 0 0.39225" size="0.01"/>
          </body>
        </body>
      </body>
    </body>

    <body name="end_goal_upper_arm" mocap="true" pos="0 0.13585 0.089159">
      <site name="end_goal_upper_arm" class="marker" rgba="1 1 0 0.5"/>
    </body>
    <body name="end_goal_forearm" mocap="true" pos="0.425 0.01615 0.089159">
      <site name="end_goal_forearm" class="marker" rgba="1 1 0 0.5"/>
    </body>
    <body name="end_goal_wrist" mocap="true" pos="0.81725 0.01615 0.089159">
      <site name="end_goal_wrist" class="marker" rgba="1 1 0 0.5"/>
    </body>
    <body name="subgoal_1_upper_arm" mocap="true" pos="0 0.13585 0.089159">
      <site name="subgoal_1_upper_arm" class="marker" rgba="1 0 1 0"/>
    </body>
    <body name="subgoal_1_forearm" mocap="true" pos="0.425 0.01615 0.089159">
      <site name="subgoal_1_forearm" class="marker" rgba="1 0 1 0"/>
    </body>
    <body name="subgoal_1_wrist" mocap="true" pos="0.81725 0.01615 0.089159">
      <site name="subgoal_1_wrist" class="marker" rgba="1 0 1 0"/>
    </body>
  </worldbody>

  <actuator>
    <general name="shoulder_pan_joint" joint="shoulder_pan_joint" gear="1" ctrllimited="true"
             ctrlrange="-3.15 3.15" gainprm="10" biastype="affine" biasprm="0 0 -10"
             forcelimited="true" forcerange="-150 150"/>
    <general name="shoulder_lift_joint" joint="shoulder_lift_joint" gear="1" ctrllimited="true"
             ctrlrange="-5 5" gainprm="10" biastype="affine" biasprm="0 0 -10"
             forcelimited="true" forcerange="-150 150"/>
    <general name="elbow_joint" joint="elbow_joint" gear="1" ctrllimited="true"
             ctrlrange="-3.15 3.15" gainprm="10" biastype="affine" biasprm="0 0 -10"
             forcelimited="true" forcerange="-150 150"/>
  </actuator>
</mujoco>
