<?xml version="1.0"?>
<!-- Our own Baxter model for the apprentice (primitive geometry, authored for this project).
     Facts from Rethink Robotics' published description (BSD-3), checked by tests/models/:
     the joint frames (every joint rotates about its local +z), limits, efforts, velocities and
     damping; the arm links' masses (rounded to 10 g), centres of mass and inertia tensors (about
     the centre of mass, in the link frame); the torso's, pedestal's, head's and screen's
     inertials; the head pan joint's frame, the screen's frame and its 218 mm x 160 mm display.
     Frame "base" is the torso frame; the pedestal's bottom is at z = -0.924.
     Collision geometry: cylinders between successive joint origins (radius about 0.06 m) with a
     sphere at each joint, a torso box and a pedestal box. The torso box is narrower than the
     real torso (y -0.2..0.2, x -0.22..0.12) so that the upper elbows, which sit against the real
     torso's shell, are not always in collision. The head has no collision geometry.
     Visual geometry (illustration): the same arm cylinders, red, with a black actuator housing
     along each joint's axis; a torso with its chest, shoulder yoke and neck; a pedestal column
     on a four-legged base; the head with its red screen bezel, the black display, and the sonar
     ring on top. The head pan joint is fixed looking straight ahead (Rethink's turns +-90 deg):
     a moving head would add a joint to the plant's state that no controller drives; the face
     on the display (systems/baxter/baxter_face.py, in Meshcat) looks where the arm goes.
     The right hand carries a suction gripper whose tip frame is right_suction_tip (0.08 m along
     the hand's z). -->
<robot name="baxter">
  <material name="red"><color rgba="0.65 0.08 0.08 1"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.17 1"/></material>
  <material name="grey"><color rgba="0.55 0.55 0.58 1"/></material>
  <material name="charcoal"><color rgba="0.24 0.24 0.26 1"/></material>
  <material name="black"><color rgba="0.03 0.03 0.04 1"/></material>
  <material name="darkred"><color rgba="0.5 0.1 0.1 1"/></material>
  <link name="base"/>
  <link name="torso">
    <inertial><origin xyz="0 0 0"/><mass value="35.336455"/>
      <inertia ixx="1.849155" ixy="-0.000354" ixz="-0.154188" iyy="1.662671" iyz="0.003292" izz="0.802239"/></inertial>
    <!-- the body, its rounded back and the chest plate -->
    <visual><origin xyz="-0.06 0 0.22"/><geometry><box size="0.26 0.36 0.56"/></geometry><material name="charcoal"/></visual>
    <visual><origin xyz="-0.17 0 0.22"/><geometry><cylinder radius="0.18" length="0.56"/></geometry><material name="charcoal"/></visual>
    <visual><origin xyz="0.075 0 0.25"/><geometry><box size="0.02 0.26 0.34"/></geometry><material name="darkred"/></visual>
    <visual><origin xyz="0.08 0 0.33"/><geometry><box size="0.02 0.12 0.05"/></geometry><material name="grey"/></visual>
    <!-- the shoulder yoke the arms mount on, and a pad under each arm's first joint -->
    <visual><origin xyz="0.0 0 0.10"/><geometry><box size="0.20 0.50 0.07"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0.0640 -0.2590 0.1176"/><geometry><cylinder radius="0.075" length="0.025"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0.0640 0.2590 0.1176"/><geometry><cylinder radius="0.075" length="0.025"/></geometry><material name="dark"/></visual>
    <!-- the neck up to the head, and the top of the body -->
    <visual><origin xyz="0.0 0 0.61"/><geometry><cylinder radius="0.045" length="0.22"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="-0.09 0 0.51"/><geometry><box size="0.34 0.34 0.04"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="-0.05 0 0.41"/><geometry><box size="0.34 0.4 0.94"/></geometry></collision>
  </link>
  <joint name="torso_t0" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="torso"/>
  </joint>
  <link name="pedestal">
    <inertial><origin xyz="0 0 0"/><mass value="60.86397744"/>
      <inertia ixx="5.0635929" ixy="0.00103417" ixz="0.80199628" iyy="6.08689388" iyz="0.00105311" izz="4.96191932"/></inertial>
    <!-- a column on a four-legged, wheeled base; a plate under the torso -->
    <visual><origin xyz="-0.06 0 -0.08"/><geometry><box size="0.34 0.34 0.04"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="-0.06 0 -0.48"/><geometry><cylinder radius="0.09" length="0.76"/></geometry><material name="charcoal"/></visual>
    <visual><origin xyz="-0.06 0 -0.84"/><geometry><cylinder radius="0.16" length="0.06"/></geometry><material name="charcoal"/></visual>
    <visual><origin xyz="-0.04 0 -0.885"/><geometry><box size="0.92 0.10 0.04"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="-0.06 0 -0.885"/><geometry><box size="0.10 0.84 0.04"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.38 0 -0.904" rpy="1.5708 0 0"/><geometry><cylinder radius="0.02" length="0.05"/></geometry><material name="black"/></visual>
    <visual><origin xyz="-0.46 0 -0.904" rpy="1.5708 0 0"/><geometry><cylinder radius="0.02" length="0.05"/></geometry><material name="black"/></visual>
    <visual><origin xyz="-0.06 0.38 -0.904" rpy="0 1.5708 0"/><geometry><cylinder radius="0.02" length="0.05"/></geometry><material name="black"/></visual>
    <visual><origin xyz="-0.06 -0.38 -0.904" rpy="0 1.5708 0"/><geometry><cylinder radius="0.02" length="0.05"/></geometry><material name="black"/></visual>
    <collision><origin xyz="-0.04 0 -0.49"/><geometry><box size="0.92 0.84 0.86"/></geometry></collision>
  </link>
  <joint name="pedestal_fixed" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="pedestal"/>
  </joint>
  <link name="head">
    <inertial><origin xyz="0 0 0"/><mass value="0.547767"/>
      <inertia ixx="0.004641" ixy="0.000159" ixz="0.000242" iyy="0.003295" iyz="-0.001324" izz="0.003415"/></inertial>
    <!-- the pan joint's housing on the neck, and the arm that carries the screen -->
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.055" length="0.07"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0.06 0 0"/><geometry><box size="0.10 0.06 0.04"/></geometry><material name="dark"/></visual>
  </link>
  <joint name="head_pan" type="fixed">
    <origin xyz="0.06 0 0.686" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="head"/>
  </joint>
  <link name="screen">
    <inertial><origin xyz="0 0 0"/><mass value="0.440171"/>
      <inertia ixx="0.004006" ixy="0.000230" ixz="0.000002" iyy="0.002800" iyz="0.000029" izz="0.001509"/></inertial>
    <!-- the bezel around the display, in the display's plane, and its back -->
    <visual><origin xyz="0 -0.016 -0.012" rpy="0.2617993878 0 0"/><geometry><box size="0.27 0.21 0.022"/></geometry><material name="darkred"/></visual>
    <visual><origin xyz="0 -0.010 -0.040" rpy="0.2617993878 0 0"/><geometry><box size="0.20 0.15 0.04"/></geometry><material name="dark"/></visual>
  </link>
  <joint name="head_nod" type="fixed">
    <origin xyz="0.1227 0 0" rpy="1.75057 0 1.57079632679"/>
    <parent link="head"/>
    <child link="screen"/>
  </joint>
  <link name="display">
    <visual><origin xyz="0 0 0" rpy="0.2617993878 0 0"/><geometry><box size="0.218 0.16 0.002"/></geometry><material name="black"/></visual>
  </link>
  <joint name="display_joint" type="fixed">
    <origin xyz="0 -0.016 0" rpy="0 0 0"/>
    <parent link="screen"/>
    <child link="display"/>
  </joint>
  <link name="sonar_ring">
    <visual><origin xyz="-0.0347 0 0.00953"/><geometry><cylinder radius="0.085" length="0.01"/></geometry><material name="charcoal"/></visual>
    <visual><origin xyz="-0.0347 0 -0.047"/><geometry><cylinder radius="0.035" length="0.10"/></geometry><material name="dark"/></visual>
  </link>
  <joint name="sonar_s0" type="fixed">
    <origin xyz="0.0947 0 0.817" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="sonar_ring"/>
  </joint>
  <link name="right_arm_mount"/>
  <joint name="right_torso_arm_mount" type="fixed">
    <origin xyz="0.024645 -0.219645 0.118588" rpy="0 0 -0.7854"/>
    <parent link="torso"/>
    <child link="right_arm_mount"/>
  </joint>
  <link name="right_upper_shoulder">
    <inertial>
      <origin xyz="0.01783 0.00086 0.19127" rpy="0 0 0"/>
      <mass value="5.7"/>
      <inertia ixx="0.047091023" ixy="0.00012787556" ixz="0.0061487004" iyy="0.037669765" iyz="0.00078086899" izz="0.035959885"/>
    </inertial>
    <visual><origin xyz="0.0345 0 0.135175" rpy="0 0.24989 0"/><geometry><cylinder radius="0.06" length="0.279016"/></geometry><material name="red"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.068" length="0.15"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0.0345 0 0.135175" rpy="0 0.24989 0"/><geometry><cylinder radius="0.06" length="0.279016"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="right_s0" type="revolute">
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <parent link="right_arm_mount"/>
    <child link="right_upper_shoulder"/>
    <limit lower="-1.70167993878" upper="1.70167993878" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="right_s0_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="right_s0"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_s0_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="right_lower_shoulder">
    <inertial>
      <origin xyz="0.06845 0.00269 -0.00529" rpy="0 0 0"/>
      <mass value="3.23"/>
      <inertia ixx="0.011752094" ixy="-0.00030096398" ixz="0.0020767576" iyy="0.027885975" iyz="-0.00018821993" izz="0.020787493"/>
    </inertial>
    <visual><origin xyz="0.051 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.06" length="0.102000"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.068" length="0.15"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0.051 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.06" length="0.102000"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="right_s1" type="revolute">
    <origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <parent link="right_upper_shoulder"/>
    <child link="right_lower_shoulder"/>
    <limit lower="-2.147" upper="1.047" effort="100" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="right_s1_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="right_s1"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_s1_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="right_upper_elbow">
    <inertial>
      <origin xyz="-0.00276 0.00132 0.18086" rpy="0 0 0"/>
      <mass value="4.31"/>
      <inertia ixx="0.026617336" ixy="0.00029270634" ixz="0.0039218989" iyy="0.028443552" iyz="0.0010838933" izz="0.012480083"/>
    </inertial>
    <visual><origin xyz="0.0345 0 0.13121" rpy="0 0.257117 0"/><geometry><cylinder radius="0.06" length="0.271340"/></geometry><material name="red"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.068" length="0.15"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0.0345 0 0.13121" rpy="0 0.257117 0"/><geometry><cylinder radius="0.06" length="0.271340"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="right_e0" type="revolute">
    <origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <parent link="right_lower_shoulder"/>
    <child link="right_upper_elbow"/>
    <limit lower="-3.05417993878" upper="3.05417993878" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="right_e0_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="right_e0"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_e0_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="right_lower_elbow">
    <inertial>
      <origin xyz="0.02611 0.00159 -0.01117" rpy="0 0 0"/>
      <mass value="2.07"/>
      <inertia ixx="0.0071158269" ixy="0.00036036173" ixz="0.0007459496" iyy="0.013182279" iyz="-0.00019663418" izz="0.0092685206"/>
    </inertial>
    <visual><origin xyz="0.051795 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.055" length="0.103590"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.063" length="0.14"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0.051795 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.055" length="0.103590"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.055"/></geometry></collision>
  </link>
  <joint name="right_e1" type="revolute">
    <origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <parent link="right_upper_elbow"/>
    <child link="right_lower_elbow"/>
    <limit lower="-0.05" upper="2.618" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="right_e1_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="right_e1"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_e1_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="right_upper_forearm">
    <inertial>
      <origin xyz="-0.00168 0.0046 0.13952" rpy="0 0 0"/>
      <mass value="2.25"/>
      <inertia ixx="0.016677428" ixy="0.00018403705" ixz="0.00018657629" iyy="0.016754573" iyz="-0.00064732352" izz="0.0037463115"/>
    </inertial>
    <visual><origin xyz="0.005 0 0.13535" rpy="0 0.0369245 0"/><geometry><cylinder radius="0.05" length="0.270885"/></geometry><material name="red"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.058" length="0.13"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0.005 0 0.13535" rpy="0 0.0369245 0"/><geometry><cylinder radius="0.05" length="0.270885"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="right_w0" type="revolute">
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <parent link="right_lower_elbow"/>
    <child link="right_upper_forearm"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4.0"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="right_w0_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="right_w0"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_w0_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="right_lower_forearm">
    <inertial>
      <origin xyz="0.06041 0.00697 0.006" rpy="0 0 0"/>
      <mass value="1.61"/>
      <inertia ixx="0.0038760715" ixy="-0.00044384784" ixz="-0.00021115038" iyy="0.0070053791" iyz="0.00015348067" izz="0.0055275524"/>
    </inertial>
    <visual><origin xyz="0.0579875 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.115975"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.058" length="0.13"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0.0579875 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.115975"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="right_w1" type="revolute">
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <parent link="right_upper_forearm"/>
    <child link="right_lower_forearm"/>
    <limit lower="-1.57079632679" upper="2.094" effort="15" velocity="4.0"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="right_w1_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="right_w1"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_w1_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="right_wrist">
    <inertial>
      <origin xyz="0.00198 0.00125 0.01855" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.00025289155" ixy="5.75311e-06" ixz="-1.59345e-06" iyy="0.0002688601" iyz="-5.19818e-06" izz="0.0003074118"/>
    </inertial>
    <visual><origin xyz="0 0 0.056775" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.113550"/></geometry><material name="red"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.053" length="0.12"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0 0 0.056775" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.113550"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.045"/></geometry></collision>
  </link>
  <joint name="right_w2" type="revolute">
    <origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <parent link="right_lower_forearm"/>
    <child link="right_wrist"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4.0"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="right_w2_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="right_w2"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_w2_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="right_hand">
    <inertial>
      <origin xyz="0.01093 0.00042 -0.01532" rpy="0 0 0"/>
      <mass value="0.19"/>
      <inertia ixx="0.00017588" ixy="1.47073e-06" ixz="2.43633e-05" iyy="0.00021166377" iyz="1.72689e-06" izz="0.00023745397"/>
    </inertial>
    <visual><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.020000"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.048" length="0.11"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.020000"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <joint name="right_hand" type="fixed">
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
    <parent link="right_wrist"/>
    <child link="right_hand"/>
  </joint>
  <link name="left_arm_mount"/>
  <joint name="left_torso_arm_mount" type="fixed">
    <origin xyz="0.024645 0.219645 0.118588" rpy="0 0 0.7854"/>
    <parent link="torso"/>
    <child link="left_arm_mount"/>
  </joint>
  <link name="left_upper_shoulder">
    <inertial>
      <origin xyz="0.01783 0.00086 0.19127" rpy="0 0 0"/>
      <mass value="5.7"/>
      <inertia ixx="0.047091023" ixy="0.00012787556" ixz="0.0061487004" iyy="0.037669765" iyz="0.00078086899" izz="0.035959885"/>
    </inertial>
    <visual><origin xyz="0.0345 0 0.135175" rpy="0 0.24989 0"/><geometry><cylinder radius="0.06" length="0.279016"/></geometry><material name="red"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.068" length="0.15"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0.0345 0 0.135175" rpy="0 0.24989 0"/><geometry><cylinder radius="0.06" length="0.279016"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="left_s0" type="revolute">
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <parent link="left_arm_mount"/>
    <child link="left_upper_shoulder"/>
    <limit lower="-1.70167993878" upper="1.70167993878" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="left_s0_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="left_s0"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_s0_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="left_lower_shoulder">
    <inertial>
      <origin xyz="0.06845 0.00269 -0.00529" rpy="0 0 0"/>
      <mass value="3.23"/>
      <inertia ixx="0.011752094" ixy="-0.00030096398" ixz="0.0020767576" iyy="0.027885975" iyz="-0.00018821993" izz="0.020787493"/>
    </inertial>
    <visual><origin xyz="0.051 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.06" length="0.102000"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.068" length="0.15"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0.051 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.06" length="0.102000"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="left_s1" type="revolute">
    <origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <parent link="left_upper_shoulder"/>
    <child link="left_lower_shoulder"/>
    <limit lower="-2.147" upper="1.047" effort="100" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="left_s1_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="left_s1"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_s1_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="left_upper_elbow">
    <inertial>
      <origin xyz="-0.00276 0.00132 0.18086" rpy="0 0 0"/>
      <mass value="4.31"/>
      <inertia ixx="0.026617336" ixy="0.00029270634" ixz="0.0039218989" iyy="0.028443552" iyz="0.0010838933" izz="0.012480083"/>
    </inertial>
    <visual><origin xyz="0.0345 0 0.13121" rpy="0 0.257117 0"/><geometry><cylinder radius="0.06" length="0.271340"/></geometry><material name="red"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.068" length="0.15"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0.0345 0 0.13121" rpy="0 0.257117 0"/><geometry><cylinder radius="0.06" length="0.271340"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="left_e0" type="revolute">
    <origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <parent link="left_lower_shoulder"/>
    <child link="left_upper_elbow"/>
    <limit lower="-3.05417993878" upper="3.05417993878" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="left_e0_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="left_e0"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_e0_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="left_lower_elbow">
    <inertial>
      <origin xyz="0.02611 0.00159 -0.01117" rpy="0 0 0"/>
      <mass value="2.07"/>
      <inertia ixx="0.0071158269" ixy="0.00036036173" ixz="0.0007459496" iyy="0.013182279" iyz="-0.00019663418" izz="0.0092685206"/>
    </inertial>
    <visual><origin xyz="0.051795 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.055" length="0.103590"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.063" length="0.14"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0.051795 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.055" length="0.103590"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.055"/></geometry></collision>
  </link>
  <joint name="left_e1" type="revolute">
    <origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <parent link="left_upper_elbow"/>
    <child link="left_lower_elbow"/>
    <limit lower="-0.05" upper="2.618" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="left_e1_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="left_e1"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_e1_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="left_upper_forearm">
    <inertial>
      <origin xyz="-0.00168 0.0046 0.13952" rpy="0 0 0"/>
      <mass value="2.25"/>
      <inertia ixx="0.016677428" ixy="0.00018403705" ixz="0.00018657629" iyy="0.016754573" iyz="-0.00064732352" izz="0.0037463115"/>
    </inertial>
    <visual><origin xyz="0.005 0 0.13535" rpy="0 0.0369245 0"/><geometry><cylinder radius="0.05" length="0.270885"/></geometry><material name="red"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.058" length="0.13"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0.005 0 0.13535" rpy="0 0.0369245 0"/><geometry><cylinder radius="0.05" length="0.270885"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="left_w0" type="revolute">
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <parent link="left_lower_elbow"/>
    <child link="left_upper_forearm"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4.0"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="left_w0_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="left_w0"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_w0_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="left_lower_forearm">
    <inertial>
      <origin xyz="0.06041 0.00697 0.006" rpy="0 0 0"/>
      <mass value="1.61"/>
      <inertia ixx="0.0038760715" ixy="-0.00044384784" ixz="-0.00021115038" iyy="0.0070053791" iyz="0.00015348067" izz="0.0055275524"/>
    </inertial>
    <visual><origin xyz="0.0579875 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.115975"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.058" length="0.13"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0.0579875 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.115975"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="left_w1" type="revolute">
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <parent link="left_upper_forearm"/>
    <child link="left_lower_forearm"/>
    <limit lower="-1.57079632679" upper="2.094" effort="15" velocity="4.0"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="left_w1_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="left_w1"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_w1_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="left_wrist">
    <inertial>
      <origin xyz="0.00198 0.00125 0.01855" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.00025289155" ixy="5.75311e-06" ixz="-1.59345e-06" iyy="0.0002688601" iyz="-5.19818e-06" izz="0.0003074118"/>
    </inertial>
    <visual><origin xyz="0 0 0.056775" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.113550"/></geometry><material name="red"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.053" length="0.12"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0 0 0.056775" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.113550"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.045"/></geometry></collision>
  </link>
  <joint name="left_w2" type="revolute">
    <origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <parent link="left_lower_forearm"/>
    <child link="left_wrist"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4.0"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <transmission name="left_w2_tran"><type>transmission_interface/SimpleTransmission</type>
    <joint name="left_w2"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_w2_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <link name="left_hand">
    <inertial>
      <origin xyz="0.01093 0.00042 -0.01532" rpy="0 0 0"/>
      <mass value="0.19"/>
      <inertia ixx="0.00017588" ixy="1.47073e-06" ixz="2.43633e-05" iyy="0.00021166377" iyz="1.72689e-06" izz="0.00023745397"/>
    </inertial>
    <visual><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.020000"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.048" length="0.11"/></geometry><material name="grey"/></visual>
    <!-- the parked arm's two-finger electric gripper, drawn only (the model carries no joint for it) -->
    <visual><origin xyz="0 0 0.035"/><geometry><box size="0.05 0.13 0.03"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 0.045 0.085"/><geometry><box size="0.02 0.012 0.075"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0 -0.045 0.085"/><geometry><box size="0.02 0.012 0.075"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.020000"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <joint name="left_hand" type="fixed">
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
    <parent link="left_wrist"/>
    <child link="left_hand"/>
  </joint>
  <!-- The suction cup: its lip is the end of the gripper cylinder (frame right_suction_tip);
       its vacuum, lip radius and seal are the station config's suction_* fields
       (diagrams/baxter_config.py). -->
  <link name="right_suction_gripper">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00019" ixy="0" ixz="0" iyy="0.00019" iyz="0" izz="6e-05"/>
    </inertial>
    <visual><origin xyz="0 0 0.035" rpy="0 0 0"/><geometry><cylinder radius="0.015" length="0.070000"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0 0 0.074" rpy="0 0 0"/><geometry><cylinder radius="0.022" length="0.012"/></geometry><material name="black"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.028" length="0.07"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.02" length="0.080000"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="right_suction_gripper_fixed" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="right_hand"/>
    <child link="right_suction_gripper"/>
  </joint>
  <link name="right_suction_tip"/>
  <joint name="right_suction_tip_fixed" type="fixed">
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
    <parent link="right_suction_gripper"/>
    <child link="right_suction_tip"/>
  </joint>
  <!-- Links of one arm touch their neighbours by design; the shoulders sit in the torso. -->
  <drake:collision_filter_group name="body">
    <drake:member link="torso"/>
    <drake:member link="pedestal"/>
    <drake:ignored_collision_filter_group name="body"/>
    <drake:ignored_collision_filter_group name="shoulders"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="shoulders">
    <drake:member link="right_upper_shoulder"/>
    <drake:member link="right_lower_shoulder"/>
    <drake:member link="left_upper_shoulder"/>
    <drake:member link="left_lower_shoulder"/>
    <drake:ignored_collision_filter_group name="body"/>
    <drake:ignored_collision_filter_group name="shoulders"/>
  </drake:collision_filter_group>
  <!-- Right arm: links up to two joints apart touch by design (the spheres at the joints, the
       cylinders ending there) and are not checked; links further apart are, so the planner
       keeps the arm clear of itself. The wrist, hand and gripper are welded: one link here. -->
  <drake:collision_filter_group name="right_arm_0">
    <drake:member link="right_upper_shoulder"/>
    <drake:member link="right_lower_shoulder"/>
    <drake:member link="right_upper_elbow"/>
    <drake:ignored_collision_filter_group name="right_arm_0"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="right_arm_1">
    <drake:member link="right_lower_shoulder"/>
    <drake:member link="right_upper_elbow"/>
    <drake:member link="right_lower_elbow"/>
    <drake:ignored_collision_filter_group name="right_arm_1"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="right_arm_2">
    <drake:member link="right_upper_elbow"/>
    <drake:member link="right_lower_elbow"/>
    <drake:member link="right_upper_forearm"/>
    <drake:ignored_collision_filter_group name="right_arm_2"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="right_arm_3">
    <drake:member link="right_lower_elbow"/>
    <drake:member link="right_upper_forearm"/>
    <drake:member link="right_lower_forearm"/>
    <drake:ignored_collision_filter_group name="right_arm_3"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="right_arm_4">
    <drake:member link="right_upper_forearm"/>
    <drake:member link="right_lower_forearm"/>
    <drake:member link="right_wrist"/>
    <drake:member link="right_hand"/>
    <drake:member link="right_suction_gripper"/>
    <drake:ignored_collision_filter_group name="right_arm_4"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="left_arm">
    <drake:member link="left_upper_shoulder"/>
    <drake:member link="left_lower_shoulder"/>
    <drake:member link="left_upper_elbow"/>
    <drake:member link="left_lower_elbow"/>
    <drake:member link="left_upper_forearm"/>
    <drake:member link="left_lower_forearm"/>
    <drake:member link="left_wrist"/>
    <drake:member link="left_hand"/>
    <drake:ignored_collision_filter_group name="left_arm"/>
  </drake:collision_filter_group>
</robot>
