# The run's view (docs/view.md): MCAP files read back by the reference reader (@mcap/core,
# tests/js, installed by deploy/setup.sh). Every Run.* test of runs.cmake reads its run.mcap
# back too (run_and_check.sh, realtime_check.sh); Run.McapDiskFull* are in faults.cmake.
# Domains 20 .. 29 and 110 .. 117.
#
# View.McapFaults: the checks can fail (a changed chunk, a wrong summary CRC, a file cut
# short, a record that differs), and `vantage export` writes sim's very file, refuses a
# record `vantage check` rejects (exit 2) and a full disk (exit 5). No DDS.
add_test(NAME View.McapFaults
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mcap_faults.sh $<TARGET_FILE_DIR:vantage>
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml ${CMAKE_CURRENT_BINARY_DIR}/work/View.McapFaults)
set_tests_properties(View.McapFaults PROPERTIES LABELS "integration;view" TIMEOUT 120)

if(NOT TARGET vantage_world)
  return()
endif()
# View.Live, View.LiveRealTime: two @foxglove/ws-protocol clients of `vantage run --view`;
# one receives the MCAP file's messages in its order, the other stops reading and its drops
# are counted; the run completes as ever. Domains 22, 23; ports 18722, 18723.
add_test(NAME View.Live
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_view.sh $<TARGET_FILE_DIR:vantage>
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 22 18722 ${CMAKE_CURRENT_BINARY_DIR}/work/View.Live)
add_test(NAME View.LiveRealTime
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_view.sh $<TARGET_FILE_DIR:vantage>
          ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/view-realtime.yaml 23 18723
          ${CMAKE_CURRENT_BINARY_DIR}/work/View.LiveRealTime --realtime)
# View.PortInUse: a taken port is exit 2 at start (vantage run and vantage_world). Domain
# 24, port 18724.
add_test(NAME View.PortInUse
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/view_port_in_use.sh $<TARGET_FILE_DIR:vantage>
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 24 18724 ${CMAKE_CURRENT_BINARY_DIR}/work/View.PortInUse)
set_tests_properties(View.Live View.LiveRealTime View.PortInUse PROPERTIES LABELS "integration;dds;view" TIMEOUT 120)

# View.Join, View.JoinRealTime: vantage_view joins a `vantage run` by domain and run id
# (docs/view.md, "Joining a run: vantage_view"): a viewer started before the run and one that
# joins it in progress serve @foxglove/ws-protocol clients the run's MCAP messages in order;
# a viewer of another run id sees nothing and says so (exit 7); a viewer killed mid-run
# leaves the run as it was (exit 0, record accepted); a stranger's bad feed samples (a
# scenario that is none, another run id, no JSON, an unknown robot) are rejected and counted.
# Domains 110, 111; ports 18810 .. 18813, 18820 .. 18823.
add_executable(vantage_test_view_injector ${CMAKE_CURRENT_SOURCE_DIR}/inject_view_samples.cpp)
target_link_libraries(vantage_test_view_injector PRIVATE vantage_dds)
vantage_set_warnings(vantage_test_view_injector)
add_test(NAME View.Join
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/view_join.sh $<TARGET_FILE_DIR:vantage>
          ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/view-join.yaml 110 18810 ${CMAKE_CURRENT_BINARY_DIR}/work/View.Join)
add_test(NAME View.JoinRealTime
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/view_join.sh $<TARGET_FILE_DIR:vantage>
          ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/view-join-realtime.yaml 111 18820
          ${CMAKE_CURRENT_BINARY_DIR}/work/View.JoinRealTime --realtime)
set_tests_properties(View.Join View.JoinRealTime PROPERTIES LABELS "integration;dds;view" TIMEOUT 180)
