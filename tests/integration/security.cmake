# DDS Security tests (docs/protocol.md, "Security"): real processes over DDS, built-in
# localhost-only profile, domains 216..225, 227, 228 (used by no other test; the benchmarks use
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
# The transport filter's parsing (a private header of the DDS layer).
target_include_directories(test_dds_security PRIVATE ${PROJECT_SOURCE_DIR}/common/dds/src)
vantage_set_warnings(test_dds_security)
gtest_discover_tests(test_dds_security
  DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS "integration;security" TIMEOUT 60)

add_executable(vantage_test_forger ${VANTAGE_SEC_DIR}/forge_plans.cpp)
target_link_libraries(vantage_test_forger PRIVATE vantage_dds vantage_app CLI11::CLI11)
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

# Across hosts: every process in a network namespace of its own (veth pairs to a bridge, a
# private /dev/shm each, the shipped udp-multihost.xml profile, no route off the machine).
# Root only (label netns); where namespaces are forbidden the script exits 77: SKIP. The
# namespaces isolate the runs from each other and from every other test, so they share
# domain 226.
foreach(mode centralised decentralised)
  foreach(kind plain secure)
    string(SUBSTRING ${mode} 0 1 initial)
    string(TOUPPER ${initial} initial)
    string(SUBSTRING ${mode} 1 -1 rest)
    set(name MultiHost.${initial}${rest})
    set(labels "integration;dds;netns")
    if(kind STREQUAL secure)
      string(APPEND name Secure)
      list(APPEND labels security)
    endif()
    add_test(NAME ${name}
      COMMAND ${VANTAGE_SEC_DIR}/multihost_netns.sh $<TARGET_FILE_DIR:vantage>
              ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 226 ${VANTAGE_SEC_WORK}/${name} ${mode} ${kind})
    set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT 180 SKIP_RETURN_CODE 77)
  endforeach()
endforeach()

add_executable(vantage_test_impostor ${VANTAGE_SEC_DIR}/impostor.cpp)
target_link_libraries(vantage_test_impostor PRIVATE vantage_dds vantage_app CLI11::CLI11)
vantage_set_warnings(vantage_test_impostor)

# An unauthenticated participant posing as the world, the planner or agent r1 (its name and
# GUID prefix copied), before the run and leaving mid-run: the secured run completes with
# every line, lockstep and real time (tests/integration/impostor.sh). Domains 227, 228.
add_test(NAME Security.ImpostorLockstep
  COMMAND ${VANTAGE_SEC_DIR}/impostor.sh $<TARGET_FILE_DIR:vantage> $<TARGET_FILE:vantage_test_impostor>
          ${VANTAGE_SEC_DIR}/scenarios/default-impostor.yaml 227 ${VANTAGE_SEC_WORK}/Security.ImpostorLockstep)
add_test(NAME Security.ImpostorRealtime
  COMMAND ${VANTAGE_SEC_DIR}/impostor.sh $<TARGET_FILE_DIR:vantage> $<TARGET_FILE:vantage_test_impostor>
          ${VANTAGE_SEC_DIR}/scenarios/default-impostor.yaml 228 ${VANTAGE_SEC_WORK}/Security.ImpostorRealtime
          --realtime)
set_tests_properties(Security.ImpostorLockstep Security.ImpostorRealtime
  PROPERTIES LABELS "integration;dds;security" TIMEOUT 300)
# The same with the world's whole GUID prefix taken at its first announcement, before the
# others start (paced start): a secured process drops announcements without DDS Security, so
# Fast DDS only ever meets the real world under that GUID. Domains 86, 87.
add_test(NAME Security.ImpostorFullGuidAtStartLockstep
  COMMAND ${CMAKE_COMMAND} -E env IMPOSTOR_CASES=world-full-before
          ${VANTAGE_SEC_DIR}/impostor.sh $<TARGET_FILE_DIR:vantage> $<TARGET_FILE:vantage_test_impostor>
          ${VANTAGE_SEC_DIR}/scenarios/default-impostor.yaml 86 ${VANTAGE_SEC_WORK}/Security.ImpostorFullGuidAtStartLockstep)
add_test(NAME Security.ImpostorFullGuidAtStartRealtime
  COMMAND ${CMAKE_COMMAND} -E env IMPOSTOR_CASES=world-full-before
          ${VANTAGE_SEC_DIR}/impostor.sh $<TARGET_FILE_DIR:vantage> $<TARGET_FILE:vantage_test_impostor>
          ${VANTAGE_SEC_DIR}/scenarios/default-impostor.yaml 87 ${VANTAGE_SEC_WORK}/Security.ImpostorFullGuidAtStartRealtime
          --realtime)
set_tests_properties(Security.ImpostorFullGuidAtStartLockstep Security.ImpostorFullGuidAtStartRealtime
  PROPERTIES LABELS "integration;dds;security" TIMEOUT 200)

# A secured run's paced start (tests/integration/paced_start.sh): each process starts once the
# one before it authenticated every earlier one; coordinated, 4 robots, lockstep and real
# time. Domains 40, 41.
add_test(NAME Security.PacedStartLockstep
  COMMAND ${VANTAGE_SEC_DIR}/paced_start.sh $<TARGET_FILE_DIR:vantage> ${VANTAGE_SEC_DIR}/scenarios/four-robots-paced.yaml
          40 ${VANTAGE_SEC_WORK}/Security.PacedStartLockstep --mode coordinated)
add_test(NAME Security.PacedStartRealtime
  COMMAND ${VANTAGE_SEC_DIR}/paced_start.sh $<TARGET_FILE_DIR:vantage> ${VANTAGE_SEC_DIR}/scenarios/four-robots-paced.yaml
          41 ${VANTAGE_SEC_WORK}/Security.PacedStartRealtime --mode coordinated --realtime)
set_tests_properties(Security.PacedStartLockstep Security.PacedStartRealtime
  PROPERTIES LABELS "integration;dds;security" TIMEOUT 300)
