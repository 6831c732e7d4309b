# The computational core in wings (docs/architecture.md), each its own static library with
# only the dependencies it needs. No DDS headers anywhere here: every wing is unit-testable
# without a network. A wing includes only the wings below it:
#   model < protocol < estimation < planning < io < plot < analysis
# and beside them, for the tests and benchmarks only, problems (on io).
# Public headers: common/<wing>/include/vantage/<wing>/; private ones beside their sources.
function(vantage_add_wing wing)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${wing}/src/*.cpp)
  add_library(vantage_${wing} STATIC ${sources})
  target_include_directories(vantage_${wing} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${wing}/include)
  vantage_set_warnings(vantage_${wing})
endfunction()

vantage_add_wing(model)
target_link_libraries(vantage_model PUBLIC Eigen3::Eigen)

vantage_add_wing(protocol)
target_link_libraries(vantage_protocol PUBLIC vantage_model)

vantage_add_wing(estimation)
target_link_libraries(vantage_estimation PUBLIC vantage_model vantage_protocol)

vantage_add_wing(planning)
target_link_libraries(vantage_planning PUBLIC vantage_estimation PRIVATE NLopt::nlopt)
# The planners' private headers, for the tests and benchmarks of their internals.
add_library(vantage_planning_internals INTERFACE)
target_include_directories(vantage_planning_internals INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/planning/src)
target_link_libraries(vantage_planning_internals INTERFACE vantage_planning)

vantage_add_wing(io)
target_link_libraries(vantage_io PUBLIC vantage_planning vantage_protocol PRIVATE yaml-cpp nlohmann_json::nlohmann_json)

vantage_add_wing(plot)
target_link_libraries(vantage_plot PUBLIC vantage_io)
add_library(vantage_plot_internals INTERFACE)
target_include_directories(vantage_plot_internals INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/plot/src)
target_link_libraries(vantage_plot_internals INTERFACE vantage_plot)

vantage_add_wing(analysis)
target_link_libraries(vantage_analysis PUBLIC vantage_io)

# Planning problems to test and measure the planners on (random ones with their brute-force
# reference, the shipped scenarios' at k = 0, a record line's): header-only, for the tests
# and the benchmarks, linked by no process. Its users define VANTAGE_SOURCE_DIR (the source
# tree, where scenarios/ is).
add_library(vantage_problems INTERFACE)
target_include_directories(vantage_problems INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/problems/include)
target_link_libraries(vantage_problems INTERFACE vantage_io)

# Every wing and its internals: for the tests and the tools that use the whole core (the
# `vantage` command's library, the benchmarks). The processes link only the wings they need.
add_library(vantage_core INTERFACE)
target_link_libraries(vantage_core INTERFACE vantage_analysis vantage_plot_internals
  vantage_planning_internals)
