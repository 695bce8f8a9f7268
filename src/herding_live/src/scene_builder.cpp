#include "herding_live/scene_builder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace herding_live {

namespace {

using json = nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
constexpr double kBody_m = 0.075;  // MiroSot robots are 7.5 cm cubes
constexpr double kHeadingArrow_m = 0.12;
constexpr double kMotionHorizon_s = 1.0;  // a dog's motion arrow: where it is in 1 s
constexpr int kZoneSegments = 64;
constexpr std::size_t kLabelAntibodies = 4;  // the strongest, per level

json time_of(const herding_msgs::Time& t) { return {{"sec", t.sec}, {"nsec", t.nanosec}}; }

json vec3(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }

json rgba(double r, double g, double b, double a = 1.0) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}

json pose(double x, double y, double z, double yaw_rad) {
  return {{"position", vec3(x, y, z)},
          {"orientation",
           {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(yaw_rad / 2)}, {"w", std::cos(yaw_rad / 2)}}}};
}

json arrow(double x, double y, double yaw_rad, double length_m, const json& color) {
  return {{"pose", pose(x, y, kBody_m + 0.01, yaw_rad)},
          {"shaft_length", length_m * 0.7},
          {"shaft_diameter", 0.012},
          {"head_length", length_m * 0.3},
          {"head_diameter", 0.03},
          {"color", color}};
}

json line(int type, const json& points, double thickness_m, const json& color) {
  return {{"type", type},  // 0 strip, 1 loop, 2 list
          {"pose", pose(0, 0, 0, 0)},
          {"thickness", thickness_m},
          {"scale_invariant", false},
          {"points", points},
          {"color", color},
          {"colors", json::array()},
          {"indices", json::array()}};
}

json entity(const std::string& id, const herding_msgs::Time& stamp) {
  json e = {{"timestamp", time_of(stamp)},
            {"frame_id", "world"},
            {"id", id},
            {"lifetime", {{"sec", 0}, {"nsec", 0}}},
            {"frame_locked", false},
            {"metadata", json::array()}};
  for (const char* kind :
       {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"})
    e[kind] = json::array();
  return e;
}

std::string concentrations_text(const DogSignal& s) {
  auto c = s.concentrations;
  std::stable_sort(c.begin(), c.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string text;
  for (std::size_t i = 0; i < c.size() && i < kLabelAntibodies; ++i) {
    char item[48];
    std::snprintf(item, sizeof item, "%s%d:%.2f", i ? " " : "", c[i].first, c[i].second);
    text += item;
  }
  return text.empty() ? "-" : text;
}

DogSignal signal_of(const herding_msgs::ImmuneSignal& s) {
  DogSignal d;
  d.tick = s.tick;
  d.target_sheep_id = s.target_sheep_id;
  d.chosen_antibody = s.chosen_antibody;
  const std::uint32_t n = std::min(s.antibody_ids._length, s.concentrations._length);
  for (std::uint32_t i = 0; i < n; ++i)
    d.concentrations.emplace_back(s.antibody_ids._buffer[i], s.concentrations._buffer[i]);
  return d;
}

}  // namespace

void SceneBuilder::set_arena(const herding_msgs::ArenaInfo& a) {
  herding_msgs::Time zero{};
  json e = entity("arena", zero);
  json walls = json::array();
  for (std::uint32_t i = 0; i < a.walls._length; ++i) {
    const auto& w = a.walls._buffer[i];
    walls.push_back(vec3(w.x1, w.y1, 0.0));
    walls.push_back(vec3(w.x2, w.y2, 0.0));
  }
  if (walls.empty()) {  // the bounds, then
    for (const auto& [x1, y1, x2, y2] : {std::array<double, 4>{a.x_min, a.y_min, a.x_max, a.y_min},
                                         {a.x_max, a.y_min, a.x_max, a.y_max},
                                         {a.x_max, a.y_max, a.x_min, a.y_max},
                                         {a.x_min, a.y_max, a.x_min, a.y_min}}) {
      walls.push_back(vec3(x1, y1, 0.0));
      walls.push_back(vec3(x2, y2, 0.0));
    }
  }
  e["lines"].push_back(line(2, walls, 0.02, rgba(0.55, 0.55, 0.6)));
  json zone = json::array();
  const auto& z = a.safety_zone;
  for (int i = 0; i < kZoneSegments; ++i) {
    const double t = 2 * kPi * i / kZoneSegments;
    zone.push_back(vec3(z.x + z.radius * std::cos(t), z.y + z.radius * std::sin(t), 0.0));
  }
  e["lines"].push_back(line(1, zone, 0.015, rgba(0.2, 0.8, 0.3)));
  for (std::uint32_t i = 0; i < a.obstacles._length; ++i) {
    const auto& o = a.obstacles._buffer[i];
    e["cylinders"].push_back({{"pose", pose(o.x, o.y, 0.05, 0)},
                              {"size", vec3(2 * o.radius, 2 * o.radius, 0.1)},
                              {"bottom_scale", 1.0},
                              {"top_scale", 1.0},
                              {"color", rgba(0.45, 0.35, 0.3)}});
  }
  arena_ = std::move(e);
  zone_ = a.safety_zone;
}

void SceneBuilder::note_signal(const herding_msgs::ImmuneSignal& s) {
  if (s.level == herding_msgs::kLevelAllocation) allocation_[s.sender] = signal_of(s);
  if (s.level == herding_msgs::kLevelMotion) motion_[s.sender] = signal_of(s);
}

json SceneBuilder::scene(const herding_msgs::WorldState& w) const {
  json update = {
      {"deletions", json::array({{{"timestamp", time_of(w.stamp)}, {"type", 1}, {"id", ""}}})},
      {"entities", json::array()}};
  json& entities = update["entities"];
  if (arena_) {
    json a = *arena_;
    a["timestamp"] = time_of(w.stamp);
    entities.push_back(std::move(a));
  }
  std::map<std::uint32_t, const herding_msgs::RobotState*> by_id;
  for (std::uint32_t i = 0; i < w.robots._length; ++i)
    by_id[w.robots._buffer[i].robot_id] = &w.robots._buffer[i];
  for (const auto& [id, r] : by_id) {
    const bool dog = r->role == herding_msgs::kRoleDog;
    json e = entity("robot/" + std::to_string(id), w.stamp);
    e["metadata"] = {{{"key", "robot_id"}, {"value", std::to_string(id)}},
                     {{"key", "role"}, {"value", dog ? "dog" : "sheep"}},
                     {{"key", "tick"}, {"value", std::to_string(w.tick)}},
                     {{"key", "alive"}, {"value", r->alive ? "true" : "false"}}};
    const json body_color = !r->alive ? rgba(0.4, 0.4, 0.4)
                            : dog     ? rgba(0.15, 0.4, 0.95)
                                      : rgba(0.95, 0.95, 0.9);
    const json body = {{"pose", pose(r->x, r->y, kBody_m / 2, r->yaw)},
                       {"size", vec3(kBody_m, kBody_m, kBody_m)},
                       {"color", body_color}};
    e[dog ? "cubes" : "spheres"].push_back(body);
    e["arrows"].push_back(arrow(r->x, r->y, r->yaw, kHeadingArrow_m, rgba(0.1, 0.1, 0.1)));
    if (dog) {
      const double reach_m = std::abs(r->linear_velocity) * kMotionHorizon_s;
      if (reach_m > 1e-3) {
        const double yaw = r->linear_velocity >= 0 ? r->yaw : r->yaw + kPi;
        e["arrows"].push_back(arrow(r->x, r->y, yaw, reach_m, rgba(1.0, 0.55, 0.0)));
      }
      std::string label = "dog " + std::to_string(id);
      const auto alloc = allocation_.find(id);
      const auto motion = motion_.find(id);
      if (alloc != allocation_.end()) {
        label += " -> sheep " + std::to_string(alloc->second.target_sheep_id);
        const auto target = by_id.find(alloc->second.target_sheep_id);
        if (target != by_id.end()) {
          e["lines"].push_back(
              line(0, {vec3(r->x, r->y, 0.02), vec3(target->second->x, target->second->y, 0.02)},
                   0.008, rgba(0.15, 0.4, 0.95, 0.6)));
        }
      }
      if (motion != motion_.end())
        label += ", motion " + std::to_string(motion->second.chosen_antibody);
      if (alloc != allocation_.end()) label += "\nallocation " + concentrations_text(alloc->second);
      if (motion != motion_.end()) label += "\nmotion " + concentrations_text(motion->second);
      e["texts"].push_back({{"pose", pose(r->x, r->y, 0.2, 0)},
                            {"billboard", true},
                            {"font_size", 12.0},
                            {"scale_invariant", true},
                            {"color", rgba(1, 1, 1)},
                            {"text", label}});
    }
    entities.push_back(std::move(e));
  }
  return update;
}

json SceneBuilder::status(const herding_msgs::WorldState& w) const {
  int in_zone = 0, sheep = 0;
  json dogs = json::array();
  // Dogs by id: a plot's dogs[i] is the same dog all episode.
  std::map<std::uint32_t, const herding_msgs::RobotState*> by_id;
  for (std::uint32_t i = 0; i < w.robots._length; ++i)
    by_id[w.robots._buffer[i].robot_id] = &w.robots._buffer[i];
  for (const auto& [id, robot] : by_id) {
    const auto& r = *robot;
    if (r.role != herding_msgs::kRoleDog) {
      ++sheep;
      if (zone_ && std::hypot(r.x - zone_->x, r.y - zone_->y) <= zone_->radius) ++in_zone;
      continue;
    }
    const auto alloc = allocation_.find(r.robot_id);
    const auto motion = motion_.find(r.robot_id);
    dogs.push_back(
        {{"id", r.robot_id},
         {"alive", r.alive},
         {"target_sheep_id", alloc == allocation_.end()
                                 ? -1
                                 : static_cast<std::int64_t>(alloc->second.target_sheep_id)},
         {"chosen_motion", motion == motion_.end() ? -1 : motion->second.chosen_antibody}});
  }
  return {{"timestamp", time_of(w.stamp)},
          {"tick", w.tick},
          {"sheep_in_zone", in_zone},
          {"sheep_total", sheep},
          {"dogs", dogs}};
}

}  // namespace herding_live

namespace herding_live {

namespace {

json number() { return {{"type", "number"}}; }
json integer() { return {{"type", "integer"}}; }
json string_type() { return {{"type", "string"}}; }
json object(const json& properties) { return {{"type", "object"}, {"properties", properties}}; }
json array_of(const json& items) { return {{"type", "array"}, {"items", items}}; }

json time_schema() { return object({{"sec", integer()}, {"nsec", integer()}}); }
json vec3_schema() { return object({{"x", number()}, {"y", number()}, {"z", number()}}); }
json color_schema() {
  return object({{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}});
}
json pose_schema() {
  return object({{"position", vec3_schema()},
                 {"orientation",
                  object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}})}});
}

}  // namespace

// The fields this builder writes, as Foxglove's SceneUpdate names them (its JSON form: time as
// {sec, nsec}, enums as integers).
std::string SceneBuilder::scene_schema() {
  const json shaped =
      object({{"pose", pose_schema()}, {"size", vec3_schema()}, {"color", color_schema()}});
  json cylinder = shaped;
  cylinder["properties"]["bottom_scale"] = number();
  cylinder["properties"]["top_scale"] = number();
  const json arrow = object({{"pose", pose_schema()},
                             {"shaft_length", number()},
                             {"shaft_diameter", number()},
                             {"head_length", number()},
                             {"head_diameter", number()},
                             {"color", color_schema()}});
  const json line = object({{"type", integer()},
                            {"pose", pose_schema()},
                            {"thickness", number()},
                            {"scale_invariant", {{"type", "boolean"}}},
                            {"points", array_of(vec3_schema())},
                            {"color", color_schema()},
                            {"colors", array_of(color_schema())},
                            {"indices", array_of(integer())}});
  const json text = object({{"pose", pose_schema()},
                            {"billboard", {{"type", "boolean"}}},
                            {"font_size", number()},
                            {"scale_invariant", {{"type", "boolean"}}},
                            {"color", color_schema()},
                            {"text", string_type()}});
  const json entity =
      object({{"timestamp", time_schema()},
              {"frame_id", string_type()},
              {"id", string_type()},
              {"lifetime", time_schema()},
              {"frame_locked", {{"type", "boolean"}}},
              {"metadata", array_of(object({{"key", string_type()}, {"value", string_type()}}))},
              {"arrows", array_of(arrow)},
              {"cubes", array_of(shaped)},
              {"spheres", array_of(shaped)},
              {"cylinders", array_of(cylinder)},
              {"lines", array_of(line)},
              {"triangles", array_of(object({}))},
              {"texts", array_of(text)},
              {"models", array_of(object({}))}});
  json schema =
      object({{"deletions",
               array_of(object(
                   {{"timestamp", time_schema()}, {"type", integer()}, {"id", string_type()}}))},
              {"entities", array_of(entity)}});
  schema["title"] = kSceneSchemaName;
  return schema.dump();
}

std::string SceneBuilder::status_schema() {
  json schema = object({{"timestamp", time_schema()},
                        {"tick", integer()},
                        {"sheep_in_zone", integer()},
                        {"sheep_total", integer()},
                        {"dogs", array_of(object({{"id", integer()},
                                                  {"alive", {{"type", "boolean"}}},
                                                  {"target_sheep_id", integer()},
                                                  {"chosen_motion", integer()}}))}});
  schema["title"] = kStatusSchemaName;
  return schema.dump();
}

}  // namespace herding_live
