# vantage_dds: DDS participant/QoS setup, the Bus (typed writers/readers and one event
# queue of samples validated by the core's validate.hpp), and IDL <-> core conversion.
#
# The default profile deploy/profiles/localhost.xml is embedded into the library at build
# time (regenerated when the XML changes), so it stays the single source of truth and
# processes need no profile file at run time.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
# libcrypto: the GUID prefix of an authenticated identity (SHA-256 of its certificate
# subject); Fast DDS's own DDS Security plugins link it already.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

set(VANTAGE_DDS_DEFAULT_PROFILE ${PROJECT_SOURCE_DIR}/deploy/profiles/localhost.xml)
set(VANTAGE_DDS_EMBEDDED_PROFILE ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_profile.cpp)
add_custom_command(
  OUTPUT ${VANTAGE_DDS_EMBEDDED_PROFILE}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${VANTAGE_DDS_DEFAULT_PROFILE}
          -DOUTPUT=${VANTAGE_DDS_EMBEDDED_PROFILE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_profile.cmake
  DEPENDS ${VANTAGE_DDS_DEFAULT_PROFILE} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_profile.cmake
  COMMENT "Embedding deploy/profiles/localhost.xml (built-in DDS profile)"
  VERBATIM)

add_library(vantage_dds STATIC
  src/bus.cpp
  src/bus_discovery.cpp
  src/bus_endpoints.cpp
  src/bus_security.cpp
  src/peer_table.cpp
  src/disposal_filter.cpp
  src/convert.cpp
  src/fastdds_log.cpp
  src/profiles.cpp
  src/ros2.cpp
  src/view_feed.cpp
  src/static_discovery.cpp
  ${VANTAGE_DDS_EMBEDDED_PROFILE})
target_include_directories(vantage_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# vantage_idl is public: convert.hpp and qos.hpp expose the generated and Fast DDS types.
target_link_libraries(vantage_dds PUBLIC vantage_protocol vantage_idl vantage_ros2_idl fastrtps fastcdr PRIVATE OpenSSL::Crypto)
vantage_set_warnings(vantage_dds)

# vantage_ros2_mirror: the mission's record lines on ROS 2 topics (vantage_world --ros2,
# docs/ros2.md). A library of its own: it reads the record (io) and draws the estimation's
# ellipses, which the DDS library itself does not depend on.
add_library(vantage_ros2_mirror STATIC src/ros2_mirror.cpp)
target_link_libraries(vantage_ros2_mirror PUBLIC vantage_dds vantage_io vantage_estimation)
vantage_set_warnings(vantage_ros2_mirror)
