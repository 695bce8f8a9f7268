#include "herding_control/agent_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

namespace herding_control {

ConfigError::ConfigError(const std::string& file, int line, const std::string& key,
                         const std::string& message)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " + key + ": " + message),
      file_(file),
      line_(line),
      key_(key) {}

namespace {

int line_of(const YAML::Node& node) { return node.Mark().line + 1; }

// Walks one mapping, checking that every key is known and handing each value to its handler.
class MapReader {
 public:
  MapReader(const std::string& file, const YAML::Node& node, std::string prefix)
      : file_(file), node_(node), prefix_(std::move(prefix)) {
    if (!node.IsMap()) fail(node, prefix_.empty() ? "<root>" : prefix_, "expected a mapping");
  }

  void on(const std::string& key, std::function<void(const YAML::Node&, const std::string&)> f) {
    handlers_.emplace_back(key, std::move(f));
  }
  void real(const std::string& key, double* out, double min_value, double max_value) {
    on(key, [=](const YAML::Node& v, const std::string& k) {
      *out = as_real(v, k, min_value, max_value);
    });
  }
  void boolean(const std::string& key, bool* out) {
    on(key, [=](const YAML::Node& v, const std::string& k) { *out = as_bool(v, k); });
  }
  void run() {
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      const std::string full = prefix_.empty() ? key : prefix_ + "." + key;
      auto it = std::find_if(handlers_.begin(), handlers_.end(),
                             [&](const auto& h) { return h.first == key; });
      if (it == handlers_.end()) {
        std::string known;
        for (const auto& h : handlers_) known += (known.empty() ? "" : ", ") + h.first;
        fail(kv.first, full, "unknown key; expected one of: " + known);
      }
      if (!seen_.insert(key).second) fail(kv.first, full, "duplicate key");
      it->second(kv.second, full);
    }
  }

  [[noreturn]] void fail(const YAML::Node& where, const std::string& key,
                         const std::string& message) const {
    throw ConfigError(file_, line_of(where), key, message);
  }
  double as_real(const YAML::Node& v, const std::string& key, double min_value,
                 double max_value) const {
    if (!v.IsScalar()) fail(v, key, "expected a number");
    double x = 0.0;
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) {
      fail(v, key, "expected a number, got '" + v.Scalar() + "'");
    }
    if (!std::isfinite(x)) fail(v, key, "expected a finite number");
    if (x < min_value || x > max_value) {
      std::ostringstream m;
      m << "value " << x << " is outside [" << min_value << ", " << max_value << "]";
      fail(v, key, m.str());
    }
    return x;
  }
  bool as_bool(const YAML::Node& v, const std::string& key) const {
    if (!v.IsScalar()) fail(v, key, "expected true or false");
    try {
      return v.as<bool>();
    } catch (const YAML::Exception&) {
      fail(v, key, "expected true or false, got '" + v.Scalar() + "'");
    }
  }
  std::string as_string(const YAML::Node& v, const std::string& key) const {
    if (!v.IsScalar() || v.Scalar().empty()) fail(v, key, "expected a non-empty string");
    return v.Scalar();
  }
  const std::string& file() const { return file_; }

 private:
  const std::string& file_;
  YAML::Node node_;
  std::string prefix_;
  std::vector<std::pair<std::string, std::function<void(const YAML::Node&, const std::string&)>>>
      handlers_;
  std::set<std::string> seen_;
};

constexpr double kBig = 1e9;

void read_perception(const std::string& file, const YAML::Node& node, const std::string& prefix,
                     PerceptionConfig* p, FaultWindow* window) {
  MapReader r(file, node, prefix);
  // Each key sets its field and, inside a fault window, marks the field as overridden.
  auto field = [&](const char* name, double* out, double hi, bool FaultWindow::*overridden) {
    r.on(name, [&r, out, hi, window, overridden](const YAML::Node& v, const std::string& k) {
      *out = r.as_real(v, k, 0.0, hi);
      if (window) window->*overridden = true;
    });
  };
  field("detection_range_m", &p->detection_range_m, kBig, &FaultWindow::has_detection_range);
  field("bearing_noise_std_rad", &p->bearing_noise_std_rad, 10.0, &FaultWindow::has_bearing_noise);
  field("distance_noise_std_m", &p->distance_noise_std_m, kBig, &FaultWindow::has_distance_noise);
  field("dropout_probability", &p->dropout_probability, 1.0, &FaultWindow::has_dropout);
  r.run();
}

void read_behaviour(MapReader& parent, const YAML::Node& node, const std::string& prefix,
                    BehaviourConfig* b, std::vector<std::string>* plugins) {
  MapReader r(parent.file(), node, prefix);
  r.on("name", [&](const YAML::Node& v, const std::string& k) { b->name = r.as_string(v, k); });
  r.on("params", [&](const YAML::Node& v, const std::string& k) {
    if (v.IsNull()) return;
    if (!v.IsMap()) r.fail(v, k, "expected a mapping of parameter name to number");
    for (const auto& kv : v) {
      const std::string name = kv.first.as<std::string>();
      const std::string full = k + "." + name;
      const YAML::Node& value = kv.second;
      if (b->params.count(name)) r.fail(kv.first, full, "duplicate key");
      // Booleans are 0/1 in immune_core's Parameters.
      if (value.IsScalar() && (value.Scalar() == "true" || value.Scalar() == "false")) {
        b->params[name] = value.Scalar() == "true" ? 1.0 : 0.0;
      } else {
        b->params[name] = r.as_real(value, full, -kBig * kBig, kBig * kBig);
      }
    }
  });
  r.on("plugins", [&](const YAML::Node& v, const std::string& k) {
    if (v.IsNull()) return;
    if (!v.IsSequence()) r.fail(v, k, "expected a list of shared library names or paths");
    for (const auto& item : v) plugins->push_back(r.as_string(item, k + "[]"));
  });
  r.run();
}

}  // namespace

AgentConfig parse_agent_config(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file, e.mark.line + 1, "<yaml>", e.msg);
  } catch (const YAML::Exception& e) {  // e.g. DeepRecursion
    throw ConfigError(file, e.mark.line + 1, "<yaml>", e.what());
  }
  AgentConfig c;
  c.source = file;
  if (root.IsNull()) return c;  // an empty file: every default
  MapReader r(file, root, "");
  r.on("format_version", [&](const YAML::Node& v, const std::string& k) {
    if (r.as_real(v, k, 1, 1) != 1.0) r.fail(v, k, "only format_version 1 is known");
  });
  r.on("seed", [&](const YAML::Node& v, const std::string& k) {
    const double s = r.as_real(v, k, 0, 4294967295.0);
    if (std::floor(s) != s) r.fail(v, k, "expected a whole number");
    c.seed = static_cast<std::uint64_t>(s);
  });
  r.on("strategy", [&](const YAML::Node& v, const std::string& k) {
    read_behaviour(r, v, k, &c.strategy, &c.plugins);
  });
  r.on("sheep_model", [&](const YAML::Node& v, const std::string& k) {
    read_behaviour(r, v, k, &c.sheep_model, &c.plugins);
  });
  r.on("perception", [&](const YAML::Node& v, const std::string& k) {
    read_perception(file, v, k, &c.perception, nullptr);
  });
  r.on("control", [&](const YAML::Node& v, const std::string& k) {
    MapReader m(file, v, k);
    ControlConfig& cc = c.control;
    m.real("max_linear_mps", &cc.max_linear_mps, 0.0, 100.0);
    m.real("max_angular_radps", &cc.max_angular_radps, 0.0, 1000.0);
    m.real("heading_gain", &cc.heading_gain, 0.0, 1000.0);
    m.real("position_gain", &cc.position_gain, 0.0, 1000.0);
    m.real("arrival_tolerance_m", &cc.arrival_tolerance_m, 0.0, 100.0);
    m.boolean("allow_reverse", &cc.allow_reverse);
    m.real("default_dt_s", &cc.default_dt_s, 1e-4, 10.0);
    m.real("robot_radius_m", &cc.robot_radius_m, 0.0, 100.0);
    m.run();
  });
  r.on("comm", [&](const YAML::Node& v, const std::string& k) {
    MapReader m(file, v, k);
    CommConfig& cc = c.comm;
    m.real("liveliness_lease_s", &cc.liveliness_lease_s, 0.01, 3600.0);
    m.real("peer_wait_timeout_s", &cc.peer_wait_timeout_s, 0.0, 60.0);
    m.real("resend_interval_s", &cc.resend_interval_s, 0.001, 60.0);
    m.real("warn_interval_s", &cc.warn_interval_s, 0.0, 3600.0);
    m.real("startup_peer_wait_s", &cc.startup_peer_wait_s, 0.0, 3600.0);
    m.on("command_readers", [&](const YAML::Node& n, const std::string& key) {
      const double readers = m.as_real(n, key, 0.0, 1000.0);
      if (readers != std::floor(readers)) m.fail(n, key, "expected a whole number");
      cc.command_readers = static_cast<std::uint32_t>(readers);
    });
    m.on("signal_readers", [&](const YAML::Node& n, const std::string& key) {
      const double readers = m.as_real(n, key, 0.0, 1000.0);
      if (readers != std::floor(readers)) m.fail(n, key, "expected a whole number");
      cc.signal_readers = static_cast<std::uint32_t>(readers);
    });
    m.on("start_with_dogs", [&](const YAML::Node& list, const std::string& key) {
      if (!list.IsSequence()) m.fail(list, key, "expected a list of robot ids");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string item = key + "[" + std::to_string(i) + "]";
        const double id = m.as_real(list[i], item, 0.0, 4294967295.0);
        if (id != std::floor(id)) m.fail(list[i], item, "expected an integer robot id");
        cc.start_with_dogs.push_back(static_cast<std::uint32_t>(id));
      }
    });
    m.run();
  });
  r.on("faults", [&](const YAML::Node& v, const std::string& k) {
    if (v.IsNull()) return;
    if (!v.IsSequence()) r.fail(v, k, "expected a list of fault windows");
    for (std::size_t i = 0; i < v.size(); ++i) {
      const YAML::Node item = v[i];
      const std::string prefix = k + "[" + std::to_string(i) + "]";
      FaultWindow w;
      bool has_start = false, has_end = false;
      MapReader m(file, item, prefix);
      m.on("start_s", [&](const YAML::Node& x, const std::string& kk) {
        w.start_s = m.as_real(x, kk, 0.0, kBig);
        has_start = true;
      });
      m.on("end_s", [&](const YAML::Node& x, const std::string& kk) {
        w.end_s = m.as_real(x, kk, 0.0, kBig);
        has_end = true;
      });
      m.real("signal_drop_rate", &w.signal_drop_rate, 0.0, 1.0);
      w.perception = c.perception;  // placeholder; FaultSchedule merges flagged fields only
      m.on("perception", [&](const YAML::Node& x, const std::string& kk) {
        read_perception(file, x, kk, &w.perception, &w);
      });
      m.run();
      if (!has_start) m.fail(item, prefix + ".start_s", "missing (sim time in s)");
      if (!has_end) m.fail(item, prefix + ".end_s", "missing (sim time in s)");
      if (w.end_s <= w.start_s) m.fail(item, prefix + ".end_s", "must be greater than start_s");
      c.faults.push_back(w);
    }
  });
  r.run();
  std::stable_sort(
      c.faults.begin(), c.faults.end(),
      [](const FaultWindow& a, const FaultWindow& b) { return a.start_s < b.start_s; });
  return c;
}

AgentConfig load_agent_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, 0, "<file>", "cannot open for reading");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_agent_config(buffer.str(), path);
}

}  // namespace herding_control
