cmake_minimum_required(VERSION 3.22)
project(vantage VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the planners are benchmarked and the integration tests run whole missions.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable in build/bin: the launcher finds the processes next to itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(VANTAGE_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(VANTAGE_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(VANTAGE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VANTAGE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(VANTAGE_BUILD_DDS "Build the DDS processes (needs Fast DDS 2.9 and fastddsgen)" ON)

include(cmake/VantageWarnings.cmake)
# AddressSanitizer + UndefinedBehaviorSanitizer (.ci/sanitize): for every target, generated
# code included, so that no instrumented code calls into uninstrumented copies of ours; any
# finding aborts the process (no recovery), so a test cannot pass over one.
if(VANTAGE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(common)
add_subdirectory(common/app)
add_subdirectory(common/view)
if(VANTAGE_BUILD_DDS)
  add_subdirectory(idl)
  add_subdirectory(common/dds)
  add_subdirectory(common/runner)
endif()
add_subdirectory(robot_agent)
add_subdirectory(planner)
add_subdirectory(sim_world)
add_subdirectory(viewer)
add_subdirectory(cli)

if(VANTAGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VANTAGE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
