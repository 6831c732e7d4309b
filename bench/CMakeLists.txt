# Google Benchmark programs: the wall time of one plan at k = 0 for the reference layouts.
# Not registered as tests (timings are not pass/fail); run by hand:
#   ./build/bench/vantage_bench_planner --benchmark_min_time=0.5
find_package(benchmark REQUIRED)

add_executable(vantage_bench_planner bench_planner.cpp)
target_link_libraries(vantage_bench_planner PRIVATE vantage_core benchmark::benchmark)
# The naive brute-force baseline lives with the test support code.
target_include_directories(vantage_bench_planner PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
vantage_set_warnings(vantage_bench_planner)
