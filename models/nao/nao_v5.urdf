<?xml version="1.0"?>
<!--
  NAO V5 (H25), smclab's own description, written from published numbers: masses, CoMs,
  inertias, joint frames, axes and limits of the BSD-3 licensed ROS description
  ros-naoqi/nao_robot (nao_description/urdf/naoV50_generated_urdf/nao.urdf, which follows
  Aldebaran's 'masses' and 'links' tables), the feet and segment lengths of Aldebaran's NAO V5
  documentation, and the gear ratios of Aldebaran's H25 V3.2 motor documentation. The comments
  below name the table each element comes from ("links table", "joints table": the ROS
  description).

  - Floating torso (no joint to the world). All joint frames have rpy = 0 in their parent (as
    in the ROS description), so every link frame is parallel to the torso at zero angles.
  - Legs: the 12 revolute leg joints. RHipYawPitch has no actuator: on the real robot one motor
    drives both hip yaw-pitch joints (axes (0, 0.707, -0.707) left, (0, 0.707, 0.707) right).
    smclab.models.plants.make_nao_plant adds
    MultibodyPlant.AddCouplerConstraint(RHipYawPitch = 1.0 * LHipYawPitch), which needs Drake's
    SAP discrete solver; so the legs have 11 actuated DOF.
  - Head and arms are welded (fixed joints) at NAO's own standing posture, which hangs the arms
    at the sides: HeadYaw = HeadPitch = 0; ShoulderPitch 1.4, ShoulderRoll +/-0.2, ElbowYaw
    -/+1.2, ElbowRoll -/+0.5 rad (left/right), WristYaw 0. Each weld's origin is the revolute
    joint's origin with its rotation at that angle baked into rpy. The hands and sensor frames
    (3.6e-5 kg in the ROS description) are left out, so the total mass is the links' 5.30535 kg
    (Aldebaran quotes about 5.3 kg for the V5).
  - Gear-reflected rotor inertia: each leg actuator carries drake:gear_ratio (H25 V3.2 motor
    table: 201.3 for HipYawPitch/HipRoll/AnkleRoll, 130.85 for HipPitch/KneePitch/AnklePitch)
    and drake:rotor_inertia = 1.0e-7 kg m^2. The rotor inertia is OUR CHOICE (Aldebaran
    publishes none): 1 g cm^2, the order of magnitude of a Maxon RE-max 24 rotor. Drake adds
    gear_ratio^2 * rotor_inertia to the mass matrix diagonal: 4.05e-3 kg m^2 at 201.3 and
    1.71e-3 kg m^2 at 130.85, comparable to a whole leg's inertia about the hip, as on the robot.
  - Visuals (display only, our choice): boxes, cylinders and a sphere sized by the joint
    offsets, torso orange, legs red, head white, arms grey.
  - Soles: the visual is a sole box (x -0.055..0.105, y -0.038..0.050 left, mirrored right, in
    the ankle frame, sole plane 0.04511 m below the ankle) that covers the real sole (about
    0.16 m x 0.09 m, Aldebaran's NAO V5 documentation). Collision is four 5 mm spheres at the
    box's corners, each touching the sole plane: robust, cheap point contact with four contact
    points per foot. No other link collides (falls are detected from the torso height). Contact
    parameters are our choice (Aldebaran publishes none): point stiffness 3e4 N/m per sphere
    (the carpet's 1e5 N/m in series: 0.3-0.6 mm of sinkage), Hunt-Crossley dissipation 5 s/m,
    friction 0.8 (rubber sole on carpet).
-->
<robot name="nao_v5">
  <!-- links table: torso -->
  <link name="torso">
    <inertial>
      <origin xyz="-0.00413 0 0.04342" rpy="0 0 0"/>
      <mass value="1.04956"/>
      <inertia ixx="0.00308361" ixy="1.43116e-05" ixz="-3.30211e-05" iyy="0.0028835" iyz="-2.70793e-05" izz="0.0015924"/>
    </inertial>
    <visual>
      <origin xyz="-0.005 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.09 0.14 0.17"/></geometry>
      <material name="torso_orange"><color rgba="0.95 0.55 0.1 1"/></material>
    </visual>
  </link>
  <!-- links table: Neck -->
  <link name="Neck">
    <inertial>
      <origin xyz="-1e-05 0 -0.02742" rpy="0 0 0"/>
      <mass value="0.07842"/>
      <inertia ixx="1.60324e-05" ixy="1.57e-09" ixz="3.16276e-09" iyy="1.70394e-05" iyz="-5.295e-08" izz="5.53372e-06"/>
    </inertial>
  </link>
  <!-- links table: Head -->
  <link name="Head">
    <inertial>
      <origin xyz="-0.00112 0 0.05258" rpy="0 0 0"/>
      <mass value="0.60533"/>
      <inertia ixx="0.000957766" ixy="8.78814e-06" ixz="5.33702e-06" iyy="0.000816836" iyz="-2.99579e-05" izz="0.000984976"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.055" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
      <material name="head_white"><color rgba="0.92 0.92 0.9 1"/></material>
    </visual>
  </link>
  <!-- links table: LPelvis -->
  <link name="LPelvis">
    <inertial>
      <origin xyz="-0.00781 -0.01114 0.02661" rpy="0 0 0"/>
      <mass value="0.06981"/>
      <inertia ixx="2.3407e-05" ixy="1.07922e-06" ixz="-1.76003e-06" iyy="4.76355e-05" iyz="2.76058e-06" izz="4.97021e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.022" length="0.06"/></geometry>
      <material name="hip_grey"><color rgba="0.7 0.7 0.72 1"/></material>
    </visual>
  </link>
  <!-- links table: LHip -->
  <link name="LHip">
    <inertial>
      <origin xyz="-0.01549 0.00029 -0.00515" rpy="0 0 0"/>
      <mass value="0.14053"/>
      <inertia ixx="2.38445e-05" ixy="-6.53605e-07" ixz="7.12893e-06" iyy="6.08246e-05" iyz="-2.14072e-07" izz="5.43691e-05"/>
    </inertial>
  </link>
  <!-- links table: LThigh -->
  <link name="LThigh">
    <inertial>
      <origin xyz="0.00138 0.00221 -0.05373" rpy="0 0 0"/>
      <mass value="0.38968"/>
      <inertia ixx="0.000509844" ixy="2.11296e-06" ixz="5.64129e-05" iyy="0.000465358" iyz="-7.91029e-06" izz="0.000301098"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.028" length="0.1"/></geometry>
      <material name="thigh_red"><color rgba="0.8 0.15 0.15 1"/></material>
    </visual>
  </link>
  <!-- links table: LTibia -->
  <link name="LTibia">
    <inertial>
      <origin xyz="0.00453 0.00225 -0.04936" rpy="0 0 0"/>
      <mass value="0.30142"/>
      <inertia ixx="0.000446171" ixy="3.70584e-06" ixz="-3.09008e-05" iyy="0.000388084" iyz="6.01953e-06" izz="0.000185516"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05145" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.1029"/></geometry>
      <material name="tibia_dark_red"><color rgba="0.6 0.1 0.1 1"/></material>
    </visual>
  </link>
  <!-- links table: LAnklePitch -->
  <link name="LAnklePitch">
    <inertial>
      <origin xyz="0.00045 0.00029 0.00685" rpy="0 0 0"/>
      <mass value="0.13416"/>
      <inertia ixx="3.22034e-05" ixy="-8.83212e-09" ixz="4.27549e-06" iyy="6.7943e-05" iyz="2.84849e-07" izz="5.48269e-05"/>
    </inertial>
  </link>
  <!-- links table: l_ankle -->
  <link name="l_ankle">
    <inertial>
      <origin xyz="0.02542 0.0033 -0.03239" rpy="0 0 0"/>
      <mass value="0.17184"/>
      <inertia ixx="8.72911e-05" ixy="8.71925e-06" ixz="-2.10563e-06" iyy="0.000353024" iyz="3.73459e-07" izz="0.000412846"/>
    </inertial>
    <!-- sole box, 1 cm thick, top face 1 cm above the sole plane -->
    <visual>
      <origin xyz="0.0250 0.0060 -0.04011" rpy="0 0 0"/>
      <geometry><box size="0.160 0.088 0.01"/></geometry>
      <material name="sole_grey"><color rgba="0.3 0.3 0.3 1"/></material>
    </visual>
    <collision name="l_sole_corner0">
      <origin xyz="-0.0500 -0.0330 -0.04011" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:point_contact_stiffness value="30000"/>
        <drake:hunt_crossley_dissipation value="5.0"/>
        <drake:mu_dynamic value="0.8"/>
        <drake:mu_static value="0.8"/>
      </drake:proximity_properties>
    </collision>
    <collision name="l_sole_corner1">
      <origin xyz="-0.0500 0.0450 -0.04011" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:point_contact_stiffness value="30000"/>
        <drake:hunt_crossley_dissipation value="5.0"/>
        <drake:mu_dynamic value="0.8"/>
        <drake:mu_static value="0.8"/>
      </drake:proximity_properties>
    </collision>
    <collision name="l_sole_corner2">
      <origin xyz="0.1000 -0.0330 -0.04011" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:point_contact_stiffness value="30000"/>
        <drake:hunt_crossley_dissipation value="5.0"/>
        <drake:mu_dynamic value="0.8"/>
        <drake:mu_static value="0.8"/>
      </drake:proximity_properties>
    </collision>
    <collision name="l_sole_corner3">
      <origin xyz="0.1000 0.0450 -0.04011" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:point_contact_stiffness value="30000"/>
        <drake:hunt_crossley_dissipation value="5.0"/>
        <drake:mu_dynamic value="0.8"/>
        <drake:mu_static value="0.8"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <!-- links table: RPelvis -->
  <link name="RPelvis">
    <inertial>
      <origin xyz="-0.00781 0.01114 0.02661" rpy="0 0 0"/>
      <mass value="0.06981"/>
      <inertia ixx="3.18766e-05" ixy="-1.07152e-06" ixz="-1.77295e-06" iyy="5.18361e-05" iyz="-7.00664e-06" izz="5.39657e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.022" length="0.06"/></geometry>
      <material name="hip_grey"><color rgba="0.7 0.7 0.72 1"/></material>
    </visual>
  </link>
  <!-- links table: RHip -->
  <link name="RHip">
    <inertial>
      <origin xyz="-0.01549 -0.00029 -0.00515" rpy="0 0 0"/>
      <mass value="0.14053"/>
      <inertia ixx="2.38475e-05" ixy="6.12085e-07" ixz="7.10235e-06" iyy="6.0824e-05" iyz="2.12392e-07" izz="5.43727e-05"/>
    </inertial>
  </link>
  <!-- links table: RThigh -->
  <link name="RThigh">
    <inertial>
      <origin xyz="0.00138 -0.00221 -0.05373" rpy="0 0 0"/>
      <mass value="0.38968"/>
      <inertia ixx="0.000510607" ixy="-2.02799e-06" ixz="5.69893e-05" iyy="0.0004665" iyz="7.09563e-06" izz="0.000301333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.028" length="0.1"/></geometry>
      <material name="thigh_red"><color rgba="0.8 0.15 0.15 1"/></material>
    </visual>
  </link>
  <!-- links table: RTibia -->
  <link name="RTibia">
    <inertial>
      <origin xyz="0.00453 -0.00225 -0.04936" rpy="0 0 0"/>
      <mass value="0.30142"/>
      <inertia ixx="0.000446921" ixy="-3.96872e-06" ixz="-3.94009e-05" iyy="0.000387711" iyz="-5.00034e-06" izz="0.000183741"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05145" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.1029"/></geometry>
      <material name="tibia_dark_red"><color rgba="0.6 0.1 0.1 1"/></material>
    </visual>
  </link>
  <!-- links table: RAnklePitch -->
  <link name="RAnklePitch">
    <inertial>
      <origin xyz="0.00045 -0.00029 0.00685" rpy="0 0 0"/>
      <mass value="0.13416"/>
      <inertia ixx="3.22017e-05" ixy="4.68321e-08" ixz="4.28821e-06" iyy="6.79885e-05" iyz="-2.71089e-07" izz="5.48747e-05"/>
    </inertial>
  </link>
  <!-- links table: r_ankle -->
  <link name="r_ankle">
    <inertial>
      <origin xyz="0.02542 -0.0033 -0.03239" rpy="0 0 0"/>
      <mass value="0.17184"/>
      <inertia ixx="8.71513e-05" ixy="-8.53992e-06" ixz="-2.35184e-06" iyy="0.000352156" iyz="-4.81708e-07" izz="0.000412125"/>
    </inertial>
    <!-- sole box, 1 cm thick, top face 1 cm above the sole plane -->
    <visual>
      <origin xyz="0.0250 -0.0060 -0.04011" rpy="0 0 0"/>
      <geometry><box size="0.160 0.088 0.01"/></geometry>
      <material name="sole_grey"><color rgba="0.3 0.3 0.3 1"/></material>
    </visual>
    <collision name="r_sole_corner0">
      <origin xyz="-0.0500 -0.0450 -0.04011" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:point_contact_stiffness value="30000"/>
        <drake:hunt_crossley_dissipation value="5.0"/>
        <drake:mu_dynamic value="0.8"/>
        <drake:mu_static value="0.8"/>
      </drake:proximity_properties>
    </collision>
    <collision name="r_sole_corner1">
      <origin xyz="-0.0500 0.0330 -0.04011" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:point_contact_stiffness value="30000"/>
        <drake:hunt_crossley_dissipation value="5.0"/>
        <drake:mu_dynamic value="0.8"/>
        <drake:mu_static value="0.8"/>
      </drake:proximity_properties>
    </collision>
    <collision name="r_sole_corner2">
      <origin xyz="0.1000 -0.0450 -0.04011" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:point_contact_stiffness value="30000"/>
        <drake:hunt_crossley_dissipation value="5.0"/>
        <drake:mu_dynamic value="0.8"/>
        <drake:mu_static value="0.8"/>
      </drake:proximity_properties>
    </collision>
    <collision name="r_sole_corner3">
      <origin xyz="0.1000 0.0330 -0.04011" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:point_contact_stiffness value="30000"/>
        <drake:hunt_crossley_dissipation value="5.0"/>
        <drake:mu_dynamic value="0.8"/>
        <drake:mu_static value="0.8"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <!-- links table: LShoulder -->
  <link name="LShoulder">
    <inertial>
      <origin xyz="-0.00165 -0.02663 0.00014" rpy="0 0 0"/>
      <mass value="0.09304"/>
      <inertia ixx="1.83025e-05" ixy="2.06011e-06" ixz="1.88776e-09" iyy="1.39005e-05" iyz="-3.66592e-07" izz="2.01862e-05"/>
    </inertial>
  </link>
  <!-- links table: LBicep -->
  <link name="LBicep">
    <inertial>
      <origin xyz="0.02455 0.00563 0.0033" rpy="0 0 0"/>
      <mass value="0.15777"/>
      <inertia ixx="8.7181e-05" ixy="-2.53381e-05" ixz="-1.4213e-05" iyy="0.000274712" iyz="4.71439e-07" izz="0.000241812"/>
    </inertial>
    <visual>
      <origin xyz="0.0525 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.02" length="0.105"/></geometry>
      <material name="arm_grey"><color rgba="0.7 0.7 0.72 1"/></material>
    </visual>
  </link>
  <!-- links table: LElbow -->
  <link name="LElbow">
    <inertial>
      <origin xyz="-0.02744 0 -0.00014" rpy="0 0 0"/>
      <mass value="0.06483"/>
      <inertia ixx="5.59588e-06" ixy="4.21e-09" ixz="2.92241e-07" iyy="2.66179e-05" iyz="-1.84e-09" izz="2.76294e-05"/>
    </inertial>
  </link>
  <!-- links table: LForeArm -->
  <link name="LForeArm">
    <inertial>
      <origin xyz="0.02556 0.00281 0.00076" rpy="0 0 0"/>
      <mass value="0.07761"/>
      <inertia ixx="2.46746e-05" ixy="3.23152e-06" ixz="1.58221e-06" iyy="3.83837e-05" iyz="1.39194e-07" izz="3.59708e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.04 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.018" length="0.08"/></geometry>
      <material name="arm_grey"><color rgba="0.7 0.7 0.72 1"/></material>
    </visual>
  </link>
  <!-- links table: l_wrist -->
  <link name="l_wrist">
    <inertial>
      <origin xyz="0.03434 -0.00088 0.00308" rpy="0 0 0"/>
      <mass value="0.18533"/>
      <inertia ixx="6.86477e-05" ixy="1.15465e-07" ixz="-2.87254e-06" iyy="0.000135756" iyz="2.67539e-06" izz="0.000133228"/>
    </inertial>
  </link>
  <!-- links table: RShoulder -->
  <link name="RShoulder">
    <inertial>
      <origin xyz="-0.00165 0.02663 0.00014" rpy="0 0 0"/>
      <mass value="0.09304"/>
      <inertia ixx="1.83025e-05" ixy="-2.06011e-06" ixz="1.88776e-09" iyy="1.39005e-05" iyz="3.66592e-07" izz="2.01862e-05"/>
    </inertial>
  </link>
  <!-- links table: RBicep -->
  <link name="RBicep">
    <inertial>
      <origin xyz="0.02455 -0.00563 0.0033" rpy="0 0 0"/>
      <mass value="0.15777"/>
      <inertia ixx="0.000103401" ixy="5.48849e-05" ixz="-1.32643e-05" iyy="0.00027077" iyz="9.16707e-06" izz="0.000254529"/>
    </inertial>
    <visual>
      <origin xyz="0.0525 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.02" length="0.105"/></geometry>
      <material name="arm_grey"><color rgba="0.7 0.7 0.72 1"/></material>
    </visual>
  </link>
  <!-- links table: RElbow -->
  <link name="RElbow">
    <inertial>
      <origin xyz="-0.02744 0 -0.00014" rpy="0 0 0"/>
      <mass value="0.06483"/>
      <inertia ixx="5.59588e-06" ixy="4.21e-09" ixz="2.92241e-07" iyy="2.66179e-05" iyz="-1.84e-09" izz="2.76294e-05"/>
    </inertial>
  </link>
  <!-- links table: RForeArm -->
  <link name="RForeArm">
    <inertial>
      <origin xyz="0.02556 -0.00281 0.00076" rpy="0 0 0"/>
      <mass value="0.07761"/>
      <inertia ixx="2.47331e-05" ixy="-3.2418e-06" ixz="9.06451e-07" iyy="3.84719e-05" iyz="-1.38804e-07" izz="3.59319e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.04 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.018" length="0.08"/></geometry>
      <material name="arm_grey"><color rgba="0.7 0.7 0.72 1"/></material>
    </visual>
  </link>
  <!-- links table: r_wrist -->
  <link name="r_wrist">
    <inertial>
      <origin xyz="0.03434 0.00088 0.00308" rpy="0 0 0"/>
      <mass value="0.18533"/>
      <inertia ixx="6.86477e-05" ixy="1.13165e-05" ixz="-2.87254e-06" iyy="0.000135756" iyz="3.68003e-06" izz="0.000133228"/>
    </inertial>
  </link>
  <!-- sole frame (ROS description): 0.04511 m below the ankle, no rotation -->
  <link name="l_sole"/>
  <joint name="l_sole_joint" type="fixed">
    <parent link="l_ankle"/><child link="l_sole"/>
    <origin xyz="0 0 -0.04511" rpy="0 0 0"/>
  </joint>
  <!-- sole frame (ROS description): 0.04511 m below the ankle, no rotation -->
  <link name="r_sole"/>
  <joint name="r_sole_joint" type="fixed">
    <parent link="r_ankle"/><child link="r_sole"/>
    <origin xyz="0 0 -0.04511" rpy="0 0 0"/>
  </joint>
  <!-- joints table: HeadYaw welded at +0 rad about (0 0 1) -->
  <joint name="HeadYaw" type="fixed">
    <parent link="torso"/><child link="Neck"/>
    <origin xyz="0 0 0.1265" rpy="0 0 0"/>
  </joint>
  <!-- joints table: HeadPitch welded at +0 rad about (0 1 0) -->
  <joint name="HeadPitch" type="fixed">
    <parent link="Neck"/><child link="Head"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- joints table: LHipYawPitch -->
  <joint name="LHipYawPitch" type="revolute">
    <parent link="torso"/><child link="LPelvis"/>
    <origin xyz="0 0.05 -0.085" rpy="0 0 0"/>
    <axis xyz="0 0.707106 -0.707106"/>
    <limit lower="-1.14529" upper="0.740718" effort="3.348" velocity="4.16174"/>
  </joint>
  <!-- H25 V3.2 motors: reduction 201.3; rotor inertia: our choice -->
  <transmission name="LHipYawPitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LHipYawPitch"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="LHipYawPitch_motor">
      <drake:rotor_inertia value="1e-07"/>
      <drake:gear_ratio value="201.3"/>
    </actuator>
  </transmission>
  <!-- joints table: LHipRoll -->
  <joint name="LHipRoll" type="revolute">
    <parent link="LPelvis"/><child link="LHip"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.379435" upper="0.79046" effort="3.348" velocity="4.16174"/>
  </joint>
  <!-- H25 V3.2 motors: reduction 201.3; rotor inertia: our choice -->
  <transmission name="LHipRoll_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LHipRoll"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="LHipRoll_motor">
      <drake:rotor_inertia value="1e-07"/>
      <drake:gear_ratio value="201.3"/>
    </actuator>
  </transmission>
  <!-- joints table: LHipPitch -->
  <joint name="LHipPitch" type="revolute">
    <parent link="LHip"/><child link="LThigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.53589" upper="0.48398" effort="3.023" velocity="6.40239"/>
  </joint>
  <!-- H25 V3.2 motors: reduction 130.85; rotor inertia: our choice -->
  <transmission name="LHipPitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LHipPitch"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="LHipPitch_motor">
      <drake:rotor_inertia value="1e-07"/>
      <drake:gear_ratio value="130.85"/>
    </actuator>
  </transmission>
  <!-- joints table: LKneePitch -->
  <joint name="LKneePitch" type="revolute">
    <parent link="LThigh"/><child link="LTibia"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.0923279" upper="2.11255" effort="3.023" velocity="6.40239"/>
  </joint>
  <!-- H25 V3.2 motors: reduction 130.85; rotor inertia: our choice -->
  <transmission name="LKneePitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LKneePitch"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="LKneePitch_motor">
      <drake:rotor_inertia value="1e-07"/>
      <drake:gear_ratio value="130.85"/>
    </actuator>
  </transmission>
  <!-- joints table: LAnklePitch -->
  <joint name="LAnklePitch" type="revolute">
    <parent link="LTibia"/><child link="LAnklePitch"/>
    <origin xyz="0 0 -0.1029" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.18944" upper="0.922581" effort="3.023" velocity="6.40239"/>
  </joint>
  <!-- H25 V3.2 motors: reduction 130.85; rotor inertia: our choice -->
  <transmission name="LAnklePitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LAnklePitch"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="LAnklePitch_motor">
      <drake:rotor_inertia value="1e-07"/>
      <drake:gear_ratio value="130.85"/>
    </actuator>
  </transmission>
  <!-- joints table: LAnkleRoll -->
  <joint name="LAnkleRoll" type="revolute">
    <parent link="LAnklePitch"/><child link="l_ankle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.397761" upper="0.768992" effort="3.348" velocity="4.16174"/>
  </joint>
  <!-- H25 V3.2 motors: reduction 201.3; rotor inertia: our choice -->
  <transmission name="LAnkleRoll_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LAnkleRoll"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="LAnkleRoll_motor">
      <drake:rotor_inertia value="1e-07"/>
      <drake:gear_ratio value="201.3"/>
    </actuator>
  </transmission>
  <!-- joints table: RHipYawPitch -->
  <joint name="RHipYawPitch" type="revolute">
    <parent link="torso"/><child link="RPelvis"/>
    <origin xyz="0 -0.05 -0.085" rpy="0 0 0"/>
    <axis xyz="0 0.707106 0.707106"/>
    <limit lower="-1.14529" upper="0.740718" effort="3.348" velocity="4.16174"/>
  </joint>
  <!-- joints table: RHipRoll -->
  <joint name="RHipRoll" type="revolute">
    <parent link="RPelvis"/><child link="RHip"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.79046" upper="0.379435" effort="3.348" velocity="4.16174"/>
  </joint>
  <!-- H25 V3.2 motors: reduction 201.3; rotor inertia: our choice -->
  <transmission name="RHipRoll_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RHipRoll"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="RHipRoll_motor">
      <drake:rotor_inertia value="1e-07"/>
      <drake:gear_ratio value="201.3"/>
    </actuator>
  </transmission>
  <!-- joints table: RHipPitch -->
  <joint name="RHipPitch" type="revolute">
    <parent link="RHip"/><child link="RThigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.53589" upper="0.48398" effort="3.0226" velocity="6.40239"/>
  </joint>
  <!-- H25 V3.2 motors: reduction 130.85; rotor inertia: our choice -->
  <transmission name="RHipPitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RHipPitch"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="RHipPitch_motor">
      <drake:rotor_inertia value="1e-07"/>
      <drake:gear_ratio value="130.85"/>
    </actuator>
  </transmission>
  <!-- joints table: RKneePitch -->
  <joint name="RKneePitch" type="revolute">
    <parent link="RThigh"/><child link="RTibia"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.0923279" upper="2.11255" effort="3.0226" velocity="6.40239"/>
  </joint>
  <!-- H25 V3.2 motors: reduction 130.85; rotor inertia: our choice -->
  <transmission name="RKneePitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RKneePitch"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="RKneePitch_motor">
      <drake:rotor_inertia value="1e-07"/>
      <drake:gear_ratio value="130.85"/>
    </actuator>
  </transmission>
  <!-- joints table: RAnklePitch -->
  <joint name="RAnklePitch" type="revolute">
    <parent link="RTibia"/><child link="RAnklePitch"/>
    <origin xyz="0 0 -0.1029" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.1863" upper="0.932006" effort="3.0226" velocity="6.40239"/>
  </joint>
  <!-- H25 V3.2 motors: reduction 130.85; rotor inertia: our choice -->
  <transmission name="RAnklePitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RAnklePitch"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="RAnklePitch_motor">
      <drake:rotor_inertia value="1e-07"/>
      <drake:gear_ratio value="130.85"/>
    </actuator>
  </transmission>
  <!-- joints table: RAnkleRoll -->
  <joint name="RAnkleRoll" type="revolute">
    <parent link="RAnklePitch"/><child link="r_ankle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.768992" upper="0.397761" effort="3.348" velocity="4.16174"/>
  </joint>
  <!-- H25 V3.2 motors: reduction 201.3; rotor inertia: our choice -->
  <transmission name="RAnkleRoll_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RAnkleRoll"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="RAnkleRoll_motor">
      <drake:rotor_inertia value="1e-07"/>
      <drake:gear_ratio value="201.3"/>
    </actuator>
  </transmission>
  <!-- joints table: LShoulderPitch welded at +1.4 rad about (0 1 0) -->
  <joint name="LShoulderPitch" type="fixed">
    <parent link="torso"/><child link="LShoulder"/>
    <origin xyz="0 0.098 0.1" rpy="0 1.4 0"/>
  </joint>
  <!-- joints table: LShoulderRoll welded at +0.2 rad about (0 0 1) -->
  <joint name="LShoulderRoll" type="fixed">
    <parent link="LShoulder"/><child link="LBicep"/>
    <origin xyz="0 0 0" rpy="0 0 0.2"/>
  </joint>
  <!-- joints table: LElbowYaw welded at -1.2 rad about (1 0 0) -->
  <joint name="LElbowYaw" type="fixed">
    <parent link="LBicep"/><child link="LElbow"/>
    <origin xyz="0.105 0.015 0" rpy="-1.2 -0 -0"/>
  </joint>
  <!-- joints table: LElbowRoll welded at -0.5 rad about (0 0 1) -->
  <joint name="LElbowRoll" type="fixed">
    <parent link="LElbow"/><child link="LForeArm"/>
    <origin xyz="0 0 0" rpy="-0 -0 -0.5"/>
  </joint>
  <!-- joints table: LWristYaw welded at +0 rad about (1 0 0) -->
  <joint name="LWristYaw" type="fixed">
    <parent link="LForeArm"/><child link="l_wrist"/>
    <origin xyz="0.05595 0 0" rpy="0 0 0"/>
  </joint>
  <!-- joints table: RShoulderPitch welded at +1.4 rad about (0 1 0) -->
  <joint name="RShoulderPitch" type="fixed">
    <parent link="torso"/><child link="RShoulder"/>
    <origin xyz="0 -0.098 0.1" rpy="0 1.4 0"/>
  </joint>
  <!-- joints table: RShoulderRoll welded at -0.2 rad about (0 0 1) -->
  <joint name="RShoulderRoll" type="fixed">
    <parent link="RShoulder"/><child link="RBicep"/>
    <origin xyz="0 0 0" rpy="-0 -0 -0.2"/>
  </joint>
  <!-- joints table: RElbowYaw welded at +1.2 rad about (1 0 0) -->
  <joint name="RElbowYaw" type="fixed">
    <parent link="RBicep"/><child link="RElbow"/>
    <origin xyz="0.105 -0.015 0" rpy="1.2 0 0"/>
  </joint>
  <!-- joints table: RElbowRoll welded at +0.5 rad about (0 0 1) -->
  <joint name="RElbowRoll" type="fixed">
    <parent link="RElbow"/><child link="RForeArm"/>
    <origin xyz="0 0 0" rpy="0 0 0.5"/>
  </joint>
  <!-- joints table: RWristYaw welded at +0 rad about (1 0 0) -->
  <joint name="RWristYaw" type="fixed">
    <parent link="RForeArm"/><child link="r_wrist"/>
    <origin xyz="0.05595 0 0" rpy="0 0 0"/>
  </joint>
</robot>
