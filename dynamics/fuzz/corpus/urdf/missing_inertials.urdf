<robot name="frames_only">
  <!-- The root carries no inertial; its mass is on a fixed child, as ANYmal-style files do. -->
  <link name="base"/>
  <joint name="base_to_trunk" type="fixed"><parent link="base"/><child link="trunk"/></joint>
  <link name="trunk">
    <inertial><mass value="6"/><inertia ixx="0.1" ixy="0.001" ixz="0" iyy="0.2" iyz="0" izz="0.25"/></inertial>
  </link>
  <joint name="imu_joint" type="fixed"><parent link="trunk"/><child link="imu_link"/><origin xyz="0 0 0.02"/></joint>
  <link name="imu_link"/>
  <joint name="camera_joint" type="fixed"><parent link="trunk"/><child link="camera"/><origin rpy="0 0.5 0"/></joint>
  <link name="camera"><inertial><mass value="1e-6"/><inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/></inertial></link>
  <joint name="slider" type="prismatic">
    <parent link="trunk"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.3" effort="100" velocity="1"/>
  </joint>
  <link name="arm"/>
  <joint name="wrist" type="revolute">
    <parent link="arm"/><child link="tool"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-3.14" upper="3.14" effort="0" velocity="0"/>
    <mimic joint="slider" multiplier="2" offset="0"/>
  </joint>
  <link name="tool"><inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
</robot>
