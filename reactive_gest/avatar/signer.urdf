<?xml version="1.0"?>
<robot name="signer">
  <!-- The signer of reactive-gest, written for a body height of 1.75 m; the loader scales every -->
  <!-- length by height / 1.75 (the height is read back as the z of top_head at rest). -->
  <!-- Frame: metres, radians, right-handed, z up, the signer faces +y, x to the signer's right. -->
  <!-- Body proportions: Drillis and Contini (1966), as fractions of height H (Winter, Biomechanics -->
  <!-- and Motor Control of Human Movement, fig. 4.1): shoulder joint line 0.818 H, upper arm 0.186 H, -->
  <!-- forearm 0.146 H, hand 0.108 H, chin 0.870 H, eye 0.936 H, chest 0.720 H, hip 0.530 H. -->
  <!-- Hand segments: Buchholz, Armstrong and Goldstein (1992), as fractions of hand length. -->
  <!-- Every arm and hand link is aligned with the world at q = 0 (arms hanging, palms facing the -->
  <!-- thighs, thumbs forward); the palm frame: x = metacarpus (wrist to knuckles), z = out of the palm. -->
  <!-- Limits: the paper's Table 2 (arm) and Table 3 (fingers, signs restored), see docs/avatar.md. -->
  <link name="base"/>
  <link name="torso">
    <visual>
      <geometry><box size="0.3045 0.2275 0.5075"/></geometry>
    </visual>
    <collision>
      <geometry><box size="0.3045 0.2275 0.5075"/></geometry>
    </collision>
  </link>
  <joint name="torso_joint" type="fixed">
    <parent link="base"/>
    <child link="torso"/>
    <origin xyz="0 0 1.18125"/>
  </joint>
  <link name="cranium">
    <visual>
      <geometry><sphere radius="0.1015"/></geometry>
    </visual>
    <collision>
      <geometry><sphere radius="0.1015"/></geometry>
    </collision>
  </link>
  <joint name="cranium_joint" type="fixed">
    <parent link="torso"/>
    <child link="cranium"/>
    <origin xyz="0 0 0.44625"/>
  </joint>
  <!-- Sign-space origin: the centre of the signing space, in front of the lower chest. -->
  <link name="sign_space_origin"/>
  <joint name="sign_space_origin_joint" type="fixed">
    <parent link="torso"/>
    <child link="sign_space_origin"/>
    <origin xyz="0 0.245 0.11375"/>
  </joint>
  <!-- The 17 body locations (paired ones on both sides); each frame's z axis is the outward -->
  <!-- normal of the skin there, the direction from which a hand approaches it. -->
  <link name="top_head"/>
  <joint name="top_head_joint" type="fixed">
    <parent link="cranium"/>
    <child link="top_head"/>
    <origin xyz="0 0 0.1225" rpy="0 0 -1.570796326795"/>
  </joint>
  <link name="head"/>
  <joint name="head_joint" type="fixed">
    <parent link="cranium"/>
    <child link="head"/>
    <origin xyz="0 0.0525 0.09625" rpy="0.643501108793 0 3.14159265359"/>
  </joint>
  <link name="forehead"/>
  <joint name="forehead_joint" type="fixed">
    <parent link="cranium"/>
    <child link="forehead"/>
    <origin xyz="0 0.091 0.04375" rpy="1.26491745539 0 3.14159265359"/>
  </joint>
  <link name="nose"/>
  <joint name="nose_joint" type="fixed">
    <parent link="cranium"/>
    <child link="nose"/>
    <origin xyz="0 0.112 -0.02625" rpy="1.570796326795 0 3.14159265359"/>
  </joint>
  <link name="mouth"/>
  <joint name="mouth_joint" type="fixed">
    <parent link="cranium"/>
    <child link="mouth"/>
    <origin xyz="0 0.0945 -0.0735" rpy="1.570796326795 0 3.14159265359"/>
  </joint>
  <link name="chin"/>
  <joint name="chin_joint" type="fixed">
    <parent link="cranium"/>
    <child link="chin"/>
    <origin xyz="0 0.08225 -0.105" rpy="2.356194490192 0 3.14159265359"/>
  </joint>
  <link name="eye_left"/>
  <joint name="eye_left_joint" type="fixed">
    <parent link="cranium"/>
    <child link="eye_left"/>
    <origin xyz="-0.0315 0.0875 0.0105" rpy="1.570796326795 0 3.14159265359"/>
  </joint>
  <link name="eye_right"/>
  <joint name="eye_right_joint" type="fixed">
    <parent link="cranium"/>
    <child link="eye_right"/>
    <origin xyz="0.0315 0.0875 0.0105" rpy="1.570796326795 0 3.14159265359"/>
  </joint>
  <link name="cheek_left"/>
  <joint name="cheek_left_joint" type="fixed">
    <parent link="cranium"/>
    <child link="cheek_left"/>
    <origin xyz="-0.0525 0.07875 -0.04375" rpy="1.570796326795 0 -2.609868586331"/>
  </joint>
  <link name="cheek_right"/>
  <joint name="cheek_right_joint" type="fixed">
    <parent link="cranium"/>
    <child link="cheek_right"/>
    <origin xyz="0.0525 0.07875 -0.04375" rpy="1.570796326795 0 2.609868586331"/>
  </joint>
  <link name="temple_left"/>
  <joint name="temple_left_joint" type="fixed">
    <parent link="cranium"/>
    <child link="temple_left"/>
    <origin xyz="-0.07 0.0525 0.02625" rpy="1.570796326795 0 -1.8766751982"/>
  </joint>
  <link name="temple_right"/>
  <joint name="temple_right_joint" type="fixed">
    <parent link="cranium"/>
    <child link="temple_right"/>
    <origin xyz="0.07 0.0525 0.02625" rpy="1.570796326795 0 1.8766751982"/>
  </joint>
  <link name="ear_left"/>
  <joint name="ear_left_joint" type="fixed">
    <parent link="cranium"/>
    <child link="ear_left"/>
    <origin xyz="-0.07875 0 -0.00875" rpy="1.570796326795 0 -1.570796326795"/>
  </joint>
  <link name="ear_right"/>
  <joint name="ear_right_joint" type="fixed">
    <parent link="cranium"/>
    <child link="ear_right"/>
    <origin xyz="0.07875 0 -0.00875" rpy="1.570796326795 0 1.570796326795"/>
  </joint>
  <link name="chest"/>
  <joint name="chest_joint" type="fixed">
    <parent link="torso"/>
    <child link="chest"/>
    <origin xyz="0 0.11375 0.07875" rpy="1.570796326795 0 3.14159265359"/>
  </joint>
  <link name="shoulder_left"/>
  <joint name="shoulder_left_joint" type="fixed">
    <parent link="torso"/>
    <child link="shoulder_left"/>
    <origin xyz="-0.18375 0.035 0.2975" rpy="0.629839533948 0 -2.601173153319"/>
  </joint>
  <link name="shoulder_right"/>
  <joint name="shoulder_right_joint" type="fixed">
    <parent link="torso"/>
    <child link="shoulder_right"/>
    <origin xyz="0.18375 0.035 0.2975" rpy="0.629839533948 0 2.601173153319"/>
  </joint>
  <!-- The right arm: shoulder 3, elbow 2, wrist 2 (Table 2). -->
  <link name="right_shoulder"/>
  <joint name="right_shoulder_joint" type="fixed">
    <parent link="torso"/>
    <child link="right_shoulder"/>
    <origin xyz="0.18375 0 0.25025"/>
  </joint>
  <link name="right_shoulder_1"/>
  <joint name="right_shoulder_flexion" type="revolute">
    <parent link="right_shoulder"/>
    <child link="right_shoulder_1"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.174532925199" upper="3.14159265359" effort="10" velocity="10"/>
  </joint>
  <link name="right_shoulder_2"/>
  <joint name="right_shoulder_abduction" type="revolute">
    <parent link="right_shoulder_1"/>
    <child link="right_shoulder_2"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.174532925199" upper="1.919862177194" effort="10" velocity="10"/>
  </joint>
  <link name="right_upper_arm"/>
  <joint name="right_shoulder_rotation" type="revolute">
    <parent link="right_shoulder_2"/>
    <child link="right_upper_arm"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.745329251994" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <link name="right_elbow"/>
  <joint name="right_elbow_flexion" type="revolute">
    <parent link="right_upper_arm"/>
    <child link="right_elbow"/>
    <origin xyz="0 0 -0.3255"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.96705972839" effort="10" velocity="10"/>
  </joint>
  <link name="right_forearm"/>
  <joint name="right_forearm_rotation" type="revolute">
    <parent link="right_elbow"/>
    <child link="right_forearm"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.14159265359" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <link name="right_wrist"/>
  <joint name="right_wrist_flexion" type="revolute">
    <parent link="right_forearm"/>
    <child link="right_wrist"/>
    <origin xyz="0 0 -0.2555"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.349065850399" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <link name="right_hand"/>
  <joint name="right_wrist_deviation" type="revolute">
    <parent link="right_wrist"/>
    <child link="right_hand"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523598775598" upper="0.349065850399" effort="10" velocity="10"/>
  </joint>
  <!-- Locations on the right arm, touched by the other hand. -->
  <link name="arm_right"/>
  <joint name="arm_right_joint" type="fixed">
    <parent link="right_upper_arm"/>
    <child link="arm_right"/>
    <origin xyz="0.042 0 -0.16275" rpy="1.570796326795 0 1.570796326795"/>
  </joint>
  <link name="elbow_right"/>
  <joint name="elbow_right_joint" type="fixed">
    <parent link="right_upper_arm"/>
    <child link="elbow_right"/>
    <origin xyz="0 -0.0385 -0.3255" rpy="1.570796326795 0 0"/>
  </joint>
  <link name="forearm_right"/>
  <joint name="forearm_right_joint" type="fixed">
    <parent link="right_forearm"/>
    <child link="forearm_right"/>
    <origin xyz="0.0315 0 -0.12775" rpy="1.570796326795 0 1.570796326795"/>
  </joint>
  <link name="wrist_right"/>
  <joint name="wrist_right_joint" type="fixed">
    <parent link="right_forearm"/>
    <child link="wrist_right"/>
    <origin xyz="0.0245 0 -0.2205" rpy="1.570796326795 0 1.570796326795"/>
  </joint>
  <link name="hand_right"/>
  <joint name="hand_right_joint" type="fixed">
    <parent link="right_hand"/>
    <child link="hand_right"/>
    <origin xyz="0.014175 0 -0.0420525" rpy="1.570796326795 0 1.570796326795"/>
  </joint>
  <!-- The right palm centre; x = metacarpus, z = out of the palm; the box is the palm. -->
  <link name="right_palm">
    <visual>
      <geometry><box size="0.084105 0.0567 0.02835"/></geometry>
    </visual>
    <collision>
      <geometry><box size="0.084105 0.0567 0.02835"/></geometry>
    </collision>
  </link>
  <joint name="right_palm_joint" type="fixed">
    <parent link="right_hand"/>
    <child link="right_palm"/>
    <origin xyz="0 0 -0.0420525" rpy="-3.14159265359 1.570796326795 0"/>
  </joint>
  <!-- The right hand: five fingers of 4 joints, the last coupled to the third (theta3 = 2/3 theta2). -->
  <link name="right_thumb_base"/>
  <joint name="right_thumb_base_joint" type="fixed">
    <parent link="right_hand"/>
    <child link="right_thumb_base"/>
    <origin xyz="-0.01134 0.02268 -0.02268" rpy="0 -0.698131700798 1.570796326795"/>
  </joint>
  <link name="right_thumb_knuckle"/>
  <link name="right_thumb_proximal"/>
  <link name="right_thumb_middle"/>
  <link name="right_thumb_distal"/>
  <link name="right_thumb_tip"/>
  <joint name="right_thumb_abduction" type="revolute">
    <parent link="right_thumb_base"/>
    <child link="right_thumb_knuckle"/>
    <origin xyz="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1.047197551197" upper="0" effort="10" velocity="10"/>
  </joint>
  <joint name="right_thumb_flexion1" type="revolute">
    <parent link="right_thumb_knuckle"/>
    <child link="right_thumb_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.785398163397" effort="10" velocity="10"/>
  </joint>
  <joint name="right_thumb_flexion2" type="revolute">
    <parent link="right_thumb_proximal"/>
    <child link="right_thumb_middle"/>
    <origin xyz="0 0 -0.047439"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="right_thumb_flexion3" type="revolute">
    <parent link="right_thumb_middle"/>
    <child link="right_thumb_distal"/>
    <origin xyz="0 0 -0.037044"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
    <mimic joint="right_thumb_flexion2" multiplier="0.666666666667" offset="0"/>
  </joint>
  <joint name="right_thumb_tip_joint" type="fixed">
    <parent link="right_thumb_distal"/>
    <child link="right_thumb_tip"/>
    <origin xyz="0 0 -0.029862"/>
  </joint>
  <link name="right_index_knuckle"/>
  <link name="right_index_proximal"/>
  <link name="right_index_middle"/>
  <link name="right_index_distal"/>
  <link name="right_index_tip"/>
  <joint name="right_index_abduction" type="revolute">
    <parent link="right_hand"/>
    <child link="right_index_knuckle"/>
    <origin xyz="0 0.02457 -0.082215"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.523598775598" upper="0.261799387799" effort="10" velocity="10"/>
  </joint>
  <joint name="right_index_flexion1" type="revolute">
    <parent link="right_index_knuckle"/>
    <child link="right_index_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="right_index_flexion2" type="revolute">
    <parent link="right_index_proximal"/>
    <child link="right_index_middle"/>
    <origin xyz="0 0 -0.050085"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="right_index_flexion3" type="revolute">
    <parent link="right_index_middle"/>
    <child link="right_index_distal"/>
    <origin xyz="0 0 -0.027027"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
    <mimic joint="right_index_flexion2" multiplier="0.666666666667" offset="0"/>
  </joint>
  <joint name="right_index_tip_joint" type="fixed">
    <parent link="right_index_distal"/>
    <child link="right_index_tip"/>
    <origin xyz="0 0 -0.018333"/>
  </joint>
  <link name="right_middle_knuckle"/>
  <link name="right_middle_proximal"/>
  <link name="right_middle_middle"/>
  <link name="right_middle_distal"/>
  <link name="right_middle_tip"/>
  <joint name="right_middle_abduction" type="revolute">
    <parent link="right_hand"/>
    <child link="right_middle_knuckle"/>
    <origin xyz="0 0.008505 -0.084105"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.523598775598" upper="0.261799387799" effort="10" velocity="10"/>
  </joint>
  <joint name="right_middle_flexion1" type="revolute">
    <parent link="right_middle_knuckle"/>
    <child link="right_middle_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="right_middle_flexion2" type="revolute">
    <parent link="right_middle_proximal"/>
    <child link="right_middle_middle"/>
    <origin xyz="0 0 -0.052353"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="right_middle_flexion3" type="revolute">
    <parent link="right_middle_middle"/>
    <child link="right_middle_distal"/>
    <origin xyz="0 0 -0.03213"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
    <mimic joint="right_middle_flexion2" multiplier="0.666666666667" offset="0"/>
  </joint>
  <joint name="right_middle_tip_joint" type="fixed">
    <parent link="right_middle_distal"/>
    <child link="right_middle_tip"/>
    <origin xyz="0 0 -0.020412"/>
  </joint>
  <link name="right_ring_knuckle"/>
  <link name="right_ring_proximal"/>
  <link name="right_ring_middle"/>
  <link name="right_ring_distal"/>
  <link name="right_ring_tip"/>
  <joint name="right_ring_abduction" type="revolute">
    <parent link="right_hand"/>
    <child link="right_ring_knuckle"/>
    <origin xyz="0 -0.008505 -0.080325"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523598775598" upper="0.261799387799" effort="10" velocity="10"/>
  </joint>
  <joint name="right_ring_flexion1" type="revolute">
    <parent link="right_ring_knuckle"/>
    <child link="right_ring_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="right_ring_flexion2" type="revolute">
    <parent link="right_ring_proximal"/>
    <child link="right_ring_middle"/>
    <origin xyz="0 0 -0.048951"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="right_ring_flexion3" type="revolute">
    <parent link="right_ring_middle"/>
    <child link="right_ring_distal"/>
    <origin xyz="0 0 -0.031185"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
    <mimic joint="right_ring_flexion2" multiplier="0.666666666667" offset="0"/>
  </joint>
  <joint name="right_ring_tip_joint" type="fixed">
    <parent link="right_ring_distal"/>
    <child link="right_ring_tip"/>
    <origin xyz="0 0 -0.020223"/>
  </joint>
  <link name="right_little_knuckle"/>
  <link name="right_little_proximal"/>
  <link name="right_little_middle"/>
  <link name="right_little_distal"/>
  <link name="right_little_tip"/>
  <joint name="right_little_abduction" type="revolute">
    <parent link="right_hand"/>
    <child link="right_little_knuckle"/>
    <origin xyz="0 -0.023625 -0.074655"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523598775598" upper="0.261799387799" effort="10" velocity="10"/>
  </joint>
  <joint name="right_little_flexion1" type="revolute">
    <parent link="right_little_knuckle"/>
    <child link="right_little_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="right_little_flexion2" type="revolute">
    <parent link="right_little_proximal"/>
    <child link="right_little_middle"/>
    <origin xyz="0 0 -0.038934"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="right_little_flexion3" type="revolute">
    <parent link="right_little_middle"/>
    <child link="right_little_distal"/>
    <origin xyz="0 0 -0.022113"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
    <mimic joint="right_little_flexion2" multiplier="0.666666666667" offset="0"/>
  </joint>
  <joint name="right_little_tip_joint" type="fixed">
    <parent link="right_little_distal"/>
    <child link="right_little_tip"/>
    <origin xyz="0 0 -0.017577"/>
  </joint>
  <!-- The left arm: shoulder 3, elbow 2, wrist 2 (Table 2). -->
  <link name="left_shoulder"/>
  <joint name="left_shoulder_joint" type="fixed">
    <parent link="torso"/>
    <child link="left_shoulder"/>
    <origin xyz="-0.18375 0 0.25025"/>
  </joint>
  <link name="left_shoulder_1"/>
  <joint name="left_shoulder_flexion" type="revolute">
    <parent link="left_shoulder"/>
    <child link="left_shoulder_1"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.174532925199" upper="3.14159265359" effort="10" velocity="10"/>
  </joint>
  <link name="left_shoulder_2"/>
  <joint name="left_shoulder_abduction" type="revolute">
    <parent link="left_shoulder_1"/>
    <child link="left_shoulder_2"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174532925199" upper="1.919862177194" effort="10" velocity="10"/>
  </joint>
  <link name="left_upper_arm"/>
  <joint name="left_shoulder_rotation" type="revolute">
    <parent link="left_shoulder_2"/>
    <child link="left_upper_arm"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.745329251994" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <link name="left_elbow"/>
  <joint name="left_elbow_flexion" type="revolute">
    <parent link="left_upper_arm"/>
    <child link="left_elbow"/>
    <origin xyz="0 0 -0.3255"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.96705972839" effort="10" velocity="10"/>
  </joint>
  <link name="left_forearm"/>
  <joint name="left_forearm_rotation" type="revolute">
    <parent link="left_elbow"/>
    <child link="left_forearm"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265359" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <link name="left_wrist"/>
  <joint name="left_wrist_flexion" type="revolute">
    <parent link="left_forearm"/>
    <child link="left_wrist"/>
    <origin xyz="0 0 -0.2555"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.349065850399" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <link name="left_hand"/>
  <joint name="left_wrist_deviation" type="revolute">
    <parent link="left_wrist"/>
    <child link="left_hand"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523598775598" upper="0.349065850399" effort="10" velocity="10"/>
  </joint>
  <!-- Locations on the left arm, touched by the other hand. -->
  <link name="arm_left"/>
  <joint name="arm_left_joint" type="fixed">
    <parent link="left_upper_arm"/>
    <child link="arm_left"/>
    <origin xyz="-0.042 0 -0.16275" rpy="1.570796326795 0 -1.570796326795"/>
  </joint>
  <link name="elbow_left"/>
  <joint name="elbow_left_joint" type="fixed">
    <parent link="left_upper_arm"/>
    <child link="elbow_left"/>
    <origin xyz="0 -0.0385 -0.3255" rpy="1.570796326795 0 0"/>
  </joint>
  <link name="forearm_left"/>
  <joint name="forearm_left_joint" type="fixed">
    <parent link="left_forearm"/>
    <child link="forearm_left"/>
    <origin xyz="-0.0315 0 -0.12775" rpy="1.570796326795 0 -1.570796326795"/>
  </joint>
  <link name="wrist_left"/>
  <joint name="wrist_left_joint" type="fixed">
    <parent link="left_forearm"/>
    <child link="wrist_left"/>
    <origin xyz="-0.0245 0 -0.2205" rpy="1.570796326795 0 -1.570796326795"/>
  </joint>
  <link name="hand_left"/>
  <joint name="hand_left_joint" type="fixed">
    <parent link="left_hand"/>
    <child link="hand_left"/>
    <origin xyz="-0.014175 0 -0.0420525" rpy="1.570796326795 0 -1.570796326795"/>
  </joint>
  <!-- The left palm centre; x = metacarpus, z = out of the palm; the box is the palm. -->
  <link name="left_palm">
    <visual>
      <geometry><box size="0.084105 0.0567 0.02835"/></geometry>
    </visual>
    <collision>
      <geometry><box size="0.084105 0.0567 0.02835"/></geometry>
    </collision>
  </link>
  <joint name="left_palm_joint" type="fixed">
    <parent link="left_hand"/>
    <child link="left_palm"/>
    <origin xyz="0 0 -0.0420525" rpy="0 1.570796326795 0"/>
  </joint>
  <!-- The left hand: five fingers of 4 joints, the last coupled to the third (theta3 = 2/3 theta2). -->
  <link name="left_thumb_base"/>
  <joint name="left_thumb_base_joint" type="fixed">
    <parent link="left_hand"/>
    <child link="left_thumb_base"/>
    <origin xyz="0.01134 0.02268 -0.02268" rpy="0 0.698131700798 -1.570796326795"/>
  </joint>
  <link name="left_thumb_knuckle"/>
  <link name="left_thumb_proximal"/>
  <link name="left_thumb_middle"/>
  <link name="left_thumb_distal"/>
  <link name="left_thumb_tip"/>
  <joint name="left_thumb_abduction" type="revolute">
    <parent link="left_thumb_base"/>
    <child link="left_thumb_knuckle"/>
    <origin xyz="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1.047197551197" upper="0" effort="10" velocity="10"/>
  </joint>
  <joint name="left_thumb_flexion1" type="revolute">
    <parent link="left_thumb_knuckle"/>
    <child link="left_thumb_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163397" effort="10" velocity="10"/>
  </joint>
  <joint name="left_thumb_flexion2" type="revolute">
    <parent link="left_thumb_proximal"/>
    <child link="left_thumb_middle"/>
    <origin xyz="0 0 -0.047439"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="left_thumb_flexion3" type="revolute">
    <parent link="left_thumb_middle"/>
    <child link="left_thumb_distal"/>
    <origin xyz="0 0 -0.037044"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
    <mimic joint="left_thumb_flexion2" multiplier="0.666666666667" offset="0"/>
  </joint>
  <joint name="left_thumb_tip_joint" type="fixed">
    <parent link="left_thumb_distal"/>
    <child link="left_thumb_tip"/>
    <origin xyz="0 0 -0.029862"/>
  </joint>
  <link name="left_index_knuckle"/>
  <link name="left_index_proximal"/>
  <link name="left_index_middle"/>
  <link name="left_index_distal"/>
  <link name="left_index_tip"/>
  <joint name="left_index_abduction" type="revolute">
    <parent link="left_hand"/>
    <child link="left_index_knuckle"/>
    <origin xyz="0 0.02457 -0.082215"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.523598775598" upper="0.261799387799" effort="10" velocity="10"/>
  </joint>
  <joint name="left_index_flexion1" type="revolute">
    <parent link="left_index_knuckle"/>
    <child link="left_index_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="left_index_flexion2" type="revolute">
    <parent link="left_index_proximal"/>
    <child link="left_index_middle"/>
    <origin xyz="0 0 -0.050085"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="left_index_flexion3" type="revolute">
    <parent link="left_index_middle"/>
    <child link="left_index_distal"/>
    <origin xyz="0 0 -0.027027"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
    <mimic joint="left_index_flexion2" multiplier="0.666666666667" offset="0"/>
  </joint>
  <joint name="left_index_tip_joint" type="fixed">
    <parent link="left_index_distal"/>
    <child link="left_index_tip"/>
    <origin xyz="0 0 -0.018333"/>
  </joint>
  <link name="left_middle_knuckle"/>
  <link name="left_middle_proximal"/>
  <link name="left_middle_middle"/>
  <link name="left_middle_distal"/>
  <link name="left_middle_tip"/>
  <joint name="left_middle_abduction" type="revolute">
    <parent link="left_hand"/>
    <child link="left_middle_knuckle"/>
    <origin xyz="0 0.008505 -0.084105"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.523598775598" upper="0.261799387799" effort="10" velocity="10"/>
  </joint>
  <joint name="left_middle_flexion1" type="revolute">
    <parent link="left_middle_knuckle"/>
    <child link="left_middle_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="left_middle_flexion2" type="revolute">
    <parent link="left_middle_proximal"/>
    <child link="left_middle_middle"/>
    <origin xyz="0 0 -0.052353"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="left_middle_flexion3" type="revolute">
    <parent link="left_middle_middle"/>
    <child link="left_middle_distal"/>
    <origin xyz="0 0 -0.03213"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
    <mimic joint="left_middle_flexion2" multiplier="0.666666666667" offset="0"/>
  </joint>
  <joint name="left_middle_tip_joint" type="fixed">
    <parent link="left_middle_distal"/>
    <child link="left_middle_tip"/>
    <origin xyz="0 0 -0.020412"/>
  </joint>
  <link name="left_ring_knuckle"/>
  <link name="left_ring_proximal"/>
  <link name="left_ring_middle"/>
  <link name="left_ring_distal"/>
  <link name="left_ring_tip"/>
  <joint name="left_ring_abduction" type="revolute">
    <parent link="left_hand"/>
    <child link="left_ring_knuckle"/>
    <origin xyz="0 -0.008505 -0.080325"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523598775598" upper="0.261799387799" effort="10" velocity="10"/>
  </joint>
  <joint name="left_ring_flexion1" type="revolute">
    <parent link="left_ring_knuckle"/>
    <child link="left_ring_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="left_ring_flexion2" type="revolute">
    <parent link="left_ring_proximal"/>
    <child link="left_ring_middle"/>
    <origin xyz="0 0 -0.048951"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="left_ring_flexion3" type="revolute">
    <parent link="left_ring_middle"/>
    <child link="left_ring_distal"/>
    <origin xyz="0 0 -0.031185"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
    <mimic joint="left_ring_flexion2" multiplier="0.666666666667" offset="0"/>
  </joint>
  <joint name="left_ring_tip_joint" type="fixed">
    <parent link="left_ring_distal"/>
    <child link="left_ring_tip"/>
    <origin xyz="0 0 -0.020223"/>
  </joint>
  <link name="left_little_knuckle"/>
  <link name="left_little_proximal"/>
  <link name="left_little_middle"/>
  <link name="left_little_distal"/>
  <link name="left_little_tip"/>
  <joint name="left_little_abduction" type="revolute">
    <parent link="left_hand"/>
    <child link="left_little_knuckle"/>
    <origin xyz="0 -0.023625 -0.074655"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523598775598" upper="0.261799387799" effort="10" velocity="10"/>
  </joint>
  <joint name="left_little_flexion1" type="revolute">
    <parent link="left_little_knuckle"/>
    <child link="left_little_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="left_little_flexion2" type="revolute">
    <parent link="left_little_proximal"/>
    <child link="left_little_middle"/>
    <origin xyz="0 0 -0.038934"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
  </joint>
  <joint name="left_little_flexion3" type="revolute">
    <parent link="left_little_middle"/>
    <child link="left_little_distal"/>
    <origin xyz="0 0 -0.022113"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.570796326795" effort="10" velocity="10"/>
    <mimic joint="left_little_flexion2" multiplier="0.666666666667" offset="0"/>
  </joint>
  <joint name="left_little_tip_joint" type="fixed">
    <parent link="left_little_distal"/>
    <child link="left_little_tip"/>
    <origin xyz="0 0 -0.017577"/>
  </joint>
</robot>
