<?xml version="1.0"?>
<!--
  Planar 3R manipulator of the arm paper (section 2, Table 1).

  The arm moves in the world x-z plane, gravity along -z. Every joint axis is -y, so a positive
  joint angle turns the next link counter-clockwise as seen with x to the right and z up: q1 is
  measured from the horizontal and q2, q3 relative to the previous link, as in the paper's
  eqs. 2-3. Links are uniform along their own x axis with the CoM at mid-link; I_o is the
  moment of inertia about the CoM (the paper's d1..d6 of eq. 3 add the parallel-axis terms).
  Only the inertia about the joint axis (iyy) matters for planar motion; ixx and izz are given
  small plausible values so the spatial inertia stays physically valid.
-->
<robot name="arm3">
  <link name="base"/>

  <!-- Table 1: m1 = 1.2 kg, a1 = 0.5 m, I_o1 = 43.33e-3 kg m^2 -->
  <link name="link1">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="43.33e-3" iyz="0" izz="43.33e-3"/>
    </inertial>
    <visual>
      <origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.5"/></geometry>
      <material name="link1_blue"><color rgba="0.2 0.4 0.8 1"/></material>
    </visual>
  </link>

  <!-- Table 1: m2 = 1.5 kg, a2 = 0.4 m, I_o2 = 25.08e-3 kg m^2 -->
  <link name="link2">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="25.08e-3" iyz="0" izz="25.08e-3"/>
    </inertial>
    <visual>
      <origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.018" length="0.4"/></geometry>
      <material name="link2_green"><color rgba="0.2 0.7 0.3 1"/></material>
    </visual>
  </link>

  <!-- Table 1: m3 = 3.0 kg, a3 = 0.3 m, I_o3 = 32.67e-3 kg m^2 -->
  <link name="link3">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="32.67e-3" iyz="0" izz="32.67e-3"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.016" length="0.3"/></geometry>
      <material name="link3_orange"><color rgba="0.9 0.5 0.1 1"/></material>
    </visual>
  </link>

  <joint name="joint1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <joint name="joint3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>

  <transmission type="SimpleTransmission" name="joint1_trans">
    <actuator name="joint1_motor"/>
    <joint name="joint1"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="joint2_trans">
    <actuator name="joint2_motor"/>
    <joint name="joint2"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="joint3_trans">
    <actuator name="joint3_motor"/>
    <joint name="joint3"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
</robot>
