<?xml version="1.0"?>
<!--
  exo7: a 7-link sagittal walker (HAT/torso, two thighs, two shanks, two feet) for the exo paper
  (section 2): a person of body mass M = 70 kg and height H = 1.75 m wearing a lower-limb
  exoskeleton. Human segment numbers come from Winter, Biomechanics and Motor Control of Human
  Movement, 4th ed. (2009), Table 4.1 (mass fraction, CoM fraction, radius of gyration, after
  Dempster) and Fig. 4.1 (segment lengths as fractions of H, after Drillis and Contini).
  The exoskeleton frame adds its own documented masses per segment (the paper gives none; these
  are our design assumptions for an aluminium frame with hip, knee and ankle motors):
  HAT 8.0 kg, thigh 3.0 kg, shank 2.0 kg, foot 0.8 kg. Total mass 89.6 kg.

  Frames: x forward, z up, motion in the x-z plane, gravity -z. The torso frame's origin is the
  hip joint centre (greater trochanter). The base is planar and unactuated: world -> prismatic x
  -> prismatic z -> revolute pitch (axis +y, > 0 leans the trunk forward), through two massless
  links. Each link's inertia about the pitch axis (iyy) is Winter's; ixx and izz are plausible
  fill-ins that keep the spatial inertia valid and do not affect planar motion. Legs are offset
  +-0.09 m laterally (left +y) so they do not collide with each other.
-->
<robot name="exo7" xmlns:drake="http://drake.mit.edu">
  <link name="world"/>
  <link name="base_x_link"/>
  <link name="base_z_link"/>

  <joint name="base_x" type="prismatic">
    <parent link="world"/>
    <child link="base_x_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1000" upper="1000" effort="0" velocity="1000"/>
  </joint>
  <joint name="base_z" type="prismatic">
    <parent link="base_x_link"/>
    <child link="base_z_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1000" upper="1000" effort="0" velocity="1000"/>
  </joint>
  <joint name="base_pitch" type="continuous">
    <parent link="base_z_link"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <!-- HAT: human 47.46 kg (0.678 M), L = 0.504 m (0.288 H, hip to shoulder), CoM 0.31550 m above
       the hip (0.626 L from the greater trochanter), I = 47.46 (0.496 L)^2 = 2.96587 kg m^2
       (Winter Table 4.1); frame 8.0 kg (hip frame, backpack with battery and electronics, hip
       motors), uniform over the trunk's length with its CoM 0.25 L above the hip. Combined:
       55.46 kg, CoM 0.28817 m above the hip, I = 3.38107 kg m^2. -->
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.28817" rpy="0 0 0"/>
      <mass value="55.46"/>
      <inertia ixx="3.38107" ixy="0" ixz="0" iyy="3.38107" iyz="0" izz="0.50000"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.252" rpy="0 0 0"/>
      <geometry><box size="0.20 0.30 0.504"/></geometry>
      <material name="torso_green"><color rgba="0.2 0.65 0.5 1"/></material>
    </visual>
  </link>

  <!-- left thigh: human 7.000 kg (0.100 M), L = 0.42875 m (0.245 H), CoM 0.18565 m below the hip
       (0.433 L), I = 7.000 (0.323 L)^2 = 0.13425 kg m^2 (Winter Table 4.1); frame 3.0 kg (brace and
       knee motor) as a uniform rod of length L with its CoM 0.40 L below the hip. Combined (parallel
       axis): 10.000 kg, CoM 0.18140 m below the hip, I = 0.18063 kg m^2. -->
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0 -0.18140" rpy="0 0 0"/>
      <mass value="10.000"/>
      <inertia ixx="0.18063" ixy="0" ixz="0" iyy="0.18063" iyz="0" izz="0.01806"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.214375" rpy="0 0 0"/>
      <geometry><box size="0.10 0.10 0.42875"/></geometry>
      <material name="left_thigh_blue"><color rgba="0.15 0.45 0.85 1"/></material>
    </visual>
  </link>

  <!-- left shank: human 3.255 kg (0.0465 M), L = 0.4305 m (0.246 H), CoM 0.18641 m below the knee
       (0.433 L), I = 3.255 (0.302 L)^2 = 0.05502 kg m^2 (Winter Table 4.1); frame 2.0 kg (brace and
       ankle motor), uniform rod, CoM 0.35 L below the knee. Combined: 5.255 kg, CoM 0.17281 m below
       the knee, I = 0.08749 kg m^2. -->
  <link name="left_shank">
    <inertial>
      <origin xyz="0 0 -0.17281" rpy="0 0 0"/>
      <mass value="5.255"/>
      <inertia ixx="0.08749" ixy="0" ixz="0" iyy="0.08749" iyz="0" izz="0.00875"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.21525" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.4305"/></geometry>
      <material name="left_shank_blue"><color rgba="0.1 0.3 0.65 1"/></material>
    </visual>
  </link>

  <!-- left foot: human 1.015 kg (0.0145 M), foot length 0.266 m (0.152 H), ankle 0.06825 m above
       the sole (0.039 H), I = 1.015 (0.475 x 0.266)^2 = 0.01620 kg m^2 (Winter Table 4.1, Fig. 4.1);
       frame 0.8 kg foot plate (uniform, I = 0.8 x 0.266^2 / 12 = 0.00472). Combined: 1.815 kg,
       I = 0.02092 kg m^2, CoM at mid-foot (0.5 of the length from the heel) and half the ankle
       height. The sole runs from 0.055 m behind the ankle to 0.211 m ahead of it. -->
  <link name="left_foot">
    <inertial>
      <origin xyz="0.078 0 -0.034125" rpy="0 0 0"/>
      <mass value="1.815"/>
      <inertia ixx="0.00500" ixy="0" ixz="0" iyy="0.02092" iyz="0" izz="0.02092"/>
    </inertial>
    <visual>
      <origin xyz="0.078 0 -0.034125" rpy="0 0 0"/>
      <geometry><box size="0.266 0.10 0.06825"/></geometry>
      <material name="left_foot_dark_blue"><color rgba="0.1 0.15 0.35 1"/></material>
    </visual>
    <!-- Heel and toe contact spheres, tangent to the sole plane (z = -0.06825): centres at
         x = -0.040 and x = 0.196, so the contact points lie 0.040 m behind and 0.196 m ahead of
         the ankle. Friction 1.0 (rubber sole on a floor); stiffness gives ~0.5 mm sink under
         body weight on two points. -->
    <collision name="left_heel">
      <origin xyz="-0.040 0 -0.05325" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
        <drake:point_contact_stiffness value="1.0e6"/>
        <drake:hunt_crossley_dissipation value="2.0"/>
      </drake:proximity_properties>
    </collision>
    <collision name="left_toe">
      <origin xyz="0.196 0 -0.05325" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
        <drake:point_contact_stiffness value="1.0e6"/>
        <drake:hunt_crossley_dissipation value="2.0"/>
      </drake:proximity_properties>
    </collision>
  </link>

  <!-- Hip, knee and ankle of the left leg. Signs (x forward, z up): hip > 0 is flexion (thigh
       forward of the trunk), knee > 0 is flexion, ankle > 0 is dorsiflexion (toes up). Ranges are
       within the normal human range of motion; efforts and speeds are the exoskeleton motors'. -->
  <joint name="left_hip" type="revolute">
    <parent link="torso"/>
    <child link="left_thigh"/>
    <origin xyz="0 0.09 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.52" upper="1.75" effort="300" velocity="8"/>
  </joint>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0 0 -0.42875" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.09" effort="300" velocity="8"/>
  </joint>
  <joint name="left_ankle" type="revolute">
    <parent link="left_shank"/>
    <child link="left_foot"/>
    <origin xyz="0 0 -0.4305" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.87" upper="0.52" effort="250" velocity="8"/>
  </joint>

  <!-- right thigh: human 7.000 kg (0.100 M), L = 0.42875 m (0.245 H), CoM 0.18565 m below the hip
       (0.433 L), I = 7.000 (0.323 L)^2 = 0.13425 kg m^2 (Winter Table 4.1); frame 3.0 kg (brace and
       knee motor) as a uniform rod of length L with its CoM 0.40 L below the hip. Combined (parallel
       axis): 10.000 kg, CoM 0.18140 m below the hip, I = 0.18063 kg m^2. -->
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.18140" rpy="0 0 0"/>
      <mass value="10.000"/>
      <inertia ixx="0.18063" ixy="0" ixz="0" iyy="0.18063" iyz="0" izz="0.01806"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.214375" rpy="0 0 0"/>
      <geometry><box size="0.10 0.10 0.42875"/></geometry>
      <material name="right_thigh_orange"><color rgba="0.95 0.5 0.1 1"/></material>
    </visual>
  </link>

  <!-- right shank: human 3.255 kg (0.0465 M), L = 0.4305 m (0.246 H), CoM 0.18641 m below the knee
       (0.433 L), I = 3.255 (0.302 L)^2 = 0.05502 kg m^2 (Winter Table 4.1); frame 2.0 kg (brace and
       ankle motor), uniform rod, CoM 0.35 L below the knee. Combined: 5.255 kg, CoM 0.17281 m below
       the knee, I = 0.08749 kg m^2. -->
  <link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.17281" rpy="0 0 0"/>
      <mass value="5.255"/>
      <inertia ixx="0.08749" ixy="0" ixz="0" iyy="0.08749" iyz="0" izz="0.00875"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.21525" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.4305"/></geometry>
      <material name="right_shank_orange"><color rgba="0.8 0.35 0.05 1"/></material>
    </visual>
  </link>

  <!-- right foot: human 1.015 kg (0.0145 M), foot length 0.266 m (0.152 H), ankle 0.06825 m above
       the sole (0.039 H), I = 1.015 (0.475 x 0.266)^2 = 0.01620 kg m^2 (Winter Table 4.1, Fig. 4.1);
       frame 0.8 kg foot plate (uniform, I = 0.8 x 0.266^2 / 12 = 0.00472). Combined: 1.815 kg,
       I = 0.02092 kg m^2, CoM at mid-foot (0.5 of the length from the heel) and half the ankle
       height. The sole runs from 0.055 m behind the ankle to 0.211 m ahead of it. -->
  <link name="right_foot">
    <inertial>
      <origin xyz="0.078 0 -0.034125" rpy="0 0 0"/>
      <mass value="1.815"/>
      <inertia ixx="0.00500" ixy="0" ixz="0" iyy="0.02092" iyz="0" izz="0.02092"/>
    </inertial>
    <visual>
      <origin xyz="0.078 0 -0.034125" rpy="0 0 0"/>
      <geometry><box size="0.266 0.10 0.06825"/></geometry>
      <material name="right_foot_dark_orange"><color rgba="0.4 0.2 0.05 1"/></material>
    </visual>
    <!-- Heel and toe contact spheres, tangent to the sole plane (z = -0.06825): centres at
         x = -0.040 and x = 0.196, so the contact points lie 0.040 m behind and 0.196 m ahead of
         the ankle. Friction 1.0 (rubber sole on a floor); stiffness gives ~0.5 mm sink under
         body weight on two points. -->
    <collision name="right_heel">
      <origin xyz="-0.040 0 -0.05325" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
        <drake:point_contact_stiffness value="1.0e6"/>
        <drake:hunt_crossley_dissipation value="2.0"/>
      </drake:proximity_properties>
    </collision>
    <collision name="right_toe">
      <origin xyz="0.196 0 -0.05325" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
        <drake:point_contact_stiffness value="1.0e6"/>
        <drake:hunt_crossley_dissipation value="2.0"/>
      </drake:proximity_properties>
    </collision>
  </link>

  <!-- Hip, knee and ankle of the right leg. Signs (x forward, z up): hip > 0 is flexion (thigh
       forward of the trunk), knee > 0 is flexion, ankle > 0 is dorsiflexion (toes up). Ranges are
       within the normal human range of motion; efforts and speeds are the exoskeleton motors'. -->
  <joint name="right_hip" type="revolute">
    <parent link="torso"/>
    <child link="right_thigh"/>
    <origin xyz="0 -0.09 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.52" upper="1.75" effort="300" velocity="8"/>
  </joint>
  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="0 0 -0.42875" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.09" effort="300" velocity="8"/>
  </joint>
  <joint name="right_ankle" type="revolute">
    <parent link="right_shank"/>
    <child link="right_foot"/>
    <origin xyz="0 0 -0.4305" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.87" upper="0.52" effort="250" velocity="8"/>
  </joint>

  <transmission type="SimpleTransmission" name="left_hip_trans">
    <actuator name="left_hip_motor"/>
    <joint name="left_hip"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="left_knee_trans">
    <actuator name="left_knee_motor"/>
    <joint name="left_knee"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="left_ankle_trans">
    <actuator name="left_ankle_motor"/>
    <joint name="left_ankle"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="right_hip_trans">
    <actuator name="right_hip_motor"/>
    <joint name="right_hip"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="right_knee_trans">
    <actuator name="right_knee_motor"/>
    <joint name="right_knee"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="right_ankle_trans">
    <actuator name="right_ankle_motor"/>
    <joint name="right_ankle"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
</robot>
