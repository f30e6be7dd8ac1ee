<robot name="bad">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="tcp"/>
    <axis xyz="0 0 1"/><limit lower="1" upper="-1" effort="1" velocity="1"/>
  </joint>
  <link name="tcp"/>
</robot>
