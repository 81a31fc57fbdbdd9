<mujoco model="ur5_tomato">
  <compiler autolimits="true" angle="radian"/>
  <option timestep="0.002" integrator="discrete" cone="elliptic" solver="CG"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
    <headlight ambient="0.29999999999999999 0.29999999999999999 0.29999999999999999" diffuse="0.40000000000000002 0.40000000000000002 0.40000000000000002"/>
  </visual>
  <default>
    <default class="/">
      <default class="ur5">
        <joint axis="0 1 0" range="-6.2831853071795862 6.2831853071795862" actuatorgravcomp="true" armature="0.10000000000000001" damping="0.5"/>
        <position ctrlrange="-6.2831853071795862 6.2831853071795862" forcerange="-150 150" kp="2000" kv="180"/>
        <default class="size_wrist">
          <joint armature="0.02" damping="0.10000000000000001"/>
          <position forcerange="-28 28" kp="500" kv="25"/>
        </default>
        <default class="visual">
          <geom type="mesh" contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="collision">
          <geom type="capsule" group="3" rgba="0.59999999999999998 0.59999999999999998 0.65000000000000002 1"/>
        </default>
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
    <material name="ur_grey" class="/" specular="0.40000000000000002" shininess="0.40000000000000002" rgba="0.78000000000000003 0.79000000000000004 0.80000000000000004 1"/>
    <material name="ur_blue" class="/" specular="0.29999999999999999" shininess="0.29999999999999999" rgba="0.31 0.59999999999999998 0.80000000000000004 1"/>
    <material name="ur_dark" class="/" rgba="0.20000000000000001 0.20000000000000001 0.22 1"/>
    <mesh name="base" class="/" file="../meshes/ur5/base.stl"/>
    <mesh name="shoulder" class="/" file="../meshes/ur5/shoulder.stl"/>
    <mesh name="shoulder_caps" class="/" file="../meshes/ur5/shoulder_caps.stl"/>
    <mesh name="upper_arm" class="/" file="../meshes/ur5/upper_arm.stl"/>
    <mesh name="upper_arm_caps" class="/" file="../meshes/ur5/upper_arm_caps.stl"/>
    <mesh name="forearm" class="/" file="../meshes/ur5/forearm.stl"/>
    <mesh name="forearm_caps" class="/" file="../meshes/ur5/forearm_caps.stl"/>
    <mesh name="wrist_1" class="/" file="../meshes/ur5/wrist_1.stl"/>
    <mesh name="wrist_1_caps" class="/" file="../meshes/ur5/wrist_1_caps.stl"/>
    <mesh name="wrist_2" class="/" file="../meshes/ur5/wrist_2.stl"/>
    <mesh name="wrist_2_caps" class="/" file="../meshes/ur5/wrist_2_caps.stl"/>
    <mesh name="wrist_3" class="/" file="../meshes/ur5/wrist_3.stl"/>
    <texture name="grid" class="/" type="2d" builtin="checker" rgb1="0.25 0.27000000000000002 0.29999999999999999" rgb2="0.20000000000000001 0.22 0.25" width="512" height="512"/>
    <material name="floor" class="/" texture="grid" texrepeat="8 8" reflectance="0.10000000000000001"/>
    <material name="table" class="/" rgba="0.55000000000000004 0.45000000000000001 0.34999999999999998 1"/>
    <material name="board" class="/" rgba="0.34999999999999998 0.55000000000000004 0.84999999999999998 1"/>
    <mesh name="fork/fork" class="fork/" file="../meshes/fork.stl"/>
  </asset>
  <worldbody>
    <body name="base" childclass="ur5" quat="0 0 0 1">
      <inertial pos="0 0 0.029999999999999999" mass="4" diaginertia="0.0044299999999999999 0.0044299999999999999 0.0071999999999999998"/>
      <geom name="//unnamed_geom_0" class="visual" material="ur_dark" mesh="base"/>
      <geom name="base_collision" class="collision" type="cylinder" size="0.074999999999999997 0.012999999999999999" pos="0 0 0.0089999999999999993"/>
      <geom name="base_connector_collision" class="collision" size="0.0074999999999999997 0.0155" pos="0 -0.089499999999999996 0.0054999999999999997" quat="0.70710678118654757 0.70710678118654757 0 0"/>
      <body name="shoulder_link" pos="0 0 0.089159000000000002" gravcomp="1">
        <inertial pos="0 0 0" mass="3.7000000000000002" diaginertia="0.01027 0.01027 0.0066600000000000001"/>
        <joint name="shoulder_pan_joint" axis="0 0 1"/>
        <geom name="//unnamed_geom_3" class="visual" material="ur_grey" mesh="shoulder"/>
        <geom name="//unnamed_geom_4" class="visual" material="ur_blue" mesh="shoulder_caps"/>
        <geom name="shoulder_collision" class="collision" type="cylinder" size="0.059999999999999998 0.069000000000000006" pos="0 0 0.002"/>
        <geom name="shoulder_side_collision" class="collision" type="box" size="0.059999999999999998 0.036999999999999998 0.069000000000000006" pos="0 0.035999999999999997 0.002"/>
        <body name="upper_arm_link" pos="0 0.13585 0" quat="0.70710678118654757 0 0.70710678118654757 0" gravcomp="1">
          <inertial pos="0 0 0.21249999999999999" mass="8.3930000000000007" diaginertia="0.13389999999999999 0.13389999999999999 0.015100000000000001"/>
          <joint name="shoulder_lift_joint"/>
          <geom name="//unnamed_geom_7" class="visual" material="ur_grey" mesh="upper_arm"/>
          <geom name="//unnamed_geom_8" class="visual" material="ur_blue" mesh="upper_arm_caps"/>
          <geom name="upper_arm_joint_collision" class="collision" type="cylinder" size="0.059999999999999998 0.069000000000000006" pos="0 0.002 0" quat="0.70710678118654757 0.70710678118654757 0 0"/>
          <geom name="upper_arm_link_collision" class="collision" type="cylinder" size="0.058999999999999997 0.21249999999999999" pos="0 0 0.21249999999999999"/>
          <geom name="upper_arm_elbow_collision" class="collision" type="cylinder" size="0.059999999999999998 0.069000000000000006" pos="0 0.002 0.42499999999999999" quat="0.70710678118654757 0.70710678118654757 0 0"/>
          <body name="forearm_link" pos="0 -0.1197 0.42499999999999999" gravcomp="1">
            <inertial pos="0 0 0.19612499999999999" mass="2.2749999999999999" diaginertia="0.031199999999999999 0.031199999999999999 0.0041000000000000003"/>
            <joint name="elbow_joint" range="-3.1415926535897931 3.1415926535897931"/>
            <geom name="//unnamed_geom_12" class="visual" material="ur_grey" mesh="forearm"/>
            <geom name="//unnamed_geom_13" class="visual" material="ur_blue" mesh="forearm_caps"/>
            <geom name="forearm_joint_collision" class="collision" type="cylinder" size="0.058999999999999997 0.049000000000000002" pos="0 0.0074999999999999997 0" quat="0.70710678118654757 0.70710678118654757 0 0"/>
            <geom name="forearm_link_collision" class="collision" type="cylinder" size="0.040000000000000001 0.19600000000000001" pos="0 0 0.19600000000000001"/>
            <geom name="forearm_wrist_collision" class="collision" type="cylinder" size="0.040000000000000001 0.052999999999999999" pos="0 -0.0050000000000000001 0.39224999999999999" quat="0.70710678118654757 0.70710678118654757 0 0"/>
            <body name="wrist_1_link" pos="0 0 0.39224999999999999" quat="0.70710678118654757 0 0.70710678118654757 0" gravcomp="1">
              <inertial pos="0 0.092999999999999999 0" mass="1.2190000000000001" diaginertia="0.0019499999999999999 0.0019499999999999999 0.00097499999999999996"/>
              <joint name="wrist_1_joint" class="size_wrist"/>
              <geom name="//unnamed_geom_17" class="visual" material="ur_grey" mesh="wrist_1"/>
              <geom name="//unnamed_geom_18" class="visual" material="ur_blue" mesh="wrist_1_caps"/>
              <geom name="wrist_1_collision" class="collision" type="cylinder" size="0.042500000000000003 0.052999999999999999" pos="0 0.092999999999999999 -0.0050000000000000001"/>
              <geom name="wrist_1_face_collision" class="collision" type="cylinder" size="0.039 0.0044999999999999997" pos="0 0.051499999999999997 0" quat="0.70710678118654757 0.70710678118654757 0 0"/>
              <body name="wrist_2_link" pos="0 0.092999999999999999 0" gravcomp="1">
                <inertial pos="0 0 0.094649999999999998" mass="1.2190000000000001" diaginertia="0.0019499999999999999 0.0019499999999999999 0.00097499999999999996"/>
                <joint name="wrist_2_joint" class="size_wrist" axis="0 0 1"/>
                <geom name="//unnamed_geom_21" class="visual" material="ur_grey" mesh="wrist_2"/>
                <geom name="//unnamed_geom_22" class="visual" material="ur_blue" mesh="wrist_2_caps"/>
                <geom name="wrist_2_collision" class="collision" type="cylinder" size="0.042500000000000003 0.052999999999999999" pos="0 -0.0050000000000000001 0.094649999999999998" quat="0.70710678118654757 0.70710678118654757 0 0"/>
                <geom name="wrist_2_face_collision" class="collision" type="cylinder" size="0.039 0.0044999999999999997" pos="0 0 0.051499999999999997"/>
                <body name="wrist_3_link" pos="0 0 0.094649999999999998" gravcomp="1">
                  <inertial pos="0 0.065000000000000002 0" mass="0.18790000000000001" diaginertia="0.000102 0.00014999999999999999 0.000102"/>
                  <joint name="wrist_3_joint" class="size_wrist"/>
                  <geom name="//unnamed_geom_25" class="visual" material="ur_dark" mesh="wrist_3"/>
                  <geom name="wrist_3_collision" class="collision" type="cylinder" size="0.040000000000000001 0.02" pos="0 0.062300000000000001 0" quat="0.70710678118654757 -0.70710678118654757 0 0"/>
                  <site name="flange" group="4" pos="0 0.082299999999999998 0" quat="0.70710678118654757 -0.70710678118654757 0 0" size="0.0050000000000000001" rgba="1 0.5 0 1"/>
                  <site name="fork_mount" group="5" pos="0 0.082299999999999998 0" quat="0.70710678118654757 -0.70710678118654768 0 0"/>
                  <body pos="0 0.082299999999999998 0" quat="0.70710678118654757 -0.70710678118654768 0 0" name="fork/">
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
    <body name="board" pos="0.45000000000000001 0.10000000000000001 0.0060000000000000001">
      <geom name="board" class="/" type="box" conaffinity="3" size="0.10000000000000001 0.10000000000000001 0.0060000000000000001" material="board" friction="0.5 0.0050000000000000001 0.0001"/>
    </body>
    <camera name="pickup" class="/" pos="0.81335851684624905 0.53928417708277876 0.40000000000000002" mode="targetbody" target="board"/>
    <camera name="side" class="/" pos="1.0845215891195694 -0.21997242528251781 0.12" mode="targetbody" target="board"/>
    <body name="overview_target" pos="0.22500000000000001 0.050000000000000003 0.25"/>
    <camera name="overview" class="/" pos="1.0601822626018262 -1.4034340673849963 0.90000000000000002" mode="targetbody" target="overview_target"/>
    <flexcomp name="slice" type="cylinder" dim="3" dof="trilinear" count="8 8 3" cellcount="5 5 1" spacing="0.0094285714285714285 0.0094285714285714285 0.0040000000000000001" radius="0.00050000000000000001" mass="0.025000000000000001" rgba="0.85999999999999999 0.16 0.12 1" pos="0.45000000000000001 0.10000000000000001 0.016">
      <edge equality="false"/>
      <elasticity young="80000" poisson="0.40000000000000002" damping="0.0030000000000000001"/>
      <contact friction="0.5 0.0050000000000000001 0.0001" solref="0.0050000000000000001 1" selfcollide="none"/>
    </flexcomp>
  </worldbody>
  <contact>
    <exclude name="//unnamed_contact_0" body1="base" body2="shoulder_link"/>
    <exclude name="//unnamed_contact_1" body1="base" body2="upper_arm_link"/>
  </contact>
  <actuator>
    <position name="shoulder_pan" class="ur5" joint="shoulder_pan_joint"/>
    <position name="shoulder_lift" class="ur5" joint="shoulder_lift_joint"/>
    <position name="elbow" class="ur5" ctrlrange="-3.1415926535897931 3.1415926535897931" joint="elbow_joint"/>
    <position name="wrist_1" class="size_wrist" joint="wrist_1_joint"/>
    <position name="wrist_2" class="size_wrist" joint="wrist_2_joint"/>
    <position name="wrist_3" class="size_wrist" joint="wrist_3_joint"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 -1.5707963267948966 1.5707963267948966 -1.5707963267948966 -1.5707963267948966 0" ctrl="0 -1.5707963267948966 1.5707963267948966 -1.5707963267948966 -1.5707963267948966 0"/>
  </keyframe>
</mujoco>
