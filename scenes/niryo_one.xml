<!--
  Niryo One (6 DOF), the arm of the demonstration. Hand-written from the
  niryo_one_description URDF figures in reference/facts.md: each body frame is a URDF
  joint frame (origin xyz, rpy as a quaternion) and every joint turns about its body's z.
  World = Niryo base frame, base on the origin. Site "flange" = URDF tool frame; its +x is
  the flange normal. Masses are placeholders, inertias those of solid cylinders.
  The robot only: the scene adds floor, light, table, board, slice and the fork.
-->
<mujoco model="niryo_one">
  <compiler angle="radian" autolimits="true" meshdir="../assets/meshes"/>

  <default>
    <joint axis="0 0 1"/>
    <default class="visual">
      <geom type="mesh" contype="0" conaffinity="0" group="2" density="0" material="niryo_white"/>
    </default>
    <default class="collision">
      <geom group="3" type="capsule" rgba="0.3 0.5 0.8 0.4"/>
    </default>
    <!-- joint_1..3: geared steppers; joint_4..6: smart servos. -->
    <default class="large">
      <joint armature="0.01" damping="3" actuatorfrcrange="-10 10"/>
      <position kp="500" kv="5"/>
    </default>
    <default class="small">
      <joint armature="0.002" damping="0.3" actuatorfrcrange="-3 3"/>
      <position kp="50" kv="0.5"/>
    </default>
  </default>

  <asset>
    <material name="niryo_white" rgba="0.93 0.93 0.92 1"/>
    <material name="niryo_grey" rgba="0.32 0.34 0.37 1"/>
    <mesh name="base_link" file="niryo_one/base_link.stl"/>
    <mesh name="shoulder_link" file="niryo_one/shoulder_link.stl"/>
    <mesh name="arm_link" file="niryo_one/arm_link.stl"/>
    <mesh name="elbow_link" file="niryo_one/elbow_link.stl"/>
    <mesh name="forearm_link" file="niryo_one/forearm_link.stl"/>
    <mesh name="wrist_link" file="niryo_one/wrist_link.stl"/>
    <mesh name="hand_link" file="niryo_one/hand_link.stl"/>
  </asset>

  <worldbody>
    <body name="base_link">
      <inertial pos="0 0 0.05" mass="1.2" diaginertia="0.00229 0.00229 0.00216"/>
      <geom class="visual" mesh="base_link" material="niryo_grey"/>
      <geom name="base" class="collision" type="cylinder" size="0.06 0.0475" pos="0 0 0.0475"/>
      <body name="shoulder_link" pos="0 0 0.103">
        <inertial pos="0 0 0.04" mass="0.8" diaginertia="0.001072 0.001072 0.00081"/>
        <joint name="joint_1" class="large" range="-3.05433 3.05433"/>
        <geom class="visual" mesh="shoulder_link"/>
        <geom name="shoulder" class="collision" type="cylinder" size="0.045 0.02" pos="0 0 0.015"/>
        <geom name="shoulder_bearing" class="collision" size="0.032 0.034"
          pos="0 0 0.08" quat="0.70710678118654757 0.70710678118654757 0 0"/>
        <body name="arm_link" pos="0 0 0.08" quat="0.5 0.5 -0.5 0.5">
          <inertial pos="0.105 0 0" mass="0.4" diaginertia="0.00018 0.00156 0.00156"/>
          <joint name="joint_2" class="large" range="-1.5708 0.640187"/>
          <geom class="visual" mesh="arm_link"/>
          <geom name="arm" class="collision" size="0.025" fromto="0.035 0 0 0.175 0 0"/>
          <body name="elbow_link" pos="0.21 0 0"
            quat="0.70710678118654757 0 0 -0.70710678118654757">
            <inertial pos="0.015 0.015 0" mass="0.3"
              diaginertia="0.0001213 0.0001213 0.0001176"/>
            <joint name="joint_3" class="large" range="-1.397485 1.5707963267948966"/>
            <geom class="visual" mesh="elbow_link" material="niryo_grey"/>
            <geom name="elbow" class="collision" size="0.028" fromto="0 0 -0.022 0 0 0.022"/>
            <geom name="elbow_bearing" class="collision" size="0.022"
              fromto="0.005 0.03 0 0.03 0.03 0"/>
            <body name="forearm_link" pos="0.0415 0.03 0"
              quat="0.70710678118654757 0 0.70710678118654757 0">
              <inertial pos="0 0 0.09" mass="0.3" diaginertia="0.0008463 0.0008463 7.26e-05"/>
              <joint name="joint_4" class="small" range="-3.05433 3.05433"/>
              <geom class="visual" mesh="forearm_link"/>
              <geom name="forearm" class="collision" size="0.02" fromto="0 0 0.03 0 0 0.135"/>
              <body name="wrist_link" pos="0 0 0.18"
                quat="0.70710678118654757 0 -0.70710678118654757 0">
                <inertial pos="0.006 -0.002 0" mass="0.15" diaginertia="2.24e-05 2.24e-05 1.92e-05"/>
                <joint name="joint_5" class="small" range="-1.74533 1.91986"/>
                <geom class="visual" mesh="wrist_link" material="niryo_grey"/>
                <geom name="wrist" class="collision" size="0.016" fromto="0 0 -0.014 0 0 0.014"/>
                <body name="hand_link" pos="0.0164 -0.0055 0"
                  quat="0.70710678118654757 0 0.70710678118654757 0">
                  <inertial pos="0 0 0.001" mass="0.05" diaginertia="3.8e-06 3.8e-06 6.4e-06"/>
                  <joint name="joint_6" class="small" range="-2.57436 2.57436"/>
                  <geom class="visual" mesh="hand_link" material="niryo_grey"/>
                  <geom name="hand" class="collision" type="cylinder" size="0.016 0.0055"
                    pos="0 0 0.0018"/>
                  <site name="flange" pos="0 0 0.0073" quat="0.5 -0.5 -0.5 -0.5" size="0.005"
                    rgba="1 0.4 0 1" group="4"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="joint_1" joint="joint_1" class="large" ctrlrange="-3.05433 3.05433"/>
    <position name="joint_2" joint="joint_2" class="large" ctrlrange="-1.5708 0.640187"/>
    <position name="joint_3" joint="joint_3" class="large"
      ctrlrange="-1.397485 1.5707963267948966"/>
    <position name="joint_4" joint="joint_4" class="small" ctrlrange="-3.05433 3.05433"/>
    <position name="joint_5" joint="joint_5" class="small" ctrlrange="-1.74533 1.91986"/>
    <position name="joint_6" joint="joint_6" class="small" ctrlrange="-2.57436 2.57436"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 -0.3 0.3 0 -1.2 0" ctrl="0 -0.3 0.3 0 -1.2 0"/>
  </keyframe>
</mujoco>
