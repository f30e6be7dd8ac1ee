<?xml version="1.0"?>
<!--
Kinova Gen3 7-DoF (no gripper), URDF.
Geometry, limits and inertials: Kinova's public kortex description (joint origins and rpy,
  continuous joints 1/3/5/7, limits of joints 2/4/6, torque and velocity limits, link inertials).
Numbers as gathered in crisp's shared/reference/robots.md. Written for crisp; no meshes.
-->
<robot name="gen3">
  <material name="crisp_grey"><color rgba="0.75 0.75 0.78 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="-0.000648 -0.000166 0.084487" rpy="0 0 0"/>
      <mass value="1.697"/>
      <inertia ixx="0.004622" ixy="0.000009" ixz="0.00006" iyy="0.004495" iyz="0.000009" izz="0.002079"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.078215" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.15643"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="-0.000023 -0.010364 -0.07336" rpy="0 0 0"/>
      <mass value="1.3773"/>
      <inertia ixx="0.00457" ixy="0.000001" ixz="0.000002" iyy="0.004831" iyz="0.000448" izz="0.001409"/>
    </inertial>
    <visual>
      <origin xyz="0 0.0026875 -0.06419" rpy="-3.099749199391242 0 0"/>
      <geometry><cylinder radius="0.045" length="0.128492470694"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="half_arm_1_link">
    <inertial>
      <origin xyz="-0.000044 -0.09958 -0.013278" rpy="0 0 0"/>
      <mass value="1.1636"/>
      <inertia ixx="0.011088" ixy="0.000005" ixz="0" iyy="0.001072" iyz="-0.000691" izz="0.011255"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.10519 -0.0031875" rpy="1.6010893671768807 0 0"/>
      <geometry><cylinder radius="0.045" length="0.210476566451"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="half_arm_2_link">
    <inertial>
      <origin xyz="-0.000044 -0.006641 -0.117892" rpy="0 0 0"/>
      <mass value="1.1636"/>
      <inertia ixx="0.010932" ixy="0" ixz="-0.000007" iyy="0.011127" iyz="0.000606" izz="0.001043"/>
    </inertial>
    <visual>
      <origin xyz="0 0.0031875 -0.10519" rpy="-3.1112996132078092 0 0"/>
      <geometry><cylinder radius="0.045" length="0.210476566451"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.000018 -0.075478 -0.015006" rpy="0 0 0"/>
      <mass value="0.9302"/>
      <inertia ixx="0.008147" ixy="-0.000001" ixz="0" iyy="0.000631" iyz="-0.0005" izz="0.008316"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.104215 -0.0031875" rpy="1.6013726027402113 0 0"/>
      <geometry><cylinder radius="0.04" length="0.208527469473"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="spherical_wrist_1_link">
    <inertial>
      <origin xyz="0.000001 -0.009432 -0.063883" rpy="0 0 0"/>
      <mass value="0.6781"/>
      <inertia ixx="0.001596" ixy="0" ixz="0" iyy="0.001607" iyz="0.000256" izz="0.000399"/>
    </inertial>
    <visual>
      <origin xyz="0 0.000087525 -0.052965" rpy="-3.139940148721867 0 0"/>
      <geometry><cylinder radius="0.035" length="0.105930144636"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="spherical_wrist_2_link">
    <inertial>
      <origin xyz="0.000001 -0.045483 -0.00965" rpy="0 0 0"/>
      <mass value="0.6781"/>
      <inertia ixx="0.001641" ixy="0" ixz="0" iyy="0.00041" iyz="-0.000278" izz="0.001641"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.052965 -0.000087525" rpy="1.5724488316628227 0 0"/>
      <geometry><cylinder radius="0.035" length="0.105930144636"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="bracelet_link">
    <inertial>
      <origin xyz="-0.000281 -0.011402 -0.029798" rpy="0 0 0"/>
      <mass value="0.5006"/>
      <inertia ixx="0.000587" ixy="0.000003" ixz="0.000003" iyy="0.000369" iyz="0.000118" izz="0.000609"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0307625" rpy="3.141592653589793 0 0"/>
      <geometry><cylinder radius="0.035" length="0.061525"/></geometry>
      <material name="crisp_grey"/>
    </visual>
  </link>
  <link name="end_effector_link"/>

  <joint name="joint_1" type="continuous">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.15643" rpy="3.141592653589793 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.3963"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="shoulder_link"/>
    <child link="half_arm_1_link"/>
    <origin xyz="0 0.005375 -0.12838" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.24" upper="2.24" effort="39" velocity="1.3963"/>
  </joint>
  <joint name="joint_3" type="continuous">
    <parent link="half_arm_1_link"/>
    <child link="half_arm_2_link"/>
    <origin xyz="0 -0.21038 -0.006375" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.3963"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="half_arm_2_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 0.006375 -0.21038" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.57" upper="2.57" effort="39" velocity="1.3963"/>
  </joint>
  <joint name="joint_5" type="continuous">
    <parent link="forearm_link"/>
    <child link="spherical_wrist_1_link"/>
    <origin xyz="0 -0.20843 -0.006375" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.2218"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="spherical_wrist_1_link"/>
    <child link="spherical_wrist_2_link"/>
    <origin xyz="0 0.00017505 -0.10593" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09" upper="2.09" effort="9" velocity="1.2218"/>
  </joint>
  <joint name="joint_7" type="continuous">
    <parent link="spherical_wrist_2_link"/>
    <child link="bracelet_link"/>
    <origin xyz="0 -0.10593 -0.00017505" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.2218"/>
  </joint>
  <joint name="end_effector" type="fixed">
    <parent link="bracelet_link"/>
    <child link="end_effector_link"/>
    <origin xyz="0 0 -0.061525" rpy="3.141592653589793 0 0"/>
  </joint>
</robot>
