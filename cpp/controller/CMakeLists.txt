# The fixed-step servo controller. For now the PID value type (header-only); the cascade, the sensor model and
# the supervisor join it (see cpp/controller/README.md).
add_library(loadersim_controller INTERFACE)
add_library(loadersim::controller ALIAS loadersim_controller)
set_target_properties(loadersim_controller PROPERTIES EXPORT_NAME controller)
target_include_directories(loadersim_controller INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(loadersim_controller INTERFACE loadersim::plant)
