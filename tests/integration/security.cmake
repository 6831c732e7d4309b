# DDS Security tests (docs/protocol.md, "Security"): real processes over DDS, built-in
# localhost-only profile, domains 216..225 (used by no other test; the benchmarks use
# 200..215). Included from tests/integration/CMakeLists.txt (after its `if(NOT TARGET
# vantage_dds)` guard).
#
#   Security.ForgedPlansObeyedWhenUnsecured  the attack: a participant forging well-formed
#       plans for r1 at every step steers r1 on a plain run (the forger is effective).
#   Security.ForgedPlansRejected[Decentralised]  the same on a `vantage run --secure`, with a
#       forger without certificates and one holding agent r2's valid identity: no forged
#       plan applied, the record equals the clean secured run's and the plain run's.
#   test_dds_security  the Bus with DDS Security (missing files named, the GUID prefix of an
#       identity, secured pair vs an outsider, permissions) and the per-robot layout; domains
#       219..225.
set(VANTAGE_SEC_DIR ${CMAKE_CURRENT_LIST_DIR})
set(VANTAGE_SEC_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)

add_executable(test_dds_security ${VANTAGE_SEC_DIR}/test_dds_security.cpp)
target_link_libraries(test_dds_security PRIVATE vantage_dds GTest::gtest_main)
target_compile_definitions(test_dds_security PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vantage_set_warnings(test_dds_security)
gtest_discover_tests(test_dds_security
  DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS "integration;security" TIMEOUT 60)

add_executable(vantage_test_forger ${VANTAGE_SEC_DIR}/forge_plans.cpp)
target_link_libraries(vantage_test_forger PRIVATE vantage_dds)
vantage_set_warnings(vantage_test_forger)

add_test(NAME Security.ForgedPlansObeyedWhenUnsecured
  COMMAND ${VANTAGE_SEC_DIR}/forged_plans.sh $<TARGET_FILE_DIR:vantage> $<TARGET_FILE:vantage_test_forger>
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 216 ${VANTAGE_SEC_WORK}/Security.ForgedPlansObeyedWhenUnsecured
          plain)
add_test(NAME Security.ForgedPlansRejected
  COMMAND ${VANTAGE_SEC_DIR}/forged_plans.sh $<TARGET_FILE_DIR:vantage> $<TARGET_FILE:vantage_test_forger>
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 217 ${VANTAGE_SEC_WORK}/Security.ForgedPlansRejected secure)
add_test(NAME Security.ForgedPlansRejectedDecentralised
  COMMAND ${VANTAGE_SEC_DIR}/forged_plans.sh $<TARGET_FILE_DIR:vantage> $<TARGET_FILE:vantage_test_forger>
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 218
          ${VANTAGE_SEC_WORK}/Security.ForgedPlansRejectedDecentralised secure --mode decentralised)
set_tests_properties(Security.ForgedPlansObeyedWhenUnsecured Security.ForgedPlansRejected
                     Security.ForgedPlansRejectedDecentralised
  PROPERTIES LABELS "integration;dds;security" TIMEOUT 300)
