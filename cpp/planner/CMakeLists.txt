# The motion planner's parameters (header-only for now; the live planner of the "Live controller" issue lands here).
add_library(loadersim_planner INTERFACE)
add_library(loadersim::planner ALIAS loadersim_planner)
set_target_properties(loadersim_planner PROPERTIES EXPORT_NAME planner)
target_include_directories(loadersim_planner INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
