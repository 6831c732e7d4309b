# Integration tests: real DDS participants on loopback (label `integration`). Each test
# uses its own DDS domain (VANTAGE_TEST_DOMAIN_BASE + a per-test index) and a partition
# unique to the test process, so suites may run concurrently.
#
# The domain map (a domain shared by two tests that run at once makes them flaky; keep this
# map true when adding a test):
#    20 ..  29  view.cmake and faults.cmake's Run.McapDiskFull* (20, 21 taken)
#    30 ..  39  compare.cmake (Compare.DistributedPaperLayout)
#    50 ..  57  ros2.cmake (ROS 2 robots); 58 tests/interop (Ros2.CycloneRobot); 59 kept for them
#    60 ..  75  test_dds_bus (VANTAGE_TEST_DOMAIN_BASE + index)
#    76 ..  83  issue 16, real-time records: faults.cmake 76, fault_matrix.cmake 77
#    84 ..  91  issue 16 (h-rt16b): fault_matrix.cmake 84, 85 (a restarted planner takes over
#               in real time, 1 s steps); security.cmake 86, 87 (impostors at the start);
#               faults.cmake 88, 89, 91 (secured losses); 90 kept for them
#   100 .. 109  compare.cmake (Compare.Distributed)
#   110 .. 117  view.cmake (vantage_view: 110, 111 taken)
#   126 .. 131  runs.cmake (8 and 16 robots)
#   140 .. 149  runs.cmake
#   150 .. 179  faults.cmake (150 .. 161, 170, 172 taken); 171 runs.cmake (RealTime.coordinated);
#               fault_matrix.cmake 162 .. 169, 173, 174, 176 .. 178
#   180 .. 199  robustness.cmake; fault_matrix.cmake 188 .. 194
#    40 ..  43  security.cmake (40, 41: the paced secured start), runs.cmake (43: cut-short negotiations)
#    44 ..  45  faults.cmake (an agent that leaves before step 0)
#   200 .. 209  faults.cmake (issue 16's smaller holes: 200 .. 204 taken); the benchmarks
#               (bench/) use 200 .. 215 too: do not run them at the same time as these
#   200 .. 215  the benchmarks (bench/)
#   216 .. 226  security.cmake (test_dds_security: 219 .. 225)
#   loss.cmake and the netns tests: any, each run is inside its own network namespace
if(NOT TARGET vantage_dds)
  return()
endif()

# vantage_dds: Bus, profiles and conversion. Own main() (helper modes for the
# kill -9 peer process), so GTest::gtest rather than gtest_main.
add_executable(test_dds_bus test_dds_bus.cpp)
target_link_libraries(test_dds_bus PRIVATE vantage_dds vantage_cli_lib GTest::gtest)
target_include_directories(test_dds_bus PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_dds_bus PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vantage_set_warnings(test_dds_bus)
gtest_discover_tests(test_dds_bus
  DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS integration TIMEOUT 60)
include(${CMAKE_CURRENT_SOURCE_DIR}/runs.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/robustness.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/faults.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix.cmake)

# Exit codes and messages of every executable on command-line errors (no DDS reached).
add_test(NAME Cli.ExitCodes
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_exit_codes.sh $<TARGET_FILE_DIR:vantage>
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml ${CMAKE_CURRENT_BINARY_DIR}/work/Cli.ExitCodes)
set_tests_properties(Cli.ExitCodes PROPERTIES LABELS "integration;cli" TIMEOUT 60)
include(${CMAKE_CURRENT_SOURCE_DIR}/compare.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/loss.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/security.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/view.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/ros2.cmake)
