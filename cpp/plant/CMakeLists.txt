# The true plant: valve-controlled cylinders on the mechanism, its fixed-step integration, its linearisation,
# and the factors by which it differs from the rig as described ([truth]).
add_library(loadersim_plant STATIC src/plant.cpp src/linearize.cpp src/truth.cpp)
add_library(loadersim::plant ALIAS loadersim_plant)
set_target_properties(loadersim_plant PROPERTIES EXPORT_NAME plant)
target_include_directories(loadersim_plant PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(loadersim_plant PUBLIC loadersim::hydraulics loadersim::kinematics
                      PRIVATE $<BUILD_INTERFACE:loadersim_warnings>)
