# `vantage`: the user-facing command (plan | sim | run | ...). Subcommands live in a small
# library so tests can call them in-process.
file(GLOB VANTAGE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(vantage_cli_lib STATIC ${VANTAGE_CLI_SOURCES})
target_include_directories(vantage_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_cli_lib
  PUBLIC vantage_core vantage_agent_logic vantage_planner_logic vantage_world_logic vantage_app
  PRIVATE vantage_view_live
  PRIVATE nlohmann_json::nlohmann_json)
# `vantage run --secure` and `vantage certs` call deploy/security/make-certs.sh of this source
# tree (VANTAGE_MAKE_CERTS overrides it).
target_compile_definitions(vantage_cli_lib PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vantage_set_warnings(vantage_cli_lib)

add_executable(vantage main.cpp)
target_link_libraries(vantage PRIVATE vantage_cli_lib vantage_app CLI11::CLI11)
vantage_set_warnings(vantage)
