# The hydraulic hardware as described: valve, cylinder and supply parameters, their validation, and the
# formulas of their geometry (areas, valve gain, chamber volumes). Shared vocabulary of the plant (what is true)
# and of the controller's model (what it assumes); neither depends on the other.
add_library(loadersim_hydraulics STATIC src/params.cpp)
add_library(loadersim::hydraulics ALIAS loadersim_hydraulics)
set_target_properties(loadersim_hydraulics PROPERTIES EXPORT_NAME hydraulics)
target_include_directories(loadersim_hydraulics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(loadersim_hydraulics PUBLIC loadersim::kinematics PRIVATE $<BUILD_INTERFACE:loadersim_warnings>)
