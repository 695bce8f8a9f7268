// The response memory of `immune_plus` (docs/immune_model.md section 11.6): memory cells of
// how responses ended, which the network cannot compute. The affinity says which dog is best
// placed for an antigen; whether taking it up from there led the sheep into the zone or ended
// exhausted (stall_window_s without progress, or standstill_s) is only known afterwards.
//
// A response is one dog taking up one antigen. Its situation is quantised in the frame of the
// driven sheep's nearest wall and the zone (ResponseSituation), so the same scene in another
// layout of the suite, at another wall or mirrored, is one key. Each key holds how many
// responses begun in it worked (the sheep reached the zone, or it was brought at least
// progress_m nearer before the dog left it) and how many failed (the antigen was exhausted).
//
// Secondary response: at the next episode a key's failure share, against the mean of the
// same sheep situation met from other places of the dog (or, `against` 0, the dog's mean),
// raises the natural death K_i of the antibody in that situation where responses failed more
// (and, with `lowers`, lowers it where they worked better) for antigens the dog does not
// express yet, so it leaves a sheep it failed on from where it stands to a peer placed as
// responses worked. Evidence gathered
// in an episode counts from the next one (consolidate(), load()): an empty memory changes no
// decision, so a fresh `immune_plus` is today's.
//
// File (text): header "response_memory 1", then one key per line:
//   wall_band corner zone_bearing zone_band group_band dog_bearing dog_band worked failed
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "immune_core/memory_base.hpp"
#include "immune_core/types.hpp"

namespace immune_core {

class ParameterBinder;

struct ResponseMemoryParams {
  bool enabled = false;       ///< off: immune_plus has no memory base at all
  double weight = 2.0;        ///< K_i shift per unit of failure share above the mean
  int min_evidence = 2;       ///< responses a key needs before it shifts K_i
  double prior_weight = 2.0;  ///< pseudo-responses at the dog's mean failure share per key
  double progress_m = 0.1;    ///< a response left after this much progress worked
  int capacity = 4096;        ///< keys; the least evidenced go first when full
  /// What a key's failure share is held against: 0 the dog's mean over every key, 1 the mean
  /// of the same sheep situation over every place of the dog (the dog's part alone counts).
  int against = 1;
  /// Whether responses that worked better than the mean lower K_i too (else only those that
  /// failed more raise it: lowering K_i of antibodies not expressed pulls dogs off their
  /// running responses, docs/results.md).
  bool lowers = false;

  /// Binds the parameters as response_memory, response_memory_weight, ... onto `b`.
  static void bind(ParameterBinder& b, ResponseMemoryParams* p);
};

/// One response's situation, each field a small band index (see ResponseMemory::situation).
struct ResponseSituation {
  static constexpr int kFields = 7;
  /// wall_band, corner, zone_bearing, zone_band, group_band, dog_bearing, dog_band
  std::array<std::int8_t, kFields> bands{};
  bool operator<(const ResponseSituation& o) const { return bands < o.bands; }
  bool operator==(const ResponseSituation& o) const { return bands == o.bands; }
};

/// Upper limits (exclusive) of each field of ResponseSituation, for checking a file.
constexpr std::array<std::int8_t, ResponseSituation::kFields> kResponseBandCounts = {4, 2, 4, 3,
                                                                                     3, 4, 2};

struct ResponseRecord {
  std::uint32_t worked = 0, failed = 0;
};

class ResponseMemory : public MemoryBase {
 public:
  explicit ResponseMemory(const ResponseMemoryParams& params = {});

  /// The situation of a dog at `dog_m` taking up the antigen whose driven sheep is at
  /// `sheep_m` in a group of `group_size`:
  ///   wall_band     the sheep's distance to its nearest wall: < 5.5 cm (a 7.5 cm square
  ///                 cannot turn there), < 10 cm, < 20 cm, farther (open field: the wall
  ///                 fields below are 0);
  ///   corner        another wall, across, within 20 cm;
  ///   zone_bearing  angle of the way to the zone centre from the wall's inward normal, in
  ///                 45 deg bands (0: straight off the wall, 3: into it);
  ///   zone_band     the sheep's distance to the zone's edge: < 0.2 m, < 0.5 m, farther;
  ///   group_band    1, 2, 3 or more sheep;
  ///   dog_bearing   where the dog stands seen from the sheep: 0 behind it (within 45 deg of
  ///                 the side away from the zone), 3 in front, 1 on a flank off the wall
  ///                 (or any flank in the open field), 2 on the flank at the wall;
  ///   dog_band      the dog within near_m of the sheep (0) or farther (1).
  static ResponseSituation situation(const Observation& obs, const Eigen::Vector2d& dog_m,
                                     const Eigen::Vector2d& sheep_m, std::size_t group_size,
                                     double near_m = 0.35);

  /// The shift of K_i the evidence of earlier episodes gives a response taken up in `s`; 0
  /// without enough of it. Counts a lookup, and a hit when it is not 0.
  double death_rate_shift(const ResponseSituation& s);
  /// A decision (this tick's choice) differed from the one without the memory's shifts.
  void note_decision(bool changed) { changed_ += changed ? 1 : 0; }

  /// The dog took up the antigen driving sheep `target` (at `distance_m` from the zone
  /// centre) in situation `s`; a response still open is closed as by leave().
  void begin(const ResponseSituation& s, std::uint32_t target, double distance_m);
  /// Each tick, before the decision: a running response whose sheep is in the zone worked;
  /// otherwise its sheep's distance to the zone centre is noted.
  void observe(const Observation& obs);
  /// The running response's antigen was exhausted: it failed.
  void exhausted(std::uint32_t target);
  /// The dog left the running response (another antigen, none, the episode's end): it worked
  /// if the sheep got progress_m nearer the zone centre (as last observed), else it tells
  /// nothing.
  void leave();
  /// Evidence of the episode so far becomes usable (what load() does for a saved file).
  void consolidate();

  /// Evidence in `s`, usable and of this episode together; nullopt if none.
  std::optional<ResponseRecord> find(const ResponseSituation& s) const;
  std::size_t size() const override { return records_.size(); }
  std::uint64_t lookups() const override { return lookups_; }
  std::uint64_t hits() const override { return hits_; }
  /// decisions_changed, responses_worked, responses_failed (judged this episode).
  std::map<std::string, std::uint64_t> counters() const override;

  /// Saves usable and new evidence together; load() replaces the content, all of it usable.
  /// Throws std::runtime_error naming the file (and line, for load); a bad file leaves the
  /// memory unchanged.
  void save(const std::string& path) const override;
  void load(const std::string& path) override;

 private:
  void judge(bool worked);
  void evict_to_capacity();
  struct Evidence {
    ResponseRecord usable;  ///< from earlier episodes: shifts K_i
    ResponseRecord fresh;   ///< of this episode: kept, used from the next
  };
  ResponseMemoryParams params_;
  std::map<ResponseSituation, Evidence> records_;
  std::uint64_t usable_worked_ = 0, usable_failed_ = 0;  ///< sums over records_, usable part
  struct Running {
    ResponseSituation situation;
    std::uint32_t target = kNoSheep;
    double start_distance_m = 0.0, distance_m = 0.0;
  };
  std::optional<Running> running_;
  std::uint64_t lookups_ = 0, hits_ = 0, changed_ = 0, worked_ = 0, failed_ = 0;
};

}  // namespace immune_core
