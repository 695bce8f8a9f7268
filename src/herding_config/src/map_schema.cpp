#include "herding_config/map_schema.hpp"

#include <algorithm>

namespace herding_config {

MapSchema::MapSchema(Node map) : map_(std::move(map)) {
  if (map_.exists() && !map_.is_null() && !map_.is_map()) {
    map_.fail("expected a map, got " + map_.describe());
  }
}

MapSchema& MapSchema::real(const std::string& key, double* out, Range range) {
  return section(key, [out, range](const Node& n) { *out = n.real(range); });
}

MapSchema& MapSchema::boolean(const std::string& key, bool* out) {
  return section(key, [out](const Node& n) { *out = n.boolean(); });
}

MapSchema& MapSchema::text(const std::string& key, std::string* out) {
  return section(key, [out](const Node& n) { *out = n.text(); });
}

MapSchema& MapSchema::path(const std::string& key, std::string* out) {
  return section(key, [out](const Node& n) { *out = n.path(); });
}

MapSchema& MapSchema::section(const std::string& key, std::function<void(const Node&)> read) {
  keys_.push_back({key, std::move(read), false});
  return *this;
}

MapSchema& MapSchema::required() {
  if (!keys_.empty()) keys_.back().required = true;
  return *this;
}

void MapSchema::read() const {
  if (map_.is_map()) {
    for (const auto& entry : map_.entries()) {  // entries() refuses a key given twice
      const std::string& name = entry.first.scalar();
      const bool known =
          std::any_of(keys_.begin(), keys_.end(), [&](const Key& k) { return k.name == name; });
      if (!known) {
        std::string list;
        for (const auto& k : keys_) list += (list.empty() ? "" : ", ") + k.name;
        entry.first.fail("unknown key (expected one of: " + list + ")");
      }
    }
  }
  for (const auto& k : keys_) {
    const Node value = map_.get(k.name);
    if (value.exists()) {
      k.read(value);
    } else if (k.required) {
      map_.fail_at(k.name, "missing (required)");
    }
  }
}

}  // namespace herding_config
