# Interoperability with other DDS implementations (label `interop`). Needs no Vantage
# target: the IDL is checked with Cyclone DDS's idlc when it is installed, skipped
# otherwise (the script exits 77).
add_test(NAME Idl.CompilesWithIdlc
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/idlc_check.sh ${PROJECT_SOURCE_DIR}/idl/vantage.idl)
set_tests_properties(Idl.CompilesWithIdlc PROPERTIES LABELS interop SKIP_RETURN_CODE 77 TIMEOUT 60)

# The ROS 2 types (idl/ros2/) against the ROS 2 message definitions, decoded by another
# implementation of ROS 2's CDR (npm's @foxglove/rosmsg2-serialization; docs/ros2.md).
if(TARGET vantage_dds)
  add_executable(ros2_cdr_samples ros2_cdr_samples.cpp)
  target_link_libraries(ros2_cdr_samples PRIVATE vantage_ros2_mirror nlohmann_json::nlohmann_json)
  vantage_set_warnings(ros2_cdr_samples)
  add_test(NAME Ros2.CdrDecodes
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros2_cdr_check.sh $<TARGET_FILE:ros2_cdr_samples> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/work/Ros2.CdrDecodes)
  set_tests_properties(Ros2.CdrDecodes PROPERTIES LABELS "interop;ros2" SKIP_RETURN_CODE 77 TIMEOUT 60)
endif()

# A second vendor: a Cyclone DDS C program from the ROS 2-layout IDL (idl/ros2, Debian's
# idlc) plays one robot in a run and watches the mirror (Ros2.CycloneRobot, domain 58, docs/ros2.md).
# Built when Cyclone DDS's development files (cyclonedds-dev) are installed.
find_package(CycloneDDS QUIET)
find_program(VANTAGE_IDLC idlc)
if(TARGET vantage_dds AND CycloneDDS_FOUND AND VANTAGE_IDLC)
  set(cyclone_out ${CMAKE_CURRENT_BINARY_DIR}/cyclone_ros2)
  set(cyclone_sources)
  foreach(package builtin_interfaces std_msgs geometry_msgs nav_msgs sensor_msgs visualization_msgs vantage_interfaces)
    list(APPEND cyclone_sources ${cyclone_out}/${package}.c)
    add_custom_command(
      OUTPUT ${cyclone_out}/${package}.c ${cyclone_out}/${package}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_out}
      # case-sensitive: rosidl may name a member like its type but for case (Bearing_ bearing_).
      COMMAND ${VANTAGE_IDLC} -f case-sensitive -I ${PROJECT_SOURCE_DIR}/idl/ros2 -o ${cyclone_out}
              ${PROJECT_SOURCE_DIR}/idl/ros2/${package}.idl
      DEPENDS ${PROJECT_SOURCE_DIR}/idl/ros2/${package}.idl
      COMMENT "Generating Cyclone DDS C types of idl/ros2/${package}.idl (idlc)"
      VERBATIM)
  endforeach()
  add_executable(cyclone_ros2_robot cyclone_ros2_robot.c ${cyclone_sources})
  target_include_directories(cyclone_ros2_robot PRIVATE ${cyclone_out})
  target_link_libraries(cyclone_ros2_robot PRIVATE CycloneDDS::ddsc m)
  target_compile_options(cyclone_ros2_robot PRIVATE -Wall -Wno-unused-parameter)
  add_test(NAME Ros2.CycloneRobot
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_robot.sh $<TARGET_FILE_DIR:vantage> $<TARGET_FILE:cyclone_ros2_robot>
            ${PROJECT_SOURCE_DIR}/tests/integration/scenarios/ros2-two-robots.yaml 58
            ${CMAKE_CURRENT_BINARY_DIR}/work/Ros2.CycloneRobot)
  set_tests_properties(Ros2.CycloneRobot PROPERTIES LABELS "interop;integration;ros2" TIMEOUT 120)
endif()
