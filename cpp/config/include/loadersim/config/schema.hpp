// The configuration schema: every key of a loadersim configuration, declared once.
//
// One table (config_fields()) gives, for each key, its dotted name, type, unit, default (read from the default
// parameters), range, a doc line and how it maps onto the C++ parameter structs. Everything else is driven by it:
//   - read(): the one reader of a configuration document, used by the controller binary (a TOML file through
//     toml++) and by Python (a dict through the binding); absent keys keep their value;
//   - write(): the complete document (what --print-config and Config.to_dict() give);
//   - validate(): the ranges of the table, checked on parameters set from code;
//   - markdown(): docs/configuration.md (a test fails when the checked-in copy is stale).
// The reader checks the form (known keys, types, shapes, finiteness, choices) and the range of each number. What
// involves several fields (rod < bore, soft limits inside the end stops, the geometry) is checked where the
// parameters are used: Mechanism::configure, validate(HydraulicParams), Controller/Supervisor/Simulator::configure.
// A gtest holds the ranges here and the single-field checks there together. Not real-time.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "loadersim/config/document.hpp"
#include "loadersim/live/live.hpp"
#include "loadersim/planner/params.hpp"
#include "loadersim/sim/simulator.hpp"

namespace loadersim::config {

/// Everything a configuration file holds: the system a Simulator is configured with, the plan section and the
/// live controller's.
struct ConfigParams {
  SystemParams system;
  PlanParams plan;
  LiveParams live;
};

enum class FieldType {
  kReal,     // a finite number
  kReals,    // a list of `size` finite numbers
  kMatrix3,  // a 3x3 matrix, or [a, b, c] for its diagonal
  kInteger,  // a whole number (TOML integer), within `range`
  kBoolean,  // true or false
  kChoice,   // one of `choices`
};

/// The allowed interval of a number (each element of a list): [lo, hi], either end open or unbounded.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double v) const noexcept {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  bool bounded() const noexcept { return lo > -std::numeric_limits<double>::infinity() || hi < std::numeric_limits<double>::infinity(); }
  /// "in (0, 1]", ">= 0", "> 0", "<= 5", or "" when unbounded.
  std::string text() const;
};

struct Field {
  std::string key;                   // dotted name, e.g. "hydraulics.actuator1.valve.rated_flow_m3ps"
  FieldType type = FieldType::kReal;
  int size = 1;                      // kReals: how many numbers
  std::string unit;                  // SI unit of the value as written ("Pa", "m3/s", "deg"), "" if none
  Range range;                       // each number; integers default to [0, 1e9]
  std::vector<std::string> choices;  // kChoice
  std::string doc;                   // one line
  bool all_or_none = false;          // its table gives every such field or none (mechanism.points)
  std::string written_if;            // a sibling number: the table is written only when it is nonzero
  std::string required_if_nonzero;   // a sibling that must be given when this number is nonzero
  std::function<Node(const ConfigParams&)> get;         // the value in the document's form
  std::function<void(ConfigParams&, const Node&)> set;  // applies a value read() has checked

  /// The last part of the key ("rated_flow_m3ps"), and the table that holds it ("hydraulics.actuator1.valve").
  std::string name() const;
  std::string table() const;
};

/// The table, in document order (built once; the references stay valid for the program's life).
const std::vector<Field>& config_fields();
/// The field of a dotted key, or null.
const Field* find_field(const std::string& key);

struct ReadOptions {
  std::vector<std::string> sections;  // top-level tables allowed; empty: every section of the schema
  std::string sections_message;       // the error for another section (default: "unknown section (known: …)")
};

/// Applies `doc` over `params`: every key written replaces the value, absent keys keep theirs. Checks the form
/// and the ranges in table order; on error returns the field (with [i] for a list element) and a message, and
/// sets `where` to the location of the offending node (its Node::where, else the nearest table's). `params` may
/// then be partly applied.
ConfigError read(const Node& doc, ConfigParams& params, const ReadOptions& options = {}, std::string* where = nullptr);

/// Sets one key by its dotted name, with the reader's checks of that key (not the table rules of read(), which
/// concern a whole table): an unknown key or a bad value is an error and leaves `params` unchanged.
ConfigError assign(ConfigParams& params, const std::string& key, const Node& value);

/// The complete document for `params`: every key (tables of massless optional bodies left out).
Node write(const ConfigParams& params);

/// The ranges of the table checked on `params` (the fields whose key starts with `prefix`, e.g. "plan.").
ConfigError validate(const ConfigParams& params, const std::string& prefix = "");
/// The [plan] section's ranges.
ConfigError validate(const PlanParams& plan);

/// docs/configuration.md: every key with its type, unit, default, range and doc line, table by table.
std::string markdown();

/// "file:line:column" of every node of `doc` that carries one, by dotted key (tables too).
void collect_locations(const Node& doc, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out);

}  // namespace loadersim::config
