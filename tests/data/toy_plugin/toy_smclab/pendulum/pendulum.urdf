<?xml version="1.0"?>
<!-- One link swinging about y under gravity: 1 kg at 0.3 m, 0.01 kg m^2 about its centre. -->
<robot name="pendulum">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <origin xyz="0.3 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="swing" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 -1 0"/>
    <limit effort="50" velocity="10" lower="-3.2" upper="3.2"/>
  </joint>
  <transmission type="SimpleTransmission" name="swing_transmission">
    <actuator name="swing_motor"/>
    <joint name="swing"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
</robot>
