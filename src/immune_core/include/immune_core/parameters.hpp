// Name -> value parameters, as a scenario YAML gives them, and their checked binding onto
// a strategy's parameter struct.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace immune_core {

/// Generic parameters by name, e.g. {"alpha", 1.0}, {"k_a", 1.0}. Booleans are 0/1, integers
/// are whole numbers. Which names are valid depends on the strategy (see its *Params struct).
using Parameters = std::map<std::string, double>;

/// Thrown for an unknown name or an out-of-range value; what() names the key.
class ParameterError : public std::invalid_argument {
 public:
  ParameterError(const std::string& key, const std::string& message)
      : std::invalid_argument(message), key_(key) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// Binds parameter names to fields of a parameter struct, then applies a Parameters map:
/// every key must be bound (else ParameterError naming it), every value must pass its check.
class ParameterBinder {
 public:
  explicit ParameterBinder(std::string owner) : owner_(std::move(owner)) {}

  /// Real value in [min_value, max_value].
  ParameterBinder& bind(const std::string& name, double* field, double min_value = -1e300,
                        double max_value = 1e300);
  /// Whole number in [min_value, max_value].
  ParameterBinder& bind_int(const std::string& name, int* field, int min_value, int max_value);
  /// 0 or 1.
  ParameterBinder& bind_bool(const std::string& name, bool* field);

  /// Applies `params`; throws ParameterError on the first bad key (nothing is half-applied).
  void apply(const Parameters& params) const;

  /// Bound names in binding order (for help texts and error messages).
  std::vector<std::string> names() const;

 private:
  enum class Kind { kReal, kInt, kBool };
  struct Binding {
    std::string name;
    Kind kind;
    void* field;
    double min_value;
    double max_value;
  };
  const Binding* find(const std::string& name) const;
  std::string owner_;
  std::vector<Binding> bindings_;
};

}  // namespace immune_core
