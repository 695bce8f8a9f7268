#include "process_configs.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

#include "herding_control/agent_config.hpp"
#include "immune_core/plugin_loader.hpp"
#include "result_writer.hpp"

namespace experiment_runner {

std::uint64_t tick_at(const Scenario& s, double time_s) {
  return static_cast<std::uint64_t>(std::llround(time_s * s.control_rate_hz));
}

namespace {

void emit_faults(YAML::Emitter& y, const Scenario& s) {
  std::vector<const EventSpec*> windows;
  for (const auto& e : s.events) {
    if (e.kind == EventKind::kCommLoss || e.kind == EventKind::kSensorNoise) windows.push_back(&e);
  }
  if (windows.empty()) return;
  y << YAML::Key << "faults" << YAML::Value << YAML::BeginSeq;
  for (const auto* e : windows) {
    y << YAML::BeginMap << YAML::Key << "start_s" << YAML::Value << e->at_s << YAML::Key << "end_s"
      << YAML::Value << e->at_s + e->duration_s;
    if (e->kind == EventKind::kCommLoss) {
      y << YAML::Key << "signal_drop_rate" << YAML::Value << e->drop_rate;
    } else {
      y << YAML::Key << "perception" << YAML::Value << YAML::BeginMap;
      if (e->detection_range_m)
        y << YAML::Key << "detection_range_m" << YAML::Value << *e->detection_range_m;
      if (e->bearing_noise_std_rad)
        y << YAML::Key << "bearing_noise_std_rad" << YAML::Value << *e->bearing_noise_std_rad;
      if (e->distance_noise_std_m)
        y << YAML::Key << "distance_noise_std_m" << YAML::Value << *e->distance_noise_std_m;
      if (e->dropout_probability)
        y << YAML::Key << "dropout_probability" << YAML::Value << *e->dropout_probability;
      y << YAML::EndMap;
    }
    y << YAML::EndMap;
  }
  y << YAML::EndSeq;
}

// The agents' comm block: start barrier, readers to wait for, the world's robots, and in
// lockstep the first tick's peer wait.
void emit_comm(YAML::Emitter& y, const EpisodePlan& plan, bool dogs) {
  // The lockstep start barrier (herding_agents CommConfig): every dog present at the start
  // hears the others before the first tick, so runs do not depend on discovery timing; and
  // with the runner recording, every agent's first command waits until the recorder's reader
  // matched too, or the recording would lack the commands of the first ticks.
  const Scenario& s = plan.scenario;
  const bool recorded = plan.recorded;
  y << YAML::Key << "comm" << YAML::Value << YAML::BeginMap;
  if (dogs) {
    y << YAML::Key << "start_with_dogs" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto* d : s.dogs_list()) {
      if (d->present_at_start) y << d->id;
    }
    y << YAML::EndSeq;
  }
  y << YAML::Key << "command_readers" << YAML::Value << (recorded ? 2 : 0);  // world, recorder
  if (dogs) y << YAML::Key << "signal_readers" << YAML::Value << (recorded ? 1 : 0);  // recorder
  // Every robot of the scenario, those joining later too: the agents refuse any state of
  // more or other robots before reading it (issue 28's floods), as the runner's BusGuard does.
  y << YAML::Key << "world_robots" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& r : s.robots) y << r.id;
  y << YAML::EndSeq;
  if (dogs && !plan.realtime) {
    // Lockstep: a live peer's signal of tick k-1 is on its way (sent before its command of
    // k-1, which the world had before it published k); only its delivery can be late. A dog
    // that gives up first decides on part of the broadcast and the episode differs from in
    // process: with two CPU hogs per core, tick 1 was decided without the peer's tick-0
    // signal, which a reader that matched a moment before gets with the writer's next
    // heartbeat (issue 28). So for that one wait as long as a silent peer may still be live,
    // its liveliness lease; a dead one is dropped when that runs out. Later ticks keep the
    // short bound: a live writer that never answers (a rogue's, before the agents judged it
    // forged; a stopped process) cost a lease-long wait, 0.5 s, every tick.
    const herding_control::CommConfig comm;
    y << YAML::Key << "first_peer_wait_s" << YAML::Value << comm.liveliness_lease_s;
  }
  y << YAML::EndMap;
}

std::string agent_yaml(const EpisodePlan& plan, bool dogs) {
  const Scenario& s = plan.scenario;
  const TeamSpec& team = dogs ? s.dogs : s.sheep;
  const BehaviourSpec& behaviour = dogs ? plan.strategy : plan.sheep_model;
  const std::string memory_load = dogs ? plan.memory_load_dir : "";
  const std::string memory_save = dogs ? plan.memory_save_dir : "";
  YAML::Emitter y;
  y.SetDoublePrecision(10);
  y << YAML::BeginMap;
  y << YAML::Key << "format_version" << YAML::Value << 1;
  y << YAML::Key << "seed" << YAML::Value << plan.seeds.agents;
  y << YAML::Key << (dogs ? "strategy" : "sheep_model") << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "name" << YAML::Value << behaviour.name;
  y << YAML::Key << "params" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : behaviour.params) y << YAML::Key << k << YAML::Value << v;
  y << YAML::EndMap;
  if (!s.plugins.empty()) {
    // The scenario's plugins, so its strategy names mean the same in the agents: each as the
    // file loading the scenario found (a bare name through this process's LD_LIBRARY_PATH), so
    // an agent started by hand from `configs` loads it without the overlay sourced.
    y << YAML::Key << "plugins" << YAML::Value << YAML::BeginSeq;
    for (const auto& lib : s.plugins) y << immune_core::loaded_plugin_file(lib);
    y << YAML::EndSeq;
  }
  y << YAML::EndMap;
  const auto& p = team.perception;
  y << YAML::Key << "perception" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "detection_range_m" << YAML::Value << p.detection_range_m;
  y << YAML::Key << "bearing_noise_std_rad" << YAML::Value << p.bearing_noise_std_rad;
  y << YAML::Key << "distance_noise_std_m" << YAML::Value << p.distance_noise_std_m;
  y << YAML::Key << "dropout_probability" << YAML::Value << p.dropout_probability;
  y << YAML::EndMap;
  y << YAML::Key << "control" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "max_linear_mps" << YAML::Value << team.control.max_linear_mps;
  y << YAML::Key << "max_angular_radps" << YAML::Value << team.control.max_angular_radps;
  y << YAML::Key << "default_dt_s" << YAML::Value << 1.0 / s.control_rate_hz;
  y << YAML::Key << "robot_radius_m" << YAML::Value << s.robot_radius_m;
  y << YAML::EndMap;
  emit_comm(y, plan, dogs);
  emit_faults(y, s);
  if (!memory_load.empty() || !memory_save.empty()) {
    y << YAML::Key << "memory" << YAML::Value << YAML::BeginMap;
    if (!memory_load.empty()) y << YAML::Key << "load" << YAML::Value << memory_load;
    if (!memory_save.empty()) y << YAML::Key << "save" << YAML::Value << memory_save;
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
  return std::string("# Generated by experiment_runner from ") + s.source + "\n" + y.c_str() + "\n";
}

// ode_world's world configuration: physics, arena and robot model as the scenario says.
std::string make_world_model_yaml(const EpisodePlan& plan) {
  const Scenario& s = plan.scenario;
  YAML::Emitter y;
  y.SetDoublePrecision(10);
  y << YAML::BeginMap;
  y << YAML::Key << "physics" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "rate_hz" << YAML::Value << s.physics_rate_hz;
  y << YAML::Key << "control_rate_hz" << YAML::Value << s.control_rate_hz;
  y << YAML::Key << "seed" << YAML::Value << plan.seeds.world;
  y << YAML::Key << "robot_dynamics" << YAML::Value << s.robot_dynamics;
  // Only when the scenario chose them: the files of every other scenario stay as they were.
  if (s.physics_solver != "exact" || s.solver_iterations != 10) {
    y << YAML::Key << "solver" << YAML::Value << s.physics_solver;
    y << YAML::Key << "solver_iterations" << YAML::Value << s.solver_iterations;
  }
  y << YAML::EndMap;
  y << YAML::Key << "arena" << YAML::Value << YAML::BeginMap;
  const herding_geometry::ArenaConfig& a = s.arena;
  y << YAML::Key << "x_min_m" << YAML::Value << a.bounds.x_min_m;
  y << YAML::Key << "x_max_m" << YAML::Value << a.bounds.x_max_m;
  y << YAML::Key << "y_min_m" << YAML::Value << a.bounds.y_min_m;
  y << YAML::Key << "y_max_m" << YAML::Value << a.bounds.y_max_m;
  y << YAML::Key << "wall_height_m" << YAML::Value << a.wall_height_m;
  y << YAML::Key << "wall_thickness_m" << YAML::Value << a.wall_thickness_m;
  y << YAML::Key << "corner_triangle_m" << YAML::Value << a.corner_triangle_m;
  y << YAML::Key << "safety_zone" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
    << "x_m" << YAML::Value << a.safety_zone.x_m << YAML::Key << "y_m" << YAML::Value
    << a.safety_zone.y_m << YAML::Key << "radius_m" << YAML::Value << a.safety_zone.radius_m
    << YAML::EndMap;
  // The scenario's obstacles have the default height, which ode_world assumes without one.
  y << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
  for (const auto& obstacle : a.obstacles) {
    const herding_geometry::Circle& ob = obstacle.circle;
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "x_m" << YAML::Value << ob.x_m << YAML::Key
      << "y_m" << YAML::Value << ob.y_m << YAML::Key << "radius_m" << YAML::Value << ob.radius_m
      << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
  if (!s.robot_urdf.empty()) {
    y << YAML::Key << "robots" << YAML::Value << YAML::BeginMap << YAML::Key << "default_model"
      << YAML::Value << "scenario" << YAML::Key << "models" << YAML::Value << YAML::BeginMap
      << YAML::Key << "scenario" << YAML::Value << YAML::BeginMap << YAML::Key << "urdf"
      << YAML::Value << s.robot_urdf_path();
    if (!s.left_wheel_joint.empty()) {
      y << YAML::Key << "left_wheel_joint" << YAML::Value << s.left_wheel_joint << YAML::Key
        << "right_wheel_joint" << YAML::Value << s.right_wheel_joint;
    }
    y << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  }
  y << YAML::EndMap;
  return std::string("# Generated by experiment_runner from ") + s.source + "\n" + y.c_str() + "\n";
}

}  // namespace

ProcessConfigs ProcessConfigs::make(const EpisodePlan& plan) {
  const Scenario& s = plan.scenario;
  const auto& placements = plan.placements;
  ProcessConfigs c;
  c.world_model_yaml = make_world_model_yaml(plan);
  {
    YAML::Emitter y;
    y.SetDoublePrecision(10);
    y << YAML::BeginMap;
    y << YAML::Key << "world" << YAML::Value << "world_model.yaml";
    y << YAML::Key << "clock" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "mode" << YAML::Value << (plan.realtime ? "realtime" : "lockstep");
    if (plan.realtime && plan.realtime_factor != 1.0)
      y << YAML::Key << "realtime_factor" << YAML::Value << plan.realtime_factor;
    y << YAML::Key << "command_deadline_s" << YAML::Value << 1.0;
    y << YAML::Key << "startup_timeout_s" << YAML::Value << 30.0;
    // With the runner recording, tick 0 waits for its START: it sends it once its recorder has
    // matched every writer, so the recording (and the judging) has the episode from tick 0.
    // Real time too: it published tick 0 before the recorder matched (issue 28).
    if (plan.recorded) y << YAML::Key << "wait_for_start" << YAML::Value << true;
    y << YAML::EndMap;
    // A little past the limit: the runner ends the episode, the world must not stop first.
    y << YAML::Key << "max_ticks" << YAML::Value << tick_at(s, s.time_limit_s) + 50;
    y << YAML::Key << "expected_controllers" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& p : placements) {
      const RobotSpec* r = s.find(p.id);
      if (r && r->present_at_start) y << p.id;
    }
    y << YAML::EndSeq;
    y << YAML::Key << "robots" << YAML::Value << YAML::BeginSeq;
    for (const auto& p : placements) {
      const RobotSpec* r = s.find(p.id);
      if (!r || !r->present_at_start) continue;
      y << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << p.id << YAML::Key
        << "role" << YAML::Value << to_string(p.role) << YAML::Key << "x_m" << YAML::Value
        << p.pose.x_m << YAML::Key << "y_m" << YAML::Value << p.pose.y_m << YAML::Key << "yaw_rad"
        << YAML::Value << p.pose.yaw_rad << YAML::EndMap;
    }
    y << YAML::EndSeq << YAML::EndMap;
    c.world_server_yaml =
        std::string("# Generated by experiment_runner from ") + s.source + "\n" + y.c_str() + "\n";
  }
  c.dog_agent_yaml = agent_yaml(plan, true);
  c.sheep_agent_yaml = agent_yaml(plan, false);
  return c;
}

std::vector<std::string> ProcessConfigs::write(const std::string& dir) const {
  std::filesystem::create_directories(dir);
  const std::vector<std::pair<std::string, const std::string*>> files = {
      {"world.yaml", &world_server_yaml},
      {"world_model.yaml", &world_model_yaml},
      {"dogs.yaml", &dog_agent_yaml},
      {"sheep.yaml", &sheep_agent_yaml}};
  std::vector<std::string> paths;
  for (const auto& [name, text] : files) {
    write_file_atomic(dir + "/" + name, *text);
    paths.push_back(dir + "/" + name);
  }
  return paths;
}

}  // namespace experiment_runner
