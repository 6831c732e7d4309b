# vantage_view: what a run looks like in Foxglove/Lichtblick (docs/view.md): the MCAP writer,
# the scene, target and plan messages built from record lines, and the vendored Foxglove
# JSON Schemas. No DDS headers.
file(GLOB VANTAGE_VIEW_SCHEMAS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/schemas/*.json)
set(VANTAGE_VIEW_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp)
add_custom_command(
  OUTPUT ${VANTAGE_VIEW_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DSCHEMA_DIR=${CMAKE_CURRENT_SOURCE_DIR}/schemas -DOUTPUT=${VANTAGE_VIEW_EMBEDDED}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_schemas.cmake
  DEPENDS ${VANTAGE_VIEW_SCHEMAS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_schemas.cmake
  COMMENT "Embedding the Foxglove schemas")
add_library(vantage_view STATIC src/mcap_writer.cpp src/view_messages.cpp src/record_view.cpp src/joined_view.cpp ${VANTAGE_VIEW_EMBEDDED})
target_include_directories(vantage_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_view PUBLIC vantage_io PRIVATE nlohmann_json::nlohmann_json)
vantage_set_warnings(vantage_view)
# A JSON Schema text is longer than ISO C++ asks compilers to take in one literal.
set_source_files_properties(${VANTAGE_VIEW_EMBEDDED} PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)

# vantage_view_live: the live view's Foxglove WebSocket server (websocketpp on standalone
# asio). C++17: websocketpp 0.8.2 does not compile as C++20.
find_package(Threads REQUIRED)
add_library(vantage_view_live STATIC src/live_server.cpp)
set_target_properties(vantage_view_live PROPERTIES CXX_STANDARD 17)
target_include_directories(vantage_view_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(vantage_view_live PRIVATE ASIO_STANDALONE)
target_link_libraries(vantage_view_live PUBLIC vantage_protocol PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
vantage_set_warnings(vantage_view_live)
