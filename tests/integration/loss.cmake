# Packet-loss tests (label `netns`): each makes a network namespace of its own with an
# nftables rule that drops a share of the UDP packets at random (deploy/lossy-netns.sh).
# They need root and nftables; elsewhere they are reported as skipped (exit 77).
#
#   LossHarness.DropsUdpAndCleansUp  the harness: counters right, exit status passed on,
#       only lo inside, the namespace removed afterwards.
#   Run.LockstepUnderLoss     a lockstep `vantage run` of the default scenario at 20 % UDP
#       loss writes the same record as the in-process run (identity asserted, never time).
#   Run.LockstepUnderLossDecentralised  the same, decentralised (every agent fuses).
#   Run.LockstepUnderLossStaticDiscovery  the same with static endpoint discovery
#       (VANTAGE_DDS_DISCOVERY=static, docs/protocol.md "Endpoint discovery").
#   Run.RealTimeUnderLoss5 / Run.RealTimeUnderLoss20  a `vantage run --realtime` of the default
#       scenario at 5 % / 20 % UDP loss completes, `vantage check --realtime` accepts it, and
#       at least 99 % of the bearings the agents took are in the record, none never fused.
#   Run.RealTimeUnderLoss20Decentralised  the same at 20 %, decentralised: every agent fuses on
#       its own, so a late sample can make one agent's fusion and miss another's (plan.own_state).
#   Run.RealTimeAgentPaused  the same without loss, agent r2 paused 3 s (SIGSTOP, longer than
#       its 1 s lease) then resumed: the world drops it, no bearing of r2 is recorded after.
#
# Included from tests/integration/CMakeLists.txt (after its `if(NOT TARGET vantage_dds)`
# guard). Every run is inside its own namespace, so the DDS domain does not need to be unique.
if(NOT TARGET vantage_dds)
  return()
endif()

set(VANTAGE_LOSS_DIR ${CMAKE_CURRENT_LIST_DIR})
set(VANTAGE_LOSS_HARNESS ${PROJECT_SOURCE_DIR}/deploy/lossy-netns.sh)
set(VANTAGE_LOSS_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)

add_test(NAME LossHarness.DropsUdpAndCleansUp
  COMMAND ${VANTAGE_LOSS_DIR}/lossy_netns_harness.sh ${VANTAGE_LOSS_HARNESS}
          ${VANTAGE_LOSS_WORK}/LossHarness.DropsUdpAndCleansUp)
add_test(NAME Run.LockstepUnderLoss
  COMMAND ${VANTAGE_LOSS_DIR}/lossy_run.sh $<TARGET_FILE_DIR:vantage> ${VANTAGE_LOSS_HARNESS} 20
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml ${VANTAGE_LOSS_WORK}/Run.LockstepUnderLoss)
add_test(NAME Run.LockstepUnderLossDecentralised
  COMMAND ${VANTAGE_LOSS_DIR}/lossy_run.sh $<TARGET_FILE_DIR:vantage> ${VANTAGE_LOSS_HARNESS} 20
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml ${VANTAGE_LOSS_WORK}/Run.LockstepUnderLossDecentralised
          --mode decentralised)

add_test(NAME Run.LockstepUnderLossStaticDiscovery
  COMMAND ${VANTAGE_LOSS_DIR}/lossy_run.sh $<TARGET_FILE_DIR:vantage> ${VANTAGE_LOSS_HARNESS} 20
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml ${VANTAGE_LOSS_WORK}/Run.LockstepUnderLossStaticDiscovery)
set_tests_properties(Run.LockstepUnderLossStaticDiscovery PROPERTIES ENVIRONMENT VANTAGE_DDS_DISCOVERY=static)

foreach(loss 5 20)
  add_test(NAME Run.RealTimeUnderLoss${loss}
    COMMAND ${VANTAGE_LOSS_DIR}/realtime_faults.sh $<TARGET_FILE_DIR:vantage> ${VANTAGE_LOSS_HARNESS} ${loss}
            ${PROJECT_SOURCE_DIR}/scenarios/default.yaml ${VANTAGE_LOSS_WORK}/Run.RealTimeUnderLoss${loss})
endforeach()
add_test(NAME Run.RealTimeUnderLoss20Decentralised
  COMMAND ${VANTAGE_LOSS_DIR}/realtime_faults.sh $<TARGET_FILE_DIR:vantage> ${VANTAGE_LOSS_HARNESS} 20
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml ${VANTAGE_LOSS_WORK}/Run.RealTimeUnderLoss20Decentralised
          --mode decentralised)
add_test(NAME Run.RealTimeAgentPaused
  COMMAND ${VANTAGE_LOSS_DIR}/realtime_faults.sh $<TARGET_FILE_DIR:vantage> ${VANTAGE_LOSS_HARNESS} 0
          ${PROJECT_SOURCE_DIR}/scenarios/default.yaml ${VANTAGE_LOSS_WORK}/Run.RealTimeAgentPaused --stop r2 3)

set_tests_properties(LossHarness.DropsUdpAndCleansUp PROPERTIES
  LABELS "integration;netns" TIMEOUT 60 SKIP_RETURN_CODE 77)
set_tests_properties(Run.LockstepUnderLoss Run.LockstepUnderLossDecentralised Run.LockstepUnderLossStaticDiscovery
  PROPERTIES
  LABELS "integration;dds;netns" TIMEOUT 300 SKIP_RETURN_CODE 77)
# Real time: 80 steps of 1 s each, paced by the wall clock (about 85 s a run).
set_tests_properties(Run.RealTimeUnderLoss5 Run.RealTimeUnderLoss20 Run.RealTimeUnderLoss20Decentralised
                     Run.RealTimeAgentPaused PROPERTIES
  LABELS "integration;dds;netns;realtime" TIMEOUT 300 SKIP_RETURN_CODE 77)
