# vantage_interfaces: the ROS 2 interface package of Vantage's bearing messages, for ROS 2
# users to `colcon build` in their workspace (docs/ros2.md). Not part of Vantage's own build,
# which speaks the same types over plain DDS (idl/ros2/vantage_interfaces.idl).
cmake_minimum_required(VERSION 3.8)
project(vantage_interfaces)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Bearing.msg"
  "msg/BearingArray.msg"
  DEPENDENCIES std_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
