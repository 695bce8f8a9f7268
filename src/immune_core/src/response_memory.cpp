#include "immune_core/response_memory.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "immune_core/parameters.hpp"

namespace immune_core {

namespace {
// Band edges of ResponseSituation (metres).
constexpr double kJammedM = 0.055;  // a 7.5 cm square's half-diagonal (5.3 cm) and a little
constexpr double kNearWallM = 0.1;
constexpr double kWallM = 0.2;
constexpr double kZoneNearM = 0.2;
constexpr double kZoneMidM = 0.5;
const double kCos45 = std::sqrt(0.5);

int band(double v, std::initializer_list<double> edges) {
  int k = 0;
  for (double e : edges) {
    if (v < e) return k;
    ++k;
  }
  return k;
}
}  // namespace

void ResponseMemoryParams::bind(ParameterBinder& b, ResponseMemoryParams* p) {
  b.bind_bool("response_memory", &p->enabled)
      .bind("response_memory_weight", &p->weight, 0.0, 1e6)
      .bind_int("response_memory_min_evidence", &p->min_evidence, 1, 1000000)
      .bind("response_memory_prior_weight", &p->prior_weight, 1e-6, 1e6)
      .bind("response_memory_progress_m", &p->progress_m, 0.0, 100.0)
      .bind_int("response_memory_capacity", &p->capacity, 1, 10000000)
      .bind_int("response_memory_against", &p->against, 0, 1)
      .bind_bool("response_memory_lowers", &p->lowers);
}

ResponseMemory::ResponseMemory(const ResponseMemoryParams& params) : params_(params) {
  if (params_.capacity < 1) throw std::invalid_argument("ResponseMemory: capacity must be >= 1");
}

ResponseSituation ResponseMemory::situation(const Observation& obs, const Eigen::Vector2d& dog_m,
                                            const Eigen::Vector2d& sheep_m, std::size_t group_size,
                                            double near_m) {
  const herding_geometry::Rect& r = obs.arena.bounds;
  // The nearest wall with its inward normal, and the nearest across it (for a corner).
  const double dx_low = sheep_m.x() - r.x_min_m, dx_high = r.x_max_m - sheep_m.x();
  const double dy_low = sheep_m.y() - r.y_min_m, dy_high = r.y_max_m - sheep_m.y();
  const double dx = std::min(dx_low, dx_high), dy = std::min(dy_low, dy_high);
  const Eigen::Vector2d nx(dx_low <= dx_high ? 1.0 : -1.0, 0.0);
  const Eigen::Vector2d ny(0.0, dy_low <= dy_high ? 1.0 : -1.0);
  const bool x_nearer = dx <= dy;
  const double wall_m = x_nearer ? dx : dy, across_m = x_nearer ? dy : dx;
  const Eigen::Vector2d n = x_nearer ? nx : ny;

  const Eigen::Vector2d zone = centre_of(obs.arena.safety_zone);
  Eigen::Vector2d u = zone - sheep_m;
  const double zone_m = u.norm();
  u = zone_m > 1e-9 ? Eigen::Vector2d(u / zone_m) : n;

  ResponseSituation s;
  auto& b = s.bands;
  const int wall_band = band(wall_m, {kJammedM, kNearWallM, kWallM});
  const bool at_wall = wall_band < 3;
  b[0] = static_cast<std::int8_t>(wall_band);
  b[1] = static_cast<std::int8_t>(at_wall && across_m < kWallM ? 1 : 0);
  if (at_wall) {
    const double angle = std::acos(std::clamp(u.dot(n), -1.0, 1.0));
    b[2] = static_cast<std::int8_t>(std::min(3, static_cast<int>(angle / (M_PI / 4.0))));
  }
  b[3] = static_cast<std::int8_t>(
      band(zone_m - obs.arena.safety_zone.radius_m, {kZoneNearM, kZoneMidM}));
  b[4] =
      static_cast<std::int8_t>(std::min<std::size_t>(std::max<std::size_t>(group_size, 1), 3) - 1);
  const Eigen::Vector2d v = dog_m - sheep_m;
  const double dog_m_away = v.norm();
  int bearing = 0;
  if (dog_m_away > 1e-9) {
    const double c = (v / dog_m_away).dot(-u);
    if (c < -kCos45) {
      bearing = 3;
    } else if (c <= kCos45) {
      bearing = at_wall && v.dot(n) < 0.0 ? 2 : 1;
    }
  }
  b[5] = static_cast<std::int8_t>(bearing);
  b[6] = static_cast<std::int8_t>(dog_m_away < near_m ? 0 : 1);
  return s;
}

double ResponseMemory::death_rate_shift(const ResponseSituation& s) {
  ++lookups_;
  const auto it = records_.find(s);
  if (it == records_.end()) return 0.0;
  const ResponseRecord& e = it->second.usable;
  const double n = static_cast<double>(e.worked) + static_cast<double>(e.failed);
  if (n < params_.min_evidence) return 0.0;
  // The key's failure share, drawn towards a mean by prior_weight pseudo-responses (a key seen
  // twice says little), against that mean: a memory in which every response failed alike
  // shifts nothing, only what sets a situation apart does. The mean is the dog's over every
  // key, or (against 1) that of the same sheep situation from every place of the dog: then a
  // sheep that is hard from anywhere shifts nothing (the order in which sheep are taken stays
  // the network's), only where the dog stands does.
  const double all = static_cast<double>(usable_worked_ + usable_failed_);
  double mean = (static_cast<double>(usable_failed_) + 1.0) / (all + 2.0);
  if (params_.against == 1) {
    ResponseSituation low = s, high = s;
    low.bands[5] = low.bands[6] = 0;
    high.bands[5] = kResponseBandCounts[5];
    high.bands[6] = 0;
    double worked = 0.0, failed = 0.0;
    for (auto k = records_.lower_bound(low); k != records_.end() && k->first < high; ++k) {
      worked += k->second.usable.worked;
      failed += k->second.usable.failed;
    }
    mean = failed / (worked + failed);  // the key is among them: not empty
  }
  const double share =
      (static_cast<double>(e.failed) + params_.prior_weight * mean) / (n + params_.prior_weight);
  const double shift = params_.lowers || share > mean ? params_.weight * (share - mean) : 0.0;
  if (shift != 0.0) ++hits_;
  return shift;
}

void ResponseMemory::begin(const ResponseSituation& s, std::uint32_t target, double distance_m) {
  leave();
  running_ = Running{s, target, distance_m, distance_m};
}

void ResponseMemory::observe(const Observation& obs) {
  if (!running_) return;
  for (const SeenAgent& sheep : obs.sheep) {
    if (sheep.id != running_->target) continue;
    if (obs.arena.safety_zone.contains(sheep.position_m.x(), sheep.position_m.y())) {
      judge(true);
    } else {
      running_->distance_m = (sheep.position_m - centre_of(obs.arena.safety_zone)).norm();
    }
    return;
  }
}

void ResponseMemory::exhausted(std::uint32_t target) {
  if (running_ && running_->target == target) judge(false);
}

void ResponseMemory::leave() {
  if (!running_) return;
  if (running_->start_distance_m - running_->distance_m >= params_.progress_m) {
    judge(true);
  } else {
    running_.reset();  // too short or undecided: no evidence either way
  }
}

void ResponseMemory::judge(bool worked) {
  ResponseRecord& fresh = records_[running_->situation].fresh;
  (worked ? fresh.worked : fresh.failed) += 1;
  (worked ? worked_ : failed_) += 1;
  running_.reset();
  evict_to_capacity();
}

void ResponseMemory::consolidate() {
  leave();
  for (auto& [s, e] : records_) {
    e.usable.worked += e.fresh.worked;
    e.usable.failed += e.fresh.failed;
    usable_worked_ += e.fresh.worked;
    usable_failed_ += e.fresh.failed;
    e.fresh = {};
  }
}

std::optional<ResponseRecord> ResponseMemory::find(const ResponseSituation& s) const {
  const auto it = records_.find(s);
  if (it == records_.end()) return std::nullopt;
  return ResponseRecord{it->second.usable.worked + it->second.fresh.worked,
                        it->second.usable.failed + it->second.fresh.failed};
}

std::map<std::string, std::uint64_t> ResponseMemory::counters() const {
  return {{"decisions_changed", changed_},
          {"responses_worked", worked_},
          {"responses_failed", failed_}};
}

void ResponseMemory::evict_to_capacity() {
  // The key with the least evidence goes; among equals the smallest (deterministic).
  while (records_.size() > static_cast<std::size_t>(params_.capacity)) {
    auto weakest = records_.end();
    std::uint64_t least = ~std::uint64_t{0};
    for (auto it = records_.begin(); it != records_.end(); ++it) {
      if (running_ && it->first == running_->situation) continue;
      const Evidence& e = it->second;
      const std::uint64_t n =
          std::uint64_t{e.usable.worked} + e.usable.failed + e.fresh.worked + e.fresh.failed;
      if (n < least) {
        least = n;
        weakest = it;
      }
    }
    if (weakest == records_.end()) return;
    usable_worked_ -= weakest->second.usable.worked;
    usable_failed_ -= weakest->second.usable.failed;
    records_.erase(weakest);
  }
}

void ResponseMemory::save(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("response memory: cannot write '" + path + "'");
  out << "response_memory 1\n";
  for (const auto& [s, e] : records_) {  // std::map: sorted, so equal memories give equal files
    for (std::int8_t v : s.bands) out << int(v) << ' ';
    out << e.usable.worked + e.fresh.worked << ' ' << e.usable.failed + e.fresh.failed << '\n';
  }
  if (!out) throw std::runtime_error("response memory: write to '" + path + "' failed");
}

void ResponseMemory::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("response memory: cannot read '" + path + "'");
  const auto fail = [&path](int line, const std::string& what) {
    throw std::runtime_error("response memory: " + path + ":" + std::to_string(line) + ": " + what);
  };
  std::string line;
  if (!std::getline(in, line) || line != "response_memory 1") {
    fail(1, "expected header 'response_memory 1' (an `immune` memory file is another format)");
  }
  static const char* const names[] = {"wall_band",  "corner",      "zone_bearing", "zone_band",
                                      "group_band", "dog_bearing", "dog_band"};
  std::map<ResponseSituation, Evidence> loaded;
  std::uint64_t worked_sum = 0, failed_sum = 0;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::istringstream ls(line);
    ResponseSituation s;
    for (int k = 0; k < ResponseSituation::kFields; ++k) {
      long long v = -1;
      if (!(ls >> v)) {
        fail(number, std::string("expected 7 bands, then worked failed; missing ") + names[k]);
      }
      if (v < 0 || v >= kResponseBandCounts[static_cast<std::size_t>(k)]) {
        fail(number, std::string(names[k]) + " must be 0.." +
                         std::to_string(kResponseBandCounts[static_cast<std::size_t>(k)] - 1));
      }
      s.bands[static_cast<std::size_t>(k)] = static_cast<std::int8_t>(v);
    }
    long long worked = -1, failed = -1;
    if (!(ls >> worked >> failed)) fail(number, "expected the counts 'worked failed'");
    if (worked < 0 || failed < 0 || worked > 0xFFFFFFFFll || failed > 0xFFFFFFFFll) {
      fail(number, "counts must be 0..4294967295");
    }
    std::string extra;
    if (ls >> extra) fail(number, "unexpected text '" + extra + "' after the counts");
    if (loaded.count(s)) fail(number, "the same situation twice");
    loaded[s].usable = {static_cast<std::uint32_t>(worked), static_cast<std::uint32_t>(failed)};
    worked_sum += static_cast<std::uint64_t>(worked);
    failed_sum += static_cast<std::uint64_t>(failed);
  }
  records_ = std::move(loaded);
  usable_worked_ = worked_sum;
  usable_failed_ = failed_sum;
  running_.reset();
  evict_to_capacity();
}

}  // namespace immune_core
