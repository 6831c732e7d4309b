# The failure table in both timing modes (issue 16; README "Failure behaviour",
# docs/failures.md): each test runs bench/fault_campaign.py on one case, a few times with the
# fault at a random moment (seeded), with real processes of a `vantage run` over DDS on
# localhost. Every run must keep the rule: exit 0 with every record line and a record
# `vantage check` (--realtime in real time) accepts, or the documented non-zero exit naming
# the fault; no hang, no process left behind. Real time uses a short step (0.1 s) and, for the
# planner's loss, also the default 1 s step.
#
#   Faults.<Timing>.<Fault>           one case (mode,timing,victim,fault[,seconds])
#   Faults.Campaign                   a seeded random campaign over every mode, timing, victim and fault
#   Faults.CampaignRealTime           the same in real time only (step 0.1 s)
#   Faults.CampaignLossy              the same with 20 % UDP loss, each run in a network namespace
#                                     of its own (root and nftables; skipped otherwise)
#
# Domains: 162 .. 169, 173 .. 174, 176 .. 178, 188 .. 194, 84 .. 85, 77 (one per test; the runs of a test
# are one after the other). Included from tests/integration/CMakeLists.txt.
set(VANTAGE_FM_CAMPAIGN ${PROJECT_SOURCE_DIR}/bench/fault_campaign.py)
set(VANTAGE_FM_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)

function(vantage_fault_case name domain runs seed case)
  add_test(NAME ${name}
    COMMAND python3 ${VANTAGE_FM_CAMPAIGN} --bin $<TARGET_FILE_DIR:vantage> --case ${case} --runs ${runs}
            --seed ${seed} --domain-base ${domain} --domains 1 --work ${VANTAGE_FM_WORK}/${name} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "integration;dds;faults;realtime" TIMEOUT 400 SKIP_RETURN_CODE 77)
endfunction()

# The planner (centralised): killed, stalled past its lease and resumed, started again at once.
vantage_fault_case(Faults.RealTime.PlannerKilled 162 3 1 centralised,realtime,planner,kill)
vantage_fault_case(Faults.RealTime.PlannerKilledOneSecondStep 163 1 2 centralised,realtime,planner,kill
                   --step 1.0 --realtime-steps 14)
vantage_fault_case(Faults.RealTime.PlannerStopped 164 2 3 centralised,realtime,planner,stop,3.0)
vantage_fault_case(Faults.Lockstep.PlannerStopped 165 2 4 centralised,lockstep,planner,stop,3.0)
# Real time, the restarted planner must take over (it follows the recorded agent's lists):
# long enough a mission that it still has steps to plan after the loss (1 s, 10 steps of
# 0.1 s) and its catch-up, wherever the kill falls (up to two thirds in).
vantage_fault_case(Faults.RealTime.PlannerRestartedAtOnce 166 2 5 centralised,realtime,planner,restart,0
                   --realtime-steps 100 --expect-takeover)
vantage_fault_case(Faults.Lockstep.PlannerRestartedAtOnce 167 2 6 centralised,lockstep,planner,restart,0
                   --expect-takeover)
vantage_fault_case(Faults.RealTime.PlannerRestartedLater 168 2 7 centralised,realtime,planner,restart,2.0
                   --realtime-steps 120 --expect-takeover)
vantage_fault_case(Faults.RealTime.PlannerRestartedOneSecondStep 84 1 17 centralised,realtime,planner,restart,0
                   --step 1.0 --realtime-steps 16 --expect-takeover)
vantage_fault_case(Faults.RealTime.PlannerRestartedLaterOneSecondStep 85 1 18
                   centralised,realtime,planner,restart,3.0 --step 1.0 --realtime-steps 24 --expect-takeover)
# An agent: killed in every mode, stalled below and past its lease, started again.
vantage_fault_case(Faults.RealTime.AgentKilled 169 1 8 centralised,realtime,agent,kill)
vantage_fault_case(Faults.RealTime.AgentKilledDecentralised 173 1 9 decentralised,realtime,agent,kill)
vantage_fault_case(Faults.RealTime.AgentKilledCoordinated 174 1 10 coordinated,realtime,agent,kill)
vantage_fault_case(Faults.RealTime.AgentStoppedBelowLease 176 2 11 coordinated,realtime,agent,stop,0.8)
vantage_fault_case(Faults.RealTime.AgentStoppedPastLease 177 1 12 decentralised,realtime,agent,stop,2.5)
vantage_fault_case(Faults.RealTime.AgentRestartedAtOnce 178 2 13 centralised,realtime,agent,restart,0)
vantage_fault_case(Faults.Lockstep.AgentRestartedAtOnce 188 2 14 coordinated,lockstep,agent,restart,0)
# The world: the run fails (exit 1), naming it.
vantage_fault_case(Faults.RealTime.WorldKilled 189 1 15 centralised,realtime,world,kill)
vantage_fault_case(Faults.RealTime.WorldStopped 190 1 16 decentralised,realtime,world,stop,2.0)

add_test(NAME Faults.Campaign
  COMMAND python3 ${VANTAGE_FM_CAMPAIGN} --bin $<TARGET_FILE_DIR:vantage> --runs 10 --seed 1
          --domain-base 191 --domains 1 --work ${VANTAGE_FM_WORK}/Faults.Campaign)
add_test(NAME Faults.CampaignLossy
  COMMAND python3 ${VANTAGE_FM_CAMPAIGN} --bin $<TARGET_FILE_DIR:vantage> --runs 6 --seed 2 --loss 20
          --domain-base 192 --domains 1 --work ${VANTAGE_FM_WORK}/Faults.CampaignLossy)
# Real time only (Faults.Campaign's draws are mostly lockstep): domain 77 (issue 16's 76 .. 83).
add_test(NAME Faults.CampaignRealTime
  COMMAND python3 ${VANTAGE_FM_CAMPAIGN} --bin $<TARGET_FILE_DIR:vantage> --runs 8 --seed 3 --timing realtime
          --domain-base 77 --domains 1 --work ${VANTAGE_FM_WORK}/Faults.CampaignRealTime)
set_tests_properties(Faults.Campaign Faults.CampaignRealTime PROPERTIES LABELS "integration;dds;faults;realtime" TIMEOUT 600)
set_tests_properties(Faults.CampaignLossy PROPERTIES LABELS "integration;dds;faults;realtime;netns"
                     TIMEOUT 600 SKIP_RETURN_CODE 77)
