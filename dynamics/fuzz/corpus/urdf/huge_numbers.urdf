<robot name="huge">
  <!-- Numbers no robot has: the plain norm of this axis overflows, and a joint 1e308 m out or a
       1e308 kg link overflow the mass matrix. The loader must refuse them or cope. -->
  <link name="base"><inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.25"/></inertial></link>
  <joint name="knee" type="revolute"><parent link="base"/><child link="shank"/>
    <origin xyz="0 0 -0.2"/><axis xyz="1e200 1e200 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="20"/></joint>
  <link name="shank"><inertial><origin xyz="0 0 -0.1"/><mass value="0.3"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.25"/></inertial></link>
  <joint name="far" type="revolute"><parent link="shank"/><child link="tip"/>
    <origin xyz="1e308 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="20"/></joint>
  <link name="tip"><inertial><origin xyz="0 0 -1e200"/><mass value="1e308"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.25"/></inertial></link>
</robot>
