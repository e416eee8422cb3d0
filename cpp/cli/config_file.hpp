// Reading a loadersim TOML file in C++ for the controller binary: toml++ parses the file into a plain document
// (loadersim/config/document.hpp), and the one configuration reader (loadersim/config/schema.hpp, which the
// Python package uses too) checks and applies it. docs/configuration.md lists every key. Not real-time.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <string_view>

#include "loadersim/config/document.hpp"
#include "loadersim/config/schema.hpp"

namespace loadersim::cli {

struct FileConfig {
  config::ConfigParams params;               // the file's values over the defaults
  std::map<std::string, std::string> where;  // dotted field → "file:line:column" where it is written
  std::string path;

  /// "file:line:column" of a field, or of the nearest table that holds it, or the file.
  std::string locate(const std::string& field) const;
};

/// A configuration or gain file larger than this is refused before it is parsed (a real one is a few kB).
constexpr std::size_t kMaxConfigBytes = 1 << 20;

/// Parses `path` with toml++ into a document whose nodes carry "file:line:column". On error returns false and sets
/// `error` to one line "file:line:column: not valid TOML: …" (or "file: cannot read: …", or its size).
bool parse_toml(const std::string& path, config::Node& doc, std::string& error);
/// The same on the file's text, `path` naming it (what the fuzz targets call).
bool parse_toml_text(std::string_view text, const std::string& path, config::Node& doc, std::string& error);

/// Reads a configuration over the defaults. On error returns false and sets `error` to one line
/// "file:line:column: field: message".
bool read_config(const std::string& path, FileConfig& out, std::string& error);
bool read_config_text(std::string_view text, const std::string& path, FileConfig& out, std::string& error);

/// Overlays a gain file (only a [controller] section, same keys as in a configuration) on `cfg`, which
/// read_config filled. Fields it sets are located in the gain file for later error messages.
bool read_gains(const std::string& path, FileConfig& cfg, std::string& error);
bool read_gains_text(std::string_view text, const std::string& path, FileConfig& cfg, std::string& error);

/// Builds the simulator from the file's parameters (semantic checks in the C++ configure() calls): the
/// controller's model from [mechanism] and [hydraulics], the plant from those scaled by [truth]. On error
/// returns false with `error` naming file:line:column and the field.
bool build_simulator(const FileConfig& cfg, Simulator& sim, std::string& error);

}  // namespace loadersim::cli
