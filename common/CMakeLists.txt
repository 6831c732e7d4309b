# vantage_core: the pure computational core. No DDS headers may appear here: everything in
# this library is unit-testable without a network.
file(GLOB VANTAGE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(vantage_core STATIC ${VANTAGE_CORE_SOURCES})
target_include_directories(vantage_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_core
  PUBLIC Eigen3::Eigen
  PRIVATE NLopt::nlopt yaml-cpp nlohmann_json::nlohmann_json)
vantage_set_warnings(vantage_core)
