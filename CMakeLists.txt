cmake_minimum_required(VERSION 3.18...3.30)

# The version lives in one place: this line. pyproject.toml reads it back (see [tool.scikit-build.metadata]).
project(loadersim VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Motion planning and servo control of a 2-DOF wheel-loader driving simulator")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LOADERSIM_BUILD_TESTS "Build the GoogleTest suite (needs libgtest-dev)" OFF)
option(LOADERSIM_BUILD_BENCH "Build the Google Benchmark programs (needs libbenchmark-dev)" OFF)
if(SKBUILD)
  set(loadersim_python_default ON)
else()
  set(loadersim_python_default OFF)
endif()
option(LOADERSIM_BUILD_PYTHON "Build the pybind11 module loadersim._core" ${loadersim_python_default})
option(LOADERSIM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(LOADERSIM_BUILD_CLI "Build the loadersim-controller binary (needs libtomlplusplus-dev)" ON)
option(LOADERSIM_NATIVE "Compile for the build machine's CPU (-march=native); off for portable binaries" OFF)
option(LOADERSIM_FUZZ "Build the fuzz targets with libFuzzer (needs clang, e.g. clang++-14 and libclang-rt-14-dev)" OFF)
set(LOADERSIM_SANITIZE "" CACHE STRING
    "Build everything with these sanitizers, e.g. address,undefined (a UBSan report then fails the run)")

if(LOADERSIM_SANITIZE)
  # -fno-sanitize-recover: UBSan's reports abort instead of printing and going on, so that a test fails on one
  # -O1 -g1: the sanitizers' usual level; -O2/-O3 with ASan takes minutes a file on the Eigen-heavy sources
  add_compile_options(-fsanitize=${LOADERSIM_SANITIZE} -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=${LOADERSIM_SANITIZE})
  if(LOADERSIM_SANITIZE MATCHES "address")
    add_compile_definitions(LOADERSIM_ASAN=1)  # clang has no __SANITIZE_ADDRESS__ before version 15
  endif()
endif()
if(LOADERSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LOADERSIM_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage of every library the targets call
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Eigen: Debian's libeigen3-dev is found in /usr; PyPI's cmeel-eigen lives under site-packages/cmeel.prefix,
# which CMake does not search by itself, so ask cmeel where it is when a Python interpreter is around.
find_package(Python COMPONENTS Interpreter)
if(Python_Interpreter_FOUND)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m cmeel cmake
                  OUTPUT_VARIABLE LOADERSIM_CMEEL_PREFIX OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(LOADERSIM_CMEEL_PREFIX)
    list(APPEND CMAKE_PREFIX_PATH ${LOADERSIM_CMEEL_PREFIX})
  endif()
endif()
find_package(Eigen3 3.4 CONFIG REQUIRED)

add_library(loadersim_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(loadersim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                      -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast)
  if(LOADERSIM_WARNINGS_AS_ERRORS)
    target_compile_options(loadersim_warnings INTERFACE -Werror)
  endif()
  if(LOADERSIM_NATIVE)
    target_compile_options(loadersim_warnings INTERFACE -march=native)
  endif()
endif()

add_subdirectory(cpp/kinematics)
add_subdirectory(cpp/hydraulics)
add_subdirectory(cpp/plant)
add_subdirectory(cpp/controller)
add_subdirectory(cpp/sim)
add_subdirectory(cpp/planner)
add_subdirectory(cpp/config)
add_subdirectory(cpp/live)
add_subdirectory(cpp/inputs)
if(LOADERSIM_BUILD_CLI)
  include(GNUInstallDirs)
  add_subdirectory(cpp/cli)
endif()

if(LOADERSIM_BUILD_PYTHON)
  add_subdirectory(cpp/bindings)
endif()

if(LOADERSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LOADERSIM_BUILD_TESTS OR LOADERSIM_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()

if(LOADERSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---- Exported CMake package: find_package(loadersim) gives loadersim::kinematics -------------------------
if(NOT SKBUILD)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(TARGETS loadersim_kinematics loadersim_hydraulics loadersim_plant loadersim_controller loadersim_sim loadersim_planner loadersim_config loadersim_live loadersim_inputs loadersim_warnings
          EXPORT loadersimTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY cpp/kinematics/include/ cpp/hydraulics/include/ cpp/plant/include/ cpp/controller/include/ cpp/sim/include/ cpp/planner/include/ cpp/config/include/ cpp/live/include/ cpp/inputs/include/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT loadersimTargets NAMESPACE loadersim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/loadersim)
  configure_package_config_file(cmake/loadersimConfig.cmake.in
                                ${CMAKE_CURRENT_BINARY_DIR}/loadersimConfig.cmake
                                INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/loadersim)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/loadersimConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/loadersimConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/loadersimConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/loadersim)
endif()
