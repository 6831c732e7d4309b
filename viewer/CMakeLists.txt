# vantage_view: joins a run by DDS domain and run id and serves its live view (docs/view.md,
# "Joining a run: vantage_view"). The target is vantage_viewer (vantage_view is the view
# library of common/view); the program is vantage_view.
if(VANTAGE_BUILD_DDS)
  add_executable(vantage_viewer main.cpp)
  set_target_properties(vantage_viewer PROPERTIES OUTPUT_NAME vantage_view)
  target_link_libraries(vantage_viewer PRIVATE vantage_view vantage_view_live vantage_dds vantage_node_runner vantage_app CLI11::CLI11)
  vantage_set_warnings(vantage_viewer)
endif()
