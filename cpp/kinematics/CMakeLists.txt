add_library(loadersim_kinematics STATIC
  src/configure.cpp
  src/kinematics.cpp
  src/dynamics.cpp
  src/params.cpp
  src/dynamics_map.cpp
)
add_library(loadersim::kinematics ALIAS loadersim_kinematics)
set_target_properties(loadersim_kinematics PROPERTIES EXPORT_NAME kinematics)
target_include_directories(loadersim_kinematics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(loadersim_kinematics PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:loadersim_warnings>)
target_compile_features(loadersim_kinematics PUBLIC cxx_std_17)
