<?xml version="1.0"?>
<!-- Two arms after the Franka Emika Panda on a fixed torso, written by
     robots/make_panda_dual_arm.py from public numbers (sources there). Collision shapes
     are our own primitives. -->
<robot name="panda_dual_arm">
  <link name="base_link">
    <collision><origin xyz="-0.05 0 0.4" rpy="0 0 0"/><geometry>
      <box size="0.3 0.8 0.8"/>
    </geometry></collision>
  </link>
  <link name="r_link0">
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry>
      <cylinder radius="0.07" length="0.1"/>
    </geometry></collision>
  </link>
  <joint name="r_mount" type="fixed">
    <parent link="base_link"/><child link="r_link0"/>
    <origin xyz="0 -0.25 0.8" rpy="0 0 0"/>
  </joint>
  <link name="r_link1">
    <collision><origin xyz="0 0 -0.23" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
    <collision><origin xyz="0 0 -0.14" rpy="0 0 0"/><geometry>
      <cylinder radius="0.06" length="0.18"/>
    </geometry></collision>
    <collision><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
  </link>
  <joint name="r_joint1" type="revolute">
    <parent link="r_link0"/><child link="r_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="r_link2">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
    <collision><origin xyz="0 -0.158 9.674709713e-18" rpy="0 1.570796327 -1.570796327"/><geometry>
      <cylinder radius="0.06" length="0.316"/>
    </geometry></collision>
    <collision><origin xyz="0 -0.316 1.934941943e-17" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
  </link>
  <joint name="r_joint2" type="revolute">
    <parent link="r_link1"/><child link="r_link2"/>
    <origin xyz="0 0 0" rpy="-1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <link name="r_link3">
    <collision><origin xyz="0.04125 0 0" rpy="0 1.570796327 0"/><geometry>
      <cylinder radius="0.06" length="0.0825"/>
    </geometry></collision>
    <collision><origin xyz="0.0825 0 0" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
  </link>
  <joint name="r_joint3" type="revolute">
    <parent link="r_link2"/><child link="r_link3"/>
    <origin xyz="0 -0.316 1.934941943e-17" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="r_link4">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
    <collision><origin xyz="-0.028875 0.1344 8.22962649e-18" rpy="0 1.570796327 1.782423136"/><geometry>
      <cylinder radius="0.06" length="0.2749336329"/>
    </geometry></collision>
    <collision><origin xyz="-0.05775 0.2688 1.645925298e-17" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
  </link>
  <joint name="r_joint4" type="revolute">
    <parent link="r_link3"/><child link="r_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>
  <link name="r_link5">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry>
      <sphere radius="0.05"/>
    </geometry></collision>
  </link>
  <joint name="r_joint5" type="revolute">
    <parent link="r_link4"/><child link="r_link5"/>
    <origin xyz="-0.0825 0.384 2.351321854e-17" rpy="-1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.61"/>
  </joint>
  <link name="r_link6">
    <collision><origin xyz="0.044 0 0" rpy="0 1.570796327 0"/><geometry>
      <cylinder radius="0.05" length="0.088"/>
    </geometry></collision>
    <collision><origin xyz="0.088 0 0" rpy="0 0 0"/><geometry>
      <sphere radius="0.05"/>
    </geometry></collision>
  </link>
  <joint name="r_joint6" type="revolute">
    <parent link="r_link5"/><child link="r_link6"/>
    <origin xyz="0 0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="87" velocity="2.61"/>
  </joint>
  <link name="r_link7">
    <collision><origin xyz="0 0 0.0535" rpy="0 0 0"/><geometry>
      <cylinder radius="0.045" length="0.107"/>
    </geometry></collision>
    <collision><origin xyz="0 0 0.107" rpy="0 0 0"/><geometry>
      <sphere radius="0.045"/>
    </geometry></collision>
  </link>
  <joint name="r_joint7" type="revolute">
    <parent link="r_link6"/><child link="r_link7"/>
    <origin xyz="0.088 0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.61"/>
  </joint>
  <link name="r_hand">
    <collision><origin xyz="0 0 0.029" rpy="0 0 0"/><geometry>
      <box size="0.06 0.2 0.058"/>
    </geometry></collision>
  </link>
  <joint name="r_hand_joint" type="fixed">
    <parent link="r_link7"/><child link="r_hand"/>
    <origin xyz="0 0 0.107" rpy="0 0 -0.7853981634"/>
  </joint>
  <link name="r_tool_frame">
  </link>
  <joint name="r_tool_joint" type="fixed">
    <parent link="r_hand"/><child link="r_tool_frame"/>
    <origin xyz="0 0 0.1034" rpy="0 -1.570796327 0"/>
  </joint>
  <link name="r_finger_l">
    <collision><origin xyz="0 0.0075 0.025" rpy="0 0 0"/><geometry>
      <box size="0.02 0.015 0.05"/>
    </geometry></collision>
  </link>
  <joint name="r_finger_l_joint" type="prismatic">
    <parent link="r_hand"/><child link="r_finger_l"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="87" velocity="0.1"/>
  </joint>
  <link name="r_finger_r">
    <collision><origin xyz="0 -0.0075 0.025" rpy="0 0 0"/><geometry>
      <box size="0.02 0.015 0.05"/>
    </geometry></collision>
  </link>
  <joint name="r_finger_r_joint" type="prismatic">
    <parent link="r_hand"/><child link="r_finger_r"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="87" velocity="0.1"/>
    <mimic joint="r_finger_l_joint" multiplier="1"/>
  </joint>
  <link name="l_link0">
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry>
      <cylinder radius="0.07" length="0.1"/>
    </geometry></collision>
  </link>
  <joint name="l_mount" type="fixed">
    <parent link="base_link"/><child link="l_link0"/>
    <origin xyz="0 0.25 0.8" rpy="0 0 0"/>
  </joint>
  <link name="l_link1">
    <collision><origin xyz="0 0 -0.23" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
    <collision><origin xyz="0 0 -0.14" rpy="0 0 0"/><geometry>
      <cylinder radius="0.06" length="0.18"/>
    </geometry></collision>
    <collision><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
  </link>
  <joint name="l_joint1" type="revolute">
    <parent link="l_link0"/><child link="l_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="l_link2">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
    <collision><origin xyz="0 -0.158 9.674709713e-18" rpy="0 1.570796327 -1.570796327"/><geometry>
      <cylinder radius="0.06" length="0.316"/>
    </geometry></collision>
    <collision><origin xyz="0 -0.316 1.934941943e-17" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
  </link>
  <joint name="l_joint2" type="revolute">
    <parent link="l_link1"/><child link="l_link2"/>
    <origin xyz="0 0 0" rpy="-1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <link name="l_link3">
    <collision><origin xyz="0.04125 0 0" rpy="0 1.570796327 0"/><geometry>
      <cylinder radius="0.06" length="0.0825"/>
    </geometry></collision>
    <collision><origin xyz="0.0825 0 0" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
  </link>
  <joint name="l_joint3" type="revolute">
    <parent link="l_link2"/><child link="l_link3"/>
    <origin xyz="0 -0.316 1.934941943e-17" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="l_link4">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
    <collision><origin xyz="-0.028875 0.1344 8.22962649e-18" rpy="0 1.570796327 1.782423136"/><geometry>
      <cylinder radius="0.06" length="0.2749336329"/>
    </geometry></collision>
    <collision><origin xyz="-0.05775 0.2688 1.645925298e-17" rpy="0 0 0"/><geometry>
      <sphere radius="0.06"/>
    </geometry></collision>
  </link>
  <joint name="l_joint4" type="revolute">
    <parent link="l_link3"/><child link="l_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>
  <link name="l_link5">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry>
      <sphere radius="0.05"/>
    </geometry></collision>
  </link>
  <joint name="l_joint5" type="revolute">
    <parent link="l_link4"/><child link="l_link5"/>
    <origin xyz="-0.0825 0.384 2.351321854e-17" rpy="-1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.61"/>
  </joint>
  <link name="l_link6">
    <collision><origin xyz="0.044 0 0" rpy="0 1.570796327 0"/><geometry>
      <cylinder radius="0.05" length="0.088"/>
    </geometry></collision>
    <collision><origin xyz="0.088 0 0" rpy="0 0 0"/><geometry>
      <sphere radius="0.05"/>
    </geometry></collision>
  </link>
  <joint name="l_joint6" type="revolute">
    <parent link="l_link5"/><child link="l_link6"/>
    <origin xyz="0 0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="87" velocity="2.61"/>
  </joint>
  <link name="l_link7">
    <collision><origin xyz="0 0 0.0535" rpy="0 0 0"/><geometry>
      <cylinder radius="0.045" length="0.107"/>
    </geometry></collision>
    <collision><origin xyz="0 0 0.107" rpy="0 0 0"/><geometry>
      <sphere radius="0.045"/>
    </geometry></collision>
  </link>
  <joint name="l_joint7" type="revolute">
    <parent link="l_link6"/><child link="l_link7"/>
    <origin xyz="0.088 0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.61"/>
  </joint>
  <link name="l_hand">
    <collision><origin xyz="0 0 0.029" rpy="0 0 0"/><geometry>
      <box size="0.06 0.2 0.058"/>
    </geometry></collision>
  </link>
  <joint name="l_hand_joint" type="fixed">
    <parent link="l_link7"/><child link="l_hand"/>
    <origin xyz="0 0 0.107" rpy="0 0 -0.7853981634"/>
  </joint>
  <link name="l_tool_frame">
  </link>
  <joint name="l_tool_joint" type="fixed">
    <parent link="l_hand"/><child link="l_tool_frame"/>
    <origin xyz="0 0 0.1034" rpy="0 -1.570796327 0"/>
  </joint>
  <link name="l_finger_l">
    <collision><origin xyz="0 0.0075 0.025" rpy="0 0 0"/><geometry>
      <box size="0.02 0.015 0.05"/>
    </geometry></collision>
  </link>
  <joint name="l_finger_l_joint" type="prismatic">
    <parent link="l_hand"/><child link="l_finger_l"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="87" velocity="0.1"/>
  </joint>
  <link name="l_finger_r">
    <collision><origin xyz="0 -0.0075 0.025" rpy="0 0 0"/><geometry>
      <box size="0.02 0.015 0.05"/>
    </geometry></collision>
  </link>
  <joint name="l_finger_r_joint" type="prismatic">
    <parent link="l_hand"/><child link="l_finger_r"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="87" velocity="0.1"/>
    <mimic joint="l_finger_l_joint" multiplier="1"/>
  </joint>
</robot>
