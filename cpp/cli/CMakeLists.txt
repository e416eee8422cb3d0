# The controller binary. It reads TOML with toml++ (Debian: libtomlplusplus-dev); without it the binary is
# skipped with a message (the libraries and the Python package do not need it).
find_package(tomlplusplus CONFIG QUIET)
if(NOT tomlplusplus_FOUND)
  message(STATUS "loadersim: toml++ not found (libtomlplusplus-dev): loadersim-controller is not built")
  return()
endif()
find_package(Threads REQUIRED)
add_executable(loadersim-controller main.cpp config_file.cpp live_io.cpp live_loop.cpp)
target_link_libraries(loadersim-controller PRIVATE loadersim::config loadersim::inputs loadersim::live tomlplusplus::tomlplusplus Threads::Threads loadersim_warnings)
target_compile_definitions(loadersim-controller PRIVATE LOADERSIM_VERSION="${PROJECT_VERSION}")
if(SKBUILD)
  # pip install: the wheel's scripts directory, which pip installs into the environment's bin/ (Scripts\ on
  # Windows), so that the binary is on the venv's PATH beside the `loadersim` command.
  install(TARGETS loadersim-controller RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR})
else()
  install(TARGETS loadersim-controller RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
