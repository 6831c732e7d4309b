# ROS 2 robots over plain DDS (docs/ros2.md; label ros2). Domains 50 .. 57 (58: Ros2.CycloneRobot in tests/interop).
set(VANTAGE_ROS2_SCENARIO ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/ros2-two-robots.yaml)
add_test(NAME Ros2.Mission
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros2_mission.sh $<TARGET_FILE_DIR:vantage> ${VANTAGE_ROS2_SCENARIO} 50
          ${CMAKE_CURRENT_BINARY_DIR}/work/Ros2.Mission)
set_tests_properties(Ros2.Mission PROPERTIES LABELS "integration;ros2" TIMEOUT 180)
set(domain 51)
foreach(case sigterm odometry-stops bad-odometry no-odometry lockstep world-lost robot-io-flag)
  string(REPLACE "-" "_" name ${case})
  add_test(NAME Ros2.Fault_${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros2_faults.sh $<TARGET_FILE_DIR:vantage> ${VANTAGE_ROS2_SCENARIO} ${domain}
            ${CMAKE_CURRENT_BINARY_DIR}/work/Ros2.Fault_${name} ${case})
  set_tests_properties(Ros2.Fault_${name} PROPERTIES LABELS "integration;ros2" TIMEOUT 120)
  math(EXPR domain "${domain} + 1")
endforeach()
