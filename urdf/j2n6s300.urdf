<?xml version="1.0"?>
<!-- Kinova Jaco2 6-DOF spherical-wrist-free arm with 3-finger hand (j2n6s300).
     Plain URDF (Debian ships no xacro), written from kinova-ros kinova_description
     (noetic-devel) as summarised in shared/reference/jaco2.md. This file is the single
     source of the arm model: jaco_teach.robot.model parses it for the KDL extension.
     Angles are Kinova's raw joint angles in radians (no offset); candle pose
     [180, 180, 180, 180, 0, 90] deg.
     Inertias are solid cylinders I_perp = m(3r^2+h^2)/12, I_axis = m r^2/2 about the COM,
     reproducing a kinova-ros quirk: the wrist and hand tensors use masses 0.1785 and 0.727 kg
     while the declared masses (used for gravity) are 0.426367 and 0.99 kg.
     Velocity limits: 36 deg/s (joints 1-3), 48 deg/s (joints 4-6).
     Multiples of pi and the degree limits are written to double precision (pi = 3.141592653589793):
     ten digits would move the end effector by about 1e-9 m against the exact model. -->
<robot name="j2n6s300">
  <link name="root"/>
  <joint name="j2n6s300_joint_base" type="fixed">
    <parent link="root"/>
    <child link="j2n6s300_link_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="j2n6s300_link_base">
    <inertial>
      <mass value="0.46784"/>
      <origin xyz="0 0 0.1255" rpy="0 0 0"/>
      <inertia ixx="0.0009512746667" ixy="0" ixz="0" iyy="0.0009512746667" iyz="0" izz="0.000374272"/>
    </inertial>
  </link>
  <link name="j2n6s300_link_1">
    <inertial>
      <mass value="0.7477"/>
      <origin xyz="0 -0.002 -0.0605" rpy="0 0 0"/>
      <inertia ixx="0.001520323333" ixy="0" ixz="0" iyy="0.001520323333" iyz="0" izz="0.00059816"/>
    </inertial>
  </link>
  <link name="j2n6s300_link_2">
    <inertial>
      <mass value="0.99"/>
      <origin xyz="0 -0.2065 -0.01" rpy="0 0 0"/>
      <inertia ixx="0.01050225" ixy="0" ixz="0" iyy="0.000792" iyz="0" izz="0.01050225"/>
    </inertial>
  </link>
  <link name="j2n6s300_link_3">
    <inertial>
      <mass value="0.6763"/>
      <origin xyz="0 0.081 -0.0086" rpy="0 0 0"/>
      <inertia ixx="0.00142023" ixy="0" ixz="0" iyy="0.000304335" iyz="0" izz="0.00142023"/>
    </inertial>
  </link>
  <link name="j2n6s300_link_4">
    <inertial>
      <mass value="0.426367"/>
      <origin xyz="0 -0.037 -0.0642" rpy="0 0 0"/>
      <inertia ixx="7.735e-05" ixy="0" ixz="0" iyy="7.735e-05" iyz="0" izz="0.0001428"/>
    </inertial>
  </link>
  <link name="j2n6s300_link_5">
    <inertial>
      <mass value="0.426367"/>
      <origin xyz="0 -0.037 -0.0642" rpy="0 0 0"/>
      <inertia ixx="7.735e-05" ixy="0" ixz="0" iyy="7.735e-05" iyz="0" izz="0.0001428"/>
    </inertial>
  </link>
  <link name="j2n6s300_link_6">
    <inertial>
      <mass value="0.99"/>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <inertia ixx="0.000345325" ixy="0" ixz="0" iyy="0.000345325" iyz="0" izz="0.0005816"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_1" type="continuous">
    <parent link="j2n6s300_link_base"/>
    <child link="j2n6s300_link_1"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0 0 0.15675" rpy="0 3.141592653589793 0"/>
    <limit velocity="0.6283185307179586" effort="40"/>
  </joint>
  <joint name="j2n6s300_joint_2" type="revolute">
    <parent link="j2n6s300_link_1"/>
    <child link="j2n6s300_link_2"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0 0.0016 -0.11875" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <limit lower="0.8203047484373349" upper="5.462880558742252" velocity="0.6283185307179586" effort="80"/>
  </joint>
  <joint name="j2n6s300_joint_3" type="revolute">
    <parent link="j2n6s300_link_2"/>
    <child link="j2n6s300_link_3"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0 -0.41 0" rpy="0 3.141592653589793 0"/>
    <limit lower="0.33161255787892263" upper="5.951572749300664" velocity="0.6283185307179586" effort="40"/>
  </joint>
  <joint name="j2n6s300_joint_4" type="continuous">
    <parent link="j2n6s300_link_3"/>
    <child link="j2n6s300_link_4"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0 0.2073 -0.0114" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <limit velocity="0.8377580409572782" effort="20"/>
  </joint>
  <joint name="j2n6s300_joint_5" type="continuous">
    <parent link="j2n6s300_link_4"/>
    <child link="j2n6s300_link_5"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0 -0.03703 -0.06414" rpy="1.0471975511965976 0 3.141592653589793"/>
    <limit velocity="0.8377580409572782" effort="20"/>
  </joint>
  <joint name="j2n6s300_joint_6" type="continuous">
    <parent link="j2n6s300_link_5"/>
    <child link="j2n6s300_link_6"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0 -0.03703 -0.06414" rpy="1.0471975511965976 0 3.141592653589793"/>
    <limit velocity="0.8377580409572782" effort="20"/>
  </joint>
  <link name="j2n6s300_end_effector"/>
  <joint name="j2n6s300_joint_end_effector" type="fixed">
    <parent link="j2n6s300_link_6"/>
    <child link="j2n6s300_end_effector"/>
    <origin xyz="0 0 -0.16" rpy="3.141592653589793 0 1.5707963267948966"/>
  </joint>
  <!-- Fingers (approximate mounting from kinova-ros kinova_3fingers; not part of the arm chain). -->
  <link name="j2n6s300_link_finger_1">
    <inertial>
      <mass value="0.01"/>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <inertia ixx="7.89e-07" ixy="0" ixz="0" iyy="7.89e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_finger_1" type="revolute">
    <parent link="j2n6s300_link_6"/>
    <child link="j2n6s300_link_finger_1"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0.00279 0.03126 -0.11467" rpy="-1.5707963267948966 0.6492624817 1.359611486"/>
    <limit lower="0" upper="1.51" velocity="1" effort="2"/>
  </joint>
  <link name="j2n6s300_link_finger_tip_1">
    <inertial>
      <mass value="0.01"/>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <inertia ixx="7.89e-07" ixy="0" ixz="0" iyy="7.89e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_finger_tip_1" type="revolute">
    <parent link="j2n6s300_link_finger_1"/>
    <child link="j2n6s300_link_finger_tip_1"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0.044 -0.003 0" rpy="0 0 0"/>
    <limit lower="0" upper="2" velocity="1" effort="2"/>
  </joint>
  <link name="j2n6s300_link_finger_2">
    <inertial>
      <mass value="0.01"/>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <inertia ixx="7.89e-07" ixy="0" ixz="0" iyy="7.89e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_finger_2" type="revolute">
    <parent link="j2n6s300_link_6"/>
    <child link="j2n6s300_link_finger_2"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0.02226 -0.02707 -0.11482" rpy="-1.5707963267948966 0.6492624817 -1.386140492"/>
    <limit lower="0" upper="1.51" velocity="1" effort="2"/>
  </joint>
  <link name="j2n6s300_link_finger_tip_2">
    <inertial>
      <mass value="0.01"/>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <inertia ixx="7.89e-07" ixy="0" ixz="0" iyy="7.89e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_finger_tip_2" type="revolute">
    <parent link="j2n6s300_link_finger_2"/>
    <child link="j2n6s300_link_finger_tip_2"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0.044 -0.003 0" rpy="0 0 0"/>
    <limit lower="0" upper="2" velocity="1" effort="2"/>
  </joint>
  <link name="j2n6s300_link_finger_3">
    <inertial>
      <mass value="0.01"/>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <inertia ixx="7.89e-07" ixy="0" ixz="0" iyy="7.89e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_finger_3" type="revolute">
    <parent link="j2n6s300_link_6"/>
    <child link="j2n6s300_link_finger_3"/>
    <axis xyz="0 0 1"/>
    <origin xyz="-0.02226 -0.02707 -0.11482" rpy="-1.5707963267948966 0.6492624817 -1.755452162"/>
    <limit lower="0" upper="1.51" velocity="1" effort="2"/>
  </joint>
  <link name="j2n6s300_link_finger_tip_3">
    <inertial>
      <mass value="0.01"/>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <inertia ixx="7.89e-07" ixy="0" ixz="0" iyy="7.89e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_finger_tip_3" type="revolute">
    <parent link="j2n6s300_link_finger_3"/>
    <child link="j2n6s300_link_finger_tip_3"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0.044 -0.003 0" rpy="0 0 0"/>
    <limit lower="0" upper="2" velocity="1" effort="2"/>
  </joint>
</robot>
