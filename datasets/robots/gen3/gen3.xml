<!--
Kinova Gen3 7-DoF (no gripper), MJCF (MuJoCo 2.2), same numbers and frames as the URDF beside it.
Inertials as fullinertia="Ixx Iyy Izz Ixy Ixz Iyz" (about the CoM, link-frame axes);
MuJoCo 2.2's own diagonalisation of a full tensor leaves ~3e-8 in M(q) (gravity exact).
No actuators, damping, armature or friction: apply torques through qfrc_applied.
Geometry, limits and inertials: Kinova's public kortex description (joint origins and rpy,
  continuous joints 1/3/5/7, limits of joints 2/4/6, torque and velocity limits, link inertials).
Numbers as gathered in crisp's shared/reference/robots.md. Written for crisp; no meshes.
-->
<mujoco model="gen3">
  <compiler angle="radian" autolimits="true" inertiafromgeom="false"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler"/>
  <default>
    <geom contype="1" conaffinity="0" rgba="0.75 0.75 0.78 1"/>
    <site size="0.01" rgba="1 0.3 0.3 1"/>
  </default>
  <worldbody>
    <light name="top" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="2 2 0.05" contype="0" conaffinity="1" rgba="0.4 0.45 0.5 1"/>
    <body name="base_link">
      <inertial pos="-0.000648 -0.000166 0.084487" mass="1.697" fullinertia="0.004622 0.004495 0.002079 0.000009 0.00006 0.000009"/>
      <geom name="base_link_geom" type="capsule" size="0.05" fromto="0 0 0 0 0 0.15643"/>
      <body name="shoulder_link" pos="0 0 0.15643" quat="0 1 0 0">
        <inertial pos="-0.000023 -0.010364 -0.07336" mass="1.3773" fullinertia="0.00457 0.004831 0.001409 0.000001 0.000002 0.000448"/>
        <joint name="joint_1" type="hinge" axis="0 0 1"/>
        <geom name="shoulder_link_geom" type="capsule" size="0.045" fromto="0 0 0 0 0.005375 -0.12838"/>
        <body name="half_arm_1_link" pos="0 0.005375 -0.12838" quat="0.7071067811865476 0.7071067811865475 0 0">
          <inertial pos="-0.000044 -0.09958 -0.013278" mass="1.1636" fullinertia="0.011088 0.001072 0.011255 0.000005 0 -0.000691"/>
          <joint name="joint_2" type="hinge" axis="0 0 1" range="-2.24 2.24"/>
          <geom name="half_arm_1_link_geom" type="capsule" size="0.045" fromto="0 0 0 0 -0.21038 -0.006375"/>
          <body name="half_arm_2_link" pos="0 -0.21038 -0.006375" quat="0.7071067811865476 -0.7071067811865475 0 0">
            <inertial pos="-0.000044 -0.006641 -0.117892" mass="1.1636" fullinertia="0.010932 0.011127 0.001043 0 -0.000007 0.000606"/>
            <joint name="joint_3" type="hinge" axis="0 0 1"/>
            <geom name="half_arm_2_link_geom" type="capsule" size="0.045" fromto="0 0 0 0 0.006375 -0.21038"/>
            <body name="forearm_link" pos="0 0.006375 -0.21038" quat="0.7071067811865476 0.7071067811865475 0 0">
              <inertial pos="-0.000018 -0.075478 -0.015006" mass="0.9302" fullinertia="0.008147 0.000631 0.008316 -0.000001 0 -0.0005"/>
              <joint name="joint_4" type="hinge" axis="0 0 1" range="-2.57 2.57"/>
              <geom name="forearm_link_geom" type="capsule" size="0.04" fromto="0 0 0 0 -0.20843 -0.006375"/>
              <body name="spherical_wrist_1_link" pos="0 -0.20843 -0.006375" quat="0.7071067811865476 -0.7071067811865475 0 0">
                <inertial pos="0.000001 -0.009432 -0.063883" mass="0.6781" fullinertia="0.001596 0.001607 0.000399 0 0 0.000256"/>
                <joint name="joint_5" type="hinge" axis="0 0 1"/>
                <geom name="spherical_wrist_1_link_geom" type="capsule" size="0.035" fromto="0 0 0 0 0.00017505 -0.10593"/>
                <body name="spherical_wrist_2_link" pos="0 0.00017505 -0.10593" quat="0.7071067811865476 0.7071067811865475 0 0">
                  <inertial pos="0.000001 -0.045483 -0.00965" mass="0.6781" fullinertia="0.001641 0.00041 0.001641 0 0 -0.000278"/>
                  <joint name="joint_6" type="hinge" axis="0 0 1" range="-2.09 2.09"/>
                  <geom name="spherical_wrist_2_link_geom" type="capsule" size="0.035" fromto="0 0 0 0 -0.10593 -0.00017505"/>
                  <body name="bracelet_link" pos="0 -0.10593 -0.00017505" quat="0.7071067811865476 -0.7071067811865475 0 0">
                    <inertial pos="-0.000281 -0.011402 -0.029798" mass="0.5006" fullinertia="0.000587 0.000369 0.000609 0.000003 0.000003 0.000118"/>
                    <joint name="joint_7" type="hinge" axis="0 0 1"/>
                    <geom name="bracelet_link_geom" type="capsule" size="0.035" fromto="0 0 0 0 0 -0.061525"/>
                    <site name="end_effector_link" pos="0 0 -0.061525" quat="0 1 0 0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
