#include "herding_config/node.hpp"

#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

namespace herding_config {
namespace {

std::string number_text(long double v) {
  std::ostringstream out;
  if (std::floor(v) == v && std::fabs(v) < 1e19L) {
    if (v < 0) {
      out << static_cast<long long>(v);
    } else {
      out << static_cast<unsigned long long>(v);
    }
  } else {
    out << static_cast<double>(v);
  }
  return out.str();
}

constexpr double kUnbounded = std::numeric_limits<double>::max();

}  // namespace

bool Range::contains(double v) const {
  return (open_min ? v > min_value : v >= min_value) && v <= max_value;
}

std::string Range::describe() const {
  const bool has_min = min_value > -kUnbounded, has_max = max_value < kUnbounded;
  if (has_min && has_max) {
    return std::string("in ") + (open_min ? "(" : "[") + number_text(min_value) + ", " +
           number_text(max_value) + "]";
  }
  if (has_min) return (open_min ? "> " : ">= ") + number_text(min_value);
  if (has_max) return "<= " + number_text(max_value);
  return "";
}

Node::Node(YAML::Node yaml, std::shared_ptr<const Source> source, std::string key)
    : yaml_(std::move(yaml)), source_(std::move(source)), key_(std::move(key)) {}

std::string Node::key_of(const std::string& child) const {
  return key_.empty() ? child : key_ + "." + child;
}

int Node::line() const {
  if (!exists() || yaml_.Mark().is_null()) return 0;
  return yaml_.Mark().line + 1;
}

int Node::column() const {
  if (!exists() || yaml_.Mark().is_null()) return 0;
  return yaml_.Mark().column + 1;
}

std::string Node::scalar() const { return is_scalar() ? yaml_.Scalar() : ""; }

std::string Node::describe() const {
  if (is_scalar()) return "'" + yaml_.Scalar() + "'";
  if (is_map()) return "a map";
  if (is_list()) return "a list";
  return "nothing";
}

void Node::fail(const std::string& message) const {
  throw ConfigError(file(), line(), column(), key_, message);
}

void Node::fail_at(const std::string& name, const std::string& message) const {
  const Node child = get(name);
  if (child.exists()) child.fail(message);
  throw ConfigError(file(), line(), column(), key_of(name), message);
}

Node Node::get(const std::string& name) const {
  // A const lookup: the non-const operator[] would insert what it looks up.
  const YAML::Node& map = yaml_;
  YAML::Node child = is_map() ? map[name] : YAML::Node(YAML::NodeType::Undefined);
  return Node(child, source_, key_of(name));
}

std::vector<Node> Node::items(bool non_empty) const {
  if (!is_list() || (non_empty && yaml_.size() == 0)) {
    fail(std::string("expected a ") + (non_empty ? "non-empty " : "") + "list, got " +
         (is_list() ? "an empty one" : describe()));
  }
  std::vector<Node> out;
  for (std::size_t i = 0; i < yaml_.size(); ++i) {
    out.emplace_back(yaml_[i], source_, key_ + "[" + std::to_string(i) + "]");
  }
  return out;
}

std::vector<std::pair<Node, Node>> Node::entries() const {
  if (!is_map()) fail("expected a map, got " + describe());
  std::vector<std::pair<Node, Node>> out;
  // yaml-cpp keeps both entries of a repeated key and lookups see the first: refuse it.
  std::set<std::string> seen;
  for (const auto& kv : yaml_) {
    if (!kv.first.IsScalar()) {
      Node(kv.first, source_, key_).fail("expected a plain key, got a map or list as key");
    }
    const std::string name = kv.first.Scalar();
    Node key(kv.first, source_, key_of(name));
    if (!seen.insert(name).second) key.fail("key given twice in this map");
    out.emplace_back(std::move(key), Node(kv.second, source_, key_of(name)));
  }
  return out;
}

std::string Node::text_for(const std::string& expected) const {
  if (!is_scalar()) fail("expected " + expected + ", got " + describe());
  return yaml_.Scalar();
}

double Node::real(const Range& range) const {
  const std::string expected =
      "a number" + (range.describe().empty() ? "" : " " + range.describe());
  const std::string t = text_for(expected);
  double v = 0.0;
  try {
    v = yaml_.as<double>();  // knows YAML's .inf and .nan
  } catch (const YAML::Exception&) {
    fail("expected " + expected + ", got '" + t + "'");
  }
  if (!std::isfinite(v)) fail("expected a finite number, got '" + t + "'");
  if (!range.contains(v)) fail("out of range: expected " + expected + ", got " + t);
  return v;
}

long double Node::whole_value(long double lo, long double hi) const {
  const std::string expected =
      "a whole number in [" + number_text(lo) + ", " + number_text(hi) + "]";
  const std::string t = text_for(expected);
  // long double holds every 64-bit integer exactly (x86-64), a double does not.
  char* end = nullptr;
  const long double v = std::strtold(t.c_str(), &end);
  if (t.empty() || *end != '\0' || !std::isfinite(v) || std::floor(v) != v) {
    fail("expected " + expected + ", got '" + t + "'");
  }
  if (v < lo || v > hi) fail("out of range: expected " + expected + ", got " + t);
  return v;
}

bool Node::boolean() const {
  const std::string t = text_for("true or false");
  if (t == "true" || t == "True" || t == "TRUE") return true;
  if (t == "false" || t == "False" || t == "FALSE") return false;
  fail("expected true or false, got '" + t + "'");
}

std::string Node::text() const { return text_for("a string"); }

std::string Node::nonempty_text() const {
  const std::string t = text_for("a non-empty string");
  if (t.empty()) fail("expected a non-empty string, got ''");
  return t;
}

std::string Node::path() const {
  const std::string p = text_for("a file path");
  if (p.empty() || p.front() == '/' || source_->base_dir.empty()) return p;
  return source_->base_dir + "/" + p;
}

std::map<std::string, double> Node::parameters() const {
  std::map<std::string, double> out;
  if (is_null() && exists()) return out;  // "params:" with nothing: none
  for (const auto& [key, value] : entries()) {
    const std::string t = value.scalar();
    if (value.is_scalar() && (t == "true" || t == "false")) {
      out[key.scalar()] = t == "true" ? 1.0 : 0.0;
    } else {
      out[key.scalar()] = value.real();
    }
  }
  return out;
}

std::string Node::choice_list(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  }
  return names.size() > 2 ? "one of " + out : out;
}

}  // namespace herding_config
