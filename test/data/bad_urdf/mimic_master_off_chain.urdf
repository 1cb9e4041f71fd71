<?xml version="1.0"?>
<robot name="mimic">
  <link name="base_link"/><link name="l1"/><link name="tool0"/><link name="s1"/>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="side" type="revolute"><parent link="base_link"/><child link="s1"/><origin xyz="0 1 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="tool0"/><origin xyz="1 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="side" multiplier="1"/></joint>
</robot>
