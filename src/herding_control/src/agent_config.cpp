#include "herding_control/agent_config.hpp"

#include <algorithm>
#include <cmath>

#include "herding_config/document.hpp"
#include "herding_config/map_schema.hpp"

namespace herding_control {

herding_config::MapSchema& perception_keys(herding_config::MapSchema& schema, PerceptionConfig* p) {
  using herding_config::Range;
  // A Gaussian bearing error wider than half a turn means nothing: the azimuth wraps.
  return schema.real("detection_range_m", &p->detection_range_m, Range::at_least(0))
      .real("bearing_noise_std_rad", &p->bearing_noise_std_rad, Range::between(0, M_PI))
      .real("distance_noise_std_m", &p->distance_noise_std_m, Range::at_least(0))
      .real("dropout_probability", &p->dropout_probability, Range::between(0, 1));
}

void mark_perception_overrides(const herding_config::Node& n, FaultWindow* window) {
  window->has_detection_range = n.has("detection_range_m");
  window->has_bearing_noise = n.has("bearing_noise_std_rad");
  window->has_distance_noise = n.has("distance_noise_std_m");
  window->has_dropout = n.has("dropout_probability");
}

herding_config::MapSchema& speed_limit_keys(herding_config::MapSchema& schema, ControlConfig* c) {
  using herding_config::Range;
  // A limit of zero would make every command a stop and every heading law divide by it.
  return schema.real("max_linear_mps", &c->max_linear_mps, Range::between(1e-6, 100))
      .real("max_angular_radps", &c->max_angular_radps, Range::between(1e-6, 1000));
}

namespace {

using herding_config::MapSchema;
using herding_config::Node;
using herding_config::Range;

void read_perception(const Node& n, PerceptionConfig* p, FaultWindow* window) {
  MapSchema schema(n);
  perception_keys(schema, p).read();
  if (window) mark_perception_overrides(n, window);
}

void read_behaviour(const Node& n, BehaviourConfig* b, std::vector<std::string>* plugins) {
  MapSchema(n)
      .section("name", [&](const Node& v) { b->name = v.nonempty_text(); })
      .section("params", [&](const Node& v) { b->params = v.parameters(); })
      .section("plugins",
               [&](const Node& v) {
                 if (v.is_null()) return;
                 for (const Node& item : v.items()) plugins->push_back(item.nonempty_text());
               })
      .read();
}

void read_control(const Node& n, ControlConfig* c) {
  MapSchema schema(n);
  speed_limit_keys(schema, c)
      .real("heading_gain", &c->heading_gain, Range::between(0, 1000))
      .real("position_gain", &c->position_gain, Range::between(0, 1000))
      .real("arrival_tolerance_m", &c->arrival_tolerance_m, Range::between(0, 100))
      .boolean("allow_reverse", &c->allow_reverse)
      .real("default_dt_s", &c->default_dt_s, Range::between(1e-4, 10))
      .real("robot_radius_m", &c->robot_radius_m, Range::between(0, 100))
      .read();
}

void read_comm(const Node& n, CommConfig* c) {
  MapSchema(n)
      .real("liveliness_lease_s", &c->liveliness_lease_s, Range::between(0.01, 3600))
      .real("peer_wait_timeout_s", &c->peer_wait_timeout_s, Range::between(0, 60))
      .real("first_peer_wait_s", &c->first_peer_wait_s, Range::between(0, 60))
      .real("resend_interval_s", &c->resend_interval_s, Range::between(0.001, 60))
      .real("warn_interval_s", &c->warn_interval_s, Range::between(0, 3600))
      .real("startup_peer_wait_s", &c->startup_peer_wait_s, Range::between(0, 3600))
      .whole("command_readers", &c->command_readers, 0u, 1000u)
      .whole("signal_readers", &c->signal_readers, 0u, 1000u)
      .whole_list("start_with_dogs", &c->start_with_dogs)
      .whole_list("world_robots", &c->world_robots)
      .read();
}

// The base perception must be read before the windows: a window starts from it.
void read_faults(const Node& n, const PerceptionConfig& base, std::vector<FaultWindow>* faults) {
  if (n.is_null()) return;
  for (const Node& item : n.items()) {
    FaultWindow w;
    w.perception = base;  // FaultSchedule merges the flagged fields only
    MapSchema(item)
        .real("start_s", &w.start_s, Range::at_least(0))
        .required()
        .real("end_s", &w.end_s, Range::at_least(0))
        .required()
        .real("signal_drop_rate", &w.signal_drop_rate, Range::between(0, 1))
        .section("perception", [&](const Node& p) { read_perception(p, &w.perception, &w); })
        .read();
    if (w.end_s <= w.start_s) item.fail_at("end_s", "must be greater than start_s");
    faults->push_back(w);
  }
  std::stable_sort(faults->begin(), faults->end(), [](const FaultWindow& a, const FaultWindow& b) {
    return a.start_s < b.start_s;
  });
}

// The agent file's schema: one reader per section.
AgentConfig read_agent(const herding_config::Document& doc) {
  AgentConfig c;
  c.source = doc.file();
  int version = 1;
  MapSchema(doc.root())
      .whole("format_version", &version, 1, 1)
      .whole("seed", &c.seed, std::uint64_t{0}, std::uint64_t{4294967295})
      .section("strategy", [&](const Node& n) { read_behaviour(n, &c.strategy, &c.plugins); })
      .section("sheep_model", [&](const Node& n) { read_behaviour(n, &c.sheep_model, &c.plugins); })
      .section("perception", [&](const Node& n) { read_perception(n, &c.perception, nullptr); })
      .section("control", [&](const Node& n) { read_control(n, &c.control); })
      .section("comm", [&](const Node& n) { read_comm(n, &c.comm); })
      .section("faults", [&](const Node& n) { read_faults(n, c.perception, &c.faults); })
      .section("memory",
               [&](const Node& n) {
                 MapSchema(n)
                     .section("load", [&](const Node& v) { c.memory.load_dir = v.nonempty_text(); })
                     .section("save", [&](const Node& v) { c.memory.save_dir = v.nonempty_text(); })
                     .read();
               })
      .read();
  return c;
}

}  // namespace

AgentConfig parse_agent_config(const std::string& text, const std::string& file) {
  return read_agent(herding_config::Document::parse(text, file));
}

AgentConfig load_agent_config(const std::string& path) {
  return read_agent(herding_config::Document::load(path, "agent configuration"));
}

}  // namespace herding_control
