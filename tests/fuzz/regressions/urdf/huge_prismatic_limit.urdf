<?xml version="1.0"?>
<robot name="slider_wrist">
  <link name="world"/>
  <joint name="rail" type="prismatic">
    <parent link="world"/>
    <child link="carriage"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper=1e308 effort="200" velocity="1.0"/>
  </joint>
  <link name="carriage">
    <inertial>
      <mass value="5.0"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
  </link>
  <joint name="wrist" type="continuous">
    <parent link="carriage"/>
    <child link="flange"/>
    <origin xyz="0 0 0.05" rpy="0 0 0.3"/>
    <axis xyz="0 0 -1"/>
    <limit effort="10" velocity="6"/>
  </joint>
  <link name="flange">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0.1 0.2 0.3"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" ixy="0.00001" ixz="0" iyy="0.0004" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="flange"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <link name="tcp">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
</robot>
