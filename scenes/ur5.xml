<!-- UR5 (CB3), written for rotclone_sim from the figures in shared/reference/facts.md.
     Collision primitives (class collision) are fitted by hand to the real ur_description
     meshes so that no visual vertex sticks out by 5 mm (tests/test_ur5_coverage.py); the
     procedural shells (assets/meshes/ur5, `make assets`) are those primitives inset by 2 mm.
     Body layout of the DH chain: the base body is turned by Rz(pi), so the world frame is
     the DH base frame and qpos are the DH joint angles (no offsets, same signs).
     The site `flange` is tool0: its pose equals the DH product 0T6(q). -->
<mujoco model="ur5">
  <compiler angle="radian" autolimits="true" meshdir="../assets/meshes"/>
  <option integrator="implicitfast"/>

  <default>
    <default class="ur5">
      <joint axis="0 1 0" range="-6.283185307179586 6.283185307179586" armature="0.1" damping="0.5"
        actuatorgravcomp="true"/>
      <position ctrlrange="-6.283185307179586 6.283185307179586" kp="2000" kv="180"
        forcerange="-150 150"/>
      <default class="size_wrist">
        <joint armature="0.02" damping="0.1"/>
        <position kp="500" kv="25" forcerange="-28 28"/>
      </default>
      <default class="visual">
        <geom type="mesh" contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <geom type="capsule" group="3" rgba="0.6 0.6 0.65 1"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="ur_grey" rgba="0.78 0.79 0.80 1" specular="0.4" shininess="0.4"/>
    <material name="ur_blue" rgba="0.31 0.60 0.80 1" specular="0.3" shininess="0.3"/>
    <material name="ur_dark" rgba="0.20 0.20 0.22 1"/>
    <mesh name="base" file="ur5/base.stl"/>
    <mesh name="shoulder" file="ur5/shoulder.stl"/>
    <mesh name="shoulder_caps" file="ur5/shoulder_caps.stl"/>
    <mesh name="upper_arm" file="ur5/upper_arm.stl"/>
    <mesh name="upper_arm_caps" file="ur5/upper_arm_caps.stl"/>
    <mesh name="forearm" file="ur5/forearm.stl"/>
    <mesh name="forearm_caps" file="ur5/forearm_caps.stl"/>
    <mesh name="wrist_1" file="ur5/wrist_1.stl"/>
    <mesh name="wrist_1_caps" file="ur5/wrist_1_caps.stl"/>
    <mesh name="wrist_2" file="ur5/wrist_2.stl"/>
    <mesh name="wrist_2_caps" file="ur5/wrist_2_caps.stl"/>
    <mesh name="wrist_3" file="ur5/wrist_3.stl"/>
  </asset>

  <worldbody>
    <body name="base" childclass="ur5" quat="0 0 0 1">
      <inertial pos="0 0 0.03" mass="4.0" diaginertia="0.00443 0.00443 0.0072"/>
      <geom class="visual" mesh="base" material="ur_dark"/>
      <geom name="base_collision" class="collision" type="cylinder" size="0.075 0.013"
        pos="0 0 0.009"/>
      <geom name="base_connector_collision" class="collision" size="0.0075 0.0155"
        pos="0 -0.0895 0.0055" quat="0.70710678118654757 0.70710678118654757 0 0"/>
      <body name="shoulder_link" pos="0 0 0.089159" gravcomp="1">
        <inertial pos="0 0 0" mass="3.7" diaginertia="0.01027 0.01027 0.00666"/>
        <joint name="shoulder_pan_joint" axis="0 0 1"/>
        <geom class="visual" mesh="shoulder" material="ur_grey"/>
        <geom class="visual" mesh="shoulder_caps" material="ur_blue"/>
        <geom name="shoulder_collision" class="collision" type="cylinder" size="0.06 0.069"
          pos="0 0 0.002"/>
        <geom name="shoulder_side_collision" class="collision" type="box"
          size="0.06 0.037 0.069" pos="0 0.036 0.002"/>
        <body name="upper_arm_link" pos="0 0.13585 0"
          quat="0.70710678118654757 0 0.70710678118654757 0" gravcomp="1">
          <inertial pos="0 0 0.2125" mass="8.393" diaginertia="0.1339 0.1339 0.0151"/>
          <joint name="shoulder_lift_joint"/>
          <geom class="visual" mesh="upper_arm" material="ur_grey"/>
          <geom class="visual" mesh="upper_arm_caps" material="ur_blue"/>
          <geom name="upper_arm_joint_collision" class="collision" type="cylinder"
            size="0.06 0.069" pos="0 0.002 0" quat="0.70710678118654757 0.70710678118654757 0 0"/>
          <geom name="upper_arm_link_collision" class="collision" type="cylinder"
            size="0.059 0.2125" pos="0 0 0.2125"/>
          <geom name="upper_arm_elbow_collision" class="collision" type="cylinder"
            size="0.06 0.069" pos="0 0.002 0.425" quat="0.70710678118654757 0.70710678118654757 0 0"/>
          <body name="forearm_link" pos="0 -0.1197 0.425" gravcomp="1">
            <inertial pos="0 0 0.196125" mass="2.275" diaginertia="0.0312 0.0312 0.0041"/>
            <joint name="elbow_joint" range="-3.141592653589793 3.141592653589793"/>
            <geom class="visual" mesh="forearm" material="ur_grey"/>
            <geom class="visual" mesh="forearm_caps" material="ur_blue"/>
            <geom name="forearm_joint_collision" class="collision" type="cylinder"
              size="0.059 0.049" pos="0 0.0075 0" quat="0.70710678118654757 0.70710678118654757 0 0"/>
            <geom name="forearm_link_collision" class="collision" type="cylinder"
              size="0.04 0.196" pos="0 0 0.196"/>
            <geom name="forearm_wrist_collision" class="collision" type="cylinder"
              size="0.04 0.053" pos="0 -0.005 0.39225" quat="0.70710678118654757 0.70710678118654757 0 0"/>
            <body name="wrist_1_link" pos="0 0 0.39225"
              quat="0.70710678118654757 0 0.70710678118654757 0" gravcomp="1">
              <inertial pos="0 0.093 0" mass="1.219" diaginertia="0.00195 0.00195 0.000975"/>
              <joint name="wrist_1_joint" class="size_wrist"/>
              <geom class="visual" mesh="wrist_1" material="ur_grey"/>
              <geom class="visual" mesh="wrist_1_caps" material="ur_blue"/>
              <geom name="wrist_1_collision" class="collision" type="cylinder"
                size="0.0425 0.053" pos="0 0.093 -0.005"/>
              <geom name="wrist_1_face_collision" class="collision" type="cylinder"
                size="0.039 0.0045" pos="0 0.0515 0" quat="0.70710678118654757 0.70710678118654757 0 0"/>
              <body name="wrist_2_link" pos="0 0.093 0" gravcomp="1">
                <inertial pos="0 0 0.09465" mass="1.219"
                  diaginertia="0.00195 0.00195 0.000975"/>
                <joint name="wrist_2_joint" axis="0 0 1" class="size_wrist"/>
                <geom class="visual" mesh="wrist_2" material="ur_grey"/>
                <geom class="visual" mesh="wrist_2_caps" material="ur_blue"/>
                <geom name="wrist_2_collision" class="collision" type="cylinder"
                  size="0.0425 0.053" pos="0 -0.005 0.09465" quat="0.70710678118654757 0.70710678118654757 0 0"/>
                <geom name="wrist_2_face_collision" class="collision" type="cylinder"
                  size="0.039 0.0045" pos="0 0 0.0515"/>
                <body name="wrist_3_link" pos="0 0 0.09465" gravcomp="1">
                  <inertial pos="0 0.0650 0" mass="0.1879"
                    diaginertia="0.000102 0.000150 0.000102"/>
                  <joint name="wrist_3_joint" class="size_wrist"/>
                  <geom class="visual" mesh="wrist_3" material="ur_dark"/>
                  <geom name="wrist_3_collision" class="collision" type="cylinder"
                    size="0.04 0.02" pos="0 0.0623 0"
                    quat="0.70710678118654757 -0.70710678118654757 0 0"/>
                  <site name="flange" pos="0 0.0823 0"
                    quat="0.70710678118654757 -0.70710678118654757 0 0" size="0.005"
                    rgba="1 0.5 0 1" group="4"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <!-- The base is welded to the world, so MuJoCo's parent-child filter does not apply to
         it; the shoulder and the shoulder-lift housing sit on its rim at every pan angle. -->
    <exclude body1="base" body2="shoulder_link"/>
    <exclude body1="base" body2="upper_arm_link"/>
  </contact>

  <actuator>
    <position class="ur5" name="shoulder_pan" joint="shoulder_pan_joint"/>
    <position class="ur5" name="shoulder_lift" joint="shoulder_lift_joint"/>
    <position class="ur5" name="elbow" joint="elbow_joint"
      ctrlrange="-3.141592653589793 3.141592653589793"/>
    <position class="size_wrist" name="wrist_1" joint="wrist_1_joint"/>
    <position class="size_wrist" name="wrist_2" joint="wrist_2_joint"/>
    <position class="size_wrist" name="wrist_3" joint="wrist_3_joint"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 -1.5707963267948966 1.5707963267948966 -1.5707963267948966 -1.5707963267948966 0"
      ctrl="0 -1.5707963267948966 1.5707963267948966 -1.5707963267948966 -1.5707963267948966 0"/>
  </keyframe>
</mujoco>
