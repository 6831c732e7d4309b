# vantage_node_runner: runs a transport-free Node over the DDS Bus (the processes' loop),
# plus the command-line pieces the three process mains share (on vantage_app's logging and
# parsing).
add_library(vantage_node_runner STATIC src/dds_runner.cpp)
target_include_directories(vantage_node_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_node_runner PUBLIC vantage_dds vantage_app CLI11::CLI11 PRIVATE vantage_io)
vantage_set_warnings(vantage_node_runner)
