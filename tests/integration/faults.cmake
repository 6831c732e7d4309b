# Fault tests of issue 7 (docs/failures.md): real processes over DDS (built-in
# localhost-only profile), each test on its own domain 150..179 and with a run id of its
# own. Each asserts the rule: the run completes with a record `vantage check` accepts, or
# fails with the documented exit code and a message naming what failed. Detection times
# are measured by bench/failure_detection.sh, never asserted here.
#
#   Run.LauncherAgentKilled[Strict]  SIGKILL to an agent of a `vantage run`: exit 0, the
#       summary names the robot and its step (--strict: exit 3).
#   Run.LauncherAgentKilledRealTime  the same with --realtime (steps of 0.1 s): the summary
#       names the step the world logged, not the record's last line of the robot.
#   Run.LauncherAgentKilledCoordinated  the same in coordinated mode: the world revises the
#       step, the others negotiate it again among themselves; exit 0, an accepted record.
#   Run.LauncherPlannerKilled        SIGKILL to the planner: exit 0 with an accepted record
#       (planner failover) or exit 1 naming the planner.
#   Run.LauncherWorldKilled          SIGKILL to the world: exit 1 naming the world.
#   Run.LauncherKilled[RealTime]     SIGKILL to `vantage run` itself: every process of the run
#       notices its launcher died and stops; none is left a few seconds later.
#   Run.WorldKilled / WorldStalled   processes by hand; the world gets SIGKILL / SIGSTOP:
#       planner and agents exit 4 ("the world was lost").
#   Run.NoWorld                      a planner and an agent without a world exit 7 after
#       their --startup-timeout.
#   Run.WorldStalledAtStart          the world stopped 2.5 s before the mission began: the
#       others wait for it to be seen again; the mission completes, exit 0.
#   Run.SecondWorldRefused           a second world (and agent) of a run id exits 6; the run
#       goes on; another run id on the domain is isolated.
#   Run.SameRunIdAtOnce[RealTime]    two vantage runs of one run id started at the same
#       instant, 5 times: each time exactly one completes with an accepted record, the other
#       exits 6.
#   Run.TwoRunsOneDomain             two vantage runs on one domain, an agent of one killed:
#       the other's record equals the in-process run.
#   Run.TwoRunsFreeDomains           two vantage runs without --domain at once: different
#       free domains, both records equal the in-process run.
#   Run.StaticDiscovery              static endpoint discovery: the same record as dynamic;
#       a run mixing static and dynamic discovery fails at once (exit 1, naming the other
#       participant); an agent with another static endpoint table exits 1, the run goes on.
#   Run.RecordDiskFull / PlotDiskFull --out on a tiny tmpfs (root only, skipped otherwise):
#       exit 5 naming run.jsonl / plot.svg.
#   Run.AgentLeftBeforeStepZero[RealTime]  an agent killed after its robot was announced but
#       before step 0: the world says so and completes the mission with the others (exit 0, a
#       record check accepts), or fails at its startup timeout with none left (exit 1), not at
#       the step timeout. Domains 44, 45.
#   Run.MemoryBounded[Realtime]      a 3000-step lockstep run (1200 steps of 0.05 s in real
#       time): the world, the planner and every agent stay within 2 MiB of their resident
#       memory at record line 100 (it grew by 11 KB per step and agent before the observation
#       history was bounded; the world grows about 0.4 KiB per line for its plot and MCAP
#       index, 0.7 KiB before that index was kept encoded); exit 0, a record `vantage check` accepts. Domains 212, 213.
#
# Included from tests/integration/CMakeLists.txt (after its `if(NOT TARGET vantage_dds)`).
set(VANTAGE_FT_DIR ${CMAKE_CURRENT_LIST_DIR})
set(VANTAGE_FT_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
set(VANTAGE_FT_BIN $<TARGET_FILE_DIR:vantage>)
set(VANTAGE_FT_KILL_SCENARIO ${VANTAGE_FT_DIR}/scenarios/three-robots-kill.yaml)
set(VANTAGE_FT_KILL_RT_SCENARIO ${VANTAGE_FT_DIR}/scenarios/three-robots-kill-realtime.yaml)
set(VANTAGE_FT_LONG_SCENARIO ${VANTAGE_FT_DIR}/scenarios/default-long.yaml)
set(VANTAGE_FT_DEFAULT_SCENARIO ${PROJECT_SOURCE_DIR}/scenarios/default.yaml)

function(vantage_fault_test name)
  add_test(NAME ${name} COMMAND ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "integration;dds;faults" TIMEOUT 300)
endfunction()

# launcher_loss.sh <bin> <scenario> <domain> <work> <victim> [run flags]
vantage_fault_test(Run.LauncherAgentKilled ${VANTAGE_FT_DIR}/launcher_loss.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_KILL_SCENARIO} 150 ${VANTAGE_FT_WORK}/Run.LauncherAgentKilled agent:r3)
vantage_fault_test(Run.LauncherAgentKilledRealTime ${VANTAGE_FT_DIR}/launcher_loss.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_KILL_RT_SCENARIO} 202 ${VANTAGE_FT_WORK}/Run.LauncherAgentKilledRealTime agent:r3 --realtime)
vantage_fault_test(Run.LauncherAgentKilledStrict ${VANTAGE_FT_DIR}/launcher_loss.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_KILL_SCENARIO} 151 ${VANTAGE_FT_WORK}/Run.LauncherAgentKilledStrict agent:r2 --strict)
vantage_fault_test(Run.LauncherAgentKilledCoordinated ${VANTAGE_FT_DIR}/launcher_loss.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DIR}/scenarios/three-robots-kill-coordinated.yaml 170 ${VANTAGE_FT_WORK}/Run.LauncherAgentKilledCoordinated agent:r2)
vantage_fault_test(Run.LauncherPlannerKilled ${VANTAGE_FT_DIR}/launcher_loss.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_KILL_SCENARIO} 152 ${VANTAGE_FT_WORK}/Run.LauncherPlannerKilled planner)
vantage_fault_test(Run.LauncherWorldKilled ${VANTAGE_FT_DIR}/launcher_loss.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_KILL_SCENARIO} 153 ${VANTAGE_FT_WORK}/Run.LauncherWorldKilled world)
# Secured: a peer DDS drops with the lease it announced is lost at once, as unsecured (it was
# held one more lease); the paced start holds no false loss. Domains 88, 89, 91.
vantage_fault_test(Run.LauncherAgentKilledSecure ${VANTAGE_FT_DIR}/launcher_loss.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_KILL_SCENARIO} 88 ${VANTAGE_FT_WORK}/Run.LauncherAgentKilledSecure agent:r3
  --secure ${VANTAGE_FT_WORK}/Run.LauncherAgentKilledSecure/security)
vantage_fault_test(Run.LauncherAgentKilledSecureRealTime ${VANTAGE_FT_DIR}/launcher_loss.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_KILL_RT_SCENARIO} 89 ${VANTAGE_FT_WORK}/Run.LauncherAgentKilledSecureRealTime agent:r3 --realtime
  --secure ${VANTAGE_FT_WORK}/Run.LauncherAgentKilledSecureRealTime/security)
vantage_fault_test(Run.LauncherPlannerKilledSecureRealTime ${VANTAGE_FT_DIR}/launcher_loss.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_KILL_RT_SCENARIO} 91 ${VANTAGE_FT_WORK}/Run.LauncherPlannerKilledSecureRealTime planner --realtime
  --secure ${VANTAGE_FT_WORK}/Run.LauncherPlannerKilledSecureRealTime/security)
# launcher_killed.sh <bin> <scenario> <domain> <work> [run flags]  (domains 200..209: issue 16)
vantage_fault_test(Run.LauncherKilled ${VANTAGE_FT_DIR}/launcher_killed.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_LONG_SCENARIO} 200 ${VANTAGE_FT_WORK}/Run.LauncherKilled)
vantage_fault_test(Run.LauncherKilledRealTime ${VANTAGE_FT_DIR}/launcher_killed.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_KILL_RT_SCENARIO} 201 ${VANTAGE_FT_WORK}/Run.LauncherKilledRealTime --realtime)
# world_lost.sh <bin> <scenario> <domain> <work> <mode> <robots...>
vantage_fault_test(Run.WorldKilled ${VANTAGE_FT_DIR}/world_lost.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_LONG_SCENARIO} 154 ${VANTAGE_FT_WORK}/Run.WorldKilled killed r1 r2)
vantage_fault_test(Run.WorldStalled ${VANTAGE_FT_DIR}/world_lost.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_LONG_SCENARIO} 155 ${VANTAGE_FT_WORK}/Run.WorldStalled stalled r1 r2)
vantage_fault_test(Run.NoWorld ${VANTAGE_FT_DIR}/world_lost.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DEFAULT_SCENARIO} 156 ${VANTAGE_FT_WORK}/Run.NoWorld absent r1 r2)
vantage_fault_test(Run.WorldStalledAtStart ${VANTAGE_FT_DIR}/world_lost.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DEFAULT_SCENARIO} 161 ${VANTAGE_FT_WORK}/Run.WorldStalledAtStart stalled-at-start r1 r2)
vantage_fault_test(Run.SecondWorldRefused ${VANTAGE_FT_DIR}/run_conflict.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_LONG_SCENARIO} 157 ${VANTAGE_FT_WORK}/Run.SecondWorldRefused r1 r2)
# same_run_id.sh <bin> <scenario> <domain> <work> <tries> [run flags]
vantage_fault_test(Run.SameRunIdAtOnce ${VANTAGE_FT_DIR}/same_run_id.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DEFAULT_SCENARIO} 203 ${VANTAGE_FT_WORK}/Run.SameRunIdAtOnce 5)
vantage_fault_test(Run.SameRunIdAtOnceRealTime ${VANTAGE_FT_DIR}/same_run_id.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DIR}/scenarios/realtime-short.yaml 204 ${VANTAGE_FT_WORK}/Run.SameRunIdAtOnceRealTime 5 --realtime)
# two_runs.sh <bin> <scenario> <work> one-domain <domain> <victim> | free-domains
vantage_fault_test(Run.TwoRunsOneDomain ${VANTAGE_FT_DIR}/two_runs.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_KILL_SCENARIO} ${VANTAGE_FT_WORK}/Run.TwoRunsOneDomain one-domain 158 r3)
vantage_fault_test(Run.TwoRunsFreeDomains ${VANTAGE_FT_DIR}/two_runs.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DEFAULT_SCENARIO} ${VANTAGE_FT_WORK}/Run.TwoRunsFreeDomains free-domains)
# static_discovery.sh <bin> <scenario r1 r2> <scenario r1 r2 r3> <domain> <work>
vantage_fault_test(Run.StaticDiscovery ${VANTAGE_FT_DIR}/static_discovery.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DEFAULT_SCENARIO} ${PROJECT_SOURCE_DIR}/scenarios/three-robots.yaml 172
  ${VANTAGE_FT_WORK}/Run.StaticDiscovery)
# output_full.sh <bin> <scenario> <domain> <work> <record|plot|mcap> [run flags]
vantage_fault_test(Run.RecordDiskFull ${VANTAGE_FT_DIR}/output_full.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DEFAULT_SCENARIO} 159 ${VANTAGE_FT_WORK}/Run.RecordDiskFull record)
vantage_fault_test(Run.PlotDiskFull ${VANTAGE_FT_DIR}/output_full.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DEFAULT_SCENARIO} 160 ${VANTAGE_FT_WORK}/Run.PlotDiskFull plot)
# The MCAP (docs/view.md) fills the disk in mid-run; domains 20, 21 (issue 17's 20 .. 29).
vantage_fault_test(Run.McapDiskFull ${VANTAGE_FT_DIR}/output_full.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DEFAULT_SCENARIO} 20 ${VANTAGE_FT_WORK}/Run.McapDiskFull mcap)
vantage_fault_test(Run.McapDiskFullRealTime ${VANTAGE_FT_DIR}/output_full.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DIR}/scenarios/realtime-short.yaml 21 ${VANTAGE_FT_WORK}/Run.McapDiskFullRealTime mcap --realtime)
set_tests_properties(Run.RecordDiskFull Run.PlotDiskFull Run.McapDiskFull Run.McapDiskFullRealTime
  PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP: ")
# agent_left_early.sh <bin> <scenario> <domain> <work> [--realtime]
vantage_fault_test(Run.AgentLeftBeforeStepZero ${VANTAGE_FT_DIR}/agent_left_early.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DIR}/scenarios/three-robots-short.yaml 44 ${VANTAGE_FT_WORK}/Run.AgentLeftBeforeStepZero)
vantage_fault_test(Run.AgentLeftBeforeStepZeroRealTime ${VANTAGE_FT_DIR}/agent_left_early.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DIR}/scenarios/three-robots-short.yaml 45 ${VANTAGE_FT_WORK}/Run.AgentLeftBeforeStepZeroRealTime --realtime)
# memory_growth.sh <bin> <scenario> <steps> <domain> <work> <marks> <max growth KiB> [step duration]
vantage_fault_test(Run.MemoryBounded ${VANTAGE_FT_DIR}/memory_growth.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DEFAULT_SCENARIO} 3000 212 ${VANTAGE_FT_WORK}/Run.MemoryBounded 100,1000,3000 2048)
vantage_fault_test(Run.MemoryBoundedRealtime ${VANTAGE_FT_DIR}/memory_growth.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DEFAULT_SCENARIO} 1200 213 ${VANTAGE_FT_WORK}/Run.MemoryBoundedRealtime 100,600,1200 2048 0.05)
set_tests_properties(Run.MemoryBounded Run.MemoryBoundedRealtime PROPERTIES LABELS "integration;dds;faults;memory")
# A planner's joint plan that reaches one robot too late (real time, step 0.1 s): the line
# holds part of it, marked plan.partial; `vantage check --realtime` accepts it, read as
# lockstep it is refused (partial_plan.sh). Domain 76 (issue 16's 76 .. 83).
vantage_fault_test(Run.RealTime.PartialPlannerPlan ${VANTAGE_FT_DIR}/partial_plan.sh ${VANTAGE_FT_BIN}
  ${VANTAGE_FT_DIR}/scenarios/realtime-short.yaml 76 ${VANTAGE_FT_WORK}/Run.RealTime.PartialPlannerPlan 12)
