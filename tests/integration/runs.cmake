# Multi-process integration tests: `vantage run` starts the world, the planner and one agent
# per robot as separate processes over DDS (localhost-only profile), each test on its own
# domain so that they run in parallel. Included from tests/integration/CMakeLists.txt.
set(VANTAGE_IT_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.sh)
set(VANTAGE_IT_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
set(VANTAGE_BIN $<TARGET_FILE_DIR:vantage>)

function(vantage_run_test name scenario domain)
  add_test(NAME ${name}
    COMMAND ${VANTAGE_IT_SCRIPT} ${VANTAGE_BIN} ${scenario} ${domain} ${VANTAGE_IT_WORK}/${name} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "integration;dds" TIMEOUT 300)
endfunction()

vantage_run_test(Run.TwoRobotsCentralised ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 140)
vantage_run_test(Run.TwoRobotsDecentralised ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 141 --mode decentralised)
vantage_run_test(Run.TwoRobotsEetsSqp ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 142 --method eets+sqp)
vantage_run_test(Run.ThreeRobotsCentralised ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/three-robots-short.yaml 143)
vantage_run_test(Run.ThreeRobotsDecentralised ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/three-robots-short.yaml 144 --mode decentralised)
# Coordinated: the agents negotiate in turn over DDS; the record equals vantage sim's and
# vantage check replays it with the core coordinated planner.
vantage_run_test(Run.TwoRobotsCoordinated ${PROJECT_SOURCE_DIR}/scenarios/default.yaml 147 --mode coordinated)
vantage_run_test(Run.ThreeRobotsCoordinated ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/three-robots-short.yaml 148 --mode coordinated)
# ... and with DDS Security: the per-robot proposal topics and their permissions.
vantage_run_test(Run.ThreeRobotsCoordinatedSecure ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/three-robots-short.yaml 149 --mode coordinated)
set_tests_properties(Run.ThreeRobotsCoordinatedSecure PROPERTIES ENVIRONMENT VANTAGE_IT_SECURE=1 LABELS "integration;dds;security")

# Real time: steps paced by the wall clock (late observations fused at the next step).
# Domains: centralised 145, decentralised 146, coordinated 171.
set(VANTAGE_RT_DOMAIN_centralised 145)
set(VANTAGE_RT_DOMAIN_decentralised 146)
set(VANTAGE_RT_DOMAIN_coordinated 171)
foreach(mode centralised decentralised coordinated)
  add_test(NAME Run.RealTime.${mode}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/realtime_check.sh ${VANTAGE_BIN}
            ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/realtime-short.yaml
            ${VANTAGE_RT_DOMAIN_${mode}} ${VANTAGE_IT_WORK}/RealTime.${mode} --mode ${mode})
  set_tests_properties(Run.RealTime.${mode} PROPERTIES LABELS "integration;dds" TIMEOUT 120)
endforeach()

# Scale (docs/model.md §6, "Search size"): 8 and 16 heterogeneous robots over 10 steps,
# decentralised (equal to the in-process run) and centralised with a plan budget (the exact
# search is beyond its budget: the run without one is refused, the check cannot re-solve).
vantage_run_test(Run.EightRobotsDecentralised ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/eight-robots-short.yaml 126)
vantage_run_test(Run.SixteenRobotsDecentralised ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/sixteen-robots-short.yaml 128)
# Coordinated: the agents negotiate over DDS; the record equals the in-process run's.
vantage_run_test(Run.EightRobotsCoordinated ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/eight-robots-short.yaml 130
                 --mode coordinated)
vantage_run_test(Run.SixteenRobotsCoordinated ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/sixteen-robots-short.yaml 131
                 --mode coordinated)
foreach(robots Eight Sixteen)
  string(TOLOWER ${robots} file)
  add_test(NAME Run.${robots}RobotsCentralisedBudget
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/budget_run_check.sh ${VANTAGE_BIN}
            ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/${file}-robots-short.yaml
            $<IF:$<STREQUAL:${robots},Eight>,127,129> ${VANTAGE_IT_WORK}/${robots}RobotsCentralisedBudget 0.05)
  set_tests_properties(Run.${robots}RobotsCentralisedBudget PROPERTIES LABELS "integration;dds" TIMEOUT 300)
endforeach()

# Real time, coordinated, steps too short to negotiate in: the record names the cut-short
# negotiations (plan.cut_short) and `vantage check --realtime` accepts it; read as lockstep it
# is refused (tests/integration/cut_short.sh). Domain 43.
add_test(NAME Run.RealTime.NegotiationCutShort
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cut_short.sh $<TARGET_FILE_DIR:vantage>
          ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/eight-robots-cut-short.yaml 43 ${VANTAGE_IT_WORK}/NegotiationCutShort)
set_tests_properties(Run.RealTime.NegotiationCutShort PROPERTIES LABELS "integration;dds" TIMEOUT 120)
