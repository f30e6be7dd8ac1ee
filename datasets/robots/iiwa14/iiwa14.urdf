<?xml version="1.0"?>
<!--
KUKA LBR iiwa 14 R820, URDF.
Geometry: joint origins 0.1575, 0.2025, 0.2045, 0.2155, 0.1845, 0.2155, 0.081 m and 0.045 m to
  the flange, axes alternating z / y as in the public iiwa_description URDFs (DH-equivalent
  d1 = 0.36, d3 = 0.42, d5 = 0.40, d7 = 0.126). Flange at z = 1.306 m at q = 0.
Limits: KUKA LBR iiwa 14 R820 specification (positions, velocities, torques).
Inertials: CAD estimates of the public description (not identified), diagonal tensors.
Numbers as gathered in crisp's shared/reference/robots.md. Written for crisp; no meshes.
-->
<robot name="iiwa14">
  <material name="crisp_grey"><color rgba="0.75 0.75 0.78 1"/></material>

  <link name="lbr_link_0">
    <visual>
      <origin xyz="0 0 0.07875" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.1575"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="lbr_link_1">
    <inertial>
      <origin xyz="0 -0.03 0.12" rpy="0 0 0"/>
      <mass value="5.76"/>
      <inertia ixx="0.033" ixy="0" ixz="0" iyy="0.0333" iyz="0" izz="0.0123"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.10125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2025"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="lbr_link_2">
    <inertial>
      <origin xyz="0.0003 0.059 0.042" rpy="0 0 0"/>
      <mass value="6.35"/>
      <inertia ixx="0.0305" ixy="0" ixz="0" iyy="0.0304" iyz="0" izz="0.011"/>
    </inertial>
    <visual>
      <origin xyz="0 0.10225 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2045"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="lbr_link_3">
    <inertial>
      <origin xyz="0 0.03 0.13" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.025" ixy="0" ixz="0" iyy="0.0238" iyz="0" izz="0.0076"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.10775" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2155"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="lbr_link_4">
    <inertial>
      <origin xyz="0 0.067 0.034" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.017" ixy="0" ixz="0" iyy="0.0164" iyz="0" izz="0.006"/>
    </inertial>
    <visual>
      <origin xyz="0 0.09225 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1845"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="lbr_link_5">
    <inertial>
      <origin xyz="0.0001 0.021 0.076" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.0087" iyz="0" izz="0.00449"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.10775" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.2155"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="lbr_link_6">
    <inertial>
      <origin xyz="0 0.0006 0.0004" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.0049" ixy="0" ixz="0" iyy="0.0047" iyz="0" izz="0.0036"/>
    </inertial>
    <visual>
      <origin xyz="0 0.0405 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.081"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="lbr_link_7">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.045"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="lbr_link_ee"/>

  <joint name="lbr_A1" type="revolute">
    <parent link="lbr_link_0"/>
    <child link="lbr_link_1"/>
    <origin xyz="0 0 0.1575" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" effort="320" velocity="1.4835"/>
  </joint>
  <joint name="lbr_A2" type="revolute">
    <parent link="lbr_link_1"/>
    <child link="lbr_link_2"/>
    <origin xyz="0 0 0.2025" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.094" upper="2.094" effort="320" velocity="1.4835"/>
  </joint>
  <joint name="lbr_A3" type="revolute">
    <parent link="lbr_link_2"/>
    <child link="lbr_link_3"/>
    <origin xyz="0 0.2045 0" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" effort="176" velocity="1.7453"/>
  </joint>
  <joint name="lbr_A4" type="revolute">
    <parent link="lbr_link_3"/>
    <child link="lbr_link_4"/>
    <origin xyz="0 0 0.2155" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.094" upper="2.094" effort="176" velocity="1.3090"/>
  </joint>
  <joint name="lbr_A5" type="revolute">
    <parent link="lbr_link_4"/>
    <child link="lbr_link_5"/>
    <origin xyz="0 0.1845 0" rpy="-1.5707963267948966 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" effort="110" velocity="2.2689"/>
  </joint>
  <joint name="lbr_A6" type="revolute">
    <parent link="lbr_link_5"/>
    <child link="lbr_link_6"/>
    <origin xyz="0 0 0.2155" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.094" upper="2.094" effort="40" velocity="2.3562"/>
  </joint>
  <joint name="lbr_A7" type="revolute">
    <parent link="lbr_link_6"/>
    <child link="lbr_link_7"/>
    <origin xyz="0 0.081 0" rpy="-1.5707963267948966 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.054" upper="3.054" effort="40" velocity="2.3562"/>
  </joint>
  <joint name="lbr_joint_ee" type="fixed">
    <parent link="lbr_link_7"/>
    <child link="lbr_link_ee"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
</robot>
