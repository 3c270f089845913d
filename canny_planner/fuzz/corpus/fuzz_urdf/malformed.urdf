<robot name="broken">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="missing_link"
  </joint>
</robot>
