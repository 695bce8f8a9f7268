// One value of a configuration file together with where it stands (file, line, column) and its
// dotted key, so that every typed read and every check can fail with a ConfigError naming them.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "herding_config/config_error.hpp"

namespace herding_config {

/// The values a number may take, for the check and for the message that names what was
/// expected ("a number in [0, 1]", "a number > 0").
struct Range {
  double min_value = -std::numeric_limits<double>::max();
  double max_value = std::numeric_limits<double>::max();
  bool open_min = false;  ///< min_value itself excluded

  static Range any() { return {}; }  ///< every finite number
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::max(), false}; }
  static Range above(double lo) { return {lo, std::numeric_limits<double>::max(), true}; }
  static Range between(double lo, double hi) { return {lo, hi, false}; }
  /// (lo, hi]
  static Range above_up_to(double lo, double hi) { return {lo, hi, true}; }

  bool contains(double v) const;
  /// "", "in [0, 1]", "in (0, 10]", ">= 0", "> 0"
  std::string describe() const;
};

/// Where a file's nodes come from, shared by all of them.
struct Source {
  std::string file;      ///< names the file in messages
  std::string base_dir;  ///< relative paths in the file resolve against this
};

/// A YAML node of a configuration file, read strictly: every accessor checks the type and
/// throws ConfigError "file:line:column: key: expected ..., got ..." when it does not fit.
/// A child that is absent is a Node too (exists() false); reading it is an error.
class Node {
 public:
  Node(YAML::Node yaml, std::shared_ptr<const Source> source, std::string key);

  bool exists() const { return yaml_.IsDefined(); }
  bool is_null() const { return !exists() || yaml_.IsNull(); }
  bool is_map() const { return exists() && yaml_.IsMap(); }
  bool is_list() const { return exists() && yaml_.IsSequence(); }
  bool is_scalar() const { return exists() && yaml_.IsScalar(); }

  /// Dotted path from the file's top ("" for the top itself).
  const std::string& key() const { return key_; }
  /// The path of a child of this map ("a.b" + "c" -> "a.b.c").
  std::string key_of(const std::string& child) const;
  const std::string& file() const { return source_->file; }
  int line() const;    ///< 1-based, 0 when unknown
  int column() const;  ///< 1-based, 0 when unknown
  /// The raw text of a scalar ("" otherwise), for messages.
  std::string scalar() const;
  /// What the node is, for messages: "'text'", "a map", "a list", "nothing".
  std::string describe() const;

  [[noreturn]] void fail(const std::string& message) const;
  /// Fails about the child `name` of this map: at the child when it is given, else here.
  [[noreturn]] void fail_at(const std::string& name, const std::string& message) const;

  // --- Children
  /// The child of a map (absent when not given, or when this is not a map).
  Node get(const std::string& name) const;
  bool has(const std::string& name) const { return get(name).exists(); }
  /// A list's items, keys "key[0]", "key[1]", ...; fails when this is not a list, or is an
  /// empty one and `non_empty`.
  std::vector<Node> items(bool non_empty = false) const;
  /// A map's entries as (key node, value node), both keyed "key.name"; fails when this is not
  /// a map, for a key that is not a plain scalar and for a key given twice.
  std::vector<std::pair<Node, Node>> entries() const;

  // --- Values
  /// A finite number in `range`.
  double real(const Range& range = Range::any()) const;
  /// A whole number in [lo, hi] (1e3 counts, 1.5 does not).
  template <typename T>
  T whole(T lo = std::numeric_limits<T>::min(), T hi = std::numeric_limits<T>::max()) const {
    static_assert(std::is_integral_v<T>, "whole() reads integers");
    return static_cast<T>(whole_value(static_cast<long double>(lo), static_cast<long double>(hi)));
  }
  /// true or false (also True/TRUE/False/FALSE, YAML 1.2's core schema).
  bool boolean() const;
  /// Any scalar's text (may be empty).
  std::string text() const;
  /// A scalar that is not empty.
  std::string nonempty_text() const;
  /// text() made absolute against the file's folder when relative.
  std::string path() const;
  /// One of `choices` by its name; the message lists them.
  template <typename T>
  T choice(const std::vector<std::pair<std::string, T>>& choices) const {
    const std::string t = text_for(choice_list(names_of(choices)));
    for (const auto& c : choices) {
      if (c.first == t) return c.second;
    }
    fail("expected " + choice_list(names_of(choices)) + ", got '" + t + "'");
  }
  /// A map of name -> number, booleans counting as 1/0: strategy and model parameters.
  std::map<std::string, double> parameters() const;

  const YAML::Node& yaml() const { return yaml_; }

 private:
  long double whole_value(long double lo, long double hi) const;
  std::string text_for(const std::string& expected) const;
  template <typename T>
  static std::vector<std::string> names_of(const std::vector<std::pair<std::string, T>>& c) {
    std::vector<std::string> out;
    for (const auto& p : c) out.push_back(p.first);
    return out;
  }
  static std::string choice_list(const std::vector<std::string>& names);

  YAML::Node yaml_;
  std::shared_ptr<const Source> source_;
  std::string key_;
};

}  // namespace herding_config
