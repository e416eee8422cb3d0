#include "config_file.hpp"

#include <cstdio>
#include <fstream>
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

bool parse_toml_text(std::string_view text, const std::string& path, config::Node& doc, std::string& error) {
  if (text.size() > kMaxConfigBytes)
    return error = path + ": " + std::to_string(text.size()) + " bytes; a configuration is at most " +
                   std::to_string(kMaxConfigBytes), false;
  toml::table table;
  try {  // this toml++ build reports parse errors as exceptions (non-real-time code: fine)
    table = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    // toml++ quotes the character it saw, which may be a newline or another control byte: escaped, so that the
    // message stays one line (found by fuzz_config)
    std::string what;
    for (const char c : e.description()) {
      if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) {
        what += c;
      } else {
        char hex[8];
        std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(c));
        what += c == '\n' ? std::string("\\n") : c == '\t' ? std::string("\\t") : std::string(hex);
      }
    }
    std::ostringstream o;
    if (e.source().begin.line == 0) o << path << ": cannot parse: " << what;
    else o << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": not valid TOML: " << what;
    error = o.str();
    return false;
  }
  doc = convert(path, table);
  doc.where = path + ":1:1";
  return true;
}

bool parse_toml(const std::string& path, config::Node& doc, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return error = path + ": cannot read", false;
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {  // stops reading once past the limit
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxConfigBytes) break;
  }
  if (in.bad()) return error = path + ": cannot read (the read failed)", false;
  if (text.size() > kMaxConfigBytes)  // read only this far: its real size is not known
    return error = path + ": more than " + std::to_string(kMaxConfigBytes) + " bytes; a configuration is at most " +
                   std::to_string(kMaxConfigBytes), false;
  return parse_toml_text(text, path, doc, error);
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

bool read_config_text(std::string_view text, const std::string& path, FileConfig& out, std::string& error) {
  out = FileConfig{};
  out.path = path;
  config::Node doc;
  if (!parse_toml_text(text, path, doc, error)) return false;
  return apply(path, doc, out, {}, error);
}

bool read_config(const std::string& path, FileConfig& out, std::string& error) {
  out = FileConfig{};
  out.path = path;
  config::Node doc;
  if (!parse_toml(path, doc, error)) return false;
  return apply(path, doc, out, {}, error);
}

namespace {
config::ReadOptions gain_options() {
  config::ReadOptions options;
  options.sections = {"controller"};
  options.sections_message = "a gain file holds only the [controller] section";
  return options;
}
}  // namespace

bool read_gains_text(std::string_view text, const std::string& path, FileConfig& cfg, std::string& error) {
  config::Node doc;
  if (!parse_toml_text(text, path, doc, error)) return false;
  return apply(path, doc, cfg, gain_options(), error);
}

bool read_gains(const std::string& path, FileConfig& cfg, std::string& error) {
  config::Node doc;
  if (!parse_toml(path, doc, error)) return false;
  return apply(path, doc, cfg, gain_options(), error);
}

bool build_simulator(const FileConfig& cfg, Simulator& sim, std::string& error) {
  if (ConfigError e = sim.configure(cfg.params.system)) {
    error = cfg.locate(e.field) + ": " + e.field + ": " + e.message;
    return false;
  }
  return true;
}

}  // namespace loadersim::cli
