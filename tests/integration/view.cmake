# The run's view (docs/view.md): MCAP files read back by the reference reader (@mcap/core,
# tests/js, installed by deploy/setup.sh). Every Run.* test of runs.cmake reads its run.mcap
# back too (run_and_check.sh, realtime_check.sh); Run.McapDiskFull* are in faults.cmake.
# Domains 20 .. 29.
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
