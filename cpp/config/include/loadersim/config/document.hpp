// A configuration document as a plain tree: what a TOML file or a Python dict holds, and what the writer makes.
// The TOML parser (cpp/cli, toml++) and the Python binding each convert their own form into this tree; the one
// reader (schema.hpp) then checks and applies it. Not real-time.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace loadersim::config {

struct Node {
  // kOther: a value no key takes (a TOML date or time, an integer beyond 64 bits, a Python None), described in
  // `text`; the reader refuses it naming the key.
  enum class Type { kTable, kArray, kBoolean, kInteger, kReal, kString, kOther };

  Type type = Type::kTable;
  bool boolean = false;
  std::int64_t integer = 0;
  double real = 0.0;
  std::string text;               // kString
  std::vector<std::string> keys;  // kTable: the keys in document order, one per item
  std::vector<Node> items;        // kTable: the values; kArray: the elements
  std::string where;              // "file:line:column" this node was read from, or empty

  static Node table() { return Node{}; }
  static Node array() {
    Node n;
    n.type = Type::kArray;
    return n;
  }
  static Node of(double v) {
    Node n;
    n.type = Type::kReal;
    n.real = v;
    return n;
  }
  static Node of_integer(std::int64_t v) {
    Node n;
    n.type = Type::kInteger;
    n.integer = v;
    return n;
  }
  static Node of_bool(bool v) {
    Node n;
    n.type = Type::kBoolean;
    n.boolean = v;
    return n;
  }
  static Node of_text(std::string v) {
    Node n;
    n.type = Type::kString;
    n.text = std::move(v);
    return n;
  }

  static Node other(std::string what) {
    Node n;
    n.type = Type::kOther;
    n.text = std::move(what);
    return n;
  }

  bool is_table() const noexcept { return type == Type::kTable; }
  bool is_number() const noexcept { return type == Type::kReal || type == Type::kInteger; }
  /// The value of a kReal or kInteger node as a double.
  double number() const noexcept { return type == Type::kInteger ? static_cast<double>(integer) : real; }
  /// The item under `key` of a table, or null.
  const Node* find(const std::string& key) const;
  /// The item under `key` of a table, added (as an empty table) when absent.
  Node& child(const std::string& key);
};

/// A short rendering of a value for error messages: 1.5, 3.0 (a real), 3 (an integer), "abc", true, [3 items],
/// a table; reals in the shortest form that reads back to the same double.
std::string describe(const Node& node);

/// The document as one line of JSON (tables as objects in document order; reals with 17 significant digits, so
/// that doubles round-trip; integers as integers).
std::string to_json(const Node& node);

}  // namespace loadersim::config
