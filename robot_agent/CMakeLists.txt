# Node logic (no DDS) and, when DDS is built, the vantage_agent process.
add_library(vantage_agent_logic STATIC src/agent_node.cpp)
target_include_directories(vantage_agent_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_agent_logic PUBLIC vantage_io vantage_protocol)
vantage_set_warnings(vantage_agent_logic)

if(VANTAGE_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_executable(vantage_agent main.cpp)
  target_link_libraries(vantage_agent PRIVATE vantage_agent_logic vantage_node_runner vantage_app CLI11::CLI11)
  vantage_set_warnings(vantage_agent)
endif()
