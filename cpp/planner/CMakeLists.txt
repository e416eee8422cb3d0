# The motion planner: its parameters (PlanParams, the [plan] section), the Butterworth filters, the planner's limits
# and the causal chain from the loader's rates to the governed reference, one sample at a time (planner.hpp). Used
# offline by Python's plan() and live by loadersim-controller --live. It knows the rig through the controller's
# ServoModel, never the plant.
add_library(loadersim_planner STATIC src/filter.cpp src/planner.cpp)
add_library(loadersim::planner ALIAS loadersim_planner)
set_target_properties(loadersim_planner PROPERTIES EXPORT_NAME planner)
target_include_directories(loadersim_planner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(loadersim_planner PUBLIC loadersim::controller PRIVATE $<BUILD_INTERFACE:loadersim_warnings>)
