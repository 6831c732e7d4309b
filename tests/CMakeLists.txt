find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per unit-test file, so a broken file only breaks its own suite.
file(GLOB VANTAGE_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
foreach(source ${VANTAGE_UNIT_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE vantage_core vantage_problems GTest::gtest_main
    nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  vantage_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()
add_subdirectory(interop)

# Component tests: node logic (agent, planner, world) driven through in-memory messages and
# a fake clock, without DDS.
file(GLOB VANTAGE_COMPONENT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/component/test_*.cpp)
foreach(source ${VANTAGE_COMPONENT_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE vantage_cli_lib vantage_problems GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  vantage_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS component)
endforeach()
