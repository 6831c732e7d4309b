# Robustness tests of the distributed system (real processes over DDS, built-in
# localhost-only profile, each test on its own domain 180..199):
#
#   Run.BadSamplesRejected[Decentralised]  a hostile participant (vantage_test_injector)
#       writes malformed / unknown-id / future-step samples during a whole `vantage run`;
#       they are rejected and counted, and the record equals the in-process one bit for bit.
#   Run.OversizedKeysRejected  the same with robot ids (the topics' key) of 256 and 5000
#       characters, beyond the 255-character key buffer of Fast DDS 2.9's generated code.
#   Run.AgentKilled[BetweenSteps|MidStep]  one agent process is SIGKILLed mid-run
#       (processes started by hand): the world drops it after its 1 s lease and finishes
#       the mission without it. Plain: killed right after a few record lines (wherever it
#       is in its step); BetweenSteps: after applying its control, before observing again;
#       MidStep: after reporting its observations, before applying its plan.
#   Run.PlannerKilled   the planner process is SIGKILLed mid-run (processes started by hand):
#       the world notices after its 1 s lease, the robots hold for that step, the agents plan
#       from the next; the run completes, exit 0, and `vantage check` accepts the record.
#   Run.PlannerRestarted  the same, then a new vantage_planner is started with the same
#       arguments: it rebuilds its filter from the observation history and plans again.
#   Run.CtrlC           SIGINT to `vantage run`: exit 130 within 5 s, no process left.
#   Run.CtrlCProcessGroup  the same with SIGINT to the whole process group (what a
#       terminal's Ctrl-C does: the launcher and every child get it at once).
#
# Included from tests/integration/CMakeLists.txt (after its `if(NOT TARGET vantage_dds)`
# guard). Paths are relative to this file, so it may be included from any directory.
if(NOT TARGET vantage_dds)
  return()
endif()

set(VANTAGE_RB_DIR ${CMAKE_CURRENT_LIST_DIR})
set(VANTAGE_RB_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
set(VANTAGE_RB_BIN $<TARGET_FILE_DIR:vantage>)

# The hostile participant: raw Fast DDS writers of the generated types, localhost-only QoS
# of vantage_dds.
add_executable(vantage_test_injector ${VANTAGE_RB_DIR}/inject_bad_samples.cpp)
target_link_libraries(vantage_test_injector PRIVATE vantage_dds)
vantage_set_warnings(vantage_test_injector)

add_test(NAME Run.BadSamplesRejected
  COMMAND ${VANTAGE_RB_DIR}/bad_samples.sh ${VANTAGE_RB_BIN} $<TARGET_FILE:vantage_test_injector> normal
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 180 ${VANTAGE_RB_WORK}/Run.BadSamplesRejected)
add_test(NAME Run.BadSamplesRejectedDecentralised
  COMMAND ${VANTAGE_RB_DIR}/bad_samples.sh ${VANTAGE_RB_BIN} $<TARGET_FILE:vantage_test_injector> normal
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 181
          ${VANTAGE_RB_WORK}/Run.BadSamplesRejectedDecentralised --mode decentralised)
# Robot ids (the key of observations / plan / done) longer than 255 characters: more than
# the key buffer of Fast DDS 2.9's generated type support holds.
add_test(NAME Run.OversizedKeysRejected
  COMMAND ${VANTAGE_RB_DIR}/bad_samples.sh ${VANTAGE_RB_BIN} $<TARGET_FILE:vantage_test_injector> long-keys
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 185 ${VANTAGE_RB_WORK}/Run.OversizedKeysRejected)
# agent_killed.sh <bin> <scenario> <domain> <work> <when> <victim> <robots...>
add_test(NAME Run.AgentKilled
  COMMAND ${VANTAGE_RB_DIR}/agent_killed.sh ${VANTAGE_RB_BIN}
          ${VANTAGE_RB_DIR}/scenarios/three-robots-kill.yaml 182 ${VANTAGE_RB_WORK}/Run.AgentKilled
          after-lines r3 r1 r2 r3)
add_test(NAME Run.AgentKilledBetweenSteps
  COMMAND ${VANTAGE_RB_DIR}/agent_killed.sh ${VANTAGE_RB_BIN}
          ${VANTAGE_RB_DIR}/scenarios/three-robots-kill.yaml 186 ${VANTAGE_RB_WORK}/Run.AgentKilledBetweenSteps
          between-steps r2 r1 r2 r3)
add_test(NAME Run.AgentKilledMidStep
  COMMAND ${VANTAGE_RB_DIR}/agent_killed.sh ${VANTAGE_RB_BIN}
          ${VANTAGE_RB_DIR}/scenarios/three-robots-kill.yaml 187 ${VANTAGE_RB_WORK}/Run.AgentKilledMidStep
          mid-step r3 r1 r2 r3)
# planner_failover.sh <bin> <scenario> <domain> <work> <kill|restart> <robots...>
# planner_absent.sh <bin> <scenario> <domain> <work> <robots...>: no planner ever appears.
add_test(NAME Run.PlannerAbsent
  COMMAND ${VANTAGE_RB_DIR}/planner_absent.sh $<TARGET_FILE_DIR:vantage>
          ${VANTAGE_RB_DIR}/scenarios/three-robots-short.yaml 197 ${VANTAGE_RB_WORK}/Run.PlannerAbsent r1 r2 r3)
set_tests_properties(Run.PlannerAbsent PROPERTIES LABELS "integration;dds;faults" TIMEOUT 120)
add_test(NAME Run.PlannerKilled
  COMMAND ${VANTAGE_RB_DIR}/planner_failover.sh ${VANTAGE_RB_BIN}
          ${VANTAGE_RB_DIR}/scenarios/default-failover.yaml 195 ${VANTAGE_RB_WORK}/Run.PlannerKilled kill r1 r2)
add_test(NAME Run.PlannerRestarted
  COMMAND ${VANTAGE_RB_DIR}/planner_failover.sh ${VANTAGE_RB_BIN}
          ${VANTAGE_RB_DIR}/scenarios/default-failover.yaml 196 ${VANTAGE_RB_WORK}/Run.PlannerRestarted restart r1 r2)
add_test(NAME Run.CtrlC
  COMMAND ${VANTAGE_RB_DIR}/ctrl_c.sh ${VANTAGE_RB_BIN} ${VANTAGE_RB_DIR}/scenarios/default-long.yaml 183
          ${VANTAGE_RB_WORK}/Run.CtrlC launcher)
add_test(NAME Run.CtrlCProcessGroup
  COMMAND ${VANTAGE_RB_DIR}/ctrl_c.sh ${VANTAGE_RB_BIN} ${VANTAGE_RB_DIR}/scenarios/default-long.yaml 184
          ${VANTAGE_RB_WORK}/Run.CtrlCProcessGroup group)

set_tests_properties(Run.BadSamplesRejected Run.BadSamplesRejectedDecentralised Run.OversizedKeysRejected
                     Run.AgentKilled Run.AgentKilledBetweenSteps Run.AgentKilledMidStep
                     Run.PlannerKilled Run.PlannerRestarted
                     Run.CtrlC Run.CtrlCProcessGroup
  PROPERTIES LABELS "integration;dds" TIMEOUT 300)
