add_library(loadersim_sim STATIC src/simulator.cpp)
add_library(loadersim::sim ALIAS loadersim_sim)
set_target_properties(loadersim_sim PROPERTIES EXPORT_NAME sim)
target_include_directories(loadersim_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(loadersim_sim PUBLIC loadersim::controller loadersim::plant PRIVATE $<BUILD_INTERFACE:loadersim_warnings>)
