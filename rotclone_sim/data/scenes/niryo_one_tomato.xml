<mujoco model="niryo_one_tomato">
  <compiler autolimits="true" angle="radian"/>
  <option timestep="0.002" integrator="discrete" cone="elliptic" solver="CG"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
    <headlight ambient="0.29999999999999999 0.29999999999999999 0.29999999999999999" diffuse="0.40000000000000002 0.40000000000000002 0.40000000000000002"/>
  </visual>
  <default>
    <default class="/">
      <joint axis="0 0 1"/>
      <default class="visual">
        <geom type="mesh" contype="0" conaffinity="0" group="2" material="niryo_white" density="0"/>
      </default>
      <default class="collision">
        <geom type="capsule" group="3" rgba="0.29999999999999999 0.5 0.80000000000000004 0.40000000000000002"/>
      </default>
      <default class="large">
        <joint actuatorfrcrange="-10 10" armature="0.01" damping="3"/>
        <position kp="500" kv="5"/>
      </default>
      <default class="small">
        <joint actuatorfrcrange="-3 3" armature="0.002" damping="0.29999999999999999"/>
        <position kp="50" kv="0.5"/>
      </default>
    </default>
    <default class="fork/">
      <default class="fork/visual">
        <geom type="mesh" contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="fork/collision">
        <geom type="capsule" group="3" rgba="0.69999999999999996 0.69999999999999996 0.75 1"/>
        <default class="fork/tine">
          <geom size="0.0015"/>
        </default>
      </default>
    </default>
  </default>
  <asset>
    <material name="niryo_white" class="/" rgba="0.93000000000000005 0.93000000000000005 0.92000000000000004 1"/>
    <material name="niryo_grey" class="/" rgba="0.32000000000000001 0.34000000000000002 0.37 1"/>
    <mesh name="base_link" class="/" file="../meshes/niryo_one/base_link.stl"/>
    <mesh name="shoulder_link" class="/" file="../meshes/niryo_one/shoulder_link.stl"/>
    <mesh name="arm_link" class="/" file="../meshes/niryo_one/arm_link.stl"/>
    <mesh name="elbow_link" class="/" file="../meshes/niryo_one/elbow_link.stl"/>
    <mesh name="forearm_link" class="/" file="../meshes/niryo_one/forearm_link.stl"/>
    <mesh name="wrist_link" class="/" file="../meshes/niryo_one/wrist_link.stl"/>
    <mesh name="hand_link" class="/" file="../meshes/niryo_one/hand_link.stl"/>
    <texture name="grid" class="/" type="2d" builtin="checker" rgb1="0.25 0.27000000000000002 0.29999999999999999" rgb2="0.20000000000000001 0.22 0.25" width="512" height="512"/>
    <material name="floor" class="/" texture="grid" texrepeat="8 8" reflectance="0.10000000000000001"/>
    <material name="table" class="/" rgba="0.55000000000000004 0.45000000000000001 0.34999999999999998 1"/>
    <material name="board" class="/" rgba="0.34999999999999998 0.55000000000000004 0.84999999999999998 1"/>
    <mesh name="fork/fork" class="fork/" file="../meshes/fork.stl"/>
  </asset>
  <worldbody>
    <body name="base_link">
      <inertial pos="0 0 0.050000000000000003" mass="1.2" diaginertia="0.0022899999999999999 0.0022899999999999999 0.00216"/>
      <geom name="//unnamed_geom_0" class="visual" material="niryo_grey" mesh="base_link"/>
      <geom name="base" class="collision" type="cylinder" size="0.059999999999999998 0.047500000000000001" pos="0 0 0.047500000000000001"/>
      <body name="shoulder_link" pos="0 0 0.10299999999999999">
        <inertial pos="0 0 0.040000000000000001" mass="0.80000000000000004" diaginertia="0.001072 0.001072 0.00080999999999999996"/>
        <joint name="joint_1" class="large" range="-3.0543300000000002 3.0543300000000002"/>
        <geom name="//unnamed_geom_2" class="visual" mesh="shoulder_link"/>
        <geom name="shoulder" class="collision" type="cylinder" size="0.044999999999999998 0.02" pos="0 0 0.014999999999999999"/>
        <geom name="shoulder_bearing" class="collision" size="0.032000000000000001 0.034000000000000002" pos="0 0 0.080000000000000002" quat="0.70710678118654757 0.70710678118654757 0 0"/>
        <body name="arm_link" pos="0 0 0.080000000000000002" quat="0.5 0.5 -0.5 0.5">
          <inertial pos="0.105 0 0" mass="0.40000000000000002" diaginertia="0.00018000000000000001 0.00156 0.00156"/>
          <joint name="joint_2" class="large" range="-1.5708 0.64018699999999995"/>
          <geom name="//unnamed_geom_5" class="visual" mesh="arm_link"/>
          <geom name="arm" class="collision" size="0.025000000000000001" fromto="0.035000000000000003 0 0 0.17499999999999999 0 0"/>
          <body name="elbow_link" pos="0.20999999999999999 0 0" quat="0.70710678118654757 0 0 -0.70710678118654757">
            <inertial pos="0.014999999999999999 0.014999999999999999 0" mass="0.29999999999999999" diaginertia="0.00012129999999999999 0.00012129999999999999 0.0001176"/>
            <joint name="joint_3" class="large" range="-1.3974850000000001 1.5707963267948966"/>
            <geom name="//unnamed_geom_7" class="visual" material="niryo_grey" mesh="elbow_link"/>
            <geom name="elbow" class="collision" size="0.028000000000000001" fromto="0 0 -0.021999999999999999 0 0 0.021999999999999999"/>
            <geom name="elbow_bearing" class="collision" size="0.021999999999999999" fromto="0.0050000000000000001 0.029999999999999999 0 0.029999999999999999 0.029999999999999999 0"/>
            <body name="forearm_link" pos="0.041500000000000002 0.029999999999999999 0" quat="0.70710678118654757 0 0.70710678118654757 0">
              <inertial pos="0 0 0.089999999999999997" mass="0.29999999999999999" diaginertia="0.00084630000000000003 0.00084630000000000003 7.2600000000000003e-05"/>
              <joint name="joint_4" class="small" range="-3.0543300000000002 3.0543300000000002"/>
              <geom name="//unnamed_geom_10" class="visual" mesh="forearm_link"/>
              <geom name="forearm" class="collision" size="0.02" fromto="0 0 0.029999999999999999 0 0 0.13500000000000001"/>
              <body name="wrist_link" pos="0 0 0.17999999999999999" quat="0.70710678118654757 0 -0.70710678118654757 0">
                <inertial pos="0.0060000000000000001 -0.002 0" mass="0.14999999999999999" diaginertia="2.2399999999999999e-05 2.2399999999999999e-05 1.9199999999999999e-05"/>
                <joint name="joint_5" class="small" range="-1.74533 1.9198599999999999"/>
                <geom name="//unnamed_geom_12" class="visual" material="niryo_grey" mesh="wrist_link"/>
                <geom name="wrist" class="collision" size="0.016" fromto="0 0 -0.014 0 0 0.014"/>
                <body name="hand_link" pos="0.016400000000000001 -0.0054999999999999997 0" quat="0.70710678118654757 0 0.70710678118654757 0">
                  <inertial pos="0 0 0.001" mass="0.050000000000000003" diaginertia="3.8e-06 3.8e-06 6.3999999999999997e-06"/>
                  <joint name="joint_6" class="small" range="-2.57436 2.57436"/>
                  <geom name="//unnamed_geom_14" class="visual" material="niryo_grey" mesh="hand_link"/>
                  <geom name="hand" class="collision" type="cylinder" size="0.016 0.0054999999999999997" pos="0 0 0.0018"/>
                  <site name="flange" class="/" group="4" pos="0 0 0.0073000000000000001" quat="0.5 -0.5 -0.5 -0.5" size="0.0050000000000000001" rgba="1 0.40000000000000002 0 1"/>
                  <site name="fork_mount" class="/" group="5" pos="0 0 0.0073000000000000001" quat="0.70710678118654757 -2.1648901405887332e-17 -2.1648901405887332e-17 -0.70710678118654746"/>
                  <body pos="0 0 0.0073000000000000001" quat="0.70710678118654757 -2.1648901405887332e-17 -2.1648901405887332e-17 -0.70710678118654746" name="fork/">
                    <body name="fork/fork">
                      <geom name="fork//unnamed_geom_0" class="fork/visual" mesh="fork/fork" rgba="0.81999999999999995 0.82999999999999996 0.85999999999999999 1"/>
                      <geom name="fork/handle" class="fork/collision" size="0.0030000000000000001" fromto="0 0 0.0060000000000000001 0 0 0.10500000000000001"/>
                      <geom name="fork/neck" class="fork/collision" size="0.0030000000000000001" fromto="0 0 0.10500000000000001 0 0 0.13600000000000001"/>
                      <geom name="fork/palm" class="fork/collision" type="box" size="0.010999999999999999 0.0015 0.0050000000000000001" pos="0 0.0014999999999999998 0.14259807621135334" quat="0.96592582628906831 -0.25881904510252074 0 0"/>
                      <geom name="fork/tine_0" class="fork/tine" fromto="-0.0094999999999999998 0 0.14000000000000001 -0.0094999999999999998 0.021749999999999995 0.17767210506462311"/>
                      <geom name="fork/tine_1" class="fork/tine" fromto="-0.0031700000000000001 0 0.14000000000000001 -0.0031700000000000001 0.021749999999999995 0.17767210506462311"/>
                      <geom name="fork/tine_2" class="fork/tine" fromto="0.0031700000000000001 0 0.14000000000000001 0.0031700000000000001 0.021749999999999995 0.17767210506462311"/>
                      <geom name="fork/tine_3" class="fork/tine" fromto="0.0094999999999999998 0 0.14000000000000001 0.0094999999999999998 0.021749999999999995 0.17767210506462311"/>
                      <inertial pos="0 0.011249999999999998 0.089485571585149873" mass="0.050000000000000003" diaginertia="0.00013557050036534972 0.00013557050036534972 9.0000000000000007e-07"/>
                      <site name="fork/mount" class="fork/" group="4" size="0.0040000000000000001" rgba="0 0 1 1"/>
                      <site name="fork/tip" class="fork/" group="4" pos="0 0.022499999999999996 0.17897114317029975" quat="0.96592582628906831 -0.25881904510252074 0 0" size="0.0030000000000000001" rgba="1 0 0 1"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <light name="key" class="/" castshadow="true" pos="0.29999999999999999 -0.59999999999999998 2" dir="-0.10000000000000001 0.29999999999999999 -1"/>
    <light name="fill" class="/" pos="-1 1 1.5" dir="0.5 -0.5 -1" diffuse="0.29999999999999999 0.29999999999999999 0.29999999999999999"/>
    <geom name="floor" class="/" type="plane" contype="0" conaffinity="0" size="3 3 0.10000000000000001" material="floor" pos="0 0 -0.75"/>
    <geom name="table" class="/" type="box" conaffinity="3" size="1.2 1.2 0.02" material="table" pos="0 0 -0.02"/>
    <geom name="table_leg_0" class="/" type="box" contype="0" conaffinity="0" size="0.029999999999999999 0.029999999999999999 0.35499999999999998" material="table" pos="1.1399999999999999 1.1399999999999999 -0.39500000000000002"/>
    <geom name="table_leg_1" class="/" type="box" contype="0" conaffinity="0" size="0.029999999999999999 0.029999999999999999 0.35499999999999998" material="table" pos="1.1399999999999999 -1.1399999999999999 -0.39500000000000002"/>
    <geom name="table_leg_2" class="/" type="box" contype="0" conaffinity="0" size="0.029999999999999999 0.029999999999999999 0.35499999999999998" material="table" pos="-1.1399999999999999 1.1399999999999999 -0.39500000000000002"/>
    <geom name="table_leg_3" class="/" type="box" contype="0" conaffinity="0" size="0.029999999999999999 0.029999999999999999 0.35499999999999998" material="table" pos="-1.1399999999999999 -1.1399999999999999 -0.39500000000000002"/>
    <body name="board" pos="0 0.33000000000000002 0.0060000000000000001">
      <geom name="board" class="/" type="box" conaffinity="3" size="0.10000000000000001 0.10000000000000001 0.0060000000000000001" material="board" friction="0.5 0.0050000000000000001 0.0001"/>
    </body>
    <camera name="pickup" class="/" pos="-0.34999999999999998 0.78000000000000003 0.40000000000000002" mode="targetbody" target="board"/>
    <camera name="side" class="/" pos="0.45000000000000007 0.88000000000000012 0.12" mode="targetbody" target="board"/>
    <body name="overview_target" pos="0 0.16500000000000001 0.25"/>
    <camera name="overview" class="/" pos="1.6000000000000001 0.66499999999999992 0.90000000000000002" mode="targetbody" target="overview_target"/>
    <flexcomp name="slice" type="cylinder" dim="3" dof="trilinear" count="8 8 3" cellcount="5 5 1" spacing="0.0094285714285714285 0.0094285714285714285 0.0040000000000000001" radius="0.00050000000000000001" mass="0.025000000000000001" rgba="0.85999999999999999 0.16 0.12 1" pos="0 0.33000000000000002 0.016">
      <edge equality="false"/>
      <elasticity young="80000" poisson="0.40000000000000002" damping="0.0030000000000000001"/>
      <contact friction="0.5 0.0050000000000000001 0.0001" solref="0.0050000000000000001 1" selfcollide="none"/>
    </flexcomp>
  </worldbody>
  <actuator>
    <position name="joint_1" class="large" ctrlrange="-3.0543300000000002 3.0543300000000002" joint="joint_1"/>
    <position name="joint_2" class="large" ctrlrange="-1.5708 0.64018699999999995" joint="joint_2"/>
    <position name="joint_3" class="large" ctrlrange="-1.3974850000000001 1.5707963267948966" joint="joint_3"/>
    <position name="joint_4" class="small" ctrlrange="-3.0543300000000002 3.0543300000000002" joint="joint_4"/>
    <position name="joint_5" class="small" ctrlrange="-1.74533 1.9198599999999999" joint="joint_5"/>
    <position name="joint_6" class="small" ctrlrange="-2.57436 2.57436" joint="joint_6"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 -0.29999999999999999 0.29999999999999999 0 -1.2 0" ctrl="0 -0.29999999999999999 0.29999999999999999 0 -1.2 0"/>
  </keyframe>
</mujoco>
