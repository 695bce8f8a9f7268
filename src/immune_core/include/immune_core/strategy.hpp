// The two interfaces every dog strategy and sheep model implements.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "immune_core/types.hpp"

namespace immune_core {

class MemoryBase;

/// One dog's decision maker. Called once per control tick with the dog's observation and the
/// latest signal of each peer (any order; stale or own signals are ignored by implementations).
class DogStrategy {
 public:
  virtual ~DogStrategy() = default;
  virtual Decision decide(const Observation& observation, const std::vector<PeerSignal>& peers) = 0;
  /// Forgets per-episode state (dynamic concentrations, pending evaluations). Implementations
  /// with long-term state (the immune memory) keep it: it is meant to carry over.
  virtual void reset() {}
  virtual std::string name() const = 0;
  /// The memory base of a strategy that has one (the immune dogs), to load, save and count;
  /// nullptr for the others.
  virtual MemoryBase* memory_base() { return nullptr; }
};

/// One sheep's behaviour: the planar velocity it wants this tick (world frame, m/s).
/// One instance per sheep, so models may keep state (inertia, random stream).
class SheepModel {
 public:
  virtual ~SheepModel() = default;
  virtual Eigen::Vector2d desired_velocity(const SheepObservation& observation) = 0;
  virtual void reset() {}
  virtual std::string name() const = 0;
  /// The least perception range (detection_range_m) this model, as parameterised, needs to
  /// behave as specified, and which of its parameters asks for it: a sheep that cannot see a
  /// dog it should react to silently behaves as another model. Scenarios check it when they
  /// load (herding_scenario). range_m 0: no need.
  struct SensingNeed {
    double range_m = 0.0;
    std::string parameter;  ///< e.g. "flee_radius_m"
  };
  virtual SensingNeed sensing_need() const { return {}; }
  /// Whether desired_velocity reads the other sheep (SheepObservation::sheep). A model that
  /// does not is given only the dogs it sees, which spares a dense flock's neighbour search.
  virtual bool perceives_sheep() const { return true; }
};

}  // namespace immune_core
