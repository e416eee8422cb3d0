find_package(GTest REQUIRED)
include(GoogleTest)

# The Taylor-arithmetic test oracle (cpp/oracle.hpp): it runs the library's own position chain, a private header
# of cpp/kinematics, on Jets, so it alone sees cpp/kinematics/src.
add_library(loadersim_kinematics_oracle STATIC cpp/oracle.cpp)
target_include_directories(loadersim_kinematics_oracle PRIVATE ${PROJECT_SOURCE_DIR}/cpp/kinematics/src)
target_link_libraries(loadersim_kinematics_oracle PUBLIC loadersim::kinematics PRIVATE loadersim_warnings)

add_executable(loadersim_tests
  cpp/test_kinematics.cpp
  cpp/test_dynamics.cpp
  cpp/test_params.cpp
  cpp/test_allocation.cpp
  cpp/test_oracle.cpp
  cpp/alloc_guard.cpp
  cpp/test_plant.cpp
  cpp/test_pid.cpp
  cpp/test_closed_loop.cpp
  cpp/test_supervisor.cpp
  cpp/test_governor.cpp
  cpp/test_linearize.cpp
  cpp/test_servo_model.cpp
  cpp/test_dynamics_map.cpp
  cpp/test_random.cpp
  cpp/test_config.cpp
  cpp/test_planner.cpp
  cpp/test_live.cpp
  cpp/test_inputs.cpp
)
target_link_libraries(loadersim_tests PRIVATE loadersim::kinematics loadersim_kinematics_oracle loadersim::plant loadersim::controller loadersim::sim loadersim::config loadersim::planner loadersim::live loadersim::inputs GTest::gtest GTest::gtest_main loadersim_warnings)
gtest_discover_tests(loadersim_tests DISCOVERY_TIMEOUT 60)

# The exported package works for another CMake project: install into the build tree, then configure and
# build tests/consumer against it.
add_test(NAME cmake_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DPREFIX_PATH=${LOADERSIM_CMEEL_PREFIX}
    -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)

# What the C++ library computes at fixed states, for the Python bindings' agreement test.
add_executable(reference_dump cpp/reference_dump.cpp)
target_link_libraries(reference_dump PRIVATE loadersim::kinematics loadersim_warnings)
add_test(NAME reference_dump_runs COMMAND reference_dump)

# The controller library builds and links without the plant: a program that links loadersim::controller alone.
add_executable(controller_standalone cpp/controller_standalone.cpp)
target_link_libraries(controller_standalone PRIVATE loadersim::controller loadersim_warnings)
add_test(NAME controller_links_without_the_plant COMMAND controller_standalone)
