# The configuration schema: every key of a loadersim TOML file declared once (name, type, unit, default, range,
# doc line), the reader and writer of a configuration document driven by that table, and its JSON and Markdown
# forms. Both the controller binary (through toml++, cpp/cli) and the Python package (through the binding) read
# with it. It needs no TOML library: the document is a plain tree (loadersim/config/document.hpp).
add_library(loadersim_config STATIC src/schema.cpp src/document.cpp)
add_library(loadersim::config ALIAS loadersim_config)
set_target_properties(loadersim_config PROPERTIES EXPORT_NAME config)
target_include_directories(loadersim_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(loadersim_config PUBLIC loadersim::sim loadersim::planner loadersim::live PRIVATE $<BUILD_INTERFACE:loadersim_warnings>)
