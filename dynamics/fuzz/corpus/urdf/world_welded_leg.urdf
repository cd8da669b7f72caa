<?xml version="1.0" encoding="utf-8"?>
<!-- A leg on a stand: a world link, a fixed joint to the base, comments between elements. -->
<robot name="leg_on_stand" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="world"/>
  <joint name="stand" type="fixed">
    <parent link="world"/><child link="base"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
  </joint>
  <link name="base">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="4"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.08"/></inertial>
    <visual><geometry><mesh filename="package://leg_description/meshes/base.dae" scale="1 1 1"/></geometry></visual>
  </link>
  <!-- hip: revolute about x, with limits -->
  <joint name="hip" type="revolute">
    <parent link="base"/><child link="thigh"/>
    <origin xyz="0.1 -0.05 0" rpy="0 0.1 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="23.7" velocity="30.1"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="thigh">
    <inertial><origin xyz="0 0 -0.1"/><mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.001"/></inertial>
    <collision><geometry><cylinder radius="0.02" length="0.2"/></geometry></collision>
  </link>
  <joint name="knee" type="continuous">
    <parent link="thigh"/><child link="calf"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="calf">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="foot_fixed" type="fixed">
    <parent link="calf"/><child link="foot"/><origin xyz="0 0 -0.2"/>
  </joint>
  <link name="foot">
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <transmission name="knee_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="knee"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="knee_motor"><mechanicalReduction>9</mechanicalReduction></actuator>
  </transmission>
  <gazebo reference="foot"><mu1>0.6</mu1><mu2>0.6</mu2><kp value="1000000.0"/></gazebo>
  <gazebo><plugin name="gazebo_ros_control" filename="libgazebo_ros_control.so"/></gazebo>
</robot>
