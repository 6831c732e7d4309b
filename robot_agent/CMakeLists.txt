# Node logic (no DDS) and, when DDS is built, the vantage_agent process (with the ROS 2
# robot, which needs DDS: src/ros2_robot.cpp) and vantage_ros2_sim.
add_library(vantage_agent_logic STATIC src/agent_node.cpp src/agent_negotiation.cpp src/ros2_gate.cpp)
target_include_directories(vantage_agent_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_agent_logic PUBLIC vantage_io vantage_protocol)
vantage_set_warnings(vantage_agent_logic)

if(VANTAGE_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_executable(vantage_agent main.cpp src/ros2_robot.cpp)
  target_link_libraries(vantage_agent PRIVATE vantage_agent_logic vantage_node_runner vantage_dds vantage_app CLI11::CLI11)
  vantage_set_warnings(vantage_agent)

  add_executable(vantage_ros2_sim ros2_sim.cpp)
  target_link_libraries(vantage_ros2_sim PRIVATE vantage_agent_logic vantage_node_runner vantage_dds vantage_app CLI11::CLI11)
  vantage_set_warnings(vantage_ros2_sim)
endif()
