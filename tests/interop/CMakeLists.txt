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
  target_link_libraries(ros2_cdr_samples PRIVATE vantage_dds nlohmann_json::nlohmann_json)
  vantage_set_warnings(ros2_cdr_samples)
  add_test(NAME Ros2.CdrDecodes
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros2_cdr_check.sh $<TARGET_FILE:ros2_cdr_samples> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/work/Ros2.CdrDecodes)
  set_tests_properties(Ros2.CdrDecodes PROPERTIES LABELS "interop;ros2" SKIP_RETURN_CODE 77 TIMEOUT 60)
endif()
