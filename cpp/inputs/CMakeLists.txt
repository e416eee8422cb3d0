# The binary's file inputs that need no third-party parser: the reference CSV reader and its resampling. A
# library, so that the fuzz targets (fuzz/) and a C++ user call the same code as the binary.
add_library(loadersim_inputs STATIC src/reference.cpp)
add_library(loadersim::inputs ALIAS loadersim_inputs)
set_target_properties(loadersim_inputs PROPERTIES EXPORT_NAME inputs)
target_include_directories(loadersim_inputs PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(loadersim_inputs PUBLIC loadersim::kinematics PRIVATE $<BUILD_INTERFACE:loadersim_warnings>)
