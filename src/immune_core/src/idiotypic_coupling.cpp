#include "immune_core/idiotypic_coupling.hpp"

#include <algorithm>

namespace immune_core {

int IdiotypicCoupling::flank_side(const Eigen::Vector2d& p, const Eigen::Vector2d& sheep,
                                  const Eigen::Vector2d& zone_centre) {
  const Eigen::Vector2d u = zone_centre - sheep;
  const Eigen::Vector2d r = p - sheep;
  const double cross = u.x() * r.y() - u.y() * r.x();
  return cross >= 0.0 ? 1 : -1;
}

void IdiotypicCoupling::allocation_stimulation(const std::vector<std::int32_t>& own_ids,
                                               const std::vector<const PeerSignal*>& peers,
                                               std::vector<double>* S) const {
  // S_i = sum_j m_ij g_j with m_ij = m_other + (m_same - m_other) [id_i == id_j]
  //     = m_other * sum_j g_j + (m_same - m_other) * g_p(id_i):  O(S log S) per peer.
  std::vector<std::pair<std::int32_t, std::size_t>> index(own_ids.size());
  for (std::size_t i = 0; i < own_ids.size(); ++i) index[i] = {own_ids[i], i};
  std::sort(index.begin(), index.end());
  const double m_other = params_.m_other_target;
  const double m_delta = params_.m_same_target - params_.m_other_target;
  for (const PeerSignal* p : peers) {
    if (p->level != SignalLevel::kAllocation) continue;
    const std::size_t m = std::min(p->antibody_ids.size(), p->affinities.size());
    double total = 0.0;
    for (std::size_t j = 0; j < m; ++j) {
      total += p->affinities[j];
      auto it = std::lower_bound(index.begin(), index.end(),
                                 std::make_pair(p->antibody_ids[j], std::size_t{0}));
      for (; it != index.end() && it->first == p->antibody_ids[j]; ++it) {
        (*S)[it->second] += m_delta * p->affinities[j];
      }
    }
    for (std::size_t i = 0; i < own_ids.size(); ++i) (*S)[i] += m_other * total;
  }
}

void IdiotypicCoupling::motion_stimulation(const std::vector<int>& own_sides,
                                           const PeerSignal& peer,
                                           const Eigen::Vector2d& peer_position_m, double step_m,
                                           const Eigen::Vector2d& sheep,
                                           const Eigen::Vector2d& zone_centre,
                                           std::vector<double>* S) const {
  if (peer.level != SignalLevel::kMotion) return;
  // Sum the peer's affinities per flank once, then S_i = m(side_i, L) G_L + m(side_i, R) G_R.
  double G_left = 0.0, G_right = 0.0;
  const std::size_t m = std::min(peer.antibody_ids.size(), peer.affinities.size());
  for (std::size_t j = 0; j < m; ++j) {
    const Eigen::Vector2d p = peer_position_m + step_m * motion_direction(peer.antibody_ids[j]);
    (flank_side(p, sheep, zone_centre) > 0 ? G_left : G_right) += peer.affinities[j];
  }
  for (std::size_t i = 0; i < own_sides.size(); ++i) {
    (*S)[i] += motion_m(own_sides[i], 1) * G_left + motion_m(own_sides[i], -1) * G_right;
  }
}

}  // namespace immune_core
