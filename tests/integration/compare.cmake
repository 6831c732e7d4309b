# `vantage compare --distributed`: trials rerun over DDS must give the in-process records
# (docs/results.md). Domains 100..109 (2 trials x 5 methods) and 30..39 (the paper layout), used by no other test (the map: CMakeLists.txt here).
# Included from tests/integration/CMakeLists.txt (after its `if(NOT TARGET vantage_dds)` guard).
add_test(NAME Compare.Distributed
  COMMAND ${CMAKE_CURRENT_LIST_DIR}/compare_distributed.sh $<TARGET_FILE_DIR:vantage> 100
          ${CMAKE_CURRENT_BINARY_DIR}/work/Compare.Distributed)
set_tests_properties(Compare.Distributed PROPERTIES LABELS "integration;dds" TIMEOUT 300)

# The paper's layout over DDS too (issue 21): its trials, every method (with the unit-free
# SQP), on domains 30..39.
add_test(NAME Compare.DistributedPaperLayout
  COMMAND ${CMAKE_CURRENT_LIST_DIR}/compare_distributed.sh $<TARGET_FILE_DIR:vantage> 30
          ${CMAKE_CURRENT_BINARY_DIR}/work/Compare.DistributedPaperLayout --layout paper)
set_tests_properties(Compare.DistributedPaperLayout PROPERTIES LABELS "integration;dds" TIMEOUT 300)

# `--layout spread,paper`: both layouts beside the paper, and the layout flags it refuses.
add_test(NAME Compare.Layouts
  COMMAND ${CMAKE_CURRENT_LIST_DIR}/compare_layouts.sh $<TARGET_FILE_DIR:vantage>
          ${CMAKE_CURRENT_BINARY_DIR}/work/Compare.Layouts)
set_tests_properties(Compare.Layouts PROPERTIES LABELS "integration" TIMEOUT 300)
