// The idiotypic coupling m_ij between this dog's antibodies i and a peer's antibodies j, and the
// stimulation S_i = sum_j m_ij g_j of eq. 2.
//
// Allocation level ("chase sheep s"): m_ij = m_same_target when both target the same sheep
// (suppression, < 0), m_other_target when they target different sheep (stimulation, >= 0).
// Motion level (nine motions while several dogs work one sheep): each motion is given the
// flank it takes, the side of the sheep-to-zone line where it leaves the dog after the
// look-ahead; m_ij = m_same_flank (suppression) for the same flank, m_opposite_flank
// (stimulation) for complementary flanks. Signals of other levels or sheep couple with 0.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "immune_core/types.hpp"

namespace immune_core {

struct CouplingParams {
  double m_same_target = -1.0;
  double m_other_target = 1.0;
  double m_same_flank = -1.0;
  double m_opposite_flank = 1.0;
};

class IdiotypicCoupling {
 public:
  explicit IdiotypicCoupling(const CouplingParams& params = {}) : params_(params) {}
  const CouplingParams& params() const { return params_; }

  /// m_ij between "chase sheep own_sheep" and a peer's "chase sheep peer_sheep".
  double allocation_m(std::int32_t own_sheep, std::int32_t peer_sheep) const {
    return own_sheep == peer_sheep ? params_.m_same_target : params_.m_other_target;
  }
  /// m_ij between motions on flanks own_side and peer_side (+1 left, -1 right).
  double motion_m(int own_side, int peer_side) const {
    return own_side == peer_side ? params_.m_same_flank : params_.m_opposite_flank;
  }

  /// Side of the sheep-to-zone line point p is on: +1 left (counter-clockwise), -1 right.
  /// Points on the line count as left.
  static int flank_side(const Eigen::Vector2d& p, const Eigen::Vector2d& sheep,
                        const Eigen::Vector2d& zone_centre);

  /// Adds S_i from allocation signals to S (sized like own_ids).
  void allocation_stimulation(const std::vector<std::int32_t>& own_ids,
                              const std::vector<const PeerSignal*>& peers,
                              std::vector<double>* S) const;

  /// Adds S_i from one peer's motion signal. own_sides[i] is the flank of own motion i; the
  /// peer's motion flanks come from its observed position, the look-ahead step and the line.
  void motion_stimulation(const std::vector<int>& own_sides, const PeerSignal& peer,
                          const Eigen::Vector2d& peer_position_m, double step_m,
                          const Eigen::Vector2d& sheep, const Eigen::Vector2d& zone_centre,
                          std::vector<double>* S) const;

 private:
  CouplingParams params_;
};

}  // namespace immune_core
