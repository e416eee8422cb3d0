add_library(loadersim_plant STATIC src/plant.cpp)
add_library(loadersim::plant ALIAS loadersim_plant)
set_target_properties(loadersim_plant PROPERTIES EXPORT_NAME plant)
target_include_directories(loadersim_plant PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(loadersim_plant PUBLIC loadersim::kinematics PRIVATE $<BUILD_INTERFACE:loadersim_warnings>)
