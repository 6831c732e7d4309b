# Integration tests: real DDS participants on loopback (label `integration`). Each test
# uses its own DDS domain (VANTAGE_TEST_DOMAIN_BASE + a per-test index) and a partition
# unique to the test process, so suites may run concurrently.
if(NOT TARGET vantage_dds)
  return()
endif()

# vantage_dds: Bus, profiles, conversion and validation. Own main() (helper modes for the
# kill -9 peer process), so GTest::gtest rather than gtest_main.
add_executable(test_dds_bus test_dds_bus.cpp)
target_link_libraries(test_dds_bus PRIVATE vantage_dds GTest::gtest)
target_compile_definitions(test_dds_bus PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vantage_set_warnings(test_dds_bus)
gtest_discover_tests(test_dds_bus
  DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS integration TIMEOUT 60)
include(${CMAKE_CURRENT_SOURCE_DIR}/runs.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/robustness.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/loss.cmake)
