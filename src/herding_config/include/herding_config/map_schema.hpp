// The keys of one map of a configuration file, declared once with their types and ranges, in
// the spirit of immune_core's ParameterBinder and ros2_controllers' generate_parameter_library:
//
//   MapSchema(node)
//       .real("rate_hz", &c.rate_hz, Range::above(0))
//       .whole("solver_iterations", &c.iterations, 1, 1000)
//       .choice("solver", &c.solver, {{"exact", Solver::kExact}, {"quick", Solver::kQuick}})
//       .section("arena", [&](const Node& n) { read_arena(n, &c.arena); })
//       .required()  // the key declared last must be given
//       .read();
//
// read() refuses keys nobody declared (naming the ones that are) and keys given twice, then
// reads the declared keys in declaration order (so a section may use what an earlier one
// read) and fails for a required key that is missing. A field whose key is absent keeps the
// value it had: its default.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "herding_config/node.hpp"

namespace herding_config {

class MapSchema {
 public:
  /// Fails unless `map` is a map (an absent or empty node reads as an empty map).
  explicit MapSchema(Node map);

  MapSchema& real(const std::string& key, double* out, Range range = Range::any());
  template <typename T>
  MapSchema& whole(const std::string& key, T* out, T lo = std::numeric_limits<T>::min(),
                   T hi = std::numeric_limits<T>::max()) {
    return section(key, [out, lo, hi](const Node& n) { *out = n.whole<T>(lo, hi); });
  }
  /// A list of whole numbers (robot ids), appended to `out`.
  template <typename T>
  MapSchema& whole_list(const std::string& key, std::vector<T>* out,
                        T lo = std::numeric_limits<T>::min(),
                        T hi = std::numeric_limits<T>::max()) {
    return section(key, [out, lo, hi](const Node& n) {
      for (const Node& item : n.items()) out->push_back(item.whole<T>(lo, hi));
    });
  }
  MapSchema& boolean(const std::string& key, bool* out);
  MapSchema& text(const std::string& key, std::string* out);
  /// A file path, made absolute against the file's folder when relative.
  MapSchema& path(const std::string& key, std::string* out);
  template <typename T>
  MapSchema& choice(const std::string& key, T* out, std::vector<std::pair<std::string, T>> names) {
    return section(key, [out, names](const Node& n) { *out = n.choice(names); });
  }
  /// Any value (a nested map, a list, a scalar of a special form) handed to `read`.
  MapSchema& section(const std::string& key, std::function<void(const Node&)> read);
  /// The key declared last must be given ("missing (required)" otherwise).
  MapSchema& required();

  /// Checks the keys and reads them; throws ConfigError at the first problem.
  void read() const;

  const Node& node() const { return map_; }

 private:
  struct Key {
    std::string name;
    std::function<void(const Node&)> read;
    bool required = false;
  };
  Node map_;
  std::vector<Key> keys_;
};

}  // namespace herding_config
