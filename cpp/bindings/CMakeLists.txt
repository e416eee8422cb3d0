set(PYBIND11_FINDPYTHON ON)
find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
# Outside scikit-build (a plain CMake build with LOADERSIM_BUILD_PYTHON=ON), ask pybind11 where it lives.
if(NOT pybind11_DIR)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                  OUTPUT_VARIABLE pybind11_DIR OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_core MODULE module.cpp kinematics.cpp plant.cpp controller.cpp sim.cpp config.cpp planner.cpp live.cpp)
target_link_libraries(_core PRIVATE loadersim::kinematics loadersim::sim loadersim::config loadersim::planner loadersim::live loadersim_warnings)
target_compile_definitions(_core PRIVATE LOADERSIM_VERSION="${PROJECT_VERSION}")
install(TARGETS _core DESTINATION loadersim)
