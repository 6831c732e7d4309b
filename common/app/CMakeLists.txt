# vantage_app: what every Vantage executable shares (the three processes and the `vantage`
# command): the one logger setup (spdlog, kept private here: the core and node logic only
# see vantage::Logger) and command-line parsing with the documented exit codes. No DDS.
find_package(spdlog REQUIRED)

add_library(vantage_app STATIC src/logging.cpp src/command_line.cpp src/run_report.cpp)
target_include_directories(vantage_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_app PUBLIC vantage_protocol CLI11::CLI11 PRIVATE spdlog::spdlog)
vantage_set_warnings(vantage_app)
