<!-- Franka Emika Panda, written by rotclone_sim.models.panda_mjcf from its
     modified DH table (models.panda_arm: Franka's robot and interface specifications, via
     RTB's DH.Panda). Regenerate with `rotclone scenes`; do not edit by hand. qpos are the
     MDH joint angles; the site `flange` is frame F, the MDH product. -->
<mujoco model="panda">
  <compiler angle="radian" autolimits="true"/>
  <option integrator="implicitfast"/>

  <default>
    <default class="panda">
      <joint axis="0 0 1" armature="0.1" damping="1" actuatorgravcomp="true"/>
      <position kp="500" kv="50"/>
      <default class="collision">
        <geom type="capsule" group="3" rgba="0.92 0.92 0.92 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="panda_link0" childclass="panda">
      <geom name="base" class="collision" type="cylinder"
        size="0.06 0.07" pos="0 0 0.07"/>
      <body name="panda_link1" pos="0.0 0.0 0.333" quat="1.0 0.0 0.0 0.0">
        <inertial pos="0 0 0" mass="4.9707" diaginertia="0.007157808 0.007157808 0.007157808"/>
        <joint name="panda_joint1" range="-2.8973 2.8973"/>
        <geom name="link1" class="collision" size="0.06" fromto="0.0 0.0 -0.19 0.0 0.0 -0.06"/>
        <body name="panda_link2" pos="0.0 0.0 0.0" quat="0.7071067811865476 -0.7071067811865475 0.0 0.0">
          <inertial pos="0 0 0" mass="0.6469" diaginertia="0.0009315360000000002 0.0009315360000000002 0.0009315360000000002"/>
          <joint name="panda_joint2" range="-1.7628 1.7628"/>
          <geom name="link2" class="collision" size="0.06" fromto="0.0 0.0 0.0 0.0 -0.2 0.0"/>
          <body name="panda_link3" pos="0.0 -0.316 1.934941942652818e-17" quat="0.7071067811865476 0.7071067811865475 0.0 0.0">
            <inertial pos="0 0 0" mass="3.2286" diaginertia="0.004649184000000001 0.004649184000000001 0.004649184000000001"/>
            <joint name="panda_joint3" range="-2.8973 2.8973"/>
            <geom name="link3" class="collision" size="0.055" fromto="0.0 0.0 -0.12 0.0 0.0 -0.03"/>
            <body name="panda_link4" pos="0.0825 0.0 0.0" quat="0.7071067811865476 0.7071067811865475 0.0 0.0">
              <inertial pos="0 0 0" mass="3.5879" diaginertia="0.005166576 0.005166576 0.005166576"/>
              <joint name="panda_joint4" range="-3.0718 -0.0698"/>
              <geom name="elbow" class="collision" size="0.055" fromto="0.0 0.0 -0.05 0.0 0.0 0.05"/>
              <geom name="link4" class="collision" size="0.05" fromto="-0.0825 0.07 0.0 -0.0825 0.25 0.0"/>
              <body name="panda_link5" pos="-0.0825 0.384 2.3513218543629182e-17" quat="0.7071067811865476 -0.7071067811865475 0.0 0.0">
                <inertial pos="0 0 0" mass="1.2259" diaginertia="0.001765296 0.001765296 0.001765296"/>
                <joint name="panda_joint5" range="-2.8973 2.8973"/>
                <geom name="link5" class="collision" size="0.05" fromto="0.0 0.0 -0.22 0.0 0.0 -0.08"/>
                <body name="panda_link6" pos="0.0 0.0 0.0" quat="0.7071067811865476 0.7071067811865475 0.0 0.0">
                  <inertial pos="0 0 0" mass="1.6666" diaginertia="0.0023999040000000004 0.0023999040000000004 0.0023999040000000004"/>
                  <joint name="panda_joint6" range="-0.0175 3.7525"/>
                  <geom name="link6" class="collision" size="0.045" fromto="0.0 0.0 -0.03 0.088 0.0 -0.03"/>
                  <body name="panda_link7" pos="0.088 0.0 0.0" quat="0.7071067811865476 0.7071067811865475 0.0 0.0">
                    <inertial pos="0 0 0" mass="1.4655" diaginertia="0.00211032 0.00211032 0.00211032"/>
                    <joint name="panda_joint7" range="-2.8973 2.8973"/>
                    <geom name="link7" class="collision" size="0.04" fromto="0.0 0.0 -0.03 0.0 0.0 0.06"/>
                    <site name="flange" pos="0 0 0.107" group="5"/>
                  </body>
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
         it; link 1 stands on it at every angle, link 2 turns about joint 2 above it. -->
    <exclude body1="panda_link0" body2="panda_link1"/>
    <exclude body1="panda_link0" body2="panda_link2"/>
  </contact>

  <actuator>
    <position name="actuator1" joint="panda_joint1" ctrlrange="-2.8973 2.8973" forcerange="-87.0 87.0"/>
    <position name="actuator2" joint="panda_joint2" ctrlrange="-1.7628 1.7628" forcerange="-87.0 87.0"/>
    <position name="actuator3" joint="panda_joint3" ctrlrange="-2.8973 2.8973" forcerange="-87.0 87.0"/>
    <position name="actuator4" joint="panda_joint4" ctrlrange="-3.0718 -0.0698" forcerange="-87.0 87.0"/>
    <position name="actuator5" joint="panda_joint5" ctrlrange="-2.8973 2.8973" forcerange="-12.0 12.0"/>
    <position name="actuator6" joint="panda_joint6" ctrlrange="-0.0175 3.7525" forcerange="-12.0 12.0"/>
    <position name="actuator7" joint="panda_joint7" ctrlrange="-2.8973 2.8973" forcerange="-12.0 12.0"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0.0 -0.7853981633974483 0.0 -2.356194490192345 0.0 1.5707963267948966 0.7853981633974483" ctrl="0.0 -0.7853981633974483 0.0 -2.356194490192345 0.0 1.5707963267948966 0.7853981633974483"/>
  </keyframe>
</mujoco>
