#include "immune_core/parameters.hpp"

#include <cmath>
#include <sstream>

namespace immune_core {

ParameterBinder& ParameterBinder::bind(const std::string& name, double* field, double min_value,
                                       double max_value) {
  bindings_.push_back({name, Kind::kReal, field, min_value, max_value});
  return *this;
}

ParameterBinder& ParameterBinder::bind_int(const std::string& name, int* field, int min_value,
                                           int max_value) {
  bindings_.push_back({name, Kind::kInt, field, double(min_value), double(max_value)});
  return *this;
}

ParameterBinder& ParameterBinder::bind_bool(const std::string& name, bool* field) {
  bindings_.push_back({name, Kind::kBool, field, 0.0, 1.0});
  return *this;
}

const ParameterBinder::Binding* ParameterBinder::find(const std::string& name) const {
  for (const auto& b : bindings_) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

std::vector<std::string> ParameterBinder::names() const {
  std::vector<std::string> out;
  for (const auto& b : bindings_) out.push_back(b.name);
  return out;
}

void ParameterBinder::apply(const Parameters& params) const {
  // Check everything first so a bad map leaves the struct untouched.
  for (const auto& [key, value] : params) {
    const Binding* b = find(key);
    if (b == nullptr) {
      std::ostringstream msg;
      msg << owner_ << ": unknown parameter '" << key << "'; known parameters:";
      for (const auto& n : bindings_) msg << ' ' << n.name;
      throw ParameterError(key, msg.str());
    }
    std::ostringstream msg;
    msg << owner_ << ": parameter '" << key << "' = " << value << ' ';
    if (!std::isfinite(value)) {
      msg << "is not a finite number";
      throw ParameterError(key, msg.str());
    }
    if (b->kind == Kind::kBool && value != 0.0 && value != 1.0) {
      msg << "must be 0 or 1";
      throw ParameterError(key, msg.str());
    }
    if (b->kind == Kind::kInt && std::floor(value) != value) {
      msg << "must be a whole number";
      throw ParameterError(key, msg.str());
    }
    if (value < b->min_value || value > b->max_value) {
      msg << "is outside [" << b->min_value << ", " << b->max_value << "]";
      throw ParameterError(key, msg.str());
    }
  }
  for (const auto& [key, value] : params) {
    const Binding* b = find(key);
    switch (b->kind) {
      case Kind::kReal:
        *static_cast<double*>(b->field) = value;
        break;
      case Kind::kInt:
        *static_cast<int*>(b->field) = static_cast<int>(value);
        break;
      case Kind::kBool:
        *static_cast<bool*>(b->field) = value != 0.0;
        break;
    }
  }
}

}  // namespace immune_core
