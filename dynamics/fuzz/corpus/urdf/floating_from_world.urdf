<robot name="floater">
  <link name="world"/>
  <joint name="free" type="floating"><parent link="world"/><child link="body"/></joint>
  <link name="body"><inertial><origin xyz="0.01 0 0" rpy="0.1 0.2 0.3"/><mass value="3"/>
    <inertia ixx="0.03" ixy="-0.001" ixz="0.002" iyy="0.04" iyz="0" izz="0.05"/></inertial></link>
  <joint name="wheel" type="continuous"><parent link="body"/><child link="wheel_link"/>
    <origin xyz="0 0.2 0" rpy="1.5708 0 0"/><axis xyz="0 0 -1"/></joint>
  <link name="wheel_link"><inertial><mass value="0.3"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="2e-3"/></inertial></link>
  <joint name="planar" type="planar"><parent link="body"/><child link="puck"/></joint>
  <link name="puck"/>
</robot>
