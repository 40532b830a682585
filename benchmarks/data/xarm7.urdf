<?xml version="1.0" encoding="utf-8"?>
<!-- UFactory xArm 7, kinematics only: links, joints (origin, axis, limit with effort and velocity).
     Source: PyPI package mani-skill 3.0.1 (ManiSkill3, Apache-2.0), file
     mani_skill/assets/robots/xarm7/xarm7.urdf (sha256
     c64a9e686d885fc024bb70ff069171fbd67698a2e5a30a97755581ff5ea9abb1) of the wheel
     mani_skill-3.0.1-py3-none-any.whl; that file names its origin as sapien-sim/xarm7
     (sapien_xarm7/xarm_urdf/xarm_description), i.e. UFactory's xarm_description (xarm_ros, "BSD" in
     its package.xml). Already a plain URDF (no xacro). Meshes, inertia and dynamics removed here;
     every number below is copied unchanged (joint rpy uses the source's rounded 1.5708).
     Chain: base link_base, tip link_eef (= link7, fixed identity). -->
<robot name="xarm7">
  <link name="link_base"/>
  <link name="link1"/>
  <joint name="joint1" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 0.267"/>
    <parent link="link_base"/>
    <child link="link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="50" velocity="3.14"/>
  </joint>
  <link name="link2"/>
  <joint name="joint2" type="revolute">
    <origin rpy="-1.5708 0 0" xyz="0 0 0"/>
    <parent link="link1"/>
    <child link="link2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.059" upper="2.0944" effort="50" velocity="3.14"/>
  </joint>
  <link name="link3"/>
  <joint name="joint3" type="revolute">
    <origin rpy="1.5708 0 0" xyz="0 -0.293 0"/>
    <parent link="link2"/>
    <child link="link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="30" velocity="3.14"/>
  </joint>
  <link name="link4"/>
  <joint name="joint4" type="revolute">
    <origin rpy="1.5708 0 0" xyz="0.0525 0 0"/>
    <parent link="link3"/>
    <child link="link4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.19198" upper="3.927" effort="30" velocity="3.14"/>
  </joint>
  <link name="link5"/>
  <joint name="joint5" type="revolute">
    <origin rpy="1.5708 0 0" xyz="0.0775 -0.3425 0"/>
    <parent link="link4"/>
    <child link="link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="30" velocity="3.14"/>
  </joint>
  <link name="link6"/>
  <joint name="joint6" type="revolute">
    <origin rpy="1.5708 0 0" xyz="0 0 0"/>
    <parent link="link5"/>
    <child link="link6"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.69297" upper="3.14159265359" effort="20" velocity="3.14"/>
  </joint>
  <link name="link7"/>
  <joint name="joint7" type="revolute">
    <origin rpy="-1.5708 0 0" xyz="0.076 0.097 0"/>
    <parent link="link6"/>
    <child link="link7"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="20" velocity="3.14"/>
  </joint>
  <link name="link_eef"/>
  <joint name="joint_eef" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <parent link="link7"/>
    <child link="link_eef"/>
  </joint>
</robot>
