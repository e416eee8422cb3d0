// Reading a loadersim TOML file in C++ (toml++), for the controller binary. Same schema as the Python side
// (python/harness/loadersim/config.py and settings.py; configs/default.toml shows every key). Not real-time.
#pragma once

#include <map>
#include <string>

#include "loadersim/sim/simulator.hpp"

namespace loadersim::cli {

struct FileConfig {
  MechanismParams mechanism = MechanismParams::defaults();
  HydraulicParams hydraulics;
  PlantTruth truth;             // [truth]: how the simulated plant differs from the rig described above
  SensorParams sensors;
  ControllerParams controller = ControllerParams::defaults();
  SupervisorParams supervisor;
  SimulationParams simulation;
  std::map<std::string, std::string> where;  // dotted field → "file:line:column" where it is written
  std::string path;

  /// "file:line:column" of a field, or of the nearest table that holds it, or the file.
  std::string locate(const std::string& field) const;
};

/// Parses and checks the form of `path` (known keys, types, lengths). On error returns false and sets
/// `error` to one line "file:line:column: field: message".
bool read_config(const std::string& path, FileConfig& out, std::string& error);

/// Overlays a gain file (only a [controller] section, same keys as in a configuration) on `cfg`, which
/// read_config filled. Fields it sets are located in the gain file for later error messages.
bool read_gains(const std::string& path, FileConfig& cfg, std::string& error);

/// The file's parameters as one SystemParams (what Simulator::configure takes).
SystemParams system_params(const FileConfig& cfg);

/// Builds the simulator from the file's parameters (semantic checks in the C++ configure() calls): the
/// controller's model from [mechanism] and [hydraulics], the plant from those scaled by [truth]. On error
/// returns false with `error` naming file:line:column and the field.
bool build_simulator(const FileConfig& cfg, Simulator& sim, std::string& error);

}  // namespace loadersim::cli
