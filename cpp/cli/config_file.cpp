#include "config_file.hpp"

#include <sstream>
#include <toml++/toml.h>

namespace loadersim::cli {
namespace {

std::string at(const std::string& path, const toml::node& n) {
  const toml::source_region& r = n.source();
  std::ostringstream o;
  o << path << ":" << r.begin.line << ":" << r.begin.column;
  return o.str();
}

// toml++'s tree as a plain document; dates and times, which no key takes, become nodes the reader refuses.
config::Node convert(const std::string& path, const toml::node& n) {
  config::Node out;
  if (const toml::table* t = n.as_table()) {
    out = config::Node::table();
    for (auto&& [k, v] : *t) {
      out.keys.emplace_back(k.str());
      out.items.push_back(convert(path, v));
    }
  } else if (const toml::array* a = n.as_array()) {
    out = config::Node::array();
    for (const toml::node& v : *a) out.items.push_back(convert(path, v));
  } else if (n.is_boolean()) {
    out = config::Node::of_bool(n.value<bool>().value_or(false));
  } else if (n.is_integer()) {
    out = config::Node::of_integer(n.value<std::int64_t>().value_or(0));
  } else if (n.is_floating_point()) {
    out = config::Node::of(n.value<double>().value_or(0.0));
  } else if (n.is_string()) {
    out = config::Node::of_text(n.value<std::string>().value_or(""));
  } else {
    out = config::Node::other("a date or time");
  }
  out.where = at(path, n);
  return out;
}

bool apply(const std::string& path, const config::Node& doc, FileConfig& cfg, const config::ReadOptions& options,
           std::string& error) {
  std::vector<std::pair<std::string, std::string>> locations;
  config::collect_locations(doc, "", locations);
  for (const auto& [key, where] : locations) cfg.where[key] = where;
  std::string where;
  if (const ConfigError e = config::read(doc, cfg.params, options, &where)) {
    error = (where.empty() ? path : where) + ": " + e.field + ": " + e.message;
    return false;
  }
  return true;
}

}  // namespace

bool parse_toml(const std::string& path, config::Node& doc, std::string& error) {
  toml::table table;
  try {  // this toml++ build reports parse errors as exceptions (non-real-time code: fine)
    table = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    if (e.source().begin.line == 0) o << path << ": cannot read or parse: " << e.description();
    else o << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": not valid TOML: " << e.description();
    error = o.str();
    return false;
  }
  doc = convert(path, table);
  doc.where = path + ":1:1";
  return true;
}

std::string FileConfig::locate(const std::string& field) const {
  std::string f = field.substr(0, field.find('['));
  while (!f.empty()) {
    const auto it = where.find(f);
    if (it != where.end()) return it->second;
    const auto dot = f.find_last_of('.');
    if (dot == std::string::npos) break;
    f = f.substr(0, dot);
  }
  return path;
}

bool read_config(const std::string& path, FileConfig& out, std::string& error) {
  out = FileConfig{};
  out.path = path;
  config::Node doc;
  if (!parse_toml(path, doc, error)) return false;
  return apply(path, doc, out, {}, error);
}

bool read_gains(const std::string& path, FileConfig& cfg, std::string& error) {
  config::Node doc;
  if (!parse_toml(path, doc, error)) return false;
  config::ReadOptions options;
  options.sections = {"controller"};
  options.sections_message = "a gain file holds only the [controller] section";
  return apply(path, doc, cfg, options, error);
}

bool build_simulator(const FileConfig& cfg, Simulator& sim, std::string& error) {
  if (ConfigError e = sim.configure(cfg.params.system)) {
    error = cfg.locate(e.field) + ": " + e.field + ": " + e.message;
    return false;
  }
  return true;
}

}  // namespace loadersim::cli
