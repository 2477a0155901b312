<?xml version="1.0"?>
<!--
  UR5e 6R arm, written from the numbers of shared/reference/ur5e.md (UR's DH, mass and
  centre-of-mass table and the ur5e joint limits of ur_description); no file copied.

  Kinematics. Standard DH, T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), theta_i = q_i:
  zero is the DH zero pose (the arm stretched out horizontally along -x of the base) and
  positive is the DH sense. base_link is DH frame 0 (z up, welded to the world; gravity along
  -z) and flange is DH frame 6. A URDF joint turns about an axis through its own origin, so the
  frame of each moving link here is J_i = F_(i-1) Rz(q_i): it sits on joint i's axis with z
  along that axis, and joint i+1's origin in it is Tz(d_i) Tx(a_i) Rx(alpha_i) (the DH frame
  F_i before its own turn). In J_i the link's DH segment, from o_(i-1) to o_i, runs from the
  origin to (a_i, 0, d_i): along x for upper_arm and forearm, along z for the others.

  Centres of mass. UR gives each link's centre of mass c_i in DH frame i (the frame at the far
  end of link i). The numbers bear this out: the upper arm's c_2 = (0.2125, 0, 0.11336) with
  a_2 = -0.425 puts it half-way between the elbow (the origin of F_2) and the shoulder (at
  x = +0.425 in F_2); the forearm's x = 0.15 lies between its wrist (x = 0) and elbow (x =
  0.3922) ends. Each <inertial> origin is c_i written in J_i: (a_i, 0, d_i) + Rx(alpha_i) c_i.

  Inertias. UR publishes no inertia tensors for the UR5e. Each link is modelled as a solid
  cylinder of the link's mass, radius r = 0.05 m (the housings and tubes are about 0.09-0.12 m
  across), length L = the length of its DH segment (|a_i| or |d_i|), axis along that segment,
  centred on the link's centre of mass: I_axis = m r^2 / 2, I_perp = m (3 r^2 + L^2) / 12.
  The choice gives a physically valid, positive definite tensor of the right order of
  magnitude from the table's own lengths; the rotor inertias and the true mass distribution
  are not modelled. The flange carries no mass.

  Limits: effort 150 N m (joints 1-3) and 28 N m (4-6), velocity pi rad/s, position +-2 pi
  (elbow +-pi). No joint damping or friction. One SimpleTransmission per joint, so Drake's
  parser adds one actuator per joint (effort limit from <limit effort>).
-->
<robot name="ur5e">
  <link name="base_link"/>

  <!-- link 1: m 3.761 kg, c_1 (0, -0.02561, 0.00193) in F_1; segment d_1 = 0.1625 along z -->
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.00193 0.13689" rpy="0 0 0"/>
      <mass value="3.761"/>
      <inertia ixx="0.010626783854166667" ixy="0" ixz="0" iyy="0.010626783854166667" iyz="0"
               izz="0.00470125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.08125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1625"/></geometry>
      <material name="ur5e_grey"><color rgba="0.6 0.6 0.65 1"/></material>
    </visual>
  </link>

  <!-- link 2: m 8.058 kg, c_2 (0.2125, 0, 0.11336) in F_2; segment a_2 = -0.425 along x -->
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.11336" rpy="0 0 0"/>
      <mass value="8.058"/>
      <inertia ixx="0.0100725" ixy="0" ixz="0" iyy="0.12632593750000000" iyz="0"
               izz="0.12632593750000000"/>
    </inertial>
    <visual>
      <origin xyz="-0.2125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.425"/></geometry>
      <material name="ur5e_blue"><color rgba="0.3 0.5 0.8 1"/></material>
    </visual>
  </link>

  <!-- link 3: m 2.846 kg, c_3 (0.15, 0, 0.0265) in F_3; segment a_3 = -0.3922 along x -->
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.2422 0 0.0265" rpy="0 0 0"/>
      <mass value="2.846"/>
      <inertia ixx="0.0035575" ixy="0" ixz="0" iyy="0.038259925886666667" iyz="0"
               izz="0.038259925886666667"/>
    </inertial>
    <visual>
      <origin xyz="-0.1961 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.3922"/></geometry>
      <material name="ur5e_grey"><color rgba="0.6 0.6 0.65 1"/></material>
    </visual>
  </link>

  <!-- link 4: m 1.37 kg, c_4 (0, -0.0018, 0.01634) in F_4; segment d_4 = 0.1333 along z -->
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.01634 0.1315" rpy="0 0 0"/>
      <mass value="1.37"/>
      <inertia ixx="0.0028848649416666667" ixy="0" ixz="0" iyy="0.0028848649416666667" iyz="0"
               izz="0.0017125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.06665" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1333"/></geometry>
      <material name="ur5e_blue"><color rgba="0.3 0.5 0.8 1"/></material>
    </visual>
  </link>

  <!-- link 5: m 1.3 kg, c_5 (0, 0.0018, 0.01634) in F_5; segment d_5 = 0.0997 along z -->
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0.01634 0.0979" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.0018893430833333333" ixy="0" ixz="0" iyy="0.0018893430833333333" iyz="0"
               izz="0.001625"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.04985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.0997"/></geometry>
      <material name="ur5e_grey"><color rgba="0.6 0.6 0.65 1"/></material>
    </visual>
  </link>

  <!-- link 6: m 0.365 kg, c_6 (0, 0, -0.001159) in F_6; segment d_6 = 0.0996 along z -->
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0.098441" rpy="0 0 0"/>
      <mass value="0.365"/>
      <inertia ixx="0.0005298632" ixy="0" ixz="0" iyy="0.0005298632" iyz="0"
               izz="0.00045625"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0498" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.0996"/></geometry>
      <material name="ur5e_blue"><color rgba="0.3 0.5 0.8 1"/></material>
    </visual>
  </link>

  <!-- DH frame 6 (the tool flange), massless -->
  <link name="flange"/>

  <!-- joint i: origin Tz(d_(i-1)) Tx(a_(i-1)) Rx(alpha_(i-1)) in J_(i-1), axis z -->
  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150"
           velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="shoulder_lift" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.1625" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150"
           velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150"
           velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_1" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.3922 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28"
           velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_2" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.1333" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28"
           velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_3" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.0997" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28"
           velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="flange_fixed" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="flange"/>
    <origin xyz="0 0 0.0996" rpy="0 0 0"/>
  </joint>

  <transmission type="SimpleTransmission" name="shoulder_pan_trans">
    <actuator name="shoulder_pan_motor"/>
    <joint name="shoulder_pan"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="shoulder_lift_trans">
    <actuator name="shoulder_lift_motor"/>
    <joint name="shoulder_lift"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="elbow_trans">
    <actuator name="elbow_motor"/>
    <joint name="elbow"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="wrist_1_trans">
    <actuator name="wrist_1_motor"/>
    <joint name="wrist_1"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="wrist_2_trans">
    <actuator name="wrist_2_motor"/>
    <joint name="wrist_2"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="wrist_3_trans">
    <actuator name="wrist_3_motor"/>
    <joint name="wrist_3"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
</robot>
