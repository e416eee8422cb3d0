# The fixed-step servo controller: PID value type, cascade (outer position PID with inverse-dynamics
# feed-forward, inner force loop with flow feed-forward). The supervisor joins it (cpp/controller/README.md).
add_library(loadersim_controller STATIC src/controller.cpp src/supervisor.cpp)
add_library(loadersim::controller ALIAS loadersim_controller)
set_target_properties(loadersim_controller PROPERTIES EXPORT_NAME controller)
target_include_directories(loadersim_controller PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(loadersim_controller PUBLIC loadersim::plant PRIVATE $<BUILD_INTERFACE:loadersim_warnings>)
