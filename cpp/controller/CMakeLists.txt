# The fixed-step servo controller: its model of the rig (ServoModel), the PID value type, the cascade (outer
# position PID with inverse-dynamics feed-forward, inner force loop with flow feed-forward), its linear form, and
# the supervisor (cpp/controller/README.md). It knows the rig only through ServoModel: it neither includes nor
# links the plant (cpp/plant), which is what lets it be linked against hardware I/O alone. The check below, and
# the controller_standalone test, keep it so.
add_library(loadersim_controller STATIC src/servo_model.cpp src/controller.cpp src/linearize.cpp src/supervisor.cpp)
add_library(loadersim::controller ALIAS loadersim_controller)
set_target_properties(loadersim_controller PROPERTIES EXPORT_NAME controller)
target_include_directories(loadersim_controller PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(loadersim_controller PUBLIC loadersim::hydraulics loadersim::kinematics
                      PRIVATE $<BUILD_INTERFACE:loadersim_warnings>)

get_target_property(loadersim_controller_links loadersim_controller LINK_LIBRARIES)
foreach(lib IN LISTS loadersim_controller_links)
  if(lib MATCHES "^loadersim(::|_)(plant|sim)$")
    message(FATAL_ERROR "loadersim_controller must not link ${lib}: the controller knows only its ServoModel")
  endif()
endforeach()
