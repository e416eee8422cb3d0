# The live controller's real-time core: the cue parser and stream, the SPSC rings, the I/O interface (with the plant
# model behind it for software in the loop) and the per-sample step. No sockets and no threads here: the binary's
# live loop (cpp/cli) owns those.
add_library(loadersim_live STATIC src/cue.cpp src/io.cpp src/live.cpp src/telemetry.cpp src/histogram.cpp)
add_library(loadersim::live ALIAS loadersim_live)
set_target_properties(loadersim_live PROPERTIES EXPORT_NAME live)
target_include_directories(loadersim_live PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(loadersim_live PUBLIC loadersim::planner loadersim::sim PRIVATE $<BUILD_INTERFACE:loadersim_warnings>)
