// The reader and writer of a configuration document, driven by the table of schema.cpp; the document's JSON and
// the table's Markdown. Not real-time.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "loadersim/config/schema.hpp"

namespace loadersim::config {

const Node* Node::find(const std::string& key) const {
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (keys[i] == key) return &items[i];
  return nullptr;
}

Node& Node::child(const std::string& key) {
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (keys[i] == key) return items[i];
  keys.push_back(key);
  items.push_back(Node::table());
  return items.back();
}

namespace {

// The shortest text that reads back to the same double ("20000.0001", "1e-06", "9007199254740992").
std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string num(double v, int digits) {
  std::ostringstream o;
  o.precision(digits);
  o << v;
  return o.str();
}

// A real as a value: the shortest text, with ".0" kept on whole numbers so that 3.0 does not read as an integer.
std::string real_text(double v) {
  std::string t = num(v);
  if (std::isfinite(v) && t.find_first_of(".eE") == std::string::npos) t += ".0";
  return t;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20) {
      std::ostringstream o;
      o << "\\u" << std::hex << std::setw(4) << std::setfill('0') << static_cast<int>(c);
      out += o.str();
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

}  // namespace

std::string describe(const Node& n) {
  switch (n.type) {
    case Node::Type::kBoolean: return n.boolean ? "true" : "false";
    case Node::Type::kInteger: return std::to_string(n.integer);
    case Node::Type::kReal: return real_text(n.real);
    case Node::Type::kString: return quoted(n.text.size() > 40 ? n.text.substr(0, 40) + "..." : n.text);
    case Node::Type::kOther: return n.text;
    case Node::Type::kArray: {
      if (n.items.size() > 4) return "[" + std::to_string(n.items.size()) + " items]";
      std::string s = "[";
      for (std::size_t i = 0; i < n.items.size(); ++i) s += (i ? ", " : "") + describe(n.items[i]);
      return s + "]";
    }
    case Node::Type::kTable: return "a table";
  }
  return "?";
}

std::string to_json(const Node& n) {
  switch (n.type) {
    case Node::Type::kBoolean: return n.boolean ? "true" : "false";
    case Node::Type::kInteger: return std::to_string(n.integer);
    case Node::Type::kReal: return std::isfinite(n.real) ? num(n.real, 17) : "null";
    case Node::Type::kString: return quoted(n.text);
    case Node::Type::kOther: return "null";
    case Node::Type::kArray: {
      std::string s = "[";
      for (std::size_t i = 0; i < n.items.size(); ++i) s += (i ? ", " : "") + to_json(n.items[i]);
      return s + "]";
    }
    case Node::Type::kTable: {
      std::string s = "{";
      for (std::size_t i = 0; i < n.items.size(); ++i) s += (i ? ", " : "") + quoted(n.keys[i]) + ": " + to_json(n.items[i]);
      return s + "}";
    }
  }
  return "null";
}

std::string Range::text() const {
  const bool has_lo = lo > -std::numeric_limits<double>::infinity();
  const bool has_hi = hi < std::numeric_limits<double>::infinity();
  if (has_lo && has_hi) return "in " + std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
  if (has_lo) return std::string(lo_open ? "> " : ">= ") + num(lo);
  if (has_hi) return std::string(hi_open ? "< " : "<= ") + num(hi);
  return "";
}

std::string Field::name() const { return key.substr(key.find_last_of('.') + 1); }
std::string Field::table() const {
  const auto dot = key.find_last_of('.');
  return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

namespace {

std::string join_key(const std::string& prefix, const std::string& key) { return prefix.empty() ? key : prefix + "." + key; }

// Does some field live in table `t` or below it?
bool is_table(const std::string& t) {
  const std::string p = t + ".";
  for (const Field& f : config_fields())
    if (f.key.compare(0, p.size(), p) == 0) return true;
  return false;
}

// The keys and sub-tables directly in table `t`, in table order.
std::vector<std::string> children(const std::string& t) {
  std::vector<std::string> out;
  const std::string p = t.empty() ? "" : t + ".";
  for (const Field& f : config_fields()) {
    if (f.key.compare(0, p.size(), p) != 0) continue;
    const std::string rest = f.key.substr(p.size());
    const std::string first = rest.substr(0, rest.find('.'));
    if (std::find(out.begin(), out.end(), first) == out.end()) out.push_back(first);
  }
  return out;
}

std::string joined(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

struct Reader {
  ConfigParams& params;
  const ReadOptions& options;
  std::string where;  // the location of the error

  ConfigError fail(const Node& at, const std::string& table_where, std::string field, std::string message) {
    where = at.where.empty() ? table_where : at.where;
    return {std::move(field), std::move(message)};
  }

  // A number's form and range; `name` is the field (with [i]).
  ConfigError number(const Field& f, const Node& v, const std::string& name, const std::string& tw) {
    if (!v.is_number()) return fail(v, tw, name, "expected a number, got " + describe(v));
    const double x = v.number();
    if (!std::isfinite(x)) return fail(v, tw, name, "must be finite, got " + describe(v));
    if (!f.range.contains(x))
      return fail(v, tw, name, "must be " + f.range.text() + (f.unit.empty() ? "" : " " + f.unit) + ", got " + describe(v));
    return {};
  }

  // Checks `v` against `f`; on success `out` is the value in the form Field::set takes.
  ConfigError check(const Field& f, const Node& v, const std::string& tw, Node& out) {
    out = v;
    switch (f.type) {
      case FieldType::kReal: return number(f, v, f.key, tw);
      case FieldType::kReals: {
        if (v.type != Node::Type::kArray || static_cast<int>(v.items.size()) != f.size)
          return fail(v, tw, f.key, "expected a list of " + std::to_string(f.size) + " numbers, got " + describe(v));
        for (std::size_t i = 0; i < v.items.size(); ++i)
          if (ConfigError e = number(f, v.items[i], f.key + "[" + std::to_string(i) + "]", tw)) return e;
        return {};
      }
      case FieldType::kMatrix3: {
        if (v.type != Node::Type::kArray || v.items.size() != 3)
          return fail(v, tw, f.key, "expected a 3x3 matrix or [Ixx, Iyy, Izz], got " + describe(v));
        if (v.items[0].type != Node::Type::kArray) {  // the diagonal
          out = Node::array();
          for (std::size_t r = 0; r < 3; ++r) {
            const std::string name = f.key + "[" + std::to_string(r) + "]";
            if (ConfigError e = number(f, v.items[r], name, tw)) return e;
            Node row = Node::array();
            for (std::size_t c = 0; c < 3; ++c) row.items.push_back(Node::of(r == c ? v.items[r].number() : 0.0));
            out.items.push_back(row);
          }
          return {};
        }
        for (std::size_t r = 0; r < 3; ++r) {
          const Node& row = v.items[r];
          const std::string name = f.key + "[" + std::to_string(r) + "]";
          if (row.type != Node::Type::kArray || row.items.size() != 3)
            return fail(row, tw, name, "expected a row of 3 numbers, got " + describe(row));
          for (std::size_t c = 0; c < 3; ++c)
            if (ConfigError e = number(f, row.items[c], name + "[" + std::to_string(c) + "]", tw)) return e;
        }
        return {};
      }
      case FieldType::kInteger:
        if (v.type != Node::Type::kInteger) return fail(v, tw, f.key, "expected an integer, got " + describe(v));
        // exactly, in integers (the bounds are whole numbers no larger than 2^53)
        if (v.integer < static_cast<std::int64_t>(f.range.lo) || v.integer > static_cast<std::int64_t>(f.range.hi))
          return fail(v, tw, f.key, "must be " + f.range.text() + ", got " + std::to_string(v.integer));
        return {};
      case FieldType::kBoolean:
        if (v.type != Node::Type::kBoolean) return fail(v, tw, f.key, "expected true or false, got " + describe(v));
        return {};
      case FieldType::kChoice: {
        std::vector<std::string> q;
        for (const std::string& c : f.choices) q.push_back("'" + c + "'");
        if (v.type != Node::Type::kString || std::find(f.choices.begin(), f.choices.end(), v.text) == f.choices.end())
          return fail(v, tw, f.key, "must be " + joined(q, " or ") + ", got " + describe(v));
        return {};
      }
    }
    return {};
  }

  ConfigError table(const Node& t, const std::string& prefix) {
    const std::string& tw = t.where;
    for (std::size_t i = 0; i < t.keys.size(); ++i) {  // every key known, every table a table
      const std::string key = join_key(prefix, t.keys[i]);
      const Node& v = t.items[i];
      if (t.keys[i].find('.') != std::string::npos || t.keys[i].empty())  // a quoted "a.b" is one key: no such key
        return fail(v, tw, key, std::string(prefix.empty() ? "unknown section" : "unknown key") + " (known: " +
                                    joined(children(prefix), ", ") + ")");
      if (prefix.empty() && !options.sections.empty() &&
          std::find(options.sections.begin(), options.sections.end(), key) == options.sections.end())
        return fail(v, tw, key, options.sections_message.empty() ? "not allowed here" : options.sections_message);
      if (find_field(key)) continue;
      if (!is_table(key)) {
        const std::string what = prefix.empty() ? "unknown section" : "unknown key";
        return fail(v, tw, key, what + " (known: " + joined(children(prefix), ", ") + ")");
      }
      if (!v.is_table()) return fail(v, tw, key, "expected a table, got " + describe(v));
    }
    std::vector<std::string> together, given;  // all-or-none fields of this table
    for (const Field& f : config_fields()) {
      if (f.table() != prefix) continue;
      const Node* v = t.find(f.name());
      if (f.all_or_none) {
        together.push_back(f.name());
        if (v) given.push_back(f.name());
      }
      if (!v) continue;
      Node value;
      if (ConfigError e = check(f, *v, tw, value)) return e;
      if (!f.required_if_nonzero.empty() && value.is_number() && value.number() != 0 && !t.find(f.required_if_nonzero))
        return fail(t, tw, join_key(prefix, f.required_if_nonzero),
                    "required when " + f.name() + " is given (no default fits this body)");
      f.set(params, value);
    }
    if (given.size() != together.size())  // present, so it gives them all (an empty table gives none of them)
      for (const std::string& name : together)
        if (!t.find(name))
          return fail(t, tw, join_key(prefix, name),
                      "missing; a [" + prefix + "] table must give all of " + joined(together, ", ") + ", or none");
    for (std::size_t i = 0; i < t.keys.size(); ++i) {
      const std::string key = join_key(prefix, t.keys[i]);
      if (!find_field(key))
        if (ConfigError e = table(t.items[i], key)) return e;
    }
    return {};
  }
};

// The table at dotted path `t` of `doc`, created as needed.
Node& at(Node& doc, const std::string& t) {
  Node* n = &doc;
  std::size_t start = 0;
  while (start <= t.size() && !t.empty()) {
    const std::size_t dot = t.find('.', start);
    n = &n->child(t.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return *n;
}

// The default in Markdown: numbers with 6 digits, lists as lists.
std::string cell(const Node& n) {
  if (n.type == Node::Type::kArray) {
    std::string s = "[";
    for (std::size_t i = 0; i < n.items.size(); ++i) s += (i ? ", " : "") + cell(n.items[i]);
    return s + "]";
  }
  if (n.type == Node::Type::kString) return "\"" + n.text + "\"";
  return describe(n);
}

std::string type_name(const Field& f) {
  switch (f.type) {
    case FieldType::kReal: return "number";
    case FieldType::kReals: return std::to_string(f.size) + " numbers";
    case FieldType::kMatrix3: return "3x3 matrix or diagonal";
    case FieldType::kInteger: return "integer";
    case FieldType::kBoolean: return "boolean";
    case FieldType::kChoice: return "one of " + joined(f.choices, ", ");
  }
  return "?";
}

}  // namespace

ConfigError read(const Node& doc, ConfigParams& params, const ReadOptions& options, std::string* where) {
  Reader r{params, options, {}};
  ConfigError e;
  if (!doc.is_table()) {
    r.where = doc.where;
    e = {"(document)", "expected a table of sections"};
  } else {
    e = r.table(doc, "");
  }
  if (where) *where = e ? r.where : std::string();
  return e;
}

ConfigError assign(ConfigParams& params, const std::string& key, const Node& value) {
  const Field* f = find_field(key);
  if (!f) return {key, "unknown key"};
  ReadOptions options;
  Reader r{params, options, {}};
  Node checked;
  if (ConfigError e = r.check(*f, value, "", checked)) return e;
  f->set(params, checked);
  return {};
}

Node write(const ConfigParams& params) {
  Node doc = Node::table();
  for (const Field& f : config_fields()) {
    if (!f.written_if.empty()) {
      const Field* gate = find_field(f.table() + "." + f.written_if);
      if (gate && gate->get(params).number() == 0) continue;
    }
    Node& t = at(doc, f.table());
    t.keys.push_back(f.name());
    t.items.push_back(f.get(params));
  }
  return doc;
}

ConfigError validate(const ConfigParams& params, const std::string& prefix) {
  ConfigParams scratch = params;
  ReadOptions options;
  Reader r{scratch, options, {}};
  for (const Field& f : config_fields()) {
    if (f.key.compare(0, prefix.size(), prefix) != 0) continue;
    Node value;
    if (ConfigError e = r.check(f, f.get(params), "", value)) return e;
  }
  return {};
}

ConfigError validate(const PlanParams& plan) {
  ConfigParams p;
  p.plan = plan;
  return validate(p, "plan.");
}

std::string markdown() {
  const ConfigParams defaults;
  std::ostringstream o;
  o << "# Configuration keys\n\n"
    << "Generated from the configuration table (cpp/config/src/schema.cpp) by `scripts/gen_config_docs.py`; do not\n"
    << "edit by hand: a test fails when this file is stale. Both the controller binary and the Python package read\n"
    << "configurations with that one table. Every key is optional: an absent key keeps the default shown here\n"
    << "(configs/default.toml writes them all). Ranges are checked when a file is read, and again by the C++\n"
    << "configure() calls, which also check what involves several keys (for example rod below bore, soft limits\n"
    << "inside the end stops, the geometry).\n";
  std::string section, table;
  for (const Field& f : config_fields()) {
    const std::string top = f.key.substr(0, f.key.find('.'));
    if (top != section) {
      section = top;
      o << "\n## [" << section << "]\n";
    }
    if (f.table() != table) {
      table = f.table();
      o << "\n";
      if (table != section) o << "### [" << table << "]\n\n";
      bool gated = false, all = false;
      for (const Field& g : config_fields())
        if (g.table() == table) {
          gated = gated || !g.written_if.empty();
          all = all || g.all_or_none;
        }
      if (gated) o << "Optional body: written only when `mass_kg` > 0, and then its mass centre is required.\n\n";
      if (all) o << "A `[" << table << "]` table gives all of its points or none.\n\n";
      o << "| key | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n";
    }
    std::string range = f.type == FieldType::kChoice || f.type == FieldType::kBoolean ? "" : f.range.text();
    if (range.empty() && (f.type == FieldType::kReal || f.type == FieldType::kReals || f.type == FieldType::kMatrix3))
      range = "finite";
    o << "| `" << f.name() << "` | " << type_name(f) << " | " << f.unit << " | " << cell(f.get(defaults)) << " | " << range
      << " | " << f.doc << " |\n";
  }
  return o.str();
}

void collect_locations(const Node& doc, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  for (std::size_t i = 0; i < doc.keys.size(); ++i) {
    const std::string key = join_key(prefix, doc.keys[i]);
    const Node& v = doc.items[i];
    if (!v.where.empty()) out.emplace_back(key, v.where);
    if (v.is_table()) collect_locations(v, key, out);
  }
}

}  // namespace loadersim::config
