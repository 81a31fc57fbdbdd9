<mujoco model="fork">
  <compiler autolimits="true" angle="radian"/>
  <default>
    <default class="/">
      <default class="visual">
        <geom type="mesh" contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <geom type="capsule" group="3" rgba="0.69999999999999996 0.69999999999999996 0.75 1"/>
        <default class="tine">
          <geom size="0.0015"/>
        </default>
      </default>
    </default>
  </default>
  <asset>
    <mesh name="fork" class="/" file="../assets/meshes/fork.stl"/>
  </asset>
  <worldbody>
    <body name="fork">
      <geom name="//unnamed_geom_0" class="visual" mesh="fork" rgba="0.81999999999999995 0.82999999999999996 0.85999999999999999 1"/>
      <geom name="handle" class="collision" size="0.0030000000000000001" fromto="0 0 0.0060000000000000001 0 0 0.10500000000000001"/>
      <geom name="neck" class="collision" size="0.0030000000000000001" fromto="0 0 0.10500000000000001 0 0 0.13600000000000001"/>
      <geom name="palm" class="collision" type="box" size="0.010999999999999999 0.0015 0.0050000000000000001" pos="0 0.0014999999999999998 0.14259807621135334" quat="0.96592582628906831 -0.25881904510252074 0 0"/>
      <geom name="tine_0" class="tine" fromto="-0.0094999999999999998 0 0.14000000000000001 -0.0094999999999999998 0.021749999999999995 0.17767210506462311"/>
      <geom name="tine_1" class="tine" fromto="-0.0031700000000000001 0 0.14000000000000001 -0.0031700000000000001 0.021749999999999995 0.17767210506462311"/>
      <geom name="tine_2" class="tine" fromto="0.0031700000000000001 0 0.14000000000000001 0.0031700000000000001 0.021749999999999995 0.17767210506462311"/>
      <geom name="tine_3" class="tine" fromto="0.0094999999999999998 0 0.14000000000000001 0.0094999999999999998 0.021749999999999995 0.17767210506462311"/>
      <inertial pos="0 0.011249999999999998 0.089485571585149873" mass="0.050000000000000003" diaginertia="0.00013557050036534972 0.00013557050036534972 9.0000000000000007e-07"/>
      <site name="mount" class="/" group="4" size="0.0040000000000000001" rgba="0 0 1 1"/>
      <site name="tip" class="/" group="4" pos="0 0.022499999999999996 0.17897114317029975" quat="0.96592582628906831 -0.25881904510252074 0 0" size="0.0030000000000000001" rgba="1 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
