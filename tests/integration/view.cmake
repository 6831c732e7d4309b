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
