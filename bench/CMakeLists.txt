# Google Benchmark programs: the wall time of one plan at k = 0 for the reference layouts.
# Not registered as tests (timings are not pass/fail); run by hand:
#   ./build/bench/vantage_bench_planner --benchmark_min_time=0.5
find_package(benchmark REQUIRED)

add_executable(vantage_bench_planner bench_planner.cpp)
target_link_libraries(vantage_bench_planner PRIVATE vantage_core vantage_problems benchmark::benchmark)
# The naive brute-force baseline and the reference layouts: vantage_problems (not tests/),
# which reads scenarios/ (common/problems/include/vantage/problems/scenario_problems.hpp).
target_compile_definitions(vantage_bench_planner PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vantage_set_warnings(vantage_bench_planner)

# The share of the centralised-vs-decentralised gap in J that coordinated planning closes, on
# random states with 2 to 4 robots (a plain program printing a table). Run by hand:
#   ./build/bin/vantage_bench_coordination --states 200
add_executable(vantage_bench_coordination bench_coordination.cpp)
target_link_libraries(vantage_bench_coordination PRIVATE vantage_cli_lib vantage_problems)
vantage_set_warnings(vantage_bench_coordination)

# Trials per second of `vantage compare` (one trial, every Table I method, k = 0 plan and a
# whole in-process mission). Run by hand: ./build/bin/vantage_bench_compare
add_executable(vantage_bench_compare bench_compare.cpp)
target_link_libraries(vantage_bench_compare PRIVATE vantage_cli_lib benchmark::benchmark)
vantage_set_warnings(vantage_bench_compare)

# Per-step latency of the lockstep protocol over DDS against the real vantage_planner process
# (a plain program printing a table; not a test). Run by hand:
#   ./build/bin/vantage_bench_dds --runs 5        # DDS domains 200..204, localhost only
# bench/make_tables.py runs them (and bench/dds_run_times.sh) and rewrites the README tables.
if(TARGET vantage_dds AND TARGET vantage_agent_logic)
  add_executable(vantage_bench_dds bench_dds.cpp dds_round_trip.cpp)
  target_link_libraries(vantage_bench_dds PRIVATE vantage_dds vantage_core vantage_agent_logic
    nlohmann_json::nlohmann_json)
  target_compile_definitions(vantage_bench_dds PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  vantage_set_warnings(vantage_bench_dds)
  # The bench starts the planner found next to itself.
  if(TARGET vantage_planner)
    add_dependencies(vantage_bench_dds vantage_planner)
  endif()

  # The README's benchmark tables have exactly the rows the benchmarks produce today (each
  # benchmark lists its rows without running: bench/make_tables.py --check-rows); not a timing.
  add_test(NAME Bench.ReadmeTables
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/make_tables.py --check-rows
      --build ${PROJECT_BINARY_DIR} --readme ${PROJECT_SOURCE_DIR}/README.md)
  # ... and the check catches a table with a stale row and one with a row missing.
  add_test(NAME Bench.ReadmeTablesStale
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/unit/readme_tables_check.sh ${PROJECT_SOURCE_DIR}
      ${PROJECT_BINARY_DIR})
  set_tests_properties(Bench.ReadmeTables Bench.ReadmeTablesStale PROPERTIES LABELS unit TIMEOUT 60)
endif()

# The MCAP record's size and write time per step (docs/view.md): 16 robots x 80 steps and
# 2 robots x 2000 steps (a plain program printing a table). Run by hand:
#   ./build/bin/vantage_bench_mcap
add_executable(vantage_bench_mcap bench_mcap.cpp)
target_link_libraries(vantage_bench_mcap PRIVATE vantage_cli_lib vantage_view)
target_compile_definitions(vantage_bench_mcap PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vantage_set_warnings(vantage_bench_mcap)
