<!--
KUKA LBR iiwa 14 R820, MJCF (MuJoCo 2.2), same numbers and frames as the URDF beside it.
Inertials as fullinertia="Ixx Iyy Izz Ixy Ixz Iyz" (about the CoM, link-frame axes);
MuJoCo 2.2's own diagonalisation of a full tensor leaves ~3e-8 in M(q) (gravity exact).
No actuators, damping, armature or friction: apply torques through qfrc_applied.
Geometry: joint origins 0.1575, 0.2025, 0.2045, 0.2155, 0.1845, 0.2155, 0.081 m and 0.045 m to
  the flange, axes alternating z / y as in the public iiwa_description URDFs (DH-equivalent
  d1 = 0.36, d3 = 0.42, d5 = 0.40, d7 = 0.126). Flange at z = 1.306 m at q = 0.
Limits: KUKA LBR iiwa 14 R820 specification (positions, velocities, torques).
Inertials: CAD estimates of the public description (not identified), diagonal tensors.
Numbers as gathered in crisp's shared/reference/robots.md. Written for crisp; no meshes.
-->
<mujoco model="iiwa14">
  <compiler angle="radian" autolimits="true" inertiafromgeom="false"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler"/>
  <default>
    <geom contype="1" conaffinity="0" rgba="0.75 0.75 0.78 1"/>
    <site size="0.01" rgba="1 0.3 0.3 1"/>
  </default>
  <worldbody>
    <light name="top" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="2 2 0.05" contype="0" conaffinity="1" rgba="0.4 0.45 0.5 1"/>
    <body name="lbr_link_0">
      <geom name="lbr_link_0_geom" type="capsule" size="0.07" fromto="0 0 0 0 0 0.1575"/>
      <body name="lbr_link_1" pos="0 0 0.1575" quat="1 0 0 0">
        <inertial pos="0 -0.03 0.12" mass="5.76" fullinertia="0.033 0.0333 0.0123 0 0 0"/>
        <joint name="lbr_A1" type="hinge" axis="0 0 1" range="-2.967 2.967"/>
        <geom name="lbr_link_1_geom" type="capsule" size="0.065" fromto="0 0 0 0 0 0.2025"/>
        <body name="lbr_link_2" pos="0 0 0.2025" quat="0 0 0.7071067811865475 0.7071067811865476">
          <inertial pos="0.0003 0.059 0.042" mass="6.35" fullinertia="0.0305 0.0304 0.011 0 0 0"/>
          <joint name="lbr_A2" type="hinge" axis="0 0 1" range="-2.094 2.094"/>
          <geom name="lbr_link_2_geom" type="capsule" size="0.065" fromto="0 0 0 0 0.2045 0"/>
          <body name="lbr_link_3" pos="0 0.2045 0" quat="0 0 0.7071067811865475 0.7071067811865476">
            <inertial pos="0 0.03 0.13" mass="3.5" fullinertia="0.025 0.0238 0.0076 0 0 0"/>
            <joint name="lbr_A3" type="hinge" axis="0 0 1" range="-2.967 2.967"/>
            <geom name="lbr_link_3_geom" type="capsule" size="0.06" fromto="0 0 0 0 0 0.2155"/>
            <body name="lbr_link_4" pos="0 0 0.2155" quat="0.7071067811865476 0.7071067811865475 0 0">
              <inertial pos="0 0.067 0.034" mass="3.5" fullinertia="0.017 0.0164 0.006 0 0 0"/>
              <joint name="lbr_A4" type="hinge" axis="0 0 1" range="-2.094 2.094"/>
              <geom name="lbr_link_4_geom" type="capsule" size="0.06" fromto="0 0 0 0 0.1845 0"/>
              <body name="lbr_link_5" pos="0 0.1845 0" quat="0 0 0.7071067811865476 0.7071067811865475">
                <inertial pos="0.0001 0.021 0.076" mass="3.5" fullinertia="0.01 0.0087 0.00449 0 0 0"/>
                <joint name="lbr_A5" type="hinge" axis="0 0 1" range="-2.967 2.967"/>
                <geom name="lbr_link_5_geom" type="capsule" size="0.055" fromto="0 0 0 0 0 0.2155"/>
                <body name="lbr_link_6" pos="0 0 0.2155" quat="0.7071067811865476 0.7071067811865475 0 0">
                  <inertial pos="0 0.0006 0.0004" mass="1.8" fullinertia="0.0049 0.0047 0.0036 0 0 0"/>
                  <joint name="lbr_A6" type="hinge" axis="0 0 1" range="-2.094 2.094"/>
                  <geom name="lbr_link_6_geom" type="capsule" size="0.05" fromto="0 0 0 0 0.081 0"/>
                  <body name="lbr_link_7" pos="0 0.081 0" quat="0 0 0.7071067811865476 0.7071067811865475">
                    <inertial pos="0 0 0.02" mass="1.2" fullinertia="0.001 0.001 0.001 0 0 0"/>
                    <joint name="lbr_A7" type="hinge" axis="0 0 1" range="-3.054 3.054"/>
                    <geom name="lbr_link_7_geom" type="capsule" size="0.04" fromto="0 0 0 0 0 0.045"/>
                    <site name="lbr_link_ee" pos="0 0 0.045" quat="1 0 0 0"/>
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
