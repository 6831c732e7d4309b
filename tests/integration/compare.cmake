# `vantage compare --distributed`: trials rerun over DDS must give the in-process records
# (docs/results.md). Domains 100..109 (2 trials x 5 methods), used by no other test (the map: CMakeLists.txt here).
# Included from tests/integration/CMakeLists.txt (after its `if(NOT TARGET vantage_dds)` guard).
add_test(NAME Compare.Distributed
  COMMAND ${CMAKE_CURRENT_LIST_DIR}/compare_distributed.sh $<TARGET_FILE_DIR:vantage> 100
          ${CMAKE_CURRENT_BINARY_DIR}/work/Compare.Distributed)
set_tests_properties(Compare.Distributed PROPERTIES LABELS "integration;dds" TIMEOUT 300)
